"""Canonical simplification and negation normal form of LTLf formulas.

``simplify`` rewrites bottom-up with equivalences that hold over non-empty
finite traces: And/Or are flattened, deduplicated and sorted (by printed
text, which is injective on simplified formulas; see ``order_key``), constants are folded
(``a U true = true``, ``X false = false``, ``WX true = true``,
``WX false = last``; but ``X true`` = "not last" stays), double negation and
complementary literals (``a & !a``) vanish, and idempotent temporal
operators collapse (``F F a = F a``, ``a U a = a``).  The result is a fixed
point (``simplify(simplify(f)) == simplify(f)``).

``nnf`` pushes negations down to atoms with the LTLf dualities
(``!X a = WX !a``, ``!(a U b) = !a R !b``, ``a W b = b R (a | b)``,
``!last = X true``), which is the input the DFA construction expects.
"""

from __future__ import annotations

from symsg.logic.ltlf_ast import (Formula, LAlways, LAnd, LAtom, LEquiv, LEventually, LFalse,
                                  LImplies, LLast, LNext, LNot, LOr, LRelease, LTrue, LUntil,
                                  LWeakNext, LWeakUntil)
from symsg.logic.printer import to_text

TRUE = LTrue()
FALSE = LFalse()


def order_key(f: Formula) -> tuple[str, bool, str]:
    """Sort key of And/Or arguments: by printed text, a negation right after its argument.

    Injective (it ends with the full text), so sorting is canonical; reads ``a & !b & c``.
    """
    if isinstance(f, LNot):
        return (to_text(f.arg), True, to_text(f))
    return (to_text(f), False, "")


def _negate(f: Formula) -> Formula:
    """Simplified negation of a simplified formula."""
    if isinstance(f, LTrue):
        return FALSE
    if isinstance(f, LFalse):
        return TRUE
    if isinstance(f, LNot):
        return f.arg
    return LNot(f, span=f.span)


def junction(cls, args, span=None) -> Formula:
    """The simplified And (``cls`` LAnd) or Or of simplified ``args``: flattened, constants
    folded, deduplicated, complements detected, sorted."""
    unit, zero = (LTrue, LFalse) if cls is LAnd else (LFalse, LTrue)
    flat: dict[Formula, None] = {}
    for g in args:
        parts = g.args if isinstance(g, cls) else (g,)
        for p in parts:
            if isinstance(p, zero):
                return zero()
            if not isinstance(p, unit):
                flat.setdefault(p, None)
    items = list(flat)
    present = set(items)
    for g in items:
        if isinstance(g, LNot) and g.arg in present:
            return zero()
    if not items:
        return unit()
    if len(items) == 1:
        return items[0]
    items.sort(key=order_key)
    return cls(tuple(items), span=span)


def simplify(f: Formula) -> Formula:
    """The canonical simplified form of ``f`` (see the module docstring)."""
    if isinstance(f, (LTrue, LFalse, LAtom, LLast)):
        return f
    if isinstance(f, LNot):
        return _negate(simplify(f.arg))
    if isinstance(f, (LAnd, LOr)):
        return junction(type(f), [simplify(g) for g in f.args], f.span)
    if isinstance(f, LImplies):
        a, b = simplify(f.left), simplify(f.right)
        if isinstance(a, LTrue):
            return b
        if isinstance(a, LFalse) or isinstance(b, LTrue) or a == b:
            return TRUE
        if isinstance(b, LFalse):
            return _negate(a)
        return LImplies(a, b, span=f.span)
    if isinstance(f, LEquiv):
        a, b = simplify(f.left), simplify(f.right)
        if a == b:
            return TRUE
        for x, y in ((a, b), (b, a)):
            if isinstance(x, LTrue):
                return y
            if isinstance(x, LFalse):
                return _negate(y)
        if _negate(a) == b:
            return FALSE
        a, b = sorted((a, b), key=order_key)
        return LEquiv(a, b, span=f.span)
    if isinstance(f, LNext):
        a = simplify(f.arg)
        return FALSE if isinstance(a, LFalse) else LNext(a, span=f.span)
    if isinstance(f, LWeakNext):
        a = simplify(f.arg)
        if isinstance(a, LTrue):
            return TRUE
        if isinstance(a, LFalse):
            return LLast(span=f.span)
        return LWeakNext(a, span=f.span)
    if isinstance(f, (LEventually, LAlways)):
        a = simplify(f.arg)
        if isinstance(a, (LTrue, LFalse, type(f))):
            return a
        return type(f)(a, span=f.span)
    if isinstance(f, LUntil):
        a, b = simplify(f.left), simplify(f.right)
        if isinstance(b, (LTrue, LFalse)) or isinstance(a, LFalse) or a == b:
            return b
        if isinstance(a, LTrue):
            return simplify(LEventually(b, span=f.span))
        return LUntil(a, b, span=f.span)
    if isinstance(f, LRelease):
        a, b = simplify(f.left), simplify(f.right)
        if isinstance(b, (LTrue, LFalse)) or isinstance(a, LTrue) or a == b:
            return b
        if isinstance(a, LFalse):
            return simplify(LAlways(b, span=f.span))
        return LRelease(a, b, span=f.span)
    if isinstance(f, LWeakUntil):
        a, b = simplify(f.left), simplify(f.right)
        if isinstance(a, LTrue) or isinstance(b, LTrue):
            return TRUE
        if isinstance(b, LFalse):
            return simplify(LAlways(a, span=f.span))
        if isinstance(a, LFalse) or a == b:
            return b
        return LWeakUntil(a, b, span=f.span)
    raise TypeError(f"simplify: not a formula: {f!r}")


def nnf(f: Formula, negate: bool = False) -> Formula:
    """Negation normal form of ``f`` (or of ``!f``): negations only on atoms; no ->, <->, W.

    ``last`` becomes ``WX false`` (and ``!last`` becomes ``X true``).
    """
    if isinstance(f, LTrue):
        return FALSE if negate else TRUE
    if isinstance(f, LFalse):
        return TRUE if negate else FALSE
    if isinstance(f, LAtom):
        return LNot(f, span=f.span) if negate else f
    if isinstance(f, LLast):
        return LNext(TRUE) if negate else LWeakNext(FALSE)
    if isinstance(f, LNot):
        return nnf(f.arg, not negate)
    if isinstance(f, (LAnd, LOr)):
        cls = type(f)
        if negate:
            cls = LOr if cls is LAnd else LAnd
        return cls(tuple(nnf(g, negate) for g in f.args))
    if isinstance(f, LImplies):
        if negate:
            return LAnd((nnf(f.left), nnf(f.right, True)))
        return LOr((nnf(f.left, True), nnf(f.right)))
    if isinstance(f, LEquiv):
        a, na = nnf(f.left), nnf(f.left, True)
        b, nb = nnf(f.right), nnf(f.right, True)
        if negate:
            return LOr((LAnd((a, nb)), LAnd((na, b))))
        return LOr((LAnd((a, b)), LAnd((na, nb))))
    if isinstance(f, LNext):
        return LWeakNext(nnf(f.arg, True)) if negate else LNext(nnf(f.arg))
    if isinstance(f, LWeakNext):
        return LNext(nnf(f.arg, True)) if negate else LWeakNext(nnf(f.arg))
    if isinstance(f, LEventually):
        return LAlways(nnf(f.arg, True)) if negate else LEventually(nnf(f.arg))
    if isinstance(f, LAlways):
        return LEventually(nnf(f.arg, True)) if negate else LAlways(nnf(f.arg))
    if isinstance(f, LUntil):
        if negate:
            return LRelease(nnf(f.left, True), nnf(f.right, True))
        return LUntil(nnf(f.left), nnf(f.right))
    if isinstance(f, LRelease):
        if negate:
            return LUntil(nnf(f.left, True), nnf(f.right, True))
        return LRelease(nnf(f.left), nnf(f.right))
    if isinstance(f, LWeakUntil):  # a W b = b R (a | b);  !(a W b) = !b U (!a & !b)
        if negate:
            return LUntil(nnf(f.right, True), LAnd((nnf(f.left, True), nnf(f.right, True))))
        return LRelease(nnf(f.right), LOr((nnf(f.left), nnf(f.right))))
    raise TypeError(f"nnf: not a formula: {f!r}")
