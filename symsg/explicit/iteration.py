"""Numerical iteration on the undecided product states, vectorised over CSR segments.

* :func:`value_iteration`: Bellman iteration ``x <- B(x)``; a choice's value is
  ``cost + sum p * x(succ)`` (np.bincount with weights over its transitions), a
  state's value the max or min over its choices (np.maximum.reduceat).
  Stops when successive iterates differ by less than epsilon (absolute for
  probabilities, relative for costs, as PRISM's default); no error bound.
* :func:`interval_iteration`: sound two-sided iteration for reachability
  probabilities in stochastic games (Kelmendi, Kraemer, Kretinsky, Weininger,
  "Value Iteration for Simple Stochastic Games: Stopping Criterion and
  Learning Algorithm", CAV 2018): the lower bound iterates from 0, the upper
  bound from 1 and is *deflated* on the maximal end components of the game in
  which the minimiser is restricted to its choices that are optimal for the
  current lower bound: every state of such an end component gets at most the
  best value the maximiser can obtain by leaving it (:class:`_EndComponentBound`,
  which caches the decomposition while that choice set does not change).
* :func:`cost_iteration`: expected total cost until acceptance on the states
  where acceptance is almost sure (elsewhere +inf, as PRISM does). Plain
  iteration from 0 computes the least fixpoint, which is the value unless the
  sub-game has *zero-cost end components* (:func:`zero_cost_end_components`):
  there the least fixpoint lets the cost minimiser idle for free, while a play
  that never accepts costs +inf. So :func:`proper_cost_iteration` iterates down
  from the certified cost of a proper strategy (which converges to the value, not
  to the least fixpoint), and the lower bound is raised on zero-cost end
  components, the dual of deflation; plain (unsound) solving reports the midpoint.
"""

from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass, field

import numpy as np

from symsg.errors import TimeLimit
from symsg.explicit.csr import concat_ranges
from symsg.explicit.mec import end_components
from symsg.progress import report

log = logging.getLogger(__name__)


@dataclass
class SubGame:
    """The choices and transitions of a subset of product states (the undecided ones)."""

    states: np.ndarray        # product indices, sorted
    choices: np.ndarray       # product choice indices
    row_start: np.ndarray     # local, [ns+1]
    choice_start: np.ndarray  # local, [nc+1]
    succ: np.ndarray          # product indices
    prob: np.ndarray
    cost: np.ndarray          # per local choice (zeros for probabilities)
    is_max: np.ndarray        # bool [ns]: does this state maximise?
    _trans_choice: np.ndarray | None = field(default=None, repr=False, compare=False)
    _sign: np.ndarray | None = field(default=None, repr=False, compare=False)

    @property
    def size(self) -> int:
        return len(self.states)

    def trans_choice(self) -> np.ndarray:
        """Local choice of every transition (computed once)."""
        if self._trans_choice is None:
            self._trans_choice = np.repeat(np.arange(len(self.choices), dtype=np.intp),
                                           np.diff(self.choice_start))
        return self._trans_choice

    def choice_sign(self) -> np.ndarray:
        """+1 for the choices of maximising states, -1 for the others (computed once)."""
        if self._sign is None:
            self._sign = np.repeat(np.where(self.is_max, 1.0, -1.0), np.diff(self.row_start))
        return self._sign


def sub_game(graph, mask: np.ndarray, max_player: int, costs: np.ndarray | None) -> SubGame:
    states = np.flatnonzero(mask)
    nch = np.diff(graph.row_start)[states]
    choices = concat_ranges(graph.row_start[states], nch)
    tlen = np.diff(graph.choice_start)[choices]
    tr = concat_ranges(graph.choice_start[choices], tlen)
    row_start = np.zeros(len(states) + 1, dtype=np.int64)
    np.cumsum(nch, out=row_start[1:])
    choice_start = np.zeros(len(choices) + 1, dtype=np.int64)
    np.cumsum(tlen, out=choice_start[1:])
    cost = costs[choices] if costs is not None else np.zeros(len(choices))
    return SubGame(states, choices, row_start, choice_start, graph.succ[tr], graph.prob[tr],
                   cost, graph.owner[states] == max_player)


def bellman(sub: SubGame, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One Bellman step on the sub-game: (new state values, choice values).

    The sums over transitions use ``np.bincount`` with weights (about twice as fast as
    ``np.add.reduceat`` on segments of one or two transitions); mixed max/min states
    are reduced in one ``np.maximum.reduceat`` by negating the minimisers' choices."""
    with np.errstate(invalid="ignore"):
        cv = np.bincount(sub.trans_choice(), weights=sub.prob * x[sub.succ],
                         minlength=len(sub.choices))
    cv += sub.cost
    starts = sub.row_start[:-1]
    if sub.is_max.all():
        return np.maximum.reduceat(cv, starts), cv
    if not sub.is_max.any():
        return np.minimum.reduceat(cv, starts), cv
    best = np.maximum.reduceat(cv * sub.choice_sign(), starts)
    return np.where(sub.is_max, best, -best), cv


def _check_time(deadline, it, lower, upper, init):
    """Report progress and stop at the deadline; ``upper`` None where no upper bound is
    iterated (plain iteration: its iterate is a lower bound only)."""
    lo = float(lower[init])
    up = None if upper is None else float(upper[init])
    report("iterate", iteration=it, lower=lo, upper=up,
           gap=None if up is None else (up - lo if up != lo else 0.0))
    if deadline is not None and time.monotonic() > deadline:
        raise TimeLimit("time limit reached during value iteration",
                        partial={"lower": lo, "upper": up, "iterations": it})


@dataclass
class Iterated:
    lower: np.ndarray
    upper: np.ndarray
    iterations: int
    certified: bool


def value_iteration(sub: SubGame, x: np.ndarray, *, epsilon: float, relative: bool,
                    max_iterations: int, deadline: float | None, init: int) -> Iterated:
    """Plain iteration from ``x`` (modified in place on ``sub.states``)."""
    it = 0
    if sub.size == 0:
        return Iterated(x, x, 0, False)
    while it < max_iterations:
        it += 1
        new, _ = bellman(sub, x)
        old = x[sub.states]
        diff = np.abs(new - old)
        if relative:
            with np.errstate(invalid="ignore", divide="ignore"):
                diff = np.where(new > 0, diff / np.abs(new), diff)
        x[sub.states] = new
        if not len(diff) or np.nanmax(diff) < epsilon:
            break
        if it % 64 == 0:
            _check_time(deadline, it, x, None, init)
    log.info("value iteration: %d iterations on %d states", it, sub.size)
    return Iterated(x, x, it, False)


class _EndComponentBound:
    """Tighten one bound on the MECs of a restriction of the sub-game (cached).

    *Deflation* (probabilities, KKKW18): restrict the minimiser to its choices that
    are optimal for the lower bound; on each MEC (no target inside) the maximiser
    gets nothing unless it leaves, so ``upper <= max`` over its exits.
    *Inflation* (costs, the dual): restrict the cost maximiser to its choices that
    are optimal for the upper bound and keep zero-cost choices only; on each MEC
    the maximiser can keep the play forever (cost +inf for the minimiser), so the
    minimiser must leave and ``lower >= min`` over its exits.

    Either bound is sound for *any* such restriction (the opponent may play the
    staying choices), so the decomposition is cached: the restriction is compared
    every ``gap`` iterations and the MECs recomputed only when it changed, the gap
    doubling after each recomputation (up to ``max_gap``), since the optimal choice
    set settles after a few iterations but may flicker near ties.
    """

    def __init__(self, graph, sub: SubGame, *, inflate: bool, tol: float = 1e-12,
                 max_gap: int = 64):
        self.sub = sub
        self.inflate = inflate
        self.tol = tol
        self.max_gap = max_gap
        self.cls = np.repeat(np.arange(sub.size), np.diff(sub.row_start))
        self.is_max_c = sub.is_max[self.cls]
        self.exit_player_c = ~self.is_max_c if inflate else self.is_max_c
        self.zero = sub.cost == 0
        self.local_succ = _local_succ(graph, sub)
        self.ok: np.ndarray | None = None
        self.last = -10**9
        self.gap = 1
        self.computed = 0
        self.seconds = 0.0
        self.num_mecs = 0

    def _restriction(self, cv_opt: np.ndarray, opt_state: np.ndarray) -> np.ndarray:
        v = opt_state[self.cls]
        slack = self.tol * np.maximum(1.0, np.abs(v)) if self.inflate else self.tol
        with np.errstate(invalid="ignore"):
            if self.inflate:        # the cost maximiser's choices optimal for the upper bound
                return self.zero & (~self.is_max_c | (cv_opt >= v - slack))
            return self.is_max_c | (cv_opt <= v + slack)

    def _decompose(self, ok: np.ndarray) -> None:
        t = time.perf_counter()
        sub = self.sub
        mec = end_components(sub.size, sub.row_start, sub.choice_start, self.local_succ, ok)
        mec_c = mec[self.cls]
        padded = np.r_[mec, -1]                               # index -1: outside, no MEC
        same = padded[self.local_succ] == np.repeat(mec_c, np.diff(sub.choice_start))
        stays = np.logical_and.reduceat(same, sub.choice_start[:-1]) & ok
        exits = np.flatnonzero(self.exit_player_c & (mec_c >= 0) & ~stays)
        self._exit_choice = exits[np.argsort(mec_c[exits], kind="stable")]
        self._exit_mec = mec_c[self._exit_choice]
        self._members = np.flatnonzero(mec >= 0)
        self._member_mec = mec[self._members]
        self.num_mecs = int(mec.max()) + 1 if len(self._members) else 0
        self.ok = ok
        self.computed += 1
        self.seconds += time.perf_counter() - t

    def __call__(self, it: int, cv_opt: np.ndarray, opt_state: np.ndarray,
                 cv_bound: np.ndarray, bound: np.ndarray) -> None:
        """``cv_opt``/``opt_state``: choice and state values of the bound that decides the
        opponent's optimal choices; ``cv_bound``: choice values of the bound to tighten,
        ``bound`` (product-indexed, updated in place)."""
        if self.ok is None or it - self.last >= self.gap:
            ok = self._restriction(cv_opt, opt_state)
            if self.ok is None or not np.array_equal(ok, self.ok):
                if self.ok is not None:
                    self.gap = min(2 * self.gap, self.max_gap)
                self._decompose(ok)
            self.last = it
        if not self.num_mecs:
            return
        # no exit: deflate to 0 (the maximiser gets nothing); inflation leaves it alone
        best = np.full(self.num_mecs, -np.inf if self.inflate else 0.0)
        if len(self._exit_choice):
            first = np.flatnonzero(np.r_[True, self._exit_mec[1:] != self._exit_mec[:-1]])
            reduce = np.minimum if self.inflate else np.maximum
            best[self._exit_mec[first]] = reduce.reduceat(cv_bound[self._exit_choice], first)
        idx = self.sub.states[self._members]
        tighten = np.maximum if self.inflate else np.minimum
        bound[idx] = tighten(bound[idx], best[self._member_mec])


def interval_iteration(graph, sub: SubGame, lower: np.ndarray, upper: np.ndarray, *,
                       epsilon: float, max_iterations: int, deadline: float | None,
                       init: int) -> Iterated:
    """Sound bounds for reachability probabilities (see the module docstring)."""
    if sub.size == 0:
        return Iterated(lower, upper, 0, True)
    deflate = _EndComponentBound(graph, sub, inflate=False)
    it = 0
    while it < max_iterations:
        it += 1
        low_new, cv_low = bellman(sub, lower)
        up_new, cv_up = bellman(sub, upper)
        lower[sub.states] = np.maximum(lower[sub.states], low_new)
        upper[sub.states] = np.minimum(upper[sub.states], up_new)
        deflate(it, cv_low, low_new, cv_up, upper)
        if upper[init] - lower[init] <= 2 * epsilon:
            break
        if it % 16 == 0:
            _check_time(deadline, it, lower, upper, init)
    log.info("interval iteration: %d iterations on %d states, gap %.3g; %d MEC decompositions "
             "(%.2f s), %d MECs", it, sub.size, upper[init] - lower[init], deflate.computed,
             deflate.seconds, deflate.num_mecs)
    return Iterated(lower, upper, it, bool(upper[init] - lower[init] <= 2 * epsilon))


def cost_iteration(sub: SubGame, x: np.ndarray, *, epsilon: float, sound: bool,
                   max_iterations: int, deadline: float | None, init: int, graph,
                   proper: np.ndarray, zero_cost_ecs: bool = False) -> Iterated:
    """Expected costs on the finite region (``x`` is 0 on targets, +inf outside): the
    two-sided iteration of :func:`proper_cost_iteration` from the proper strategy
    ``proper``; without ``sound`` its midpoint is returned as the value."""
    if sub.size == 0:
        return Iterated(x, x.copy(), 0, True)
    res = proper_cost_iteration(graph, sub, x, proper, epsilon=epsilon, sound=True,
                                inflate=zero_cost_ecs, max_iterations=max_iterations,
                                deadline=deadline, init=init)
    if sound:
        return res
    # plain: a stopping rule on one side alone is unreliable for costs (with values near
    # 30 and slow contraction, iterates 1e-9 apart were still 2e-6 off), and with zero-cost
    # end components the iteration from below converges to the wrong fixpoint; so report
    # the midpoint of the two-sided iteration (about twice the work of one side)
    with np.errstate(invalid="ignore"):
        mid = np.where(np.isinf(res.upper), res.upper, (res.lower + res.upper) / 2)
    return Iterated(mid, mid, res.iterations, False)


# ---------------------------------------------------------------- zero-cost end components

def restrict_sub(sub: SubGame, keep: np.ndarray) -> SubGame:
    """The sub-game with only the local choices in ``keep`` (every state keeps one)."""
    counts = np.add.reduceat(keep.astype(np.int64), sub.row_start[:-1])
    kept = np.flatnonzero(keep)
    lengths = np.diff(sub.choice_start)[kept]
    tr = concat_ranges(sub.choice_start[kept], lengths)
    row_start = np.zeros(sub.size + 1, dtype=np.int64)
    np.cumsum(counts, out=row_start[1:])
    choice_start = np.zeros(len(kept) + 1, dtype=np.int64)
    np.cumsum(lengths, out=choice_start[1:])
    return SubGame(sub.states, sub.choices[kept], row_start, choice_start, sub.succ[tr],
                   sub.prob[tr], sub.cost[kept], sub.is_max)


def _local_succ(graph, sub: SubGame) -> np.ndarray:
    local_of = np.full(graph.num_states, -1, dtype=np.int64)
    local_of[sub.states] = np.arange(sub.size)
    return local_of[sub.succ]


def zero_cost_end_components(graph, sub: SubGame) -> np.ndarray:
    """Local MEC labels of the sub-game using only its zero-cost choices (-1 outside)."""
    return end_components(sub.size, sub.row_start, sub.choice_start, _local_succ(graph, sub),
                          sub.cost == 0)


def _proper_upper_bound(sub: SubGame, x: np.ndarray, proper: np.ndarray, *, epsilon: float,
                        max_iterations: int, deadline: float | None, init: int,
                        certify: bool = True) -> tuple[np.ndarray, int]:
    """An upper bound of the value: the cost of the proper strategy ``proper`` against a
    best response, certified as a pre-fixpoint (see :func:`proper_cost_iteration`).
    Without ``certify``, that cost as plain iteration from below estimates it."""
    states = sub.states
    keep = sub.is_max[np.repeat(np.arange(sub.size), np.diff(sub.row_start))].copy()
    keep[proper[~sub.is_max]] = True
    fixed = restrict_sub(sub, keep)
    delta = epsilon * max(1.0, float(sub.cost.max(initial=0.0)))
    if certify:
        fixed = dataclasses.replace(fixed, cost=fixed.cost + delta)   # every step >= delta
    w = x.copy()
    it = value_iteration(fixed, w, epsilon=epsilon / 10, relative=True,
                         max_iterations=max_iterations, deadline=deadline, init=init).iterations
    if not certify:
        return w, it
    upper = w.copy()
    margin = epsilon
    while it < max_iterations:
        upper[states] = w[states] * (1 + margin) + margin * delta
        check, _ = bellman(fixed, upper)
        if (check <= upper[states]).all():
            return upper, it
        new, _ = bellman(fixed, w)                     # not yet: iterate further, retry
        w[states] = np.maximum(w[states], new)
        it += 1
        margin = min(2 * margin, 1.0)
        if it % 64 == 0:
            _check_time(deadline, it, x, None, init)      # the guess is not yet proven
    return np.where(np.isfinite(x), np.inf, x), it


def proper_cost_iteration(graph, sub: SubGame, x: np.ndarray, proper: np.ndarray, *,
                          epsilon: float, sound: bool, max_iterations: int,
                          deadline: float | None, init: int, inflate: bool = True) -> Iterated:
    """Expected costs by iterating down from the cost of a proper strategy.

    The value counts +inf for plays that never reach acceptance, so the cost minimiser
    must use a *proper* strategy (one that reaches acceptance almost surely). With
    zero-cost end components the least fixpoint of the Bellman operator B can be lower
    than the value (it lets the minimiser idle in a zero-cost cycle for free). But any
    fixpoint w >= value *is* the value: w = B(w) <= B_s(w) for an optimal proper
    minimiser strategy s, and iterating B_s converges to the value from everywhere,
    since against s every counter-strategy reaches acceptance (Bertsekas & Yu,
    "Stochastic shortest path problems under weak conditions", 2016, for one player).
    So ``U <- min(U, B(U))`` from an upper bound converges to the value from above.

    ``proper``: one local choice per minimiser state of a proper strategy s0 (the Prob1
    witnesses). The upper bound: the cost of s0 against a best response with every cost
    raised by delta = epsilon * max cost, certified by ``B'_s0(U) <= U`` for those costs
    (a strictly positive cost per step makes the optimistic guess ``U = w (1 + m)``
    verifiable, as in Hartmanns & Kaminski, "Optimistic value iteration", CAV 2020);
    then B(U) <= B'_s0(U) - delta < U, and all counter-strategies being proper against
    s0, U is above the cost of s0, hence above the value. With ``sound``, the lower
    bound iterates from 0, raised on zero-cost end components (:class:`_EndComponentBound`) when
    ``inflate``, until ``U - L <= 2 epsilon max(1, L)`` at the initial state. Otherwise
    U starts from the plain estimate of the cost of s0 (no delta; B is non-expansive, so
    starting below it by e ends at most e below the value) and iterates until successive
    iterates differ by less than epsilon (relative), like plain value iteration.
    """
    states = sub.states
    upper, it = _proper_upper_bound(sub, x, proper, epsilon=epsilon, certify=sound,
                                    max_iterations=max_iterations, deadline=deadline, init=init)
    lower = x
    inflator = _EndComponentBound(graph, sub, inflate=True) if sound and inflate else None
    start = it

    pos = int(np.searchsorted(states, init))
    watch = states[pos:pos + 1] if pos < len(states) and states[pos] == init else states

    def closed() -> bool:
        """The gap at the initial state, or everywhere if the precomputation decided it."""
        lo, up = lower[watch], upper[watch]
        return bool((up - lo <= 2 * epsilon * np.maximum(1.0, np.abs(lo))).all())

    while it < max_iterations and np.isfinite(upper[states]).all():
        it += 1
        up_new, cv_up = bellman(sub, upper)
        old = upper[states]
        upper[states] = np.minimum(up_new, old)
        if sound:
            low_new, cv_low = bellman(sub, lower)
            lower[states] = np.maximum(lower[states], low_new)
            if inflator is not None:
                inflator(it, cv_up, upper[states], cv_low, lower)
            if closed():
                break
        else:
            diff = np.abs(upper[states] - old) / np.maximum(1.0, np.abs(upper[states]))
            if diff.max(initial=0.0) < epsilon:
                break
        if (it - start) % 64 == 0:
            _check_time(deadline, it, lower, upper if sound else None, init)
    log.info("cost iteration from a proper strategy: %d iterations on %d states%s", it,
             sub.size, f", {inflator.computed} zero-cost MEC decompositions"
             if inflator is not None else "")
    if not sound:
        return Iterated(upper, upper, it, False)
    return Iterated(lower, upper, it, closed())
