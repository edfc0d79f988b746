"""The symbolic model of one game: manager, encoding, effect groups, product step, limits.

Built once per :func:`symsg.symbolic.solve` / ``model_stats`` call and passed
to every algorithm (no module-level state). It also owns the time budget:
long loops call :meth:`Context.check_time`, which raises
:class:`~symsg.errors.TimeLimit` with the caller's partial results.
"""

from __future__ import annotations

import logging
import time

from symsg.errors import TimeLimit
from symsg.model import ir
from symsg.progress import report

from .composed import ComposedStep
from .encoding import Encoding
from .transitions import Group, ProductStep, build_groups, shape_of

log = logging.getLogger(__name__)


class Context:
    def __init__(self, manager, game: ir.Game, order: str = "object-major",
                 deadline: float | None = None, merge: bool = True):
        self.m = manager
        self.game = game
        self.deadline = deadline
        self.enc = Encoding(manager, game, order)
        self.groups: list[Group] = build_groups(self.enc, game, merge=merge)
        if game.automaton.parts:
            self.step = ComposedStep(self.enc, game.automaton)
        else:
            self.step = ProductStep(self.enc, game.automaton)
        enc = self.enc
        self._turn = [enc.eq(game.turn_var, 0), enc.eq(game.turn_var, 1)]
        # a group's guard split by the player to move (None where empty)
        self.guards: dict[tuple[int, int], object] = {}
        for g in self.groups:
            for p in (0, 1):
                gp = g.guard & self._turn[p]
                if gp != enc.zero:
                    self.guards[(g.index, p)] = gp
        if game.automaton.parts:
            self.accepting = self.step.accepting()
        else:
            self.accepting = enc.zero
            for q in game.automaton.accepting:
                self.accepting = self.accepting | enc.q_eq(q)
        #: per group, the parts of a composed task its step can move
        #: (:meth:`ComposedStep.parts_for`); None: the whole automaton step
        self.back_parts: dict[int, tuple[int, ...] | None] = {
            g.index: (self.step.parts_for(frozenset(shape_of(g))) if game.automaton.parts
                      else None) for g in self.groups}
        self.reach = None            # set by reach.reachable
        self.game_reach = None
        self.initial_q = self.step.initial(game.initial)
        self.initial = enc.state_add(game.initial, self.initial_q)

    def backs(self, x) -> "BackView":
        """``step.back(x)`` as each group's successors read it, computed on demand."""
        return BackView(self, x)

    def turn_is(self, player: int):
        return self._turn[player]

    def check_time(self, phase: str, partial: dict | None = None) -> None:
        report(phase, **(partial or {}))
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise TimeLimit(f"time limit reached during {phase}", partial=partial or {})

    def value_at_initial(self, v) -> float:
        return v.eval(self.enc.full_assignment(self.game.initial, self.initial_q))


class BackView:
    """``step.back(x)`` for one set or value ``x``, as each group reads it.

    With a composed task, a group's step moves only some parts (``Context.back_parts``),
    and stepping only those is cheaper and equal to the whole step on every reachable
    product state: results are valid there only, and every caller masks them by a
    subset of the reachable states. One ADD per distinct set of parts, cached.
    """

    def __init__(self, ctx: Context, x):
        self.ctx, self.x = ctx, x
        self._cache: dict = {}

    def of(self, g: Group):
        key = self.ctx.back_parts[g.index]
        u = self._cache.get(key)
        if u is None:
            u = self._cache[key] = self.ctx.step.back(self.x, key)
        return u
