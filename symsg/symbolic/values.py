"""Product-state values as decision diagrams, evaluated for many states at once.

:func:`dd_evaluate` reads an exported ADD over the current state and automaton bits at a
batch of states given as value indices (numpy, no Python loop per state): the hybrid
engine evaluates the decided part and starting iterates with it, and strategy files read
per-state values through :class:`AddValues`.
"""

from __future__ import annotations

import numpy as np

from symsg.dd import arrays
from symsg.errors import ModelError
from symsg.model.solution import StateValues

from .context import Context


def dd_evaluate(ctx: Context, nodes: arrays.NodeArrays, cols: np.ndarray, q: np.ndarray):
    """Vectorised evaluation of an exported ADD over current state bits and automaton bits."""
    enc = ctx.enc
    nv = len(ctx.game.variables)
    ir_of = np.full(enc.num_vars, -1, dtype=np.int64)
    shift = np.zeros(enc.num_vars, dtype=np.int64)
    for i, b in enumerate(enc.bits):
        for k, idx in enumerate(b.cur):
            ir_of[idx], shift[idx] = i, enc.nbits[i] - 1 - k
    for k, idx in enumerate(enc.qbits):
        ir_of[idx], shift[idx] = nv, enc.qbits_n - 1 - k
    tested = nodes.var[nodes.var >= 0]
    if len(tested) and (ir_of[tested] < 0).any():
        raise ModelError("hybrid: a state set depends on next-state variables")
    allc = np.vstack([cols.astype(np.int64), q.astype(np.int64)[None, :]])

    def bit_of(variables, rows):
        return (allc[ir_of[variables], rows] >> shift[variables]) & 1
    return arrays.evaluate(nodes, len(q), bit_of)


class AddValues(StateValues):
    """``StateValues`` of ADDs ``lower`` and ``upper`` on the product; ``known`` (0/1) is
    where they hold (NaN elsewhere)."""

    def __init__(self, ctx: Context, lower, upper, known, certified: bool):
        self.ctx = ctx
        self.certified = certified
        self._adds = (lower, upper, known)
        self._nodes = None

    def diagrams(self):
        return self._adds

    def bounds(self, cols, q):
        if self._nodes is None:
            self._nodes = [arrays.export(f) for f in self._adds]
        cols, q = np.asarray(cols, dtype=np.int64), np.asarray(q, dtype=np.int64)
        lo, up, known = (dd_evaluate(self.ctx, n, cols, q) for n in self._nodes)
        return np.where(known != 0, lo, np.nan), np.where(known != 0, up, np.nan)
