"""LTLf AST -> text in ``grammar/ltlf.lark`` syntax, with as few parentheses as
the precedence ladder allows.

``parse_ltlf(to_text(f)) == f`` holds for every formula whose And/Or nodes
have at least two arguments and whose atom names are identifiers or ground
atoms in canonical text (in particular for every output of ``simplify``).
"""

from __future__ import annotations

from symsg.logic.ltlf_ast import (Formula, LAlways, LAnd, LAtom, LEquiv, LEventually, LFalse,
                                  LImplies, LLast, LNext, LNot, LOr, LRelease, LTrue, LUntil,
                                  LWeakNext, LWeakUntil)

# Precedence levels, loosest first (grammar/ltlf.lark).
_EQUIV, _IMPLIES, _OR, _AND, _UNTIL, _RELEASE, _UNARY, _ATOM = range(1, 9)

_UNARY_OPS = {LNot: "!", LNext: "X ", LWeakNext: "WX ", LEventually: "F ", LAlways: "G "}
_BINARY_OPS = {LUntil: " U ", LRelease: " R ", LWeakUntil: " W "}


def _level(f: Formula) -> int:
    if isinstance(f, LEquiv):
        return _EQUIV
    if isinstance(f, LImplies):
        return _IMPLIES
    if isinstance(f, LOr):
        return _OR if len(f.args) > 1 else _level(f.args[0]) if f.args else _ATOM
    if isinstance(f, LAnd):
        return _AND if len(f.args) > 1 else _level(f.args[0]) if f.args else _ATOM
    if isinstance(f, (LUntil, LWeakUntil)):
        return _UNTIL
    if isinstance(f, LRelease):
        return _RELEASE
    if isinstance(f, tuple(_UNARY_OPS)):
        return _UNARY
    return _ATOM


def _wrap(f: Formula, need: bool) -> str:
    text = to_text(f)
    return f"({text})" if need else text


def to_text(f: Formula) -> str:
    """The formula in ltlf.lark syntax, e.g. ``"F (a & X b) | !c"``."""
    if isinstance(f, LTrue):
        return "true"
    if isinstance(f, LFalse):
        return "false"
    if isinstance(f, LLast):
        return "last"
    if isinstance(f, LAtom):
        return f.name
    if isinstance(f, (LAnd, LOr)):
        if not f.args:
            return "true" if isinstance(f, LAnd) else "false"
        if len(f.args) == 1:
            return to_text(f.args[0])
        level = _level(f)
        sep = " & " if isinstance(f, LAnd) else " | "
        return sep.join(_wrap(g, _level(g) <= level) for g in f.args)
    if isinstance(f, tuple(_UNARY_OPS)):
        op = _UNARY_OPS[type(f)]
        return op + _wrap(f.arg, _level(f.arg) < _UNARY)
    if isinstance(f, tuple(_BINARY_OPS)):  # right-associative; R binds tighter than U, W
        level = _level(f)
        return (_wrap(f.left, _level(f.left) <= level) + _BINARY_OPS[type(f)]
                + _wrap(f.right, _level(f.right) < level))
    if isinstance(f, LImplies):  # left-associative
        return (_wrap(f.left, _level(f.left) < _IMPLIES) + " -> "
                + _wrap(f.right, _level(f.right) <= _IMPLIES))
    if isinstance(f, LEquiv):  # a chain a <-> b <-> c would mean "all equal": never print one
        return (_wrap(f.left, _level(f.left) <= _EQUIV) + " <-> "
                + _wrap(f.right, _level(f.right) <= _EQUIV))
    raise TypeError(f"to_text: not a formula: {f!r}")
