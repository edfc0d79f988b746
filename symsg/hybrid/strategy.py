"""The hybrid engine's strategies and values: explicit on the maybe states, symbolic elsewhere."""

from __future__ import annotations

from typing import Iterator

import numpy as np

from symsg.model import ir
from symsg.model.solution import StateValues
from symsg.symbolic.context import Context
from symsg.symbolic.values import AddValues

from .local import LocalGraph
from .space import MaybeSpace


class HybridStrategy:
    """Strategy protocol: the explicit choice on maybe states, the symbolic one elsewhere."""

    def __init__(self, game: ir.Game, symbolic, space: MaybeSpace, local: LocalGraph,
                 choice: np.ndarray, player: int):
        self.game = game
        self.symbolic = symbolic
        self.space = space
        self.local = local
        self.choice = choice
        self.player = player

    def action(self, state: tuple[int, ...], q: int) -> str | None:
        i = self.space.index_of(state, q)
        if i is None:
            return self.symbolic.action(state, q)
        if self.local.owner[i] != self.player:
            return None
        return self.local.action_name(int(self.choice[i]))

    def items(self) -> Iterator[tuple[tuple[int, ...], int, str]]:
        for state, q, name in self.symbolic.items():
            if self.space.index_of(state, q) is None:
                yield state, q, name
        for i in np.flatnonzero(self.local.owner[:self.local.num_maybe] == self.player):
            state, q = self.space.state(int(i))
            yield state, q, self.local.action_name(int(self.choice[i]))


class HybridValues(StateValues):
    """``StateValues``: the arrays of the maybe states, the exact decided values elsewhere."""

    def __init__(self, ctx: Context, space: MaybeSpace, lower: np.ndarray, upper: np.ndarray,
                 decided, certified: bool):
        self.space = space
        self.lower, self.upper = lower, upper
        self.decided = AddValues(ctx, decided, decided, ctx.enc.one, True)
        self.certified = certified

    def diagrams(self):
        return self.decided.diagrams()

    def bounds(self, cols, q):
        cols, q = np.asarray(cols, dtype=np.int64), np.asarray(q, dtype=np.int64)
        codes = (self.space.strides @ cols) * self.space.nq + q
        idx = self.space.lookup(codes)
        lo, up = self.decided.bounds(cols, q)
        found = idx >= 0
        lo[found] = self.lower[idx[found]]
        up[found] = self.upper[idx[found]]
        return lo, up
