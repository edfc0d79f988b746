"""The hybrid engine (package docstring): the finish that enumerates, and the engine object."""

from __future__ import annotations

import time

from symsg.errors import MemoryLimit
from symsg.model import ir
from symsg.model.solution import Bounds, Limits, Result, SolveOptions, StateValues
from symsg.symbolic.engine import SymbolicEngine
from symsg.symbolic.pipeline import Decided, Pipeline
from symsg.symbolic.product import DEFAULT_ORDER, default_max_memory
from symsg.symbolic.stages import Stage

from .local import build_local, local_strategy, solve_local
from .space import MaybeSpace
from .strategy import HybridStrategy, HybridValues

BYTES_PER_TRANSITION = 64       # local CSR + iteration temporaries, per transition, with margin
BYTES_PER_STATE = 200           # codes, vectors, index arrays, per maybe state


def available_memory() -> int:
    """MemAvailable from /proc/meminfo (bytes), else 80% of physical memory."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:  # pragma: no cover
        pass
    return default_max_memory()


def estimate_bytes(pipe: Pipeline, num_maybe: int) -> int:
    """Arrays the hybrid stage would allocate for ``num_maybe`` states (an estimate from
    the game's transitions per state)."""
    per_state = pipe.stats["transitions"] / max(1, pipe.stats["states"])
    return int(num_maybe * (BYTES_PER_STATE + BYTES_PER_TRANSITION * per_state))


class HybridIteration:
    """The hybrid finish (a :class:`~symsg.symbolic.pipeline.Finish`): enumerate the maybe
    states, iterate explicitly, combine the explicit and symbolic strategies.

    ``start``: a symbolic iterate (ADD, a lower bound after ``done`` iterations from
    ``Stage.v0``) to start the explicit iteration from.
    """

    def __init__(self, start=None, done: int = 0):
        self.start = start
        self.done = done
        self.space = self.local = self.sol = self.choice = None
        self.init = 0

    def iterate(self, pipe: Pipeline, st: Stage) -> Bounds:
        o = pipe.options
        num = pipe.maybe_count(st)
        need = estimate_bytes(pipe, num)
        limit = o.max_memory if o.max_memory is not None else available_memory()
        if need > limit:
            raise MemoryLimit(f"the hybrid engine needs ~{need >> 20} MiB for {num} undecided "
                              f"states, over the limit of {limit >> 20} MiB",
                              partial=pipe.partial)
        t0 = time.perf_counter()
        self.space = space = MaybeSpace.from_add(pipe.ctx, st.maybe)
        pipe.times["enumerate"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        self.local = build_local(pipe.ctx, st, space, deadline=pipe.deadline, max_memory=limit)
        pipe.times["matrix"] = time.perf_counter() - t0
        self.init = space.index_of_code(space.initial_code)
        x_start = None if self.start is None else space.evaluate(pipe.ctx, self.start)
        t0 = time.perf_counter()
        self.sol = sol = solve_local(self.local, st, epsilon=o.epsilon, sound=o.sound,
                                     deadline=pipe.deadline,
                                     max_iterations=max(1, o.max_iterations - self.done),
                                     init=self.init, x_start=x_start)
        pipe.add_time("iterate", t0)
        pipe.stats.update({"maybe_states": num, "hybrid_choices": self.local.num_choices - 2,
                           "hybrid_transitions": self.local.num_transitions - 2,
                           "hybrid_bytes": self.local.nbytes()})
        lo, up = float(sol.lower[self.init]), float(sol.upper[self.init])
        if not o.sound:
            return Bounds(lo, lo, sol.iterations + self.done, False)
        return Bounds(lo, up, sol.iterations + self.done, sol.certified)

    def values(self, pipe: Pipeline, st: Stage) -> StateValues:
        sound, sol = pipe.options.sound, self.sol
        return HybridValues(pipe.ctx, self.space, sol.lower, sol.upper if sound else sol.lower,
                            st.v_decided if st.reward else st.v0, sound and sol.certified)

    def strategies(self, pipe: Pipeline, st: Stage):
        self.choice = local_strategy(self.local, st, self.sol.lower, pipe.options.epsilon)
        srobot, shuman, _ = Decided().strategies(pipe, st)
        robot = HybridStrategy(pipe.game, srobot, self.space, self.local, self.choice, ir.ROBOT)
        human = HybridStrategy(pipe.game, shuman, self.space, self.local, self.choice, ir.HUMAN)
        return robot, human, self.choice

    def check(self, pipe: Pipeline, st: Stage, robot_choice) -> dict:
        """The undecided part re-solved explicitly with the robot fixed to its choice."""
        o = pipe.options
        fixed = self.local.restrict_player(ir.ROBOT, robot_choice)
        chk = solve_local(fixed, st, epsilon=o.epsilon, sound=True, deadline=pipe.deadline,
                          max_iterations=o.max_iterations, init=self.init)
        return Bounds(float(chk.lower[self.init]), float(chk.upper[self.init]), chk.iterations,
                      chk.certified).as_strategy_check()


class HybridEngine:
    """The engine contract (:class:`~symsg.model.solution.Engine`): symbolic model and
    qualitative stage, explicit iteration on the undecided states (module docstring).

    ``check_strategy`` solves the undecided part again with the robot's strategy fixed.
    """

    name = "hybrid"

    def __init__(self, order: str = DEFAULT_ORDER):
        self.order = order

    def model_stats(self, game: ir.Game, limits: Limits) -> dict:
        """The symbolic engine's model statistics (the hybrid engine builds the model the
        same way)."""
        return SymbolicEngine(self.order).model_stats(game, limits)

    def solve(self, game: ir.Game, objective: str, options: SolveOptions) -> Result:
        pipe = Pipeline(game, objective, options, order=self.order)
        with pipe.bounds_on_limit():
            st = pipe.qualitative(accepting_decides=True)
            how = Decided() if st.decided is not None else HybridIteration()
            return pipe.finish(self.name, st, how)


ENGINE = HybridEngine()


def solve(game: ir.Game, objective: str = "pmax", *, order: str = DEFAULT_ORDER,
          **options) -> Result:
    """:class:`HybridEngine`'s solve with the fields of :class:`SolveOptions` as keywords."""
    return HybridEngine(order).solve(game, objective, SolveOptions(**options))
