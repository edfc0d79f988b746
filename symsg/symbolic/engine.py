"""The symbolic engine's pipeline: build, reach, Prob0/Prob1, iterate, strategy.

``solve`` and ``model_stats`` implement the engine interface shared with
``symsg.explicit`` (``symsg.api.ENGINES``: the same IR in, the same
:class:`~symsg.model.solution.Result` out). Choices made here:

* The qualitative stage decides the initial state whenever it can: if the
  initial product state is in Prob0 (value 0, or +inf for costs) or in Prob1,
  no numerical iteration runs (``iterations == 0``, ``certified``), as the
  paper's pick-and-place benchmarks are decided there.
* Objective roles: the *reacher* (robot for pmax/rmin, human for pmin/rmax)
  is the player whose almost-sure/positive reachability matters and who
  follows the progress rule in strategies; the *maximiser* maximises the
  number being iterated (probability or cost).
* Expected costs are iterated on the reacher's almost-sure region only, with
  the reacher's choices that leave it masked (the value is +inf elsewhere,
  PRISM's convention; there every choice has Q-value +inf, so the other
  player's strategy is the spoiling one of ``qualitative.almost_sure_strategy``,
  which misses the target with positive probability). A play that never accepts costs +inf, so where that
  region has zero-cost end components (``qualitative.zero_cost_end_components``)
  the least fixpoint is not the value and :func:`iterate_stage` iterates down
  from the cost of the reacher's proper (almost-sure) strategy instead, as the
  explicit engine does.
"""

from __future__ import annotations

import logging
import math
import os
import time
from dataclasses import dataclass, field

from symsg.dd import Manager
from symsg.errors import MemoryLimit, ModelError, ResourceLimit
from symsg.model import ir
from symsg.model.solution import Result, check_objective

from . import iteration, qualitative, reach, strategy, transitions
from .context import Context
from .values import AddValues

log = logging.getLogger(__name__)

DEFAULT_ORDER = "object-major"
ROLES = {  # objective -> (maximiser, reacher, expected cost?)
    "pmax": (ir.ROBOT, ir.ROBOT, False),
    "pmin": (ir.HUMAN, ir.HUMAN, False),
    "rmin": (ir.HUMAN, ir.ROBOT, True),
    "rmax": (ir.ROBOT, ir.HUMAN, True),
}


def default_max_memory() -> int:
    """80% of the machine's physical memory, in bytes."""
    try:
        return int(0.8 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return 8 << 30


def build(game: ir.Game, *, order: str = DEFAULT_ORDER, timeout: float | None = None,
          max_memory: int | None = None, merge: bool = True) -> tuple[Context, dict]:
    """Manager, encoding, effect groups and the reachable product; returns (ctx, time_s).

    ``merge=False`` keeps one group per distinct effect (no
    ``transitions.merge_exclusive``): for tests."""
    try:
        game.validate()
    except ValueError as exc:
        raise ModelError(f"ill-formed game: {exc}") from None
    deadline = None if timeout is None else time.perf_counter() + timeout
    m = Manager(max_memory=default_max_memory() if max_memory is None else max_memory)
    times: dict[str, float] = {}
    t0 = time.perf_counter()
    ctx = Context(m, game, order, deadline, merge=merge)
    times["build"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    reach.reachable(ctx)
    split = transitions.compile_cases(ctx)
    if split:
        log.info("transitions: %d conditional effects split into cases", split)
    times["reach"] = time.perf_counter() - t0
    return ctx, times


def _structure_stats(ctx: Context) -> dict:
    enc = ctx.enc
    rel = sum(e.relation.node_count() for g in ctx.groups for _, e in g.outcomes if not e.simple)
    return {
        "variables": {
            "state_bits": len(enc.state_bits),
            "primed_bits": len(enc.next_bits),
            "automaton_bits": len(enc.qbits),
            "order_name": enc.order_name,
            "order": enc.order_description(),
            "per_variable": {v.name: enc.nbits[i] for i, v in enumerate(ctx.game.variables)},
        },
        "effect_groups": len(ctx.groups) - 1,
        "dd_nodes": {
            "guards": sum(g.guard.node_count() for g in ctx.groups),
            "relations": rel,
            "reach": ctx.reach.node_count(),
        },
    }


def model_stats(game: ir.Game, *, timeout: float | None = None, max_memory: int | None = None,
                order: str = DEFAULT_ORDER) -> dict:
    """Build and explore only: counts of the reachable game and product, DD statistics."""
    ctx, times = build(game, order=order, timeout=timeout, max_memory=max_memory)
    t0 = time.perf_counter()
    out = reach.counts(ctx)
    times["count"] = time.perf_counter() - t0
    out.update(_structure_stats(ctx))
    out["time_s"] = times
    out["manager"] = ctx.m.stats()
    return out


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

    Shared by the symbolic engine (:func:`analyse`) and the hybrid/auto
    pipeline. Phase times are added to ``times``, final DD sizes to ``stages``.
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


def analyse(ctx: Context, guards, objective: str, *, epsilon: float, sound: bool,
            max_iterations: int, times: dict, stages: dict, sweeps: str | None = None) -> dict:
    """Qualitative stage then iteration under ``guards``; values as ADDs on the product.

    ``sweeps`` is the iteration's schedule (``iteration.Sweeps``): chained by default,
    for sound iteration too (its upper iterate sweeps the same batches from above,
    ``iteration.UpperSweeps``). Strategy checks pass ``"jacobi"``: with the robot's
    choice fixed, a loop through a batch that comes once per chained sweep (the robot
    waiting while the human dithers) makes a chained sweep converge no faster than a
    Gauss-Seidel one at several times its cost, and a Gauss-Seidel sweep no faster
    than Jacobi steps."""
    st = stage(ctx, guards, objective, times, stages)
    out = {"maxer": st.maxer, "reacher": st.reacher, "reward": st.reward, "target": st.target,
           "iterations": 0, "certified": True, "sweeps": st.sweeps}
    if st.decided is not None:
        known = decided_known(ctx, st)
        out.update(value=st.decided, lower=st.decided, upper=st.decided, v=st.v_decided,
                   region=st.region_decided,
                   values=AddValues(ctx, st.v_decided, st.v_decided, known, True))
        if st.progress is not None:        # decided 1: Prob1's strategy is the progress one
            out["progress"] = st.progress
        if st.spoil is not None:
            out["spoil"] = st.spoil
        return out
    t0 = time.perf_counter()
    if sweeps is None:
        sweeps = "chained"
    lower, upper, it, cert, v = iterate_stage(ctx, st, st.v0, epsilon=epsilon, sound=sound,
                                              max_iterations=max_iterations, sweeps=sweeps)
    times["iterate"] = times.get("iterate", 0.0) + time.perf_counter() - t0
    stages["value"] = lower.node_count()
    lo, up = ctx.value_at_initial(lower), ctx.value_at_initial(upper)
    out.update(v=v, value=lo if not sound else 0.5 * (lo + up), lower=lo, upper=up,
               iterations=it, certified=cert, region=st.region, guards=st.guards,
               spoil=st.spoil,
               values=AddValues(ctx, lower, upper if sound else lower, ctx.enc.one, cert))
    if not sound:
        out["upper"] = lo
    return out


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
    Probabilities: 1e-9. The wider tolerance there lets the progress rule pick
    slower plans, whose strategy check takes longer for the same strategy value."""
    return max(epsilon, 1e-9) if reward else 1e-9


def _near_optimal_proper(ctx: Context, st: Stage, v, epsilon: float, max_iterations: int,
                         sweeps: str):
    """``(lower iterate, proper strategy, iterations)`` for the cost iteration: plain
    iteration from ``v``, then the reacher's strategy extracted from it with the
    progress rule, if it is proper (acceptance almost sure under it from every
    undecided state); else Prob1's attractor strategy (``Stage.proper``). A near-optimal
    proper strategy's cost is a near-tight upper bound, where the attractor strategy's
    can be far above the value and slow to compute."""
    lower, it, _ = iteration.value_iteration(ctx, st.maybe, v, st.guards, st.maxer, True,
                                             epsilon, max_iterations, sweeps=sweeps)
    choice = strategy.extract(ctx, lower, st.guards, st.maxer, st.reacher, True, st.target,
                              st.fin, tol=strategy_tolerance(True, epsilon))[st.reacher]
    fixed = strategy.restricted_guards(ctx, st.guards, st.reacher, choice)
    sure, _ = qualitative.almost_sure(ctx, fixed, st.reacher, st.target)
    if (st.maybe & ~sure) == ctx.enc.zero:
        return lower, choice, it
    log.info("cost iteration: the greedy strategy is not proper; Prob1's strategy instead")
    return lower, st.proper, it


def iterate_stage(ctx: Context, st: Stage, v, *, epsilon: float, sound: bool,
                  max_iterations: int, sweeps: str = "chained"):
    """The numerical stage from the sub-fixpoint ``v``: ``(lower, upper, iterations,
    certified, values the strategies are extracted from)``, +inf outside Prob1 for costs.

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
            ctx, st.maybe, v, st.guards, st.maxer, proper, epsilon, sound,
            max_iterations - before, sweeps=sweeps)
        it += before
        follow = upper
    elif sound:
        lower, upper, it, cert = iteration.interval_iteration(
            ctx, st.maybe, v, st.guards, st.maxer, epsilon, max_iterations, st.cap,
            sweeps=sweeps)
        follow = lower
    else:
        lower, it, _ = iteration.value_iteration(ctx, st.maybe, v, st.guards, st.maxer,
                                                 st.reward, epsilon, max_iterations,
                                                 sweeps=sweeps)
        upper, cert, follow = lower, False, lower
    if st.reward:
        inf = m.const(math.inf)
        lower, upper, follow = (m.ite(st.fin, x, inf) for x in (lower, upper, follow))
    return lower, upper, it, cert, follow


def check_robot_strategy(ctx: Context, robot_choice, objective: str, epsilon: float,
                         max_iterations: int) -> dict:
    """The value of the game with the robot fixed to ``robot_choice`` (the human's best
    response), by sound iteration: ``{"strategy_value", "strategy_bounds",
    "strategy_certified"}``. A correct optimal strategy's bounds meet the value's."""
    fixed = strategy.restricted_guards(ctx, ctx.guards, ir.ROBOT, robot_choice)
    chk = analyse(ctx, fixed, objective, epsilon=epsilon, sound=True,
                  max_iterations=max_iterations, times={}, stages={})
    return {"strategy_value": chk["value"], "strategy_bounds": [chk["lower"], chk["upper"]],
            "strategy_certified": chk["certified"]}


def solve(game: ir.Game, objective: str = "pmax", *, epsilon: float = 1e-6, sound: bool = False,
          timeout: float | None = None, max_memory: int | None = None,
          max_iterations: int = 1_000_000, order: str = DEFAULT_ORDER,
          check_strategy: bool = False, merge: bool = True) -> Result:
    """Solve the game symbolically for ``objective`` at the initial product state.

    ``order`` picks the variable order (encoding.ORDERS); ``check_strategy``
    re-solves the game with the robot's strategy fixed (:func:`check_robot_strategy`);
    ``merge`` as in :func:`build`.
    """
    objective = check_objective(objective)
    partial: dict = {}
    try:
        ctx, times = build(game, order=order, timeout=timeout, max_memory=max_memory,
                           merge=merge)
        stats = reach.counts(ctx)
        stats.update(_structure_stats(ctx))
        stages = stats["dd_nodes"]
        a = analyse(ctx, ctx.guards, objective, epsilon=epsilon, sound=sound,
                    max_iterations=max_iterations, times=times, stages=stages)
        partial = {"lower": a["lower"], "upper": a["upper"], "iterations": a["iterations"]}
        t0 = time.perf_counter()
        guards = a.get("guards", ctx.guards)
        choice = strategy.extract(ctx, a["v"], guards, a["maxer"], a["reacher"], a["reward"],
                                  a["target"], a["region"],
                                  tol=strategy_tolerance(a["reward"], epsilon),
                                  progress=a.get("progress"), spoil=a.get("spoil"))
        robot = strategy.resolve(ctx, ir.ROBOT, choice[ir.ROBOT])
        human = strategy.resolve(ctx, ir.HUMAN, choice[ir.HUMAN])
        times["strategy"] = time.perf_counter() - t0
        stages["strategy"] = robot.node_count
        if check_strategy:
            t0 = time.perf_counter()
            stats.update(check_robot_strategy(ctx, choice[ir.ROBOT], objective, epsilon,
                                              max_iterations))
            times["check"] = time.perf_counter() - t0
    except ResourceLimit as exc:
        if not exc.partial:
            exc.partial = partial
        if isinstance(exc, MemoryLimit):
            log.info("memory limit: %s", exc)
        raise
    stats["iterations"] = a["iterations"]
    stats["qualitative_sweeps"] = a.get("sweeps", {})
    stats["manager"] = ctx.m.stats()
    stats["decided_by"] = "qualitative" if a["iterations"] == 0 else "iteration"
    log.info("solve %s: value %.6g [%s, %s], %d iterations, times %s", objective, a["value"],
             a["lower"], a["upper"], a["iterations"], {k: round(v, 3) for k, v in times.items()})
    return Result(value=a["value"], lower=a["lower"], upper=a["upper"], objective=objective,
                  engine="symbolic", certified=a["certified"], iterations=a["iterations"],
                  stats=stats, time_s=times, strategy=robot, counter_strategy=human,
                  values=a["values"])
