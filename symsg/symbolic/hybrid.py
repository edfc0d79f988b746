"""The hybrid engine: symbolic model and qualitative stage, explicit numerical iteration.

PRISM's hybrid engine keeps the model as an MTBDD and the vectors explicit
(Kwiatkowska, Norman, Parker, "Probabilistic symbolic model checking with
PRISM: a hybrid approach", TACAS 2002); PRISM-games has no such engine for
games. Here the split is by state rather than by data structure:

1. the symbolic engine builds the model, the reachable product and the game
   Prob0/Prob1 sets (:mod:`symsg.symbolic.stages`, ``qualitative``), which
   decide most of the state space on the paper's models and never enumerate it;
2. only the undecided ("maybe") product states are enumerated, by expanding
   the maybe-set ADD level by level into a sorted array of mixed-radix codes
   (:mod:`symsg.dd.arrays`), which is also the state index (binary search);
3. their choices and transitions are generated with the explicit engine's
   vectorised guard evaluation and outcome deltas (``explicit.statespace``);
   a successor outside the maybe set is classified by one vectorised walk of
   the Prob1 ADD and redirected to one of two sink states (value 1 / 0 for
   probabilities, 0 at the target / +inf for costs), which folds the decided
   part into constants while keeping every choice's exits visible to the end
   component analysis of sound iteration;
4. the explicit engine's iteration runs on that small game (plain, interval
   iteration with deflation, or cost iteration with a verified upper bound),
   and its strategy extraction (progress ranks) gives the maybe states' choices;
   decided states use the symbolic strategy (:class:`HybridStrategy`).

The stages before and after the explicit iteration are the symbolic pipeline's
(:mod:`symsg.symbolic.pipeline`); :class:`HybridIteration` is the finish that
enumerates, so that :mod:`symsg.auto` can start symbolically and decide, after
measuring, which engine finishes.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from typing import Iterator

import numpy as np

from symsg.dd import arrays
from symsg.errors import MemoryLimit, ModelError
from symsg.explicit.iteration import (cost_iteration, interval_iteration, sub_game,
                                      value_iteration, zero_cost_end_components)
from symsg.explicit.qualitative import GraphIndex
from symsg.explicit.statespace import compile_outcome, compile_expr, decode, expand
from symsg.explicit.strategy import extract as explicit_extract
from symsg.model import ir
from symsg.model.solution import Limits, Result, SolveOptions, StateValues

from .context import Context
from .engine import SymbolicEngine
from .pipeline import Decided, Pipeline
from .product import DEFAULT_ORDER, default_max_memory
from .stages import Bounds, Stage
from .values import AddValues, dd_evaluate

log = logging.getLogger(__name__)

CHUNK = 1 << 16                 # maybe states expanded per numpy batch
BYTES_PER_TRANSITION = 64       # local CSR + iteration temporaries, per transition, with margin
BYTES_PER_STATE = 200           # codes, vectors, index arrays, per maybe state


def available_memory() -> int:
    """MemAvailable from /proc/meminfo (bytes), else 80% of physical memory."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:  # pragma: no cover
        pass
    return default_max_memory()


def estimate_bytes(pipe: Pipeline, num_maybe: int) -> int:
    """Arrays the hybrid stage would allocate for ``num_maybe`` states (an estimate from
    the game's transitions per state)."""
    per_state = pipe.stats["transitions"] / max(1, pipe.stats["states"])
    return int(num_maybe * (BYTES_PER_STATE + BYTES_PER_TRANSITION * per_state))


class HybridIteration:
    """The hybrid finish (a :class:`~symsg.symbolic.pipeline.Finish`): enumerate the maybe
    states, iterate explicitly, combine the explicit and symbolic strategies.

    ``start``: a symbolic iterate (ADD, a lower bound after ``done`` iterations from
    ``Stage.v0``) to start the explicit iteration from.
    """

    def __init__(self, start=None, done: int = 0):
        self.start = start
        self.done = done
        self.space = self.local = self.sol = self.choice = None
        self.init = 0

    def iterate(self, pipe: Pipeline, st: Stage) -> Bounds:
        o = pipe.options
        num = pipe.maybe_count(st)
        need = estimate_bytes(pipe, num)
        limit = o.max_memory if o.max_memory is not None else available_memory()
        if need > limit:
            raise MemoryLimit(f"the hybrid engine needs ~{need >> 20} MiB for {num} undecided "
                              f"states, over the limit of {limit >> 20} MiB",
                              partial=pipe.partial)
        t0 = time.perf_counter()
        self.space = space = MaybeSpace.from_add(pipe.ctx, st.maybe)
        pipe.times["enumerate"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        self.local = build_local(pipe.ctx, st, space, deadline=pipe.deadline, max_memory=limit)
        pipe.times["matrix"] = time.perf_counter() - t0
        self.init = space.index_of_code(space.initial_code)
        x_start = None if self.start is None else space.evaluate(pipe.ctx, self.start)
        t0 = time.perf_counter()
        self.sol = sol = solve_local(self.local, st, epsilon=o.epsilon, sound=o.sound,
                                     deadline=pipe.deadline,
                                     max_iterations=max(1, o.max_iterations - self.done),
                                     init=self.init, x_start=x_start)
        pipe.add_time("iterate", t0)
        pipe.stats.update({"maybe_states": num, "hybrid_choices": self.local.num_choices - 2,
                           "hybrid_transitions": self.local.num_transitions - 2,
                           "hybrid_bytes": self.local.nbytes()})
        lo, up = float(sol.lower[self.init]), float(sol.upper[self.init])
        if not o.sound:
            return Bounds(lo, lo, sol.iterations + self.done, False)
        return Bounds(lo, up, sol.iterations + self.done, sol.certified)

    def values(self, pipe: Pipeline, st: Stage) -> StateValues:
        sound, sol = pipe.options.sound, self.sol
        return HybridValues(pipe.ctx, self.space, sol.lower, sol.upper if sound else sol.lower,
                            st.v_decided if st.reward else st.v0, sound and sol.certified)

    def strategies(self, pipe: Pipeline, st: Stage):
        self.choice = local_strategy(self.local, st, self.sol.lower, pipe.options.epsilon)
        srobot, shuman, _ = Decided().strategies(pipe, st)
        robot = HybridStrategy(pipe.game, srobot, self.space, self.local, self.choice, ir.ROBOT)
        human = HybridStrategy(pipe.game, shuman, self.space, self.local, self.choice, ir.HUMAN)
        return robot, human, self.choice

    def check(self, pipe: Pipeline, st: Stage, robot_choice) -> dict:
        """The undecided part re-solved explicitly with the robot fixed to its choice."""
        o = pipe.options
        fixed = self.local.restrict_player(ir.ROBOT, robot_choice)
        chk = solve_local(fixed, st, epsilon=o.epsilon, sound=True, deadline=pipe.deadline,
                          max_iterations=o.max_iterations, init=self.init)
        b = Bounds(float(chk.lower[self.init]), float(chk.upper[self.init]), chk.iterations,
                   chk.certified)
        return {"strategy_value": b.value, "strategy_bounds": [b.lower, b.upper],
                "strategy_certified": b.certified}


# ---------------------------------------------------------------- the maybe states as arrays

class MaybeSpace:
    """The undecided product states as a sorted int64 array of codes ``state * nq + q``,
    ``state`` in mixed radix (first IR variable most significant, as the explicit engine)."""

    def __init__(self, game: ir.Game, codes: np.ndarray, initial_code: int):
        self.game = game
        self.radix = np.array([v.size for v in game.variables], dtype=np.int64)
        self.strides = _strides_of(self.radix)
        self.nq = game.automaton.num_states
        self.codes = codes
        self.initial_code = initial_code

    @classmethod
    def from_add(cls, ctx: Context, maybe) -> "MaybeSpace":
        game, enc = ctx.game, ctx.enc
        nq = game.automaton.num_states
        if not fits_in_codes(game):
            raise ModelError("the hybrid engine encodes product states in 64 bits, but the "
                             "variable domains are too large; use the symbolic engine")
        radix = np.array([v.size for v in game.variables], dtype=np.int64)
        strides = _strides_of(radix)
        variables, weights = [], []
        for i, b in enumerate(enc.bits):
            w = enc.nbits[i]
            for k, idx in enumerate(b.cur):
                variables.append(idx)
                weights.append((1 << (w - 1 - k)) * int(strides[i]) * nq)
        for k, idx in enumerate(enc.qbits):
            variables.append(idx)
            weights.append(1 << (enc.qbits_n - 1 - k))
        nodes = arrays.export(maybe)
        codes = np.sort(arrays.minterms(nodes, variables, weights))
        init = int(np.dot(np.asarray(game.initial, dtype=np.int64), strides)) * nq \
            + ctx.initial_q
        log.info("hybrid: %d undecided product states enumerated (%d DD nodes)", len(codes),
                 nodes.num_nodes)
        return cls(game, codes, init)

    def __len__(self) -> int:
        return len(self.codes)

    def index_of_code(self, code: int) -> int | None:
        pos = int(np.searchsorted(self.codes, code))
        return pos if pos < len(self.codes) and self.codes[pos] == code else None

    def index_of(self, state, q: int) -> int | None:
        code = int(np.dot(np.asarray(state, dtype=np.int64), self.strides)) * self.nq + int(q)
        return self.index_of_code(code)

    def lookup(self, codes: np.ndarray) -> np.ndarray:
        """Index of each code in the space, -1 where absent (vectorised)."""
        pos = np.searchsorted(self.codes, codes)
        pos_c = np.minimum(pos, max(0, len(self.codes) - 1))
        found = (pos < len(self.codes)) & (self.codes[pos_c] == codes) if len(self.codes) else \
            np.zeros(len(codes), dtype=bool)
        return np.where(found, pos, -1)

    def columns(self, codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(value matrix (num_vars, n), automaton states) of product codes."""
        return decode(codes // self.nq, self.radix, self.strides), codes % self.nq

    def state(self, index: int) -> tuple[tuple[int, ...], int]:
        cols, q = self.columns(self.codes[index:index + 1])
        return tuple(int(x) for x in cols[:, 0]), int(q[0])

    def evaluate(self, ctx: Context, f) -> np.ndarray:
        """The ADD ``f`` (over state and automaton bits) at every state of the space."""
        nodes = arrays.export(f)
        out = np.empty(len(self.codes))
        for lo in range(0, len(self.codes), CHUNK):
            cols, q = self.columns(self.codes[lo:lo + CHUNK])
            out[lo:lo + CHUNK] = dd_evaluate(ctx, nodes, cols, q)
        return out


def fits_in_codes(game: ir.Game) -> bool:
    """Whether every product state has a mixed-radix code below 2^62 (exact integers)."""
    return math.prod(v.size for v in game.variables) * game.automaton.num_states < 2 ** 62


def _strides_of(radix: np.ndarray) -> np.ndarray:
    strides = np.ones(len(radix), dtype=np.int64)
    total = 1
    for i in range(len(radix) - 1, -1, -1):
        strides[i] = total
        total *= int(radix[i])
    return strides


# ---------------------------------------------------------------- the local game

@dataclass
class LocalGraph:
    """The maybe states (indices 0..n-1) and two sinks, in the explicit engine's CSR layout.

    Sink ``n`` is the decided "good" part (Prob1 for probabilities, the target for
    costs), sink ``n + 1`` the "bad" one (Prob0, or +inf for costs). Each sink has one
    self-loop choice. ``choice_action`` is the IR action of each choice (-1: deadlock/sink).
    """

    owner: np.ndarray
    target: np.ndarray
    row_start: np.ndarray
    choice_start: np.ndarray
    succ: np.ndarray
    prob: np.ndarray
    choice_action: np.ndarray
    cost: np.ndarray
    num_maybe: int
    game: ir.Game = field(repr=False, default=None)

    @property
    def num_states(self) -> int:
        return len(self.owner)

    @property
    def num_choices(self) -> int:
        return len(self.choice_action)

    @property
    def num_transitions(self) -> int:
        return len(self.succ)

    @property
    def good(self) -> int:
        return self.num_maybe

    @property
    def bad(self) -> int:
        return self.num_maybe + 1

    def nbytes(self) -> int:
        return sum(a.nbytes for a in (self.owner, self.target, self.row_start, self.choice_start,
                                      self.succ, self.prob, self.choice_action, self.cost))

    def action_name(self, choice: int) -> str:
        a = int(self.choice_action[choice])
        return ir.DEADLOCK if a < 0 else self.game.actions[a].name

    def restrict_player(self, player: int, choice: np.ndarray) -> "LocalGraph":
        """The same game with ``player`` fixed to ``choice[state]`` in its maybe states."""
        n = self.num_states
        cstate = np.repeat(np.arange(n), np.diff(self.row_start))
        keep = np.ones(self.num_choices, dtype=bool)
        mine = self.owner[cstate] == player
        chosen = np.zeros(self.num_choices, dtype=bool)
        chosen[choice[self.owner == player]] = True
        keep &= ~mine | chosen
        kept = np.flatnonzero(keep)
        lengths = np.diff(self.choice_start)[kept]
        starts = self.choice_start[kept]
        total = int(lengths.sum())
        offs = np.repeat(starts - (np.cumsum(lengths) - lengths), lengths) + np.arange(total)
        row_start = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(cstate[kept], minlength=n), out=row_start[1:])
        choice_start = np.zeros(len(kept) + 1, dtype=np.int64)
        np.cumsum(lengths, out=choice_start[1:])
        return LocalGraph(self.owner, self.target, row_start, choice_start, self.succ[offs],
                          self.prob[offs], self.choice_action[kept], self.cost[kept],
                          self.num_maybe, self.game)


def _compile_game(game: ir.Game, strides: np.ndarray):
    guards = [compile_expr(a.guard) for a in game.actions]
    outcomes = [([compile_outcome(o.assigns, strides) for o in a.outcomes],
                 np.array([o.prob for o in a.outcomes], dtype=np.float64)) for a in game.actions]
    by_src: dict[int, list] = {}
    for src, dst, g in game.automaton.transitions:
        by_src.setdefault(src, []).append((dst, compile_expr(g)))
    return guards, outcomes, by_src


def _automaton_step(by_src, q_prev: np.ndarray, cols: np.ndarray) -> np.ndarray:
    q2 = np.full(len(q_prev), -1, dtype=np.int64)
    for src, trans in by_src.items():
        rows = np.flatnonzero(q_prev == src)
        if not len(rows):
            continue
        sub = cols[:, rows]
        rem = np.ones(len(rows), dtype=bool)
        for dst, g in trans:
            hit = g(sub) & rem
            q2[rows[hit]] = dst
            rem &= ~hit
    if (q2 < 0).any():
        raise ModelError("the task automaton is incomplete (no transition for a successor)")
    return q2


def build_local(ctx: Context, st: Stage, space: MaybeSpace, *, deadline: float | None = None,
                max_memory: int | None = None) -> LocalGraph:
    """Choices and transitions of the maybe states, decided successors sent to the sinks."""
    t0 = time.perf_counter()
    game = ctx.game
    n = len(space)
    nq = space.nq
    turn = game.turn_var
    guards, outcomes, by_src = _compile_game(game, space.strides)
    accepting = np.zeros(nq, dtype=bool)
    accepting[list(game.automaton.accepting)] = True
    fin_nodes = arrays.export(st.fin) if not st.reward else None
    costs_of = np.array([a.cost for a in game.actions] + [0.0], dtype=np.float64)
    good, bad = n, n + 1
    ch_state, ch_act, ch_len, tr_succ, tr_prob, owners = [], [], [], [], [], []
    nbytes = 0
    for lo in range(0, n, CHUNK):
        if deadline is not None and time.monotonic() > deadline:
            from symsg.errors import TimeLimit
            raise TimeLimit("time limit reached while building the hybrid matrix")
        pc = space.codes[lo:lo + CHUNK]
        scodes = pc // nq
        qs = pc % nq
        cols = decode(scodes, space.radix, space.strides)
        m = len(pc)
        exp = expand(scodes, cols, turn, game.actions, guards, outcomes)
        s_codes, prob, crow, act, clen = exp.succ, exp.prob, exp.row, exp.act, exp.length
        # the automaton reads the successor; classify product successors
        trow = np.repeat(crow, clen)
        cols2 = decode(s_codes, space.radix, space.strides)
        q2 = _automaton_step(by_src, qs[trow], cols2)
        local = space.lookup(s_codes * nq + q2)
        out = np.flatnonzero(local < 0)
        if len(out):
            if st.reward:
                is_good = accepting[q2[out]]
            else:
                is_good = accepting[q2[out]].copy()
                rest = np.flatnonzero(~is_good)
                if len(rest):
                    sel = out[rest]
                    is_good[rest] = dd_evaluate(ctx, fin_nodes, cols2[:, sel], q2[sel]) != 0.0
            local[out] = np.where(is_good, good, bad)
        ch_state.append(crow + lo)
        ch_act.append(act)
        ch_len.append(clen)
        tr_succ.append(local.astype(np.int32 if n + 2 < 2**31 else np.int64))
        tr_prob.append(prob)
        owners.append(cols[turn].astype(np.int8))
        nbytes += 12 * len(prob) + 16 * len(crow) + 9 * m
        if max_memory is not None and nbytes > max_memory:
            raise MemoryLimit(f"memory limit ({max_memory} bytes) reached while building the "
                              f"hybrid matrix")
    # sinks: one self-loop each
    idt = np.int32 if n + 2 < 2**31 else np.int64
    ch_state.append(np.array([good, bad], dtype=np.int64))
    ch_act.append(np.array([-1, -1], dtype=np.int32))
    ch_len.append(np.array([1, 1], dtype=np.int64))
    tr_succ.append(np.array([good, bad], dtype=idt))
    tr_prob.append(np.ones(2))
    owners.append(np.zeros(2, dtype=np.int8))
    cstate = np.concatenate(ch_state)
    act = np.concatenate(ch_act)
    clen = np.concatenate(ch_len)
    row_start = np.zeros(n + 3, dtype=np.int64)
    np.cumsum(np.bincount(cstate, minlength=n + 2), out=row_start[1:])
    choice_start = np.zeros(len(clen) + 1, dtype=np.int64)
    np.cumsum(clen, out=choice_start[1:])
    target = np.zeros(n + 2, dtype=bool)
    target[good] = True
    g = LocalGraph(np.concatenate(owners), target, row_start, choice_start,
                   np.concatenate(tr_succ), np.concatenate(tr_prob), act, costs_of[act],
                   n, game)
    log.info("hybrid matrix: %d states, %d choices, %d transitions (%.2f s, %.1f MB)", n,
             g.num_choices, g.num_transitions, time.perf_counter() - t0, g.nbytes() / 2**20)
    return g


# ---------------------------------------------------------------- explicit iteration

@dataclass
class LocalSolution:
    lower: np.ndarray
    upper: np.ndarray
    iterations: int
    certified: bool


def solve_local(g: LocalGraph, st: Stage, *, epsilon: float, sound: bool,
                deadline: float | None, max_iterations: int, init: int,
                x_start: np.ndarray | None = None) -> LocalSolution:
    """The explicit engine's iteration on the local game (see ``solve_product``)."""
    n = g.num_maybe
    maybe = np.zeros(g.num_states, dtype=bool)
    maybe[:n] = True
    if not st.reward:
        lower = np.zeros(g.num_states)
        lower[g.good] = 1.0
        if x_start is not None:
            lower[:n] = np.clip(x_start, 0.0, 1.0)
        upper = np.ones(g.num_states)
        upper[g.bad] = 0.0
        sub = sub_game(g, maybe, st.maxer, None)
        if sound:
            res = interval_iteration(g, sub, lower, upper, epsilon=epsilon,
                                     max_iterations=max_iterations, deadline=deadline, init=init)
        else:
            res = value_iteration(sub, lower, epsilon=epsilon, relative=False,
                                  max_iterations=max_iterations, deadline=deadline, init=init)
    else:
        # as the explicit engine: two-sided iteration down from the cost of a proper
        # strategy (the almost-sure attractor's witnesses of the local game, whose target
        # is the accepting sink), the lower bound raised on zero-cost end components
        from symsg.explicit.qualitative import prob1

        x = np.zeros(g.num_states)
        x[g.bad] = np.inf
        if x_start is not None:
            x[:n] = np.maximum(x_start, 0.0)   # below the least fixpoint, so below the value
        sub = sub_game(g, maybe, st.maxer, g.cost)
        zero_ec = _zero_cost_ecs(g, sub)
        _, att = prob1(GraphIndex(g), g.target, st.reacher)
        mine = ~sub.is_max
        proper = np.full(sub.size, -1, dtype=np.int64)
        proper[mine] = np.searchsorted(sub.choices, att.witness[sub.states[mine]])
        res = cost_iteration(sub, x, epsilon=epsilon, sound=sound,
                             max_iterations=max_iterations, deadline=deadline, init=init,
                             graph=g, proper=proper,
                             zero_cost_ecs=zero_ec is not None and bool((zero_ec >= 0).any()))
    return LocalSolution(res.lower, res.upper, res.iterations, bool(res.certified))


def _zero_cost_ecs(g: LocalGraph, sub) -> np.ndarray | None:
    """End components of zero-cost choices among the maybe states (None: no choice is free)."""
    if not (sub.cost == 0).any():
        return None
    return zero_cost_end_components(g, sub)


def local_strategy(g: LocalGraph, st: Stage, values: np.ndarray, epsilon: float) -> np.ndarray:
    """One choice per local state (progress rule for the reacher, as the explicit engine)."""
    ix = GraphIndex(g)
    eligible = np.ones(g.num_states, dtype=bool)
    eligible[g.bad] = False
    return explicit_extract(g, ix, values, g.cost if st.reward else None,
                            progress_player=st.reacher, progress_maximises=not st.reward,
                            eligible=eligible, tol=max(epsilon, 1e-9))


# ---------------------------------------------------------------- strategies

class HybridStrategy:
    """Strategy protocol: the explicit choice on maybe states, the symbolic one elsewhere."""

    def __init__(self, game: ir.Game, symbolic, space: MaybeSpace, local: LocalGraph,
                 choice: np.ndarray, player: int):
        self.game = game
        self.symbolic = symbolic
        self.space = space
        self.local = local
        self.choice = choice
        self.player = player

    def action(self, state: tuple[int, ...], q: int) -> str | None:
        i = self.space.index_of(state, q)
        if i is None:
            return self.symbolic.action(state, q)
        if self.local.owner[i] != self.player:
            return None
        return self.local.action_name(int(self.choice[i]))

    def items(self) -> Iterator[tuple[tuple[int, ...], int, str]]:
        for state, q, name in self.symbolic.items():
            if self.space.index_of(state, q) is None:
                yield state, q, name
        for i in np.flatnonzero(self.local.owner[:self.local.num_maybe] == self.player):
            state, q = self.space.state(int(i))
            yield state, q, self.local.action_name(int(self.choice[i]))


class HybridValues(StateValues):
    """``StateValues``: the arrays of the maybe states, the exact decided values elsewhere."""

    def __init__(self, ctx: Context, space: MaybeSpace, lower: np.ndarray, upper: np.ndarray,
                 decided, certified: bool):
        self.space = space
        self.lower, self.upper = lower, upper
        self.decided = AddValues(ctx, decided, decided, ctx.enc.one, True)
        self.certified = certified

    def diagrams(self):
        return self.decided.diagrams()

    def bounds(self, cols, q):
        cols, q = np.asarray(cols, dtype=np.int64), np.asarray(q, dtype=np.int64)
        codes = (self.space.strides @ cols) * self.space.nq + q
        idx = self.space.lookup(codes)
        lo, up = self.decided.bounds(cols, q)
        found = idx >= 0
        lo[found] = self.lower[idx[found]]
        up[found] = self.upper[idx[found]]
        return lo, up


# ---------------------------------------------------------------- the engine

class HybridEngine:
    """The engine contract (:class:`~symsg.model.solution.Engine`): symbolic model and
    qualitative stage, explicit iteration on the undecided states (module docstring).

    ``check_strategy`` solves the undecided part again with the robot's strategy fixed.
    """

    name = "hybrid"

    def __init__(self, order: str = DEFAULT_ORDER):
        self.order = order

    def model_stats(self, game: ir.Game, limits: Limits) -> dict:
        """The symbolic engine's model statistics (the hybrid engine builds the model the
        same way)."""
        return SymbolicEngine(self.order).model_stats(game, limits)

    def solve(self, game: ir.Game, objective: str, options: SolveOptions) -> Result:
        pipe = Pipeline(game, objective, options, order=self.order)
        with pipe.bounds_on_limit():
            st = pipe.qualitative(accepting_decides=True)
            how = Decided() if st.decided is not None else HybridIteration()
            return pipe.finish(self.name, st, how)


ENGINE = HybridEngine()


def solve(game: ir.Game, objective: str = "pmax", *, order: str = DEFAULT_ORDER,
          **options) -> Result:
    """:class:`HybridEngine`'s solve with the fields of :class:`SolveOptions` as keywords."""
    return HybridEngine(order).solve(game, objective, SolveOptions(**options))

