"""Topological levels of the undecided states, by the values no choice leaves.

A value ``c`` of a state variable ``x`` is *absorbing* when from every reachable
state with ``x = c`` every outcome of every allowed choice, of either player, keeps
``x = c`` (pick-and-place: an agent at TERM, an object lost). Along a play the set of
absorbing values that hold only grows, so the undecided states where at least ``k``
of them hold form a closed set: their values depend on their own states and on
decided ones only. :func:`levels` splits the undecided states by that count, deepest
first; value iteration solves them in that order, each with the deeper values fixed
(the topological value iteration of Dai, Mausam, Weld, Goldsmith, "Topological Value
Iteration Algorithms", JAIR 2011, with SCCs coarsened to these levels, which cost a
few preimages of single values instead of an SCC decomposition).

Why it pays on pick-and-place: once the human is at TERM the robot plays alone and
its values converge in a few cheap sweeps to a small ADD; iterated together with the
rest, those states kept moving for as long as the human's did, with values that
depended on the whole configuration, and every state's value ADD paid for it.
"""

from __future__ import annotations

import logging

from .context import Context
from .transitions import shape_of

log = logging.getLogger(__name__)


def absorbing_values(ctx: Context, guards, within) -> list[tuple[int, int]]:
    """``(variable, value)`` of every absorbing value (module docstring) that holds
    somewhere in ``within`` but not everywhere there; ``guards`` are the allowed choices."""
    enc, zero = ctx.enc, ctx.enc.zero
    game = ctx.game
    out = []
    for var, variable in enumerate(game.variables):
        if var == game.turn_var or enc.nbits[var] == 0:
            continue
        changers = [(g, a & ctx.reach) for g in ctx.groups if var in shape_of(g)
                    for p in (0, 1) if (a := guards.get((g.index, p))) is not None]
        for c in range(variable.size):
            eq = enc.eq(var, c)
            here = within & eq
            if here == zero or within.and_not(eq) == zero:
                continue
            if all((a & eq).and_not(eff.pre(eq)) == zero
                   for g, a in changers for _, eff in g.outcomes):
                out.append((var, c))
    return out


def levels(ctx: Context, maybe, guards) -> list:
    """``maybe`` split by how many absorbing values hold (:func:`absorbing_values`), the
    most first: every state's successors are in its own part, a later one, or decided.
    One part when nothing absorbs."""
    values = [ctx.enc.eq(var, c) for var, c in absorbing_values(ctx, guards, maybe)]
    if not values:
        return [maybe]
    count = values[0] * 1.0
    for a in values[1:]:
        count = count + a
    parts = [maybe & count.eq(float(k)) for k in range(len(values), -1, -1)]
    parts = [p for p in parts if p != ctx.enc.zero]
    log.info("levels: %d absorbing values, %d levels of the undecided states",
             len(values), len(parts))
    return parts
