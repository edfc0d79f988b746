"""The local game of the undecided states: its CSR arrays, explicit iteration and choices.

:func:`build_local` generates the maybe states' choices and transitions with the
explicit engine's vectorised expansion and sends decided successors to two sinks;
:func:`solve_local` runs the explicit engine's iteration on it and
:func:`local_strategy` its strategy extraction.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from symsg.dd import arrays
from symsg.errors import MemoryLimit, ModelError
from symsg.explicit.iteration import (cost_iteration, interval_iteration, sub_game,
                                      value_iteration, zero_cost_end_components)
from symsg.explicit.qualitative import GraphIndex
from symsg.explicit.statespace import compile_outcome, compile_expr, decode, expand
from symsg.explicit.strategy import extract as explicit_extract
from symsg.model import ir
from symsg.symbolic.context import Context
from symsg.symbolic.stages import Stage
from symsg.symbolic.values import dd_evaluate

from .space import CHUNK, MaybeSpace

log = logging.getLogger(__name__)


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
