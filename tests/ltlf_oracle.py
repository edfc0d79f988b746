"""The tests' LTLf oracle: the textbook semantics, and random formulas and traces.

``holds`` is the recursive semantics of LTLf on non-empty finite traces (De
Giacomo & Vardi 2013), written independently of the library (no progression,
no automata); ``guard_holds`` evaluates a DFA guard and fails on anything that
is not propositional; ``run`` follows a DFA with it. ``formulas`` and
``traces`` are hypothesis strategies over a few atoms.
"""

from __future__ import annotations

import functools
import itertools

from hypothesis import strategies as st

from symsg.logic.ltlf_ast import (LAlways, LAnd, LAtom, LEquiv, LEventually, LFalse, LImplies,
                                  LLast, LNext, LNot, LOr, LRelease, LTrue, LUntil, LWeakNext,
                                  LWeakUntil)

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
