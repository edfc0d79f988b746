"""LTLf -> minimal DFA by formula progression with symbolic letters.

The construction follows the LTLf progression rules of De Giacomo & Vardi
("Linear temporal logic and linear dynamic logic on finite traces", IJCAI
2013; progression as in Bacchus & Kabanza's TLPlan), with the end of the
trace made explicit through strong and weak next obligations:

* the formula is put in negation normal form; ``delta(g)`` is the
  *one-step unfolding* of a subformula ``g`` read at the current position:
  a Boolean function of the current letter's atoms and of *obligations*
  ``X h`` (the trace goes on and its rest satisfies ``h``) and ``WX h``
  (the trace ends here, or its rest satisfies ``h``)::

      delta(a) = a                 delta(a U b) = delta(b) | delta(a) & X(a U b)
      delta(X h) = X h             delta(a R b) = delta(b) & (delta(a) | WX(a R b))
      delta(WX h) = WX h           delta(F h) = delta(h) | X F h
      delta(last) = WX false       delta(G h) = delta(h) & WX G h

* a DFA state is a Boolean function of obligations (a BDD over one variable
  per obligation, so equivalent combinations are one state); the initial
  state is ``X phi`` (traces are non-empty);
* the *step* of state S replaces every obligation of S by its unfolding (BDD
  composition). The atoms are the top variables of the manager, so the step's
  BDD is a decision diagram over the letter whose *leaves* (the first nodes
  below the atoms) are the successor states; it becomes the state's letter
  diagram (:mod:`symsg.logic.diagrams`), and no letter is ever enumerated;
* S is accepting when it holds with the trace ending now: ``X h`` false,
  ``WX h`` true.

States are identified modulo *syntactic implications* between obligations
(``X phi_2`` implies ``X (phi_1 U phi_2)``; rules in :func:`implies`): every
obligation enters the unfoldings closed upwards (``Progression._closure``),
so ``X a | X (b U a)`` and ``X (b U a)`` are one BDD. Without this, ``p1 U
(p2 U ... U pn)`` has 2^(n-1) + 1 progression states for its n + 1 minimal
ones, and each step diagram has 2^(n-1) leaves.
:func:`symsg.logic.minimise.minimise` then makes the result minimal.
"""

from __future__ import annotations

import logging
from functools import lru_cache

from symsg.deps import import_dd

autoref = import_dd("dd.autoref")

from symsg.logic.diagrams import Diagrams, LetterAutomaton, leaf
from symsg.logic.ltlf_ast import (Formula, LAlways, LAnd, LAtom, LEventually, LFalse, LLast,
                                  LNext, LNot, LOr, LRelease, LTrue, LUntil, LWeakNext, walk)
from symsg.logic.simplify import FALSE

log = logging.getLogger(__name__)

#: at most this many obligations get the pairwise implication check
_MAX_IMPLICATION_CHECK = 400


def atom_manager(atom_names: tuple[str, ...]) -> tuple[autoref.BDD, dict[str, str]]:
    """A BDD manager with the atoms declared first (they are the top levels)."""
    bdd = autoref.BDD()
    bdd.configure(reordering=False)
    var_of = {a: f"a{i}" for i, a in enumerate(atom_names)}
    if atom_names:
        bdd.declare(*var_of.values())
    return bdd, var_of


# ---------------------------------------------------------------- syntactic implication

@lru_cache(maxsize=1 << 16)
def implies(f: Formula, g: Formula) -> bool:
    """A sound, incomplete check that every suffix satisfying NNF ``f`` satisfies NNF ``g``."""
    if f == g or isinstance(g, LTrue) or isinstance(f, LFalse):
        return True
    if isinstance(f, LOr):
        return all(implies(x, g) for x in f.args)
    if isinstance(g, LAnd):
        return all(implies(f, y) for y in g.args)
    if isinstance(g, LOr) and any(implies(f, y) for y in g.args):
        return True
    if isinstance(f, LAnd) and any(implies(x, g) for x in f.args):
        return True
    if isinstance(g, LUntil):
        if implies(f, g.right):
            return True
        if isinstance(f, LUntil) and implies(f.left, g.left) and implies(f.right, g.right):
            return True
    if isinstance(g, LEventually):
        if implies(f, g.arg):
            return True
        if isinstance(f, (LEventually, LUntil)):
            return implies(f.arg if isinstance(f, LEventually) else f.right, g.arg)
    if isinstance(f, LUntil) and implies(f.left, g) and implies(f.right, g):
        return True                          # a U b holds now through a or through b
    if isinstance(f, (LAlways, LRelease)):
        now = f.arg if isinstance(f, LAlways) else f.right
        if implies(now, g):
            return True
    if isinstance(g, LAlways) and isinstance(f, LAlways):
        return implies(f.arg, g.arg)
    if isinstance(g, LRelease):
        if isinstance(f, LAlways) and implies(f.arg, g.right):
            return True
        if isinstance(f, LRelease) and implies(f.left, g.left) and implies(f.right, g.right):
            return True
    if isinstance(f, LNext) and isinstance(g, (LNext, LWeakNext)):
        return implies(f.arg, g.arg)
    if isinstance(f, LWeakNext) and isinstance(g, LWeakNext):
        return implies(f.arg, g.arg)
    return False


class Progression:
    """One formula's obligations and unfoldings in a shared manager (see the module docstring).

    ``prefix`` names this formula's obligation variables, so that several
    formulas (the conjuncts of a task) can share one manager of atoms.
    """

    def __init__(self, bdd: autoref.BDD, var_of: dict[str, str], formula: Formula,
                 prefix: str = "t"):
        self.bdd = bdd
        self.var_of = var_of
        self.num_atoms = len(var_of)
        self.prefix = prefix
        self.obligation: dict[tuple[bool, Formula], str] = {}
        self.body: dict[str, Formula] = {}
        self.strong: dict[str, bool] = {}
        self.memo: dict[Formula, autoref.Function] = {}
        self._declare(True, formula)
        for g in walk(formula):            # every obligation is X/WX of a subformula
            if isinstance(g, (LUntil, LEventually)):
                self._declare(True, g)
            elif isinstance(g, (LRelease, LAlways)):
                self._declare(False, g)
            elif isinstance(g, (LNext, LWeakNext)):
                self._declare(isinstance(g, LNext), g.arg)
            elif isinstance(g, LLast):
                self._declare(False, FALSE)
        self._up = self._closure()
        self.initial = self.oblige(True, formula)
        self.unfold = {v: self.delta(self.body[v]) for v in self.body}

    def _declare(self, strong: bool, f: Formula) -> None:
        key = (strong, f)
        if key not in self.obligation:
            var = f"{self.prefix}{len(self.obligation)}"
            self.bdd.declare(var)
            self.obligation[key] = var
            self.body[var] = f
            self.strong[var] = strong

    def oblige(self, strong: bool, f: Formula) -> autoref.Function:
        """Obligation ``X f`` (strong) or ``WX f`` (weak), closed upwards under implications."""
        var = self.obligation[(strong, f)]
        return self._up.get(var) or self.bdd.var(var)

    def delta(self, f: Formula) -> autoref.Function:
        """The one-step unfolding of an NNF formula (module docstring)."""
        u = self.memo.get(f)
        if u is not None:
            return u
        bdd = self.bdd
        if isinstance(f, LTrue):
            u = bdd.true
        elif isinstance(f, LFalse):
            u = bdd.false
        elif isinstance(f, LAtom):
            u = bdd.var(self.var_of[f.name])
        elif isinstance(f, LNot):  # NNF: only on atoms
            u = ~self.delta(f.arg)
        elif isinstance(f, LAnd):
            u = bdd.true
            for g in f.args:
                u &= self.delta(g)
        elif isinstance(f, LOr):
            u = bdd.false
            for g in f.args:
                u |= self.delta(g)
        elif isinstance(f, LNext):
            u = self.oblige(True, f.arg)
        elif isinstance(f, LWeakNext):
            u = self.oblige(False, f.arg)
        elif isinstance(f, LLast):
            u = self.oblige(False, FALSE)
        elif isinstance(f, LUntil):
            u = self.delta(f.right) | (self.delta(f.left) & self.oblige(True, f))
        elif isinstance(f, LRelease):
            u = self.delta(f.right) & (self.delta(f.left) | self.oblige(False, f))
        elif isinstance(f, LEventually):
            u = self.delta(f.arg) | self.oblige(True, f)
        elif isinstance(f, LAlways):
            u = self.delta(f.arg) & self.oblige(False, f)
        else:
            raise TypeError(f"delta: not an NNF formula: {type(f).__name__}")
        self.memo[f] = u
        return u

    def _closure(self) -> dict[str, autoref.Function]:
        """``t -> t | (every obligation that implies t)``, transitively closed.

        Building every unfolding from these instead of the plain variables
        keeps each state in the form ``S(cl(v))``, where ``cl`` closes a
        valuation upwards under the implications. That form depends only on
        S's values on closed valuations, the only ones a trace can produce,
        so states that differ only elsewhere (``X phi_1 | X phi_2`` and
        ``X phi_1`` when ``phi_2`` implies ``phi_1``) are one BDD.
        """
        names = list(self.body)
        if len(names) > _MAX_IMPLICATION_CHECK:
            return {}

        def obl_implies(v: str, w: str) -> bool:
            if self.strong[w] and not self.strong[v]:
                return False               # WX h never implies X h' (the trace may end)
            return implies(self.body[v], self.body[w])

        below = {w: {v for v in names if v != w and obl_implies(v, w)} for w in names}
        changed = True
        while changed:                     # transitive closure (implication is transitive)
            changed = False
            for w in names:
                extra = set().union(*(below[v] for v in below[w])) - below[w] - {w}
                if extra:
                    below[w] |= extra
                    changed = True
        up = {}
        for w in names:
            if below[w]:
                u = self.bdd.var(w)
                for v in sorted(below[w]):
                    u |= self.bdd.var(v)
                up[w] = u
        return up

    def step(self, state: autoref.Function) -> autoref.Function:
        """All letters at once: ``state`` with each obligation replaced by its unfolding."""
        subst = {v: self.unfold[v] for v in self.bdd.support(state)}
        return self.bdd.let(subst, state) if subst else state

    def accepting(self, state: autoref.Function) -> bool:
        ends = {v: not self.strong[v] for v in self.bdd.support(state)}
        return (self.bdd.let(ends, state) if ends else state) == self.bdd.true


# ---------------------------------------------------------------- the automaton

def progression_automaton(prog: Progression, atoms: tuple[str, ...],
                          diagrams: Diagrams | None = None) -> LetterAutomaton:
    """The complete, deterministic (not yet minimal) DFA of ``prog``'s formula.

    Each state's step BDD becomes a letter diagram (:mod:`symsg.logic.diagrams`)
    whose leaves are the successor states, numbered as they are found.
    """
    n_atoms = prog.num_atoms
    diagrams = Diagrams() if diagrams is None else diagrams
    index: dict[autoref.Function, int] = {}
    states: list[autoref.Function] = []
    memo: dict[autoref.Function, int] = {}

    def state_of(u: autoref.Function) -> int:
        j = index.get(u)
        if j is None:
            j = index[u] = len(states)
            states.append(u)
        return j

    def convert(u: autoref.Function) -> int:
        r = memo.get(u)
        if r is None:
            level = u.level
            if level >= n_atoms:
                r = leaf(state_of(u))
            else:
                lo, hi = u.low, u.high
                if u.negated:
                    lo, hi = ~lo, ~hi
                a = convert(lo)
                r = diagrams.mk(level, a, convert(hi))
            memo[u] = r
        return r

    state_of(prog.initial)
    delta: list[int] = []
    i = 0
    while i < len(states):
        delta.append(convert(prog.step(states[i])))
        i += 1
    accepting = [prog.accepting(s) for s in states]
    del convert, state_of        # break the closures' reference cycle: free the BDDs now
    log.info("progression: %d states, %d obligations (%d with implications), %d atoms",
             len(states), len(prog.obligation), len(prog._up), n_atoms)
    return LetterAutomaton(diagrams, atoms, delta, accepting)
