"""Explicit state space: the reachable game and its product with the task's DFA, as numpy CSR.

States of the IR are encoded in mixed radix (one digit per variable) as int64
codes; when the product of the variable domains does not fit in 64 bits, states are
interned instead (numbered as found, :class:`_Interner`), whatever their number of
variables. Breadth-first search proceeds by frontiers: for every ground action
its guard is evaluated on the whole frontier at once (IR expressions are
compiled once into numpy evaluators), its outcomes are applied as vectorised
code deltas (IR rule: the first assignment whose pre-state condition holds
wins), successors of one choice are merged, and new states are found with a
dense bitmap or sorted arrays. No Python object is created per state or per
transition.

Result: :class:`GameGraph` (state -> choices -> transitions, owners, the
action of each choice, deadlock self-loops) and :class:`ProductGraph` (the
same over reachable pairs (state, q), the automaton reading every visited
state's label, s0 included), which is what the solvers work on.
"""

from __future__ import annotations

import functools
import logging
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from symsg.progress import report

from symsg.errors import MemoryLimit, ModelError, TimeLimit
from symsg.model.ir import DEADLOCK, And, Eq, Expr, Game, Not, Or
from symsg.explicit.csr import concat_ranges, index_dtype, merge_sorted, unique_sorted

log = logging.getLogger(__name__)

DEADLOCK_ACTION = -1            # choice_action of a deadlock self-loop
_DENSE_LIMIT = 1 << 26          # radix products up to this use a dense visited bitmap
Evaluator = Callable[[np.ndarray], np.ndarray]


# ---------------------------------------------------------------- expressions

def compile_expr(expr: Expr) -> Evaluator:
    """Compile an IR expression into ``f(cols) -> bool array`` where ``cols[v]`` holds the
    values of variable ``v`` for a batch of states (shape ``(num_vars, n)``)."""
    if isinstance(expr, Eq):
        var, value = expr.var, expr.value
        return lambda cols: cols[var] == value
    if isinstance(expr, Not):
        inner = compile_expr(expr.arg)
        return lambda cols: ~inner(cols)
    if isinstance(expr, (And, Or)):
        parts = [compile_expr(a) for a in expr.args]
        is_and = isinstance(expr, And)
        if not parts:
            return (lambda cols: np.ones(cols.shape[1], dtype=bool)) if is_and else \
                (lambda cols: np.zeros(cols.shape[1], dtype=bool))
        if len(parts) == 1:
            return parts[0]
        op = np.logical_and if is_and else np.logical_or

        def evaluate(cols: np.ndarray) -> np.ndarray:
            acc = parts[0](cols)
            for p in parts[1:]:
                acc = op(acc, p(cols))
            return acc
        return evaluate
    raise TypeError(f"not an IR expression: {expr!r}")


def _is_true(expr: Expr) -> bool:
    return isinstance(expr, And) and not expr.args


def _outcome_plans(assigns) -> list[tuple[int, int | None, list[tuple[int, Evaluator]]]]:
    """Per assigned variable: (var, unconditional value or None, [(value, condition)])."""
    per_var: dict[int, list[tuple[int, Expr]]] = {}
    for asg in assigns:
        lst = per_var.setdefault(asg.var, [])
        if lst and _is_true(lst[-1][1]):
            continue                      # an unconditional assignment already decides this var
        lst.append((asg.value, asg.cond))
    plans = []
    for var, lst in per_var.items():
        default_const = lst[-1][0] if _is_true(lst[-1][1]) else None
        conds = lst[:-1] if default_const is not None else lst
        plans.append((var, default_const, [(value, compile_expr(cond)) for value, cond in conds]))
    return plans


def _new_values(plan, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(old, new) int64 values of the plan's variable over the states ``cols``."""
    var, default_const, conds = plan
    old = cols[var].astype(np.int64)
    new = np.full_like(old, default_const) if default_const is not None else old.copy()
    for value, cond in reversed(conds):
        new = np.where(cond(cols), value, new)
    return old, new


def compile_outcome(assigns, strides: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """``f(cols) -> int64 code delta`` of one outcome (first matching assignment per variable)."""
    plans = [(plan, int(strides[plan[0]])) for plan in _outcome_plans(assigns)]

    def delta(cols: np.ndarray) -> np.ndarray:
        out = np.zeros(cols.shape[1], dtype=np.int64)
        for plan, stride in plans:
            old, new = _new_values(plan, cols)
            out += (new - old) * stride
        return out
    return delta


def compile_update(assigns) -> Callable[[np.ndarray], np.ndarray]:
    """``f(cols) -> cols'``: the successor values of one outcome (a new array)."""
    plans = _outcome_plans(assigns)

    def update(cols: np.ndarray) -> np.ndarray:
        out = cols.copy()
        for plan in plans:
            out[plan[0]] = _new_values(plan, cols)[1]
        return out
    return update


# ---------------------------------------------------------------- the game graph

@dataclass
class GameGraph:
    """The reachable game in CSR form; state 0 is the initial state (BFS order)."""

    game: Game
    radix: np.ndarray          # int64 [num_vars]
    strides: np.ndarray        # int64 [num_vars]
    codes: np.ndarray          # int64 [N] mixed-radix code of each state
    owner: np.ndarray          # int8 [N]
    row_start: np.ndarray      # int64 [N+1] -> choices
    choice_action: np.ndarray  # int32 [C] index into game.actions, DEADLOCK_ACTION for self-loops
    choice_start: np.ndarray   # int64 [C+1] -> transitions
    succ: np.ndarray           # int32/int64 [T] successor state index
    prob: np.ndarray           # float64 [T]
    num_deadlocks: int
    time_s: dict = field(default_factory=dict)
    #: with interned states (see :class:`_Interner`): the values ``(num_vars, N)`` of every
    #: state, whose code is then its index; None for mixed-radix codes
    table: np.ndarray | None = None
    interner: "_Interner | None" = None

    @property
    def num_states(self) -> int:
        return len(self.codes)

    @property
    def num_choices(self) -> int:
        return len(self.choice_action)

    @property
    def num_transitions(self) -> int:
        return len(self.succ)

    def decode(self, codes: np.ndarray) -> np.ndarray:
        """Value matrix ``(num_vars, n)`` of the given codes."""
        if self.table is not None:
            return self.table[:, np.asarray(codes, dtype=np.int64)]
        return decode(np.asarray(codes, dtype=np.int64), self.radix, self.strides)

    def state(self, index: int) -> tuple[int, ...]:
        return tuple(int(v) for v in self.decode(self.codes[index:index + 1])[:, 0])

    def encode(self, cols: np.ndarray) -> np.ndarray:
        """Codes of the states ``cols[:, j]`` (value indices); -1 for a state never interned."""
        cols = np.asarray(cols, dtype=np.int64)
        if self.interner is not None:
            return np.array([self.interner.find(cols[:, j]) for j in range(cols.shape[1])],
                            dtype=np.int64)
        return self.strides @ cols

    def indices_of(self, cols: np.ndarray) -> np.ndarray:
        """Index of each state ``cols[:, j]`` (value indices), -1 where it is not reachable."""
        codes = self.encode(cols)
        sorted_codes, order = self._sorted()
        if not len(sorted_codes):
            return np.full(len(codes), -1, dtype=np.int64)
        pos = np.minimum(np.searchsorted(sorted_codes, codes), len(sorted_codes) - 1)
        found = (sorted_codes[pos] == codes) & (codes >= 0)
        return np.where(found, order[pos], -1)

    def index_of(self, state) -> int | None:
        """Index of a state given as value indices, or None if it is not reachable."""
        i = int(self.indices_of(np.asarray(state, dtype=np.int64).reshape(-1, 1))[0])
        return None if i < 0 else i

    def _sorted(self):
        cached = getattr(self, "_sorted_cache", None)
        if cached is None:
            order = np.argsort(self.codes, kind="stable")
            cached = (self.codes[order], order)
            self._sorted_cache = cached
        return cached

    def action_name(self, choice: int) -> str:
        a = int(self.choice_action[choice])
        return DEADLOCK if a == DEADLOCK_ACTION else self.game.actions[a].name

    def choice_costs(self) -> np.ndarray:
        costs = np.array([a.cost for a in self.game.actions] + [0.0], dtype=np.float64)
        return costs[self.choice_action]          # index -1 picks the trailing 0.0

    def nbytes(self) -> int:
        table = () if self.table is None else (self.table,)
        return sum(a.nbytes for a in (self.codes, self.owner, self.row_start, self.choice_action,
                                      self.choice_start, self.succ, self.prob) + table)


def decode(codes: np.ndarray, radix: np.ndarray, strides: np.ndarray) -> np.ndarray:
    dtype = np.int16 if radix.max(initial=1) < 2**15 else np.int32
    cols = np.empty((len(radix), len(codes)), dtype=dtype)
    for v in range(len(radix)):
        cols[v] = (codes // strides[v]) % radix[v]
    return cols


def _strides(game: Game) -> tuple[np.ndarray, np.ndarray | None, int]:
    """Radix and strides of the mixed-radix codes, and the size of the code space.

    Strides are None when the product of the variable domains reaches 2^63: the states are
    then interned (:class:`_Interner`) instead.
    """
    radix = np.array([v.size for v in game.variables], dtype=np.int64)
    if (radix < 1).any():
        raise ModelError("a state variable has an empty domain")
    strides = np.ones(len(radix), dtype=np.int64)
    total = 1
    for i in range(len(radix) - 1, -1, -1):
        strides[i] = total
        total *= int(radix[i])
        if total >= 2**63:
            return radix, None, total
    return radix, strides, total


class _Interner:
    """States numbered in order of discovery, for games whose mixed-radix codes would not
    fit in 64 bits (many variables, few reachable states: IPC airport has 65 boolean
    variables and 15 states). A dictionary maps each state's bytes to its number; only the
    distinct rows of a batch are looked up, so there is one Python object per state.
    """

    def __init__(self, num_vars: int, dtype):
        self.ids: dict[bytes, int] = {}
        self.dtype = dtype
        self.blocks: list[np.ndarray] = []
        self.num_vars = num_vars

    @property
    def count(self) -> int:
        return len(self.ids)

    def add(self, cols: np.ndarray) -> np.ndarray:
        """The numbers of the states ``cols`` (num_vars, m), new ones numbered in row order."""
        rows = np.ascontiguousarray(cols.T, dtype=self.dtype)
        if not len(rows):
            return np.zeros(0, dtype=np.int64)
        uniq, first, inverse = np.unique(rows, axis=0, return_index=True, return_inverse=True)
        out = np.empty(len(uniq), dtype=np.int64)
        fresh = []
        for u in np.argsort(first, kind="stable"):   # first appearance order
            key = uniq[u].tobytes()
            i = self.ids.get(key)
            if i is None:
                i = self.ids[key] = len(self.ids)
                fresh.append(u)
            out[u] = i
        if fresh:
            self.blocks.append(uniq[np.array(fresh)].T.copy())
        return out[np.asarray(inverse).ravel()]

    def find(self, state) -> int:
        """The number of ``state`` (value indices), or -1 if it was never added."""
        key = np.asarray(state, dtype=self.dtype).tobytes()
        return self.ids.get(key, -1)

    def columns(self, ids: np.ndarray) -> np.ndarray:
        return self.table()[:, ids]

    def table(self) -> np.ndarray:
        if len(self.blocks) > 1:
            self.blocks = [np.concatenate(self.blocks, axis=1)]
        return self.blocks[0] if self.blocks else np.zeros((self.num_vars, 0), dtype=self.dtype)


def _coded_outcome(strides: np.ndarray, assigns) -> Callable[[np.ndarray], np.ndarray]:
    return compile_outcome(assigns, strides)


def _interned_outcomes(interner: _Interner, assigns) -> Callable[[np.ndarray], np.ndarray]:
    """An outcome as :func:`expand` wants it: successor number minus source number."""
    update = compile_update(assigns)

    def delta(cols: np.ndarray) -> np.ndarray:
        return interner.add(update(cols)) - interner.add(cols)
    return delta


class _Visited:
    """Set of int64 state codes: a dense bitmap for small code spaces, sorted arrays otherwise."""

    def __init__(self, space: int):
        self.dense = space <= _DENSE_LIMIT
        self.bits = np.zeros(space, dtype=bool) if self.dense else None
        self.sorted = np.empty(0, dtype=np.int64)

    def add_new(self, codes: np.ndarray) -> np.ndarray:
        """Insert ``codes``; return the sorted unique ones that were not yet present."""
        if self.dense:
            new = unique_sorted(codes[~self.bits[codes]])
            self.bits[new] = True
            return new
        u = unique_sorted(codes)
        pos = np.searchsorted(self.sorted, u)
        found = np.zeros(len(u), dtype=bool)
        inside = pos < len(self.sorted)
        found[inside] = self.sorted[pos[inside]] == u[inside]
        new = u[~found]
        self.sorted = merge_sorted(self.sorted, new)
        return new


def _merge_outcomes(succ: np.ndarray, probs: np.ndarray):
    """Successor codes ``(n, k)`` and outcome probabilities ``(k,)`` -> per row sorted, distinct
    successors with summed probabilities, as flat (row, succ, prob) arrays in row order."""
    n, k = succ.shape
    rows = np.repeat(np.arange(n, dtype=np.int64), k).reshape(n, k)
    if k == 1:
        return rows.ravel(), succ.ravel(), np.broadcast_to(probs, (n, 1)).ravel().copy()
    order = np.argsort(succ, axis=1, kind="stable")
    s = np.take_along_axis(succ, order, axis=1)
    p = probs[order].astype(np.float64)
    dup = s[:, 1:] == s[:, :-1]
    for j in range(k - 1, 0, -1):
        d = dup[:, j - 1]
        p[d, j - 1] += p[d, j]
    keep = np.ones((n, k), dtype=bool)
    keep[:, 1:] = ~dup
    return rows[keep], s[keep], p[keep]


def _check_limits(deadline: float | None, max_memory: int | None, nbytes: int, phase: str) -> None:
    report(phase, arrays_mib=round(nbytes / 2**20, 1))
    if deadline is not None and time.monotonic() > deadline:
        raise TimeLimit(f"time limit reached during {phase}")
    if max_memory is not None and nbytes > max_memory:
        raise MemoryLimit(f"memory limit ({max_memory} bytes) reached during {phase} "
                          f"(~{nbytes} bytes of arrays)")


@dataclass(frozen=True)
class Expansion:
    """The choices of a batch of states: per choice its source row, action and successor count.

    ``act`` is the action index, or DEADLOCK_ACTION for the self-loop of a state without an
    enabled action; ``succ``/``prob`` list each choice's distinct successors (codes), merged.
    """

    row: np.ndarray
    act: np.ndarray
    length: np.ndarray
    succ: np.ndarray
    prob: np.ndarray
    deadlocks: int


def expand(codes: np.ndarray, cols: np.ndarray, turn: int, actions, guards, outcomes) -> Expansion:
    """Every enabled choice of the states ``codes`` (decoded as ``cols``), vectorised per action.

    ``guards``/``outcomes`` are the compiled guards and outcome deltas of ``actions`` (see
    :func:`compile_expr`, :func:`compile_outcome`); each action is evaluated only on the
    states where its owner moves. Shared by the explicit engine's exploration and the hybrid
    engine's matrix of undecided states.
    """
    n = len(codes)
    num_actions = len(actions)
    keys, succs, probs = [], [], []
    by_player = [np.flatnonzero(cols[turn] == p) for p in (0, 1)]
    player_cols = [cols[:, ix] if len(ix) < n else cols for ix in by_player]
    for a_id in range(num_actions):
        pl = actions[a_id].player
        rows_p = by_player[pl]
        if not len(rows_p):
            continue
        hit = np.flatnonzero(guards[a_id](player_cols[pl]))
        if not len(hit):
            continue
        idx = rows_p[hit] if len(rows_p) < n else hit
        sub = player_cols[pl][:, hit]
        fns, ps = outcomes[a_id]
        succ = np.stack([codes[idx] + f(sub) for f in fns], axis=1)
        rows, s, p = _merge_outcomes(succ, ps)
        keys.append(idx[rows] * (num_actions + 1) + a_id)
        succs.append(s)
        probs.append(p)
    has_choice = np.zeros(n, dtype=bool)
    for k in keys:
        has_choice[k // (num_actions + 1)] = True
    dead = np.flatnonzero(~has_choice)
    if len(dead):
        keys.append(dead.astype(np.int64) * (num_actions + 1) + num_actions)
        succs.append(codes[dead])
        probs.append(np.ones(len(dead)))
    key = np.concatenate(keys) if keys else np.zeros(0, dtype=np.int64)
    order = np.argsort(key, kind="stable")
    key = key[order]
    succ_codes = np.concatenate(succs)[order] if succs else np.zeros(0, dtype=np.int64)
    prob = np.concatenate(probs)[order] if probs else np.zeros(0)
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]]) if len(key) else np.zeros(0, np.int64)
    ckey = key[starts]
    act = (ckey % (num_actions + 1)).astype(np.int32)
    act[act == num_actions] = DEADLOCK_ACTION
    return Expansion(ckey // (num_actions + 1), act, np.diff(np.r_[starts, len(key)]),
                     succ_codes, prob, len(dead))


def build_game_graph(game: Game, *, deadline: float | None = None,
                     max_memory: int | None = None) -> GameGraph:
    """Enumerate the reachable game by vectorised BFS (see the module docstring)."""
    t0 = time.perf_counter()
    try:
        game.validate()
    except ValueError as exc:
        raise ModelError(f"ill-formed game: {exc}") from None
    radix, strides, space = _strides(game)
    actions = game.actions
    guards = [compile_expr(a.guard) for a in actions]
    interner = None
    if strides is None:
        interner = _Interner(len(radix), np.int16 if radix.max() < 2**15 else np.int32)
        log.info("explicit engine: %d variables, code space 2^%.0f: states are interned",
                 len(radix), np.log2(float(space)))
        outcome = functools.partial(_interned_outcomes, interner)
    else:
        outcome = functools.partial(_coded_outcome, strides)
    outcomes = [([outcome(o.assigns) for o in a.outcomes],
                 np.array([o.prob for o in a.outcomes], dtype=np.float64)) for a in actions]
    turn = game.turn_var

    if interner is None:
        visited = _Visited(space)
        frontier = visited.add_new(np.array([int(np.dot(game.initial, strides))], dtype=np.int64))
    else:
        frontier = interner.add(np.array(game.initial, dtype=np.int64)[:, None])
    layers_codes: list[np.ndarray] = []
    ch_src: list[np.ndarray] = []
    ch_act: list[np.ndarray] = []
    ch_len: list[np.ndarray] = []
    tr_succ: list[np.ndarray] = []
    tr_prob: list[np.ndarray] = []
    owners: list[np.ndarray] = []
    offset = 0
    deadlocks = 0
    nbytes = 0
    while len(frontier):
        cols = decode(frontier, radix, strides) if interner is None else interner.columns(frontier)
        n = len(frontier)
        known = interner.count if interner is not None else 0
        exp = expand(frontier, cols, turn, actions, guards, outcomes)
        deadlocks += exp.deadlocks
        succ_codes, prob = exp.succ, exp.prob
        act = exp.act
        ch_src.append(exp.row + offset)
        ch_act.append(act)
        ch_len.append(exp.length)
        tr_succ.append(succ_codes)
        tr_prob.append(prob)
        owners.append(cols[turn].astype(np.int8))
        layers_codes.append(frontier)
        offset += n
        nbytes += succ_codes.nbytes + prob.nbytes + 24 * len(exp.row) + 9 * n
        if interner is None:
            _check_limits(deadline, max_memory, nbytes, "state-space exploration")
            frontier = visited.add_new(succ_codes)
        else:                   # numbered as found, so the new ones are those after `known`
            _check_limits(deadline, max_memory, nbytes + 100 * interner.count,
                          "state-space exploration")
            frontier = np.arange(known, interner.count, dtype=np.int64)
    if interner is None:
        del visited
    else:
        space = interner.count

    codes = np.concatenate(layers_codes)
    n_states = len(codes)
    choice_src = np.concatenate(ch_src)
    choice_len = np.concatenate(ch_len)
    succ_codes = np.concatenate(tr_succ)
    del tr_succ
    prob = np.concatenate(tr_prob)
    # codes -> BFS indices
    idt = index_dtype(n_states)
    if space <= max(1 << 22, 4 * n_states):
        index = np.full(space, -1, dtype=idt)
        index[codes] = np.arange(n_states, dtype=idt)
        succ = index[succ_codes]
        del index
    else:
        order = np.argsort(codes, kind="stable")
        succ = order[np.searchsorted(codes[order], succ_codes)].astype(idt)
    del succ_codes
    row_start = np.zeros(n_states + 1, dtype=np.int64)
    np.cumsum(np.bincount(choice_src, minlength=n_states), out=row_start[1:])
    choice_start = np.zeros(len(choice_len) + 1, dtype=np.int64)
    np.cumsum(choice_len, out=choice_start[1:])
    graph = GameGraph(game=game, radix=radix, strides=strides, codes=codes,
                      owner=np.concatenate(owners), row_start=row_start,
                      choice_action=np.concatenate(ch_act), choice_start=choice_start,
                      succ=succ, prob=prob, num_deadlocks=deadlocks,
                      table=None if interner is None else interner.table(), interner=interner)
    graph.time_s["build"] = time.perf_counter() - t0
    log.info("explicit game: %d states, %d choices, %d transitions, %d deadlocks, %d BFS layers "
             "(%.2f s, %.1f MB)", graph.num_states, graph.num_choices, graph.num_transitions,
             deadlocks, len(layers_codes), graph.time_s["build"], graph.nbytes() / 2**20)
    return graph


# ---------------------------------------------------------------- the product

@dataclass
class ProductGraph:
    """Reachable product of the game with the automaton, in CSR form.

    Product states are sorted by ``(game state, q)``; ``initial`` is the index of
    ``(s0, delta(q0, s0))``. ``target`` marks accepting automaton states.
    """

    game_graph: GameGraph
    num_q: int
    state: np.ndarray          # [P] game state index
    q: np.ndarray              # int32 [P] automaton state
    owner: np.ndarray          # int8 [P]
    target: np.ndarray         # bool [P]
    initial: int
    row_start: np.ndarray      # int64 [P+1]
    choice_game: np.ndarray    # [PC] game choice index (gives action and cost)
    choice_start: np.ndarray   # int64 [PC+1]
    succ: np.ndarray           # [PT] product state index
    prob: np.ndarray           # float64 [PT]
    time_s: dict = field(default_factory=dict)

    @property
    def num_states(self) -> int:
        return len(self.state)

    @property
    def num_choices(self) -> int:
        return len(self.choice_game)

    @property
    def num_transitions(self) -> int:
        return len(self.succ)

    def choice_costs(self) -> np.ndarray:
        return self.game_graph.choice_costs()[self.choice_game]

    def action_name(self, choice: int) -> str:
        return self.game_graph.action_name(int(self.choice_game[choice]))

    def indices_of(self, cols: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Index of each product state (``cols[:, j]``, ``q[j]``), -1 where not reachable."""
        s = self.game_graph.indices_of(cols)
        code = s * self.num_q + np.asarray(q, dtype=np.int64)
        codes = getattr(self, "_codes_cache", None)
        if codes is None:                   # sorted, since states are ordered by (s, q)
            codes = self._codes_cache = self.state.astype(np.int64) * self.num_q + self.q
        if not len(codes):
            return np.full(len(code), -1, dtype=np.int64)
        pos = np.minimum(np.searchsorted(codes, code), len(codes) - 1)
        return np.where((s >= 0) & (codes[pos] == code), pos, -1)

    def index_of(self, state, q: int) -> int | None:
        i = int(self.indices_of(np.asarray(state, dtype=np.int64).reshape(-1, 1), [q])[0])
        return None if i < 0 else i

    def restrict(self, keep_choice: np.ndarray) -> "ProductGraph":
        """The same product with only the choices in ``keep_choice`` (every state keeps >= 1)."""
        counts = np.add.reduceat(keep_choice.astype(np.int64), self.row_start[:-1]) \
            if self.num_choices else np.zeros(self.num_states, np.int64)
        if (counts == 0).any():
            raise ValueError("restriction leaves a state without choices")
        kept = np.flatnonzero(keep_choice)
        lengths = np.diff(self.choice_start)[kept]
        tr = concat_ranges(self.choice_start[kept], lengths)
        row_start = np.zeros(self.num_states + 1, dtype=np.int64)
        np.cumsum(counts, out=row_start[1:])
        choice_start = np.zeros(len(kept) + 1, dtype=np.int64)
        np.cumsum(lengths, out=choice_start[1:])
        return ProductGraph(self.game_graph, self.num_q, self.state, self.q, self.owner,
                            self.target, self.initial, row_start, self.choice_game[kept],
                            choice_start, self.succ[tr], self.prob[tr])


def automaton_table(graph: GameGraph, states: np.ndarray | None = None,
                    aut=None) -> np.ndarray:
    """``delta[q, s]``: the automaton's successor of q on reading game state s (all states).

    ``aut`` defaults to the game's automaton; it must be a plain one (see
    :class:`AutomatonStep` for composed automata).
    """
    aut = graph.game.automaton if aut is None else aut
    n = graph.num_states
    cols = graph.decode(graph.codes)
    dt = np.int16 if aut.num_states < 2**15 else np.int32
    delta = np.full((aut.num_states, n), -1, dtype=dt)
    for src, dst, guard in aut.transitions:
        if not 0 <= src < aut.num_states or not 0 <= dst < aut.num_states:
            raise ModelError(f"automaton transition {src} -> {dst} out of range")
        mask = compile_expr(guard)(cols) & (delta[src] < 0)
        delta[src, mask] = dst
    if (delta < 0).any():
        q, s = map(int, np.argwhere(delta < 0)[0])
        raise ModelError(f"the task automaton has no transition from state {q} on game state "
                         f"{graph.game.describe_state(graph.state(s))} (incomplete automaton)")
    return delta


class AutomatonStep:
    """The automaton's successor of q on game state s, vectorised: ``step(q, s)``.

    A plain automaton is one table ``delta[q, s]``; a composed one
    (:meth:`symsg.model.ir.Automaton.compose`) a table per part, the code of
    the successor joined from the parts' (so the product is never built).
    """

    def __init__(self, graph: GameGraph):
        aut = graph.game.automaton
        self.num_q = aut.num_states
        if aut.parts:
            self.tables = [automaton_table(graph, aut=p) for p in aut.parts]
            self.shifts = aut.part_bits()
        else:
            self.tables = [automaton_table(graph)]
            self.shifts = [(0, max(0, (aut.num_states - 1).bit_length()))]

    def __call__(self, q: np.ndarray, s: np.ndarray) -> np.ndarray:
        if len(self.tables) == 1 and self.shifts[0][0] == 0:
            return self.tables[0][q, s].astype(np.int64)
        out = np.zeros(len(q), dtype=np.int64)
        for table, (shift, width) in zip(self.tables, self.shifts):
            qi = (q >> shift) & ((1 << width) - 1)
            # codes a part does not use are unreachable; clip them for the look-up
            out |= table[np.minimum(qi, len(table) - 1), s].astype(np.int64) << shift
        return out


def build_product(graph: GameGraph, *, deadline: float | None = None,
                  max_memory: int | None = None) -> ProductGraph:
    """Reachable pairs (s, q) from ``(s0, delta(q0, s0))``, and the product CSR arrays."""
    t0 = time.perf_counter()
    aut = graph.game.automaton
    nq = aut.num_states
    delta = AutomatonStep(graph)
    n = graph.num_states
    space = n * nq
    seen = np.zeros(space, dtype=bool)
    init_q = int(delta(np.array([aut.initial], dtype=np.int64), np.array([0]))[0])
    frontier = np.array([init_q], dtype=np.int64)       # code = s * nq + q, s0 = 0
    seen[frontier] = True
    state_trans_start = graph.choice_start[graph.row_start]   # transitions of s are contiguous
    while len(frontier):
        s = frontier // nq
        q = frontier % nq
        lengths = state_trans_start[s + 1] - state_trans_start[s]
        tr = concat_ranges(state_trans_start[s], lengths)
        s2 = graph.succ[tr].astype(np.int64)
        q2 = delta(np.repeat(q, lengths), s2)
        codes = s2 * nq + q2
        frontier = unique_sorted(codes[~seen[codes]])
        seen[frontier] = True
        _check_limits(deadline, max_memory, graph.nbytes() + space, "product exploration")
    pcodes = np.flatnonzero(seen)
    del seen
    pstate = (pcodes // nq).astype(index_dtype(n))
    pq = (pcodes % nq).astype(np.int32)
    P = len(pcodes)
    accepting = np.zeros(nq, dtype=bool)
    accepting[list(aut.accepting)] = True
    initial = int(np.searchsorted(pcodes, init_q))
    if P == n:
        # every game state occurs with exactly one automaton state: the product is the game
        # itself (same indices, since pairs are sorted by game state), so share its arrays
        product = ProductGraph(graph, nq, pstate, pq, graph.owner, accepting[pq], initial,
                               graph.row_start, np.arange(graph.num_choices,
                                                          dtype=index_dtype(graph.num_choices)),
                               graph.choice_start, graph.succ, graph.prob)
        product.time_s["reach"] = time.perf_counter() - t0
        log.info("explicit product: isomorphic to the game (%d states, %d accepting, %.2f s)",
                 P, int(product.target.sum()), product.time_s["reach"])
        return product
    # choices: all game choices of the state
    nchoices = np.diff(graph.row_start)[pstate]
    choice_game = concat_ranges(graph.row_start[pstate], nchoices)
    row_start = np.zeros(P + 1, dtype=np.int64)
    np.cumsum(nchoices, out=row_start[1:])
    clen = np.diff(graph.choice_start)[choice_game]
    choice_start = np.zeros(len(choice_game) + 1, dtype=np.int64)
    np.cumsum(clen, out=choice_start[1:])
    tlen = state_trans_start[pstate + 1] - state_trans_start[pstate]
    tr = concat_ranges(state_trans_start[pstate], tlen)
    s2 = graph.succ[tr].astype(np.int64)
    q2 = delta(np.repeat(pq.astype(np.int64), tlen), s2)
    del tr
    succ_codes = s2 * nq + q2
    del s2, q2
    idt = index_dtype(P)
    if space <= max(1 << 24, 4 * P):
        index = np.full(space, -1, dtype=idt)
        index[pcodes] = np.arange(P, dtype=idt)
        psucc = index[succ_codes]
        del index
    else:
        psucc = np.searchsorted(pcodes, succ_codes).astype(idt)
    del succ_codes
    prob = graph.prob[concat_ranges(state_trans_start[pstate], tlen)]
    product = ProductGraph(graph, nq, pstate, pq, graph.owner[pstate], accepting[pq], initial,
                           row_start, choice_game.astype(index_dtype(graph.num_choices)),
                           choice_start, psucc, prob)
    product.time_s["reach"] = time.perf_counter() - t0
    log.info("explicit product: %d states (%d accepting), %d choices, %d transitions (%.2f s)",
             P, int(product.target.sum()), product.num_choices, product.num_transitions,
             product.time_s["reach"])
    return product
