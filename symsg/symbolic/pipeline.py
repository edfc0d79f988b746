"""One solve pipeline for the engines that start symbolically: symbolic, hybrid and auto.

A :class:`Pipeline` builds the symbolic model (:func:`~symsg.symbolic.product.build`)
and runs the qualitative stage (:func:`~symsg.symbolic.stages.stage`); then
:meth:`Pipeline.finish` runs, in this order and once for every engine, a numeric
stage, the strategies of both players, the optional strategy check and the
:class:`~symsg.model.solution.Result`. What differs between engines is only the
:class:`Finish` it is given:

* :class:`Decided`: the initial state is decided by Prob0/Prob1; no iteration,
  symbolic strategies (the paper's pick-and-place benchmarks end here);
* :class:`SymbolicIteration`: ADD iteration on the undecided states
  (``stages.iterate_stage``), symbolic strategies;
* the hybrid engine's explicit iteration on the enumerated undecided states
  (:mod:`symsg.hybrid`).

A finish's ``iterate`` returns the :class:`~symsg.symbolic.stages.Bounds` at the
initial state, ``values`` every state's (``Result.values``), ``strategies`` the
robot's and the human's strategy and the robot's choice in the form its ``check``
takes.
"""

from __future__ import annotations

import logging
import time
from contextlib import contextmanager
from typing import Protocol

from symsg.errors import MemoryLimit, ResourceLimit
from symsg.model import ir
from symsg.model.solution import Bounds, Result, SolveOptions, StateValues, check_objective

from . import iteration, reach, strategy
from .product import DEFAULT_ORDER, build, structure_stats
from .stages import (Stage, check_robot_strategy, decided_known, iterate_stage, stage,
                     strategy_tolerance)
from .values import AddValues

log = logging.getLogger(__name__)


class Finish(Protocol):
    """The part of a solve after the qualitative stage that differs between engines."""

    def iterate(self, pipe: "Pipeline", st: Stage) -> Bounds: ...

    def values(self, pipe: "Pipeline", st: Stage) -> StateValues:
        """Every product state's values after ``iterate`` (``Result.values``)."""

    def strategies(self, pipe: "Pipeline", st: Stage) -> tuple[object, object, object]:
        """``(robot strategy, human strategy, robot's choice for check)``."""

    def check(self, pipe: "Pipeline", st: Stage, robot_choice) -> dict:
        """``strategy_value``, ``strategy_bounds``, ``strategy_certified``."""


class Pipeline:
    """One solve: the symbolic model, the options, phase times, statistics and limits.

    ``partial`` holds the bounds reached so far, for the
    :class:`~symsg.errors.ResourceLimit` raised when a limit is hit.
    """

    def __init__(self, game: ir.Game, objective: str, options: SolveOptions, *,
                 order: str = DEFAULT_ORDER, merge: bool = True):
        self.game = game
        self.objective = check_objective(objective)
        self.options = options
        self.deadline = None if options.timeout is None else time.monotonic() + options.timeout
        self.ctx, self.times = build(game, order=order, timeout=options.timeout,
                                     max_memory=options.max_memory, merge=merge)
        self.stats = reach.counts(self.ctx)
        self.stats.update(structure_stats(self.ctx))
        self.stages = self.stats["dd_nodes"]
        self.partial: dict = {}
        self._sweep = None            # symbolic_iterate's iteration.Sweeps, built on first use
        #: sweeps and seconds symbolic_iterate spent on the deeper levels before its first
        #: measured sweep
        self.level_sweeps = 0
        self.level_seconds = 0.0

    @contextmanager
    def bounds_on_limit(self):
        """A :class:`~symsg.errors.ResourceLimit` raised inside carries the bounds reached
        (``partial``) when it has none of its own."""
        try:
            yield
        except ResourceLimit as exc:
            if not exc.partial:
                exc.partial = self.partial
            if isinstance(exc, MemoryLimit):
                log.info("memory limit: %s", exc)
            raise

    def add_time(self, phase: str, t0: float) -> None:
        """Charge the time since ``t0`` (``time.perf_counter``) to ``phase``."""
        self.times[phase] = self.times.get(phase, 0.0) + time.perf_counter() - t0

    def qualitative(self, accepting_decides: bool = False) -> Stage:
        """Prob0 then Prob1 for the objective's reacher (:func:`stages.stage`).

        ``accepting_decides``: an expected cost is decided (0) when the initial state
        accepts, so that nothing is enumerated (the hybrid engines); the symbolic
        engine iterates then, and its strategies follow the iterated values."""
        st = stage(self.ctx, self.ctx.guards, self.objective, self.times, self.stages)
        accepting_now = (self.ctx.initial & st.target) != self.ctx.enc.zero
        if accepting_decides and st.reward and st.decided is None and accepting_now:
            st.decided = 0.0
        return st

    def maybe_count(self, st: Stage) -> int:
        """How many product states the qualitative stage left undecided."""
        enc = self.ctx.enc
        return int(round(st.maybe.count_minterms(len(enc.state_bits) + len(enc.qbits))))

    def symbolic_iterate(self, st: Stage, v, iterations: int):
        """Plain symbolic iteration from ``v`` for at most ``iterations`` sweeps (the
        chained sweeps the symbolic engine runs) of the initial state's level: returns
        (value ADD, sweeps done, converged, node count per sweep). The first call solves
        the deeper levels first (``iteration.deeper_levels_first``, the order of the
        engine's iteration), their sweeps counted in :attr:`level_sweeps`."""
        ctx = self.ctx
        t0 = time.perf_counter()
        if self._sweep is None:
            v, self.level_sweeps, self._sweep = iteration.deeper_levels_first(
                ctx, st, v, self.options.epsilon, self.options.max_iterations)
            self.level_seconds = time.perf_counter() - t0
        nodes: list[int] = []
        done = 0
        converged = False
        while done < iterations:
            done += 1
            ctx.check_time("iterate", {"lower": ctx.value_at_initial(v), "iterations": done})
            new = self._sweep(v)
            nodes.append(new.node_count())
            if new.equal_sup_norm(v, self.options.epsilon):
                v, converged = new, True
                break
            iteration.refine_grid(ctx, self._sweep, v, new)   # approximate, as the engine's
            v = new
        self.add_time("iterate", t0)
        return v, done, converged, nodes

    def symbolic_strategies(self, st: Stage, v, guards, region, progress=None):
        """Both players' symbolic strategies from the values ``v`` (progress rule for the
        reacher inside ``region``): ``(robot, human, choice ADDs by player)``."""
        ctx = self.ctx
        choice = strategy.extract(ctx, st, v, guards, region,
                                  tol=strategy_tolerance(st.reward, self.options.epsilon),
                                  progress=progress)
        robot = strategy.resolve(ctx, ir.ROBOT, choice[ir.ROBOT])
        human = strategy.resolve(ctx, ir.HUMAN, choice[ir.HUMAN])
        self.stages["strategy"] = robot.node_count
        return robot, human, choice

    def finish(self, engine: str, st: Stage, how: Finish) -> Result:
        """The numeric stage, strategies, check and result, as ``how`` does them."""
        o = self.options
        b = how.iterate(self, st)
        self.partial = {"lower": b.lower, "upper": b.upper, "iterations": b.iterations}
        t0 = time.perf_counter()
        robot, human, robot_choice = how.strategies(self, st)
        self.times["strategy"] = time.perf_counter() - t0
        if o.check_strategy:
            t0 = time.perf_counter()
            self.stats.update(how.check(self, st, robot_choice))
            self.add_time("check", t0)
        self.stats["iterations"] = b.iterations
        self.stats["qualitative_sweeps"] = st.sweeps
        self.stats["manager"] = self.ctx.m.stats()
        self.stats["decided_by"] = "qualitative" if b.iterations == 0 else "iteration"
        log.info("%s %s: value %.6g [%s, %s], %d iterations, times %s", engine, self.objective,
                 b.value, b.lower, b.upper, b.iterations,
                 {k: round(v, 3) for k, v in self.times.items()})
        return Result(value=b.value, lower=b.lower, upper=b.upper, objective=self.objective,
                      engine=engine, certified=b.certified, iterations=b.iterations,
                      stats=self.stats, time_s=self.times, strategy=robot,
                      counter_strategy=human, values=how.values(self, st))


class _SymbolicCheck:
    def check(self, pipe: Pipeline, st: Stage, robot_choice) -> dict:
        """The game re-solved symbolically with the robot fixed to its choice ADD."""
        o = pipe.options
        return check_robot_strategy(pipe.ctx, robot_choice[ir.ROBOT], pipe.objective,
                                    o.epsilon, o.max_iterations)


class Decided(_SymbolicCheck):
    """The initial state decided by Prob0/Prob1: no iteration, symbolic strategies."""

    def iterate(self, pipe: Pipeline, st: Stage) -> Bounds:
        return Bounds.exact(st.decided)

    def values(self, pipe: Pipeline, st: Stage) -> StateValues:
        return AddValues(pipe.ctx, st.v_decided, st.v_decided, decided_known(pipe.ctx, st), True)

    def strategies(self, pipe: Pipeline, st: Stage):
        return pipe.symbolic_strategies(st, st.v_decided, pipe.ctx.guards, st.region_decided,
                                        st.progress)


class SymbolicIteration(_SymbolicCheck):
    """ADD iteration from ``v`` (``Stage.v0`` if None) after ``done`` iterations run
    elsewhere (auto's probe), then symbolic strategies from the iterate that converges
    to the value."""

    def __init__(self, v=None, done: int = 0):
        self.v = v
        self.done = done
        self.it = None

    def iterate(self, pipe: Pipeline, st: Stage) -> Bounds:
        o = pipe.options
        v = st.v0 if self.v is None else self.v
        t0 = time.perf_counter()
        it = iterate_stage(pipe.ctx, st, v, epsilon=o.epsilon, sound=o.sound,
                           max_iterations=o.max_iterations - self.done, sweeps="chained")
        pipe.add_time("iterate", t0)
        pipe.stages["value"] = it.lower.node_count()
        self.it = it
        return it.bounds(pipe.ctx, o.sound, self.done)

    def values(self, pipe: Pipeline, st: Stage) -> StateValues:
        it = self.it
        return AddValues(pipe.ctx, it.lower, it.upper if pipe.options.sound else it.lower,
                         pipe.ctx.enc.one, it.certified)

    def strategies(self, pipe: Pipeline, st: Stage):
        return pipe.symbolic_strategies(st, self.it.follow, st.guards, st.region)
