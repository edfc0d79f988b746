"""Value iteration sweeps (``iteration.Sweeps``) against Jacobi steps and certified bounds.

A sweep (chained batch by batch, or Gauss-Seidel by player) must dominate one
Jacobi step from the same sub-fixpoint and never pass the value: every
iterate stays below the certified upper bound of sound iteration, and the
sweeps converge to the value the explicit engine computes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests"))

from scaling import pickplace_game  # noqa: E402
from test_symbolic import SETTINGS, games  # noqa: E402

from symsg import explicit  # noqa: E402
from symsg.symbolic import engine, iteration, qualitative  # noqa: E402

MODES = ("chained", "gauss-seidel")


def _stage(game, objective):
    """Context, maximiser, maybe states and the start v0 of a probability objective."""
    ctx, _ = engine.build(game)
    maxer, reacher, _ = engine.ROLES[objective]
    target = ctx.reach & ctx.accepting
    attr, _ = qualitative.attractor(ctx, ctx.guards, reacher, target)
    fin = qualitative.almost_sure(ctx, ctx.guards, reacher, target, start=attr)[0]
    return ctx, maxer, attr & ~fin, ctx.m.ite(fin, 1.0, 0.0)


def _le(ctx, a, b, tol=1e-9):
    """``a <= b + tol`` on every reachable product state."""
    return (a.gt(b + tol) & ctx.reach) == ctx.enc.zero


@settings(**{**SETTINGS, "max_examples": 40})
@given(games(), st.sampled_from(["pmax", "pmin"]), st.sampled_from(MODES))
def test_sweeps_dominate_jacobi_and_stay_below_the_certified_upper_bound(game, objective, mode):
    ctx, maxer, maybe, v0 = _stage(game, objective)
    _, upper, _, cert = iteration.sound_iteration(ctx, maybe, v0, ctx.guards, maxer, False,
                                                  1e-8, 100_000, 1.0)
    assert cert
    sweep = iteration.Sweeps(ctx, maybe, ctx.guards, maxer, False, mode)
    v = v0
    for _ in range(30):
        jacobi = ctx.m.ite(maybe, iteration.bellman(ctx, v, ctx.guards, maxer, False), v)
        new = sweep(v)
        assert _le(ctx, jacobi, new)          # at least one Jacobi step
        assert _le(ctx, v, new)               # ascending
        assert _le(ctx, new, upper)           # never above the value
        if new == v:
            break
        v = new


@settings(**{**SETTINGS, "max_examples": 30})
@given(games(), st.sampled_from(["pmax", "pmin"]), st.sampled_from(MODES))
def test_sweeps_converge_to_the_explicit_value(game, objective, mode):
    ctx, maxer, maybe, v0 = _stage(game, objective)
    v, _, converged = iteration.value_iteration(ctx, maybe, v0, ctx.guards, maxer, False,
                                                1e-10, 100_000, sweeps=mode)
    assert converged
    ref = explicit.solve(game, objective, sound=True, epsilon=1e-8)
    assert ctx.value_at_initial(v) == pytest.approx(ref.value, abs=1e-6)


def test_chained_sweeps_beat_jacobi_on_pickplace_lost():
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    ref = explicit.solve(game, "pmax", sound=True, epsilon=1e-8).value
    runs = {}
    for mode in ("chained", "gauss-seidel", "jacobi"):
        sweep = iteration.Sweeps(ctx, maybe, ctx.guards, maxer, False, mode)
        assert sweep.mode == mode
        v, n, ok = iteration.value_iteration(ctx, maybe, v0, ctx.guards, maxer, False, 1e-8,
                                             100_000, sweeps=sweep)
        assert ok
        runs[mode] = n
        assert ctx.value_at_initial(v) == pytest.approx(ref, abs=1e-6)
        assert ctx.value_at_initial(v) <= ref + 1e-9
    # a chained sweep follows a plan (move, grasp, move, place) in one pass
    assert runs["chained"] * 3 < runs["gauss-seidel"] < runs["jacobi"]


def test_expensive_chains_fall_back_to_gauss_seidel(monkeypatch):
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    assert len(iteration.Sweeps(ctx, maybe, ctx.guards, maxer, False).batches) > 1
    monkeypatch.setattr(iteration, "MAX_CHAIN_COST", 1.0)
    sweep = iteration.Sweeps(ctx, maybe, ctx.guards, maxer, False, "chained")
    assert sweep.mode == "gauss-seidel" and len(sweep.batches) == 1
