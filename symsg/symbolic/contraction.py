"""Upper bounds from the lower iterate alone, on a level that every play leaves.

Let ``L`` be a set of undecided states whose successors outside ``L`` have fixed
values (decided states, and deeper levels at their upper bounds), and let ``B`` be the
Bellman operator on ``L``. Suppose that from every state of ``L``, whatever both
players do, the play leaves ``L`` within ``n`` steps with probability at least
``q > 0`` (:func:`exit_bound`). Then ``B^n`` is a contraction on ``L`` in the sup norm
with factor ``1 - q``: ``B^n(x)(s)`` is the value of the ``n``-step game that ends in
``x`` where it is still in ``L``, and for each pair of strategies two such games differ
by at most the probability of staying times ``max_L |x - y|`` (the max-min of two
functions of the strategies differs by at most their largest difference). For the
fixed point ``v`` and any ``x``, ``|v - x| <= |v - B^n x| + |B^n x - x|
<= (1 - q) |v - x| + |B^n x - x|``, so

    ``v <= B^n(x) + (1 - q) / q * max_L |B^n(x) - x|``      (on ``L``),

an upper bound from ``n`` Jacobi steps of any iterate: no upper iteration and no
deflation (there are no end components in ``L``). :func:`contraction_upper` computes it
from the lower iterate once that has nearly converged.

Why: pick-and-place with a human who quits with 5% at every step has ``n = 2`` (a
move of the robot, an answer of the human), ``q = 0.05`` on the states where the human
plays on. Iterated from 1 there, the upper bound's ADD grows far beyond the lower's
(the transient's regions of equal value carve the state space); from the converged
lower iterate it has the lower's size. The factor ``(1 - q) / q`` asks the lower
iterate to be converged to ``q`` times the target gap, a few more lower sweeps.
"""

from __future__ import annotations

import logging

from .context import Context
from .qvalues import bellman, extremum, player_classes

log = logging.getLogger(__name__)

#: the longest horizon :func:`exit_bound` tries
MAX_EXIT_STEPS = 8
#: floating-point slack added to the bound: the Jacobi steps round each sum
FLOAT_SLACK = 1e-12


def exit_bound(ctx: Context, within, guards, max_steps: int = MAX_EXIT_STEPS):
    """``(n, q)``: the least ``n <= max_steps`` for which every play from ``within``
    leaves it within ``n`` steps with probability ``q > 0`` at least, whatever both
    players do (choices from ``guards``); ``(0, 0.0)`` when there is none. ``p_k``, the
    least probability of leaving within ``k`` steps, is a Bellman iteration where both
    players minimise: 1 outside ``within``, ``p_0 = 0`` on it. ``(0, 0.0)`` for an
    empty ``within``."""
    m = ctx.m
    if within == ctx.enc.zero:
        return 0, 0.0
    classes = [player_classes(ctx, guards, p) for p in (0, 1)]
    p = m.ite(within, m.const(0.0), m.const(1.0))
    stay = within            # where both players can keep the play in ``within`` so far
    for n in range(1, max_steps + 1):
        u = ctx.step.back(p)
        mins = [extremum(m, classes[pl], u, False, False) for pl in (0, 1)]
        mins = [m.const(1.0) if x is None else x for x in mins]
        p = m.ite(within, m.ite(ctx.turn_is(0), mins[0], mins[1]), m.const(1.0))
        q = min(p.leaves())
        if q > 0.0:
            log.info("levels: every play leaves the level within %d steps with "
                     "probability >= %.4g", n, q)
            return n, q
        # the states that can stay k steps shrink with k; once they stop, they stay forever
        new_stay = within.and_not(p.gt(0.0))
        if new_stay == stay:
            break
        stay = new_stay
    return 0, 0.0


def contraction_upper(ctx: Context, within, guards, maxer: int, lower, upper, n: int,
                      q: float):
    """The bound of the module docstring from ``x`` = ``lower`` on ``within`` (and
    ``upper`` elsewhere, the successors' upper bounds): ``upper`` lowered to it on
    ``within``. Returns ``(bound, D)`` with ``D = max |B^n(x) - x|`` on ``within``."""
    m = ctx.m
    x = m.ite(within, lower, upper)
    y = x
    for _ in range(n):
        y = m.ite(within, bellman(ctx, y, guards, maxer, False), upper)
    diff = m.ite(within, y - x, m.const(0.0)).leaves()
    d = max(max(diff), -min(diff)) + FLOAT_SLACK
    bound = m.ite(within, (y + d * (1.0 - q) / q).min(upper), upper)
    return bound, d
