"""Symbolic reachability of the product and model statistics by exact path counting.

Chained and saturating (:func:`reachable`): the image of the reached set under
each effect group in turn (guard, then each outcome's forward substitution), then
one automaton step on the successors' labels (deadlocks loop), the agents' moves
applied to saturation between the other groups. The reachable
game without the automaton is the projection of the reachable product (the
automaton is deterministic and complete, so every play of the game has exactly
one run).

Counts (docs/semantics.md section 1) are sums over the reachable game: choices =
the number of enabled actions per state (a group keeps that count as an
ADD); transitions = per choice, the number of *distinct* successors (outcomes
reaching the same successor are merged), an ADD per group built from the
pairwise "same successor" predicates of its outcomes; a deadlock counts as
one choice and one transition.
"""

from __future__ import annotations

import logging
import time

from symsg.dd.arrays import exact_sum

from .context import Context
from .transitions import batches_by_shape, split_connectors

log = logging.getLogger(__name__)


def _schedule(ctx: Context) -> tuple[list, list]:
    """(connectors, steps): both players' connectors (``transitions.split_connectors``:
    the agents' moves in pick-and-place), and every other group in group order, per
    player, deadlocks last (they loop in the game but still step the automaton)."""
    connectors, steps = [], []
    for p in (0, 1):
        mine = [g for g in ctx.groups if (g.index, p) in ctx.guards and not g.deadlock]
        conn, others = split_connectors(batches_by_shape(mine))
        connectors += [g for b in conn for g in b]
        steps += [g for b in others for g in b]
    return connectors, steps + [g for g in ctx.groups if g.deadlock]


def reachable(ctx: Context):
    """The reachable product states (0/1 ADD); sets ``ctx.reach`` and ``ctx.game_reach``.

    Chained and saturating (the forward analogue of ``qualitative.chained``): each
    group's image of the set as it grows is added at once, and after every group that
    is not a connector the connectors are applied until they add nothing, until a sweep
    adds nothing. Every state added is a successor of one already in, so the result is
    the least fixpoint, as breadth-first search (:func:`reachable_bfs`, kept for tests)
    computes it. The order is what keeps the sets small: a breadth-first frontier, or a
    set that has applied each move once after each step, holds "reached within so many
    moves", a count across every object's position, while saturating the moves (the
    agents walk anywhere between two grasps) leaves only the combinations of the steps
    taken. This is the idea of saturation (Ciardo, Marmorstein, Siminiceanu: "Saturation
    unbound", TACAS 2003), with the connectors as the fast events. With a composed task
    the sets otherwise also count which goals were seen on the way.
    """
    t0 = time.perf_counter()
    enc = ctx.enc
    reach = ctx.initial
    connectors, steps = _schedule(ctx)
    # a group applied to the set as it already was adds nothing: ``seen`` keeps the
    # version of the set each group was last applied to
    version, seen = 0, {}

    def apply(reach, g):
        nonlocal version
        if seen.get(g.index) == version:
            return reach
        seen[g.index] = version
        x = reach & g.guard
        if x == enc.zero:
            return reach
        # a composed automaton steps only the parts the group can move
        new = reach | ctx.step.forward(g.image(x), ctx.back_parts[g.index])
        if new != reach:
            version += 1
        return new

    def saturate(reach):
        while True:
            before = reach
            for g in connectors:
                reach = apply(reach, g)
            if reach == before:
                return reach

    it = 0
    while True:
        it += 1
        ctx.check_time("reach", {"iterations": it})
        before = reach
        reach = saturate(reach)
        for g in steps:
            reach = apply(reach, g)
            if connectors:
                ctx.check_time("reach", {"iterations": it})
                reach = saturate(reach)
        if reach == before:
            break
    _set_reach(ctx, reach)
    log.info("reach: %d sweeps, %d nodes, %.3f s", it, reach.node_count(),
             time.perf_counter() - t0)
    return reach, it


def reachable_bfs(ctx: Context):
    """Breadth-first reachability (frontier based): the reference for tests."""
    t0 = time.perf_counter()
    enc = ctx.enc
    reach = frontier = ctx.initial
    it = 0
    while frontier != enc.zero:
        it += 1
        ctx.check_time("reach", {"iterations": it})
        img = enc.zero
        for g in ctx.groups:
            x = frontier & g.guard
            if x == enc.zero:
                continue
            img = img | g.image(x)
        img = ctx.step.forward(img)
        frontier = img.and_not(reach)
        reach = reach | frontier
    _set_reach(ctx, reach)
    log.info("reach (breadth-first): %d iterations, %d nodes, %.3f s", it, reach.node_count(),
             time.perf_counter() - t0)
    return reach, it


def _set_reach(ctx: Context, reach) -> None:
    enc = ctx.enc
    ctx.reach = reach
    ctx.game_reach = reach.or_abstract(enc.vars(enc.qbits)) if enc.qbits else reach


def counts(ctx: Context) -> dict:
    """states, choices, transitions, deadlocks (game) and product_states, by path counting.

    The sums are exact integers (``arrays.exact_sum``): doubles would round the
    counts of the larger pick-and-place instances, which exceed 2**53 choices.
    """
    enc = ctx.enc
    s = ctx.game_reach
    bits = list(enc.state_bits)
    choices = transitions = deadlocks = 0
    for g in ctx.groups:
        x = s & g.guard
        if x == enc.zero:
            continue
        if g.deadlock:
            deadlocks = exact_sum(x, bits)
            continue
        c = x * g.enabled_count
        choices += exact_sum(c, bits)
        transitions += exact_sum(c * g.distinct_successors(enc), bits)
    return {
        "states": exact_sum(s, bits),
        "choices": choices + deadlocks,
        "transitions": transitions + deadlocks,
        "deadlocks": deadlocks,
        "product_states": exact_sum(ctx.reach, bits + list(enc.qbits)),
    }
