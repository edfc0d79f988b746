"""Propositional guards as BDDs (dd.autoref, pure Python) and back as small formulas.

The DFA construction keeps letters symbolic: a guard is a BDD over the atom
variables, never a list of the 2^|AP| letters.  For output a guard becomes an
irredundant sum of products (Minato's ISOP, "Fast generation of prime-
irredundant covers from binary decision diagrams", IEICE 1993), printed as a
disjunction of conjunctions of literals, e.g. ``a & !b | c``.

dd.autoref is used on purpose instead of CUDD: only ``symsg.dd`` touches CUDD,
and the automata here are small.
"""

from __future__ import annotations

from dd import autoref

from symsg.logic.ltlf_ast import (Formula, LAnd, LAtom, LEquiv, LFalse, LImplies, LNot, LOr,
                                  LTrue)
from symsg.logic.printer import to_text
from symsg.logic.simplify import simplify

Cube = tuple[tuple[str, bool], ...]


def formula_to_bdd(bdd: autoref.BDD, f: Formula, var_of: dict[str, str]) -> autoref.Function:
    """The BDD of a propositional formula; ``var_of`` maps atom names to BDD variables."""
    if isinstance(f, LTrue):
        return bdd.true
    if isinstance(f, LFalse):
        return bdd.false
    if isinstance(f, LAtom):
        return bdd.var(var_of[f.name])
    if isinstance(f, LNot):
        return ~formula_to_bdd(bdd, f.arg, var_of)
    if isinstance(f, LAnd):
        u = bdd.true
        for g in f.args:
            u &= formula_to_bdd(bdd, g, var_of)
        return u
    if isinstance(f, LOr):
        u = bdd.false
        for g in f.args:
            u |= formula_to_bdd(bdd, g, var_of)
        return u
    if isinstance(f, LImplies):
        return ~formula_to_bdd(bdd, f.left, var_of) | formula_to_bdd(bdd, f.right, var_of)
    if isinstance(f, LEquiv):
        return ~(formula_to_bdd(bdd, f.left, var_of) ^ formula_to_bdd(bdd, f.right, var_of))
    raise TypeError(f"formula_to_bdd: not propositional: {type(f).__name__}")


def isop(bdd: autoref.BDD, lower: autoref.Function, upper: autoref.Function,
         memo: dict | None = None) -> tuple[list[Cube], autoref.Function]:
    """An irredundant cover C with lower <= C <= upper, as cubes, and C's BDD."""
    memo = {} if memo is None else memo
    key = (lower, upper)
    if key in memo:
        return memo[key]
    if lower == bdd.false:
        result: tuple[list[Cube], autoref.Function] = ([], bdd.false)
    elif upper == bdd.true:
        result = ([()], bdd.true)
    else:
        level = min(lower.level, upper.level)
        x = bdd.var_at_level(level)
        vx = bdd.var(x)
        l0, l1 = bdd.let({x: False}, lower), bdd.let({x: True}, lower)
        u0, u1 = bdd.let({x: False}, upper), bdd.let({x: True}, upper)
        c0, r0 = isop(bdd, l0 & ~u1, u0, memo)
        c1, r1 = isop(bdd, l1 & ~u0, u1, memo)
        cs, rs = isop(bdd, (l0 & ~r0) | (l1 & ~r1), u0 & u1, memo)
        cubes = ([c + ((x, False),) for c in c0] + [c + ((x, True),) for c in c1] + cs)
        result = (cubes, (~vx & r0) | (vx & r1) | rs)
    memo[key] = result
    return result


def _as_cube(bdd: autoref.BDD, u: autoref.Function) -> Cube | None:
    """The literals of ``u`` if it is a single conjunction of literals, else None."""
    support = bdd.support(u)
    # a cube is true for exactly one assignment of its own support
    if bdd.count(u, nvars=len(support)) != 1:
        return None
    assignment = bdd.pick(u, care_vars=support)
    return tuple(sorted(assignment.items()))


def bdd_to_formula(bdd: autoref.BDD, u: autoref.Function, name_of: dict[str, str],
                   memo: dict | None = None) -> Formula:
    """A small simplified DNF formula equivalent to ``u``; ``name_of`` maps variables to atoms.

    ``memo`` may be shared between calls on the same manager (ISOP subproblems repeat).
    """
    if u == bdd.false:
        return LFalse()
    cube = _as_cube(bdd, u)
    cubes = [cube] if cube is not None else isop(bdd, u, u, memo)[0]
    terms = []
    for cube in cubes:
        lits = [LAtom(name_of[v]) if val else LNot(LAtom(name_of[v])) for v, val in cube]
        terms.append(LAnd(tuple(lits)))
    return simplify(LOr(tuple(terms)))


#: a state whose diagram has more paths than this gets its guards through BDDs
_MAX_PATHS = 4096


class GuardPrinter:
    """The guards of a letter automaton (:mod:`symsg.logic.diagrams`) as small formulas.

    A guard reached by one path of the state's diagram is that path's cube
    (in ``simplify``'s canonical form: literals sorted by atom); any other
    becomes a BDD and is printed through ISOP (:func:`bdd_to_formula`).
    """

    def __init__(self, aut):
        self.aut = aut
        self._literals: dict[tuple[int, bool], Formula] = {}
        self._texts: dict[tuple[int, bool], str] = {}
        self._bdd: autoref.BDD | None = None
        self._isop: dict = {}
        self._counts: dict[int, int] = {}

    def _literal(self, level: int, value: bool) -> Formula:
        f = self._literals.get((level, value))
        if f is None:
            a = LAtom(self.aut.atoms[level])
            f = self._literals[(level, value)] = a if value else LNot(a)
        return f

    def cube_text(self, cube) -> str:
        """``guard_text(self.cube(cube))``, from the literals' memoised texts."""
        if not cube:
            return "true"
        texts = self._texts
        out = []
        for lit in cube:
            t = texts.get(lit)
            if t is None:
                t = texts[lit] = guard_text(self._literal(*lit))
            out.append(t)
        return " & ".join(out)

    def cube(self, cube) -> Formula:
        """The conjunction of a cube's literals (levels increase, so atoms are sorted)."""
        if len(cube) > 1:
            lits = self._literals
            return LAnd(tuple([lits[lit] if lit in lits else self._literal(*lit)
                               for lit in cube]))
        return self._literal(*cube[0]) if cube else LTrue()

    def _manager(self) -> autoref.BDD:
        if self._bdd is None:
            self._bdd = autoref.BDD()
            self._bdd.configure(reordering=False)
            if self.aut.atoms:
                self._bdd.declare(*(f"a{i}" for i in range(len(self.aut.atoms))))
        return self._bdd

    def guard_bdd(self, root: int, t: int) -> autoref.Function:
        """The BDD of the letters that ``root`` leads to state ``t``."""
        bdd = self._manager()
        nodes = self.aut.diagrams.nodes
        memo: dict[int, autoref.Function] = {}
        stack = [root]
        while stack:                       # post-order, iterative
            n = stack[-1]
            if n < 0:
                memo[n] = bdd.true if -1 - n == t else bdd.false
                stack.pop()
                continue
            level, lo, hi = nodes[n]
            todo = [c for c in (lo, hi) if c not in memo]
            if todo:
                stack.extend(todo)
                continue
            memo[n] = bdd.ite(bdd.var(f"a{level}"), memo[hi], memo[lo])
            stack.pop()
        return memo[root]

    def _from_bdd(self, u: autoref.Function) -> Formula:
        name_of = {f"a{i}": a for i, a in enumerate(self.aut.atoms)}
        return bdd_to_formula(self._manager(), u, name_of, self._isop)

    def rows(self, s: int) -> list[tuple[str, int, Formula]]:
        """``(text, target, guard)`` for state ``s``, sorted by guard text then target."""
        d = self.aut.diagrams
        root = self.aut.delta[s]
        rows = []
        if d.path_count(root, self._counts) <= _MAX_PATHS:
            for t, cs in d.paths(root).items():
                if len(cs) == 1:
                    rows.append((self.cube_text(cs[0]), t, self.cube(cs[0])))
                else:
                    g = self._from_bdd(self.guard_bdd(root, t))
                    rows.append((guard_text(g), t, g))
        else:
            for t in d.targets(root):
                g = self._from_bdd(self.guard_bdd(root, t))
                rows.append((guard_text(g), t, g))
        rows.sort(key=lambda r: (r[0], r[1]))
        return rows


def guard_text(f: Formula) -> str:
    """``to_text(f)``, with a fast path for literals and conjunctions of literals."""
    if isinstance(f, LAtom):
        return f.name
    if isinstance(f, LNot) and isinstance(f.arg, LAtom):
        return "!" + f.arg.name
    if isinstance(f, LAnd) and all(isinstance(g, LAtom) or
                                   (isinstance(g, LNot) and isinstance(g.arg, LAtom))
                                   for g in f.args) and len(f.args) > 1:
        return " & ".join(g.name if isinstance(g, LAtom) else "!" + g.arg.name for g in f.args)
    return to_text(f)
