"""Helpers (no tests) for the symsg.dd tests: a brute-force model of ADDs. A function of n binary
variables is a numpy array of its 2**n values, assignment k giving variable i
the bit ``(k >> i) & 1``. Random expression trees are built both as ADDs and as
arrays, so every operation can be checked against the arrays."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

CONSTS = [0.0, 1.0, 2.0, -1.0, 0.5, 0.25, 3.0, -2.5, 1e-3, 0.1, 0.7]


def bits(n: int) -> np.ndarray:
    """bits(n)[i, k] = value of variable i in assignment k."""
    k = np.arange(1 << n)
    return np.array([(k >> i) & 1 for i in range(n)], dtype=np.int64).reshape(n, 1 << n)


def assignment(k: int, n: int) -> dict[int, int]:
    return {i: (k >> i) & 1 for i in range(n)}


def to_array(f, n: int) -> np.ndarray:
    """Evaluate an ADD at all 2**n assignments (through Add.eval)."""
    return np.array([f.eval(assignment(k, n)) for k in range(1 << n)])


def leaf(n: int):
    return st.one_of(st.tuples(st.just("var"), st.integers(0, n - 1)),
                     st.tuples(st.just("const"), st.sampled_from(CONSTS)))


def expr(n: int, max_leaves: int = 10):
    def extend(kids):
        return st.one_of(
            st.tuples(st.sampled_from(["+", "-", "*", "max", "min", "div", "gt", "eq", "ge"]), kids, kids),
            st.tuples(st.just("ite"), kids, kids, kids),
            st.tuples(st.sampled_from(["neg", "not"]), kids),
            st.tuples(st.sampled_from(["+c", "*c", "c-"]), kids, st.sampled_from(CONSTS)),
        )
    return st.recursive(leaf(n), extend, max_leaves=max_leaves)


@st.composite
def functions(draw, max_vars: int = 8, min_vars: int = 1, max_leaves: int = 10):
    """(n, tree) with n variables."""
    n = draw(st.integers(min_vars, max_vars))
    return n, draw(expr(n, max_leaves))


@st.composite
def boolean_functions(draw, max_vars: int = 8, min_vars: int = 1):
    n = draw(st.integers(min_vars, max_vars))
    a = draw(expr(n, 6))
    b = draw(expr(n, 6))
    return n, ("gt", a, b)


def build(m, t):
    """The ADD of a tree."""
    op = t[0]
    if op == "var":
        return m.var(t[1])
    if op == "const":
        return m.const(t[1])
    if op == "ite":
        return m.ite(build(m, t[1]), build(m, t[2]), build(m, t[3]))
    if op == "neg":
        return -build(m, t[1])
    if op == "not":
        return ~build(m, t[1])
    if op in ("+c", "*c", "c-"):
        f, c = build(m, t[1]), t[2]
        return f + c if op == "+c" else f * c if op == "*c" else c - f
    f, g = build(m, t[1]), build(m, t[2])
    if op == "+":
        return f + g
    if op == "-":
        return f - g
    if op == "*":
        return f * g
    if op == "max":
        return f.max(g)
    if op == "min":
        return f.min(g)
    if op == "div":  # a denominator that is never 0
        return f / (g * g + 1.0)
    if op == "gt":
        return f.gt(g)
    if op == "eq":
        return f.eq(g)
    if op == "ge":
        return f.ge(g)
    raise ValueError(op)


def brute(t, n: int) -> np.ndarray:
    """The value array of a tree, computed with numpy only."""
    op = t[0]
    if op == "var":
        return bits(n)[t[1]].astype(float)
    if op == "const":
        return np.full(1 << n, float(t[1]))
    if op == "ite":
        c, g, h = brute(t[1], n), brute(t[2], n), brute(t[3], n)
        return np.where(c != 0, g, h)
    if op == "neg":
        return -brute(t[1], n)
    if op == "not":
        return (brute(t[1], n) == 0).astype(float)
    if op in ("+c", "*c", "c-"):
        f, c = brute(t[1], n), t[2]
        return f + c if op == "+c" else f * c if op == "*c" else c - f
    f, g = brute(t[1], n), brute(t[2], n)
    if op == "+":
        return f + g
    if op == "-":
        return f - g
    if op == "*":
        return f * g
    if op == "max":
        return np.maximum(f, g)
    if op == "min":
        return np.minimum(f, g)
    if op == "div":
        d = g * g + 1.0
        return np.where(f == 0, 0.0, f / d)
    if op == "gt":
        return (f > g).astype(float)
    if op == "eq":
        return (f == g).astype(float)
    if op == "ge":
        return (f >= g).astype(float)
    raise ValueError(op)


def abstract(a: np.ndarray, n: int, vs: list[int], reduce) -> np.ndarray:
    """Abstract variables vs from a value array with a numpy reduction (result over n vars)."""
    cube = a.reshape([2] * n)  # axis n-1-i is variable i (C order: last axis = bit 0)
    axes = tuple(n - 1 - i for i in vs)
    r = reduce(cube, axis=axes, keepdims=True) if axes else cube
    return np.broadcast_to(r, cube.shape).reshape(-1)


def close(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=1e-12, atol=1e-12, equal_nan=False))
