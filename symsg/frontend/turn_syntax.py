"""The syntax of a turn model: checks shared by the ``:turns`` section and ``--turns``.

docs/semantics.md section 3 defines the models; this module only checks that a model's name
and parameters make sense and builds the :class:`~symsg.frontend.pddl_ast.Turns` value,
which :mod:`symsg.model.turns` compiles into the game's state variables and guards. The
problem-file syntax is ``(:turns MODEL [:first robot|human] [:pass-when-stuck])`` with MODEL
``alternate``, ``(ratio R H)``, ``(human-stop p)`` or ``(human-budget k)``; the command-line
syntax is ``alternate | ratio:R:H | human-stop:P | human-budget:K`` optionally followed by
``,first=human`` (or ``robot``) and/or ``,pass-when-stuck`` (docs/pddl.md).
"""

from __future__ import annotations

from fractions import Fraction

from symsg.errors import InputError, did_you_mean
from symsg.frontend.pddl_ast import Turns

#: model name -> the parameters it takes, as written in a problem file
TURN_MODELS: dict[str, str] = {
    "alternate": "alternate",
    "ratio": "(ratio R H)",
    "human-stop": "(human-stop p)",
    "human-budget": "(human-budget k)",
}
PLAYERS = ("robot", "human")

CLI_FORMS = ("alternate | ratio:R:H | human-stop:P | human-budget:K, optionally followed by "
             "',first=human' and/or ',pass-when-stuck' (e.g. 'ratio:2:1,first=human')")


class TurnsProblem(ValueError):
    """A bad turn model; ``where`` is None for the model's name, else a parameter's index."""

    def __init__(self, message: str, where: int | None = None, help: str | None = None):
        super().__init__(message)
        self.message = message
        self.where = where
        self.help = help


def _number(text: str, index: int) -> Fraction:
    try:
        return Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise TurnsProblem(f"'{text}' is not a number", index) from None


def _integer(text: str, index: int, what: str, minimum: int) -> int:
    value = _number(text, index)
    if value.denominator != 1 or value < minimum or "." in text or "/" in text:
        raise TurnsProblem(f"{what} must be an integer >= {minimum}, got '{text}'", index)
    return int(value)


def validate_model(kind: str, params: list[str]) -> tuple:
    """The parameters of model ``kind`` (lower-case) from their texts, or raise TurnsProblem."""
    if kind not in TURN_MODELS:
        guess = did_you_mean(kind, TURN_MODELS)
        raise TurnsProblem(f"unknown turn model '{kind}'", None,
                           f"did you mean '{guess}'?" if guess else
                           "the turn models are " + ", ".join(TURN_MODELS.values()))
    arity = {"alternate": 0, "ratio": 2, "human-stop": 1, "human-budget": 1}[kind]
    if len(params) != arity:
        where = None if len(params) < arity else arity
        raise TurnsProblem(f"turn model '{kind}' takes {arity} parameter"
                           f"{'s' if arity != 1 else ''}, got {len(params)}", where,
                           f"write {TURN_MODELS[kind]}")
    if kind == "ratio":
        return (_integer(params[0], 0, "R (robot turns)", 1),
                _integer(params[1], 1, "H (human turns)", 1))
    if kind == "human-stop":
        p = _number(params[0], 0)
        if not 0 < p <= 1:
            raise TurnsProblem(f"the stop probability p must satisfy 0 < p <= 1, got '{params[0]}'", 0)
        return (p,)
    if kind == "human-budget":
        return (_integer(params[0], 0, "the budget k", 0),)
    return ()


def validate_first(player: str) -> str:
    if player not in PLAYERS:
        raise TurnsProblem(f"':first' must be 'robot' or 'human', got '{player}'")
    return player


def parse_turns_option(text: str) -> Turns:
    """The turn model of a ``--turns`` command-line value (syntax in the module docstring)."""
    parts = [p.strip() for p in text.strip().lower().split(",")]

    def fail(message: str) -> InputError:
        return InputError(f"bad --turns value '{text}': {message}").with_help(
            "accepted forms: " + CLI_FORMS)

    head = parts[0].split(":")
    first = "robot"
    pass_when_stuck = False
    seen: set[str] = set()
    for extra in parts[1:]:
        key = extra.split("=", 1)[0].strip()
        if key in seen:
            raise fail(f"'{key}' given twice")
        seen.add(key)
        if key == "first" and "=" in extra:
            try:
                first = validate_first(extra.split("=", 1)[1].strip())
            except TurnsProblem as exc:
                raise fail(exc.message.replace("':first'", "'first'")) from None
        elif extra == "pass-when-stuck":
            pass_when_stuck = True
        else:
            raise fail(f"unknown option '{extra}'")
    try:
        params = validate_model(head[0], head[1:])
    except TurnsProblem as exc:
        raise fail(exc.message + (f" ({exc.help})" if exc.help and exc.where is None else "")) from None
    return Turns(head[0], params, first, pass_when_stuck)

