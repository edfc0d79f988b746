"""The engine contract: what every engine takes (:class:`SolveOptions`) and returns.

Engine-neutral, so that the CLI, the exporters and the cross-check tests treat
every engine alike. An engine is an object with the :class:`Engine` protocol; the
registry ``symsg.api.ENGINES`` maps the names of ``--engine`` to them and imports
each engine's package only when it is first used. The options are validated once,
when a :class:`SolveOptions` is made, and mean the same in every engine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Iterator, Protocol

if TYPE_CHECKING:
    from symsg.model.ir import Game

OBJECTIVES = ("pmax", "pmin", "rmin", "rmax")
DEFAULT_MAX_ITERATIONS = 1_000_000


def check_objective(objective: str) -> str:
    obj = objective.lower()
    if obj not in OBJECTIVES:
        from symsg.errors import InputError
        raise InputError(f"unknown objective '{objective}': expected one of {', '.join(OBJECTIVES)}")
    return obj


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and not math.isnan(x)


@dataclass(frozen=True)
class Limits:
    """The resources a run may use: ``timeout`` seconds of wall time, ``max_memory`` bytes
    (None: no limit of the engine's own; the symbolic engines then cap the decision
    diagrams at most of the machine's memory)."""

    timeout: float | None = None
    max_memory: int | None = None

    def __post_init__(self) -> None:
        from symsg.errors import InputError

        if self.timeout is not None and not _is_number(self.timeout):
            raise InputError(f"timeout must be a number of seconds, not {self.timeout!r}")
        if self.max_memory is not None and (isinstance(self.max_memory, bool)
                                            or not isinstance(self.max_memory, int)):
            raise InputError(f"max_memory must be a number of bytes, not {self.max_memory!r}")


@dataclass(frozen=True)
class SolveOptions(Limits):
    """How to solve, the same in every engine.

    ``epsilon``: the precision, a number in (0, 1) (absolute for probabilities, relative
    above 1 for costs). ``sound``: certified bounds (interval iteration, or iteration
    down from a proper strategy for costs) rather than plain value iteration; off
    here, on in ``symsg.api.Game.solve``. ``max_iterations``: a positive integer.
    ``check_strategy``: also solve the game with the robot fixed to its strategy, by
    sound iteration (``stats["strategy_value"]``, ``"strategy_bounds"``,
    ``"strategy_certified"``).
    """

    epsilon: float = 1e-6
    sound: bool = False
    max_iterations: int = DEFAULT_MAX_ITERATIONS
    check_strategy: bool = False

    def __post_init__(self) -> None:
        super().__post_init__()
        from symsg.errors import InputError

        if not _is_number(self.epsilon) or not 0.0 < float(self.epsilon) < 1.0:
            raise InputError(f"epsilon must be a number in (0, 1), not {self.epsilon!r}")
        if isinstance(self.max_iterations, bool) or not isinstance(self.max_iterations, int) \
                or self.max_iterations < 1:
            raise InputError(f"max_iterations must be a positive integer, not "
                             f"{self.max_iterations!r}")


class Engine(Protocol):
    """A solver for the IR game; every engine counts and solves the same game.

    ``solve`` answers for the initial product state; the objective is one of
    :data:`OBJECTIVES` (checked by the engine). ``model_stats`` explores without
    solving: ``states``, ``choices``, ``transitions``, ``deadlocks`` and
    ``product_states`` of the reachable game, plus the engine's own statistics and
    ``time_s``. Both raise :class:`~symsg.errors.ResourceLimit` (with the bounds
    reached in ``partial``) when a limit is hit.
    """

    name: str

    def solve(self, game: "Game", objective: str, options: SolveOptions) -> "Result": ...

    def model_stats(self, game: "Game", limits: Limits) -> dict: ...


@dataclass(frozen=True)
class Bounds:
    """The numerical answer at the initial state: ``[lower, upper]`` after ``iterations``.

    ``value`` is the midpoint (``upper`` when a bound is infinite). Plain value
    iteration reports its iterate as both bounds, uncertified.
    """

    lower: float
    upper: float
    iterations: int
    certified: bool

    @classmethod
    def exact(cls, value: float) -> "Bounds":
        """A value decided by the qualitative stage: no iteration, certified."""
        return cls(value, value, 0, True)

    def as_strategy_check(self) -> dict:
        """These bounds as the statistics of a strategy check (``check_strategy``)."""
        return {"strategy_value": self.value, "strategy_bounds": [self.lower, self.upper],
                "strategy_certified": self.certified}

    @property
    def value(self) -> float:
        if self.lower == self.upper:
            return self.lower
        return (self.lower + self.upper) / 2 if math.isfinite(self.lower + self.upper) \
            else self.upper


class Strategy(Protocol):
    """A memoryless strategy on the product (game state, automaton state).

    ``state`` is a tuple of value indices of the IR's variables; ``q`` the
    automaton state. ``action`` returns the name of the chosen action (None
    where the state is decided/irrelevant or the other player moves).
    """

    def action(self, state: tuple[int, ...], q: int) -> str | None: ...

    def items(self) -> Iterator[tuple[tuple[int, ...], int, str]]: ...


class StateValues:
    """Values of product states beyond the initial one, for strategy files and callers.

    ``certified``: :meth:`bounds` are proven lower and upper bounds on each state's value
    (sound iteration keeps both iterates bounds everywhere; it stops when they are within
    epsilon at the initial state, so elsewhere the gap may be wider). Otherwise both are the
    iteration's estimate, not a bound. NaN marks a state whose value the engine did not
    compute (e.g. states the qualitative stage left alone because the initial state was
    already decided). Engines subclass it and implement :meth:`bounds`.
    """

    certified: bool = False

    def bounds(self, cols, q):
        """``(lower, upper)`` float arrays for states ``cols[:, j]`` (value indices, shape
        ``(num_vars, n)``) with automaton states ``q[j]``."""
        raise NotImplementedError

    def diagrams(self):
        """``(lower, upper, known)`` ADDs when the values are (outside the states an engine
        solved with arrays) decision diagrams, else None: what a DD strategy file stores."""
        return None

    def at(self, state: tuple[int, ...], q: int) -> tuple[float, float] | None:
        """``(lower, upper)`` of one product state, None where not computed."""
        import numpy as np

        lo, up = self.bounds(np.asarray(state, dtype=np.int64).reshape(-1, 1),
                             np.asarray([q], dtype=np.int64))
        if np.isnan(lo[0]) or np.isnan(up[0]):
            return None
        return float(lo[0]), float(up[0])


@dataclass
class Result:
    """The answer for the initial product state, plus everything the CLI reports.

    ``certified``: ``[lower, upper]`` is proven to contain the value, and ``value`` lies
    in it (decided exactly by the qualitative precomputation, or by sound iteration).
    Otherwise (plain value iteration) ``lower`` and ``upper`` are None: an estimate is
    not a bound. For Rmin/Rmax an infinite value is ``float('inf')``.
    """

    value: float
    lower: float | None
    upper: float | None
    objective: str
    engine: str
    certified: bool = False
    iterations: int = 0
    stats: dict = field(default_factory=dict)        # states, choices, transitions, product_states, ...
    time_s: dict = field(default_factory=dict)       # per phase: build, reach, prob0, prob1, iterate, strategy
    strategy: Strategy | None = None                 # robot's strategy
    counter_strategy: Strategy | None = None         # human's optimal counter-strategy
    values: StateValues | None = None                # per-state values (strategy files)
    #: uncertified results: the iterates' values at the initial state (the lower one is a
    #: lower bound when sound iteration ran out of iterations); never printed as bounds
    iterates: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        if not self.certified:
            # what the iteration reached, for diagnostics: the lower iterate of sound
            # iteration is a lower bound, nothing else here is proven
            self.iterates = {"lower": self.lower, "upper": self.upper}
            self.lower = self.upper = None

    @property
    def bounds(self) -> tuple[float, float] | None:
        """``(lower, upper)`` when certified, else None."""
        return (self.lower, self.upper) if self.certified else None
