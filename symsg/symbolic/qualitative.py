"""Symbolic qualitative precomputation for turn-based stochastic games (Prob0, Prob1).

For a player ``M`` who wants to reach the target set ``T`` (the robot for
Pmax and Rmin, the human for Pmin and Rmax), following PRISM-games
(Kwiatkowska, Norman, Parker, Santos: "PRISM-games 3.0", CAV 2020; the game
versions of de Alfaro and Henzinger's fixpoints):

* :func:`attractor` -- the states from which ``M`` reaches ``T`` with
  positive probability whatever the opponent does:
  ``mu X. T | CPre_M(X)`` where an ``M`` state needs *some* enabled choice
  with *some* successor in X and an opponent state needs that *every*
  enabled choice has some successor in X. Its complement is Prob0.
* :func:`almost_sure` -- the states from which ``M`` reaches ``T`` with
  probability 1: ``nu Y. mu X. T | (Y & APre_M(Y, X))`` where a choice is
  good when all its successors are in Y and one of them is in X (an ``M``
  state needs one good choice, an opponent state needs every choice good).
  Started from the attractor (Prob1 is inside it).

Sets are 0/1 ADDs over the product (state bits and automaton bits), always
restricted to the reachable product ``reach``. Both least fixpoints are
computed by *chaining* (:func:`chained`): the mover's effect groups are applied
one at a time to the growing set and the opponent's states are closed
(:class:`_Closure`) after each batch of groups that added states. Breadth-first iteration
(one layer per iteration, kept as :func:`attractor_bfs` /
:func:`almost_sure_bfs` for tests) computes the exact distance layers, whose
DDs explode on pick-and-place: the intermediate sets are orders of magnitude
larger than the final attractor, while the chained sets stay close to it.
Chaining is the BDD analogue of Gauss-Seidel
iteration and of the chaining heuristic of symbolic reachability (Roig,
Cortadella, Pastor: "Verification of asynchronous circuits by BDD-based model
checking of Petri nets", 1995; Ciardo et al.'s saturation is its extreme).
"""

from __future__ import annotations

import logging
import time

from .context import Context
from .transitions import batches_by_shape, interleave, split_connectors

log = logging.getLogger(__name__)


def disjoin(terms: list, zero):
    """Balanced disjunction: pairs first, so no accumulator is traversed once per term."""
    while len(terms) > 1:
        terms = [terms[i] | terms[i + 1] if i + 1 < len(terms) else terms[i]
                 for i in range(0, len(terms), 2)]
    return terms[0] if terms else zero


def _cpre(ctx: Context, guards, player: int, good_of):
    """States of ``player`` with some good enabled choice, or of the opponent with all good."""
    enc = ctx.enc
    some_good: list = []
    some_bad: list = []
    for g in ctx.groups:
        gm, go = guards.get((g.index, player)), guards.get((g.index, 1 - player))
        if gm is None and go is None:
            continue
        good = good_of(g)
        if gm is not None:
            some_good.append(gm & good)
        if go is not None:
            some_bad.append(go & ~good)
    ex = disjoin(some_good, enc.zero)
    bad = disjoin(some_bad, enc.zero)
    return (ctx.turn_is(player) & ex) | (ctx.turn_is(1 - player) & ~bad)


class _Closure:
    """The opponent's part of ``CPre``: opponent states all of whose enabled choices are good.

    Recomputed on the whole set at each call, from ``back(X)``: the sets
    involved stay as small as ``X`` itself. (An incremental version keeping,
    per opponent group, the states where that choice is still bad, updated
    from the difference only, did fewer substitutions, but those "still bad"
    sets were several times larger than ``X`` on pick-and-place, and it was
    slower.) When no opponent choice can lead to an opponent state (turns
    alternate), one pass is the fixpoint.
    """

    def __init__(self, ctx: Context, guards, player: int, within, good_of):
        self.ctx = ctx
        self.good_of = good_of
        zero = ctx.enc.zero
        opp = ctx.turn_is(1 - player)
        self.opp_states = within & opp
        self.groups = []
        self.again = False   # can an opponent choice lead to an opponent state?
        for g in ctx.groups:
            gd = guards.get((g.index, 1 - player))
            if gd is not None:
                gd = gd & within
                if gd != zero:
                    self.groups.append((g, gd))
                    if (gd & g.some(opp)) != zero:
                        self.again = True

    def close(self, x):
        """``x`` plus the opponent states of ``within`` all of whose choices are good, to a
        fixpoint."""
        zero = self.ctx.enc.zero
        while True:
            cand = self.opp_states.and_not(x)
            if cand == zero:
                return x
            ux = self.ctx.backs(x)
            bad = zero
            for g, gd in self.groups:
                b = (gd & cand).and_not(self.good_of(g, ux.of(g)))
                bad = bad | b
            new = cand.and_not(bad)
            if new == zero:
                return x
            x = x | new
            if not self.again:
                return x


def _batches(ctx: Context, guards, player: int, within) -> list:
    """``player``'s groups in reverse order, batched by the variables their outcomes change,
    the connectors (``transitions.split_connectors``) after every other batch.

    Groups that change the same variables (``place o3 at l`` for every l) are
    alternatives rather than steps of one plan: in a game where the turn
    passes, applying them one after the other chains nothing (their
    successors are the opponent's states), so one opponent closure per batch
    suffices. Batching changes only the order of additions, not the fixpoint.
    """
    items = [(g, within & guards[(g.index, player)]) for g in reversed(ctx.groups)
             if (g.index, player) in guards]
    connectors, others = split_connectors(batches_by_shape(items, lambda it: it[0]))
    return interleave(others, connectors)


def chained(ctx: Context, guards, player: int, target, within, good_of, *,
            record: bool = False, phase: str = "prob0"):
    """Least fixpoint ``mu X. T | (within & CPre_good(X))`` by chaining (Gauss-Seidel).

    ``good_of(group, u)`` is the 0/1 set where one choice of ``group`` is good given
    ``u``, ``step.back(X)`` as the group reads it (``Context.backs``). Instead of one
    breadth-first layer per iteration, each of ``player``'s groups is applied to the set
    as it grows (in reverse group order, so that a plan's last step is applied first, in
    batches of groups changing the same variables, :func:`_batches`) and the opponent's
    states are closed after every batch that added states. Every state added has a good
    choice into the set as it was (or, for the opponent, only good choices), so the
    result is the same least fixpoint, but the iterates are not the exact distance
    layers of breadth-first search, whose DDs are far larger on pick-and-place (a
    distance is a min path cover of the objects' positions). The order of addition is a
    well-founded rank: with ``record`` the group that added a ``player`` state is kept
    as a choice ADD (1 + group index), the attractor strategy.

    ``target`` is expected inside ``within`` (it is kept as given). Returns
    ``(x, sweeps, choice)``.
    """
    enc = ctx.enc
    closure = _Closure(ctx, guards, player, within, good_of)
    choice = enc.zero
    sweeps = 0
    x = closure.close(target)
    ux = None
    batches = _batches(ctx, guards, player, within)
    while True:
        sweeps += 1
        ctx.check_time(phase, {"iterations": sweeps})
        before = x
        for batch in batches:
            ctx.check_time(phase, {"iterations": sweeps})
            added = enc.zero
            for g, avail in batch:
                add = avail.and_not(x)
                if add == enc.zero:
                    continue
                if ux is None:
                    ux = ctx.backs(x)           # recomputed only after the set grew
                add = add & good_of(g, ux.of(g))
                if add == enc.zero:
                    continue
                if added != enc.zero:
                    add = add.and_not(added)
                if record and add != enc.zero:
                    choice = choice + add * float(g.index + 1)
                added = added | add
            if added == enc.zero:
                continue
            x, ux = closure.close(x | added), None
        log.debug("%s sweep %d: %d nodes", phase, sweeps, x.node_count())
        if x == before:
            break
    return x, sweeps, choice


def attractor(ctx: Context, guards, player: int, target, within=None):
    """``mu X. T | CPre(X)``: positive-probability reachability of ``target`` for ``player``."""
    t0 = time.perf_counter()
    reach = ctx.reach if within is None else within
    x, it, _ = chained(ctx, guards, player, target & reach, reach,
                       lambda g, u: g.some(u), phase="prob0")
    log.info("attractor (player %d): %d sweeps, %d nodes, %.3f s", player, it,
             x.node_count(), time.perf_counter() - t0)
    return x, it


def almost_sure(ctx: Context, guards, player: int, target, start=None):
    """``nu Y. mu X. T | (Y & APre(Y, X))``: almost-sure reachability of ``target``."""
    y, it, _, _ = almost_sure_strategy(ctx, guards, player, target, start)
    return y, it


def almost_sure_strategy(ctx: Context, guards, player: int, target, start=None, *,
                         spoil: bool = False):
    """:func:`almost_sure` plus ``player``'s almost-sure attractor strategy.

    Returns ``(y, inner sweeps, choice, spoiling)``: ``choice`` (1 + group index) is what
    the last inner fixpoint recorded, where ``X == Y`` or ``X`` is closed
    under it (:func:`_closed`, which saves the verifying inner fixpoint): on ``Y`` minus the
    target every recorded choice stays in ``Y`` and moves to an earlier-added
    state with positive probability, so following it reaches the target with
    probability 1 (the progress rule of ``strategy.py``).

    With ``spoil``, ``spoiling`` is the opponent's strategy outside ``y`` (1 + group
    index; None without): it misses the target with positive probability whatever
    ``player`` does. ``start`` must then be the positive attractor of ``target`` (or
    None, all reachable states). An opponent state removed at an outer iteration (in
    ``Y``, not in its inner fixpoint ``X``) has a choice that is not good for
    ``(Y, X)``, else the inner fixpoint would contain it: one with an outcome outside
    ``Y`` or none in ``X``; the opponent states outside the attractor have one with no
    outcome in it. :func:`spoiling_choices` takes the first such choice. Playing it,
    the play either stays among the states removed with it, which never reach the
    target, or falls with probability bounded away from 0 to states removed earlier,
    and those outside the attractor never reach the target: the target is missed with
    positive probability from every state outside ``y`` (the explicit engine's
    ``qualitative.almost_sure`` builds the same strategy).
    """
    t0 = time.perf_counter()
    y = (ctx.reach if start is None else start) & ctx.reach
    t = target & ctx.reach
    spoiling = uy = None      # uy: step.back(y) when already computed for the spoiling
    if spoil:
        spoiling = ctx.enc.zero
        if start is not None:
            uy = ctx.backs(y)
            spoiling = spoiling_choices(ctx, guards, player, ctx.reach, y,
                                        lambda g: g.some(uy.of(g)))
    outer = inner_total = 0
    while True:
        outer += 1
        uy = ctx.backs(y) if uy is None else uy
        stay = {g.index: g.all(uy.of(g)) for g in ctx.groups
                if (g.index, 0) in guards or (g.index, 1) in guards}
        x, it, choice = chained(ctx, guards, player, t, y,
                                lambda g, u: stay[g.index] & g.some(u), record=True,
                                phase="prob1")
        inner_total += it
        ux = None
        if spoil and x != y:
            ux = ctx.backs(x)
            spoiling = spoiling + spoiling_choices(
                ctx, guards, player, y, x, lambda g: stay[g.index] & g.some(ux.of(g)))
        if x == y:
            break
        y, uy = x, ux
        if _closed(ctx, guards, player, x, t, choice):
            break
    log.info("almost-sure (player %d): %d outer / %d inner sweeps, %d nodes, %.3f s",
             player, outer, inner_total, y.node_count(), time.perf_counter() - t0)
    return y, inner_total, choice, spoiling


def spoiling_choices(ctx: Context, guards, player: int, y, x, good_of):
    """On the opponent's states of ``y`` outside ``x``: 1 + the first group whose choice is
    not good (``good_of(group)``: the 0/1 set where it is), 0 elsewhere."""
    enc = ctx.enc
    rem = (y & ctx.turn_is(1 - player)).and_not(x)
    choice = enc.zero
    for g in ctx.groups:
        if rem == enc.zero:
            break
        gd = guards.get((g.index, 1 - player))
        if gd is None:
            continue
        sel = (rem & gd).and_not(good_of(g))
        if sel != enc.zero:
            choice = choice + sel * float(g.index + 1)
            rem = rem.and_not(sel)
    if rem != enc.zero:     # cannot happen: a state with only good choices is in x
        raise AssertionError("spoiling_choices: an opponent state without a bad choice")
    return choice


def _closed(ctx: Context, guards, player: int, x, target, choice) -> bool:
    """Is ``x`` a trap under ``player``'s recorded ``choice``, whatever the opponent does?

    Every non-target state of ``x`` was added by the inner fixpoint with a
    choice (all of them, for the opponent) that has an outcome in an
    earlier-added state. If moreover the recorded choice of every ``player``
    state and every choice of every opponent state keep all outcomes in ``x``,
    then following ``choice`` the play stays in ``x`` and at every step moves
    down the (finite) order of addition with probability bounded away from 0:
    ``x`` is won almost surely, so ``x`` is the greatest fixpoint (which it
    contains) and the verifying inner fixpoint of the next outer iteration is
    not needed.
    """
    enc = ctx.enc
    ux = ctx.backs(x)
    live = x.and_not(target)
    mine, theirs = live & ctx.turn_is(player), live & ctx.turn_is(1 - player)
    for g in ctx.groups:
        gp, go = guards.get((g.index, player)), guards.get((g.index, 1 - player))
        if gp is None and go is None:
            continue
        leaves = None
        if gp is not None:
            sel = mine & choice.eq(float(g.index + 1))
            if sel != enc.zero:
                leaves = g.all(ux.of(g))
                if sel.and_not(leaves) != enc.zero:
                    return False
        if go is not None:
            sel = theirs & go
            if sel != enc.zero:
                leaves = g.all(ux.of(g)) if leaves is None else leaves
                if sel.and_not(leaves) != enc.zero:
                    return False
    return True


def staying_region(ctx: Context, choices, within):
    """The states of ``within`` that can stay in it forever by ``choices`` alone.

    ``choices``: (group, allowed set) pairs. ``nu X. within & (some choice of ``choices``
    enabled in the state has all its outcomes in X)``: the union of the end components of
    the game restricted to ``choices``, with the states that lead into them by such
    choices. It is empty exactly when there is no such end component in ``within`` (a
    nonempty X is closed under its staying choices, so it contains a bottom component of
    them).
    """
    x = within & ctx.reach
    if not choices:
        return ctx.enc.zero
    while x != ctx.enc.zero:
        ux = ctx.backs(x)
        new = x & disjoin([a & g.all(ux.of(g)) for g, a in choices], ctx.enc.zero)
        if new == x:
            break
        x = new
    return x


def zero_cost_end_components(ctx: Context, guards, within):
    """The states of ``within`` that can stay in it forever by zero-cost choices alone
    (:func:`staying_region`). ``guards`` decide which choices count (a player
    restricted to some of its choices, e.g. the cost maximiser to its optimal ones,
    keeps only those)."""
    zero = [(g, a) for g in ctx.groups if g.cost == 0
            for p in (0, 1) if (a := guards.get((g.index, p))) is not None]
    return staying_region(ctx, zero, within)


# ---------------------------------------------------------------- breadth-first reference

def attractor_bfs(ctx: Context, guards, player: int, target, within=None):
    """Breadth-first ``attractor`` (one layer per iteration): the reference for tests."""
    reach = ctx.reach if within is None else within
    x = target & reach
    it = 0
    while True:
        it += 1
        u = ctx.step.back(x)
        new = x | (reach & _cpre(ctx, guards, player, lambda g: g.some(u)))
        if new == x:
            return x, it
        x = new


def almost_sure_bfs(ctx: Context, guards, player: int, target, start=None):
    """Breadth-first ``almost_sure``: the reference for tests."""
    y = (ctx.reach if start is None else start) & ctx.reach
    t = target & ctx.reach
    while True:
        uy = ctx.step.back(y)
        stay = {g.index: g.all(uy) for g in ctx.groups}
        x = t
        while True:
            ux = ctx.step.back(x)
            new = x | (y & _cpre(ctx, guards, player, lambda g: stay[g.index] & g.some(ux)))
            if new == x:
                break
            x = new
        if x == y:
            return y
        y = x
