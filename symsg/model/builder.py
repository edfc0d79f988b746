"""Build a game IR directly from Python, for models that are not written in PDDL.

Games written in PDDL are built by :mod:`symsg.model.from_pddl`.

Example (a robot that may slip, against a human who may undo its work)::

    from symsg import GameBuilder
    b = GameBuilder("toy")
    pos = b.variable("pos", ["a", "b", "goal"], initial="a")
    b.action("robot", "advance", guard=pos.eq("a"),
             outcomes=[(0.9, {pos: "b"}), (0.1, {})])
    b.action("robot", "finish", guard=pos.eq("b"), outcomes=[(1.0, {pos: "goal"})])
    b.action("human", "undo", guard=pos.eq("b"), outcomes=[(0.5, {pos: "a"}), (0.5, {})])
    b.action("human", "wait", guard=~pos.eq("b"), outcomes=[(1.0, {})])
    game = b.build(target=pos.eq("goal"))        # task F(pos = goal)

The turn model is ``alternate`` (robot first unless ``first="human"``):
control changes after every action, as in the paper's 1:1 games.
Conditions are :class:`Cond` objects combined with ``&``, ``|`` and ``~``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from symsg.errors import InputError
from symsg.model import ir


@dataclass(frozen=True)
class Cond:
    """A condition on the state, combinable with ``&``, ``|``, ``~``."""

    expr: ir.Expr

    def __and__(self, other: "Cond") -> "Cond":
        return Cond(ir.conj(self.expr, other.expr))

    def __or__(self, other: "Cond") -> "Cond":
        return Cond(ir.disj(self.expr, other.expr))

    def __invert__(self) -> "Cond":
        return Cond(ir.neg(self.expr))


TRUE = Cond(ir.TRUE)


@dataclass(frozen=True)
class VarHandle:
    index: int
    name: str
    values: tuple[str, ...]

    def value_index(self, value) -> int:
        if isinstance(value, bool):
            value = "true" if value else "false"
        if isinstance(value, int) and not isinstance(value, bool) and value not in self.values:
            if 0 <= value < len(self.values):
                return value
        try:
            return self.values.index(str(value))
        except ValueError:
            raise InputError(f"variable '{self.name}' has no value {value!r}; "
                             f"its values are {', '.join(self.values)}") from None

    def eq(self, value) -> Cond:
        """The condition ``self == value``."""
        return Cond(ir.Eq(self.index, self.value_index(value)))


class GameBuilder:
    """Collects variables and actions, then :meth:`build` s an IR :class:`~symsg.model.ir.Game`."""

    def __init__(self, name: str = "game", first: str = "robot"):
        if first not in ir.PLAYERS:
            raise InputError(f"first mover must be 'robot' or 'human', not {first!r}")
        self.name = name
        self._vars: list[ir.Variable] = [ir.Variable("turn", ("robot", "human"), "turn")]
        self._init: list[int] = [ir.PLAYERS.index(first)]
        self._actions: list[ir.Action] = []
        self._labels: list[tuple[str, ir.Expr]] = []

    def variable(self, name: str, values: Sequence[str] | int, initial=None) -> VarHandle:
        """A finite-domain variable; ``values`` is a list of names or a count (0..n-1)."""
        vals = tuple(str(v) for v in (range(values) if isinstance(values, int) else values))
        if not vals:
            raise InputError(f"variable '{name}' needs at least one value")
        if any(v.name == name for v in self._vars):
            raise InputError(f"variable '{name}' is defined twice")
        h = VarHandle(len(self._vars), name, vals)
        self._vars.append(ir.Variable(name, vals, "atom" if vals == ("false", "true") else "group"))
        self._init.append(0 if initial is None else h.value_index(initial))
        return h

    def boolean(self, name: str, initial: bool = False) -> VarHandle:
        return self.variable(name, ("false", "true"), initial)

    def label(self, name: str, cond: Cond) -> None:
        self._labels.append((name, cond.expr))

    def action(self, player: str, name: str, guard: Cond = TRUE,
               outcomes: Sequence[tuple[float, Mapping[VarHandle, object]]] = ((1.0, {}),),
               cost: float = 0.0) -> None:
        """An action of ``player`` ("robot"/"human"): enabled on its turn when ``guard`` holds.

        ``outcomes`` lists ``(probability, {variable: new value})``; probabilities must sum
        to 1 (within 1e-9). Control passes to the other player after the action.
        """
        if player not in ir.PLAYERS:
            raise InputError(f"player must be 'robot' or 'human', not {player!r}")
        p = ir.PLAYERS.index(player)
        total = sum(float(pr) for pr, _ in outcomes)
        if any(float(pr) < 0 for pr, _ in outcomes) or abs(total - 1.0) > 1e-9:
            raise InputError(f"action '{name}': outcome probabilities must be >= 0 and sum to 1 "
                             f"(they sum to {total})")
        outs = []
        for pr, changes in outcomes:
            if float(pr) == 0:
                continue
            assigns = [ir.Assign(h.index, h.value_index(v)) for h, v in changes.items()]
            assigns.append(ir.Assign(0, 1 - p))
            outs.append(ir.Outcome(float(pr), tuple(assigns)))
        guard_expr = ir.conj(ir.Eq(0, p), guard.expr)
        self._actions.append(ir.Action(name, p, guard_expr, tuple(outs), float(cost), name.split()[0],
                                       tuple(name.split()[1:])))

    def build(self, target: Cond | None = None, automaton: ir.Automaton | None = None) -> ir.Game:
        """The game with task ``F target`` (or an explicit automaton over IR expressions)."""
        if (target is None) == (automaton is None):
            raise InputError("give exactly one of target= or automaton=")
        aut = automaton if automaton is not None else ir.Automaton.eventually(target.expr)
        labels = list(self._labels)
        if target is not None and not any(n == "target" for n, _ in labels):
            labels.append(("target", target.expr))
        game = ir.Game(tuple(self._vars), tuple(self._init), 0, tuple(self._actions), aut,
                       tuple(labels), self.name)
        game.validate()
        return game
