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
import re
import time
from fractions import Fraction

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

from symsg.errors import ParseError, SemanticError, Span, SymsgError, did_you_mean
from symsg.resources import lark_parser
from symsg.frontend import pddl_ast as A
from symsg.frontend.requirements import SUPPORTED, UNSUPPORTED
from symsg.frontend.source import check_parens, line_index, normalize, read_source, tokens_from
from symsg.frontend.turn_syntax import (TURN_MODELS, TurnsProblem, parse_turns_option,
                                        validate_first, validate_model)

log = logging.getLogger(__name__)

__all__ = ["parse_domain", "parse_problem", "read_domain", "read_problem", "parse_turns_option",
           "file_kind", "parse_task", "read_task"]

#: readable names of the grammar's regular-expression terminals, for "expected ..." lists
_TERMINAL_NAMES = {
    "NAME": "a name",
    "VARIABLE": "a variable (?x)",
    "NUMBER": "a number",
    "REQUIREMENT": "a requirement (:name)",
    "METRIC_DIRECTION": "'minimize'",
    "$END": "end of file",
    "NUMERIC_OP": "'increase'",
}
#: terminals that only catch refused features: never listed as expected
_HIDDEN_TERMINALS = {"UNSUPPORTED_SECTION", "COMPARISON", "ANYWORD"}
#: legacy keywords read for old files, not worth suggesting
_HIDDEN_KEYWORDS = {"':vars'"}


@functools.lru_cache(maxsize=1)
def _lark() -> Lark:
    """The parser (built once per process, its tables cached on disk: symsg.resources)."""
    return lark_parser("pddl.lark", ("domain", "problem", "file"))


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
    shown = sorted({display.get(n, n) for n in names
                    if not n.startswith("__IGNORE") and n not in _HIDDEN_TERMINALS
                    and display.get(n) not in _HIDDEN_KEYWORDS},
                   key=lambda s: (s not in ("'('", "')'"), s != "'('", not s.startswith("'"), s))
    keywords = [s.strip("'") for s in shown if s.startswith("'") and len(s) > 3]
    if len(shown) == 1:
        return f"expected {shown[0]}", keywords
    return "expected one of: " + ", ".join(shown), keywords


def _open_form(text: str, offset: int) -> tuple[str | None, int | None]:
    """The head word of the innermost form still open at ``offset`` and that form's '(' offset."""
    stack: list[int] = []
    heads: dict[int, str] = {}
    prev_open: int | None = None
    for tok in tokens_from(text, 0):
        if tok.start >= offset:
            break
        if tok.kind == "(":
            stack.append(tok.start)
            prev_open = tok.start
            continue
        if tok.kind == ")":
            if stack:
                stack.pop()
        elif prev_open is not None and prev_open not in heads:
            heads[prev_open] = tok.text.lower()
        prev_open = None
    if not stack:
        return None, None
    return heads.get(stack[-1]), stack[-1]


#: forms whose body holds conditions or effects, never section or action keywords
_FORMULA_HEADS = {"and", "or", "not", "imply", "exists", "forall", "when", "probabilistic",
                  ":precondition", ":effect", ":goal"}


def _keywords_of_grammar() -> list[str]:
    """Every keyword of the grammar (for "did you mean" on a misspelt one)."""
    out = [t.pattern.value for t in _lark().terminals
           if t.pattern.type == "str" and t.pattern.value[:1].isalpha() or
           t.pattern.type == "str" and t.pattern.value.startswith(":")]
    return sorted(set(out) | {"increase", "decrease", "assign", "scale-up", "scale-down"})


def _token_span(path: str, tok: Token) -> Span:
    return Span(path, tok.line, tok.column, tok.end_line, tok.end_column)


def _tokens_before(text: str, offset: int, n: int) -> list:
    """The last ``n`` tokens that end before ``offset`` (a bounded look back)."""
    start = max(0, text.rfind("\n", 0, max(0, text.rfind("\n", 0, offset))) - 200)
    toks = [t for t in tokens_from(text, start) if t.end <= offset] if offset else []
    return toks[-n:]


def _display_name(terminal: str) -> str:
    return _terminal_display().get(terminal, terminal)


def _misspelt_keyword(text: str, open_at: int | None, offset: int):
    """(token, keyword) when the innermost open form starts with a word close to a keyword
    that is not a name used as such, e.g. ``(probabilstic 0.5 ...)``; else None."""
    if open_at is None:
        return None
    toks = tokens_from(text, open_at + 1)
    first = next(toks, None)
    if first is None or first.kind != "word" or first.start >= offset:
        return None
    word = first.text.lower()
    keywords = _keywords_of_grammar()
    if word in keywords:
        return None
    guess = did_you_mean(word, keywords)
    if guess is None or guess.startswith(":") != word.startswith(":"):
        return None
    return first, guess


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
        if tok.type == "ANYWORD":       # no real terminal matched: show the odd character
            bad = next((i for i, c in enumerate(tok.value) if not (c.isascii() and (c.isalnum() or c in "-_?:./+=<>*"))), None)
            if bad is not None:
                char = tok.value[bad]
                shown = repr(char) if char.isprintable() and char not in "'\\" else f"U+{ord(char):04X}"
                return ParseError(f"unexpected character {shown}; {expected}",
                                  Span(path, tok.line, tok.column + bad, tok.line, tok.column + bad + 1),
                                  source=text)
        if tok.type == "$END":
            lines = text.splitlines() or [""]
            span = Span(path, len(lines), len(lines[-1]) + 1)
            return ParseError(f"unexpected end of file; {expected}", span, source=text)
        index = line_index(text)
        offset = index.offset(tok.line, tok.column)
        head, open_at = _open_form(text, offset)
        names = set(exc.expected)
        if head in _FORMULA_HEADS:
            # LALR's merged states may list keywords of an outer form: keep what fits here
            names = {n for n in names if not _display_name(n).startswith("':")
                     and (n != "NUMBER" or head == "probabilistic")}
            expected, keywords = _describe_expected(names or exc.expected)
        before = _tokens_before(text, offset, 2)
        if tok.value != "-" and len(before) == 2 and before[0].text.lower() == ":agent" \
                and before[1].text.startswith("?"):
            var = before[1]
            return ParseError(f"the agent {var.text} has no type", index.span(path, var.start, var.end),
                              source=text).with_help(f"write ':agent {var.text} - robot' (or '- human'): "
                                                     "the type says which player owns the action")
        # atoms never hold a number or a '(': a keyword's arguments do
        word = _misspelt_keyword(text, open_at, offset) if tok.type in ("NUMBER", "LPAR") else None
        if word is not None:
            wtok, guess = word
            return ParseError(f"unknown keyword '{wtok.text}'", index.span(path, wtok.start, wtok.end),
                              source=text).with_help(f"did you mean '{guess}'?")
        where = f" in ({head} ...)" if head in _FORMULA_HEADS and not head.startswith(":") else ""
        err = ParseError(f"unexpected '{tok.value}'{where}; {expected}", _token_span(path, tok),
                         source=text)
        guess = did_you_mean(str(tok.value).lower(), keywords)
        if guess is not None:
            err.with_help(f"did you mean '{guess}'?")
        if tok.value == "-" and head in (":objects", ":types", ":constants", ":parameters", None, ":private"):
            err.with_help("a typed list names the objects before their type: 'a b - type'")
        other = {"domain": "problem", "problem": "domain"}.get(start)
        if other and str(tok.value).lower() == other and start in keywords:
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
            if name not in SUPPORTED and name not in UNSUPPORTED:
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

    def private_predicates(self, meta, children):
        return [c for c in children if isinstance(c, A.PredicateDecl)]

    def predicates(self, meta, children):
        out: list[A.PredicateDecl] = []
        for c in children:
            out.extend(c if isinstance(c, list) else [c])
        return ("predicates", tuple(out))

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

    def vars_field(self, meta, children):
        return ("vars", children[0], meta)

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
        params = tuple(fields.get("parameters", ())) + tuple(fields.get("vars", ()))
        return A.ActionDecl(str(name_tok).lower(), fields.get("agent"), params,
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

    def bare_atom(self, meta, children):
        # mdpsim's (IPPC 2008's) 0-ary atom without parentheses: `dead` for (dead)
        return A.Atom(str(children[0]).lower(), (), self._tspan(children[0]))

    def bare_add_effect(self, meta, children):
        atom = self.bare_atom(meta, children)
        return A.AddEffect(atom, atom.span)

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

    # ---------------------------------------------------------------- refused features

    def sexp(self, meta, children):
        return _Sexp(children, self._span(meta))

    def unsupported_section(self, meta, children):
        tok = children[0]
        key = str(tok).lower()
        what, help = _UNSUPPORTED_SECTIONS[key]
        raise self._error(SemanticError, f"{what} ({key}) {'is' if key in _SINGULAR else 'are'} "
                          "not supported", self._tspan(tok), help)

    def gd_preference(self, meta, children):
        raise self._error(SemanticError, "preferences (preference ...) are not supported",
                          self._span(meta), "symsg's goals are hard goals; drop the preference "
                          "or make its condition part of the goal")

    def gd_numeric(self, meta, children):
        raise self._error(SemanticError, "numeric conditions are not supported",
                          self._span(meta), "symsg's only numeric fluent is (total-cost), "
                          "which conditions cannot mention")

    def oneof_effect(self, meta, children):
        raise self._error(SemanticError, "non-deterministic effects (oneof) are not supported",
                          self._span(meta), "write a probabilistic effect: (probabilistic p1 e1 ... pk ek)")

    def numeric_effect(self, meta, children):
        op_tok, args = children[0], children[1:]
        op = str(op_tok).lower()
        span = self._span(meta)
        fn = args[0].words() if args and isinstance(args[0], _Sexp) else None
        if args and isinstance(args[0], Token) and str(args[0]).lower() in ("reward", "total-cost"):
            fn = [str(args[0])]           # IPPC 2008 writes (decrease reward 1)
        amount = None
        if len(args) == 2 and isinstance(args[1], Token):
            try:
                amount = Fraction(str(args[1]))
            except (ValueError, ZeroDivisionError):
                amount = None
        help = ("symsg's only numeric effects are (increase (total-cost) k) and PPDDL's "
                "(decrease (reward) k)")
        if not fn:
            raise self._error(SemanticError, f"numeric effects ({op} ...) are not supported", span, help)
        name = fn[0].lower()
        simple = len(fn) == 1 and amount is not None
        # (increase (f) k) of another f parses; the checks refuse it with its position
        if name not in ("total-cost", "reward") and not (op == "increase" and simple):
            raise self._error(SemanticError, f"numeric fluents ({name}) are not supported", span, help)
        if op not in ("increase", "decrease") or len(fn) != 1:
            raise self._error(SemanticError, f"numeric effects ({op} ...) are not supported", span, help)
        if amount is None and name == "total-cost" and op == "increase" and len(args) == 2 \
                and isinstance(args[1], _Sexp) and args[1].words():
            words = args[1].words()        # IPC 2008: a static function's value is the cost
            term = A.Atom(words[0].lower(), tuple(
                A.Variable(w[1:].lower()) if w.startswith("?") else A.Constant(w.lower())
                for w in words[1:]), args[1].span)
            return A.IncreaseEffect("total-cost", Fraction(0), span, amount_function=term)
        if amount is None:
            raise self._error(SemanticError, f"the amount of ({op} ({name}) ...) must be a number",
                              args[-1].span if args and isinstance(args[-1], _Sexp) else span,
                              "numeric expressions and fluents are not supported")
        if name == "reward":
            # PPDDL (IPPC): a reward lost is a cost paid; a reward gained is no cost
            if op == "increase":
                amount = -amount
            if amount < 0:
                raise self._error(SemanticError, "a reward gained by an action is not supported",
                                  span, "symsg reads PPDDL rewards as costs: (decrease (reward) k) "
                                        "with k >= 0 is a cost k")
            return A.IncreaseEffect("total-cost", amount, span, written="reward")
        if op == "decrease":
            raise self._error(SemanticError, "(decrease (total-cost) ...) lowers the cost", span,
                              "action costs must be non-negative: use (increase (total-cost) k)")
        return A.IncreaseEffect(name, amount, span)    # the checks refuse other functions

    def timed_init(self, meta, children):
        name = str(children[0]).lower()
        if name == "at":
            raise self._error(SemanticError, "timed initial literals (at t ...) are not supported",
                              self._span(meta), "symsg has no time; remove the literal")
        raise self._error(ParseError, f"unexpected number '{children[1]}'", self._tspan(children[1]),
                          "the arguments of an initial atom are object names")

    # ---------------------------------------------------------------- problem

    def private_objects(self, meta, children):
        return ("private", children[1])

    def objects(self, meta, children):
        out: list[A.TypedName] = []
        for c in children:
            out.extend(c[1] if isinstance(c, tuple) and c and c[0] == "private" else c)
        return ("objects", tuple(out))

    def goal_reward(self, meta, children):
        return ("goal_reward", _fraction(children[0], self.path, self.text), meta)

    def ground_atom(self, meta, children):
        return A.Atom(str(children[0]).lower(),
                      tuple(A.Constant(str(t).lower(), self._tspan(t)) for t in children[1:]),
                      self._span(meta))

    def numeric_init(self, meta, children):
        fn, value = children[0], children[-1]
        if str(fn).lower() not in ("total-cost", "reward"):
            # a static function's value (IPC 2008 action costs); the checks refuse the others
            atom = A.Atom(str(fn).lower(), tuple(A.Constant(str(t).lower(), self._tspan(t))
                                                 for t in children[1:-1]), self._tspan(fn))
            return ("value", atom, _fraction(value, self.path, self.text))
        if len(children) != 2:
            raise self._error(SemanticError, "numeric fluents other than (total-cost) are not supported",
                              self._span(meta), "symsg's only numeric function is (total-cost)")
        if _fraction(value, self.path, self.text) != 0:
            raise self._error(SemanticError, f"({str(fn).lower()}) must start at 0", self._tspan(value),
                              f"write (= ({str(fn).lower()}) 0) or leave it out")
        return None

    def negative_init(self, meta, children):
        # (not (p)) in :init restates the closed world; kept only to check it against (p)
        return ("not", children[0])

    def init(self, meta, children):
        values = tuple((c[1], c[2]) for c in children if isinstance(c, tuple) and c[0] == "value")
        children = [c for c in children if not (isinstance(c, tuple) and c[0] == "value")]
        atoms = [c for c in children if isinstance(c, A.Atom)]
        listed = set(atoms)
        for c in children:
            if isinstance(c, tuple) and c[1] in listed:
                raise self._error(SemanticError, "this atom is both true and false in :init",
                                  c[1].span, "remove (not ...) or the atom")
        return ("init", (tuple(atoms), values))

    def goal(self, meta, children):
        return ("goal", children[0], meta)

    def metric(self, meta, children):
        direction, expr = children
        words = expr.words()
        if words is None or len(words) != 1:
            raise self._error(SemanticError, "metric expressions are not supported", expr.span,
                              "symsg supports (:metric minimize (total-cost)) and PPDDL's "
                              "(:metric maximize (reward))")
        d, fn = str(direction).lower(), words[0].lower()
        if d == "maximize" and fn == "reward":       # PPDDL: rewards are read as costs
            return ("metric", A.Metric("minimize", "total-cost", self._span(meta), reward=True), meta)
        return ("metric", A.Metric(d, fn, self._span(meta)), meta)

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
        values: list[tuple[A.Atom, Fraction]] = []
        single: dict[str, object] = {}
        for item in children[2:]:
            key = item[0]
            if key == "requirements":
                requirements.extend(item[1])
            elif key == "objects":
                objects.extend(item[1])
            elif key == "init":
                init.extend(item[1][0])
                values.extend(item[1][1])
            else:
                if key in single:
                    raise self._error(ParseError, f"a second (:{key} ...) section", self._span(item[2]),
                                      f"a problem has at most one :{key} section")
                single[key] = item[1]
        return A.Problem(name, domain_name, tuple(requirements), tuple(objects), tuple(init),
                         single.get("goal"), single.get("metric"), single.get("turns"),
                         self._span(meta), self.path, self.text, single.get("goal_reward"),
                         tuple(values))

    def file(self, meta, children):
        return list(children)


class _Sexp:
    """The body of a refused or generic form: its words and sub-forms, and its span."""

    def __init__(self, items, span: Span | None):
        self.items = list(items)
        self.span = span

    def words(self) -> list[str] | None:
        """The words, if every item is a word (``(total-cost)`` -> ``["total-cost"]``)."""
        if all(isinstance(i, Token) for i in self.items):
            return [str(i) for i in self.items]
        return None


#: the sections symsg refuses by name: keyword -> (what it is, help)
_UNSUPPORTED_SECTIONS = {
    ":derived": ("derived predicates", "compile them away, e.g. into action preconditions"),
    ":durative-action": ("durative actions", "symsg's actions are instantaneous: write an "
                         "(:action ...) with :precondition and :effect"),
    ":constraints": ("state trajectory constraints", "write them as an LTLf task instead"),
    ":axiom": ("axioms", "compile them away, e.g. into action preconditions"),
    ":process": ("PDDL+ processes", "symsg has no continuous time"),
    ":event": ("PDDL+ events", "symsg has no continuous time"),
    ":timeless": ("timeless facts", "put them into the problem's :init"),
    ":length": ("the plan length hint", "remove it; symsg's horizon is unbounded"),
    ":situation": ("initial situations", "write the initial state in :init"),
}
_SINGULAR = {":length"}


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


# comments and blanks, then (in-package ...); each comment line is matched one way only, so
# that a file opening with a line of ';;;;' does not backtrack exponentially
_IN_PACKAGE = re.compile(r"\A(?:\s*;[^\n]*\n)*\s*\(\s*in-package\s+[^()]*\)", re.IGNORECASE)


def _parse(text: str, path: str, start: str):
    text = normalize(text)
    m = _IN_PACKAGE.match(text)
    if m:           # a Lisp (in-package ...) header (IPC 1998): blanked, columns unchanged
        head = m.group(0)
        log.warning("%s: the Lisp form (in-package ...) before the definition is ignored", path)
        text = re.sub(r"[^\n]", " ", head) + text[len(head):]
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


def _defines(text: str) -> int:
    """How many top-level ``(define`` forms the (normalised) text has."""
    depth, n, prev = 0, 0, None
    for tok in tokens_from(text, 0):
        if tok.kind == "(":
            depth += 1
        elif tok.kind == ")":
            depth -= 1
        elif depth == 1 and prev == "(" and tok.text.lower() == "define":
            n += 1
        prev = tok.kind
    return n


def parse_task(text: str, path: str = "<string>") -> tuple[A.Problem, A.Domain | None]:
    """A problem file, or one file holding a domain and its problem (IPPC 2008's shape).

    Returns the problem and the domain defined in the same file (None if there is none).
    A file with several problems or several domains is an error; a file with only a domain
    gets the problem parser's "this is a domain file" message.
    """
    from symsg.frontend.pddl_check import check_domain, check_problem_alone

    norm = normalize(text)
    if _defines(norm) <= 1:
        return parse_problem(text, path), None
    parts = _parse(text, path, "file")
    domains = [x for x in parts if isinstance(x, A.Domain)]
    problems = [x for x in parts if isinstance(x, A.Problem)]
    for kind, found in (("problem", problems), ("domain", domains)):
        if len(found) > 1:
            names = ", ".join(f"'{x.name}'" for x in found)
            raise ParseError(f"this file holds {len(found)} {kind}s ({names}); symsg reads one "
                             f"{kind} per file", found[1].span, source=norm).with_help(
                f"put each {kind} into a file of its own")
    domain = domains[0] if domains else None
    for w in (check_domain(domain) if domain else []) + check_problem_alone(problems[0]):
        log.warning("%s", w.render())
    return problems[0], domain


def read_task(path: str) -> tuple[A.Problem, A.Domain | None]:
    """:func:`parse_task` of a file (a problem file, or a domain and its problem in one)."""
    return parse_task(read_source(path), path)


def read_domain(path: str) -> A.Domain:
    """Read and parse a domain file (UTF-8 with or without BOM, any line endings)."""
    return parse_domain(read_source(path), path)


def read_problem(path: str) -> A.Problem:
    """Read and parse a problem file (UTF-8 with or without BOM, any line endings)."""
    return parse_problem(read_source(path), path)

