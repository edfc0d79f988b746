"""Parse PDDL domain and problem files into the AST of :mod:`symsg.frontend.pddl_ast`.

One LALR(1) grammar (``grammar/pddl.lark``, start symbols ``domain`` and ``problem``) and
one lark Transformer that builds frozen AST nodes with a Span each. Before lark runs, the
parentheses are balanced by a scan of our own (:func:`symsg.frontend.source.check_parens`)
so that a missing ``)`` is reported at the ``(`` that is never closed, not at the end of the
file; lark's own errors are rewritten to list the expected tokens by readable names.

The parser functions also run the checks that need only one file
(:func:`symsg.frontend.pddl_check.check_domain` for domains, the problem-only part of
:func:`~symsg.frontend.pddl_check.check_problem` for problems); warnings go to this
module's logger.
"""

from __future__ import annotations

import functools
import logging
import time
from fractions import Fraction

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

from symsg.errors import ParseError, SemanticError, Span, SymsgError, did_you_mean
from symsg.resources import lark_parser
from symsg.frontend import pddl_ast as A
from symsg.frontend.requirements import SUPPORTED
from symsg.frontend.source import check_parens, normalize, read_source, tokens_from
from symsg.frontend.turns import TURN_MODELS, TurnsProblem, parse_turns_option, validate_first, validate_model

log = logging.getLogger(__name__)

__all__ = ["parse_domain", "parse_problem", "read_domain", "read_problem", "parse_turns_option",
           "file_kind"]

#: readable names of the grammar's regular-expression terminals, for "expected ..." lists
_TERMINAL_NAMES = {
    "NAME": "a name",
    "VARIABLE": "a variable (?x)",
    "NUMBER": "a number",
    "REQUIREMENT": "a requirement (:name)",
    "METRIC_DIRECTION": "'minimize'",
    "$END": "end of file",
}


@functools.lru_cache(maxsize=1)
def _lark() -> Lark:
    """The parser (built once per process, its tables cached on disk: symsg.resources)."""
    return lark_parser("pddl.lark", ("domain", "problem"))


@functools.lru_cache(maxsize=1)
def _terminal_display() -> dict[str, str]:
    out = dict(_TERMINAL_NAMES)
    for term in _lark().terminals:
        if term.name in out:
            continue
        if term.pattern.type == "str":
            out[term.name] = f"'{term.pattern.value}'"
        else:
            out[term.name] = term.name.lower()
    return out


def _describe_expected(names) -> tuple[str, list[str]]:
    """("expected one of: '(', a name, ')'", literal keyword texts) for a set of terminals."""
    display = _terminal_display()
    shown = sorted({display.get(n, n) for n in names if not n.startswith("__IGNORE")},
                   key=lambda s: (s not in ("'('", "')'"), s != "'('", not s.startswith("'"), s))
    keywords = [s.strip("'") for s in shown if s.startswith("'") and len(s) > 3]
    if len(shown) == 1:
        return f"expected {shown[0]}", keywords
    return "expected one of: " + ", ".join(shown), keywords


def _token_span(path: str, tok: Token) -> Span:
    return Span(path, tok.line, tok.column, tok.end_line, tok.end_column)


def _syntax_error(exc: UnexpectedInput, text: str, path: str, start: str) -> ParseError:
    """A ParseError from a lark exception: position, what was found, what was expected."""
    if isinstance(exc, UnexpectedCharacters):
        expected, keywords = _describe_expected(exc.allowed or ())
        char = exc.char
        shown = repr(char) if char.isprintable() and char not in "'\\" else f"U+{ord(char):04X}"
        err = ParseError(f"unexpected character {shown}; {expected}",
                         Span(path, exc.line, exc.column, exc.line, exc.column + 1), source=text)
        return err
    if isinstance(exc, UnexpectedToken):
        tok = exc.token
        expected, keywords = _describe_expected(exc.expected)
        if tok.type == "$END":
            lines = text.splitlines() or [""]
            span = Span(path, len(lines), len(lines[-1]) + 1)
            return ParseError(f"unexpected end of file; {expected}", span, source=text)
        err = ParseError(f"unexpected '{tok.value}'; {expected}", _token_span(path, tok), source=text)
        guess = did_you_mean(str(tok.value).lower(), keywords)
        if guess is not None:
            err.with_help(f"did you mean '{guess}'?")
        other = {"domain": "problem", "problem": "domain"}[start]
        if str(tok.value).lower() == other and start in keywords:
            err.with_help(f"this is a {other} file, but a {start} file was expected here")
        return err
    if isinstance(exc, UnexpectedEOF):  # pragma: no cover - LALR reports $END as a token
        expected, _ = _describe_expected(exc.expected)
        return ParseError(f"unexpected end of file; {expected}", Span(path, 1, 1), source=text)
    return ParseError(str(exc), None, source=text)  # pragma: no cover


def _fraction(tok: Token, path: str, text: str) -> Fraction:
    try:
        return Fraction(str(tok))
    except ZeroDivisionError:
        raise ParseError(f"division by zero in '{tok}'", _token_span(path, tok), source=text) from None


@v_args(meta=True)
class _Builder(Transformer):
    """lark tree -> AST. One instance per file (it knows the path and text for spans)."""

    def __init__(self, path: str, text: str):
        super().__init__()
        self.path = path
        self.text = text
        self.type_refs: set[str] = set()    # every type name used in a typed list

    # ---------------------------------------------------------------- helpers

    def _span(self, meta) -> Span | None:
        if getattr(meta, "empty", True):
            return None
        return Span(self.path, meta.line, meta.column, meta.end_line, meta.end_column)

    def _tspan(self, tok: Token) -> Span:
        return _token_span(self.path, tok)

    def _error(self, cls, message: str, span: Span | None, help: str | None = None) -> SymsgError:
        err = cls(message, span, source=self.text)
        if help:
            err.with_help(help)
        return err

    # ---------------------------------------------------------------- typed lists

    def names(self, meta, children):
        return list(children)

    vars = names

    def type(self, meta, children):
        self.type_refs.add(str(children[0]).lower())
        return ((str(children[0]).lower(),), [children[0]])

    def either_type(self, meta, children):
        self.type_refs.update(str(c).lower() for c in children)
        return (tuple(str(c).lower() for c in children), list(children))

    def _group(self, children, strip: bool) -> list[A.TypedName]:
        names = children[0]
        types: tuple[str, ...] = ("object",)
        rest: list[A.TypedName] = []
        if len(children) >= 2:
            types = children[1][0]
        if len(children) == 3:
            rest = children[2]
        out = [A.TypedName(str(t)[1:].lower() if strip else str(t).lower(), types, self._tspan(t))
               for t in names]
        return out + rest

    def name_group(self, meta, children):
        return self._group(children, strip=False)

    def var_group(self, meta, children):
        return self._group(children, strip=True)

    def typed_names(self, meta, children):
        return tuple(children[0]) if children else ()

    typed_vars = typed_names

    # ---------------------------------------------------------------- domain

    def requirements(self, meta, children):
        out = []
        for tok in children:
            name = str(tok)[1:].lower()
            if name not in SUPPORTED:
                guess = did_you_mean(name, SUPPORTED)
                help = (f"did you mean ':{guess}'?" if guess else
                        "symsg supports " + " ".join(":" + r for r in SUPPORTED))
                raise self._error(SemanticError, f"unknown requirement ':{name}'", self._tspan(tok), help)
            out.append(name)
        return ("requirements", tuple(out))

    def types(self, meta, children):
        return ("types", tuple(A.TypeDecl(t.name, t.types, t.span) for t in children[0]))

    def constants(self, meta, children):
        return ("constants", children[0])

    def predicate_decl(self, meta, children):
        return A.PredicateDecl(str(children[0]).lower(), children[1], self._span(meta))

    def predicates(self, meta, children):
        return ("predicates", tuple(children))

    def function_type(self, meta, children):
        tok = children[0]
        if str(tok).lower() != "number":
            raise self._error(SemanticError, f"unsupported function type '{tok}'", self._tspan(tok),
                              "symsg supports only (total-cost) - number")
        return tok

    def function_item(self, meta, children):
        return A.FunctionDecl(str(children[0]).lower(), children[1], self._span(meta))

    def functions(self, meta, children):
        return ("functions", tuple(children))

    def agent_field(self, meta, children):
        var, (types, _toks) = children
        return ("agent", A.TypedName(str(var)[1:].lower(), types, self._tspan(var)), meta)

    def parameters_field(self, meta, children):
        return ("parameters", children[0], meta)

    def precondition_field(self, meta, children):
        return ("precondition", children[0], meta)

    def effect_field(self, meta, children):
        return ("effect", children[0], meta)

    def action(self, meta, children):
        name_tok = children[0]
        fields: dict[str, object] = {}
        for key, value, fmeta in children[1:]:
            if key in fields:
                raise self._error(ParseError, f"':{key}' given twice in action '{name_tok}'",
                                  self._span(fmeta), "remove one of them")
            fields[key] = value
        return A.ActionDecl(str(name_tok).lower(), fields.get("agent"), fields.get("parameters", ()),
                            fields.get("precondition"), fields.get("effect"), self._span(meta))

    def domain(self, meta, children):
        name = str(children[0]).lower()
        parts: dict[str, list] = {k: [] for k in ("requirements", "types", "constants", "predicates",
                                                   "functions")}
        actions = []
        for item in children[1:]:
            if isinstance(item, A.ActionDecl):
                actions.append(item)
            else:
                parts[item[0]].extend(item[1])
        return A.Domain(name, tuple(parts["requirements"]), _implicit_types(parts["types"], self.type_refs),
                        tuple(parts["constants"]), tuple(parts["predicates"]),
                        tuple(parts["functions"]), tuple(actions), self._span(meta), self.path,
                        self.text)

    # ---------------------------------------------------------------- formulas

    def constant(self, meta, children):
        return A.Constant(str(children[0]).lower(), self._tspan(children[0]))

    def variable(self, meta, children):
        return A.Variable(str(children[0])[1:].lower(), self._tspan(children[0]))

    def atom(self, meta, children):
        return A.Atom(str(children[0]).lower(), tuple(children[1:]), self._span(meta))

    def empty_and(self, meta, children):
        return A.And((), self._span(meta))

    def gd_and(self, meta, children):
        return A.And(tuple(children), self._span(meta))

    def gd_or(self, meta, children):
        return A.Or(tuple(children), self._span(meta))

    def gd_not(self, meta, children):
        return A.Not(children[0], self._span(meta))

    def gd_imply(self, meta, children):
        return A.Imply(children[0], children[1], self._span(meta))

    def gd_exists(self, meta, children):
        return A.Exists(children[0], children[1], self._span(meta))

    def gd_forall(self, meta, children):
        return A.Forall(children[0], children[1], self._span(meta))

    def gd_equals(self, meta, children):
        return A.Equals(children[0], children[1], self._span(meta))

    # ---------------------------------------------------------------- effects

    def add_effect(self, meta, children):
        return A.AddEffect(children[0], self._span(meta))

    def delete_effect(self, meta, children):
        return A.DeleteEffect(children[0], self._span(meta))

    def effect_and(self, meta, children):
        return A.AndEffect(tuple(children), self._span(meta))

    def empty_effect(self, meta, children):
        return A.AndEffect((), self._span(meta))

    def when_effect(self, meta, children):
        return A.WhenEffect(children[0], children[1], self._span(meta))

    def forall_effect(self, meta, children):
        return A.ForallEffect(children[0], children[1], self._span(meta))

    def prob_branch(self, meta, children):
        tok, effect = children
        return A.ProbBranch(_fraction(tok, self.path, self.text), effect, self._tspan(tok))

    def prob_effect(self, meta, children):
        return A.ProbabilisticEffect(tuple(children), self._span(meta))

    def increase_effect(self, meta, children):
        fn, amount = children
        return A.IncreaseEffect(str(fn).lower(), _fraction(amount, self.path, self.text),
                                self._span(meta))

    # ---------------------------------------------------------------- problem

    def objects(self, meta, children):
        return ("objects", children[0])

    def ground_atom(self, meta, children):
        return A.Atom(str(children[0]).lower(),
                      tuple(A.Constant(str(t).lower(), self._tspan(t)) for t in children[1:]),
                      self._span(meta))

    def numeric_init(self, meta, children):
        fn, value = children[0], children[-1]
        if str(fn).lower() != "total-cost" or len(children) != 2:
            raise self._error(SemanticError, "numeric fluents other than (total-cost) are not supported",
                              self._span(meta), "symsg's only numeric function is (total-cost)")
        if _fraction(value, self.path, self.text) != 0:
            raise self._error(SemanticError, "(total-cost) must start at 0", self._tspan(value),
                              "write (= (total-cost) 0) or leave it out")
        return None

    def init(self, meta, children):
        return ("init", tuple(c for c in children if c is not None))

    def goal(self, meta, children):
        return ("goal", children[0], meta)

    def metric(self, meta, children):
        direction, fn = children
        return ("metric", A.Metric(str(direction).lower(), str(fn).lower(), self._span(meta)), meta)

    def turn_bare(self, meta, children):
        return (children[0], [], False)

    def turn_call(self, meta, children):
        return (children[0], children[1:], True)

    def turn_first(self, meta, children):
        return ("first", children[0])

    def turn_pass(self, meta, children):
        return ("pass", meta)

    def turns(self, meta, children):
        kind_tok, param_toks, called = children[0]
        kind = str(kind_tok).lower()
        try:
            if kind != "alternate" and kind in TURN_MODELS and not called:
                raise TurnsProblem(f"turn model '{kind}' needs parameters", None,
                                   f"write {TURN_MODELS[kind]}")
            params = validate_model(kind, [str(t) for t in param_toks])
        except TurnsProblem as exc:
            tok = kind_tok if exc.where is None or exc.where >= len(param_toks) else param_toks[exc.where]
            raise self._error(SemanticError, exc.message, self._tspan(tok), exc.help) from None
        first = None
        pass_when_stuck = False
        for opt in children[1:]:
            if opt[0] == "first":
                if first is not None:
                    raise self._error(SemanticError, "':first' given twice", self._tspan(opt[1]))
                try:
                    first = validate_first(str(opt[1]).lower())
                except TurnsProblem as exc:
                    raise self._error(SemanticError, exc.message, self._tspan(opt[1])) from None
            else:
                if pass_when_stuck:
                    raise self._error(SemanticError, "':pass-when-stuck' given twice", self._span(opt[1]))
                pass_when_stuck = True
        return ("turns", A.Turns(kind, params, first or "robot", pass_when_stuck, self._span(meta)), meta)

    def problem(self, meta, children):
        name, domain_name = str(children[0]).lower(), str(children[1]).lower()
        requirements: list[str] = []
        objects: list[A.TypedName] = []
        init: list[A.Atom] = []
        single: dict[str, object] = {}
        for item in children[2:]:
            key = item[0]
            if key == "requirements":
                requirements.extend(item[1])
            elif key == "objects":
                objects.extend(item[1])
            elif key == "init":
                init.extend(item[1])
            else:
                if key in single:
                    raise self._error(ParseError, f"a second (:{key} ...) section", self._span(item[2]),
                                      f"a problem has at most one :{key} section")
                single[key] = item[1]
        return A.Problem(name, domain_name, tuple(requirements), tuple(objects), tuple(init),
                         single.get("goal"), single.get("metric"), single.get("turns"),
                         self._span(meta), self.path, self.text)


def _implicit_types(types: list[A.TypeDecl], refs: set[str]) -> tuple[A.TypeDecl, ...]:
    """The declared types plus the implicit ones (see :class:`~symsg.frontend.pddl_ast.TypeDecl`).

    An undeclared parent type becomes a subtype of ``object`` (as most PDDL tools read it;
    the checks warn at it, so that a misspelling is still seen); MA-PDDL's ``agent`` is
    predefined like ``object`` and is added, silently, whenever it is used undeclared.
    """
    declared = {t.name for t in types} | {"object"}
    extra: dict[str, A.TypeDecl] = {}
    for t in types:
        for parent in t.parents:
            if parent not in declared and parent not in extra:
                extra[parent] = A.TypeDecl(parent, ("object",), t.span, implicit=True)
    if "agent" in refs and "agent" not in declared and "agent" not in extra:
        extra["agent"] = A.TypeDecl("agent", ("object",), None, implicit=True)
    return tuple(types) + tuple(extra.values())


def _parse(text: str, path: str, start: str):
    text = normalize(text)
    check_parens(text, path, start)
    try:
        tree = _lark().parse(text, start=start)
    except UnexpectedInput as exc:
        raise _syntax_error(exc, text, path, start) from None
    try:
        return _Builder(path, text).transform(tree)
    except VisitError as exc:
        if isinstance(exc.orig_exc, SymsgError):
            raise exc.orig_exc from None
        raise


def file_kind(text: str) -> str | None:
    """``"domain"`` or ``"problem"`` from a file's ``(define (KIND ...`` head, else None."""
    words = [t.text.lower() for _, t in zip(range(4), tokens_from(normalize(text), 0))]
    if words[:3] == ["(", "define", "("] and len(words) == 4 and words[3] in ("domain", "problem"):
        return words[3]
    return None


def parse_domain(text: str, path: str = "<string>", *, check: bool = True) -> A.Domain:
    """Parse and check a PDDL domain (raises ParseError / SemanticError with a span).

    ``check=False`` skips :func:`~symsg.frontend.pddl_check.check_domain` (syntax only).
    """
    from symsg.frontend.pddl_check import check_domain

    t0 = time.perf_counter()
    domain = _parse(text, path, "domain")
    for w in (check_domain(domain) if check else ()):
        log.warning("%s", w.render())
    log.info("parsed domain %s from %s: %d types, %d predicates, %d actions in %.3f s",
             domain.name, path, len(domain.types), len(domain.predicates), len(domain.actions),
             time.perf_counter() - t0)
    return domain


def parse_problem(text: str, path: str = "<string>", *, check: bool = True) -> A.Problem:
    """Parse a PDDL problem and run the checks that need no domain (unless ``check=False``)."""
    from symsg.frontend.pddl_check import check_problem_alone

    t0 = time.perf_counter()
    problem = _parse(text, path, "problem")
    for w in (check_problem_alone(problem) if check else ()):
        log.warning("%s", w.render())
    log.info("parsed problem %s from %s: %d objects, %d init atoms in %.3f s", problem.name, path,
             len(problem.objects), len(problem.init), time.perf_counter() - t0)
    return problem


def read_domain(path: str) -> A.Domain:
    """Read and parse a domain file (UTF-8 with or without BOM, any line endings)."""
    return parse_domain(read_source(path), path)


def read_problem(path: str) -> A.Problem:
    """Read and parse a problem file (UTF-8 with or without BOM, any line endings)."""
    return parse_problem(read_source(path), path)

