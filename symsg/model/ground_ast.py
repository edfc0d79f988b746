"""The ground AST: variable-free formulas, effects and actions, what grounding hands on.

The lifted AST is :mod:`symsg.frontend.pddl_ast`; :mod:`symsg.model.grounding` makes
this one from it and :mod:`symsg.model.finite_domain` turns it into the IR.

Between the lifted PDDL AST and the finite-domain IR sits a propositional
layer over ground atoms (canonical text ``"(at red l2)"``): preconditions and
effect conditions are :data:`PFormula` s with static predicates and equality
already evaluated, effects are trees of add/delete/when/probabilistic with
``forall`` expanded. Both the relaxed reachability analysis and the invariant
synthesis work on this layer, so it is kept tiny and exact.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Iterable, Iterator, Union

from symsg.errors import Span
from symsg.frontend import pddl_ast as ast

AtomText = str


# ---------------------------------------------------------------- propositional formulas

@dataclass(frozen=True)
class PAtom:
    name: AtomText


@dataclass(frozen=True)
class PNot:
    arg: "PFormula"


@dataclass(frozen=True)
class PAnd:
    args: tuple["PFormula", ...] = ()


@dataclass(frozen=True)
class POr:
    args: tuple["PFormula", ...] = ()


PFormula = Union[PAtom, PNot, PAnd, POr]
PTRUE: PFormula = PAnd(())
PFALSE: PFormula = POr(())


def pand(*args: PFormula) -> PFormula:
    """Flattening conjunction with constant folding and duplicate removal."""
    out: dict[PFormula, None] = {}
    for a in args:
        if a == PFALSE:
            return PFALSE
        for b in (a.args if isinstance(a, PAnd) else (a,)):
            out[b] = None
    return next(iter(out)) if len(out) == 1 else PAnd(tuple(out))


def por(*args: PFormula) -> PFormula:
    """Flattening disjunction with constant folding and duplicate removal."""
    out: dict[PFormula, None] = {}
    for a in args:
        if a == PTRUE:
            return PTRUE
        for b in (a.args if isinstance(a, POr) else (a,)):
            out[b] = None
    return next(iter(out)) if len(out) == 1 else POr(tuple(out))


def pnot(a: PFormula) -> PFormula:
    if a == PTRUE:
        return PFALSE
    if a == PFALSE:
        return PTRUE
    if isinstance(a, PNot):
        return a.arg
    return PNot(a)


def substitute(f: PFormula, known: dict[AtomText, bool]) -> PFormula:
    """``f`` with the atoms of ``known`` replaced by constants (and folded)."""
    if isinstance(f, PAtom):
        if f.name in known:
            return PTRUE if known[f.name] else PFALSE
        return f
    if isinstance(f, PNot):
        return pnot(substitute(f.arg, known))
    if isinstance(f, PAnd):
        return pand(*(substitute(a, known) for a in f.args))
    return por(*(substitute(a, known) for a in f.args))


def holds(f: PFormula, true_atoms) -> bool:
    """Exact value of ``f`` in the state whose true atoms are ``true_atoms`` (closed world)."""
    if isinstance(f, PAtom):
        return f.name in true_atoms
    if isinstance(f, PNot):
        return not holds(f.arg, true_atoms)
    if isinstance(f, PAnd):
        return all(holds(a, true_atoms) for a in f.args)
    return any(holds(a, true_atoms) for a in f.args)


def relaxed_holds(f: PFormula, reached, positive: bool = True) -> bool:
    """Over-approximation of "``f`` may hold in a state whose true atoms are among ``reached``".

    Negation-normal-form reading of the delete relaxation: a positive literal
    needs its atom reached, a negative literal is always possible.
    """
    if isinstance(f, PAtom):
        return f.name in reached if positive else True
    if isinstance(f, PNot):
        return relaxed_holds(f.arg, reached, not positive)
    conj = isinstance(f, PAnd) == positive
    if conj:
        return all(relaxed_holds(a, reached, positive) for a in f.args)
    return any(relaxed_holds(a, reached, positive) for a in f.args)


def atoms_of(f: PFormula) -> Iterator[AtomText]:
    if isinstance(f, PAtom):
        yield f.name
    elif isinstance(f, PNot):
        yield from atoms_of(f.arg)
    else:
        for a in f.args:
            yield from atoms_of(a)


def conjuncts(f: PFormula) -> frozenset[PFormula]:
    """The top-level conjuncts of ``f`` (``f`` itself if it is no conjunction)."""
    return frozenset(f.args) if isinstance(f, PAnd) else frozenset((f,))


def required_true(f: PFormula) -> frozenset[AtomText]:
    """Atoms that every state satisfying ``f`` makes true (top-level positive conjuncts)."""
    return frozenset(c.name for c in conjuncts(f) if isinstance(c, PAtom))


# ---------------------------------------------------------------- ground effects

@dataclass(frozen=True)
class GAdd:
    atom: AtomText
    lifted: ast.Atom | None = field(default=None, compare=False, hash=False, repr=False)
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class GDel:
    atom: AtomText
    lifted: ast.Atom | None = field(default=None, compare=False, hash=False, repr=False)
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class GAnd:
    items: tuple["GEffect", ...] = ()


@dataclass(frozen=True)
class GWhen:
    cond: PFormula
    effect: "GEffect"


@dataclass(frozen=True)
class GProb:
    branches: tuple[tuple[Fraction, "GEffect"], ...]
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


GEffect = Union[GAdd, GDel, GAnd, GWhen, GProb]
GNOOP: GEffect = GAnd(())


def conditional_adds(e: GEffect, cond: PFormula = PTRUE) -> Iterator[tuple[PFormula, AtomText]]:
    """Every (path condition, atom) an effect may add, over all probabilistic branches."""
    if isinstance(e, GAdd):
        yield cond, e.atom
    elif isinstance(e, GAnd):
        for it in e.items:
            yield from conditional_adds(it, cond)
    elif isinstance(e, GWhen):
        yield from conditional_adds(e.effect, pand(cond, e.cond))
    elif isinstance(e, GProb):
        for _, b in e.branches:
            yield from conditional_adds(b, cond)


def effect_atoms(e: GEffect) -> Iterator[AtomText]:
    """Atoms added or deleted anywhere in ``e``."""
    if isinstance(e, (GAdd, GDel)):
        yield e.atom
    elif isinstance(e, GAnd):
        for it in e.items:
            yield from effect_atoms(it)
    elif isinstance(e, GWhen):
        yield from effect_atoms(e.effect)
    elif isinstance(e, GProb):
        for _, b in e.branches:
            yield from effect_atoms(b)


def simplify_effect(e: GEffect, known: dict[AtomText, bool], reached) -> GEffect:
    """Fold known atoms into conditions; drop effects that can never fire or change nothing.

    ``reached`` over-approximates the atoms that can ever be true: an add of an
    unreached atom can never fire (relaxed reachability would have reached it),
    and a delete of an unreached atom changes nothing.
    """
    if isinstance(e, (GAdd, GDel)):
        return e if e.atom in reached else GNOOP
    if isinstance(e, GAnd):
        items = [simplify_effect(i, known, reached) for i in e.items]
        flat: list[GEffect] = []
        for i in items:
            flat.extend(i.items if isinstance(i, GAnd) else (i,))
        return flat[0] if len(flat) == 1 else GAnd(tuple(flat))
    if isinstance(e, GWhen):
        c = substitute(e.cond, known)
        if c == PFALSE or not relaxed_holds(c, reached):
            return GNOOP
        inner = simplify_effect(e.effect, known, reached)
        if inner == GNOOP:
            return GNOOP
        return inner if c == PTRUE else GWhen(c, inner)
    branches = tuple((p, simplify_effect(b, known, reached)) for p, b in e.branches)
    if all(b == GNOOP for _, b in branches):
        return GNOOP
    return GProb(branches, e.span)


# ---------------------------------------------------------------- ground actions

@dataclass(frozen=True)
class GroundAction:
    """One instance of an action schema: the agent (if the domain has agents) first among ``args``."""

    schema: str
    args: tuple[str, ...]
    player: int
    pre: PFormula
    effect: GEffect
    cost: Fraction = Fraction(0)
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)

    @property
    def name(self) -> str:
        return " ".join((self.schema,) + self.args)


def atom_text(predicate: str, args: Iterable[str]) -> AtomText:
    """Canonical text of a ground atom: ``(pred a b)``, lower case, single spaces."""
    return "(" + " ".join((predicate, *args)) + ")"


def split_atom(text: AtomText) -> tuple[str, tuple[str, ...]]:
    """Inverse of :func:`atom_text`."""
    parts = text.strip()[1:-1].split()
    return parts[0], tuple(parts[1:])
