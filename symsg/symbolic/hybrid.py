"""The hybrid engine: symbolic model and qualitative stage, explicit numerical iteration.

PRISM's hybrid engine keeps the model as an MTBDD and the vectors explicit
(Kwiatkowska, Norman, Parker, "Probabilistic symbolic model checking with
PRISM: a hybrid approach", TACAS 2002); PRISM-games has no such engine for
games. Here the split is by state rather than by data structure:

1. the symbolic engine builds the model, the reachable product and the game
   Prob0/Prob1 sets (:mod:`symsg.symbolic.engine`, ``qualitative``), which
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

:class:`Pipeline` holds the shared stages so that :mod:`symsg.auto` can start
symbolically and decide, after measuring, which engine finishes.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from typing import Iterator

import numpy as np

from symsg.dd import arrays
from symsg.errors import MemoryLimit, ModelError, ResourceLimit
from symsg.explicit.iteration import (cost_iteration, interval_iteration, sub_game,
                                      value_iteration, zero_cost_end_components)
from symsg.explicit.qualitative import GraphIndex
from symsg.explicit.statespace import compile_outcome, compile_expr, decode, expand
from symsg.explicit.strategy import extract as explicit_extract
from symsg.model import ir
from symsg.model.solution import Result, StateValues, check_objective

from . import engine as sym_engine
from .engine import Stage
from . import iteration, reach, strategy
from .context import Context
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
    return sym_engine.default_max_memory()


class Pipeline:
    """One solve: the symbolic context, phase times, statistics and limits."""

    def __init__(self, game: ir.Game, objective: str, *, timeout: float | None,
                 max_memory: int | None, order: str = sym_engine.DEFAULT_ORDER):
        self.game = game
        self.objective = check_objective(objective)
        self.max_memory = max_memory
        self.deadline = None if timeout is None else time.monotonic() + timeout
        self.ctx, self.times = sym_engine.build(game, order=order, timeout=timeout,
                                                max_memory=max_memory)
        self.stats = reach.counts(self.ctx)
        self.stats.update(sym_engine._structure_stats(self.ctx))
        self.stages = self.stats["dd_nodes"]
        self.partial: dict = {}
        self._sweep = None            # the probe's iteration.Sweeps, built on first use

    # ------------------------------------------------------------ phases
    def _timed(self, phase: str, fn, *args, **kw):
        t0 = time.perf_counter()
        r = fn(*args, **kw)
        self.times[phase] = self.times.get(phase, 0.0) + time.perf_counter() - t0
        return r

    def qualitative(self) -> Stage:
        """Prob0 then Prob1 for the objective's reacher: the symbolic engine's stage."""
        st = sym_engine.stage(self.ctx, self.ctx.guards, self.objective, self.times,
                              self.stages)
        accepting_now = (self.ctx.initial & st.target) != self.ctx.enc.zero
        if st.reward and st.decided is None and accepting_now:
            st.decided = 0.0        # accepting at once: nothing to pay, nothing to enumerate
        return st

    def maybe_count(self, st: Stage) -> int:
        enc = self.ctx.enc
        return int(round(st.maybe.count_minterms(len(enc.state_bits) + len(enc.qbits))))

    def estimate_bytes(self, num_maybe: int) -> int:
        """Arrays the hybrid stage would allocate for ``num_maybe`` states (an estimate from
        the game's transitions per state)."""
        per_state = self.stats["transitions"] / max(1, self.stats["states"])
        return int(num_maybe * (BYTES_PER_STATE + BYTES_PER_TRANSITION * per_state))

    # ------------------------------------------------------------ symbolic finishes
    def _symbolic_strategies(self, st: Stage, v, guards, region, progress=None, tol=1e-9):
        ctx = self.ctx
        choice = strategy.extract(ctx, v, guards, st.maxer, st.reacher, st.reward, st.target,
                                  region, tol=tol, progress=progress, spoil=st.spoil)
        robot = strategy.resolve(ctx, ir.ROBOT, choice[ir.ROBOT])
        human = strategy.resolve(ctx, ir.HUMAN, choice[ir.HUMAN])
        return robot, human, choice

    def _symbolic_check(self, choice, epsilon: float, max_iterations: int) -> None:
        t0 = time.perf_counter()
        self.stats.update(sym_engine.check_robot_strategy(self.ctx, choice[ir.ROBOT],
                                                          self.objective, epsilon,
                                                          max_iterations))
        self.times["check"] = self.times.get("check", 0.0) + time.perf_counter() - t0

    def _result(self, engine: str, value, lower, upper, certified, iterations, robot, human,
                values=None):
        self.stats["iterations"] = iterations
        self.stats["manager"] = self.ctx.m.stats()
        self.stats["decided_by"] = "qualitative" if iterations == 0 else "iteration"
        log.info("%s %s: value %.6g [%s, %s], %d iterations, times %s", engine, self.objective,
                 value, lower, upper, iterations,
                 {k: round(v, 3) for k, v in self.times.items()})
        return Result(value=value, lower=lower, upper=upper, objective=self.objective,
                      engine=engine, certified=certified, iterations=iterations,
                      stats=self.stats, time_s=self.times, strategy=robot,
                      counter_strategy=human, values=values)

    def finish_decided(self, st: Stage, engine: str, *, epsilon: float = 1e-6,
                       max_iterations: int = 1_000_000, check_strategy: bool = False) -> Result:
        """The initial state was decided by Prob0/Prob1: symbolic strategies, no iteration."""
        t0 = time.perf_counter()
        robot, human, choice = self._symbolic_strategies(st, st.v_decided, self.ctx.guards,
                                                         st.region_decided, st.progress)
        self.times["strategy"] = time.perf_counter() - t0
        self.stages["strategy"] = robot.node_count
        if check_strategy:
            self._symbolic_check(choice, epsilon, max_iterations)
        v = st.decided
        values = AddValues(self.ctx, st.v_decided, st.v_decided,
                           sym_engine.decided_known(self.ctx, st), True)
        return self._result(engine, v, v, v, True, 0, robot, human, values)

    def symbolic_iterate(self, st: Stage, v, iterations: int, *, epsilon: float,
                         max_iterations: int):
        """Plain symbolic iteration from ``v`` for at most ``iterations`` sweeps (the
        chained sweeps the symbolic engine runs): returns (value ADD, sweeps done,
        converged, node count per sweep)."""
        ctx = self.ctx
        if self._sweep is None:
            self._sweep = iteration.Sweeps(ctx, st.maybe, st.guards, st.maxer, st.reward)
        nodes: list[int] = []
        t0 = time.perf_counter()
        done = 0
        converged = False
        while done < min(iterations, max_iterations):
            done += 1
            ctx.check_time("iterate", {"lower": ctx.value_at_initial(v), "iterations": done})
            new = self._sweep(v)
            nodes.append(new.node_count())
            if new.equal_sup_norm(v, epsilon):
                v, converged = new, True
                break
            iteration.refine_grid(ctx, self._sweep, v, new)   # approximate, as the engine's
            v = new
        self.times["iterate"] = self.times.get("iterate", 0.0) + time.perf_counter() - t0
        return v, done, converged, nodes

    def finish_symbolic(self, st: Stage, engine: str, *, v=None, done: int = 0,
                        epsilon: float, sound: bool, max_iterations: int,
                        check_strategy: bool = False) -> Result:
        """Symbolic iteration (from ``v`` after ``done`` probe iterations), then strategies."""
        ctx = self.ctx
        v = st.v0 if v is None else v
        t0 = time.perf_counter()
        lower, upper, it, cert, follow = sym_engine.iterate_stage(
            ctx, st, v, epsilon=epsilon, sound=sound, max_iterations=max_iterations - done,
            sweeps="chained")
        self.times["iterate"] = self.times.get("iterate", 0.0) + time.perf_counter() - t0
        self.stages["value"] = lower.node_count()
        lo, up = ctx.value_at_initial(lower), ctx.value_at_initial(upper)
        self.partial = {"lower": lo, "upper": up, "iterations": it + done}
        t0 = time.perf_counter()
        tol = sym_engine.strategy_tolerance(st.reward, epsilon)
        robot, human, choice = self._symbolic_strategies(st, follow, st.guards, st.region,
                                                         tol=tol)
        self.times["strategy"] = time.perf_counter() - t0
        self.stages["strategy"] = robot.node_count
        if check_strategy:
            self._symbolic_check(choice, epsilon, max_iterations)
        value = 0.5 * (lo + up) if sound else lo
        values = AddValues(ctx, lower, upper if sound else lower, ctx.enc.one, cert)
        return self._result(engine, value, lo, up if sound else lo, cert, it + done, robot, human,
                            values)

    # ------------------------------------------------------------ the hybrid finish
    def finish_hybrid(self, st: Stage, engine: str, *, epsilon: float, sound: bool,
                      max_iterations: int, check_strategy: bool = False, start=None,
                      done: int = 0) -> Result:
        """Enumerate the maybe states, iterate explicitly, combine the strategies.

        ``start``: a symbolic iterate (ADD, a lower bound after ``done`` iterations from
        ``st.v0``) to start the explicit iteration from.
        """
        num = self.maybe_count(st)
        need = self.estimate_bytes(num)
        limit = self.max_memory if self.max_memory is not None else available_memory()
        if need > limit:
            raise MemoryLimit(f"the hybrid engine needs ~{need >> 20} MiB for {num} undecided "
                              f"states, over the limit of {limit >> 20} MiB",
                              partial=self.partial)
        t0 = time.perf_counter()
        space = MaybeSpace.from_add(self.ctx, st.maybe)
        self.times["enumerate"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        local = build_local(self.ctx, st, space, deadline=self.deadline,
                            max_memory=limit)
        self.times["matrix"] = time.perf_counter() - t0
        init = space.index_of_code(space.initial_code)
        x_start = None
        if start is not None:
            x_start = space.evaluate(self.ctx, start)
        t0 = time.perf_counter()
        sol = solve_local(local, st, epsilon=epsilon, sound=sound, deadline=self.deadline,
                          max_iterations=max(1, max_iterations - done), init=init,
                          x_start=x_start)
        self.times["iterate"] = self.times.get("iterate", 0.0) + time.perf_counter() - t0
        lo, up = float(sol.lower[init]), float(sol.upper[init])
        self.partial = {"lower": lo, "upper": up, "iterations": sol.iterations + done}
        t0 = time.perf_counter()
        choice = local_strategy(local, st, sol.lower, epsilon)
        srobot, shuman, _ = self._symbolic_strategies(st, st.v_decided, self.ctx.guards,
                                                      st.region_decided, st.progress)
        robot = HybridStrategy(self.game, srobot, space, local, choice, ir.ROBOT)
        human = HybridStrategy(self.game, shuman, space, local, choice, ir.HUMAN)
        self.times["strategy"] = time.perf_counter() - t0
        self.stages["strategy"] = srobot.node_count
        if check_strategy:
            t0 = time.perf_counter()
            fixed = local.restrict_player(ir.ROBOT, choice)
            chk = solve_local(fixed, st, epsilon=epsilon, sound=True, deadline=self.deadline,
                              max_iterations=max_iterations, init=init)
            c_lo, c_up = float(chk.lower[init]), float(chk.upper[init])
            self.stats.update(strategy_value=(c_lo + c_up) / 2 if np.isfinite(c_up) else c_up,
                              strategy_bounds=[c_lo, c_up], strategy_certified=chk.certified)
            self.times["check"] = time.perf_counter() - t0
        self.stats.update({"maybe_states": num, "hybrid_choices": local.num_choices - 2,
                           "hybrid_transitions": local.num_transitions - 2,
                           "hybrid_bytes": local.nbytes()})
        if sound:
            value = (lo + up) / 2 if np.isfinite(lo) and np.isfinite(up) else up
            cert = sol.certified
        else:
            value, up, cert = lo, lo, False
        values = HybridValues(self.ctx, space, sol.lower, sol.upper if sound else sol.lower,
                              st.v_decided if st.reward else st.v0, cert)
        return self._result(engine, value, lo, up, cert, sol.iterations + done, robot, human,
                            values)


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


# ---------------------------------------------------------------- the engine interface

def model_stats(game: ir.Game, *, timeout: float | None = None, max_memory: int | None = None,
                order: str = sym_engine.DEFAULT_ORDER) -> dict:
    """The symbolic engine's model statistics (the hybrid engine builds the model the same way)."""
    return sym_engine.model_stats(game, timeout=timeout, max_memory=max_memory, order=order)


def solve(game: ir.Game, objective: str = "pmax", *, epsilon: float = 1e-6, sound: bool = False,
          timeout: float | None = None, max_memory: int | None = None,
          max_iterations: int = 1_000_000, order: str = sym_engine.DEFAULT_ORDER,
          check_strategy: bool = False) -> Result:
    """Solve with the hybrid engine (module docstring); the engine interface of
    ``symsg.model.solution``.

    ``check_strategy`` also solves the undecided part with the robot's strategy fixed and
    reports that value as ``stats["strategy_value"]`` (off by default: it costs about as
    much as the iteration itself).
    """
    objective = check_objective(objective)
    pipe = None
    try:
        pipe = Pipeline(game, objective, timeout=timeout, max_memory=max_memory, order=order)
        st = pipe.qualitative()
        if st.decided is not None:
            return pipe.finish_decided(st, "hybrid", epsilon=epsilon,
                                       max_iterations=max_iterations,
                                       check_strategy=check_strategy)
        return pipe.finish_hybrid(st, "hybrid", epsilon=epsilon, sound=sound,
                                  max_iterations=max_iterations, check_strategy=check_strategy)
    except ResourceLimit as exc:
        if not exc.partial and pipe is not None:
            exc.partial = pipe.partial
        raise
