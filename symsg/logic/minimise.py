"""Minimisation and products of DFAs given by letter diagrams (:mod:`symsg.logic.diagrams`).

``minimise`` is Moore's partition refinement: start from {accepting,
rejecting} and split blocks until stable; two states stay together while
their transition functions, with every target renamed to its block, are the
same. That renamed function is a letter diagram, hash-consed, so the
signature of a state is one node id and a round costs one look-up per
diagram node; no letter is ever enumerated. On a complete DFA whose states
are all reachable, the stable partition is the Myhill-Nerode equivalence, so
the quotient is the minimal DFA (Moore, "Gedanken-experiments on sequential
machines", 1956).

``product`` is the synchronous product of two DFAs over one table
(acceptance: both, or either). A conjunction's minimal DFA is built as the
minimised product of its conjuncts' minimal DFAs, one conjunct at a time, so
an intermediate automaton is never larger than the product of two minimal
ones (``G F a1 & ... & G F an`` stays at three states; progression of the
whole formula would visit 2^n).
"""

from __future__ import annotations

import logging

from symsg.logic.diagrams import LetterAutomaton

log = logging.getLogger(__name__)


def minimise(aut: LetterAutomaton) -> LetterAutomaton:
    """The minimal DFA equivalent to ``aut`` (complete, all states reachable from 0)."""
    d = aut.diagrams
    n = aut.num_states
    block = [1 if acc else 0 for acc in aut.accepting]
    count = len(set(block))
    rounds = 0
    while True:
        rounds += 1
        memo: dict[int, int] = {}
        rename = block.__getitem__
        numbering: dict[tuple[int, int], int] = {}
        block = [numbering.setdefault((block[s], d.relabel(aut.delta[s], rename, memo)),
                                      len(numbering)) for s in range(n)]
        if len(numbering) == count:
            break
        count = len(numbering)
    # quotient, renumbered in the order the targets are first met from the initial block
    rep: dict[int, int] = {}
    for s in range(n):
        rep.setdefault(block[s], s)
    order = [block[0]]
    new_index = {block[0]: 0}

    def renumber(t: int) -> int:
        b = block[t]
        j = new_index.get(b)
        if j is None:
            j = new_index[b] = len(order)
            order.append(b)
        return j

    memo = {}
    delta: list[int] = []
    i = 0
    while i < len(order):
        delta.append(d.relabel(aut.delta[rep[order[i]]], renumber, memo))
        i += 1
    accepting = [aut.accepting[rep[b]] for b in order]
    log.info("minimise: %d -> %d states in %d rounds", n, len(order), rounds)
    return LetterAutomaton(d, aut.atoms, delta, accepting)


def product(a: LetterAutomaton, b: LetterAutomaton, conjunction: bool = True
            ) -> LetterAutomaton:
    """The reachable synchronous product of ``a`` and ``b`` (one diagram table and atoms)."""
    d = a.diagrams
    index = {(0, 0): 0}
    pairs = [(0, 0)]

    def pair(t: int, u: int) -> int:
        j = index.get((t, u))
        if j is None:
            j = index[(t, u)] = len(pairs)
            pairs.append((t, u))
        return j

    memo: dict[tuple[int, int], int] = {}
    delta: list[int] = []
    i = 0
    while i < len(pairs):
        p, q = pairs[i]
        delta.append(d.product(a.delta[p], b.delta[q], pair, memo))
        i += 1
    if conjunction:
        accepting = [a.accepting[p] and b.accepting[q] for p, q in pairs]
    else:
        accepting = [a.accepting[p] or b.accepting[q] for p, q in pairs]
    log.info("product: %d x %d -> %d states", a.num_states, b.num_states, len(pairs))
    return LetterAutomaton(d, a.atoms, delta, accepting)
