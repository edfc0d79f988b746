"""Source text handling shared by the PDDL frontend: reading, line/column maps, tokens, parens.

Why a module of its own: every diagnostic must point at the right character whatever the
file's encoding, line endings, tabs or non-ASCII characters (errors.py's Span contract), and
some diagnostics need positions finer than an AST node's span (the name inside ``(name ...)``,
the type after ``-``). Those are recovered here by rescanning the text from a node's span
with a tiny PDDL tokenizer, instead of storing a span for every token in the AST.

Normalisation (:func:`normalize`): a UTF-8 BOM is dropped, CRLF and lone CR become LF, and
the other characters that ``str.splitlines`` treats as line breaks (form feed, NEL, U+2028,
...) become spaces, so that lark's line count (LF only), the renderer's ``splitlines`` and
editors agree. Every replacement is one character for one, so columns do not move.
"""

from __future__ import annotations

import bisect
import functools
import re
from dataclasses import dataclass
from typing import Iterator

from symsg.errors import InputError, Note, ParseError, Span

_OTHER_BREAKS = re.compile("[\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029]")
_TOKEN = re.compile(r"""
    (?P<ws>\s+)
  | (?P<comment>;[^\n]*)
  | (?P<lpar>\()
  | (?P<rpar>\))
  | (?P<word>[^\s();]+)
""", re.VERBOSE)


def normalize(text: str) -> str:
    """The text as the parser sees it (see the module docstring); columns are unchanged."""
    if text.startswith("\ufeff"):
        text = text[1:]
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    return _OTHER_BREAKS.sub(" ", text)


def read_source(path: str) -> str:
    """Read a UTF-8 file (with or without BOM); undecodable bytes are an InputError with a position."""
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except IsADirectoryError:
        raise InputError(f"{path} is a directory, not a file") from None
    except OSError as exc:
        raise InputError(f"cannot read {path}: {exc.strerror or exc}") from None
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    nul = data.find(b"\x00")
    if nul >= 0:                        # a binary file: say so, and never print its bytes
        head = data[:nul].decode("utf-8", errors="replace")
        line = head.count("\n") + 1
        col = len(head) - (head.rfind("\n") + 1) + 1
        raise InputError(f"{path} is a binary file, not text (a NUL byte at {line}:{col})")\
            .with_help("give the PDDL or LTLf text file")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        good = data[:exc.start].decode("utf-8", errors="replace")
        line = good.count("\n") + 1
        col = len(good) - (good.rfind("\n") + 1) + 1
        shown = normalize(data.decode("utf-8", errors="replace"))
        raise InputError(f"the file is not valid UTF-8 (byte 0x{data[exc.start]:02x})",
                         Span(path, line, col, line, col + 1), source=shown).with_help(
            "save the file as UTF-8") from None


class LineIndex:
    """Maps between string offsets and 1-based (line, column) positions of a normalised text.

    Build it with :func:`line_index`, which keeps the index of the last few texts: the
    checks ask for thousands of positions in one file, and rebuilding the index for each
    made them quadratic in the file's size.
    """

    def __init__(self, text: str):
        self.text = text
        self._starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def offset(self, line: int, col: int) -> int:
        if line < 1:
            return 0
        if line > len(self._starts):
            return len(self.text)
        return min(self._starts[line - 1] + col - 1, len(self.text))

    def position(self, offset: int) -> tuple[int, int]:
        i = bisect.bisect_right(self._starts, offset) - 1
        return i + 1, offset - self._starts[i] + 1

    def span(self, path: str, start: int, end: int) -> Span:
        line, col = self.position(start)
        end_line, end_col = self.position(end)
        return Span(path, line, col, end_line, end_col)


@functools.lru_cache(maxsize=8)
def line_index(text: str) -> LineIndex:
    """The (shared) :class:`LineIndex` of ``text``."""
    return LineIndex(text)


@dataclass(frozen=True)
class Tok:
    """A lexical token found by :func:`tokens_from`: kind is ``(``, ``)`` or ``word``."""

    kind: str
    text: str
    start: int
    end: int


def tokens_from(text: str, offset: int) -> Iterator[Tok]:
    """Tokens of ``text`` from ``offset`` on, without whitespace and comments."""
    pos = offset
    n = len(text)
    while pos < n:
        m = _TOKEN.match(text, pos)
        if m is None:  # pragma: no cover - the pattern matches any character
            return
        pos = m.end()
        kind = m.lastgroup
        if kind == "lpar":
            yield Tok("(", "(", m.start(), m.end())
        elif kind == "rpar":
            yield Tok(")", ")", m.start(), m.end())
        elif kind == "word":
            yield Tok("word", m.group(), m.start(), m.end())


#: the deepest nesting of parentheses symsg reads (its parser, checks and grounding recurse;
#: real files stay far below it)
MAX_NESTING = 128


def check_parens(text: str, path: str, what: str = "file") -> None:
    """Raise a ParseError if the parentheses of ``text`` do not balance or nest too deep.

    An unmatched ``)`` is reported where it is, and a ``)`` that closes the top-level form
    while more text follows (other than a further ``(define``) is reported as the extra
    one, rather than the last ``)`` of the file. For a ``(`` that is never closed the
    culprit is found by indentation: an open parenthesis (other than the outermost) should
    have been closed before a later line that starts with ``(`` at or left of the
    indentation of the line it opened on, or exactly at its own column (a sibling aligned
    with it). The first parenthesis so flagged is reported; if there is none, the innermost
    parenthesis still open at the end of the file.
    """
    stack: list[tuple[int, int, int]] = []   # (offset, column, indentation of its line)
    suspect: int | None = None
    line_start = 0
    indent = 1
    at_line_start = True
    prev_end = 0
    index = line_index(text)
    closed_top: Tok | None = None        # the ')' that closed the last top-level form
    toks = list(tokens_from(text, 0))
    for i, tok in enumerate(toks):
        if closed_top is not None:
            nxt = toks[i + 1] if i + 1 < len(toks) else None
            if not (tok.kind == "(" and nxt is not None and nxt.text.lower() == "define"):
                where = index.position(tok.start)
                raise ParseError("this ')' closes the whole (define ...), but the file goes on",
                                 index.span(path, closed_top.start, closed_top.end),
                                 source=text).with_help(
                    f"remove an extra ')' here or before it: the text from {where[0]}:{where[1]} "
                    "on is outside the definition")
            closed_top = None
        nl = text.rfind("\n", prev_end, tok.start)
        prev_end = tok.end
        if nl >= 0:
            line_start = nl + 1
            at_line_start = True
        if at_line_start:
            indent = tok.start - line_start + 1
        first_on_line = at_line_start
        at_line_start = False
        col = tok.start - line_start + 1
        if first_on_line and suspect is None and tok.kind != ")":
            for depth in range(len(stack) - 1, 0, -1):
                off, pcol, pindent = stack[depth]
                if col <= pindent or (tok.kind == "(" and col == pcol):
                    suspect = off
                    break
        if tok.kind == "(":
            stack.append((tok.start, col, indent))
            if len(stack) > MAX_NESTING:
                raise ParseError(f"nesting too deep: more than {MAX_NESTING} nested parentheses",
                                 index.span(path, tok.start, tok.end), source=text).with_help(
                    "flatten the formula, e.g. nested (and (and ...)) into one (and ...)")
        elif tok.kind == ")":
            if not stack:
                raise ParseError("unmatched ')'", index.span(path, tok.start, tok.end),
                                 source=text).with_help(
                    "remove it, or add the '(' it was meant to close")
            stack.pop()
            if not stack:
                closed_top = tok
    if not stack:
        return
    # the suspect was "closed" by a later ')' that belonged to an outer parenthesis
    culprit = suspect if suspect is not None else stack[-1][0]
    n_missing = len(stack)
    err = ParseError("this '(' is never closed", index.span(path, culprit, culprit + 1),
                     source=text)
    err.notes.append(Note("help", "add the missing ')'" + (
        f" (the {what} has {n_missing} more '(' than ')')" if n_missing > 1 else "")))
    raise err


def span_of_word(text: str, path: str, span: Span, word: str | None = None,
                 after_paren: bool = False) -> Span:
    """A precise span inside ``span``: the first word token (optionally right after its '(')
    or the first token equal (case-insensitively) to ``word``; ``span`` itself if not found."""
    index = line_index(text)
    start = index.offset(span.line, span.col)
    limit = index.offset(span.end_line, span.end_col) if span.end_line and span.end_col else len(text)
    toks = tokens_from(text, start)
    for tok in toks:
        if tok.start >= max(limit, start + 1):
            break
        if after_paren and tok.kind == "(":
            nxt = next(toks, None)
            if nxt is not None and nxt.kind == "word":
                return index.span(path, nxt.start, nxt.end)
            break
        if tok.kind == "word" and (word is None or tok.text.lower() == word.lower()):
            return index.span(path, tok.start, tok.end)
    return span


def type_span(text: str, path: str, name_span: Span, type_name: str) -> Span:
    """The span of ``type_name`` in the typed list entry that starts at ``name_span``.

    Scans forward from the name past further names to the ``-`` and the type (or the
    ``(either ...)``) that applies to it.
    """
    index = line_index(text)
    start = index.offset(name_span.line, name_span.col)
    depth = 0
    seen_dash = False
    for tok in tokens_from(text, start):
        if tok.kind == "(":
            if not seen_dash:
                break
            depth += 1
        elif tok.kind == ")":
            if depth == 0:
                break
            depth -= 1
            if depth == 0:
                break
        elif tok.text == "-":
            seen_dash = True
        elif seen_dash and tok.text.lower() == type_name.lower():
            return index.span(path, tok.start, tok.end)
        elif seen_dash and depth == 0:
            break
    return name_span
