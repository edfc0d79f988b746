"""The finite-domain encoding: fluent atoms -> IR variables, formulas -> IR expressions.

The IR's variables in turn become decision-diagram bits in
:mod:`symsg.symbolic.encoding` (the symbolic engine's binary encoding).

A mutex group becomes one variable (kind ``"group"``) whose values are its
atoms, plus ``<none>`` when it may be empty; every other reachable fluent atom
is a boolean variable (kind ``"atom"``). Static atoms and unreachable atoms
are constants. Conditional literals become :class:`~symsg.model.ir.Assign` s
ordered so that the IR's "first matching assignment wins" rule gives PDDL's
"delete, then add": all adds of an outcome come before all deletes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from symsg.model.effects import Literal
from symsg.model.ground_ast import PAtom, PAnd, PFormula, PNot, AtomText
from symsg.model.invariants import MutexGroup
from symsg.model.ir import FALSE, TRUE, Assign, Eq, Expr, Variable, conj, disj, neg

NONE = "<none>"


def _ident(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]+", "_", text).strip("_") or "v"


@dataclass(frozen=True, eq=False)
class FiniteDomain:
    """Where each atom lives: ``loc[atom] = (variable index, value index)``."""

    variables: tuple[Variable, ...]
    loc: dict[AtomText, tuple[int, int]] = field(repr=False)
    #: constant atoms: static facts (True); everything else not in ``loc`` is False
    constant_true: frozenset[AtomText] = frozenset()
    #: group variables that have a ``<none>`` value: var index -> value index of <none>
    none_value: dict[int, int] = field(default_factory=dict, repr=False)
    #: index of the first variable of this encoding in the game (turn variables come first)
    offset: int = 0

    def atom(self, text: AtomText) -> Expr:
        if text in self.loc:
            return Eq(*self.loc[text])
        return TRUE if text in self.constant_true else FALSE

    def formula(self, f: PFormula) -> Expr:
        if isinstance(f, PAtom):
            return self.atom(f.name)
        if isinstance(f, PNot):
            return neg(self.formula(f.arg))
        parts = [self.formula(a) for a in f.args]
        return conj(*parts) if isinstance(f, PAnd) else disj(*parts)

    def initial(self, true_atoms) -> tuple[int, ...]:
        """Value indices of the state whose true fluent atoms are ``true_atoms``."""
        values = []
        for i, v in enumerate(self.variables):
            if v.kind == "group":
                hit = [j for j, a in enumerate(v.atoms) if a is not None and a in true_atoms]
                values.append(hit[0] if hit else self.none_value[i + self.offset])
            else:
                values.append(1 if v.atoms[1] in true_atoms else 0)
        return tuple(values)

    def assigns(self, literals: tuple[Literal, ...]) -> tuple[Assign, ...]:
        """IR assignments of one outcome: adds first (they win), then effective deletes."""
        out: list[Assign] = []
        for lit in literals:
            if lit.add and lit.atom in self.loc:
                var, val = self.loc[lit.atom]
                out.append(Assign(var, val, self.formula(lit.cond)))
        for lit in literals:
            if lit.add or lit.atom not in self.loc:
                continue
            var, val = self.loc[lit.atom]
            if self.variables[var - self.offset].kind == "group":
                if var not in self.none_value:
                    continue      # exactly-one group: every effective delete comes with an add
                out.append(Assign(var, self.none_value[var],
                                  conj(self.formula(lit.cond), Eq(var, val))))
            else:
                out.append(Assign(var, 0, self.formula(lit.cond)))
        return _drop_dead(out)


def _drop_dead(assigns: list[Assign]) -> tuple[Assign, ...]:
    """Remove assignments that can never win (after an unconditional one to the same variable)."""
    done: set[int] = set()
    out = []
    for a in assigns:
        if a.var in done or a.cond == FALSE:
            continue
        if a.cond == TRUE:
            done.add(a.var)
        if a not in out:
            out.append(a)
    return tuple(out)


def make_finite_domain(atoms: tuple[AtomText, ...], groups: list[MutexGroup],
                  static_true: frozenset[AtomText], offset: int) -> FiniteDomain:
    """Variables for ``atoms`` (groups, then booleans, in the order of their first atom)."""
    rank = {a: i for i, a in enumerate(atoms)}
    grouped = {a for g in groups for a in g.atoms}
    items: list[tuple[int, Variable]] = []
    used: set[str] = set()

    def fresh(name: str) -> str:
        base, n = _ident(name), 2
        out = base
        while out in used:
            out, n = f"{base}_{n}", n + 1
        used.add(out)
        return out

    for g in groups:
        vals = list(g.atoms) + ([NONE] if g.none else [])
        items.append((rank[g.atoms[0]], Variable(fresh(g.name or g.atoms[0]), tuple(vals), "group",
                                                 tuple(g.atoms) + ((None,) if g.none else ()))))
    for a in atoms:
        if a not in grouped:
            items.append((rank[a], Variable(fresh(a), ("false", "true"), "atom", (None, a))))
    items.sort(key=lambda t: t[0])
    variables = tuple(v for _, v in items)
    loc: dict[AtomText, tuple[int, int]] = {}
    none_value: dict[int, int] = {}
    for i, v in enumerate(variables):
        idx = offset + i
        if v.kind == "group":
            for j, a in enumerate(v.atoms):
                if a is None:
                    none_value[idx] = j
                else:
                    loc[a] = (idx, j)
        else:
            loc[v.atoms[1]] = (idx, 1)
    return FiniteDomain(variables, loc, frozenset(static_true), none_value, offset)
