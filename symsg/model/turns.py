"""Turn models (docs/semantics.md section 3) compiled into state variables, guards and assignments.

The model comes checked from the problem or ``--turns`` (:mod:`symsg.frontend.turn_syntax`).

Every model has the variable ``turn`` (values robot, human; always variable 0)
and adds to each action's guard "it is the owner's turn" and to each outcome
the hand-over of control:

* ``alternate``: control flips after every action.
* ``ratio R H``: the player in control acts R (robot) or H (human) times in a
  row; ``turn_count`` counts the actions taken since control last changed
  hands and resets to 0 when it does (no banking of turns).
* ``human-stop p``: after each human action, with probability p the flag
  ``human_stopped`` is set for good; from then on every robot action keeps
  the turn (the robot acts alone).
* ``human-budget k``: ``human_budget`` counts the human actions left (k
  initially); a human action uses one; the robot hands over only while some
  are left.

With ``pass_when_stuck`` each player gets an action ``<pass robot>`` /
``<pass human>`` enabled exactly when that player is to move and no other
action of theirs is enabled; it changes no atom and hands control over like
any action of that player (so a passing human may stop, or use budget).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction

from symsg.errors import SemanticError
from symsg.frontend.pddl_ast import Turns
from symsg.model.ir import (
    FALSE, HUMAN, PLAYERS, ROBOT, Action, Assign, Eq, Expr, Outcome, Variable, conj, disj, neg,
)

TURN = 0
KINDS = ("alternate", "ratio", "human-stop", "human-budget")


def _int_param(turns: Turns, value, what: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, Fraction)) or int(value) != value:
        raise SemanticError(f"{what} must be an integer, got {value}", turns.span)
    if value < minimum:
        raise SemanticError(f"{what} must be at least {minimum}, got {value}", turns.span)
    return int(value)


@dataclass(frozen=True)
class TurnModel:
    """A checked turn model with its state variables (indices 0.. in the game)."""

    kind: str
    first: int
    pass_when_stuck: bool
    robot_run: int = 1           # ratio R
    human_run: int = 1           # ratio H
    stop: Fraction = Fraction(0)  # human-stop p
    budget: int = 0              # human-budget k

    @property
    def variables(self) -> tuple[Variable, ...]:
        out = [Variable("turn", PLAYERS, "turn", (None, None))]
        if self._counter_size > 1:
            n = self._counter_size
            out.append(Variable("turn_count", tuple(str(i) for i in range(n)), "counter",
                                (None,) * n))
        if self.kind == "human-stop":
            out.append(Variable("human_stopped", ("false", "true"), "flag", (None, None)))
        if self.kind == "human-budget" and self.budget > 0:
            n = self.budget + 1
            out.append(Variable("human_budget", tuple(str(i) for i in range(n)), "counter",
                                (None,) * n))
        return tuple(out)

    @property
    def _counter_size(self) -> int:
        return max(self.robot_run, self.human_run) if self.kind == "ratio" else 1

    @property
    def initial(self) -> tuple[int, ...]:
        first = self.first
        if self.kind == "human-budget" and self.budget == 0:
            first = ROBOT
        out = [first]
        if self._counter_size > 1:
            out.append(0)
        if self.kind == "human-stop":
            out.append(0)
        if self.kind == "human-budget" and self.budget > 0:
            out.append(self.budget)
        return tuple(out)

    def _index(self, name: str) -> int:
        return [v.name for v in self.variables].index(name)

    def guard(self, player: int) -> Expr:
        """Who may act: the owner's turn (and, for human-budget, some budget left)."""
        g = Eq(TURN, player)
        if player == HUMAN and self.kind == "human-budget":
            if self.budget == 0:
                return FALSE
            return conj(g, neg(Eq(self._index("human_budget"), 0)))
        if player == HUMAN and self.kind == "human-stop":
            return conj(g, Eq(self._index("human_stopped"), 0))
        return g

    def outcomes(self, player: int, outcome: Outcome) -> list[Outcome]:
        """``outcome`` with the hand-over of control added (possibly split in two)."""
        other = 1 - player
        a = list(outcome.assigns)
        if self.kind == "alternate":
            return [replace(outcome, assigns=tuple(a + [Assign(TURN, other)]))]
        if self.kind == "ratio":
            run = self.robot_run if player == ROBOT else self.human_run
            if self._counter_size == 1 or run == 1:
                return [replace(outcome, assigns=tuple(a + [Assign(TURN, other)]))]
            c = self._index("turn_count")
            extra = [Assign(c, j + 1, Eq(c, j)) for j in range(run - 1)]
            extra += [Assign(TURN, other, Eq(c, run - 1)), Assign(c, 0, Eq(c, run - 1))]
            return [replace(outcome, assigns=tuple(a + extra))]
        if self.kind == "human-stop":
            f = self._index("human_stopped")
            if player == ROBOT:
                return [replace(outcome, assigns=tuple(a + [Assign(TURN, HUMAN, Eq(f, 0))]))]
            p = float(self.stop)
            out = []
            if p < 1:
                out.append(replace(outcome, prob=outcome.prob * (1 - p),
                                   assigns=tuple(a + [Assign(TURN, ROBOT)])))
            if p > 0:
                out.append(Outcome(outcome.prob * p, tuple(a + [Assign(TURN, ROBOT), Assign(f, 1)]),
                                   (outcome.label + " " if outcome.label else "") + "human stops"))
            return out
        # human-budget
        if self.budget == 0:
            return [outcome]          # only the robot acts, and it keeps the turn
        b = self._index("human_budget")
        if player == ROBOT:
            return [replace(outcome, assigns=tuple(a + [Assign(TURN, HUMAN, neg(Eq(b, 0)))]))]
        extra = [Assign(b, j - 1, Eq(b, j)) for j in range(1, self.budget + 1)]
        return [replace(outcome, assigns=tuple(a + [Assign(TURN, ROBOT)] + extra))]

    def apply(self, action: Action) -> Action | None:
        """``action`` with its owner's turn in the guard and the hand-over in every outcome."""
        g = self.guard(action.player)
        if g == FALSE:
            return None
        outs = [o2 for o in action.outcomes for o2 in self.outcomes(action.player, o)]
        return replace(action, guard=conj(g, action.guard), outcomes=tuple(outs))

    def pass_actions(self, base: list[Action]) -> list[Action]:
        """The ``pass`` actions (``base``: the domain's actions without turn guards)."""
        out = []
        for player in (ROBOT, HUMAN):
            stuck = neg(disj(*(a.guard for a in base if a.player == player)))
            act = Action(f"<pass {PLAYERS[player]}>", player, stuck, (Outcome(1.0, (), "pass"),),
                         0.0, "<pass>", (PLAYERS[player],))
            applied = self.apply(act)
            if applied is not None and applied.guard != FALSE:
                out.append(applied)
        return out


def turn_model(turns: Turns | None) -> TurnModel:
    """Check a :class:`Turns` declaration (default: alternate, robot first)."""
    if turns is None:
        return TurnModel("alternate", ROBOT, False)
    kind = turns.kind.lower()
    if kind not in KINDS:
        raise SemanticError(f"unknown turn model '{turns.kind}'", turns.span).with_help(
            "expected one of " + ", ".join(KINDS))
    if turns.first not in PLAYERS:
        raise SemanticError(f"the first player must be robot or human, got '{turns.first}'",
                            turns.span)
    first = PLAYERS.index(turns.first)
    params = tuple(turns.params)
    expected = {"alternate": 0, "ratio": 2, "human-stop": 1, "human-budget": 1}[kind]
    if len(params) != expected:
        raise SemanticError(f"turn model '{kind}' takes {expected} parameter(s), got {len(params)}",
                            turns.span)
    if kind == "ratio":
        r = _int_param(turns, params[0], "the robot's number of turns R", 1)
        h = _int_param(turns, params[1], "the human's number of turns H", 1)
        return TurnModel(kind, first, turns.pass_when_stuck, robot_run=r, human_run=h)
    if kind == "human-stop":
        try:
            p = Fraction(params[0])
        except (TypeError, ValueError):
            raise SemanticError(f"the stop probability must be a number, got {params[0]}",
                                turns.span) from None
        if not 0 <= p <= 1:
            raise SemanticError(f"the stop probability must lie in [0, 1], got {params[0]}",
                                turns.span)
        return TurnModel(kind, first, turns.pass_when_stuck, stop=p)
    if kind == "human-budget":
        k = _int_param(turns, params[0], "the human's budget k", 0)
        return TurnModel(kind, first, turns.pass_when_stuck, budget=k)
    return TurnModel(kind, first, turns.pass_when_stuck)
