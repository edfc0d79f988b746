"""The symbolic model of a game: its decision diagrams built, the reachable product explored.

:func:`build` makes the :class:`~symsg.symbolic.context.Context` every symbolic
algorithm works on (manager, encoding, effect groups, reachable product) and is the
first phase of every engine that starts symbolically (symbolic, hybrid, auto).
"""

from __future__ import annotations

import logging
import os
import time

from symsg.dd import Manager
from symsg.errors import ModelError
from symsg.model import ir

from . import reach, transitions
from .context import Context

log = logging.getLogger(__name__)

DEFAULT_ORDER = "object-major"


def default_max_memory() -> int:
    """80% of the machine's physical memory, in bytes."""
    try:
        return int(0.8 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return 8 << 30


def build(game: ir.Game, *, order: str = DEFAULT_ORDER, timeout: float | None = None,
          max_memory: int | None = None, merge: bool = True) -> tuple[Context, dict]:
    """Manager, encoding, effect groups and the reachable product; returns (ctx, time_s).

    ``merge=False`` keeps one group per distinct effect (no
    ``transitions.merge_exclusive``): for tests."""
    try:
        game.validate()
    except ValueError as exc:
        raise ModelError(f"ill-formed game: {exc}") from None
    deadline = None if timeout is None else time.perf_counter() + timeout
    m = Manager(max_memory=default_max_memory() if max_memory is None else max_memory)
    times: dict[str, float] = {}
    t0 = time.perf_counter()
    ctx = Context(m, game, order, deadline, merge=merge)
    times["build"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    reach.reachable(ctx)
    split = transitions.compile_cases(ctx)
    if split:
        log.info("transitions: %d conditional effects split into cases", split)
    times["reach"] = time.perf_counter() - t0
    return ctx, times


def structure_stats(ctx: Context) -> dict:
    """Bits per variable, the variable order, effect groups and DD sizes of the model."""
    enc = ctx.enc
    rel = sum(e.relation.node_count() for g in ctx.groups for _, e in g.outcomes if not e.simple)
    return {
        "variables": {
            "state_bits": len(enc.state_bits),
            "primed_bits": len(enc.next_bits),
            "automaton_bits": len(enc.qbits),
            "order_name": enc.order_name,
            "order": enc.order_description(),
            "per_variable": {v.name: enc.nbits[i] for i, v in enumerate(ctx.game.variables)},
        },
        "effect_groups": len(ctx.groups) - 1,
        "dd_nodes": {
            "guards": sum(g.guard.node_count() for g in ctx.groups),
            "relations": rel,
            "reach": ctx.reach.node_count(),
        },
    }
