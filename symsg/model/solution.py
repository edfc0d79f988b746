"""What an engine returns: values, bounds, statistics and the robot's strategy.

Engine-neutral, so that the CLI, the exporters and the cross-check tests treat
every engine alike. The engine interface: an engine module (``symsg.explicit``,
``symsg.symbolic``, ``symsg.symbolic.hybrid``, ``symsg.auto``; ``symsg.api.ENGINES``)
exposes

* ``solve(game, objective, *, epsilon, sound, timeout, max_memory, max_iterations,
  check_strategy) -> Result``: every option has the same meaning and default in every
  engine (``check_strategy`` off; ``sound`` off at this level, on in ``Game.solve``);
* ``model_stats(game, *, timeout, max_memory) -> dict``: states, choices, transitions,
  deadlocks and product states of the reachable game, without solving.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterator, Protocol

OBJECTIVES = ("pmax", "pmin", "rmin", "rmax")
DEFAULT_MAX_ITERATIONS = 1_000_000


def check_objective(objective: str) -> str:
    obj = objective.lower()
    if obj not in OBJECTIVES:
        from symsg.errors import InputError
        raise InputError(f"unknown objective '{objective}': expected one of {', '.join(OBJECTIVES)}")
    return obj


def check_solve_options(epsilon: float, max_iterations: int) -> None:
    """``epsilon`` a finite number in (0, 1), ``max_iterations`` a positive integer."""
    from symsg.errors import InputError

    if not isinstance(epsilon, (int, float)) or not 0.0 < float(epsilon) < 1.0:
        raise InputError(f"epsilon must be a number in (0, 1), not {epsilon!r}")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) \
            or max_iterations < 1:
        raise InputError(f"max_iterations must be a positive integer, not {max_iterations!r}")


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
