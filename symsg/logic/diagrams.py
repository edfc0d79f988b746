"""Letter diagrams: a DFA's transition function as shared decision diagrams over the atoms.

A state's outgoing transitions are one reduced, ordered decision diagram
over the atoms (level i tests atom i) whose leaves are target states: the
letters that reach a leaf are the paths to it, so the guards of one state
are disjoint and cover every letter by construction. All diagrams of a
construction live in one hash-consed table (:class:`Diagrams`), so equal
transition functions are equal node ids. Products, minimisation signatures
and guards are then dictionary operations on node ids, with no Boolean
operation per edge: a DFA of 4,096 states and 531,441 transitions costs
about one table look-up per diagram node.

Node ids: an inner node is an index >= 0 into ``nodes``; the leaf of state t
is ``-1 - t``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

Cube = tuple[tuple[int, bool], ...]      # (atom level, value), levels increasing


def leaf(t: int) -> int:
    return -1 - t


def target(n: int) -> int:
    return -1 - n


class Diagrams:
    """The unique table of inner nodes ``(level, low, high)``."""

    def __init__(self) -> None:
        self.nodes: list[tuple[int, int, int]] = []
        self.table: dict[tuple[int, int, int], int] = {}

    def mk(self, level: int, lo: int, hi: int) -> int:
        """The reduced node testing atom ``level``: ``lo`` when false, ``hi`` when true."""
        if lo == hi:
            return lo
        key = (level, lo, hi)
        n = self.table.get(key)
        if n is None:
            n = self.table[key] = len(self.nodes)
            self.nodes.append(key)
        return n

    def relabel(self, root: int, rename: Callable[[int], int], memo: dict[int, int]) -> int:
        """The diagram with every leaf t replaced by leaf ``rename(t)`` (lows first)."""
        if root < 0:
            return leaf(rename(-1 - root))
        r = memo.get(root)
        if r is None:
            level, lo, hi = self.nodes[root]
            a = self.relabel(lo, rename, memo)
            r = memo[root] = self.mk(level, a, self.relabel(hi, rename, memo))
        return r

    def product(self, a: int, b: int, pair: Callable[[int, int], int],
                memo: dict[tuple[int, int], int]) -> int:
        """The diagram reading both: leaf ``pair(t, u)`` where ``a`` leads to t, ``b`` to u."""
        if a < 0 and b < 0:
            return leaf(pair(-1 - a, -1 - b))
        key = (a, b)
        r = memo.get(key)
        if r is not None:
            return r
        la = self.nodes[a][0] if a >= 0 else 1 << 30
        lb = self.nodes[b][0] if b >= 0 else 1 << 30
        level = min(la, lb)
        a0, a1 = (self.nodes[a][1], self.nodes[a][2]) if la == level else (a, a)
        b0, b1 = (self.nodes[b][1], self.nodes[b][2]) if lb == level else (b, b)
        lo = self.product(a0, b0, pair, memo)
        r = memo[key] = self.mk(level, lo, self.product(a1, b1, pair, memo))
        return r

    def targets(self, root: int) -> list[int]:
        """The leaves reachable from ``root``, as states, in first-visit order (lows first)."""
        out: dict[int, None] = {}
        seen: set[int] = set()
        stack = [root]
        while stack:
            n = stack.pop()
            if n < 0:
                out.setdefault(-1 - n, None)
            elif n not in seen:
                seen.add(n)
                _, lo, hi = self.nodes[n]
                stack.append(hi)
                stack.append(lo)
        return list(out)

    def path_count(self, root: int, memo: dict[int, int]) -> int:
        if root < 0:
            return 1
        r = memo.get(root)
        if r is None:
            _, lo, hi = self.nodes[root]
            r = memo[root] = self.path_count(lo, memo) + self.path_count(hi, memo)
        return r

    def paths(self, root: int) -> dict[int, list[Cube]]:
        """Target -> the cubes of the paths leading to it (disjoint, covering all letters)."""
        out: dict[int, list[Cube]] = {}
        stack: list[tuple[int, Cube]] = [(root, ())]
        while stack:
            n, cube = stack.pop()
            if n < 0:
                out.setdefault(-1 - n, []).append(cube)
                continue
            level, lo, hi = self.nodes[n]
            stack.append((hi, cube + ((level, True),)))
            stack.append((lo, cube + ((level, False),)))
        return out


@dataclass
class LetterAutomaton:
    """A complete DFA whose state s moves by the letter diagram ``delta[s]``.

    Level i of the diagrams tests ``atoms[i]``; the initial state is 0.
    """

    diagrams: Diagrams
    atoms: tuple[str, ...]
    delta: list[int]
    accepting: list[bool]

    @property
    def num_states(self) -> int:
        return len(self.accepting)

    def step(self, state: int, letter) -> int:
        """The successor of ``state`` on ``letter`` (a set of true atom names)."""
        n = self.delta[state]
        nodes = self.diagrams.nodes
        while n >= 0:
            level, lo, hi = nodes[n]
            n = hi if self.atoms[level] in letter else lo
        return -1 - n

    def num_transitions(self) -> int:
        """Edges of the DFA: distinct (state, target) pairs."""
        return sum(len(self.diagrams.targets(d)) for d in self.delta)


FALSE = leaf(0)
TRUE = leaf(1)


class BoolDiagrams(Diagrams):
    """Diagrams over the atoms with leaves false (``leaf(0)``) and true (``leaf(1)``): the
    guards' Boolean functions, for printing them as small sums of products (:meth:`isop`)."""

    def __init__(self) -> None:
        super().__init__()
        self._and: dict[tuple[int, int], int] = {}
        self._not: dict[int, int] = {}

    def guard(self, d: Diagrams, root: int, t: int, memo: dict[int, int]) -> int:
        """The letters on which diagram ``root`` of table ``d`` leads to state ``t``."""
        if root < 0:
            return TRUE if -1 - root == t else FALSE
        r = memo.get(root)
        if r is None:
            level, lo, hi = d.nodes[root]
            a = self.guard(d, lo, t, memo)
            r = memo[root] = self.mk(level, a, self.guard(d, hi, t, memo))
        return r

    def neg(self, u: int) -> int:
        if u < 0:
            return TRUE if u == FALSE else FALSE
        r = self._not.get(u)
        if r is None:
            level, lo, hi = self.nodes[u]
            a = self.neg(lo)
            r = self._not[u] = self.mk(level, a, self.neg(hi))
        return r

    def _cof(self, u: int, level: int) -> tuple[int, int]:
        if u >= 0 and self.nodes[u][0] == level:
            return self.nodes[u][1], self.nodes[u][2]
        return u, u

    def _top(self, u: int) -> int:
        return self.nodes[u][0] if u >= 0 else 1 << 30

    def conj(self, u: int, v: int) -> int:
        if u == FALSE or v == FALSE:
            return FALSE
        if u == TRUE or u == v:
            return v
        if v == TRUE:
            return u
        key = (u, v) if u < v else (v, u)
        r = self._and.get(key)
        if r is None:
            level = min(self._top(u), self._top(v))
            u0, u1 = self._cof(u, level)
            v0, v1 = self._cof(v, level)
            a = self.conj(u0, v0)
            r = self._and[key] = self.mk(level, a, self.conj(u1, v1))
        return r

    def disj(self, u: int, v: int) -> int:
        return self.neg(self.conj(self.neg(u), self.neg(v)))

    def path_count_to(self, u: int, t: int, memo: dict[int, int]) -> int:
        """The number of paths from ``u`` to the leaf ``t`` (TRUE or FALSE)."""
        if u < 0:
            return 1 if u == t else 0
        r = memo.get(u)
        if r is None:
            _, lo, hi = self.nodes[u]
            r = memo[u] = self.path_count_to(lo, t, memo) + self.path_count_to(hi, t, memo)
        return r

    def dominator(self, root: int) -> tuple[int, bool] | None:
        """The highest inner node ``w != root`` that every path from ``root`` to TRUE passes
        through (``(w, True)``: ``root = root[w := TRUE] & w``, the two over disjoint
        atoms), or else every path to FALSE (``(w, False)``: ``root = root[w := FALSE] |
        w``); None if there is none. By path counts: ``w`` dominates the paths to a leaf
        when the paths through it, ``down(w) * up(w)``, are all of them."""
        if root < 0:
            return None
        order, seen, stack = [], {root}, [root]
        while stack:
            n = stack.pop()
            order.append(n)
            for c in self.nodes[n][1:]:
                if c >= 0 and c not in seen:
                    seen.add(c)
                    stack.append(c)
        order.sort(key=lambda n: self.nodes[n][0])
        down = dict.fromkeys(order, 0)
        down[root] = 1
        for n in order:
            for c in self.nodes[n][1:]:
                if c >= 0:
                    down[c] += down[n]
        ups = {t: {} for t in (TRUE, FALSE)}
        totals = {t: self.path_count_to(root, t, ups[t]) for t in (TRUE, FALSE)}
        for n in order[1:]:
            for t in (TRUE, FALSE):
                if totals[t] and down[n] * self.path_count_to(n, t, ups[t]) == totals[t]:
                    return n, t == TRUE
        return None

    def substitute(self, u: int, w: int, by: int, memo: dict[int, int]) -> int:
        """``u`` with the node ``w`` replaced by the leaf ``by``."""
        if u == w:
            return by
        if u < 0:
            return u
        r = memo.get(u)
        if r is None:
            level, lo, hi = self.nodes[u]
            a = self.substitute(lo, w, by, memo)
            r = memo[u] = self.mk(level, a, self.substitute(hi, w, by, memo))
        return r

    def isop(self, lower: int, upper: int, memo: dict) -> tuple[list[Cube], int]:
        """An irredundant cover C with lower <= C <= upper, as cubes, and C's diagram.

        Minato-Morreale ("Fast generation of prime-irredundant covers from binary
        decision diagrams", IEICE 1993).
        """
        key = (lower, upper)
        r = memo.get(key)
        if r is not None:
            return r
        if lower == FALSE:
            r = ([], FALSE)
        elif upper == TRUE:
            r = ([()], TRUE)
        else:
            x = min(self._top(lower), self._top(upper))
            l0, l1 = self._cof(lower, x)
            u0, u1 = self._cof(upper, x)
            c0, r0 = self.isop(self.conj(l0, self.neg(u1)), u0, memo)
            c1, r1 = self.isop(self.conj(l1, self.neg(u0)), u1, memo)
            rest = self.disj(self.conj(l0, self.neg(r0)), self.conj(l1, self.neg(r1)))
            cs, rs = self.isop(rest, self.conj(u0, u1), memo)
            cubes = ([((x, False),) + c for c in c0] + [((x, True),) + c for c in c1] + cs)
            r = (cubes, self.mk(x, self.disj(r0, rs), self.disj(r1, rs)))
        memo[key] = r
        return r
