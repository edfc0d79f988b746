"""Errors raised by symsg, and the source spans they point at.

The library raises; only the command line prints and chooses an exit code
(``cli.py``): :class:`InputError` and its subclasses are the user's fault
(exit 2), :class:`ResourceLimit` a memory or time limit (exit 3), anything
else an internal error (exit 1).

A :class:`Span` is 1-based (line and column, as editors show them); columns
count characters (code points), not bytes, and a tab counts as one column, so
that the caret printed under the line lands on the right character whatever
the file's encoding or line endings (a UTF-8 BOM is not a column).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Span:
    """A region of a source file: ``path:line:col`` to ``end_line:end_col`` (exclusive)."""

    path: str
    line: int
    col: int
    end_line: int | None = None
    end_col: int | None = None

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.col}"


@dataclass
class Note:
    """A secondary message attached to an error (``= help: ...``)."""

    kind: str  # "help" | "note"
    message: str


class SymsgError(Exception):
    """Base class of every error symsg raises on purpose."""

    def __init__(self, message: str, span: Span | None = None, *, notes: list[Note] | None = None,
                 source: str | None = None):
        super().__init__(message)
        self.message = message
        self.span = span
        self.notes: list[Note] = list(notes or [])
        #: the full text of the file the span points into, when known (for the caret)
        self.source = source

    def with_help(self, message: str) -> "SymsgError":
        self.notes.append(Note("help", message))
        return self

    def render(self) -> str:
        """The diagnostic as the CLI prints it: ``path:line:col: error: msg``, line, caret, notes."""
        return render_diagnostic("error", self.message, self.span, self.notes, self.source)

    def __str__(self) -> str:
        if self.span is None:
            return self.message
        return f"{self.span}: {self.message}"


class InputError(SymsgError):
    """Bad input or usage (exit code 2)."""


class ParseError(InputError):
    """A syntax error in a PDDL or LTLf file."""


class SemanticError(InputError):
    """A well-formed file that means nothing sensible (unknown names, bad probabilities, ...)."""


class ModelError(InputError):
    """The game built from the input is ill-formed (e.g. conflicting effects met during a solve)."""


class ResourceLimit(SymsgError):
    """A memory or time limit was hit (exit code 3); ``partial`` holds the current bounds if any."""

    def __init__(self, message: str, *, partial: dict | None = None):
        super().__init__(message)
        self.partial = partial


class MemoryLimit(ResourceLimit):
    """The decision-diagram manager or the process ran out of its memory budget."""


class IterationLimit(ResourceLimit):
    """Sound iteration did not close its bounds to within epsilon in ``--max-iterations``."""


class TimeLimit(ResourceLimit):
    """The time budget (``--timeout``) expired."""


@dataclass
class Warning_:
    """A non-fatal diagnostic (e.g. an LTLf atom the domain can never make true)."""

    message: str
    span: Span | None = None
    notes: list[Note] = field(default_factory=list)
    source: str | None = None

    def render(self) -> str:
        return render_diagnostic("warning", self.message, self.span, self.notes, self.source)


_EXCERPT = 100          # the longest source excerpt shown, in characters


def render_diagnostic(kind: str, message: str, span: Span | None, notes: list[Note],
                      source: str | None) -> str:
    """Format ``kind: message`` with the source line and a caret under the span.

    Example::

        examples/arch/domain.pddl:14:9: error: unknown predicate 'hodling'
           14 |        (hodling ?o)
              |         ^^^^^^^
          = help: did you mean 'holding' (declared at 6:5)?
    """
    head = f"{span}: {kind}: {message}" if span is not None else f"{kind}: {message}"
    lines = [head]
    text = source
    if span is not None and text is None:
        try:
            with open(span.path, encoding="utf-8-sig", newline="") as fh:
                text = fh.read()
        except (OSError, UnicodeDecodeError):
            text = None
    if span is not None and text is not None:
        src_lines = text.lstrip("\ufeff").splitlines()
        if 1 <= span.line <= len(src_lines):
            raw = src_lines[span.line - 1]
            # one character for one, so the caret stays under the span: tabs as spaces,
            # control characters (NUL, ...) never printed raw
            shown = "".join(" " if c == "\t" else c if c.isprintable() else "\ufffd" for c in raw)
            num = str(span.line)
            pad = " " * len(num)
            col = span.col
            width = 1
            if span.end_line == span.line and span.end_col is not None and span.end_col > span.col:
                width = span.end_col - span.col
            width = max(1, min(width, len(shown) - col + 1)) if len(shown) >= col else 1
            if len(shown) > _EXCERPT:             # clip a long line to a window around the span
                start = max(0, min(col - 1 - _EXCERPT // 3, len(shown) - _EXCERPT))
                end = start + _EXCERPT
                shown = ("..." if start else "") + shown[start:end] + ("..." if end < len(shown) else "")
                col = col - start + (3 if start else 0)
                width = max(1, min(width, _EXCERPT - (col - 1)))
            lines.append(f"  {num} | {shown}")
            lines.append(f"  {pad} | {' ' * (col - 1)}{'^' * width}")
    for note in notes:
        lines.append(f"  = {note.kind}: {note.message}")
    return "\n".join(lines)


def did_you_mean(name: str, candidates) -> str | None:
    """The closest candidate to ``name`` (edit distance), or None if nothing is close."""
    import difflib

    match = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return match[0] if match else None
