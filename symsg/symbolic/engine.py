"""The symbolic engine: the whole solve on decision diagrams.

The model and its reachable product (``product``), Prob0/Prob1 and ADD iteration
(``stages``), strategies and the result (``pipeline``), with the engine contract
of :class:`symsg.model.solution.Engine`. The qualitative stage decides the initial
state whenever it can: if the initial product state is in Prob0 (value 0, or +inf
for costs) or in Prob1, no numerical iteration runs (``iterations == 0``,
``certified``), as the paper's pick-and-place benchmarks are decided there.
"""

from __future__ import annotations

import logging
import time

from symsg.model import ir
from symsg.model.solution import Limits, Result, SolveOptions

from . import reach
from .pipeline import Decided, Pipeline, SymbolicIteration
from .product import DEFAULT_ORDER, build, structure_stats

log = logging.getLogger(__name__)

__all__ = ["ENGINE", "SymbolicEngine", "build", "model_stats", "solve"]


class SymbolicEngine:
    """The engine contract on decision diagrams, for one variable order.

    ``order`` picks the variable order (``encoding.ORDERS``); ``merge=False`` keeps one
    effect group per distinct effect (``product.build``), for tests.
    """

    name = "symbolic"

    def __init__(self, order: str = DEFAULT_ORDER, merge: bool = True):
        self.order = order
        self.merge = merge

    def model_stats(self, game: ir.Game, limits: Limits) -> dict:
        """Build and explore only: counts of the reachable game and product, DD statistics."""
        ctx, times = build(game, order=self.order, timeout=limits.timeout,
                           max_memory=limits.max_memory, merge=self.merge)
        t0 = time.perf_counter()
        out = reach.counts(ctx)
        times["count"] = time.perf_counter() - t0
        out.update(structure_stats(ctx))
        out["time_s"] = times
        out["manager"] = ctx.m.stats()
        return out

    def solve(self, game: ir.Game, objective: str, options: SolveOptions) -> Result:
        """Solve the game symbolically for ``objective`` at the initial product state."""
        pipe = Pipeline(game, objective, options, order=self.order, merge=self.merge)
        with pipe.bounds_on_limit():
            st = pipe.qualitative()
            how = Decided() if st.decided is not None else SymbolicIteration()
            return pipe.finish(self.name, st, how)


ENGINE = SymbolicEngine()


def solve(game: ir.Game, objective: str = "pmax", *, order: str = DEFAULT_ORDER,
          merge: bool = True, **options) -> Result:
    """:class:`SymbolicEngine`'s solve with the fields of :class:`SolveOptions` as keywords."""
    return SymbolicEngine(order, merge).solve(game, objective, SolveOptions(**options))


def model_stats(game: ir.Game, *, order: str = DEFAULT_ORDER, **limits) -> dict:
    """:class:`SymbolicEngine`'s model statistics with :class:`Limits`' fields as keywords."""
    return SymbolicEngine(order).model_stats(game, Limits(**limits))
