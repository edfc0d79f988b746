"""Property tests of the LTLf -> DFA construction and of the simplifier.

The reference is ``ltlf_oracle.holds``: the textbook recursive semantics of
LTLf on non-empty finite traces, independent of the library.
"""

from __future__ import annotations

import random

from hypothesis import given
from hypothesis import strategies as st

from ltlf_oracle import formulas, guard_holds, holds, letters, run, traces
from symsg.logic.dfa import ltlf_to_dfa
from symsg.logic.dfa_export import guard_texts
from symsg.logic.ltlf_ast import LAlways, LAnd, LEventually, LNext, LOr, LRelease, LUntil, LWeakNext
from symsg.logic.ltlf_parser import parse_ltlf
from symsg.logic.printer import to_text
from symsg.logic.progression import implies
from symsg.logic.simplify import nnf, simplify


@given(formulas(5), st.lists(traces(), min_size=1, max_size=8))
def test_dfa_accepts_exactly_the_models(f, ts):
    dfa = ltlf_to_dfa(f)
    for t in ts:
        expected = holds(f, t)
        assert dfa.accepts(t) == expected, (to_text(f), t)
        assert run(dfa, t) == expected


@given(formulas(4, ("a", "b", "c")))
def test_dfa_is_complete_deterministic_and_minimal(f):
    check_complete_and_minimal(f)


def check_complete_and_minimal(f):
    """ltlf_to_dfa(f) is complete, deterministic, reachable in BFS order and minimal."""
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


def _distributed(sub):
    """``G``/``X``/``WX`` over a conjunction, ``F``/``X``/``WX`` over a disjunction,
    nested: the shapes that junction_parts splits."""
    conj = st.lists(sub, min_size=2, max_size=3).map(lambda xs: LAnd(tuple(xs)))
    disj = st.lists(sub, min_size=2, max_size=3).map(lambda xs: LOr(tuple(xs)))
    over_and = st.one_of(*(conj.map(c) for c in (LAlways, LNext, LWeakNext)))
    over_or = st.one_of(*(disj.map(c) for c in (LEventually, LNext, LWeakNext)))
    return st.one_of(over_and, over_or)


_SPLITTABLE = st.recursive(formulas(1, ("a", "b", "c")), _distributed, max_leaves=6)


@given(_SPLITTABLE, st.lists(traces(("a", "b", "c")), min_size=1, max_size=8))
def test_junction_parts_mean_the_formula(f, ts):
    from symsg.logic.dfa import junction_parts
    for conjunction, junction in ((True, LAnd), (False, LOr)):
        parts = junction_parts(f, conjunction)
        whole = parts[0] if len(parts) == 1 else junction(tuple(parts))
        for t in ts:
            assert holds(whole, t) == holds(f, t), (to_text(f), conjunction, t)


@given(_SPLITTABLE, st.lists(traces(("a", "b", "c")), min_size=1, max_size=8))
def test_split_formulas_give_the_minimal_dfa_of_their_models(f, ts):
    dfa = ltlf_to_dfa(f)
    for t in ts:
        assert dfa.accepts(t) == holds(f, t), (to_text(f), t)
    check_complete_and_minimal(f)



def test_pairwise_equality_guard_prints_in_linear_size():
    """``F`` of "every ai equals bi": its guard's sum of products has 2^n cubes, its diagram
    3n nodes; factored at the dominators it prints as n two-cube sums."""
    n = 12
    pairs = [(f"a{i}", f"b{i}") for i in range(n)]
    f = parse_ltlf("F (" + " & ".join(f"({a} <-> {b})" for a, b in pairs) + ")")
    dfa = ltlf_to_dfa(f)
    assert max(len(t) for t in guard_texts(dfa)) < 40 * n
    rng = random.Random(7)
    for _ in range(200):
        trace = []
        for _ in range(rng.randint(1, 3)):
            letter = set()
            for a, b in pairs:
                x = rng.random() < 0.5
                y = x if rng.random() < 0.97 else not x
                letter |= {a} if x else set()
                letter |= {b} if y else set()
            trace.append(frozenset(letter))
        assert dfa.accepts(trace) == holds(f, trace)
        assert run(dfa, trace) == holds(f, trace)
