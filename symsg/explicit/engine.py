"""The explicit engine's pipeline: build, explore the product, precompute, iterate, extract.

``solve(game, objective)`` runs, in order: vectorised BFS of the game
(:mod:`~symsg.explicit.statespace`), the reachable product with the task's DFA,
the qualitative precomputation (:mod:`~symsg.explicit.qualitative`), numerical
iteration on the undecided states only (:mod:`~symsg.explicit.iteration`) and
strategy extraction (:mod:`~symsg.explicit.strategy`), timing each phase.
Objectives (docs/semantics.md): pmax/pmin (robot maximises/minimises the
probability of acceptance), rmin/rmax (expected cost until acceptance, +inf
where acceptance is not almost sure for the player who needs it). A play that
never accepts costs +inf, so a zero-cost cycle is not free for the player who
needs acceptance: when the undecided region has zero-cost end components the
costs are computed from above, from a proper strategy (stats key
``zero_cost_ec_states`` counts their states; see
:func:`~symsg.explicit.iteration.proper_cost_iteration`). Where the cost is
+inf, the other player's strategy is the spoiling strategy of the Prob1
fixpoint (:func:`~symsg.explicit.qualitative.almost_sure`).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from symsg.model.ir import HUMAN, ROBOT, Game
from symsg.model.solution import Bounds, Limits, Result, SolveOptions, check_objective
from symsg.explicit.iteration import (cost_iteration, interval_iteration, sub_game,
                                      value_iteration, zero_cost_end_components)
from symsg.explicit.qualitative import GraphIndex, almost_sure, attractor, prob1
from symsg.explicit.statespace import ProductGraph, build_game_graph, build_product
from symsg.explicit.strategy import ExplicitStrategy, ProductValues, extract, restrict_to

log = logging.getLogger(__name__)


@dataclass
class ProductSolution:
    """Values of every product state, and one choice per state for both players."""

    lower: np.ndarray
    upper: np.ndarray
    iterations: int
    certified: bool
    decided: bool                      # initial state decided by the precomputation
    choice: np.ndarray | None
    maybe: np.ndarray                  # the states the iteration solved (others decided exactly)
    counts: dict = field(default_factory=dict)
    time_s: dict = field(default_factory=dict)


def _deadline(timeout: float | None) -> float | None:
    return None if timeout is None else time.monotonic() + timeout


def solve_product(product: ProductGraph, objective: str = "pmax", *, epsilon: float = 1e-6,
                  sound: bool = False, deadline: float | None = None,
                  max_iterations: int = 1_000_000, strategies: bool = True) -> ProductSolution:
    """Solve the product graph for ``objective``; see the module docstring."""
    obj = check_objective(objective)
    times: dict[str, float] = {}
    t = time.perf_counter()
    ix = GraphIndex(product)
    target = product.target
    init = product.initial
    n = product.num_states
    if obj in ("pmax", "pmin"):
        maxp = ROBOT if obj == "pmax" else HUMAN
        positive = attractor(ix, target, maxp)
        no = ~positive.region
        times["prob0"] = time.perf_counter() - t
        t = time.perf_counter()
        yes, _ = prob1(ix, target, maxp, positive=positive)
        times["prob1"] = time.perf_counter() - t
        t = time.perf_counter()
        maybe = ~no & ~yes
        lower = np.zeros(n)
        lower[yes] = 1.0
        upper = np.where(no, 0.0, 1.0)
        sub = sub_game(product, maybe, maxp, None)
        if sound and maybe[init]:
            res = interval_iteration(product, sub, lower, upper, epsilon=epsilon,
                                     max_iterations=max_iterations, deadline=deadline, init=init)
        else:
            res = value_iteration(sub, lower, epsilon=epsilon, relative=False,
                                  max_iterations=max_iterations, deadline=deadline, init=init)
        times["iterate"] = time.perf_counter() - t
        t = time.perf_counter()
        counts = {"prob0_states": int(no.sum()), "prob1_states": int(yes.sum()),
                  "maybe_states": int(maybe.sum())}
        choice = None
        if strategies:
            choice = extract(product, ix, res.lower, None, progress_player=maxp,
                             progress_maximises=True, eligible=~no, tol=max(epsilon, 1e-9))
        decided = not maybe[init]
    else:
        sure = ROBOT if obj == "rmin" else HUMAN          # who needs acceptance almost surely
        times["prob0"] = 0.0
        sure_res = almost_sure(ix, target, sure)
        finite, sure_att = sure_res.region, sure_res.attractor
        times["prob1"] = time.perf_counter() - t
        t = time.perf_counter()
        costs = product.choice_costs()
        x = np.where(finite, 0.0, np.inf)
        maybe = finite & ~target
        sub = sub_game(product, maybe, HUMAN if obj == "rmin" else ROBOT, costs)
        zero_ec = zero_cost_end_components(product, sub) if (sub.cost == 0).any() \
            else np.full(sub.size, -1)
        if (zero_ec >= 0).any():
            # the least fixpoint would let the cost minimiser idle in a zero-cost cycle
            log.info("%d states in zero-cost end components: iterating down from a proper "
                     "strategy", int((zero_ec >= 0).sum()))
        mine = ~sub.is_max
        proper = np.full(sub.size, -1, dtype=np.int64)
        proper[mine] = np.searchsorted(sub.choices, sure_att.witness[sub.states[mine]])
        res = cost_iteration(sub, x, epsilon=epsilon, sound=sound and bool(maybe[init]),
                             max_iterations=max_iterations, deadline=deadline, init=init,
                             graph=product, proper=proper,
                             zero_cost_ecs=bool((zero_ec >= 0).any()))
        times["iterate"] = time.perf_counter() - t
        t = time.perf_counter()
        counts = {"infinite_states": int((~finite).sum()), "target_states": int(target.sum()),
                  "maybe_states": int(maybe.sum()),
                  "zero_cost_ec_states": int((zero_ec >= 0).sum())}
        choice = None
        if strategies:
            choice = extract(product, ix, res.lower, costs, progress_player=sure,
                             progress_maximises=False, eligible=finite, tol=max(epsilon, 1e-9),
                             spoil=sure_res.spoil)
        decided = not maybe[init]
    times["strategy"] = time.perf_counter() - t
    certified = bool(decided or (sound and res.certified))
    return ProductSolution(res.lower, res.upper, res.iterations, certified, decided, choice,
                           maybe, counts, times)


def _stats(graph, product) -> dict:
    return {"states": graph.num_states, "choices": graph.num_choices,
            "transitions": graph.num_transitions, "deadlocks": graph.num_deadlocks,
            "product_states": product.num_states, "product_choices": product.num_choices,
            "product_transitions": product.num_transitions,
            "variables": [v.name for v in graph.game.variables],
            "bytes": graph.nbytes() + product.succ.nbytes + product.prob.nbytes}


def build(game: Game, *, timeout: float | None = None,
          max_memory: int | None = None) -> ProductGraph:
    """The explicit product graph of ``game`` (game BFS, then product BFS)."""
    deadline = _deadline(timeout)
    graph = build_game_graph(game, deadline=deadline, max_memory=max_memory)
    product = build_product(graph, deadline=deadline, max_memory=max_memory)
    product.time_s.update(graph.time_s)
    return product


class ExplicitEngine:
    """The engine contract (:class:`~symsg.model.solution.Engine`) on the enumerated product."""

    name = "explicit"

    def model_stats(self, game: Game, limits: Limits) -> dict:
        """Explore only: sizes of the reachable game and product, and per-phase times."""
        product = build(game, timeout=limits.timeout, max_memory=limits.max_memory)
        stats = _stats(product.game_graph, product)
        stats["time_s"] = {"build": product.time_s["build"], "reach": product.time_s["reach"]}
        return stats

    def solve(self, game: Game, objective: str, options: SolveOptions) -> Result:
        """Solve ``game`` explicitly (see the module docstring)."""
        obj = check_objective(objective)
        o = options
        deadline = _deadline(o.timeout)
        graph = build_game_graph(game, deadline=deadline, max_memory=o.max_memory)
        product = build_product(graph, deadline=deadline, max_memory=o.max_memory)
        sol = solve_product(product, obj, epsilon=o.epsilon, sound=o.sound, deadline=deadline,
                            max_iterations=o.max_iterations)
        init = product.initial
        lo = float(sol.lower[init])
        up = float(sol.upper[init]) if o.sound and not sol.decided else lo
        answer = Bounds(lo, up, sol.iterations, sol.certified)
        time_s = {"build": graph.time_s["build"], "reach": product.time_s["reach"], **sol.time_s}
        stats = _stats(graph, product)
        stats.update(sol.counts)
        stats["iterations"] = sol.iterations
        if o.check_strategy and sol.choice is not None:
            t = time.perf_counter()
            fixed = solve_product(restrict_to(product, robot=sol.choice), obj, epsilon=o.epsilon,
                                  sound=True, deadline=deadline, max_iterations=o.max_iterations,
                                  strategies=False)
            s_lo = float(fixed.lower[init])
            s_up = s_lo if fixed.decided else float(fixed.upper[init])
            stats.update(Bounds(s_lo, s_up, fixed.iterations, fixed.certified)
                         .as_strategy_check())
            time_s["check"] = time.perf_counter() - t
        stats["time_s"] = time_s
        values = _state_values(product, sol, o.sound)
        log.info("explicit %s: value %.9g [%.9g, %.9g], %d iterations", obj, answer.value, lo,
                 up, sol.iterations)
        return Result(value=answer.value, lower=lo, upper=up, objective=obj, engine=self.name,
                      certified=sol.certified, iterations=sol.iterations, stats=stats,
                      time_s=time_s,
                      strategy=ExplicitStrategy(product, ROBOT, sol.choice),
                      counter_strategy=ExplicitStrategy(product, HUMAN, sol.choice),
                      values=values)


ENGINE = ExplicitEngine()


def solve(game: Game, objective: str = "pmax", **options) -> Result:
    """:data:`ENGINE`'s solve with the fields of :class:`SolveOptions` as keywords."""
    return ENGINE.solve(game, objective, SolveOptions(**options))


def model_stats(game: Game, **limits) -> dict:
    """:data:`ENGINE`'s model statistics with the fields of :class:`Limits` as keywords."""
    return ENGINE.model_stats(game, Limits(**limits))


def _state_values(product: ProductGraph, sol: ProductSolution, sound: bool) -> ProductValues:
    """Every product state's bounds when certified: exact where decided, the interval
    iterates where sound iteration ran; where it did not (the initial state was decided)
    the undecided states' values are not computed. Uncertified: the estimate."""
    if not sol.certified:
        return ProductValues(product, sol.lower, sol.lower, False)
    if sound and not sol.decided:
        return ProductValues(product, sol.lower, sol.upper, True)
    lower = np.where(sol.maybe, np.nan, sol.lower)
    return ProductValues(product, lower, lower, True)


def strategy_values(product: ProductGraph, objective: str, *, robot: np.ndarray | None = None,
                    human: np.ndarray | None = None, epsilon: float = 1e-10) -> np.ndarray:
    """Values of the game in which the robot and/or the human are fixed to the given choice
    per product state (an MDP for the other player, or a Markov chain if both are fixed)."""
    restricted = restrict_to(product, robot=robot, human=human)
    sol = solve_product(restricted, objective, epsilon=epsilon, strategies=False)
    return sol.lower
