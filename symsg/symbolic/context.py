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
from .transitions import Group, ProductStep, build_groups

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
        self.reach = None            # set by reach.reachable
        self.game_reach = None
        self.initial_q = self.step.initial(game.initial)
        self.initial = enc.state_add(game.initial, self.initial_q)

    def turn_is(self, player: int):
        return self._turn[player]

    def check_time(self, phase: str, partial: dict | None = None) -> None:
        report(phase, **(partial or {}))
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise TimeLimit(f"time limit reached during {phase}", partial=partial or {})

    def value_at_initial(self, v) -> float:
        return v.eval(self.enc.full_assignment(self.game.initial, self.initial_q))
