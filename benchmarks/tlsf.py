"""A TLSF reader for the SYNTCOMP finite-trace benchmarks: TLSF text -> one LTLf formula.

It covers the part of TLSF 1.1 that the tlsf-fin corpus uses, written from the format's
description (no syfco):

- ``INFO`` (title and semantics are kept), ``GLOBAL`` with ``PARAMETERS`` (``N = 3;``,
  overridable) and ``DEFINITIONS`` (constants ``n = expr;`` and functions
  ``f(x, y) = expr;``, expanded at each use);
- ``MAIN`` with ``INPUTS``/``OUTPUTS`` (``a;`` or a bus ``s[expr];``, whose bits are the
  atoms ``s_0 ... s_{n-1}``) and the formula sections ``INITIALLY``, ``PRESET``,
  ``REQUIRE``, ``ASSERT`` (or ``INVARIANTS``), ``ASSUME`` (or ``ASSUMPTIONS``) and
  ``GUARANTEE`` (or ``GUARANTEES``), one formula per ``;``;
- expressions: integers with ``+ - * / %``, ``SIZEOF bus``, ``MIN``/``MAX`` of a set,
  comparisons ``== != < <= > >=``; sets ``{a..b}`` and ``{a, b, c}``; bus bits ``s[i]``;
  the big operators ``&&[...]`` and ``||[...]`` over bindings ``i IN set`` or
  ``lo <= i < hi`` (``<`` or ``<=`` on either side), comma-separated;
- formulas: ``true false ! && || -> <-> X X[!] F G U R W``.

Finite-trace semantics as in Spot and the TLSF-fin track: ``X[!]`` is the strong next
(there is a next position), ``X`` the weak next (there is none, or it satisfies the
argument); ``F G U R W`` as usual on finite traces. The spec means

    (INITIALLY && G REQUIRE && ASSUME) -> (PRESET && G ASSERT && GUARANTEE)

with empty parts left out (a spec with only guarantees is their conjunction).

The formula comes out as text in symsg's (and LTLf2DFA's) syntax: ``X`` strong, ``WX``
weak, ``&``, ``|``, ``->`` and ``<->``, parenthesised wherever the two grammars' binding
strengths could disagree, so it means the same to both.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass, field

_TOKEN = re.compile(r"""
    (?P<ws>\s+|//[^\n]*|/\*.*?\*/)
  | (?P<str>"(?:[^"\\]|\\.)*")
  | (?P<num>\d+)
  | (?P<strongnext>X\s*\[\s*!\s*\])
  | (?P<bigop>(?:&&|\|\|)\s*\[)
  | (?P<name>[A-Za-z_][A-Za-z0-9_@']*)
  | (?P<op><->|->|&&|\|\||==|!=|<=|>=|\.\.|[!<>+\-*/%(){}\[\],;:=])
""", re.X | re.S)

FORMULA_SECTIONS = {"INITIALLY": "initially", "PRESET": "preset", "REQUIRE": "require",
                    "ASSERT": "assert", "INVARIANTS": "assert", "ASSUME": "assume",
                    "ASSUMPTIONS": "assume", "GUARANTEE": "guarantee",
                    "GUARANTEES": "guarantee"}
_UNARY_TEMPORAL = {"X": "WX", "F": "F", "G": "G"}    # TLSF-fin's X is the weak next
_BINARY_TEMPORAL = {"U", "R", "W"}


class TlsfError(ValueError):
    """Text that this reader does not understand (with the offending token)."""


@dataclass
class Tlsf:
    """One expanded spec: the signals (bus bits expanded) and the formula's sections."""

    title: str
    semantics: str
    inputs: list[str]
    outputs: list[str]
    sections: dict[str, list] = field(default_factory=dict)

    @property
    def formula(self) -> "Node":
        """The whole spec as one formula (the module docstring's implication)."""
        sec = {k: self.sections.get(k, []) for k in set(FORMULA_SECTIONS.values())}
        left = sec["initially"] + [("G", f) for f in sec["require"]] + sec["assume"]
        right = sec["preset"] + [("G", f) for f in sec["assert"]] + sec["guarantee"]
        rhs = conj(right)
        return ("->", conj(left), rhs) if left else rhs

    def text(self) -> str:
        """The formula in symsg's / LTLf2DFA's syntax."""
        return to_text(self.formula)


# ------------------------------------------------------------------ tokens and parsing

def tokens(text: str) -> list[tuple[str, str]]:
    out, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise TlsfError(f"unexpected character {text[pos]!r} at offset {pos}")
        pos = m.end()
        kind = m.lastgroup
        if kind == "ws":
            continue
        value = m.group()
        if kind == "strongnext":
            value = "X[!]"
        elif kind == "bigop":
            value = value[:2] + "["
        out.append((kind, value))
    out.append(("end", ""))
    return out


class _Parser:
    """Recursive descent over the token list; expressions become tuples (``Node``)."""

    # binding strength of the binary operators, loosest first (TLSF 1.1's order)
    LEVELS = [("<->",), ("->",), ("||",), ("&&",), ("U", "R", "W"),
              ("==", "!=", "<", "<=", ">", ">="), ("+", "-"), ("*", "/", "%")]
    RIGHT = {"->", "U", "R", "W"}

    def __init__(self, text: str):
        self.toks = tokens(text)
        self.i = 0

    def peek(self, k: int = 0) -> str:
        return self.toks[self.i + k][1]

    def kind(self, k: int = 0) -> str:
        return self.toks[self.i + k][0]

    def take(self, expected: str | None = None) -> str:
        value = self.toks[self.i][1]
        if expected is not None and value != expected:
            raise TlsfError(f"expected {expected!r}, found {value or 'end of text'!r}")
        self.i += 1
        return value

    def skip_block(self) -> None:
        self.take("{")
        depth = 1
        while depth:
            v = self.take()
            if v == "":
                raise TlsfError("unclosed '{'")
            depth += {"{": 1, "}": -1}.get(v, 0)

    # expressions ----------------------------------------------------------------
    def expr(self, level: int = 0):
        if level == len(self.LEVELS):
            return self.unary()
        ops = self.LEVELS[level]
        left = self.expr(level + 1)
        if self.peek() not in ops:
            return left
        if ops[0] in self.RIGHT:
            op = self.take()
            return (op, left, self.expr(level))
        while self.peek() in ops:
            op = self.take()
            left = (op, left, self.expr(level + 1))
        return left

    def unary(self):
        v, k = self.peek(), self.kind()
        if v == "!":
            self.take()
            return ("!", self.unary())
        if v == "-":
            self.take()
            return ("neg", self.unary())
        if v == "X[!]":
            self.take()
            return ("X", self.unary())
        if k == "name" and v in _UNARY_TEMPORAL:
            self.take()
            return (_UNARY_TEMPORAL[v], self.unary())
        if k == "name" and v == "SIZEOF":
            self.take()
            return ("sizeof", self.unary())
        if k == "name" and v in ("MIN", "MAX"):
            self.take()
            return (v.lower(), self.unary())
        if k == "bigop":
            self.take()
            binds = self.bindings()
            return ("big", v[:2], binds, self.unary())
        return self.postfix(self.primary())

    def bindings(self):
        out = []
        while True:
            if self.kind() == "name" and self.peek(1) == "IN":
                var = self.take()
                self.take("IN")
                out.append(("in", var, self.expr(5)))
            else:                               # lo <= i < hi
                lo = self.expr(6)
                op1 = self.take()
                var = self.take()
                op2 = self.take()
                hi = self.expr(6)
                if op1 not in ("<", "<=") or op2 not in ("<", "<="):
                    raise TlsfError(f"a range binding is lo <(=) i <(=) hi, not {op1} {op2}")
                out.append(("range", var, lo, op1, op2, hi))
            if self.peek() == ",":
                self.take()
                continue
            self.take("]")
            return out

    def postfix(self, node):
        while self.peek() == "[":
            self.take()
            index = self.expr()
            self.take("]")
            node = ("index", node, index)
        return node

    def primary(self):
        k, v = self.kind(), self.peek()
        if v == "(":
            self.take()
            e = self.expr()
            self.take(")")
            return e
        if v == "{":
            self.take()
            if self.peek() == "}":
                self.take()
                return ("set", [])
            first = self.expr()
            if self.peek() == "..":
                self.take()
                last = self.expr()
                self.take("}")
                return ("range_set", first, last)
            items = [first]
            while self.peek() == ",":
                self.take()
                items.append(self.expr())
            self.take("}")
            return ("set", items)
        if k == "num":
            self.take()
            return ("num", int(v))
        if k == "name":
            self.take()
            if v in ("true", "false"):
                return ("const", v == "true")
            if self.peek() == "(":
                self.take()
                args = []
                if self.peek() != ")":
                    args.append(self.expr())
                    while self.peek() == ",":
                        self.take()
                        args.append(self.expr())
                self.take(")")
                return ("call", v, args)
            return ("name", v)
        raise TlsfError(f"unexpected {v or 'end of text'!r}")

    # the file ---------------------------------------------------------------------
    def statements(self):
        """``{ stmt; stmt; ... }`` as a list of expressions."""
        self.take("{")
        out = []
        while self.peek() != "}":
            if self.peek() != ";":              # an empty statement is allowed
                out.append(self.expr())
            self.take(";")
        self.take("}")
        return out


Node = tuple


def conj(parts: list) -> Node:
    return ("&&", *parts) if len(parts) > 1 else (parts[0] if parts else ("const", True))


# ------------------------------------------------------------------ evaluation

class _Eval:
    """Expands parameters, definitions, buses and big operators into a formula tree."""

    def __init__(self, params: dict, definitions: dict, signals: dict):
        self.env = dict(params)
        self.functions = definitions           # name -> (args, body)
        self.signals = signals                 # name -> None (a bit) or size (a bus)

    def value(self, e, env):
        """Evaluate an expression: int, frozenset, ('bus', name, size) or a formula."""
        op = e[0]
        if op == "num":
            return e[1]
        if op == "const":
            return ("const", e[1])
        if op == "name":
            name = e[1]
            if name in env:
                return env[name]
            if name in self.signals:
                size = self.signals[name]
                return ("atom", name) if size is None else ("bus", name, size)
            if name in self.functions and not self.functions[name][0]:
                return self.value(self.functions[name][1], env)
            raise TlsfError(f"unknown name {name!r}")
        if op == "call":
            args, body = self.functions.get(e[1], (None, None))
            if args is None or len(args) != len(e[2]):
                raise TlsfError(f"unknown function {e[1]}/{len(e[2])}")
            inner = dict(self.env)
            inner.update(zip(args, (self.value(a, env) for a in e[2])))
            return self.value(body, inner)
        if op == "index":
            bus, i = self.value(e[1], env), self.value(e[2], env)
            if not (isinstance(bus, tuple) and bus[0] == "bus") or not isinstance(i, int):
                raise TlsfError(f"cannot index {bus!r} with {i!r}")
            if not 0 <= i < bus[2]:
                raise TlsfError(f"index {i} out of {bus[1]}[{bus[2]}]")
            return ("atom", f"{bus[1]}_{i}")
        if op == "sizeof":
            bus = self.value(e[1], env)
            return bus[2] if isinstance(bus, tuple) and bus[0] == "bus" else len(bus)
        if op in ("min", "max"):
            s = self.value(e[1], env)
            return (min if op == "min" else max)(s)
        if op == "range_set":
            return frozenset(range(self.value(e[1], env), self.value(e[2], env) + 1))
        if op == "set":
            return frozenset(self.value(x, env) for x in e[1])
        if op == "neg":
            return -self.value(e[1], env)
        if op == "big":
            parts = [self.value(e[3], b) for b in self._assignments(e[2], env)]
            if len(parts) == 1:
                return parts[0]
            return ("&&" if e[1] == "&&" else "||", *parts) if parts else \
                ("const", e[1] == "&&")
        if op in ("+", "-", "*", "/", "%"):
            a, b = self.value(e[1], env), self.value(e[2], env)
            return {"+": a + b, "-": a - b, "*": a * b, "/": a // b if b else 0,
                    "%": a % b if b else 0}[op]
        if op in ("==", "!=", "<", "<=", ">", ">="):
            a, b = self.value(e[1], env), self.value(e[2], env)
            result = {"==": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b,
                      ">=": a >= b}[op]
            return ("const", result)
        if op == "!" or op in ("WX", "X", "F", "G"):
            return (op, self.formula(e[1], env))
        if op in ("&&", "||", "->", "<->", "U", "R", "W"):
            return (op, self.formula(e[1], env), self.formula(e[2], env))
        raise TlsfError(f"cannot evaluate {op!r}")

    def formula(self, e, env):
        v = self.value(e, env)
        if not isinstance(v, tuple) or v[0] in ("bus",):
            raise TlsfError(f"expected a formula, got {v!r}")
        return v

    def _assignments(self, binds, env):
        if not binds:
            yield env
            return
        b, rest = binds[0], binds[1:]
        if b[0] == "in":
            values = sorted(self.value(b[2], env))
        else:
            _, _, lo, op1, op2, hi = b
            lo_v, hi_v = self.value(lo, env), self.value(hi, env)
            values = range(lo_v + (op1 == "<"), hi_v + (op2 == "<="))
        for x in values:
            yield from self._assignments(rest, {**env, b[1]: x})


def _signal_names(decls, ev: _Eval) -> list[str]:
    names = []
    for d in decls:
        if d[0] == "name":
            ev.signals[d[1]] = None
            names.append(d[1])
        elif d[0] == "index" and d[1][0] == "name":
            size = ev.value(d[2], ev.env)
            ev.signals[d[1][1]] = size
            names.extend(f"{d[1][1]}_{i}" for i in range(size))
        else:
            raise TlsfError(f"not a signal declaration: {d!r}")
    return names


def read_tlsf(text: str, params: dict | None = None) -> Tlsf:
    """Expand a TLSF spec; ``params`` overrides GLOBAL PARAMETERS by name."""
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 20000))
    try:
        return _read(text, params or {})
    finally:
        sys.setrecursionlimit(old)


def _read(text: str, overrides: dict) -> Tlsf:
    p = _Parser(text)
    title, semantics = "", ""
    ev = _Eval(dict(overrides), {}, {})
    spec = None
    while p.peek() != "":
        block = p.take()
        if block == "INFO":
            p.take("{")
            while p.peek() != "}":
                key = p.take()
                p.take(":")
                value = p.take()
                while p.peek() == ",":
                    p.take()
                    value += "," + p.take()
                if key == "TITLE":
                    title = value.strip('"')
                elif key == "SEMANTICS":
                    semantics = value
            p.take("}")
        elif block == "GLOBAL":
            p.take("{")
            while p.peek() != "}":
                sub = p.take()
                if sub not in ("PARAMETERS", "DEFINITIONS"):
                    raise TlsfError(f"unknown GLOBAL section {sub}")
                _definitions(p, ev, params=sub == "PARAMETERS")
            p.take("}")
        elif block == "MAIN":
            spec = _main(p, ev, title, semantics)
        else:
            raise TlsfError(f"unknown block {block!r}")
    if spec is None:
        raise TlsfError("no MAIN block")
    return spec


def _definitions(p: _Parser, ev: _Eval, params: bool = False) -> None:
    """``{ name = expr; name(args) = expr; ... }`` (a definition's ``=`` is not ``==``)."""
    p.take("{")
    while p.peek() != "}":
        name = p.take()
        args = []
        if p.peek() == "(":
            p.take()
            while p.peek() != ")":
                args.append(p.take())
                if p.peek() == ",":
                    p.take()
            p.take(")")
        p.take("=")
        body = p.expr()
        p.take(";")
        if params:
            if name not in ev.env:              # an override set beforehand wins
                ev.env[name] = ev.value(body, ev.env)
        else:
            ev.functions[name] = (tuple(args), body)
    p.take("}")


def _main(p: _Parser, ev: _Eval, title: str, semantics: str) -> Tlsf:
    p.take("{")
    spec = Tlsf(title, semantics, [], [])
    while p.peek() != "}":
        sec = p.take()
        if sec in ("INPUTS", "OUTPUTS"):
            names = _signal_names(p.statements(), ev)
            (spec.inputs if sec == "INPUTS" else spec.outputs).extend(names)
        elif sec in FORMULA_SECTIONS:
            key = FORMULA_SECTIONS[sec]
            spec.sections.setdefault(key, []).extend(
                ev.formula(f, ev.env) for f in p.statements())
        else:
            raise TlsfError(f"unknown MAIN section {sec}")
    p.take("}")
    return spec


# ------------------------------------------------------------------ printing

_SYMBOL = {"&&": " & ", "||": " | ", "->": " -> ", "<->": " <-> ", "U": " U ", "R": " R ",
           "W": " W "}


def to_text(f: Node) -> str:
    """``f`` in symsg's syntax; a binary operand is parenthesised unless it is an atom, a
    constant or a unary formula, and same-operator chains of ``&``/``|`` stay flat."""
    out: list[str] = []
    stack: list = [f]
    while stack:                              # iterative: corpus formulas are long
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        op = item[0]
        if op == "paren":
            stack.extend([")", item[1], "("])
        elif op == "atom":
            out.append(item[1])
        elif op == "const":
            out.append("true" if item[1] else "false")
        elif op in ("!", "X", "WX", "F", "G"):
            stack.append(_operand(item[1]))
            out.append("!" if op == "!" else op + " ")
        elif op in ("&&", "||"):
            args = _flatten(item)
            for k in range(len(args) - 1, -1, -1):
                stack.append(_operand(args[k], op))
                if k:
                    stack.append(_SYMBOL[op])
        else:
            stack.extend([_operand(item[2]), _SYMBOL[op], _operand(item[1])])
    return "".join(out)


def _flatten(f: Node) -> list:
    """The arguments of a chain of one associative operator (``a && (b && c)``: a, b, c)."""
    op, args, todo = f[0], [], list(reversed(f[1:]))
    while todo:
        g = todo.pop()
        if g[0] == op:
            todo.extend(reversed(g[1:]))
        else:
            args.append(g)
    return args


def _operand(g: Node, parent: str | None = None) -> Node:
    if g[0] in ("atom", "const", "!", "X", "WX", "F", "G") or g[0] == parent:
        return g
    return ("paren", g)
