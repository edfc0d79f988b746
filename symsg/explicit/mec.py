"""Strongly connected components and maximal end components of a (sub)game graph, vectorised.

An end component is a set of states with, for each state, a non-empty set of
choices whose successors all stay inside, strongly connected under those
choices. The maximal ones are found by the classic refinement (de Alfaro,
"Formal verification of probabilistic systems", 1997; Baier & Katoen,
Principles of Model Checking, Alg. 47): compute SCCs, drop choices that leave
their SCC, drop states left without choices, repeat until stable.

Interval iteration for games (:mod:`symsg.explicit.iteration`) calls this to
deflate upper bounds. numpy has no graph algorithms (and scipy is not a
dependency), and a Tarjan over Python lists pays the interpreter for every
edge, so SCCs are computed with whole-array passes only, by alternating two
steps until no node is left:

* *peeling*: a node without an incoming or without an outgoing edge among the
  remaining nodes is an SCC by itself; removing it may expose more such nodes,
  so degrees are kept as counters and decremented for the removed nodes'
  neighbours only (a worklist in vectorised form, like an attractor);
* *colouring* (Orzan, "On distributed verification and verified
  distribution", PhD thesis, 2004; Fleischer, Hendrickson & Pinar, "On
  identifying strongly connected components in parallel", 2000): every node
  takes the largest node id that can reach it (forward propagation from the
  nodes whose colour changed); a node whose colour is its own id is a root,
  and its SCC is the set of nodes of its colour that reach it (backward search
  from all roots at once, inside each colour). Those SCCs are removed.

Every pass touches only the edges of the nodes that changed, so a round costs
about the size of the remaining graph times a small factor.
"""

from __future__ import annotations

import numpy as np

from symsg.explicit.csr import concat_ranges, first_of_runs, unique_sorted


def _decrement(counter: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``counter[i] -= (occurrences of i in idx)``; returns the distinct indices touched."""
    if not len(idx):
        return idx
    s = np.sort(idx)
    first = np.flatnonzero(first_of_runs(s))
    vals = s[first]
    counter[vals] -= np.diff(np.r_[first, len(s)])
    return vals


def _csr(keys: np.ndarray, other: np.ndarray, num_nodes: int):
    order = np.argsort(keys, kind="stable")
    start = np.zeros(num_nodes + 1, dtype=np.int64)
    np.cumsum(np.bincount(keys, minlength=num_nodes), out=start[1:])
    return start, other[order]


class _Remaining:
    """The nodes not yet assigned to an SCC, with in/out degree counters among them."""

    def __init__(self, num_nodes: int, src: np.ndarray, dst: np.ndarray, alive: np.ndarray):
        self.alive = alive
        self.f_start, self.f_dst = _csr(src, dst, num_nodes)       # out-edges by source
        self.r_start, self.r_src = _csr(dst, src, num_nodes)       # in-edges by target
        self.f_len = np.diff(self.f_start)
        self.r_len = np.diff(self.r_start)
        self.outdeg = self.f_len.copy()
        self.indeg = self.r_len.copy()

    def successors(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(source, target) of the out-edges of ``nodes``."""
        pos = concat_ranges(self.f_start[nodes], self.f_len[nodes])
        return np.repeat(nodes, self.f_len[nodes]), self.f_dst[pos]

    def predecessors(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(target, source) of the in-edges of ``nodes``."""
        pos = concat_ranges(self.r_start[nodes], self.r_len[nodes])
        return np.repeat(nodes, self.r_len[nodes]), self.r_src[pos]

    def remove(self, nodes: np.ndarray) -> np.ndarray:
        """Remove ``nodes``; return the remaining nodes that lost their last in- or out-edge."""
        self.alive[nodes] = False
        _, d = self.successors(nodes)
        _, s = self.predecessors(nodes)
        touched = np.concatenate([_decrement(self.indeg, d), _decrement(self.outdeg, s)])
        touched = touched[self.alive[touched]]
        touched = touched[(self.indeg[touched] == 0) | (self.outdeg[touched] == 0)]
        touched = np.sort(touched)
        return touched[first_of_runs(touched)]


def _colour(rem: _Remaining, live: np.ndarray, num_nodes: int) -> np.ndarray:
    """For every live node, the largest live node id that reaches it."""
    colour = np.arange(num_nodes, dtype=np.int64)
    changed = live
    while len(changed):
        s, d = rem.successors(changed)
        keep = rem.alive[d]
        s, d = s[keep], d[keep]
        c = colour[s]
        keep = c > colour[d]
        d, c = d[keep], c[keep]
        if not len(d):
            break
        order = np.argsort(d)
        d, c = d[order], c[order]
        first = np.flatnonzero(first_of_runs(d))
        d = d[first]
        colour[d] = np.maximum.reduceat(c, first)
        changed = d
    return colour


def _root_closure(rem: _Remaining, colour: np.ndarray, roots: np.ndarray,
                  num_nodes: int) -> np.ndarray:
    """Mask of the nodes that reach the root of their colour through nodes of that colour."""
    member = np.zeros(num_nodes, dtype=bool)
    member[roots] = True
    frontier = roots
    while len(frontier):
        t, s = rem.predecessors(frontier)
        keep = rem.alive[s] & ~member[s]
        t, s = t[keep], s[keep]
        s = s[colour[s] == colour[t]]
        s = np.sort(s)
        s = s[first_of_runs(s)]
        member[s] = True
        frontier = s
    return member


def scc(num_nodes: int, src: np.ndarray, dst: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """SCC label of each node in ``nodes`` (-1 for the others), edges ``src -> dst``
    (edges with an end outside ``nodes`` are ignored). Labels are 0, 1, ... ."""
    comp = np.full(num_nodes, -1, dtype=np.int64)
    if not len(nodes):
        return comp
    alive = np.zeros(num_nodes, dtype=bool)
    alive[nodes] = True
    src = np.asarray(src, dtype=np.int64)
    dst = np.asarray(dst, dtype=np.int64)
    e = alive[src] & alive[dst]
    rem = _Remaining(num_nodes, src[e], dst[e], alive)
    label = 0
    frontier = np.flatnonzero(alive & ((rem.indeg == 0) | (rem.outdeg == 0)))
    while True:
        while len(frontier):                      # peel trivial SCCs
            comp[frontier] = label + np.arange(len(frontier))
            label += len(frontier)
            frontier = rem.remove(frontier)
        live = np.flatnonzero(alive)
        if not len(live):
            return comp
        colour = _colour(rem, live, num_nodes)
        roots = live[colour[live] == live]
        member = _root_closure(rem, colour, roots, num_nodes)
        found = np.flatnonzero(member)
        comp[found] = label + np.searchsorted(roots, colour[found])
        label += len(roots)
        frontier = rem.remove(found)


def end_components(num_states: int, row_start: np.ndarray, choice_start: np.ndarray,
                   succ: np.ndarray, choice_ok: np.ndarray) -> np.ndarray:
    """MEC label per state (-1 outside any MEC) of the graph ``row_start`` (state -> choices),
    ``choice_start`` (choice -> transitions), ``succ`` (successor state, or -1 for a state
    outside the graph), using only the choices in ``choice_ok``. Labels are 0, 1, ... ."""
    n = num_states
    labels = np.full(n, -1, dtype=np.int64)
    if n == 0 or len(choice_start) < 2:
        return labels
    choice_state = np.repeat(np.arange(n, dtype=np.int64), np.diff(row_start))
    lengths = np.diff(choice_start)
    # successor n stands for "outside": it is never alive
    succ_ix = np.where(np.asarray(succ) < 0, n, succ).astype(np.int64)
    alive_state = np.ones(n + 1, dtype=bool)
    alive_state[n] = False
    alive_choice = choice_ok.copy()
    while True:
        alive_choice &= np.logical_and.reduceat(alive_state[succ_ix], choice_start[:-1])
        has = np.zeros(n + 1, dtype=bool)
        has[choice_state[alive_choice]] = True
        alive_state &= has
        alive_choice &= alive_state[choice_state]
        ch = np.flatnonzero(alive_choice)
        if not len(ch):
            return labels
        lens = lengths[ch]
        tr = concat_ranges(choice_start[ch], lens)
        src = np.repeat(choice_state[ch], lens)
        dst = succ_ix[tr]
        comp = scc(n, src, dst, np.flatnonzero(alive_state[:n]))
        stays = np.logical_and.reduceat(comp[dst] == comp[src], np.r_[0, np.cumsum(lens)[:-1]])
        if stays.all():
            members = unique_sorted(choice_state[ch])
            used = comp[members]
            labels[members] = np.searchsorted(unique_sorted(used), used)
            return labels
        alive_choice[ch[~stays]] = False


def maximal_end_components(graph, states: np.ndarray, choice_ok: np.ndarray) -> np.ndarray:
    """MEC label per product state (-1 outside any MEC), using only states in the mask
    ``states`` and choices in ``choice_ok`` (a choice is usable only if all its successors
    are usable states)."""
    ok = choice_ok & np.repeat(states, np.diff(graph.row_start))
    succ = np.where(states[graph.succ], graph.succ, -1)
    return end_components(graph.num_states, graph.row_start, graph.choice_start, succ, ok)
