"""Minimisation and products of DFAs given by letter diagrams (:mod:`symsg.logic.diagrams`).

``minimise`` is Moore's partition refinement: start from {accepting,
rejecting} and split blocks until stable; two states stay together while
their transition functions, with every target renamed to its block, are the
same. That renamed function is a letter diagram, hash-consed, so the
signature of a state is one node id and costs one look-up per diagram node;
no letter is ever enumerated. A round renames only the diagrams of states
with a target that changed block in the round before (the others' signatures
stand), so the rounds after the first cost what the splits touch. The
predecessors come from one walk of each state's diagram (a walk per state
costs about one renaming; target sets merged over shared nodes cost more
when states have many targets). On a complete DFA whose states
are all reachable, the stable partition is the Myhill-Nerode equivalence, so
the quotient is the minimal DFA (Moore, "Gedanken-experiments on sequential
machines", 1956).

``product`` is the synchronous product of two DFAs over one table
(acceptance: both, or either). A conjunction's minimal DFA is built as the
minimised product of its conjuncts' minimal DFAs, two at a time
(:func:`symsg.logic.dfa.fold`), so an intermediate automaton is never larger
than the product of two minimal ones (``G F a1 & ... & G F an`` stays at three states; progression of the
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
    # a block keeps its number while it splits (its first part does), so that only the
    # predecessors of states that changed block need a new signature in the next round
    preds: list[list[int]] = [[] for _ in range(n)]
    for s in range(n):
        for t in d.targets(aut.delta[s]):
            preds[t].append(s)
    signature = [0] * n
    dirty = range(n)
    rounds = 0
    while dirty:
        rounds += 1
        memo: dict[int, int] = {}
        rename = block.__getitem__
        for s in dirty:
            signature[s] = d.relabel(aut.delta[s], rename, memo)
        number: dict[tuple[int, int], int] = {}
        kept: set[int] = set()
        moved = []
        fresh = max(block) + 1
        for s in range(n):
            key = (block[s], signature[s])
            b = number.get(key)
            if b is None:
                if block[s] in kept:
                    b = fresh
                    fresh += 1
                else:
                    b = block[s]
                    kept.add(b)
                number[key] = b
            if b != block[s]:
                moved.append(s)
        for s in moved:
            block[s] = number[(block[s], signature[s])]
        dirty = sorted({p for t in moved for p in preds[t]})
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
