"""Property tests of the LTLf -> DFA construction and of the simplifier.

The reference is ``holds``: the textbook recursive semantics of LTLf on
non-empty finite traces (De Giacomo & Vardi 2013), written here
independently of the library (no progression, no automata).
"""

from __future__ import annotations

import functools
import itertools

from hypothesis import given
from hypothesis import strategies as st

from symsg.logic.dfa import ltlf_to_dfa
from symsg.logic.dfa_export import guard_texts
from symsg.logic.ltlf_ast import (LAlways, LAnd, LAtom, LEquiv, LEventually, LFalse, LImplies,
                                  LLast, LNext, LNot, LOr, LRelease, LTrue, LUntil, LWeakNext,
                                  LWeakUntil)
from symsg.logic.ltlf_parser import parse_ltlf
from symsg.logic.printer import to_text
from symsg.logic.progression import implies
from symsg.logic.simplify import nnf, simplify

ATOMS = ("a", "b", "c", "d")


def holds(f, trace, i=0) -> bool:
    """trace, i |= f, by the definition of LTLf semantics."""
    n = len(trace)
    if isinstance(f, LTrue):
        return True
    if isinstance(f, LFalse):
        return False
    if isinstance(f, LAtom):
        return f.name in trace[i]
    if isinstance(f, LNot):
        return not holds(f.arg, trace, i)
    if isinstance(f, LAnd):
        return all(holds(g, trace, i) for g in f.args)
    if isinstance(f, LOr):
        return any(holds(g, trace, i) for g in f.args)
    if isinstance(f, LImplies):
        return not holds(f.left, trace, i) or holds(f.right, trace, i)
    if isinstance(f, LEquiv):
        return holds(f.left, trace, i) == holds(f.right, trace, i)
    if isinstance(f, LNext):
        return i + 1 < n and holds(f.arg, trace, i + 1)
    if isinstance(f, LWeakNext):
        return i + 1 >= n or holds(f.arg, trace, i + 1)
    if isinstance(f, LLast):
        return i == n - 1
    if isinstance(f, LEventually):
        return any(holds(f.arg, trace, j) for j in range(i, n))
    if isinstance(f, LAlways):
        return all(holds(f.arg, trace, j) for j in range(i, n))
    if isinstance(f, LUntil):
        return any(holds(f.right, trace, j) and all(holds(f.left, trace, k) for k in range(i, j))
                   for j in range(i, n))
    if isinstance(f, LRelease):
        return all(holds(f.right, trace, j) or any(holds(f.left, trace, k) for k in range(i, j))
                   for j in range(i, n))
    if isinstance(f, LWeakUntil):
        return (holds(LUntil(f.left, f.right), trace, i)
                or all(holds(f.left, trace, j) for j in range(i, n)))
    raise TypeError(f)


def guard_holds(g, letter) -> bool:
    """Evaluate a guard; fails on anything that is not a propositional guard node."""
    if isinstance(g, LTrue):
        return True
    if isinstance(g, LFalse):
        return False
    if isinstance(g, LAtom):
        return g.name in letter
    if isinstance(g, LNot):
        return not guard_holds(g.arg, letter)
    if isinstance(g, LAnd):
        return all(guard_holds(h, letter) for h in g.args)
    if isinstance(g, LOr):
        return any(guard_holds(h, letter) for h in g.args)
    raise AssertionError(f"guard uses a non-guard node: {g!r}")


@functools.lru_cache(maxsize=None)
def formulas(depth: int, atoms: tuple[str, ...] = ATOMS):
    base = st.one_of(st.sampled_from([LAtom(a) for a in atoms]),
                     st.sampled_from([LTrue(), LFalse(), LLast()]))
    if depth == 0:
        return base
    sub = formulas(depth - 1, atoms)
    unary = st.one_of(*(st.builds(c, sub) for c in (LNot, LNext, LWeakNext, LEventually, LAlways)))
    binary = st.one_of(*(st.builds(c, sub, sub)
                         for c in (LUntil, LRelease, LWeakUntil, LImplies, LEquiv)))
    nary = st.one_of(*(st.builds(c, st.lists(sub, min_size=2, max_size=3).map(tuple))
                       for c in (LAnd, LOr)))
    return st.one_of(base, unary, binary, nary)


def traces(atoms: tuple[str, ...] = ATOMS, max_len: int = 6):
    letter = st.frozensets(st.sampled_from(atoms))
    return st.lists(letter, min_size=1, max_size=max_len)


def letters(atoms):
    for bits in itertools.product((False, True), repeat=len(atoms)):
        yield frozenset(a for a, b in zip(atoms, bits) if b)


def run(dfa, trace) -> bool:
    """Acceptance by following guards with the test's own evaluator."""
    q = dfa.initial
    for letter in trace:
        (q,) = [dst for dst, g in dfa.outgoing(q) if guard_holds(g, letter)]
    return q in dfa.accepting


@given(formulas(5), st.lists(traces(), min_size=1, max_size=8))
def test_dfa_accepts_exactly_the_models(f, ts):
    dfa = ltlf_to_dfa(f)
    for t in ts:
        expected = holds(f, t)
        assert dfa.accepts(t) == expected, (to_text(f), t)
        assert run(dfa, t) == expected


@given(formulas(4, ("a", "b", "c")))
def test_dfa_is_complete_deterministic_and_minimal(f):
    dfa = ltlf_to_dfa(f)
    alphabet = list(letters(dfa.atoms))
    delta = {}
    for q in range(dfa.num_states):
        for letter in alphabet:
            targets = [dst for dst, g in dfa.outgoing(q) if guard_holds(g, letter)]
            assert len(targets) == 1, (to_text(f), q, letter, targets)  # disjoint and covering
            delta[q, letter] = targets[0]
    # every state reachable, numbered in BFS order from 0
    order, seen = [dfa.initial], {dfa.initial}
    for q in order:
        for dst, _ in dfa.outgoing(q):
            if dst not in seen:
                seen.add(dst)
                order.append(dst)
    assert dfa.initial == 0 and len(seen) == dfa.num_states
    # Myhill-Nerode by table filling: no two states accept the same language
    states = range(dfa.num_states)
    distinct = {(p, q) for p in states for q in states
                if (p in dfa.accepting) != (q in dfa.accepting)}
    changed = True
    while changed:
        changed = False
        for p in states:
            for q in states:
                if (p, q) not in distinct and any((delta[p, x], delta[q, x]) in distinct
                                                  for x in alphabet):
                    distinct.add((p, q))
                    changed = True
    for p in states:
        for q in states:
            if p < q:
                assert (p, q) in distinct, f"states {p} and {q} are equivalent in {to_text(f)}"


@given(formulas(5), st.lists(traces(), min_size=1, max_size=8))
def test_simplify_and_nnf_preserve_semantics(f, ts):
    s, n = simplify(f), nnf(f)
    for t in ts:
        assert holds(s, t) == holds(f, t), (to_text(f), to_text(s), t)
        assert holds(n, t) == holds(f, t), (to_text(f), to_text(n), t)


@given(formulas(5))
def test_simplify_is_idempotent_and_round_trips(f):
    s = simplify(f)
    assert simplify(s) == s
    assert parse_ltlf(to_text(s)) == s


@given(formulas(3))
def test_dfa_guards_reparse(f):
    dfa = ltlf_to_dfa(f)
    for (_, _, g), text in zip(dfa.transitions, guard_texts(dfa)):
        assert parse_ltlf(to_text(g)) == g and simplify(g) == g    # canonical
        assert text == to_text(g)          # the exporters' printed guard is the printer's


def _implication_pairs():
    """Pairs of NNF formulas, half of them built so that the first implies the second."""
    sub = formulas(2, ("a", "b", "c")).map(lambda f: simplify(nnf(f)))
    built = st.one_of(
        st.builds(lambda f, h: (f, LUntil(h, f)), sub, sub),
        st.builds(lambda f, h: (LUntil(h, f), LEventually(f)), sub, sub),
        st.builds(lambda f, h: (f, LOr((h, f))), sub, sub),
        st.builds(lambda f, h: (LAlways(f), LRelease(h, f)), sub, sub),
        st.builds(lambda f, h: (LNext(LAnd((f, h))), LWeakNext(f)), sub, sub))
    return st.one_of(st.tuples(sub, sub), built)


@given(_implication_pairs(), st.lists(traces(("a", "b", "c")), min_size=1, max_size=6))
def test_syntactic_implication_is_sound(pair, ts):
    f, g = pair
    if not implies(f, g):
        return
    for t in ts:
        for i in range(len(t)):
            assert not holds(f, t, i) or holds(g, t, i), (to_text(f), to_text(g), t, i)
