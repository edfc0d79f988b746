"""The PDDL abstract syntax tree: what the parser produces and the grounder reads.

Frozen dataclasses. Every node carries a :class:`~symsg.errors.Span` that is
excluded from equality and hashing, so that ``parse(format(ast)) == ast`` holds
although the positions differ. Names are lower-cased at parse time (PDDL is
case-insensitive); variables are stored without their ``?``. Probabilities are
exact :class:`fractions.Fraction` values (``0.9`` and ``9/10`` are equal).

This module is a contract between ``symsg.frontend`` (parser, formatter,
checks) and ``symsg.model`` (grounding): change it in both places at once.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Union

from symsg.errors import Span


def _span() -> Span | None:
    return field(default=None, compare=False, hash=False, repr=False)


# ---------------------------------------------------------------- terms

@dataclass(frozen=True)
class Variable:
    """``?x`` (stored as ``x``)."""

    name: str
    span: Span | None = _span()


@dataclass(frozen=True)
class Constant:
    """An object or constant name used as a term."""

    name: str
    span: Span | None = _span()


Term = Union[Variable, Constant]


@dataclass(frozen=True)
class TypedName:
    """One entry of a typed list: ``name - type`` or ``name - (either t1 t2)``.

    ``types`` is ``("object",)`` when no type is given; ``name`` has no ``?``
    for variables (the list's kind says whether they are variables).
    """

    name: str
    types: tuple[str, ...] = ("object",)
    span: Span | None = _span()


# ---------------------------------------------------------------- formulas (goal descriptions)

@dataclass(frozen=True)
class Atom:
    """``(pred t1 ... tn)``."""

    predicate: str
    args: tuple[Term, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True)
class Equals:
    """``(= t1 t2)`` (requirement :equality)."""

    left: Term
    right: Term
    span: Span | None = _span()


@dataclass(frozen=True)
class Not:
    arg: "Formula"
    span: Span | None = _span()


@dataclass(frozen=True)
class And:
    """``(and f1 ... fn)``; ``And(())`` is true."""

    args: tuple["Formula", ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True)
class Or:
    """``(or f1 ... fn)``; ``Or(())`` is false."""

    args: tuple["Formula", ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True)
class Imply:
    left: "Formula"
    right: "Formula"
    span: Span | None = _span()


@dataclass(frozen=True)
class Exists:
    params: tuple[TypedName, ...]
    body: "Formula"
    span: Span | None = _span()


@dataclass(frozen=True)
class Forall:
    params: tuple[TypedName, ...]
    body: "Formula"
    span: Span | None = _span()


Formula = Union[Atom, Equals, Not, And, Or, Imply, Exists, Forall]


# ---------------------------------------------------------------- effects

@dataclass(frozen=True)
class AddEffect:
    """A positive literal in an effect: the atom becomes true."""

    atom: Atom
    span: Span | None = _span()


@dataclass(frozen=True)
class DeleteEffect:
    """``(not (p ...))`` in an effect: the atom becomes false."""

    atom: Atom
    span: Span | None = _span()


@dataclass(frozen=True)
class AndEffect:
    items: tuple["Effect", ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True)
class WhenEffect:
    """``(when condition effect)`` (requirement :conditional-effects)."""

    condition: Formula
    effect: "Effect"
    span: Span | None = _span()


@dataclass(frozen=True)
class ForallEffect:
    params: tuple[TypedName, ...]
    effect: "Effect"
    span: Span | None = _span()


@dataclass(frozen=True)
class ProbBranch:
    """One ``p e`` pair of a probabilistic effect; ``span`` covers the probability."""

    prob: Fraction
    effect: "Effect"
    span: Span | None = _span()


@dataclass(frozen=True)
class ProbabilisticEffect:
    """PPDDL ``(probabilistic p1 e1 ... pk ek)``; a sum below 1 leaves the rest as "no change"."""

    branches: tuple[ProbBranch, ...]
    span: Span | None = _span()


@dataclass(frozen=True)
class IncreaseEffect:
    """``(increase (total-cost) k)`` (requirement :action-costs); only total-cost is supported."""

    function: str
    amount: Fraction
    span: Span | None = _span()
    #: the fluent as the file wrote it when that was not (increase (total-cost) k): "reward"
    #: for PPDDL's (decrease (reward) k), which symsg reads as a cost k (not compared)
    written: str | None = field(default=None, compare=False, hash=False, repr=False)
    #: IPC 2008's cost from a static function, (increase (total-cost) (road-length ?a ?b)):
    #: the function term (``amount`` is then 0); its values are the problem's ``function_values``
    amount_function: Atom | None = None


Effect = Union[AddEffect, DeleteEffect, AndEffect, WhenEffect, ForallEffect, ProbabilisticEffect,
               IncreaseEffect]


# ---------------------------------------------------------------- domain

@dataclass(frozen=True)
class TypeDecl:
    """A declared type and its parent types (``either`` parents allowed; default ``object``).

    ``implicit`` marks a type the file uses without declaring it: MA-PDDL's predefined
    ``agent``, or a parent type that is not declared itself (a subtype of ``object``, with
    a warning from the checks). The parser adds them; they are not compared.
    """

    name: str
    parents: tuple[str, ...] = ("object",)
    span: Span | None = _span()
    implicit: bool = field(default=False, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class PredicateDecl:
    name: str
    params: tuple[TypedName, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True)
class FunctionDecl:
    """A numeric function of ``:functions``; symsg uses only ``(total-cost)``."""

    name: str
    params: tuple[TypedName, ...] = ()
    span: Span | None = _span()


@dataclass(frozen=True)
class ActionDecl:
    """An action schema. ``agent`` is MA-PDDL's ``:agent ?a - type``: the type says the player.

    ``agent`` is None only when the file has no ``:agent``; the grounder turns that into an
    error that says how to add one.
    """

    name: str
    agent: TypedName | None
    parameters: tuple[TypedName, ...] = ()
    precondition: Formula | None = None
    effect: Effect | None = None
    span: Span | None = _span()


@dataclass(frozen=True)
class Domain:
    name: str
    requirements: tuple[str, ...] = ()        # without the leading ':', e.g. "probabilistic-effects"
    types: tuple[TypeDecl, ...] = ()
    constants: tuple[TypedName, ...] = ()
    predicates: tuple[PredicateDecl, ...] = ()
    functions: tuple[FunctionDecl, ...] = ()
    actions: tuple[ActionDecl, ...] = ()
    span: Span | None = _span()
    #: path of the file it was read from (not compared)
    path: str | None = field(default=None, compare=False, hash=False, repr=False)
    #: the (normalised) text it was parsed from, for diagnostics (not compared; added by the
    #: frontend, backward compatible)
    source: str | None = field(default=None, compare=False, hash=False, repr=False)


# ---------------------------------------------------------------- problem

@dataclass(frozen=True)
class Turns:
    """The problem's turn model: ``(:turns MODEL [:first robot|human] [:pass-when-stuck])``.

    ``kind`` is one of ``alternate``, ``ratio`` (params ``(R, H)``), ``human-stop``
    (params ``(p,)``, a Fraction), ``human-budget`` (params ``(k,)``).
    """

    kind: str = "alternate"
    params: tuple = ()
    first: str = "robot"
    pass_when_stuck: bool = False
    span: Span | None = _span()


@dataclass(frozen=True)
class Metric:
    """``(:metric minimize (total-cost))``."""

    direction: str            # "minimize" | "maximize"
    function: str             # "total-cost"
    span: Span | None = _span()
    #: written as PPDDL's (:metric maximize (reward)), read as minimize (total-cost) (not compared)
    reward: bool = field(default=False, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Problem:
    name: str
    domain_name: str
    requirements: tuple[str, ...] = ()
    objects: tuple[TypedName, ...] = ()
    init: tuple[Atom, ...] = ()               # true ground atoms; numeric inits like (= (total-cost) 0) dropped
    goal: Formula | None = None
    metric: Metric | None = None
    turns: Turns | None = None
    span: Span | None = _span()
    path: str | None = field(default=None, compare=False, hash=False, repr=False)
    #: the (normalised) text it was parsed from, for diagnostics (not compared)
    source: str | None = field(default=None, compare=False, hash=False, repr=False)
    #: PPDDL's (:goal-reward R); symsg reads rewards as costs and does not use it (docs/pddl.md)
    goal_reward: Fraction | None = None
    #: values of static cost functions from :init, ``(= (road-length a b) 12)``
    function_values: tuple[tuple[Atom, Fraction], ...] = ()
