"""The minimal DFA of an LTLf formula, with propositional guards.

``ltlf_to_dfa`` = progression and minimisation (:mod:`symsg.logic.progression`;
conjunctions and disjunctions as minimised products, :mod:`symsg.logic.minimise`)
+ guards printed back as small formulas (:mod:`symsg.logic.guards`).  The DFA reads a trace letter by letter starting
in ``initial`` *before* the first letter, so the first letter is the label of
the initial game state and the initial state accepts nothing (traces are
non-empty); the product's initial state is ``(s0, delta(q0, L(s0)))``.

States are numbered in breadth-first order from the initial state 0.  Per
source state the guards are pairwise disjoint and cover every letter (a
rejecting sink is among the states when needed).
"""

from __future__ import annotations

import functools
import heapq
import logging
import math
import operator
import time
from dataclasses import dataclass, field

from symsg.errors import InputError
from symsg.logic.diagrams import Diagrams, LetterAutomaton
from symsg.logic.guards import GuardPrinter, guard_text
from symsg.logic.ltlf_ast import (Formula, LAlways, LAnd, LAtom, LEventually, LNext, LOr,
                                  LWeakNext, atoms, eval_prop, substitute, walk)
from symsg.logic.minimise import minimise, product
from symsg.logic.progression import Progression, atom_manager, progression_automaton
from symsg.logic.simplify import nnf, simplify

log = logging.getLogger(__name__)

#: a task whose conjuncts' minimal DFAs multiply to more states than this is composed
#: (one automaton per conjunct) instead of one explicit minimal DFA; at most this, the
#: explicit DFA is tiny and no larger than the product of the parts. The symbolic engine
#: gains from composing early: pick-and-place with five F goals solves much faster
#: composed than with the 32-state DFA (the parts' bits sit next to their objects)
COMPOSE_ABOVE = 16

Guard = Formula  # propositional: LTrue, LFalse, LAtom, LNot, LAnd, LOr only
State = int


@dataclass(frozen=True)
class DFA:
    """A complete deterministic automaton over letters = sets of true atoms."""

    atoms: tuple[str, ...]
    num_states: int
    initial: State
    accepting: frozenset[State]
    transitions: tuple[tuple[State, State, Guard], ...]
    #: ``guard_text`` of each transition's guard, when known (printing is then free)
    texts: tuple[str, ...] = field(default=(), compare=False, repr=False)
    _out: tuple[tuple[tuple[State, Guard], ...], ...] = field(init=False, compare=False,
                                                              repr=False)

    def __post_init__(self) -> None:
        out: list[list[tuple[State, Guard]]] = [[] for _ in range(self.num_states)]
        for src, dst, guard in self.transitions:
            out[src].append((dst, guard))
        object.__setattr__(self, "_out", tuple(tuple(o) for o in out))

    def outgoing(self, state: State) -> tuple[tuple[State, Guard], ...]:
        """The (target, guard) pairs leaving ``state``."""
        return self._out[state]

    def step(self, state: State, letter: set[str] | frozenset[str]) -> State:
        """The successor of ``state`` on ``letter`` (the set of atoms that are true)."""
        for dst, guard in self._out[state]:
            if eval_prop(guard, letter):
                return dst
        raise InputError(f"DFA state {state} has no transition for letter {sorted(letter)}")

    def accepts(self, trace: list[set[str]]) -> bool:
        """Whether the non-empty finite trace satisfies the formula."""
        if len(trace) == 0:
            raise InputError("LTLf traces are non-empty; got an empty trace")
        q = self.initial
        for letter in trace:
            q = self.step(q, letter)
        return q in self.accepting


#: the unary operators that distribute over a conjunction / a disjunction
_OVER_AND = (LAlways, LNext, LWeakNext)
_OVER_OR = (LEventually, LNext, LWeakNext)


def junction_parts(formula: Formula, conjunction: bool) -> list[Formula]:
    """The conjuncts (disjuncts) of ``formula`` with ``G``, ``X`` and ``WX`` (``F``,
    ``X`` and ``WX``) distributed over them: ``X G (a & b) & c`` has the conjuncts
    ``X G a``, ``X G b`` and ``c``.

    Each part gets its own small minimal DFA. Progressing ``G (a1 -> X b1 & ... &
    an -> X bn)`` as one formula builds step diagrams that test every atom before any
    obligation, whose size grows with the combinations of the ai; the parts' products
    (:func:`minimal_automaton`) never hold more than the reachable pairs of two minimal
    DFAs.
    """
    junction, over = (LAnd, _OVER_AND) if conjunction else (LOr, _OVER_OR)
    if isinstance(formula, junction):
        return [p for g in formula.args for p in junction_parts(g, conjunction)]
    if isinstance(formula, over):
        inner = junction_parts(formula.arg, conjunction)
        if len(inner) > 1:
            return [type(formula)(g) for g in inner]
    return [formula]


def fold(parts: list[LetterAutomaton], conjunction: bool) -> LetterAutomaton:
    """The minimal DFA of the conjunction (disjunction) of minimal ``parts``: the two
    smallest are replaced by their minimised product until one is left.

    Merging the smallest first (as Huffman coding does) keeps most products small; a
    fold that adds one part at a time to the growing result pays for the result once
    per part.
    """
    heap = [(p.num_states, i, p) for i, p in enumerate(parts)]
    heapq.heapify(heap)
    made = len(heap)
    while len(heap) > 1:
        _, _, a = heapq.heappop(heap)
        _, _, b = heapq.heappop(heap)
        c = minimise(product(a, b, conjunction=conjunction))
        heapq.heappush(heap, (c.num_states, made, c))
        made += 1
    return heap[0][2]


def minimal_automaton(formula: Formula, atoms: tuple[str, ...], bdd=None, var_of=None,
                      diagrams: Diagrams | None = None, prefix: str = "t") -> LetterAutomaton:
    """The minimal DFA of an NNF-simplified formula over ``atoms`` (sorted; level i = atoms[i]).

    A top-level conjunction (disjunction), with ``G``/``X``/``WX`` (``F``/``X``/``WX``)
    distributed over it (:func:`junction_parts`), is the minimised product of its
    parts' minimal DFAs (:func:`fold`, :mod:`symsg.logic.minimise`); anything else is
    progressed as a whole.
    """
    if bdd is None:
        bdd, var_of = atom_manager(atoms)
    diagrams = Diagrams() if diagrams is None else diagrams
    for conjunction in (True, False):
        args = junction_parts(formula, conjunction)
        if len(args) > 1:
            parts = [minimal_automaton(g, atoms, bdd, var_of, diagrams, f"{prefix}{i}_")
                     for i, g in enumerate(args)]
            return fold(parts, conjunction)
    prog = Progression(bdd, var_of, formula, prefix)
    return minimise(progression_automaton(prog, atoms, diagrams))


def atom_order(formula: Formula) -> tuple[str, ...]:
    """The atoms of ``formula`` in the order they first appear in it: the levels of its step
    diagrams. Atoms that one subformula relates sit next to each other, as a model
    checker's heuristics place them: ``F ((a0 <-> b0) & ... & (an <-> bn))`` has
    diagrams of ``3n`` nodes in the order ``a0 b0 a1 b1 ...``, against ``2^n`` with all
    ``a`` before all ``b`` (the sorted order), and its guards print in milliseconds."""
    seen: dict[str, None] = {}
    for g in walk(formula):
        if isinstance(g, LAtom):
            seen.setdefault(g.name, None)
    return tuple(seen)


def atom_shape(formula: Formula) -> tuple[Formula, tuple[str, ...]]:
    """``formula`` with its atoms renamed ``#0``, ``#1``, ... in order of first appearance
    (names no LTLf file can hold), and the atoms in that order. Two formulas of one shape
    are equal up to the renaming of atoms that maps the one's order to the other's."""
    names = atom_order(formula)
    return substitute(formula, {a: LAtom(f"#{i}") for i, a in enumerate(names)}), names


def renamed(dfa: "DFA", mapping: dict[str, str]) -> "DFA":
    """``dfa`` with its atoms renamed by the bijection ``mapping``: the minimal DFA of the
    renamed formula, since renaming maps models to models. The guards are renamed and put
    back in canonical form, and each state's transitions sorted by guard text then
    target, as :func:`to_dfa` sorts them."""
    subst = {a: LAtom(b) for a, b in mapping.items()}
    rows = []
    for src, dst, g in dfa.transitions:
        h = simplify(substitute(g, subst))
        rows.append((src, guard_text(h), dst, h))
    rows.sort(key=lambda r: r[:3])
    return DFA(atoms=tuple(sorted(mapping[a] for a in dfa.atoms)), num_states=dfa.num_states,
               initial=dfa.initial, accepting=dfa.accepting,
               transitions=tuple((src, dst, h) for src, _, dst, h in rows),
               texts=tuple(text for _, text, _, _ in rows))


def to_dfa(aut: LetterAutomaton) -> "DFA":
    """A letter automaton with its guards printed as small formulas (sorted per state); its
    atoms listed sorted, whatever the diagrams' levels."""
    printer = GuardPrinter(aut)
    rows = [(s, r) for s in range(aut.num_states) for r in printer.rows(s)]
    return DFA(atoms=tuple(sorted(aut.atoms)), num_states=aut.num_states, initial=0,
               accepting=frozenset(i for i, acc in enumerate(aut.accepting) if acc),
               transitions=tuple((s, t, g) for s, (_, t, g) in rows),
               texts=tuple(text for _, (text, _, _) in rows))


def ltlf_to_dfa(formula: Formula) -> DFA:
    """The minimal complete DFA accepting exactly the finite traces that satisfy ``formula``."""
    t0 = time.perf_counter()
    f = simplify(nnf(simplify(formula)))
    order = atom_order(f)
    aut = minimal_automaton(f, order + tuple(sorted(atoms(formula) - set(order))))
    t1 = time.perf_counter()
    dfa = to_dfa(aut)
    t2 = time.perf_counter()
    log.info("ltlf_to_dfa: %d states, %d transitions, %d atoms (automaton %.3fs, guards %.3fs)",
             dfa.num_states, len(dfa.transitions), len(dfa.atoms), t1 - t0, t2 - t1)
    return dfa


@dataclass(frozen=True)
class TaskAutomata:
    """A task split into parts, each with its minimal DFA, and how their acceptance combines.

    The parts are the leaves of the task's top-level Boolean structure in
    negation normal form (:func:`acceptance_tree`): ``(A1 & A2) -> (G1 & F g)``
    has the parts ``F !A1``, ``F !A2`` (the negated assumptions, ``G`` pushed
    through the negation), ``G1`` and ``F g``, and is accepted when ``p0 | p1 |
    (p2 & p3)``. ``acceptance`` is that tree (:data:`Acceptance`), or None when
    the task is the conjunction of all its parts. ``dfa`` is the whole task's
    minimal DFA when it is used (one part, or the parts' product bound is at most
    ``COMPOSE_ABOVE``); otherwise None, and the task is the composition of ``parts``.
    """

    parts: tuple[tuple[Formula, DFA], ...]
    product_bound: int
    dfa: DFA | None
    acceptance: "Acceptance | None" = None

    @property
    def composed(self) -> bool:
        return self.dfa is None

    def accepts(self, trace) -> bool:
        """Whether the composition accepts ``trace`` (the parts run side by side)."""
        return accepts_tree(self.acceptance, [d.accepts(trace) for _, d in self.parts])


#: a positive Boolean combination of the parts' acceptance: a part's index, or
#: ("and" | "or", (subtree, ...))
Acceptance = "int | tuple[str, tuple]"


def accepts_tree(tree, accepted):
    """``tree`` (None: every part) evaluated on the parts' acceptance ``accepted``: verdicts
    (bools), or 0/1 ADDs of the states where each part accepts (combined by ``&``, ``|``).
    Also a composed :class:`symsg.model.ir.Automaton`'s ``acceptance``."""
    if tree is None:
        tree = ("and", tuple(range(len(accepted))))
    if isinstance(tree, int):
        return accepted[tree]
    op, args = tree
    return functools.reduce(operator.and_ if op == "and" else operator.or_,
                            (accepts_tree(a, accepted) for a in args))


def tree_text(tree, names=None) -> str:
    """``tree`` as a formula over ``p0, p1, ...`` (or ``names``)."""
    if isinstance(tree, int):
        return names[tree] if names else f"p{tree}"
    op, args = tree
    return (" & " if op == "and" else " | ").join(
        tree_text(a, names) if isinstance(a, int) else f"({tree_text(a, names)})"
        for a in args)


def acceptance_tree(formula: Formula) -> tuple[object, list[Formula]]:
    """The Boolean structure of an NNF formula over its temporal leaves: ``(tree, leaves)``.

    Conjunctions and disjunctions are split, with ``G``/``X``/``WX`` distributed over a
    conjunction and ``F``/``X``/``WX`` over a disjunction (:func:`junction_parts`), down
    to formulas that are neither; those are the leaves. The synchronous product of the
    leaves' DFAs, accepting where the tree holds, accepts exactly the formula's traces.
    """
    leaves: list[Formula] = []

    def split(f):
        for conjunction in (True, False):
            args = junction_parts(f, conjunction)
            if len(args) > 1:
                return ("and" if conjunction else "or", tuple(split(a) for a in args))
        leaves.append(f)
        return len(leaves) - 1

    return split(formula), leaves


def task_automata(formula: Formula, compose_above: int | None = None) -> TaskAutomata:
    """The parts of ``formula`` (:func:`acceptance_tree`) with their minimal DFAs, and the
    choice between one explicit minimal DFA and their composition (by size:
    ``compose_above``, default ``COMPOSE_ABOVE``)."""
    if compose_above is None:
        compose_above = COMPOSE_ABOVE
    tree, leaves = acceptance_tree(simplify(nnf(simplify(formula))))
    if len(leaves) == 1:
        dfa = ltlf_to_dfa(formula)
        return TaskAutomata(((formula, dfa),), dfa.num_states, dfa)
    made: dict[Formula, tuple[DFA, tuple[str, ...]]] = {}
    parts = []
    for c in leaves:
        shape, names = atom_shape(c)
        if shape in made:
            dfa, first = made[shape]
            parts.append((c, renamed(dfa, dict(zip(first, names)))))
        else:
            dfa = ltlf_to_dfa(c)
            made[shape] = (dfa, names)
            parts.append((c, dfa))
    parts = tuple(parts)
    if len(made) < len(leaves):
        log.info("task: %d parts of %d shapes (equal up to a renaming of atoms)",
                 len(leaves), len(made))
    bound = math.prod(d.num_states for _, d in parts)
    whole = ltlf_to_dfa(formula) if bound <= compose_above else None
    conjunction = tree[0] == "and" and all(isinstance(a, int) for a in tree[1])
    acceptance = None if conjunction else tree
    log.info("task: %d parts%s, product of their DFAs <= %d states: %s", len(parts),
             "" if acceptance is None else f" accepted when {tree_text(tree)}", bound,
             "one minimal DFA" if whole is not None else "composed")
    return TaskAutomata(parts, bound, whole, acceptance)
