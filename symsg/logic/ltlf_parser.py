"""Text -> LTLf AST (``grammar/ltlf.lark``), with diagnostics that point at the text.

Syntax errors become :class:`~symsg.errors.ParseError` with a span and the
source, so the CLI can draw a caret: unbalanced parentheses point at the
opening (or the stray closing) one, lark's expected tokens are shown with
readable names, and common slips get a hint (``end`` for ``last``, ``and``
for ``&``, upper-case atom names, Unicode operators).

Line endings are normalised (CRLF and CR become LF) and a UTF-8 BOM is
dropped before parsing, so that columns count characters of the line as an
editor shows it.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, VisitError

from symsg.errors import Note, ParseError, Span, SymsgError
from symsg.resources import lark_parser
from symsg.logic.ltlf_ast import (Formula, LAlways, LAnd, LAtom, LEquiv, LEventually, LFalse,
                                  LImplies, LLast, LNext, LNot, LOr, LRelease, LTrue, LUntil,
                                  LWeakNext, LWeakUntil)

#: identifiers usable as bare atoms (as in LTLf2DFA: lower case, digits, underscore)
IDENTIFIER = re.compile(r"[a-z_][a-z0-9_]*\Z")
KEYWORDS = frozenset({"true", "false", "tt", "ff", "last", "X", "WX", "F", "G", "U", "R", "W"})
OPERATOR_KEYWORDS = frozenset({"X", "WX", "F", "G", "U", "R", "W"})

_READABLE = {
    "NOT": "'!'", "AND": "'&'", "OR": "'|'", "IMPLIES": "'->'", "EQUIV": "'<->'",
    "DEFINE": "':='", "LPAR": "'('", "RPAR": "')'", "NEXT": "'X'", "WEAKNEXT": "'WX'",
    "EVENTUALLY": "'F'", "ALWAYS": "'G'", "UNTIL": "'U'", "RELEASE": "'R'",
    "WEAKUNTIL": "'W'", "TRUE": "'true'", "FALSE": "'false'", "LAST": "'last'",
    "NAME": "an atom name", "GROUND_ATOM": "a ground atom like (at red l2)",
    "$END": "end of input",
}
# (lark leaves the keywords true/false/last out of expected sets: NAME covers them)
_FORMULA_START = frozenset({"NOT", "NEXT", "WEAKNEXT", "EVENTUALLY", "ALWAYS", "NAME",
                            "GROUND_ATOM", "LPAR"})
_CONSTANTS = frozenset({"TRUE", "FALSE", "LAST"})
_BINARY = frozenset({"AND", "OR", "IMPLIES", "EQUIV", "UNTIL", "RELEASE", "WEAKUNTIL"})
#: words people write for operators, and the operator they meant
_WORD_OPERATORS = {"and": "&", "or": "|", "not": "!", "implies": "->", "iff": "<->",
                   "until": "U", "release": "R", "next": "X", "eventually": "F",
                   "always": "G", "globally": "G", "finally": "F"}
_UNICODE_OPERATORS = {"\u2227": "&", "\u2228": "|", "\u00ac": "!", "\u2192": "->",
                      "\u2194": "<->", "\u21d2": "->", "\u21d4": "<->", "\u25c7": "F",
                      "\u25a1": "G", "\u22a4": "true", "\u22a5": "false"}


def normalise_text(text: str) -> str:
    """Drop a BOM and turn CRLF/CR line endings into LF (columns then match an editor's)."""
    if text.startswith("\ufeff"):
        text = text[1:]
    return text.replace("\r\n", "\n").replace("\r", "\n")


@functools.lru_cache(maxsize=None)
def _lark() -> Lark:
    # Built once per process (tables cached on disk: symsg.resources); parsing keeps no state.
    return lark_parser("ltlf.lark", ("spec", "formula_only"))


@dataclass(frozen=True)
class RawDefinition:
    """``name := body`` as written (checked by :mod:`symsg.logic.spec`)."""

    name: str
    span: Span
    body: Formula


class _ToAst(Transformer):
    """Lark tree -> ltlf_ast nodes, each carrying the span of its text."""

    def __init__(self, path: str, source: str):
        super().__init__()
        self.path = path
        self.source = source

    def _span(self, meta) -> Span:
        return Span(self.path, meta.line, meta.column, meta.end_line, meta.end_column)

    def _tok_span(self, tok: Token) -> Span:
        return Span(self.path, tok.line, tok.column, tok.end_line, tok.end_column)

    @v_args(meta=True)
    def spec(self, meta, children):
        return list(children[:-1]), children[-1]

    @v_args(meta=True)
    def formula_only(self, meta, children):
        return children[0]

    @v_args(meta=True)
    def definition(self, meta, children):
        name, _define, body = children
        return RawDefinition(str(name), self._tok_span(name), body)

    def _join(self, f: Formula, g: Formula) -> Span:
        return Span(self.path, f.span.line, f.span.col, g.span.end_line, g.span.end_col)

    @v_args(meta=True)
    def equivalence(self, meta, children):
        # LTLf2DFA reads a chain f1 <-> f2 <-> ... <-> fn as "all are equal"
        args = [c for c in children if not isinstance(c, Token)]
        if len(args) == 2:
            return LEquiv(args[0], args[1], span=self._span(meta))
        span = self._span(meta)
        return LOr((LAnd(tuple(args), span=span),
                    LAnd(tuple(LNot(a, span=a.span) for a in args), span=span)), span=span)

    @v_args(meta=True)
    def implication(self, meta, children):
        # left-associative, as LTLf2DFA: a -> b -> c is (a -> b) -> c
        args = [c for c in children if not isinstance(c, Token)]
        f = args[0]
        for g in args[1:]:
            f = LImplies(f, g, span=self._join(f, g))
        return f

    def _glued(self, op: Token, arg: Formula) -> None:
        """Refuse an operator glued to a word, as in ``Goal`` (read: ``G oal``)."""
        sp = arg.span
        if (isinstance(arg, LAtom) and not arg.name.startswith("(") and len(arg.name) > 1
                and sp is not None and sp.line == op.end_line and sp.col == op.end_column
                and self.source.splitlines()[sp.line - 1][sp.col - 1:sp.col].isalpha()):
            word = str(op) + arg.name
            raise ParseError(f"'{word}' reads as the operator '{op}' before the atom '{arg.name}'",
                             Span(self.path, op.line, op.column, sp.end_line, sp.end_col),
                             source=self.source, notes=[Note("help", (
                                 f"write '{op} {arg.name}' with a space; atom names are lower "
                                 f"case ('{word.lower()}')"))])

    @v_args(meta=True)
    def unsupported_unary(self, meta, children):
        raise _unsupported(children[0], self.path, self.source)

    @v_args(meta=True)
    def unsupported_binary(self, meta, children):
        raise _unsupported(children[1], self.path, self.source)

    @v_args(meta=True)
    def disjunction(self, meta, children):
        return LOr(tuple(c for c in children if not isinstance(c, Token)), span=self._span(meta))

    @v_args(meta=True)
    def conjunction(self, meta, children):
        return LAnd(tuple(c for c in children if not isinstance(c, Token)), span=self._span(meta))

    @v_args(meta=True)
    def until(self, meta, children):
        return LUntil(children[0], children[2], span=self._span(meta))

    @v_args(meta=True)
    def release(self, meta, children):
        return LRelease(children[0], children[2], span=self._span(meta))

    @v_args(meta=True)
    def weak_until(self, meta, children):
        return LWeakUntil(children[0], children[2], span=self._span(meta))

    @v_args(meta=True)
    def not_(self, meta, children):
        return LNot(children[1], span=self._span(meta))

    @v_args(meta=True)
    def next(self, meta, children):
        self._glued(children[0], children[1])
        return LNext(children[1], span=self._span(meta))

    @v_args(meta=True)
    def weak_next(self, meta, children):
        self._glued(children[0], children[1])
        return LWeakNext(children[1], span=self._span(meta))

    @v_args(meta=True)
    def eventually(self, meta, children):
        self._glued(children[0], children[1])
        return LEventually(children[1], span=self._span(meta))

    @v_args(meta=True)
    def always(self, meta, children):
        self._glued(children[0], children[1])
        return LAlways(children[1], span=self._span(meta))

    @v_args(meta=True)
    def true(self, meta, children):
        return LTrue(span=self._span(meta))

    @v_args(meta=True)
    def false(self, meta, children):
        return LFalse(span=self._span(meta))

    @v_args(meta=True)
    def last(self, meta, children):
        return LLast(span=self._span(meta))

    @v_args(meta=True)
    def group(self, meta, children):
        return children[1]

    @v_args(meta=True)
    def atom(self, meta, children):
        name = str(children[0])
        span = self._span(meta)
        if name == "end":
            raise ParseError("'end' is not an LTLf keyword", span, source=self.source,
                             notes=[Note("help", "did you mean 'last'? (true at the last position "
                                                 "of the trace)")])
        return LAtom(name, span=span)

    @v_args(meta=True)
    def ground(self, meta, children):
        text = str(children[0])
        span = self._span(meta)
        words = text[1:-1].split()
        if len(words) == 1:
            # names are case-insensitive, as in PDDL: "(Goal)" is the atom goal
            word = words[0] if not IDENTIFIER.match(words[0].lower()) else words[0].lower()
            # "(a)" is the parenthesised atom a (LTLf2DFA's reading), not a 0-ary PDDL atom.
            if word == "true":
                return LTrue(span=span)
            if word == "false":
                return LFalse(span=span)
            if word == "last":
                return LLast(span=span)
            if IDENTIFIER.match(word):
                return self.atom(meta, [Token("NAME", word)])
        return LAtom("(" + " ".join(w.lower() for w in words) + ")", span=span)


#: operators of past-time LTLf (PLTLf/PPLTL) and Spot that symsg refuses, and their names
_UNSUPPORTED_OPERATORS = {
    "Y": "past-time operator 'Y' (yesterday)", "WY": "past-time operator 'WY' (weak yesterday)",
    "Z": "past-time operator 'Z' (weak yesterday)", "S": "past-time operator 'S' (since)",
    "O": "past-time operator 'O' (once)", "H": "past-time operator 'H' (historically)",
    "M": "Spot's operator 'M' (strong release)", "V": "Spot's operator 'V' (release)",
}


def _unsupported(tok: Token, path: str, source: str) -> ParseError:
    op = str(tok)
    help = ("symsg's LTLf is future-time only (X WX F G U R W last)" if op not in "MV" else
            "write 'f R g' for release; 'f M g' is '(f R g) & F f'")
    return ParseError(f"unsupported operator: {_UNSUPPORTED_OPERATORS[op]}",
                      Span(path, tok.line, tok.column, tok.end_line, tok.end_column), source=source,
                      notes=[Note("help", help)])


def _describe_token(tok: Token) -> str:
    if tok.type == "$END":
        return "end of input"
    return f"'{tok}'"


def _expected_text(expected: set[str]) -> str:
    items: list[str] = []
    rest = set(expected) - {"PAST_UNARY", "PAST_BINARY", "SPOT_BINARY"}
    if _FORMULA_START <= rest:
        items.append("a formula")
        rest -= _FORMULA_START | _CONSTANTS
    if _BINARY <= rest:
        items.append("a binary operator (& | -> <-> U R W)")
        rest -= _BINARY
    items.extend(sorted(_READABLE.get(t, t) for t in rest))
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + " or " + items[-1]


def _line_col(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, col


def _check_parentheses(text: str, path: str) -> None:
    """Report unbalanced parentheses before lark does, pointing at the culprit."""
    stack: list[int] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c in "#;":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if c == "(":
            stack.append(i)
        elif c == ")":
            if not stack:
                line, col = _line_col(text, i)
                raise ParseError("unmatched ')'", Span(path, line, col, line, col + 1),
                                 source=text)
            stack.pop()
        i += 1
    if stack:
        line, col = _line_col(text, stack[-1])
        raise ParseError("unclosed '('", Span(path, line, col, line, col + 1), source=text,
                         notes=[Note("help", "this parenthesis is never closed; add a ')'")])


def _word_at(text: str, offset: int) -> str:
    m = re.compile(r"[A-Za-z0-9_]+").match(text, offset)
    return m.group(0) if m else ""


_WORDS_ONLY = re.compile(r"\s*[A-Za-z][A-Za-z0-9_\-]*(?:\s+[A-Za-z0-9_\-]+)*\s*")
_GROUND_PREFIX = re.compile(r"\(\s*[A-Za-z][A-Za-z0-9_\-]*(?:\s+[A-Za-z0-9_][A-Za-z0-9_\-]*)*\s*")


def _ground_atom_hint(text: str, pos: int, path: str) -> ParseError | Note | None:
    """An error inside ``( word word ...``: a malformed ground atom, not a formula."""
    open_ = text.rfind("(", 0, pos)
    if open_ < 0 or not _WORDS_ONLY.fullmatch(text, open_ + 1, pos):
        return None
    m = _GROUND_PREFIX.match(text, open_)
    if m is None:
        return None
    stop = m.end()
    ch = text[stop] if stop < len(text) else ""
    if ch == ")":
        words = text[open_ + 1:stop].split()
        # a keyword followed by more words reads as an argument, not as an operator
        bad = [w for w in words[:-1] if w in OPERATOR_KEYWORDS]
        if bad:
            return Note("help", f"'{bad[0]}' is an LTLf operator; in a ground atom write PDDL "
                                f"names in lower case ('{bad[0].lower()}')")
        return None
    if ch and not ch.isspace():
        line, col = _line_col(text, stop)
        return ParseError(f"unexpected character {ch!r} in a ground atom",
                          Span(path, line, col, line, col + 1), source=text,
                          notes=[Note("help", "ground atoms are '(' predicate object... ')' "
                                              "with PDDL names (letters, digits, '-', '_')")])
    return None


def _end_span(text: str, path: str) -> Span:
    """Just past the last character that is not blank or comment."""
    code = re.sub(r"[#;][^\n]*", lambda m: " " * len(m.group()), text).rstrip()
    if not code:
        return Span(path, 1, 1, 1, 2)
    line, col = _line_col(text, len(code))
    return Span(path, line, col, line, col + 1)


def _syntax_error(err: UnexpectedInput, text: str, path: str) -> ParseError:
    notes: list[Note] = []
    pos = getattr(err, "pos_in_stream", None)
    tok = getattr(err, "token", None)
    if isinstance(tok, Token) and tok.type != "$END" and tok.start_pos is not None:
        pos = tok.start_pos
    if pos is not None:
        hint = _ground_atom_hint(text, pos, path)
        if isinstance(hint, ParseError):
            return hint
        if hint is not None:
            notes.append(hint)
    if isinstance(err, UnexpectedCharacters):
        ch = text[err.pos_in_stream] if err.pos_in_stream < len(text) else ""
        span = Span(path, err.line, err.column, err.line, err.column + 1)
        message = f"unexpected character {ch!r}"
        if ch in _UNICODE_OPERATORS:
            notes.append(Note("help", f"write '{_UNICODE_OPERATORS[ch]}' instead"))
        elif ch == "=":
            notes.append(Note("help", "definitions use ':=', equivalence is '<->'"))
        elif ch == ":":
            notes.append(Note("help", "definitions are written 'name := formula'"))
        elif ch.isalpha() and ch.isupper():
            word = _word_at(text, err.pos_in_stream)
            notes.append(Note("help", f"atom names start with a lower-case letter or '_' "
                                      f"(write '{word.lower()}')"))
        allowed = getattr(err, "allowed", None)
        if allowed:
            notes.append(Note("help", f"expected {_expected_text(set(allowed))}"))
        return ParseError(message, span, source=text, notes=notes)
    expected = set(getattr(err, "expected", None) or getattr(err, "accepts", None) or ())
    if tok is None or tok.type == "$END":
        span = _end_span(text, path)
        message = "unexpected end of input"
    else:
        span = Span(path, tok.line, tok.column, tok.end_line, tok.end_column)
        message = f"unexpected {_describe_token(tok)}"
        if tok.type == "NAME" and str(tok) in _WORD_OPERATORS:
            notes.append(Note("help", f"did you mean '{_WORD_OPERATORS[str(tok)]}'?"))
        elif tok.type in _READABLE and tok.type != "NAME":
            word = _word_at(text, tok.start_pos) if tok.start_pos is not None else ""
            if len(word) > len(str(tok)) and word[0].isupper():
                notes.append(Note("help", f"atom names start with a lower-case letter or '_' "
                                          f"(write '{word.lower()}')"))
        if expected == {"$END"}:
            message = f"unexpected {_describe_token(tok)} after the end of the formula"
            notes.append(Note("help", "combine formulas with an operator such as '&'"))
            expected = set()
        if tok.type == "DEFINE":
            notes.append(Note("help", "definitions 'name := formula' come before the task "
                                      "formula, each starting with a name"))
    if expected:
        message += f"; expected {_expected_text(expected)}"
    return ParseError(message, span, source=text, notes=notes)


#: the deepest nesting of operators and parentheses symsg reads: the AST is built, and the
#: DFA constructed, by recursive functions; real formulas stay far below it
MAX_NESTING = 128


def _check_depth(tree, text: str, path: str) -> None:
    """Refuse a parse tree nested deeper than MAX_NESTING (walked without recursion)."""
    from lark import Tree

    stack = [(tree, 0)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_NESTING:
            meta = node.meta
            span = (Span(path, meta.line, meta.column, meta.line, meta.column + 1)
                    if not getattr(meta, "empty", True) else Span(path, 1, 1, 1, 2))
            raise ParseError(f"nesting too deep: more than {MAX_NESTING} nested operators and "
                             "parentheses", span, source=text, notes=[Note(
                                 "help", "split the formula with named propositions "
                                         "(name := ...) or flatten it")])
        stack.extend((c, depth + 1) for c in node.children if isinstance(c, Tree))


def parse_tree(text: str, path: str, start: str):
    """Parse normalised ``text`` from ``start`` ("spec" or "formula_only") into AST parts."""
    _check_parentheses(text, path)
    try:
        tree = _lark().parse(text, start=start)
    except UnexpectedInput as err:
        raise _syntax_error(err, text, path) from None
    _check_depth(tree, text, path)
    try:
        return _ToAst(path, text).transform(tree)
    except VisitError as err:
        if isinstance(err.orig_exc, SymsgError):
            raise err.orig_exc from None
        raise


def parse_ltlf(text: str, path: str = "<string>") -> Formula:
    """Parse one LTLf formula (no definitions).  Raises ParseError with a span."""
    return parse_tree(normalise_text(text), path, "formula_only")
