"""ADD value iteration for games: plain, and sound two-sided iteration.

One Bellman step (:func:`bellman`) applies the automaton step to the value
once, then per effect group takes the expectation over its outcomes by
cofactoring (a substitution, no T.V' product), adds the group's cost for
expected-cost objectives, masks the choices a player may not take (-inf
before a max, +inf before a min, storm's convention) and keeps a running max
for the maximising player's states and a running min for the other's.

Plain iteration (:func:`value_iteration`) iterates from below by
Gauss-Seidel sweeps (:class:`Sweeps`: chained, batch by batch, like the
qualitative fixpoints) and stops when successive sweeps differ by less than
epsilon everywhere: no error bound (``certified=False``).

Sound iteration runs the explicit engine's algorithms on decision diagrams, so that
the engines agree by construction. Probabilities: interval iteration
(:func:`interval_iteration`; Kelmendi, Kraemer, Kretinsky, Weininger, "Value
Iteration for Simple Stochastic Games", CAV 2018), the lower iterate by sweeps from
below, the upper by the same sweeps from above (:class:`UpperSweeps`), deflated on end
components (:class:`_Deflation`), where the greatest fixpoint is not the value;
on a last level that every play leaves, the upper bound comes from the lower iterate
by the contraction of the ``n``-step game instead (:mod:`.contraction`), a bound the
explicit engine does not use (both certify).
Expected costs: :func:`proper_cost_iteration`, down from the certified cost of a
proper strategy, with the lower bound raised on zero-cost end components
(:class:`_Inflation`).
"""

from __future__ import annotations

from dataclasses import dataclass

import logging
import math
import time

from . import contraction, levels, qualitative
from .context import Context
from .qvalues import INF, affine_classes, bellman, extremum, optimal
from .strategy import restricted_guards
from .transitions import batches_by_shape, interleave, split_connectors

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Undecided:
    """What an iteration solves: the undecided product states ``maybe`` (0/1 ADD), the
    allowed choices ``guards`` per (group index, player), the maximiser, and whether the
    values are expected costs (``reward``). ``stages.Stage`` has these fields and is
    accepted wherever an Undecided is."""

    maybe: object
    guards: dict
    maxer: int
    reward: bool


class Sweeps:
    """Gauss-Seidel sweeps of the lower iteration (values ascend from a sub-fixpoint).

    A sweep applies the maximiser's groups batch by batch, as the chained
    qualitative fixpoints do (``qualitative._batches``: reverse group order,
    batched by the variables they change, the widest batch -- the moves --
    first and after every other batch), each as a running maximum ``v := max(v, Q_b)``
    on the maximiser's maybe states, and after every batch updates the
    minimiser's maybe states in full (``min`` over all its choices: a
    minimum cannot be taken piecewise from below). One sweep then follows a
    whole plan backwards instead of one step of it.

    Soundness: from ``v <= B(v)`` (``v0`` is 0 or 1 on Prob1, below the value)
    every update sets a state to a value ``<= B(v')(s)`` for the current
    ``v' >= v``, so iterates stay sub-fixpoints below the least fixpoint, and
    a sweep is at least one Jacobi step (each state sees all its choices
    computed from values ``>= v``): the sweeps converge to the value at
    least as fast as ``v := B(v)``.

    Why: the Jacobi iterates ``B^k(v0)`` are "reach within k steps" values,
    which depend on the whole configuration until k passes the plan length,
    so on long plans (pickplace-lost) the value ADD grows far beyond its
    converged size for as many iterations as the plan is long. A chained sweep
    follows the plan backwards, passes that phase in a few sweeps and keeps
    the ADD small; Gauss-Seidel by player (``"gauss-seidel"``: one batch of
    all the maximiser's groups) lies between the two. Sweeps stay chained to
    the end: switching to Gauss-Seidel once the ADD is stable regrows it.
    The minimiser is updated after every batch: updating it less often saves
    no sweeps. Where a chained sweep costs many Jacobi steps and the large
    phase is short, Jacobi steps win (:data:`MAX_CHAIN_COST`).

    A chained sweep ends with :data:`LOOP_PASSES` passes of the connectors and the
    minimiser (while they change the iterate): the shortest cycle of the game, a move
    answered by the opponent. A persistent opponent keeps the play in such a cycle
    (pick-and-place: the human holds an object and goes on, quitting with 5% at each
    step), and there the iterate gains one step of the cycle's geometric tail per
    pass; inside the chain only every other batch is a move. A pass costs two of the
    chain's updates, and the tail takes fewer sweeps.
    """

    def __init__(self, ctx: Context, sub: Undecided, mode: str = "chained",
                 delta: float = 0.0):
        if mode not in SWEEPS:
            raise ValueError(f"unknown sweep mode {mode!r}: one of {', '.join(SWEEPS)}")
        maybe, guards, maxer, reward = sub.maybe, sub.guards, sub.maxer, sub.reward
        self.ctx = ctx
        self.maybe = maybe
        self.guards = guards
        self.reward = reward
        self.maxer = maxer
        self.mode = mode
        self.delta = delta      # every cost raised by it (proper_upper_bound)
        self.region = {p: maybe & ctx.turn_is(p) for p in (0, 1)}
        self.groups = {p: [(g, guards[(g.index, p)]) for g in reversed(ctx.groups)
                           if (g.index, p) in guards] for p in (0, 1)}
        connectors, others = split_connectors(
            batches_by_shape(self.groups[maxer], lambda it: it[0]))
        flat = [self.groups[maxer]]
        # the connectors also open the sweep, so that moves come before and after every
        # other batch: a value that a batch raises reaches the moves in the same sweep
        chain = connectors + interleave(others, connectors) if connectors else others
        if mode == "chained":
            n_min = len(self.groups[1 - maxer])
            cost = sum(len(b) + n_min for b in chain) / max(1, len(flat[0]) + n_min)
            if cost > MAX_CHAIN_COST:
                log.info("value iteration: a chained sweep would cost %.0f Jacobi steps (%d "
                         "batches); Gauss-Seidel by player instead", cost, len(chain))
                self.mode = mode = "gauss-seidel"
        # [[]]: a maximiser without choices still gets the minimiser's updates
        self.batches = (chain if mode == "chained" else flat) or [[]]
        self.batch_classes = [affine_classes(b) for b in self.batches]
        #: the connectors' classes, passed again at the end of a chained sweep (or None)
        self.loop_classes = (affine_classes([it for b in connectors for it in b])
                             if mode == "chained" and connectors else None)
        #: None, or k: approximate sweeps on the grid 2**-k (set by :func:`value_iteration`)
        self.grid: int | None = None
        #: sweeps round value ADDs of at least this many nodes (:func:`next_round_min`)
        self.round_min = ROUND_MIN_NODES
        #: how many sweeps to come round after every batch, not only at their end
        self.batch_rounding = 0
        self.min_classes = affine_classes(self.groups[1 - maxer])

    def _max(self, v, classes):
        m = self.ctx.m
        u = self.ctx.step.back(v)
        acc = extremum(m, classes, u, self.reward, True, acc=v, delta=self.delta)
        return m.ite(self.region[self.maxer], acc, v)

    def _min(self, v):
        m = self.ctx.m
        u = self.ctx.step.back(v)
        acc = extremum(m, self.min_classes, u, self.reward, False, delta=self.delta)
        if acc is None:
            return v
        return m.ite(self.region[1 - self.maxer], acc, v)

    def _rounded(self, old, new):
        """``new`` rounded down to the grid (if any) when it is large, never below ``old``;
        ``new`` itself where the rounding would hide every change (the grid is then too
        coarse for the changes, and :func:`refine_grid` refines it from this change)."""
        if self.grid is None:
            return new
        n = new.node_count()
        if n < self.round_min:
            return new
        out = old.max(new.round_down(self.grid))
        if out == old and new != old:
            return new
        self.round_min = next_round_min(n, out.node_count(), self.round_min)
        return out

    def __call__(self, v):
        """One sweep (see the class docstring); with :attr:`grid` set (never for Jacobi
        steps), an approximate one: its result rounded down to multiples of ``2**-grid``,
        and not below its start (:func:`value_iteration`). Rounding once per sweep, not
        after every batch: per batch, the ADDs are no smaller and the extra operations
        cost; except in the first :attr:`batch_rounding` sweeps (:func:`_level_sweeps`)."""
        if self.mode == "jacobi":
            return self.ctx.m.ite(self.maybe, bellman(self.ctx, v, self.guards, self.maxer,
                                                      self.reward, self.delta), v)
        start = v
        per_batch = self.batch_rounding > 0 and self.grid is not None
        self.batch_rounding = max(0, self.batch_rounding - 1)
        # a batch's result is rounded where it has grown past BATCH_GROWTH times the start
        big = max(ROUND_MIN_NODES, BATCH_GROWTH * start.node_count()) if per_batch else 0
        for classes in self.batch_classes:
            new = self._min(self._max(v, classes))
            if per_batch and new != v and new.node_count() >= big:
                rounded = start.max(new.round_down(self.grid))
                # where the rounding hides the batch's whole change, the change stays
                new = new if rounded == v else rounded
            v = new
        if self.loop_classes is not None:
            for _ in range(LOOP_PASSES):
                nv = self._min(self._max(v, self.loop_classes))
                if nv == v:
                    break
                v = nv
        return self._rounded(start, v)


SWEEPS = ("chained", "gauss-seidel", "jacobi")
#: in the first sweeps of a later level (:attr:`Sweeps.batch_rounding`), a batch's result
#: is rounded once it has this many times the sweep start's nodes: where the values only
#: gain digits (tic-tac-toe, whose levels are left in one step), rounding them delays the
#: level's convergence and saves nothing
BATCH_GROWTH = 2
#: passes of the connectors and the minimiser that end a chained sweep (:class:`Sweeps`):
#: a handful, since past the cycle's tail the other batches must move the values again
LOOP_PASSES = 6
#: a chained sweep costing more Jacobi steps than this (group evaluations, the
#: minimiser's counted after every batch) falls back to Gauss-Seidel by player: on
#: pick-and-place a chained sweep costs a handful of steps, on tic-tac-toe (a batch
#: per cell) hundreds, and there chaining costs far more than it saves
MAX_CHAIN_COST = 16


#: approximate sweeps keep the grid at most 2**-GRID_BELOW_CHANGE times the last sweep's
#: change (:func:`value_iteration`); and stop rounding once the grid is finer than 2**-GRID_MAX
GRID_BELOW_CHANGE = 7
GRID_MAX = 60
#: ... and round only value ADDs of at least this many nodes, at first
ROUND_MIN_NODES = 2_000
#: a rounding that leaves more than this share of the nodes did not pay
ROUND_GAIN = 0.9


def next_round_min(before: int, after: int, current: int) -> int:
    """The size from which to round next, after rounding shrank ``before`` nodes to
    ``after``: unchanged if rounding paid, else twice ``before`` (the values' digits are
    already coarse: round again only once the ADD has grown)."""
    return current if after <= ROUND_GAIN * before else 2 * before


def refine_grid(ctx, sweep: Sweeps, old, new) -> None:
    """Set ``sweep.grid`` to the coarsest ``k`` (never coarser than before) with
    ``2**-k <= 2**-GRID_BELOW_CHANGE * max |new - old|``."""
    change = (new - old).max(old - new)
    k = GRID_BELOW_CHANGE if sweep.grid is None else sweep.grid
    while k <= GRID_MAX and change.gt(2.0 ** (GRID_BELOW_CHANGE - k)) == ctx.enc.zero:
        k += 1
    sweep.grid = k if k <= GRID_MAX else None


def value_iteration(ctx: Context, sub: Undecided, v, eps: float, max_iterations: int, *,
                    log_every: int = 50, sweeps: "str | Sweeps" = "chained",
                    approximate: bool = True):
    """Iterate ``v := sweep(v)`` on ``sub.maybe`` until successive iterates differ by < eps
    (:class:`Sweeps`, or a mode name; ``v`` must be a sub-fixpoint, as every caller's
    start is).

    ``approximate``: after the first sweep, sweeps round values down to a grid
    ``2**-k`` at most 1/128 of the last sweep's largest change, refined as the changes
    shrink (:attr:`Sweeps.grid`; in the spirit of APRICODD, St-Aubin, Hoey and Boutilier,
    NIPS 2000, which merges an ADD's leaves within a tolerance, but rounding down: an
    iterate stays below the least fixpoint, because every update is at most ``B`` of
    values below it, and ascends, because each update keeps the larger of old and new).
    While the values still move by 1e-2, digits at 1e-12 only tell apart states whose
    values will be equal, and they make the ADD large: rounding keeps the peak near
    the converged size in as many sweeps, and both iterates stay below the value. The
    grid stays below 2**-7 times the last change, so the stopping rule (a change below
    eps) is decided by the values, not by the rounding. Only value ADDs of at least
    :data:`ROUND_MIN_NODES` nodes are rounded (on small ones rounding costs more than it
    saves), and where a rounding does not shrink the ADD (:data:`ROUND_GAIN`), the
    values' digits are already coarse: sweeps round again only once the ADD has doubled
    (:func:`next_round_min`). Rounding is done once per sweep (:class:`Sweeps`), and not for Jacobi
    steps (strategy checks, sound iteration): there a step is a fraction of a sweep,
    and the rounding's intermediate ADDs bring garbage collections, which empty CUDD's
    cache.
    """
    sweep = sweeps if isinstance(sweeps, Sweeps) else Sweeps(ctx, sub, sweeps)
    it = 0
    t0 = time.perf_counter()
    while it < max_iterations:
        it += 1
        ctx.check_time("iterate", {"lower": ctx.value_at_initial(v), "iterations": it})
        new = sweep(v)
        if it % log_every == 0:
            log.info("iteration %d: value ADD %d nodes, %.3f s", it, new.node_count(),
                     time.perf_counter() - t0)
        if new.equal_sup_norm(v, eps):
            return new, it, True
        if approximate and sweep.mode != "jacobi":
            refine_grid(ctx, sweep, v, new)
        v = new
    return v, it, False


# ---------------------------------------------------------------- interval iteration

UPPER_MIN_EVERY_BATCH = False


class UpperSweeps:
    """Chained sweeps from above: the upper iterate of :func:`interval_iteration`.

    The batches of the lower :class:`Sweeps`, but a maximum cannot be taken piecewise
    from above, so every batch has its masked Q-value ``Q_b`` (the maximum over its
    choices, -inf where it has none), all computed from the sweep's start and each
    recomputed from the current iterate when its turn comes, and the maximiser's states
    take ``min(u, max_b Q_b)``. Each ``Q_b`` was computed from an iterate above the
    value, so it is above the batch's Q-value at the value, and their maximum above the
    value: the iterate stays an upper bound. The minimiser's states take the minimum
    over all their choices, as in the lower sweeps. The ``Q_b`` do not outlive the
    sweep: between the (less frequent) upper sweeps, keeping a dozen of them alive
    slows every lower sweep more than recomputing them costs.
    """

    def __init__(self, lower: Sweeps):
        self.s = lower
        self.round_min = ROUND_MIN_NODES

    def _batch_q(self, classes, u):
        s = self.s
        return extremum(s.ctx.m, classes, s.ctx.step.back(u), s.reward, True, delta=s.delta)

    def __call__(self, u):
        s = self.s
        m = s.ctx.m
        if s.mode == "jacobi":
            return m.ite(s.maybe, bellman(s.ctx, u, s.guards, s.maxer, s.reward,
                                          s.delta).min(u), u)
        qs = {id(b): self._batch_q(classes, u)
              for b, classes in zip(s.batches, s.batch_classes) if classes}
        region = s.region[s.maxer]
        start = u
        for b, classes in zip(s.batches, s.batch_classes):
            if classes:
                qs[id(b)] = self._batch_q(classes, u)
                best = None
                for q in qs.values():
                    best = q if best is None else best.max(q)
                u = m.ite(region, best.min(u).max(0.0), u)
            if UPPER_MIN_EVERY_BATCH:
                u = s._min(u).min(u)
        if not UPPER_MIN_EVERY_BATCH:
            u = s._min(u).min(u)
        n = u.node_count()
        if s.grid is None or n < self.round_min:
            return u
        out = start.min(-((-u).round_down(s.grid)))      # rounded up, as the lower down
        self.round_min = next_round_min(n, out.node_count(), self.round_min)
        return out


class _EndComponentBound:
    """What :class:`_Deflation` and :class:`_Inflation` share: the end-component region
    ``z``, its exits and staying choices, recomputed from the bound that decides the
    opponent's optimal choices at iterations 1, 2, 4, 8, ... (they settle)."""

    def __init__(self, ctx: Context, sub: Undecided, tol: float = 1e-9):
        self.ctx, self.tol = ctx, tol
        self.guards, self.maxer, self.maybe = sub.guards, sub.maxer, sub.maybe
        self.next = 1
        self.z = ctx.enc.zero
        self.exits: list = []
        self.stay: list = []

    def _refresh(self, bound, it: int) -> None:
        if it >= self.next:
            self._recompute(bound)
            self.next = 2 * it

    def _recompute(self, bound) -> None:
        raise NotImplementedError


class _Deflation(_EndComponentBound):
    """Lower the upper bound on end components (Kelmendi, Kraemer, Kretinsky, Weininger,
    "Value Iteration for Simple Stochastic Games", CAV 2018).

    Restrict the minimiser to its choices that are optimal for the lower bound; let ``Z``
    be the states that can stay among the maybe states forever under that restriction
    (:func:`qualitative.staying_region`). From a state of ``Z`` the minimiser can keep the
    play in ``Z`` (a staying choice in every state), where the target is never reached,
    until the maximiser takes an *exit* (a choice with an outcome outside ``Z``); so the
    state is worth at most the best exit the maximiser can reach inside ``Z`` against the
    minimiser's best staying strategy, or 0. That bound is a least fixpoint: ``b`` is the
    exits' Q-value (from the upper bound) where they are, and grows by ``b(s) :=
    max(b(s), max over outcomes b(s'))`` over the maximiser's staying choices, ``b(s) :=
    min over its staying choices of the max over outcomes`` for the minimiser. Sound
    for any restriction; the optimal one makes it converge. ``Z`` is recomputed at
    iterations 1, 2, 4, 8, ... (the optimal choices settle). The dual of
    :class:`_Inflation`.
    """

    def _recompute(self, lower):
        ctx = self.ctx
        opt = optimal(ctx, lower, self.guards, self.maxer, False, self.tol)
        restricted = {k: (a if k[1] == self.maxer else opt[k]) for k, a in self.guards.items()}
        restricted = {k: a for k, a in restricted.items() if a != ctx.enc.zero}
        choices = [(ctx.groups[gi], a) for (gi, _), a in restricted.items()]
        self.z = z = qualitative.staying_region(ctx, choices, self.maybe)
        uz = ctx.step.back(z)
        self.exits, self.stay = [], []
        for (gi, p), a in restricted.items():
            g = ctx.groups[gi]
            inside = z & g.all(uz)
            if (a & inside) != ctx.enc.zero:
                self.stay.append((g, a & inside, p))
            if p == self.maxer:
                ex = a & z & ~inside
                if ex != ctx.enc.zero:
                    self.exits.append((g, ex))

    @staticmethod
    def _best_outcome(g, ub, cache: dict):
        """The largest value of ``ub`` over ``g``'s outcomes; ``cache`` keeps each shared
        successor function's cofactor (``Effect.key``: a failure outcome that only passes
        the turn is the same in most groups) for one ``ub``."""
        succ = None
        for _, eff in g.outcomes:
            k = eff.key
            if k is None:
                t = eff.pre(ub)
            elif (t := cache.get(k)) is None:
                t = cache[k] = eff.pre(ub)
            succ = t if succ is None else succ.max(t)
        return succ

    def __call__(self, lower, upper, it: int):
        ctx, m = self.ctx, self.ctx.m
        self._refresh(lower, it)
        if self.z == ctx.enc.zero:
            return upper
        ninf, inf = m.const(-INF), m.const(INF)
        b = ninf
        if self.exits:
            b = extremum(m, affine_classes(self.exits), ctx.step.back(upper), False, True)
        b = m.ite(self.z, b, ninf)
        zmax = self.z & ctx.turn_is(self.maxer)
        zmin = self.z & ~zmax
        maxers = [(g, a) for g, a, p in self.stay if p == self.maxer]
        miners = [(g, a) for g, a, p in self.stay if p != self.maxer]
        # Gauss-Seidel by player: the minimiser's half-step reads the maximiser's new
        # values (from below, every iterate stays below the least fixpoint)
        while True:
            nb = b
            if maxers:
                up, ub, cache = b, ctx.step.back(b), {}
                for g, a in maxers:
                    up = up.max(m.ite(a, self._best_outcome(g, ub, cache), ninf))
                nb = m.ite(zmax, up, b)
            if miners:
                ub, cache = ctx.step.back(nb), {}
                down = None
                for g, a in miners:
                    t = m.ite(a, self._best_outcome(g, ub, cache), inf)
                    down = t if down is None else down.min(t)
                nb = m.ite(zmin, down, nb)
            if nb == b:
                break
            b = nb
        return m.ite(self.z, upper.min(b.max(0.0)), upper)


#: :func:`interval_iteration` deflates after the first sweeps and then after every
#: DEFLATE_EVERY-th: deflation is sound at any frequency, and deflating every few
#: sweeps needs as many sweeps as deflating every one (pickplace-lost), at a fraction
#: of its cost
DEFLATE_EVERY = 4
#: ... its spacing doubling while a deflation lowers the bound at s0 by at most
#: eps / DEFLATE_IDLE (the sweeps alone bring it down; deflation is sound at any schedule)
DEFLATE_IDLE = 16
#: ... and sweeps the upper bound at least every UPPER_EVERY-th sweep
UPPER_EVERY = 4


def _level(sub: Undecided, part) -> Undecided:
    return Undecided(part, sub.guards, sub.maxer, sub.reward)


def levelled_value_iteration(ctx: Context, sub: Undecided, v, eps: float,
                             max_iterations: int, sweeps: str = "chained"):
    """:func:`value_iteration` level by level (:func:`levels.levels`, deepest first, each
    from the values of the deeper ones). Returns ``(v, iterations, converged)``: a deeper
    level that does not converge has spent every iteration, and the last one gets none."""
    v, it, sweep = deeper_levels_first(ctx, sub, v, eps, max_iterations, sweeps)
    v, n, ok = value_iteration(ctx, _level(sub, sweep.maybe), v, eps, max_iterations - it,
                               sweeps=sweep)
    return v, it + n, ok


def deeper_levels_first(ctx: Context, sub: Undecided, v, eps: float, max_iterations: int,
                        mode: str = "chained"):
    """Plain iteration of every level of ``sub`` but the initial state's (the last), from
    ``v``: ``(v, iterations, the last level's sweeps)``, for a caller that sweeps the last
    level itself (``auto``'s probe). Probabilities only: costs keep one level."""
    parts = [sub.maybe] if sub.reward else levels.levels(ctx, sub.maybe, sub.guards)
    it = 0
    for k, part in enumerate(parts[:-1]):
        v, n, _ = value_iteration(ctx, _level(sub, part), v, eps, max_iterations - it,
                                  sweeps=_level_sweeps(ctx, _level(sub, part), mode, k))
        it += n
    return v, it, _level_sweeps(ctx, _level(sub, parts[-1]), mode, len(parts) - 1)


def _level_sweeps(ctx: Context, sub: Undecided, mode: str, k: int) -> Sweeps:
    """The sweeps of the ``k``-th level: after the first, on the grid ``2**-GRID_BELOW_CHANGE``
    from the start (the first change of a probability is at most 1), rounded after every
    batch in the first :data:`LEVEL_BATCH_ROUNDING` sweeps: the deeper levels' converged
    values carry all their digits, and the first sweeps' ADDs would hold every mixture
    of them."""
    sweep = Sweeps(ctx, sub, mode)
    if k and sweep.mode != "jacobi":
        sweep.grid = GRID_BELOW_CHANGE
        sweep.batch_rounding = LEVEL_BATCH_ROUNDING
    return sweep


#: the first sweeps of a level after the first round after every batch: from 0 they
#: mix the deeper levels' values batch after batch, and unrounded the chain's ADDs grow
#: to 20 times the sweep's rounded result (pickplace-lost 6x10: 83,671 nodes with
#: 4,758 values inside the first sweep, 4,064 nodes at its end)
LEVEL_BATCH_ROUNDING = 3


def interval_iteration(ctx: Context, sub: Undecided, v, eps: float, max_iterations: int,
                       cap: float, sweeps: str = "chained"):
    """Sound bounds for probabilities: the lower iterate ascends from ``v`` by
    :class:`Sweeps`, the upper descends from ``cap`` by :class:`UpperSweeps` with
    :class:`_Deflation`, until they are at most ``2 eps`` apart at the initial state (their
    midpoint is then within ``eps`` of the value). Both
    are rounded to the grid of approximate sweeps (:func:`value_iteration`), the lower
    down and the upper up, so both stay bounds.

    Level by level (:func:`levels.levels`): each closed level but the initial state's
    (the last) is iterated until its bounds are at most ``eps`` apart on all its states
    (:func:`_close_level`), its values then fixed; the initial state's level goes on
    until the gap at the initial state is ``2 eps``. Every level's iterates are bounds
    whatever the deeper levels' gaps (they are bounds too), so the certificate is the
    final gap alone. Where every play leaves the initial state's level
    (:func:`contraction.exit_bound`), it is solved by :func:`_contracting` instead, and
    the deeper levels are closed to ``eps * CLOSE_SHARE``. The explicit engine runs the
    two-sided algorithm on one level (``explicit.iteration.interval_iteration``). Returns ``(lower, upper, iterations,
    certified)``."""
    m = ctx.m
    parts = levels.levels(ctx, sub.maybe, sub.guards)
    lower, upper = v, m.ite(sub.maybe, m.const(cap), v)
    last = _level(sub, parts[-1])
    steps, q = contraction.exit_bound(ctx, last.maybe, last.guards)
    # the contraction bound of the last level carries the deeper levels' gaps whole
    close = eps * CLOSE_SHARE if q > 0 else eps
    done = 0
    for k, part in enumerate(parts[:-1]):
        lower, upper, n = _close_level(ctx, _level(sub, part), lower, upper, close,
                                       max_iterations - done,
                                       _level_sweeps(ctx, _level(sub, part), sweeps, k))
        done += n
    sweep = _level_sweeps(ctx, last, sweeps, len(parts) - 1)
    if q > 0:
        lower, upper, n, cert = _contracting(ctx, last, lower, upper, eps,
                                             max_iterations - done, sweep, steps, q)
        done += n
        if cert is not None:
            return lower, upper, done, cert
    lower, upper, n, cert = _interval(ctx, last, lower, upper, eps, max_iterations - done,
                                      sweep)
    return lower, upper, done + n, cert


#: where the last level contracts (:func:`_contracting`), the deeper levels are closed
#: to this share of epsilon: their gap passes whole into the last level's bound
CLOSE_SHARE = 0.25


def _verdict(ctx: Context, lower, upper, eps: float, it: int, max_iterations: int,
             what: str):
    """The bounds at the initial state after ``it`` sweeps and whether the iteration
    ends: True (certified: at most ``2 eps`` apart), False (no iterations left), or None
    (go on: the time limit is checked, with these bounds as the partial result)."""
    lo, up = ctx.value_at_initial(lower), ctx.value_at_initial(upper)
    if up - lo <= 2 * eps:
        log.info("%s: %d sweeps, gap %.3g", what, it, up - lo)
        return lo, up, True
    if it >= max_iterations:
        return lo, up, False
    ctx.check_time("iterate", {"lower": lo, "upper": up, "iterations": it + 1})
    return lo, up, None


def _contracting(ctx: Context, sub: Undecided, lower, upper, eps: float,
                 max_iterations: int, sweep: Sweeps, steps: int, q: float):
    """The initial state's level where every play leaves it (``steps``, ``q``:
    :func:`contraction.exit_bound`): lower sweeps only, and the contraction bound
    (:func:`contraction.contraction_upper`) once the lower iterate's change is small
    enough for it to certify, again each time the change has shrunk fourfold. Returns
    ``(lower, upper, iterations, certified)``, ``certified`` None where the bound stops
    improving (the deeper levels' gaps dominate it, or the lower iterate is stationary):
    :func:`_interval` then goes on from both bounds."""
    m = ctx.m
    factor = (1.0 - q) / q
    it = 0
    # the lower iterate's change at which to try the bound (q = 1: at once)
    due = 4 * eps / factor if factor > 0 else math.inf
    last_d = None
    while True:
        _, _, verdict = _verdict(ctx, lower, upper, eps, it, max_iterations,
                                 "contraction bound")
        if verdict is not None:
            return lower, upper, it, verdict
        it += 1
        new_lower = sweep(lower)
        change = max(m.ite(sub.maybe, new_lower - lower, m.const(0.0)).leaves())
        if sweep.mode != "jacobi":
            refine_grid(ctx, sweep, lower, new_lower)
        lower = new_lower
        if change > due:
            continue
        upper, d = contraction.contraction_upper(ctx, sub.maybe, sub.guards, sub.maxer,
                                                 lower, upper, steps, q)
        log.info("contraction bound after %d sweeps: change %.3g, D %.3g, bounds at s0 "
                 "[%.9f, %.9f]", it, change, d, ctx.value_at_initial(lower),
                 ctx.value_at_initial(upper))
        if change == 0.0 or (last_d is not None and d > last_d / 2):
            if ctx.value_at_initial(upper) - ctx.value_at_initial(lower) > 2 * eps:
                log.info("contraction bound: stops improving; interval iteration goes on")
                return lower, upper, it, None
        last_d = d
        due = change / 4


def _close_level(ctx: Context, sub: Undecided, lower, upper, eps: float,
                 max_iterations: int, sweep: Sweeps):
    """Interval iteration on a closed level that does not hold the initial state: both
    bounds swept and the upper deflated every time (where the maximiser can idle, as the
    robot alone once the human has stopped, one end component holds the whole level and
    only deflation brings the upper bound down, by one exit's step at a time), until they
    are at most ``eps`` apart on all its states or stationary (the initial state's level
    decides the certificate). Returns ``(lower, upper, iterations)``."""
    m, zero = ctx.m, ctx.enc.zero
    down = UpperSweeps(sweep)
    deflate = _Deflation(ctx, sub)
    it = 0
    while it < max_iterations:
        if m.ite(sub.maybe, upper - lower, 0.0).gt(eps) == zero:
            break
        it += 1
        ctx.check_time("iterate", {"iterations": it})
        new_lower = sweep(lower)
        new_upper = deflate(new_lower, down(upper), it)
        if new_lower == lower and new_upper == upper:
            if sweep.grid is not None:
                sweep.grid = None           # the grid may hold the upper bound up: exact
            elif it > deflate.next // 2:
                log.info("interval iteration: a level's bounds are stationary")
                break
            continue
        if sweep.mode != "jacobi":
            refine_grid(ctx, sweep, lower, new_lower)
        lower, upper = new_lower, new_upper
    log.info("interval iteration: a closed level in %d sweeps", it)
    return lower, upper, it


def _interval(ctx: Context, sub: Undecided, lower, upper, eps: float, max_iterations: int,
              sweep: Sweeps):
    """:func:`interval_iteration` on the initial state's level, from ``lower`` and
    ``upper``, by ``sweep``."""
    down = UpperSweeps(sweep)
    deflate = _Deflation(ctx, sub)
    it = 0
    moved = [1.0, 1.0]        # the last change of the lower and of the upper bound at s0
    every = due = DEFLATE_EVERY   # deflation's schedule: at ``due``, then ``every`` on
    while True:
        lo, up, verdict = _verdict(ctx, lower, upper, eps, it, max_iterations,
                                   "interval iteration")
        if verdict is not None:
            return lower, upper, it, verdict
        it += 1
        new_lower = sweep(lower)
        # the upper bound's sweep and deflation each cost about as much as the lower sweep:
        # it is swept while it moves at least as much as the lower bound, and every
        # UPPER_EVERY-th sweep regardless; deflated at first, then on a schedule whose
        # spacing doubles while deflating does not lower it at s0, and whenever its sweep
        # left it where it was at s0 (only deflation can move it then)
        new_upper = upper
        if it <= DEFLATE_EVERY or moved[1] >= moved[0] or it % UPPER_EVERY == 0:
            new_upper = down(upper)
            swept = ctx.value_at_initial(new_upper)
            stuck = swept >= up
            if it < DEFLATE_EVERY or it >= due or stuck:
                new_upper = deflate(new_lower, new_upper, it)
                if it >= due:
                    idle = swept - ctx.value_at_initial(new_upper) <= eps / DEFLATE_IDLE
                    every = 2 * every if idle else DEFLATE_EVERY
                    due = it + every
                if stuck and new_lower == lower and new_upper == upper \
                        and it > deflate.next // 2:
                    log.info("interval iteration: bounds stationary at [%g, %g]; "
                             "not certified", lo, up)
                    return lower, upper, it, False
        if sweep.mode != "jacobi":
            refine_grid(ctx, sweep, lower, new_lower)
        moved = [ctx.value_at_initial(new_lower) - lo,
                 up - ctx.value_at_initial(new_upper) if new_upper is not upper else moved[1]]
        lower, upper = new_lower, new_upper


# ---------------------------------------------------------------- zero-cost end components

def proper_upper_bound(ctx: Context, sub: Undecided, proper, eps: float, max_iterations: int,
                       sweeps: str = "chained", start=None):
    """A certified upper bound of the expected cost: the cost of the reacher's proper
    strategy ``proper`` (choice ADD, 1 + group index) against a best response.

    As the explicit engine (``explicit.iteration._proper_upper_bound``): every cost
    is raised by ``delta = eps * max cost`` so that a guess above the fixed
    game's value is a strict pre-fixpoint everywhere; ``U = w (1 + m) + m delta``
    from the plain iterate ``w`` is accepted once ``B'(U) <= U`` for the fixed game
    B' with the raised costs, and then ``U >= value of proper >= value``, and
    ``B(U) <= B'(U) <= U`` for the whole game (the reacher minimises over more
    choices, at lower costs). ``w`` ascends by :class:`Sweeps` of the fixed game from
    ``start`` (0 by default; any values below the value of the whole game).
    Returns ``(U, iterations, certified)``; when the check keeps failing, the last
    guess, uncertified.
    """
    m, zero = ctx.m, ctx.enc.zero
    maybe, maxer = sub.maybe, sub.maxer
    fixed = restricted_guards(ctx, sub.guards, 1 - maxer, proper)
    delta = eps * max([1.0] + [g.cost for g in ctx.groups])
    fixed_sub = Undecided(maybe, fixed, maxer, True)
    sweep = Sweeps(ctx, fixed_sub, sweeps, delta=delta)

    def step(x):
        return m.ite(maybe, bellman(ctx, x, fixed, maxer, True, delta), x)

    w, it, _ = value_iteration(ctx, fixed_sub, zero * 1.0 if start is None else start,
                               eps / 10, max_iterations, sweeps=sweep, approximate=False)
    # The check holds once B'(w) - w <= margin * (cost + delta) / (1 + margin) everywhere,
    # so on zero-cost choices w must be close to its fixpoint: sweeps bring it there
    # faster than a wider margin, which loosens the bound; the margin doubles only after
    # every PROPER_RETRIES failed checks.
    margin = eps
    upper = w
    failed = 0
    while it < max_iterations:
        upper = m.ite(maybe, w * (1.0 + margin) + margin * delta, w)
        if step(upper).gt(upper) == zero:
            log.info("proper strategy's cost certified as an upper bound after %d sweeps", it)
            return upper, it, True
        it += 1
        ctx.check_time("iterate", {"iterations": it})
        w = sweep(w)
        failed += 1
        if failed % PROPER_RETRIES == 0:
            margin = min(2.0 * margin, 1.0)
    return upper, it, False


PROPER_RETRIES = 8


class _Inflation(_EndComponentBound):
    """Raise the lower bound on zero-cost end components (the dual of deflation).

    Restrict the cost maximiser to its zero-cost choices that are optimal for the
    upper bound; in the zero-cost end components ``Z`` of that restriction
    (:func:`qualitative.zero_cost_end_components`) the maximiser can keep the play
    forever, which costs the minimiser +inf, so the minimiser must leave ``Z`` by an
    *exit* (one of its choices that costs or has an outcome outside ``Z``), and a
    state of ``Z`` is worth at least the cheapest exit it can reach inside ``Z``.
    That bound is a min-propagation fixpoint: ``b`` is the exits' Q-value (from the
    lower bound) where they are, then ``b(s) := min(b(s), b(s'))`` over the staying
    choices' outcomes ``s'``, until stable. Sound whoever steers inside ``Z`` (the
    explicit engine bounds each maximal end component by its own exits instead).
    Where this bound stays below the value, both bounds become stationary and
    :func:`proper_cost_iteration` reports them uncertified. ``Z`` and the optimal
    choices (within ``tol`` of ``B(upper)``) are recomputed at iterations 1, 2, 4,
    8, ... (the optimal choices settle).
    """

    def _recompute(self, upper):
        ctx = self.ctx
        # the maximiser's optimal choices: within tol of B(upper) (upper is no fixpoint)
        opt = optimal(ctx, upper, self.guards, self.maxer, True, self.tol)
        restricted = {}
        for (gi, p), a in self.guards.items():
            if p == self.maxer:
                if ctx.groups[gi].cost != 0:
                    continue
                a = opt[(gi, p)]
            restricted[(gi, p)] = a
        self.z = z = qualitative.zero_cost_end_components(ctx, restricted, self.maybe)
        uz = ctx.step.back(z)
        self.exits, self.stay = [], []
        for (gi, p), a in restricted.items():
            g = ctx.groups[gi]
            inside = z & g.all(uz) if g.cost == 0 else ctx.enc.zero
            if inside != ctx.enc.zero and (a & inside) != ctx.enc.zero:
                self.stay.append((g, a & inside))
            if p != self.maxer:
                ex = a & z & ~inside
                if ex != ctx.enc.zero:
                    self.exits.append((g, ex))

    def __call__(self, lower, upper, it: int):
        m = self.ctx.m
        self._refresh(upper, it)
        if self.z == self.ctx.enc.zero or not self.exits:
            return lower
        u = self.ctx.step.back(lower)
        b = extremum(m, affine_classes(self.exits), u, True, False)
        inf = m.const(INF)
        b = m.ite(self.z, b, inf)
        while True:
            ub = self.ctx.step.back(b)
            nb = b
            for g, a in self.stay:
                succ = None
                for _, eff in g.outcomes:
                    t = eff.pre(ub)
                    succ = t if succ is None else succ.min(t)
                nb = nb.min(m.ite(a, succ, inf))
            if nb == b:
                break
            b = nb
        return m.ite(self.z, lower.max(b.min(upper)), lower)


def proper_cost_iteration(ctx: Context, sub: Undecided, lower, proper, eps: float,
                          sound: bool, max_iterations: int, sweeps: str = "chained"):
    """Expected costs: iterate down from a proper strategy's cost (the explicit engine's
    algorithm, ``explicit.iteration.proper_cost_iteration``).

    A play that never accepts costs +inf, so the cost minimiser (the reacher) must
    reach acceptance almost surely; with zero-cost end components the least
    fixpoint, which iteration from below approaches, lets it idle there for free.
    Every fixpoint above the value is the value (``explicit.iteration.
    proper_cost_iteration`` gives the argument, after Bertsekas and Yu), so the
    upper iterate descends to it from :func:`proper_upper_bound` by
    :class:`UpperSweeps`. Plain: until successive iterates differ by < eps
    (``lower == upper``, uncertified). Sound: ``lower`` (from below, a sub-fixpoint)
    rises by :class:`Sweeps` and :class:`_Inflation`; certified once ``upper - lower
    <= 2 eps max(1, lower)`` at the initial state. Returns ``(lower, upper,
    iterations, certified)``.
    """
    upper, it, ok = proper_upper_bound(ctx, sub, proper, eps, max_iterations, sweeps,
                                       start=lower)
    sweep = Sweeps(ctx, sub, sweeps)
    down = UpperSweeps(sweep)
    if not sound:
        while it < max_iterations:
            it += 1
            ctx.check_time("iterate", {"upper": ctx.value_at_initial(upper), "iterations": it})
            new = down(upper)
            if new.equal_sup_norm(upper, eps):
                return new, new, it, False
            upper = new
        return upper, upper, it, False
    inflate = _Inflation(ctx, sub)
    while True:
        lo, up = ctx.value_at_initial(lower), ctx.value_at_initial(upper)
        if ok and up - lo <= 2 * eps * max(1.0, abs(lo)):
            return lower, upper, it, True
        if it >= max_iterations:
            return lower, upper, it, False
        it += 1
        ctx.check_time("iterate", {"lower": lo, "upper": up, "iterations": it})
        new_upper = down(upper)
        new_lower = inflate(sweep(lower).max(lower), new_upper, it)
        if new_upper == upper and new_lower == lower and it > inflate.next // 2:
            log.info("zero-cost end components: bounds stationary at [%g, %g] (the union "
                     "bound of the inflation); not certified", lo, up)
            return lower, upper, it, False
        lower, upper = new_lower, new_upper
