"""Property: effect expansion + IR assignment order == PPDDL semantics of the effect tree."""

from fractions import Fraction
from itertools import product

from hypothesis import assume, given, strategies as st

from symsg.errors import SemanticError
from symsg.model.effects import expand_effect
from symsg.model.finite_domain import make_finite_domain
from symsg.model.ground_ast import GAdd, GAnd, GDel, GProb, GWhen, PAtom, PNot, holds
from symsg.model.invariants import MutexGroup
from symsg.model.semantics import apply_outcome

ATOMS = ("(a)", "(b)", "(c)")

conds = st.one_of(st.sampled_from([PAtom(a) for a in ATOMS]),
                  st.sampled_from([PNot(PAtom(a)) for a in ATOMS]))
leaves = st.one_of(st.builds(GAdd, st.sampled_from(ATOMS)), st.builds(GDel, st.sampled_from(ATOMS)))


def _prob(children):
    # at most three branches of at most 1/3: the probabilities never sum above 1
    return st.lists(st.tuples(st.sampled_from([Fraction(1, 10), Fraction(1, 4), Fraction(1, 3)]),
                              children), min_size=1, max_size=3).map(lambda bs: GProb(tuple(bs)))


effects = st.recursive(leaves, lambda ch: st.one_of(
    st.lists(ch, min_size=1, max_size=3).map(lambda xs: GAnd(tuple(xs))),
    st.builds(GWhen, conds, ch),
    _prob(ch)), max_leaves=7)


def reference(e, s):
    """Distribution over (adds, dels) read directly off the tree (conditions in the pre-state)."""
    if isinstance(e, GAdd):
        return [(Fraction(1), {e.atom}, set())]
    if isinstance(e, GDel):
        return [(Fraction(1), set(), {e.atom})]
    if isinstance(e, GWhen):
        return reference(e.effect, s) if holds(e.cond, s) else [(Fraction(1), set(), set())]
    if isinstance(e, GAnd):
        dist = [(Fraction(1), set(), set())]
        for it in e.items:
            dist = [(p * q, a | a2, d | d2) for p, a, d in dist for q, a2, d2 in reference(it, s)]
        return dist
    dist = [(p * q, a, d) for p, b in e.branches for q, a, d in reference(b, s)]
    rest = 1 - sum(p for p, _ in e.branches)
    return dist + ([(rest, set(), set())] if rest > 0 else [])


def successor_dist(pairs):
    out = {}
    for p, s in pairs:
        out[s] = out.get(s, 0) + p
    return {k: v for k, v in out.items() if v > 0}


@given(effects, st.booleans())
def test_expansion_and_assignment_order_match_the_tree(effect, grouped):
    try:
        outcomes = expand_effect(effect)
    except SemanticError:
        assume(False)
    # encode: either three booleans, or (a),(b) as a group with <none> (valid only if at most
    # one of them is ever true: we then restrict to such states and effects)
    groups = [MutexGroup(("(a)", "(b)"), True, "ab")] if grouped else []
    enc = make_finite_domain(ATOMS, groups, frozenset(), 0)
    for bits in product([False, True], repeat=3):
        s = frozenset(a for a, b in zip(ATOMS, bits) if b)
        ref = successor_dist((p, frozenset((s - d) | a)) for p, a, d in reference(effect, s))
        if grouped and (len(s & {"(a)", "(b)"}) > 1 or any(
                len(t & {"(a)", "(b)"}) > 1 for t in ref)):
            continue
        state = enc.initial(s)
        got = []
        for o in outcomes:
            new = apply_outcome(enc.assigns(o.literals), state)
            atoms = frozenset(v.atoms[x] for v, x in zip(enc.variables, new) if v.atoms[x])
            got.append((o.prob, atoms))
        assert successor_dist(got) == ref
