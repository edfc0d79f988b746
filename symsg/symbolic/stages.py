"""The stages every symbolic solve runs: qualitative (Prob0/Prob1), then numerical.

:func:`stage` is the qualitative stage: it decides the initial state when it can
(:attr:`Stage.decided`) and otherwise says what is left to iterate;
:func:`iterate_stage` is the symbolic numerical stage on what is left. Both are
shared by the symbolic, hybrid and auto engines (``symsg.symbolic.pipeline``) and by
the strategy check (:func:`check_robot_strategy`). Choices made here:

* Objective roles: the *reacher* (robot for pmax/rmin, human for pmin/rmax)
  is the player whose almost-sure/positive reachability matters and who
  follows the progress rule in strategies; the *maximiser* maximises the
  number being iterated (probability or cost).
* Expected costs are iterated on the reacher's almost-sure region only, with
  the reacher's choices that leave it masked (the value is +inf elsewhere,
  PRISM's convention; there every choice has Q-value +inf, so the other
  player's strategy is the spoiling one of ``qualitative.almost_sure_strategy``,
  which misses the target with positive probability). A play that never accepts
  costs +inf, so where that region has zero-cost end components
  (``qualitative.zero_cost_end_components``) the least fixpoint is not the value
  and :func:`iterate_stage` iterates down from the cost of the reacher's proper
  (almost-sure) strategy instead, as the explicit engine does.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field

from symsg.model import ir
from symsg.model.solution import Bounds

from . import iteration, qualitative, strategy
from .context import Context

log = logging.getLogger(__name__)

ROLES = {  # objective -> (maximiser, reacher, expected cost?)
    "pmax": (ir.ROBOT, ir.ROBOT, False),
    "pmin": (ir.HUMAN, ir.HUMAN, False),
    "rmin": (ir.HUMAN, ir.ROBOT, True),
    "rmax": (ir.ROBOT, ir.HUMAN, True),
}

@dataclass
class Iterated:
    """The numerical stage's iterates (ADDs on the product) and the values strategies follow."""

    lower: object
    upper: object
    follow: object
    iterations: int
    certified: bool

    def bounds(self, ctx: Context, sound: bool, done: int = 0) -> Bounds:
        """The iterates at the initial state; ``done`` iterations ran before this stage."""
        lo = ctx.value_at_initial(self.lower)
        up = ctx.value_at_initial(self.upper) if sound else lo
        return Bounds(lo, up, self.iterations + done, self.certified)


@dataclass
class Stage:
    """What the qualitative stage decided, and what is left to iterate (:func:`stage`)."""

    objective: str
    maxer: int
    reacher: int
    reward: bool
    target: object
    attr: object
    fin: object | None
    decided: float | None            # value at the initial state when decided, else None
    maybe: object | None = None      # 0/1 ADD of the undecided product states
    guards: dict | None = None       # guards for the iteration (reacher masked for costs)
    v0: object | None = None         # initial iterate (ADD)
    cap: float | None = None
    region: object | None = None     # where the iterated values are meaningful
    v_decided: object | None = None  # values of the decided part (for symbolic strategies)
    region_decided: object | None = None
    progress: object | None = None   # Prob1's almost-sure strategy on region_decided (probabilities)
    proper: object | None = None     # costs: the reacher's almost-sure strategy on fin (proper)
    spoil: object | None = None      # costs: the other player's spoiling strategy outside fin
    zero_ec: object | None = None    # costs: states of zero-cost end components in maybe
    sweeps: dict = field(default_factory=dict)   # chained sweeps of Prob0 / Prob1


def stage(ctx: Context, guards, objective: str, times: dict, stages: dict) -> Stage:
    """Prob0, then Prob1, for the objective's reacher under ``guards``; what remains.

    Phase times are added to ``times``, final DD sizes to ``stages``.
    """
    m, enc = ctx.m, ctx.enc
    maxer, reacher, reward = ROLES[objective]
    target = ctx.reach & ctx.accepting
    s0 = ctx.initial

    def timed(phase, fn, *args, **kw):
        t0 = time.perf_counter()
        r = fn(*args, **kw)
        times[phase] = times.get(phase, 0.0) + time.perf_counter() - t0
        return r

    attr, sweeps0 = timed("prob0", qualitative.attractor, ctx, guards, reacher, target)
    stages["prob0"] = attr.node_count()
    half = m.const(0.5)
    st = Stage(objective, maxer, reacher, reward, target, attr, None, None,
               sweeps={"prob0": sweeps0})
    if not reward and (s0 & attr) == enc.zero:
        st.decided = 0.0
        st.v_decided = m.ite(target, 1.0, m.ite(attr, half, 0.0))
        st.region_decided = enc.zero
        return st
    fin, sweeps1, progress, spoil = timed("prob1", qualitative.almost_sure_strategy, ctx,
                                          guards, reacher, target, start=attr, spoil=reward)
    stages["prob1"] = fin.node_count()
    st.sweeps["prob1"] = sweeps1
    st.fin = fin
    in_fin = (s0 & fin) != enc.zero
    if not reward:
        st.v_decided = m.ite(fin, 1.0, m.ite(attr, half, 0.0))
        st.region_decided = fin
        st.progress = progress
        if in_fin:
            # the almost-sure attractor strategy of Prob1 is the progress strategy
            st.decided = 1.0
            return st
        st.maybe = attr & ~fin
        st.v0 = m.ite(fin, 1.0, 0.0)
        st.guards, st.cap, st.region = guards, 1.0, attr
        return st
    st.v_decided = m.ite(fin, 0.0, m.const(math.inf))
    st.region_decided = enc.zero
    st.spoil = spoil
    if not in_fin:
        st.decided = math.inf
        return st
    st.maybe = fin & ~target
    st.v0 = enc.zero * 1.0
    stay = ctx.step.back(fin)
    its = dict(guards)
    for g in ctx.groups:
        key = (g.index, reacher)
        if key in its:
            sel = its[key] & g.all(stay)
            if sel == enc.zero:
                del its[key]
            else:
                its[key] = sel
    st.guards, st.cap, st.region = its, None, fin
    st.proper = progress
    st.zero_ec = timed("prob1", qualitative.zero_cost_end_components, ctx, its, st.maybe)
    stages["zero_cost_ec"] = st.zero_ec.node_count()
    return st


def decided_known(ctx: Context, st: Stage):
    """Where ``st.v_decided`` is a state's exact value when the initial state was decided:
    outside the Prob0 attractor (probabilities) or the almost-sure region (costs) and on the
    target, and on the Prob1 region when it was computed; elsewhere it only guides the
    strategy."""
    if st.reward:
        return ~st.fin | st.target
    sure = st.fin if st.fin is not None else st.target
    return ~st.attr | sure


def strategy_tolerance(reward: bool, epsilon: float) -> float:
    """How far from the best Q-value a choice may be and still count as optimal.

    Costs: ``max(epsilon, 1e-9)`` (relative), as the explicit engine, so that a proper
    choice tied with a free cycle's (iterated from above) is not lost to rounding.
    Probabilities: ``max(epsilon / 10, 1e-9)``. The iterate strategies follow is within
    the certified gap of the value, not within 1e-9: a tolerance far below the gap keeps
    an arbitrary subset of the optimal choices, whose sets are large ADDs (and so is the
    progress attractor over them); a tolerance of the gap lets the progress rule pick
    slower plans, whose strategy check takes longer for the same strategy value."""
    return max(epsilon, 1e-9) if reward else max(epsilon / 10, 1e-9)


def _near_optimal_proper(ctx: Context, st: Stage, v, epsilon: float, max_iterations: int,
                         sweeps: str):
    """``(lower iterate, proper strategy, iterations)`` for the cost iteration: plain
    iteration from ``v``, then the reacher's strategy extracted from it with the
    progress rule, if it is proper (acceptance almost sure under it from every
    undecided state); else Prob1's attractor strategy (``Stage.proper``). A near-optimal
    proper strategy's cost is a near-tight upper bound, where the attractor strategy's
    can be far above the value and slow to compute."""
    lower, it, _ = iteration.value_iteration(ctx, st, v, epsilon, max_iterations,
                                             sweeps=sweeps)
    choice = strategy.extract(ctx, st, lower, st.guards, st.fin,
                              tol=strategy_tolerance(True, epsilon))[st.reacher]
    fixed = strategy.restricted_guards(ctx, st.guards, st.reacher, choice)
    sure, _ = qualitative.almost_sure(ctx, fixed, st.reacher, st.target)
    if (st.maybe & ~sure) == ctx.enc.zero:
        return lower, choice, it
    log.info("cost iteration: the greedy strategy is not proper; Prob1's strategy instead")
    return lower, st.proper, it


def iterate_stage(ctx: Context, st: Stage, v, *, epsilon: float, sound: bool,
                  max_iterations: int, sweeps: str = "chained") -> Iterated:
    """The numerical stage from the sub-fixpoint ``v``: both iterates and the values the
    strategies are extracted from (:class:`Iterated`), +inf outside Prob1 for costs.

    Probabilities, sound: interval iteration with deflation
    (:func:`iteration.interval_iteration`). Expected costs, sound or with zero-cost end
    components in the undecided region (``Stage.zero_ec``): iteration down from the
    reacher's proper strategy (:func:`iteration.proper_cost_iteration`), the explicit
    engine's algorithm; from below, iteration would approach the least fixpoint, which
    lets the reacher idle in a zero-cost cycle for free (a play that never accepts costs
    +inf: docs/semantics.md 4). Strategies then follow the upper iterate, the one
    that converges to the value.
    """
    m = ctx.m
    zero_ec = st.reward and st.zero_ec is not None and st.zero_ec != ctx.enc.zero
    if zero_ec:
        log.info("zero-cost end components (%d states): iterating down from a proper strategy",
                 round(st.zero_ec.count_minterms(len(ctx.enc.state_bits) + len(ctx.enc.qbits))))
    if st.reward and (sound or zero_ec):
        v, proper, before = _near_optimal_proper(ctx, st, v, epsilon, max_iterations, sweeps)
        lower, upper, it, cert = iteration.proper_cost_iteration(
            ctx, st, v, proper, epsilon, sound, max_iterations - before, sweeps=sweeps)
        it += before
        follow = upper
    elif sound:
        lower, upper, it, cert = iteration.interval_iteration(
            ctx, st, v, epsilon, max_iterations, st.cap, sweeps=sweeps)
        follow = lower
    elif not st.reward:
        lower, it, _ = iteration.levelled_value_iteration(ctx, st, v, epsilon,
                                                          max_iterations, sweeps=sweeps)
        upper, cert, follow = lower, False, lower
    else:
        lower, it, _ = iteration.value_iteration(ctx, st, v, epsilon, max_iterations,
                                                 sweeps=sweeps)
        upper, cert, follow = lower, False, lower
    if st.reward:
        inf = m.const(math.inf)
        lower, upper, follow = (m.ite(st.fin, x, inf) for x in (lower, upper, follow))
    return Iterated(lower, upper, follow, it, cert)


def check_robot_strategy(ctx: Context, robot_choice, objective: str, epsilon: float,
                         max_iterations: int) -> dict:
    """The value of the game with the robot fixed to ``robot_choice`` (the human's best
    response), by sound iteration: ``{"strategy_value", "strategy_bounds",
    "strategy_certified"}``. A correct optimal strategy's bounds meet the value's."""
    fixed = strategy.restricted_guards(ctx, ctx.guards, ir.ROBOT, robot_choice)
    st = stage(ctx, fixed, objective, {}, {})
    if st.decided is not None:
        b = Bounds.exact(st.decided)
    else:
        b = iterate_stage(ctx, st, st.v0, epsilon=epsilon, sound=True,
                          max_iterations=max_iterations).bounds(ctx, True)
    return b.as_strategy_check()
