"""Semantic checks of PDDL domains and problems, with positioned diagnostics.

Raises :class:`~symsg.errors.SemanticError` (span, source text, a help note: "did you mean
..." with where the candidate was declared, or what to write) for names that are not
declared, wrong arities, undeclared variables, actions without an MA-PDDL agent or with an
agent that is neither a robot nor a human, bad probabilities (docs/semantics.md section 2),
duplicate definitions, wrongly typed objects, and unsupported
metrics. Returns the warnings (:class:`~symsg.errors.Warning_`): a feature used without
declaring its requirement (see :mod:`symsg.frontend.requirements`), a cost function used
without declaring it, an outcome that adds and deletes the same atom (delete, then add),
an undeclared parent type (read as a subtype of ``object``).

``check_domain`` and ``check_problem_alone`` need one file each and are run by the parser;
the model layer calls ``check_problem(domain, problem)`` before grounding.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Iterable

from symsg.errors import Note, SemanticError, Span, Warning_, did_you_mean
from symsg.frontend import pddl_ast as A
from symsg.frontend.pddl_format import format_number
from symsg.frontend.requirements import UNSUPPORTED, expand
from symsg.frontend.source import line_index, span_of_word, type_span

PROB_TOLERANCE = Fraction(1, 10**9)
PLAYER_TYPES = ("robot", "human")


class _Checker:
    """The context of one check: the file's text (for carets) and the warnings found."""

    def __init__(self, source: str | None, path: str | None):
        self.source = source
        self.path = path or "<string>"
        self.warnings: list[Warning_] = []

    # ---------------------------------------------------------------- diagnostics

    def at(self, span: Span | None) -> str:
        """``line:col`` of a declaration, with its path when it is in another file."""
        if span is None:
            return "?"
        if span.path != self.path:
            return str(span)
        return f"{span.line}:{span.col}"

    def error(self, message: str, span: Span | None, help: str | None = None) -> SemanticError:
        err = SemanticError(message, span, source=self.source)
        if help:
            err.with_help(help)
        return err

    def warn(self, message: str, span: Span | None, help: str | None = None) -> None:
        w = Warning_(message, span, source=self.source)
        if help:
            w.notes.append(Note("help", help))
        self.warnings.append(w)

    def name_span(self, node_span: Span | None, name: str | None = None) -> Span | None:
        """The span of the name right after the node's '(' (or of ``name`` inside it)."""
        if node_span is None or self.source is None:
            return node_span
        if name is not None:
            return span_of_word(self.source, node_span.path, node_span, word=name)
        return span_of_word(self.source, node_span.path, node_span, after_paren=True)

    def type_span(self, entry: A.TypedName, type_name: str) -> Span | None:
        if entry.span is None or self.source is None:
            return entry.span
        return type_span(self.source, entry.span.path, entry.span, type_name)

    def unknown(self, kind: str, name: str, span: Span | None, declared: dict[str, Span | None],
                how: str, shown: str | None = None) -> SemanticError:
        guess = did_you_mean(name, declared)
        shown = shown or name
        if guess is not None:
            prefix = "?" if shown.startswith("?") else ""
            where = declared[guess]
            help = f"did you mean '{prefix}{guess}'" + (f" (declared at {self.at(where)})?" if where else "?")
        else:
            help = how
        return self.error(f"unknown {kind} '{shown}'", span, help)

    def duplicates(self, kind: str, entries: Iterable[tuple[str, Span | None]]) -> dict[str, Span | None]:
        seen: dict[str, Span | None] = {}
        for name, span in entries:
            if name in seen:
                raise self.error(f"duplicate {kind} '{name}'", span,
                                 f"'{name}' is already declared at {self.at(seen[name])}")
            seen[name] = span
        return seen


class _Types:
    """The type hierarchy: declared types and their parents (``object`` is the root)."""

    def __init__(self, decls: dict[str, A.TypeDecl]):
        self.decls = decls

    def known(self, name: str) -> bool:
        return name == "object" or name in self.decls

    def ancestors(self, name: str) -> set[str]:
        out: set[str] = set()
        todo = [name]
        while todo:
            t = todo.pop()
            if t in out:
                continue
            out.add(t)
            if t in self.decls:
                todo.extend(self.decls[t].parents)
        out.add("object")
        return out

    def compatible(self, have: tuple[str, ...], want: tuple[str, ...]) -> bool:
        """Some type of an object (``have``) is a subtype of some type a parameter accepts."""
        if "object" in want:
            return True
        return any(set(want) & self.ancestors(t) for t in have)


def _show_types(types: tuple[str, ...]) -> str:
    return types[0] if len(types) == 1 else "(either " + " ".join(types) + ")"


# ====================================================================== domain

class _DomainChecker(_Checker):
    def __init__(self, domain: A.Domain):
        super().__init__(domain.source, domain.path)
        self.domain = domain
        self.features: dict[str, Span | None] = {}
        self.types = _Types({})
        self.predicates: dict[str, A.PredicateDecl] = {}
        self.constants: dict[str, A.TypedName] = {}
        self.functions: dict[str, A.FunctionDecl] = {}

    def feature(self, requirement: str, span: Span | None) -> None:
        self.features.setdefault(requirement, span)

    # ---------------------------------------------------------------- declarations

    def check_types(self) -> None:
        d = self.domain
        decls: dict[str, A.TypeDecl] = {}
        for t in d.types:           # a type declared twice has the parents of both (PDDL)
            if t.name in decls:
                first = decls[t.name]
                merged = tuple(dict.fromkeys(p for p in first.parents + t.parents if p != "object")) \
                    or ("object",)
                self.warn(f"type '{t.name}' is declared twice; its parents are "
                          f"{_show_types(merged) if len(merged) == 1 else ', '.join(merged)}",
                          t.span, f"it is first declared at {self.at(first.span)}")
                decls[t.name] = A.TypeDecl(t.name, merged, first.span)
            else:
                decls[t.name] = t
        self.types = _Types(decls)
        if d.types:
            self.feature("typing", d.types[0].span)
        declared = {t.name: t.span for t in d.types if not t.implicit}
        for t in d.types:
            for parent in t.parents:
                if not self.types.known(parent):
                    entry = A.TypedName(t.name, t.parents, t.span)
                    raise self.unknown("type", parent, self.type_span(entry, parent), declared,
                                       "declare it in (:types ...)")
        for t in d.types:
            if t.implicit and t.name != "agent" and t.span is not None:
                child = next(c for c in d.types if t.name in c.parents)
                span = self.type_span(A.TypedName(child.name, child.parents, child.span), t.name)
                guess = did_you_mean(t.name, [n for n in declared if n != child.name]
                                     + ["object", "agent"])
                self.warn(f"type '{t.name}' is used as a parent but not declared; it is read as "
                          "a subtype of object", span,
                          f"did you mean '{guess}'?" if guess else
                          f"declare it in (:types ...), e.g. '{t.name} - object'")
        for t in d.types:
            if t.name == "object":
                continue
            if any(t.name in self.types.ancestors(p) for p in t.parents if p != "object"):
                raise self.error(f"type '{t.name}' is its own ancestor", t.span,
                                 "the type hierarchy must not have cycles")

    def check_typed(self, entries: Iterable[A.TypedName]) -> None:
        declared = {t.name: t.span for t in self.domain.types}
        for e in entries:
            for t in e.types:
                if t != "object":
                    self.feature("typing", e.span)
                if not self.types.known(t):
                    raise self.unknown("type", t, self.type_span(e, t), declared,
                                       "declare it in (:types ...)")

    def check_declarations(self) -> None:
        d = self.domain
        self.check_typed(d.constants)
        self.constants = {}
        self.duplicates("constant", ((c.name, c.span) for c in d.constants))
        self.constants = {c.name: c for c in d.constants}
        spans = {}
        for p in d.predicates:
            span = self.name_span(p.span)
            if p.name in spans:
                raise self.error(f"duplicate predicate '{p.name}'", span,
                                 f"'{p.name}' is already declared at {self.at(spans[p.name])}")
            spans[p.name] = span
            # the variables of a predicate declaration only name its positions: repeated
            # names, as in (in ?obj ?obj) of IPC 2000's logistics, are fine
            self.check_typed(p.params)
        self.predicates = {p.name: p for p in d.predicates}
        self.pred_spans = spans
        fspans: dict[str, Span | None] = {}
        for f in d.functions:
            span = self.name_span(f.span)
            if f.name in fspans:
                raise self.error(f"duplicate function '{f.name}'", span,
                                 f"'{f.name}' is already declared at {self.at(fspans[f.name])}")
            fspans[f.name] = span
            if f.name in ("total-cost", "reward") and f.params:
                raise self.error(f"'{f.name}' takes no arguments", span)
            # other functions are static: IPC 2008 action costs (their only use symsg allows)
            self.check_typed(f.params)
            self.feature("rewards" if f.name == "reward" else "action-costs", f.span)
        self.functions = {f.name: f for f in d.functions}

    # ---------------------------------------------------------------- terms, atoms, formulas

    def check_term(self, term: A.Term, scope: dict[str, A.TypedName], where: str,
                   objects: dict[str, A.TypedName], object_kind: str) -> tuple[str, ...]:
        """The types of a term; raises for an undeclared variable or object/constant."""
        if isinstance(term, A.Variable):
            if term.name not in scope:
                guess = did_you_mean(term.name, scope)
                if guess is not None:
                    help = f"did you mean '?{guess}'?"
                elif where.startswith("action"):
                    help = "declare it in the action's :parameters"
                else:
                    help = "variables must be bound by a forall or exists"
                raise self.error(f"undeclared variable '?{term.name}' in {where}", term.span, help)
            return scope[term.name].types
        if term.name not in objects:
            how = ("declare it in the domain's (:constants ...)" if object_kind == "constant"
                   else "declare it in (:objects ...) or the domain's (:constants ...)")
            raise self.unknown(object_kind, term.name, term.span,
                               {n: e.span for n, e in objects.items()}, how)
        return objects[term.name].types

    def check_atom(self, atom: A.Atom, scope, where: str, objects, object_kind: str) -> None:
        if atom.span is not None and self.source is not None and not atom.args:
            start = line_index(self.source).offset(atom.span.line, atom.span.col)
            if self.source[start:start + 1] != "(":
                self.warn(f"the atom '{atom.predicate}' is written without parentheses; it is "
                          f"read as ({atom.predicate})", atom.span,
                          f"write ({atom.predicate}), as PDDL does")
        decl = self.predicates.get(atom.predicate)
        if decl is None:
            raise self.unknown("predicate", atom.predicate, self.name_span(atom.span),
                               self.pred_spans, "declare it in (:predicates ...)")
        if len(atom.args) != len(decl.params):
            n = len(decl.params)
            sig = " ".join([decl.name] + [f"?{p.name} - {_show_types(p.types)}" for p in decl.params])
            raise self.error(f"predicate '{atom.predicate}' takes {n} argument{'s' if n != 1 else ''}, "
                             f"got {len(atom.args)}", atom.span,
                             f"declared at {self.at(self.pred_spans.get(decl.name))} as ({sig})")
        for i, (arg, param) in enumerate(zip(atom.args, decl.params), 1):
            have = self.check_term(arg, scope, where, objects, object_kind)
            if isinstance(arg, A.Constant) and not self.types.compatible(have, param.types):
                raise self.error(f"argument {i} of '{atom.predicate}' must be of type "
                                 f"{_show_types(param.types)}, but '{arg.name}' is of type "
                                 f"{_show_types(have)}", arg.span,
                                 f"'{arg.name}' is declared at {self.at(objects[arg.name].span)}")

    def bind(self, params: tuple[A.TypedName, ...], scope: dict[str, A.TypedName]) -> dict:
        self.check_typed(params)
        self.duplicates("variable", ((f"?{p.name}", p.span) for p in params))
        return {**scope, **{p.name: p for p in params}}

    def check_formula(self, f: A.Formula, scope, where: str, objects, object_kind: str) -> None:
        if isinstance(f, A.Atom):
            self.check_atom(f, scope, where, objects, object_kind)
        elif isinstance(f, A.Equals):
            self.feature("equality", f.span)
            self.check_term(f.left, scope, where, objects, object_kind)
            self.check_term(f.right, scope, where, objects, object_kind)
        elif isinstance(f, A.Not):
            self.feature("negative-preconditions" if isinstance(f.arg, (A.Atom, A.Equals))
                         else "disjunctive-preconditions", f.span)
            self.check_formula(f.arg, scope, where, objects, object_kind)
        elif isinstance(f, (A.And, A.Or)):
            if isinstance(f, A.Or):
                self.feature("disjunctive-preconditions", f.span)
            for g in f.args:
                self.check_formula(g, scope, where, objects, object_kind)
        elif isinstance(f, A.Imply):
            self.feature("disjunctive-preconditions", f.span)
            self.check_formula(f.left, scope, where, objects, object_kind)
            self.check_formula(f.right, scope, where, objects, object_kind)
        elif isinstance(f, (A.Exists, A.Forall)):
            self.feature("existential-preconditions" if isinstance(f, A.Exists)
                         else "universal-preconditions", f.span)
            inner = self.bind(f.params, scope)
            self.check_formula(f.body, inner, where, objects, object_kind)

    # ---------------------------------------------------------------- effects

    def check_effect(self, e: A.Effect, scope, where: str) -> None:
        objects, kind = self.constants, "constant"
        if isinstance(e, (A.AddEffect, A.DeleteEffect)):
            self.check_atom(e.atom, scope, where, objects, kind)
        elif isinstance(e, A.AndEffect):
            for item in e.items:
                self.check_effect(item, scope, where)
        elif isinstance(e, A.WhenEffect):
            self.feature("conditional-effects", e.span)
            self.check_formula(e.condition, scope, where, objects, kind)
            self.check_effect(e.effect, scope, where)
        elif isinstance(e, A.ForallEffect):
            self.feature("conditional-effects", e.span)
            self.check_effect(e.effect, self.bind(e.params, scope), where)
        elif isinstance(e, A.ProbabilisticEffect):
            self.feature("probabilistic-effects", e.span)
            self.check_probabilities(e)
            for b in e.branches:
                self.check_effect(b.effect, scope, where)
        elif isinstance(e, A.IncreaseEffect):
            if e.written == "reward":          # PPDDL's (decrease (reward) k): a cost k
                self.feature("rewards", e.span)
                return
            self.feature("action-costs", e.span)
            span = self.name_span(e.span, e.function)
            if e.function != "total-cost":
                raise self.error(f"numeric fluents ({e.function}) are not supported", span,
                                 "symsg supports only (increase (total-cost) k)")
            if not any(f.name == "total-cost" for f in self.domain.functions):
                self.warn("(total-cost) is used but not declared", span,
                          "add (:functions (total-cost) - number) to the domain")
            if e.amount < 0:
                raise self.error(f"negative cost {format_number(e.amount)}", e.span,
                                 "action costs must be non-negative")
            if e.amount_function is not None:
                self.check_function_term(e.amount_function, scope, where, self.constants, "constant")

    def check_function_term(self, term: A.Atom, scope, where: str, objects, object_kind: str) -> None:
        """A static function's term, ``(road-length ?a ?b)``: declared, with its arity."""
        decl = self.functions.get(term.predicate)
        span = term.span
        if span is not None and self.source is not None and \
                self.source[line_index(self.source).offset(span.line, span.col):][:1] == "(":
            span = self.name_span(span)
        if decl is None or decl.name in ("total-cost", "reward"):
            raise self.unknown("function", term.predicate, span,
                               {f.name: self.name_span(f.span) for f in self.domain.functions
                                if f.name not in ("total-cost", "reward")},
                               "declare it in (:functions ...)")
        if len(term.args) != len(decl.params):
            raise self.error(f"function '{decl.name}' takes {len(decl.params)} argument(s), got "
                             f"{len(term.args)}", term.span)
        for arg in term.args:
            self.check_term(arg, scope, where, objects, object_kind)

    def check_probabilities(self, e: A.ProbabilisticEffect) -> None:
        total = Fraction(0)
        for b in e.branches:
            if b.prob < 0:
                raise self.error(f"negative probability {format_number(b.prob)}", b.span,
                                 "probabilities must be between 0 and 1")
            total += b.prob
        if total > 1 + PROB_TOLERANCE:
            if len(e.branches) == 1:
                raise self.error(f"the probability {format_number(total)} is more than 1", e.branches[0].span,
                                 "a probability lies between 0 and 1")
            raise self.error(f"the probabilities of this effect sum to {format_number(total)}, more than 1",
                             self.name_span(e.span, "probabilistic"),
                             " + ".join(format_number(b.prob) for b in e.branches) + f" = {format_number(total)}")

    def check_contradictions(self, e: A.Effect, outer: list) -> None:
        """Warn where an outcome adds and deletes the same atom unconditionally.

        PDDL 2.1 (and every planner) applies the deletes first, then the adds, so the atom
        ends up true; files rely on it (IPC parcprinter). It is still worth a warning: it
        is often a mistake.
        """
        direct: list = list(outer)
        nested: list[A.ProbabilisticEffect] = []

        def collect(x: A.Effect) -> None:
            if isinstance(x, (A.AddEffect, A.DeleteEffect)):
                direct.append(x)
            elif isinstance(x, A.AndEffect):
                for item in x.items:
                    collect(item)
            elif isinstance(x, A.ProbabilisticEffect):
                nested.append(x)

        collect(e)
        adds = {x.atom: x for x in direct if isinstance(x, A.AddEffect)}
        for x in direct:
            if isinstance(x, A.DeleteEffect) and x.atom in adds:
                add = adds[x.atom]
                self.warn(f"this outcome both adds and deletes {_show_atom(x.atom)}; the delete "
                          "comes first, so the atom is true afterwards", x.span,
                          f"the add is at {self.at(add.span)}; remove the delete if that is meant")
        for p in nested:
            for b in p.branches:
                self.check_contradictions(b.effect, direct)

    # ---------------------------------------------------------------- actions

    def check_actions(self) -> None:
        spans: dict[str, Span | None] = {}
        with_agent = next((a for a in self.domain.actions if a.agent is not None), None)
        self.single_agent = with_agent is None
        self.with_agent = with_agent
        for a in self.domain.actions:
            span = self.name_span(a.span, a.name)
            if a.name in spans:
                raise self.error(f"duplicate action '{a.name}'", span,
                                 f"'{a.name}' is already defined at {self.at(spans[a.name])}")
            spans[a.name] = span
            self.check_action(a, span)

    def check_action(self, a: A.ActionDecl, name_span: Span | None) -> None:
        where = f"action '{a.name}'"
        if a.agent is None:
            if self.single_agent:          # no action has an agent: the robot owns them all
                scope = self.bind(a.parameters, {})
                self.check_body(a, scope, where)
                return
            other = self.with_agent
            raise self.error(f"action '{a.name}' has no agent", name_span,
                             "add ':agent ?r - robot' (or '- human') after the action's name; "
                             f"action '{other.name}' (at {self.at(self.name_span(other.span, other.name))}) "
                             "has one, and a domain either gives every action an agent or none "
                             "(then the robot owns every action)")
        self.check_typed([a.agent])
        players = [p for p in PLAYER_TYPES
                   if any(p in self.types.ancestors(t) for t in a.agent.types)]
        agent_span = self.type_span(a.agent, a.agent.types[0])
        if len(players) != 1:
            what = "neither robot nor human" if not players else "both robot and human"
            raise self.error(f"the agent of action '{a.name}' has type {_show_types(a.agent.types)}, "
                             f"which is {what}", agent_span,
                             "an agent's type must be robot or human or a subtype of one, "
                             "e.g. (:types arm - robot person - human)")
        scope = self.bind((a.agent,) + a.parameters, {})
        self.check_body(a, scope, where)

    def check_body(self, a: A.ActionDecl, scope: dict, where: str) -> None:
        if a.precondition is not None:
            self.check_formula(a.precondition, scope, where, self.constants, "constant")
        if a.effect is not None:
            self.check_effect(a.effect, scope, where)
            self.check_contradictions(a.effect, [])

    def unsupported_requirements(self, declared: Iterable[str], span: Span | None) -> None:
        """Warn at each declared flag that names a feature symsg refuses where it is used."""
        for req in declared:
            if req in UNSUPPORTED:
                self.warn(f"the file declares :{req}, but symsg does not support "
                          f"{UNSUPPORTED[req]}; using them is an error",
                          self.name_span(span, ":" + req) if span else None)

    def requirement_warnings(self, declared: Iterable[str]) -> None:
        have = expand(declared)
        for req, span in self.features.items():
            if req not in have:
                self.warn(f"this uses :{req}, which the file does not declare", span,
                          f"add :{req} to (:requirements ...)")


def _show_atom(atom: A.Atom) -> str:
    args = " ".join(f"?{t.name}" if isinstance(t, A.Variable) else t.name for t in atom.args)
    return f"({atom.predicate}{' ' + args if args else ''})"


def check_domain(domain: A.Domain) -> list[Warning_]:
    """Check a domain on its own; raise SemanticError or return the warnings."""
    c = _DomainChecker(domain)
    c.check_types()
    c.check_declarations()
    c.check_actions()
    c.unsupported_requirements(domain.requirements, domain.span)
    c.requirement_warnings(domain.requirements)
    return c.warnings


# ====================================================================== problem

def _check_metric(c: _Checker, problem: A.Problem) -> None:
    m = problem.metric
    if m is None:
        return
    if m.direction != "minimize" or m.function != "total-cost":
        raise c.error(f"unsupported metric '{m.direction} ({m.function})'",
                      c.name_span(m.span, m.direction if m.direction != "minimize" else m.function),
                      "symsg supports only (:metric minimize (total-cost))")


def check_problem_alone(problem: A.Problem) -> list[Warning_]:
    """The checks of a problem that need no domain: duplicates, the metric."""
    c = _Checker(problem.source, problem.path)
    c.duplicates("object", ((o.name, o.span) for o in problem.objects))
    _check_metric(c, problem)
    return c.warnings


def _uses_costs(e: A.Effect | None) -> bool:
    if isinstance(e, A.IncreaseEffect):
        return True
    if isinstance(e, A.AndEffect):
        return any(_uses_costs(x) for x in e.items)
    if isinstance(e, (A.WhenEffect, A.ForallEffect)):
        return _uses_costs(e.effect)
    if isinstance(e, A.ProbabilisticEffect):
        return any(_uses_costs(b.effect) for b in e.branches)
    return False


def check_problem(domain: A.Domain, problem: A.Problem) -> list[Warning_]:
    """Check a problem against its domain (the domain is assumed checked); return warnings."""
    warnings = check_problem_alone(problem)
    dc = _DomainChecker(domain)
    dc.check_types()
    dc.check_declarations()
    # diagnostics now point into the problem file
    c = _DomainChecker(domain)
    c.source, c.path = problem.source, problem.path or "<string>"
    c.types, c.predicates, c.constants = dc.types, dc.predicates, dc.constants
    c.pred_spans = dc.pred_spans
    if problem.domain_name != domain.name:
        raise c.error(f"this problem is for domain '{problem.domain_name}', but the domain is "
                      f"'{domain.name}'", c.name_span(problem.span, problem.domain_name),
                      f"write (:domain {domain.name}) or use the domain file of "
                      f"'{problem.domain_name}'")
    c.check_typed(problem.objects)
    for o in problem.objects:
        if o.name in dc.constants:
            const = dc.constants[o.name]
            if set(const.types) != set(o.types):
                raise c.error(f"object '{o.name}' is already a constant of the domain, of type "
                              f"{_show_types(const.types)}", o.span,
                              f"remove it from (:objects ...) (the constant is declared at "
                              f"{c.at(const.span)})")
            c.warn(f"object '{o.name}' is also a constant of the domain; it is one object",
                   o.span, f"the constant is declared at {c.at(const.span)}")
    objects = {**dc.constants, **{o.name: o for o in problem.objects}}
    for atom in problem.init:
        c.check_atom(atom, {}, ":init", objects, "object")
    c.functions = dc.functions
    for term, value in problem.function_values:
        c.check_function_term(term, {}, ":init", objects, "object")
    if problem.goal is not None:
        c.check_formula(problem.goal, {}, ":goal", objects, "object")
    if problem.metric is not None and not problem.metric.reward:
        has_costs = ("action-costs" in expand(domain.requirements)
                     or any(_uses_costs(a.effect) for a in domain.actions))
        if not has_costs:
            raise c.error("the metric minimizes (total-cost), but the domain has no action costs",
                          problem.metric.span, "add :action-costs and (increase (total-cost) k) "
                                               "effects to the domain, or remove the metric")
    if problem.goal_reward is not None:
        costs = any(_uses_costs(a.effect) for a in domain.actions)
        c.warn(f"symsg reads PPDDL rewards as costs: the goal reward "
               f"{format_number(problem.goal_reward)} is not used", c.name_span(problem.span, ":goal-reward"),
               "the task is to reach the goal; the default objective is " +
               ("rmin, the least expected reward lost until the goal" if costs else
                "pmax (no action loses reward)") + " (docs/pddl.md)")
    c.unsupported_requirements(problem.requirements, problem.span)
    c.requirement_warnings(tuple(domain.requirements) + tuple(problem.requirements))
    return warnings + c.warnings
