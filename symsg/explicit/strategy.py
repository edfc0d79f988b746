"""Memoryless strategies on the product, and their evaluation.

Choosing a value-optimal action is not enough for the player who must make
progress (the probability maximiser, or the cost minimiser who must reach the
target): in an end component every action can look optimal while the play
never leaves it. So that player picks, among its optimal choices, one that
lowers a *progress rank*: the layer of the positive attractor of the target
computed with that player restricted to its optimal choices (the opponent
with all of its choices), on the states of positive value (or finite cost).
In the almost-sure region this is exactly the witness of the Prob1 fixpoint.
If the least fixpoint has value v > 0 on a set that this attractor misses,
lowering the values there would give a smaller pre-fixpoint, so every such
state gets a rank (up to the numerical tolerance of the values).

The opponent (probability minimiser, cost maximiser) may pick any optimal
choice: the induced MDP for the progress player then has the game's value
as a fixpoint, and its value is the least one.
"""

from __future__ import annotations

from typing import Iterator

import numpy as np

from symsg.explicit.csr import sorted_unique_first
from symsg.model.ir import DEADLOCK
from symsg.explicit.qualitative import GraphIndex, attractor
from symsg.model.solution import StateValues


def choice_values(graph, x: np.ndarray, costs: np.ndarray | None) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        cv = np.add.reduceat(graph.prob * x[graph.succ], graph.choice_start[:-1])
    return cv + costs if costs is not None else cv


def _first_optimal(graph, ix: GraphIndex, optimal: np.ndarray) -> np.ndarray:
    """Per state, the first choice in ``optimal`` (else its first choice)."""
    best = graph.row_start[:-1].copy()
    idx = np.flatnonzero(optimal)
    states, first = sorted_unique_first(ix.choice_state[idx])
    best[states] = idx[first]
    return best


def optimal_choices(graph, ix: GraphIndex, x: np.ndarray, cv: np.ndarray, maximise: np.ndarray,
                    tol: float) -> np.ndarray:
    """Choices within ``tol`` of their state's optimum (maximise/minimise per state)."""
    v = x[ix.choice_state]
    scale = np.where(np.isfinite(v), np.maximum(1.0, np.abs(v)), 1.0)
    with np.errstate(invalid="ignore"):
        hi = cv >= v - tol * scale
        lo = cv <= v + tol * scale
    both_inf = np.isinf(v) & (cv == v)
    return np.where(maximise[ix.choice_state], hi, lo) | both_inf


def extract(graph, ix: GraphIndex, x: np.ndarray, costs: np.ndarray | None, *,
            progress_player: int, progress_maximises: bool, eligible: np.ndarray,
            tol: float, spoil: np.ndarray | None = None) -> np.ndarray:
    """One choice per product state: progress strategy for ``progress_player``, optimal for
    the other player. ``eligible``: states of positive value / finite cost. ``spoil``: for
    the other player's states of infinite cost, a choice that keeps acceptance below
    probability 1 (every choice there has value +inf, so values cannot pick one)."""
    cv = choice_values(graph, x, costs)
    is_p = graph.owner == progress_player
    maximise = is_p if progress_maximises else ~is_p
    optimal = optimal_choices(graph, ix, x, cv, maximise, tol)
    choice = _first_optimal(graph, ix, optimal)
    att = attractor(ix, graph.target, progress_player, choice_ok=optimal, eligible=eligible)
    ranked = is_p & (att.witness >= 0)
    choice[ranked] = att.witness[ranked]
    if spoil is not None:
        spoiling = ~is_p & ~eligible & (spoil >= 0)
        choice[spoiling] = spoil[spoiling]
    return choice


class ExplicitStrategy:
    """A player's memoryless strategy on the product (implements ``Strategy``)."""

    def __init__(self, product, player: int, choice: np.ndarray):
        self.product = product
        self.player = player
        self.choice = choice

    def _index(self, state, q) -> int | None:
        i = self.product.index_of(tuple(state), int(q))
        if i is None or self.product.owner[i] != self.player or self.product.target[i]:
            return None
        return i

    def action(self, state: tuple[int, ...], q: int) -> str | None:
        i = self._index(state, q)
        return None if i is None else self.product.action_name(int(self.choice[i]))

    def choice_of(self, product_state: int) -> int:
        return int(self.choice[product_state])

    def items(self, block: int = 1 << 16) -> Iterator[tuple[tuple[int, ...], int, str]]:
        """(state, q, action name) of every product state where this player moves and the
        task is not yet accepted, in product order; decoded ``block`` states at a time."""
        p = self.product
        gg = p.game_graph
        names = [a.name for a in gg.game.actions] + [DEADLOCK]   # index -1: deadlock
        mine = np.flatnonzero((p.owner == self.player) & ~p.target)
        for lo in range(0, len(mine), block):
            idx = mine[lo:lo + block]
            cols = gg.decode(gg.codes[p.state[idx]])
            actions = gg.choice_action[p.choice_game[self.choice[idx]]]
            for state, q, a in zip(map(tuple, cols.T.tolist()), p.q[idx].tolist(),
                                   actions.tolist()):
                yield state, q, names[a]

    def __len__(self) -> int:
        p = self.product
        return int(((p.owner == self.player) & ~p.target).sum())


class ProductValues(StateValues):
    """Per-state values of the product (implements ``StateValues``): ``lower``/``upper``
    indexed by product state, NaN where not computed."""

    def __init__(self, product, lower: np.ndarray, upper: np.ndarray, certified: bool):
        self.product = product
        self.lower = lower
        self.upper = upper
        self.certified = certified

    def bounds(self, cols, q):
        idx = self.product.indices_of(cols, q)
        found = idx >= 0
        lo = np.where(found, self.lower[np.where(found, idx, 0)], np.nan)
        up = np.where(found, self.upper[np.where(found, idx, 0)], np.nan)
        return lo, up


def restrict_to(product, robot: np.ndarray | None = None, human: np.ndarray | None = None):
    """The product where the robot (and/or the human) plays the given choice per state."""
    keep = np.ones(product.num_choices, dtype=bool)
    choice_state = np.repeat(np.arange(product.num_states), np.diff(product.row_start))
    for player, choice in ((0, robot), (1, human)):
        if choice is None:
            continue
        mine = (product.owner[choice_state] == player)
        chosen = np.zeros(product.num_choices, dtype=bool)
        states = np.flatnonzero(product.owner == player)
        chosen[choice[states]] = True
        keep &= ~mine | chosen
    return product.restrict(keep)
