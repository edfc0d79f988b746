"""Spec files: named propositions followed by the LTLf task formula.

A spec file (``.ltlf``) is zero or more definitions ``name := formula``
followed by the task formula; each definition conventionally sits on its own
line (no separator is needed: ``;`` and ``#`` start comments).  Example, the
paper's arch task (section II)::

    support1 := (at red l2) | (at yellow l2)
    support2 := (at red l3) | (at yellow l3)
    blue_top := (at blue l4)
    F(support1 & support2 & blue_top) & G(!(support1 & support2) -> !blue_top)

Rules, checked here with a span on the offending text: a definition is
propositional (no temporal operator, no ``last``); a name is defined at most
once; a definition may use only names defined *above* it (so there are no
cycles).  Undefined identifiers are left as atoms for the model layer to
resolve (labels such as ``goalterm``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from symsg.errors import Note, SemanticError, Span, did_you_mean
from symsg.logic.ltlf_ast import Formula, LAtom, first_temporal, substitute, walk
from symsg.logic.ltlf_parser import normalise_text, parse_ltlf, parse_tree  # noqa: F401
from symsg.logic.printer import to_text

_OPERATOR_NAMES = {"LNext": "X", "LWeakNext": "WX", "LEventually": "F", "LAlways": "G",
                   "LUntil": "U", "LRelease": "R", "LWeakUntil": "W", "LLast": "last"}


@dataclass(frozen=True)
class Spec:
    """A parsed spec file: ``definitions`` in file order, then the task ``formula``."""

    definitions: tuple[tuple[str, Formula], ...]
    formula: Formula
    path: str = "<string>"
    source: str = field(default="", repr=False, compare=False)
    #: first occurrence of each atom name (definition bodies and formula), for diagnostics
    atom_spans: dict[str, Span] = field(default_factory=dict, repr=False, compare=False)
    #: where each named proposition is defined (its name in ``name := ...``)
    definition_spans: dict[str, Span] = field(default_factory=dict, repr=False, compare=False)

    @property
    def names(self) -> tuple[str, ...]:
        """The defined proposition names, in file order."""
        return tuple(name for name, _ in self.definitions)

    def definition(self, name: str) -> Formula:
        """The body of ``name`` as written (it may use earlier names)."""
        for n, body in self.definitions:
            if n == name:
                return body
        err = SemanticError(f"no proposition named '{name}' is defined in {self.path}")
        hint = did_you_mean(name, self.names)
        if hint:
            err.with_help(f"did you mean '{hint}'?")
        raise err

    def expand(self, name: str) -> Formula:
        """The definition of ``name`` with every defined name replaced, recursively.

        The result mentions only ground atoms and identifiers that are not defined
        here (labels such as ``goalterm``).
        """
        expanded: dict[str, Formula] = {}
        for n, body in self.definitions:
            expanded[n] = substitute(body, expanded)
            if n == name:
                return expanded[n]
        return self.definition(name)  # raises with a hint

    def expanded_formula(self) -> Formula:
        """The task formula with every definition substituted."""
        expanded: dict[str, Formula] = {}
        for n, body in self.definitions:
            expanded[n] = substitute(body, expanded)
        return substitute(self.formula, expanded)

    def to_text(self) -> str:
        """The spec in file syntax (re-parses to an equal Spec)."""
        lines = [f"{n} := {to_text(body)}" for n, body in self.definitions]
        lines.append(to_text(self.formula))
        return "\n".join(lines) + "\n"


def _check_definitions(raw, formula: Formula, path: str, source: str) -> Spec:
    all_names = {d.name: d for d in raw}
    defined: dict[str, Span] = {}
    for d in raw:
        if d.name in defined:
            first = defined[d.name]
            raise SemanticError(f"'{d.name}' is defined twice", d.span, source=source,
                                notes=[Note("note", f"first defined at {first.line}:{first.col}")])
        temporal = first_temporal(d.body)
        if temporal is not None:
            op = _OPERATOR_NAMES.get(type(temporal).__name__, type(temporal).__name__)
            raise SemanticError(f"the definition of '{d.name}' must be propositional, "
                                f"but uses '{op}'", temporal.span or d.span, source=source,
                                notes=[Note("help", "write temporal operators in the task "
                                                    "formula; definitions name state "
                                                    "properties")])
        for g in walk(d.body):
            if isinstance(g, LAtom) and g.name in all_names and g.name not in defined:
                if g.name == d.name:
                    raise SemanticError(f"'{d.name}' is defined in terms of itself",
                                        g.span or d.span, source=source)
                later = all_names[g.name].span
                raise SemanticError(f"'{g.name}' is used before its definition", g.span or d.span,
                                    source=source,
                                    notes=[Note("help", f"move the definition at {later.line}:"
                                                        f"{later.col} above this line")])
        defined[d.name] = d.span
    atom_spans: dict[str, Span] = {}
    for body in [d.body for d in raw] + [formula]:
        for g in walk(body):
            if isinstance(g, LAtom) and g.span is not None:
                atom_spans.setdefault(g.name, g.span)
    return Spec(definitions=tuple((d.name, d.body) for d in raw), formula=formula, path=path,
                source=source, atom_spans=atom_spans, definition_spans=defined)


def parse_spec(text: str, path: str = "<string>") -> Spec:
    """Parse a spec file's text (definitions, then the task formula)."""
    source = normalise_text(text)
    raw, formula = parse_tree(source, path, "spec")
    return _check_definitions(raw, formula, path, source)


def read_spec(path: str) -> Spec:
    """Read and parse a spec file (UTF-8, BOM and CRLF line endings accepted; a byte that is
    not UTF-8 is reported at its line and column)."""
    from symsg.frontend.source import read_source

    return parse_spec(read_source(str(path)), str(path))
