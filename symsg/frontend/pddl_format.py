"""Print a PDDL AST back as PDDL text: ``format_domain``, ``format_problem``.

The output is readable (sections on their own lines, formulas broken and indented when they
do not fit in 88 columns) and round-trips exactly: ``parse(format(ast)) == ast`` (spans
aside), which tests/test_pddl_format.py checks on random ASTs. Probabilities and costs are
printed as exact decimals when they have one (``0.9``), else as ``n/m`` (``1/3``).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Union

from symsg.frontend import pddl_ast as A

WIDTH = 88
Sexp = Union[str, list]


def format_number(x: Fraction | int) -> str:
    """An exact decimal when the value has one (``0.05``, ``2``), else ``n/m``."""
    x = Fraction(x)
    d = x.denominator
    twos = fives = 0
    while d % 2 == 0:
        d //= 2
        twos += 1
    while d % 5 == 0:
        d //= 5
        fives += 1
    if d != 1:
        return f"{x.numerator}/{x.denominator}"
    k = max(twos, fives)
    scaled = abs(x.numerator) * 10**k // x.denominator
    sign = "-" if x < 0 else ""
    if k == 0:
        return f"{sign}{scaled}"
    digits = str(scaled).rjust(k + 1, "0")
    return f"{sign}{digits[:-k]}.{digits[-k:]}"


# ---------------------------------------------------------------- s-expressions

def _flat(x: Sexp) -> str:
    if isinstance(x, str):
        return x
    return "(" + " ".join(_flat(y) for y in x) + ")"


def _pretty(x: Sexp, indent: int) -> str:
    """Flat if it fits, else the head (and short leading atoms) then one child per line."""
    flat = _flat(x)
    if isinstance(x, str) or indent + len(flat) <= WIDTH or len(x) <= 1:
        return flat
    inner = indent + 2
    if x[0] == "probabilistic":            # one "p effect" pair per line
        lines = ["(probabilistic"]
        for p, eff in zip(x[1::2], x[2::2]):
            lines.append(" " * inner + p + " " + _pretty(eff, inner + len(p) + 1))
        return "\n".join(lines) + ")"
    head = []
    rest = list(x)
    if x[0] in ("forall", "exists"):       # keep the bound variables on the first line
        head, rest = [x[0], _flat(x[1])], list(x[2:])
    while rest and isinstance(rest[0], str):
        head.append(rest.pop(0))
    if not head:
        head, rest = [_flat(rest[0])], rest[1:]
    lines = ["(" + " ".join(head)]
    for y in rest:
        lines.append(" " * inner + _pretty(y, inner))
    return "\n".join(lines) + ")"


# ---------------------------------------------------------------- pieces

def _typed(entries: tuple[A.TypedName, ...], variables: bool) -> list[str]:
    """``a b - t c - (either u v) d`` with consecutive names of one type grouped."""
    out: list[str] = []
    groups: list[tuple[tuple[str, ...], list[str]]] = []
    for e in entries:
        name = ("?" if variables else "") + e.name
        if groups and groups[-1][0] == e.types:
            groups[-1][1].append(name)
        else:
            groups.append((e.types, [name]))
    for i, (types, names) in enumerate(groups):
        out.extend(names)
        if types != ("object",) or i != len(groups) - 1:
            out.append("-")
            out.append(types[0] if len(types) == 1 else "(either " + " ".join(types) + ")")
    return out


def _term(t: A.Term) -> str:
    return f"?{t.name}" if isinstance(t, A.Variable) else t.name


def _atom(a: A.Atom) -> list:
    return [a.predicate, *(_term(t) for t in a.args)]


def formula_sexp(f: A.Formula) -> Sexp:
    if isinstance(f, A.Atom):
        return _atom(f)
    if isinstance(f, A.Equals):
        return ["=", _term(f.left), _term(f.right)]
    if isinstance(f, A.Not):
        return ["not", formula_sexp(f.arg)]
    if isinstance(f, A.And):
        return ["and", *(formula_sexp(g) for g in f.args)]
    if isinstance(f, A.Or):
        return ["or", *(formula_sexp(g) for g in f.args)]
    if isinstance(f, A.Imply):
        return ["imply", formula_sexp(f.left), formula_sexp(f.right)]
    if isinstance(f, (A.Exists, A.Forall)):
        q = "exists" if isinstance(f, A.Exists) else "forall"
        return [q, _typed(f.params, True), formula_sexp(f.body)]
    raise TypeError(f"not a formula: {f!r}")


def effect_sexp(e: A.Effect) -> Sexp:
    if isinstance(e, A.AddEffect):
        return _atom(e.atom)
    if isinstance(e, A.DeleteEffect):
        return ["not", _atom(e.atom)]
    if isinstance(e, A.AndEffect):
        return ["and", *(effect_sexp(x) for x in e.items)]
    if isinstance(e, A.WhenEffect):
        return ["when", formula_sexp(e.condition), effect_sexp(e.effect)]
    if isinstance(e, A.ForallEffect):
        return ["forall", _typed(e.params, True), effect_sexp(e.effect)]
    if isinstance(e, A.ProbabilisticEffect):
        out: list = ["probabilistic"]
        for b in e.branches:
            out.append(format_number(b.prob))
            out.append(effect_sexp(b.effect))
        return out
    if isinstance(e, A.IncreaseEffect):
        amount = _atom(e.amount_function) if e.amount_function is not None else format_number(e.amount)
        return ["increase", [e.function], amount]
    raise TypeError(f"not an effect: {e!r}")


def _section(keyword: str, items: list[str], indent: int = 2) -> str:
    """``(:keyword a b c)`` wrapped at the width, continuation lines aligned."""
    lead = " " * indent + f"({keyword}"
    lines = [lead]
    pad = " " * (len(lead) + 1)
    for item in items:
        if len(lines[-1]) + 1 + len(item) > WIDTH and lines[-1].strip() != f"({keyword}":
            lines.append(pad + item)
        else:
            lines[-1] += " " + item
    return "\n".join(lines) + ")"


def _action(a: A.ActionDecl) -> str:
    lines = [f"  (:action {a.name}"]
    if a.agent is not None:
        t = a.agent.types
        lines.append(f"    :agent ?{a.agent.name} - " + (t[0] if len(t) == 1 else
                                                       "(either " + " ".join(t) + ")"))
    lines.append("    :parameters (" + " ".join(_typed(a.parameters, True)) + ")")
    if a.precondition is not None:
        lines.append("    :precondition " + _pretty(formula_sexp(a.precondition), 4))
    if a.effect is not None:
        lines.append("    :effect " + _pretty(effect_sexp(a.effect), 4))
    return "\n".join(lines) + ")"


def format_domain(domain: A.Domain) -> str:
    """The domain as PDDL text (round-trips through parse_domain)."""
    parts = [f"(define (domain {domain.name})"]
    if domain.requirements:
        parts.append(_section(":requirements", [":" + r for r in domain.requirements]))
    declared = tuple(t for t in domain.types if not t.implicit)
    if declared:
        entries = tuple(A.TypedName(t.name, t.parents) for t in declared)
        parts.append(_section(":types", _typed(entries, False)))
    if domain.constants:
        parts.append(_section(":constants", _typed(domain.constants, False)))
    if domain.predicates:
        preds = [_flat([p.name, *_typed(p.params, True)]) for p in domain.predicates]
        parts.append("  (:predicates " + ("\n" + " " * 15).join(preds) + ")")
    if domain.functions:
        funcs = [_flat([f.name, *_typed(f.params, True)]) + " - number" for f in domain.functions]
        parts.append("  (:functions " + " ".join(funcs) + ")")
    for a in domain.actions:
        parts.append("")
        parts.append(_action(a))
    return "\n".join(parts) + ")\n"


def _turns(t: A.Turns) -> str:
    model = t.kind if t.kind == "alternate" else \
        "(" + " ".join([t.kind, *(format_number(p) for p in t.params)]) + ")"
    out = f"(:turns {model}"
    if t.first != "robot":
        out += f" :first {t.first}"
    if t.pass_when_stuck:
        out += " :pass-when-stuck"
    return out + ")"


def format_problem(problem: A.Problem) -> str:
    """The problem as PDDL text (round-trips through parse_problem)."""
    parts = [f"(define (problem {problem.name})", f"  (:domain {problem.domain_name})"]
    if problem.requirements:
        parts.append(_section(":requirements", [":" + r for r in problem.requirements]))
    if problem.objects:
        parts.append(_section(":objects", _typed(problem.objects, False)))
    parts.append(_section(":init", [_flat(_atom(a)) for a in problem.init] +
                          [_flat(["=", _atom(t), format_number(v)]) for t, v in problem.function_values]))
    if problem.goal is not None:
        parts.append("  (:goal " + _pretty(formula_sexp(problem.goal), 4) + ")")
    if problem.goal_reward is not None:
        parts.append(f"  (:goal-reward {format_number(problem.goal_reward)})")
    if problem.metric is not None:
        parts.append(f"  (:metric {problem.metric.direction} ({problem.metric.function}))")
    if problem.turns is not None:
        parts.append("  " + _turns(problem.turns))
    return "\n".join(parts) + ")\n"
