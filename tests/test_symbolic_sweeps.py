"""Value iteration sweeps (``iteration.Sweeps``) against Jacobi steps and certified bounds.

A sweep (chained batch by batch, or Gauss-Seidel by player) must dominate one
Jacobi step from the same sub-fixpoint and never pass the value: every
iterate stays below the certified upper bound of sound iteration, and the
sweeps converge to the value the explicit engine computes.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from scaling import pickplace_game
from games import wide_games

from symsg import explicit
from symsg.symbolic import engine, iteration, qualitative, qvalues, stages

MODES = ("chained", "gauss-seidel")


def _stage(game, objective):
    """Context, maximiser, maybe states and the start v0 of a probability objective."""
    ctx, _ = engine.build(game)
    maxer, reacher, _ = stages.ROLES[objective]
    target = ctx.reach & ctx.accepting
    attr, _ = qualitative.attractor(ctx, ctx.guards, reacher, target)
    fin = qualitative.almost_sure(ctx, ctx.guards, reacher, target, start=attr)[0]
    return ctx, maxer, attr & ~fin, ctx.m.ite(fin, 1.0, 0.0)


def _sub(ctx, maybe, maxer):
    """The probability iteration's problem on ``maybe`` under all choices."""
    return iteration.Undecided(maybe, ctx.guards, maxer, False)


def _trace_sizes(monkeypatch, name: str) -> list[int]:
    """The node count of every ADD that ``iteration.Sweeps.<name>`` returns, from now on
    (the list is appended to; clear it between runs)."""
    sizes: list[int] = []
    real = getattr(iteration.Sweeps, name)

    def traced(self, x):
        out = real(self, x)
        sizes.append(out.node_count())
        return out
    monkeypatch.setattr(iteration.Sweeps, name, traced)
    return sizes


def _le(ctx, a, b, tol=1e-9):
    """``a <= b + tol`` on every reachable product state."""
    return (a.gt(b + tol) & ctx.reach) == ctx.enc.zero


@given(wide_games(), st.sampled_from(["pmax", "pmin"]), st.sampled_from(MODES))
def test_sweeps_dominate_jacobi_and_stay_below_the_certified_upper_bound(game, objective, mode):
    ctx, maxer, maybe, v0 = _stage(game, objective)
    _, upper, _, cert = iteration.interval_iteration(ctx, _sub(ctx, maybe, maxer), v0,
                                                     1e-8, 100_000, 1.0)
    assert cert
    sweep = iteration.Sweeps(ctx, _sub(ctx, maybe, maxer), mode)
    v = v0
    for _ in range(30):
        jacobi = ctx.m.ite(maybe, qvalues.bellman(ctx, v, ctx.guards, maxer, False), v)
        new = sweep(v)
        assert _le(ctx, jacobi, new)          # at least one Jacobi step
        assert _le(ctx, v, new)               # ascending
        assert _le(ctx, new, upper)           # never above the value
        if new == v:
            break
        v = new


@given(wide_games(), st.sampled_from(["pmax", "pmin"]), st.sampled_from(MODES + ("jacobi",)),
       st.booleans())
def test_sweeps_converge_to_the_explicit_value(game, objective, mode, approximate):
    ctx, maxer, maybe, v0 = _stage(game, objective)
    v, _, converged = iteration.value_iteration(ctx, _sub(ctx, maybe, maxer), v0,
                                                1e-10, 100_000, sweeps=mode,
                                                approximate=approximate)
    assert converged
    ref = explicit.solve(game, objective, sound=True, epsilon=1e-8)
    assert ctx.value_at_initial(v) == pytest.approx(ref.value, abs=1e-6)
    # rounded down or not, an iterate never passes the value
    _, upper, _, cert = iteration.interval_iteration(ctx, _sub(ctx, maybe, maxer), v0,
                                                     1e-8, 100_000, 1.0)
    assert cert and _le(ctx, v, upper)


def test_approximate_sweeps_keep_the_value_add_small_on_pickplace_lost(monkeypatch):
    # without the loop passes, which on so small an instance keep the exact iterates near
    # their converged size by themselves
    monkeypatch.setattr(iteration, "LOOP_PASSES", 0)
    game = pickplace_game(3, 7, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    sizes = _trace_sizes(monkeypatch, "__call__")
    # below the size threshold nothing is rounded: the same iterates as exact sweeps
    exact = iteration.value_iteration(ctx, _sub(ctx, maybe, maxer), v0, 1e-7, 100_000,
                                      approximate=False)
    monkeypatch.setattr(iteration, "ROUND_MIN_NODES", max(sizes) + 1)
    small = iteration.value_iteration(ctx, _sub(ctx, maybe, maxer), v0, 1e-7, 100_000,
                                      approximate=True)
    assert small[0] == exact[0]
    monkeypatch.setattr(iteration, "ROUND_MIN_NODES", 0)      # round every value ADD
    out = {}
    for approximate in (False, True):
        sizes.clear()
        sweep = iteration.Sweeps(ctx, _sub(ctx, maybe, maxer))
        v, n, ok = iteration.value_iteration(ctx, _sub(ctx, maybe, maxer), v0, 1e-7,
                                             100_000, sweeps=sweep, approximate=approximate)
        assert ok
        out[approximate] = (ctx.value_at_initial(v), max(sizes), n, sweep.grid)
    (exact, peak_exact, n_exact, _), (approx, peak_approx, n_approx, grid) = out[False], out[True]
    assert approx == pytest.approx(exact, abs=1e-6)
    assert peak_approx < peak_exact / 1.5
    assert n_approx <= n_exact + 5
    assert grid is not None and 2.0 ** -grid < 1e-7
    # Jacobi steps are never rounded (strategy checks, sound iteration)
    jacobi = iteration.Sweeps(ctx, _sub(ctx, maybe, maxer), "jacobi")
    iteration.value_iteration(ctx, _sub(ctx, maybe, maxer), v0, 1e-5, 100_000,
                              sweeps=jacobi)
    assert jacobi.grid is None


def _sweeps_to_the_value(ctx, maybe, maxer, v0, sweep, ref, upper) -> int:
    """Plain iteration by ``sweep`` to 1e-8: converged, within 1e-6 of ``ref`` and below the
    certified ``upper``; returns its sweeps."""
    v, n, ok = iteration.value_iteration(ctx, _sub(ctx, maybe, maxer), v0, 1e-8, 100_000,
                                         sweeps=sweep)
    assert ok
    assert ctx.value_at_initial(v) == pytest.approx(ref, abs=1e-6)
    assert ctx.value_at_initial(v) <= upper + 1e-12
    return n


def test_chained_sweeps_beat_jacobi_on_pickplace_lost():
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    res = explicit.solve(game, "pmax", sound=True, epsilon=1e-8)
    ref, upper = res.value, res.upper      # the value is certified below ``upper``
    runs = {}
    for mode in ("chained", "gauss-seidel", "jacobi"):
        sweep = iteration.Sweeps(ctx, _sub(ctx, maybe, maxer), mode)
        assert sweep.mode == mode
        runs[mode] = _sweeps_to_the_value(ctx, maybe, maxer, v0, sweep, ref, upper)
    # a chained sweep follows a plan (move, grasp, move, place) in one pass (108 sweeps
    # against 306; 84 when the robot's wait at TERM was a batch of its own, before
    # transitions.absorb_unchanged put it with the moves to TERM)
    assert runs["chained"] * 2.5 < runs["gauss-seidel"] < runs["jacobi"]


def test_loop_passes_take_fewer_sweeps_to_the_same_value_on_pickplace_lost(monkeypatch):
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    res = explicit.solve(game, "pmax", sound=True, epsilon=1e-8)
    ref, upper = res.value, res.upper
    runs = {}
    for passes in (0, iteration.LOOP_PASSES):
        monkeypatch.setattr(iteration, "LOOP_PASSES", passes)
        sweep = iteration.Sweeps(ctx, _sub(ctx, maybe, maxer))
        assert sweep.loop_classes is not None
        runs[passes] = _sweeps_to_the_value(ctx, maybe, maxer, v0, sweep, ref, upper)
    # the human's holding cycle: one step of its tail per pass, not per two batches
    assert runs[iteration.LOOP_PASSES] * 1.5 < runs[0]


def test_expensive_chains_fall_back_to_gauss_seidel(monkeypatch):
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    assert len(iteration.Sweeps(ctx, _sub(ctx, maybe, maxer)).batches) > 1
    monkeypatch.setattr(iteration, "MAX_CHAIN_COST", 1.0)
    sweep = iteration.Sweeps(ctx, _sub(ctx, maybe, maxer), "chained")
    assert sweep.mode == "gauss-seidel" and len(sweep.batches) == 1


def _per_group(ctx, guards, player, u, reward, maximise, delta=0.0):
    """The extremum over ``player``'s allowed choices, one Q-value per group (the reference
    for ``qvalues.extremum``'s classes)."""
    acc = None
    for g in ctx.groups:
        a = guards.get((g.index, player))
        if a is not None:
            acc = qvalues.fold(ctx.m, acc, a, qvalues.q_value(g, u, reward, delta), maximise)
    return acc


def _check_classes(ctx, v, reward, delta):
    u = ctx.step.back(v)
    for player in (0, 1):
        for maximise in (True, False):
            ref = _per_group(ctx, ctx.guards, player, u, reward, maximise, delta)
            got = qvalues.extremum(ctx.m, qvalues.player_classes(ctx, ctx.guards, player),
                                     u, reward, maximise, delta=delta)
            if ref is None:
                assert got is None
                continue
            # equal where the player moves (masked the same: +-inf where nothing is allowed)
            diff = (got - ref).max(ref - got)
            finite = ref.lt(float("inf")) & ref.gt(-float("inf"))
            assert (ctx.m.ite(finite, diff, 0.0).gt(1e-12) & ctx.reach) == ctx.enc.zero
            assert (ctx.m.ite(finite, 0.0, got.ne(ref)) & ctx.reach) == ctx.enc.zero


@given(wide_games(), st.booleans(), st.integers(0, 4), st.sampled_from([0.0, 0.25]))
def test_affine_classes_give_the_per_group_extremum(game, reward, steps, delta):
    ctx, _ = engine.build(game)
    v = ctx.m.ite(ctx.reach & ctx.accepting, 1.0, 0.0)
    for _ in range(steps):
        v = ctx.m.ite(ctx.accepting, v,
                      qvalues.bellman(ctx, v, ctx.guards, 0, reward).max(0.0).min(50.0))
    _check_classes(ctx, v, reward, delta)


def test_the_humans_quitting_makes_one_class_on_pickplace_lost():
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    human = [g for g in ctx.groups if (g.index, 1) in ctx.guards]
    classes = qvalues.player_classes(ctx, ctx.guards, 1)
    # moves to l, grasp-or-place per object: one class with tail "quit" (5%); then the
    # move to TERM (quits for sure) and the wait (drops what the human holds)
    assert max(len(c[3]) for c in classes) == len(human) - 2
    big = max(classes, key=lambda c: len(c[3]))
    assert big[0] == pytest.approx(0.95) and len(big[1]) == 1
    v = v0
    for _ in range(3):
        v = iteration.Sweeps(ctx, _sub(ctx, maybe, maxer))(v)
    _check_classes(ctx, v, False, 0.0)


@given(wide_games(), st.sampled_from(["pmax", "pmin"]), st.sampled_from(MODES + ("jacobi",)))
def test_upper_sweeps_descend_and_stay_above_the_value(game, objective, mode):
    """From the trivial bound 1, sweeps from above never pass below the explicit
    engine's certified lower bound at any reachable state, and never ascend."""
    ctx, maxer, maybe, v0 = _stage(game, objective)
    ref = explicit.solve(game, objective, sound=True, epsilon=1e-10)
    lower, upper, _, cert = iteration.interval_iteration(ctx, _sub(ctx, maybe, maxer), v0,
                                                         1e-8, 100_000, 1.0, sweeps=mode)
    assert cert
    lo, up = ctx.value_at_initial(lower), ctx.value_at_initial(upper)
    assert lo - 1e-9 <= ref.upper and ref.lower <= up + 1e-9
    down = iteration.UpperSweeps(iteration.Sweeps(ctx, _sub(ctx, maybe, maxer), mode))
    u = ctx.m.ite(maybe, ctx.m.const(1.0), v0)
    for _ in range(30):
        new = down(u)
        assert _le(ctx, new, u)                # descending
        assert _le(ctx, lower, new)            # above every certified lower bound
        if new == u:
            break
        u = new


def test_rounding_waits_for_the_add_to_grow_when_it_does_not_pay():
    # a rounding that shrinks the ADD keeps the threshold; one that does not doubles the size
    assert iteration.next_round_min(10_000, 5_000, 2_000) == 2_000
    assert iteration.next_round_min(10_000, int(10_000 * iteration.ROUND_GAIN) + 1,
                                    2_000) == 20_000
