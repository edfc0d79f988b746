"""Export an ADD to flat numpy node arrays, and evaluate or enumerate it vectorised.

The hybrid engine (:mod:`symsg.hybrid`) keeps the model symbolic and
the numerical vectors explicit, as PRISM's hybrid engine does (Parker, "Implementation
of symbolic model checking for probabilistic systems", PhD thesis, 2002, ch. 6).
It needs two things from a decision diagram, each for a whole batch of states
at once rather than one ``Add.eval`` call per state:

* :func:`minterms`: every satisfying assignment of a set (a 0/1 ADD) over a
  given list of variables, as int64 codes (the sum of a weight per variable
  set to 1), so that the caller chooses its own state encoding (e.g. mixed
  radix). The expansion runs level by level over the variables in order; at
  every level each partial assignment sits at a non-zero node, and every
  non-zero node of a reduced diagram has a satisfying completion, so the
  number of live partial assignments never exceeds the final count.
* :func:`evaluate`: the value of the diagram for a batch of assignments,
  walking all of them down the node arrays together (one numpy pass per
  level, at most ``num_vars`` passes).

:func:`export` walks the DAG once (each node visited once through CUDD's
``Cudd_T``/``Cudd_E``) into arrays ``var``/``low``/``high``/``value`` indexed
by node number; constants have ``var == -1``.
"""

from __future__ import annotations

import bisect
import logging
import time
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from symsg.dd._cudd import lib
from symsg.dd.add import Add

log = logging.getLogger(__name__)

_index = lib.Cudd_NodeReadIndex
_is_const = lib.Cudd_IsConstant
_then = lib.Cudd_T
_else = lib.Cudd_E
_value = lib.Cudd_V


@dataclass(frozen=True)
class NodeArrays:
    """A diagram as arrays: node ``k`` tests variable ``var[k]`` (-1 for a constant of
    value ``value[k]``) and continues at ``high[k]`` if it is 1, at ``low[k]`` otherwise.
    ``level[k]`` is the position of ``var[k]`` in the order (``num_levels`` for constants).
    """

    var: np.ndarray
    low: np.ndarray
    high: np.ndarray
    value: np.ndarray
    level: np.ndarray
    root: int
    num_levels: int

    @property
    def num_nodes(self) -> int:
        return len(self.var)


def export(f: Add) -> NodeArrays:
    """The node arrays of ``f`` (each DAG node once; node 0 is the root)."""
    t0 = time.perf_counter()
    m = f.manager
    ids: dict[int, int] = {f._n: 0}
    order = [f._n]
    var: list[int] = []
    low: list[int] = []
    high: list[int] = []
    value: list[float] = []
    k = 0
    while k < len(order):
        n = order[k]
        k += 1
        if _is_const(n):
            var.append(-1)
            value.append(_value(n))
            low.append(-1)
            high.append(-1)
            continue
        var.append(_index(n))
        value.append(np.nan)
        kids = []
        for c in (_else(n), _then(n)):
            j = ids.get(c)
            if j is None:
                j = ids[c] = len(order)
                order.append(c)
            kids.append(j)
        low.append(kids[0])
        high.append(kids[1])
    var_a = np.asarray(var, dtype=np.int32)
    nlev = m.num_vars
    perm = np.asarray([m.level(i) for i in range(nlev)] + [nlev], dtype=np.int32)
    out = NodeArrays(var_a, np.asarray(low, dtype=np.int32), np.asarray(high, dtype=np.int32),
                     np.asarray(value, dtype=np.float64), perm[var_a], 0, nlev)
    log.debug("exported %d nodes to arrays in %.3f s", out.num_nodes, time.perf_counter() - t0)
    return out


def evaluate(nodes: NodeArrays, count: int,
             bit_of: Callable[[np.ndarray, np.ndarray], np.ndarray]) -> np.ndarray:
    """Values of the diagram at ``count`` assignments at once.

    ``bit_of(variables, rows)`` returns, for each pair, the value (0/1) of DD
    variable ``variables[j]`` in assignment ``rows[j]`` (both int arrays).
    """
    cur = np.zeros(count, dtype=np.int32)
    cur[:] = nodes.root
    active = np.flatnonzero(nodes.var[cur] >= 0)
    while len(active):
        at = cur[active]
        bits = bit_of(nodes.var[at], active).astype(bool)
        nxt = np.where(bits, nodes.high[at], nodes.low[at])
        cur[active] = nxt
        active = active[nodes.var[nxt] >= 0]
    return nodes.value[cur]


def minterms(nodes: NodeArrays, variables: Sequence[int], weights: Sequence[int],
             *, limit: int | None = None) -> np.ndarray:
    """The codes ``sum(weights[j] for the variables[j] set to 1)`` of every assignment of
    ``variables`` where the diagram is non-zero (unsorted).

    ``variables`` must contain every variable the diagram tests (ValueError
    otherwise); variables outside the diagram's support are enumerated both
    ways. ``limit`` bounds the number of live partial assignments (MemoryError
    beyond it).
    """
    m_levels = nodes.level
    tested = np.unique(nodes.var[nodes.var >= 0])
    missing = set(tested.tolist()) - set(int(v) for v in variables)
    if missing:
        raise ValueError(f"minterms: the diagram also tests variables {sorted(missing)}")
    _, first = np.unique(nodes.var, return_index=True)
    var_level = {int(nodes.var[i]): int(m_levels[i]) for i in first if nodes.var[i] >= 0}
    by_level = sorted(zip((var_level.get(int(v), None) for v in variables), variables, weights),
                      key=lambda t: (t[0] is None, t[0] if t[0] is not None else 0))
    # variables not tested anywhere keep their given relative order (they are free)
    node = np.array([nodes.root], dtype=np.int32)
    code = np.zeros(1, dtype=np.int64)
    if nodes.var[nodes.root] < 0 and nodes.value[nodes.root] == 0.0:
        return np.empty(0, dtype=np.int64)
    for _, v, w in by_level:
        v, w = int(v), int(w)
        tests = nodes.var[node] == v
        t_idx = np.flatnonzero(tests)
        f_idx = np.flatnonzero(~tests)
        lo = nodes.low[node[t_idx]]
        hi = nodes.high[node[t_idx]]
        node = np.concatenate([lo, hi, node[f_idx], node[f_idx]])
        code = np.concatenate([code[t_idx], code[t_idx] + w, code[f_idx], code[f_idx] + w])
        keep = (nodes.var[node] >= 0) | (nodes.value[node] != 0.0)
        if not keep.all():
            node, code = node[keep], code[keep]
        if limit is not None and len(node) > limit:
            raise MemoryError(f"minterms: more than {limit} assignments")
    if (nodes.var[node] >= 0).any():  # pragma: no cover - guarded by the support check
        raise ValueError("minterms: variables left unassigned")
    return code


def exact_sum(f: Add, variables: Sequence[int]) -> int:
    """The sum of an integer-valued diagram over every assignment of ``variables``, exact.

    ``Add.sum_abstract`` and ``Add.count_minterms`` add in doubles, exact only
    up to 2**53, and pick-and-place with 10 objects and 20 locations has 5.6e16
    choices. Here each node's sum over the variables below it is a Python
    integer (leaf values rounded to integers); each variable of ``variables``
    skipped between a node and its child doubles the child's sum. ``variables``
    must contain every variable the diagram tests.
    """
    nodes = export(f)
    m = f.manager
    wanted = {int(v) for v in variables}
    missing = set(np.unique(nodes.var[nodes.var >= 0]).tolist()) - wanted
    if missing:
        raise ValueError(f"exact_sum: the diagram also tests variables {sorted(missing)}")
    levels = sorted(m.level(v) for v in wanted)

    def above(level: int) -> int:          # variables of ``variables`` strictly above ``level``
        return bisect.bisect_left(levels, level)

    lev = [int(x) for x in nodes.level]    # constants: num_levels, below every variable
    pos = [above(x) for x in lev]          # the node's own variable is levels[pos]
    total = [0] * nodes.num_nodes
    for k in sorted(range(nodes.num_nodes), key=lambda k: -lev[k]):
        if nodes.var[k] < 0:
            total[k] = int(round(float(nodes.value[k])))
            continue
        acc = 0
        for c in (int(nodes.low[k]), int(nodes.high[k])):
            acc += total[c] << (pos[c] - pos[k] - 1)
        total[k] = acc
    return total[nodes.root] << pos[nodes.root]
