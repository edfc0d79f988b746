"""Effect expansion: a ground effect tree -> a finite distribution over outcomes.

PPDDL semantics (Younes & Littman 2004): ``(and e1 e2)`` of probabilistic
effects is their independent product; ``(probabilistic p1 e1 ... pk ek)``
picks branch i with probability pi and "no change" with the remainder;
``(when c e)`` gives every literal of ``e`` the condition ``c`` (so a
probabilistic effect inside ``when`` still draws its branch, but the
branch's literals only fire where ``c`` holds). An outcome is a set of
conditional literals (condition, atom, add or delete), to be applied PDDL
style: conditions are read in the pre-state, deletes first, then adds.

Identical outcomes are merged (probabilities added), zero ones dropped, and
probabilities stay exact fractions until the IR is built.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from symsg.errors import Span
from symsg.frontend import pddl_ast as ast
from symsg.model.ground_ast import (
    PTRUE, AtomText, GAdd, GAnd, GDel, GEffect, GProb, GWhen, PFormula, pand,
)


@dataclass(frozen=True)
class Literal:
    """``atom`` becomes true (``add``) or false, if ``cond`` holds in the pre-state."""

    atom: AtomText
    add: bool
    cond: PFormula = PTRUE
    lifted: ast.Atom | None = field(default=None, compare=False, hash=False, repr=False)
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class GroundOutcome:
    prob: Fraction
    literals: tuple[Literal, ...] = ()


_Dist = list[tuple[Fraction, tuple[Literal, ...]]]


def _expand(e: GEffect, cond: PFormula) -> _Dist:
    if isinstance(e, (GAdd, GDel)):
        return [(Fraction(1), (Literal(e.atom, isinstance(e, GAdd), cond, e.lifted, e.span),))]
    if isinstance(e, GAnd):
        dist: _Dist = [(Fraction(1), ())]
        for item in e.items:
            sub = _expand(item, cond)
            dist = [(p * q, lits + more) for p, lits in dist for q, more in sub]
            dist = _merge(dist)
        return dist
    if isinstance(e, GWhen):
        return _expand(e.effect, pand(cond, e.cond))
    if isinstance(e, GProb):
        dist = []
        total = sum((p for p, _ in e.branches), Fraction(0))
        scale = 1 / total if total > 1 else Fraction(1)   # within grounding's 1e-9 tolerance
        for p, branch in e.branches:
            dist.extend((p * scale * q, lits) for q, lits in _expand(branch, cond))
        rest = 1 - total * scale
        if rest > 0:
            dist.append((rest, ()))
        return _merge(dist)
    raise TypeError(f"not a ground effect: {e!r}")


def _normal(lits: tuple[Literal, ...]) -> tuple[Literal, ...]:
    seen: dict[Literal, None] = {}
    for lit in lits:
        seen.setdefault(lit, None)
    return tuple(seen)


def _merge(dist: _Dist) -> _Dist:
    out: dict[frozenset, tuple[Fraction, tuple[Literal, ...]]] = {}
    for p, lits in dist:
        if p <= 0:
            continue
        lits = _normal(lits)
        key = frozenset(lits)
        if key in out:
            out[key] = (out[key][0] + p, out[key][1])
        else:
            out[key] = (p, lits)
    return list(out.values())


def expand_effect(e: GEffect) -> tuple[GroundOutcome, ...]:
    """The outcome distribution of ``e`` (probabilities sum to 1).

    An outcome that adds and deletes the same atom follows PDDL 2.1's delete-then-add
    rule (the atom is true afterwards), whether written so (the frontend checks warn) or
    by a coincidence of grounding (``(not (at ?from)) (at ?to)`` with ``?from = ?to``).
    """
    dist = _expand(e, PTRUE)
    total = sum((p for p, _ in dist), Fraction(0))
    if total != 1:
        raise ValueError(f"outcome probabilities sum to {total}")  # internal: _expand keeps sums
    return tuple(GroundOutcome(p, lits) for p, lits in dist)
