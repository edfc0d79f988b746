"""The undecided product states as a sorted array of mixed-radix codes: index and lookup.

A code is ``state * nq + q``, ``state`` in mixed radix (first IR variable most
significant, as the explicit engine); the sorted array is its own index (binary
search), built from the maybe-set ADD without enumerating anything else.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from symsg.dd import arrays
from symsg.errors import ModelError
from symsg.explicit.statespace import decode
from symsg.model import ir
from symsg.symbolic.context import Context
from symsg.symbolic.values import dd_evaluate

log = logging.getLogger(__name__)

CHUNK = 1 << 16                 # maybe states expanded per numpy batch


class MaybeSpace:
    """The undecided product states as a sorted int64 array of codes ``state * nq + q``,
    ``state`` in mixed radix (first IR variable most significant, as the explicit engine)."""

    def __init__(self, game: ir.Game, codes: np.ndarray, initial_code: int):
        self.game = game
        self.radix = np.array([v.size for v in game.variables], dtype=np.int64)
        self.strides = _strides_of(self.radix)
        self.nq = game.automaton.num_states
        self.codes = codes
        self.initial_code = initial_code

    @classmethod
    def from_add(cls, ctx: Context, maybe) -> "MaybeSpace":
        game, enc = ctx.game, ctx.enc
        nq = game.automaton.num_states
        if not fits_in_codes(game):
            raise ModelError("the hybrid engine encodes product states in 64 bits, but the "
                             "variable domains are too large; use the symbolic engine")
        radix = np.array([v.size for v in game.variables], dtype=np.int64)
        strides = _strides_of(radix)
        variables, weights = [], []
        for i, b in enumerate(enc.bits):
            w = enc.nbits[i]
            for k, idx in enumerate(b.cur):
                variables.append(idx)
                weights.append((1 << (w - 1 - k)) * int(strides[i]) * nq)
        for k, idx in enumerate(enc.qbits):
            variables.append(idx)
            weights.append(1 << (enc.qbits_n - 1 - k))
        nodes = arrays.export(maybe)
        codes = np.sort(arrays.minterms(nodes, variables, weights))
        init = int(np.dot(np.asarray(game.initial, dtype=np.int64), strides)) * nq \
            + ctx.initial_q
        log.info("hybrid: %d undecided product states enumerated (%d DD nodes)", len(codes),
                 nodes.num_nodes)
        return cls(game, codes, init)

    def __len__(self) -> int:
        return len(self.codes)

    def index_of_code(self, code: int) -> int | None:
        pos = int(np.searchsorted(self.codes, code))
        return pos if pos < len(self.codes) and self.codes[pos] == code else None

    def index_of(self, state, q: int) -> int | None:
        code = int(np.dot(np.asarray(state, dtype=np.int64), self.strides)) * self.nq + int(q)
        return self.index_of_code(code)

    def lookup(self, codes: np.ndarray) -> np.ndarray:
        """Index of each code in the space, -1 where absent (vectorised)."""
        pos = np.searchsorted(self.codes, codes)
        pos_c = np.minimum(pos, max(0, len(self.codes) - 1))
        found = (pos < len(self.codes)) & (self.codes[pos_c] == codes) if len(self.codes) else \
            np.zeros(len(codes), dtype=bool)
        return np.where(found, pos, -1)

    def columns(self, codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(value matrix (num_vars, n), automaton states) of product codes."""
        return decode(codes // self.nq, self.radix, self.strides), codes % self.nq

    def state(self, index: int) -> tuple[tuple[int, ...], int]:
        cols, q = self.columns(self.codes[index:index + 1])
        return tuple(int(x) for x in cols[:, 0]), int(q[0])

    def evaluate(self, ctx: Context, f) -> np.ndarray:
        """The ADD ``f`` (over state and automaton bits) at every state of the space."""
        nodes = arrays.export(f)
        out = np.empty(len(self.codes))
        for lo in range(0, len(self.codes), CHUNK):
            cols, q = self.columns(self.codes[lo:lo + CHUNK])
            out[lo:lo + CHUNK] = dd_evaluate(ctx, nodes, cols, q)
        return out


def fits_in_codes(game: ir.Game) -> bool:
    """Whether every product state has a mixed-radix code below 2^62 (exact integers)."""
    return math.prod(v.size for v in game.variables) * game.automaton.num_states < 2 ** 62


def _strides_of(radix: np.ndarray) -> np.ndarray:
    strides = np.ones(len(radix), dtype=np.int64)
    total = 1
    for i in range(len(radix) - 1, -1, -1):
        strides[i] = total
        total *= int(radix[i])
    return strides
