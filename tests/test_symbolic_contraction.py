"""The contraction bound (``symbolic.contraction``): the exit probability against brute
force, the bound above the value from any iterate, and interval iteration through it."""

from __future__ import annotations

import random

from hypothesis import given
from hypothesis import strategies as st

from games import naive_product, values
from scaling import pickplace_game
from test_symbolic_levels import stopping_games
from test_symbolic_sweeps import _stage

from symsg import explicit
from symsg.symbolic import contraction, iteration, levels


def _brute_exit(prod, within: set, steps: int) -> list[float]:
    """Per horizon k = 0 .. steps, the least probability over ``within`` of leaving it
    within k steps when both players minimise it."""
    p = {s: 0.0 if s in within else 1.0 for s in prod.pstates}
    out = [min((p[s] for s in within), default=1.0)]
    for _ in range(steps):
        p = {s: (min(sum(float(w) * p[t] for t, w in d.items()) for _, d, _ in prod.moves[s])
                 if s in within else 1.0) for s in prod.pstates}
        out.append(min(p[s] for s in within))
    return out


def _states_of(ctx, prod, part) -> set:
    enc = ctx.enc
    return {s for s in prod.pstates if part.eval(enc.full_assignment(s[0], s[1])) != 0}


def _add_of(ctx, prod, vals: dict):
    """The ADD with ``vals[s]`` at each product state ``s`` (0 at the others)."""
    out = ctx.m.const(0.0)
    for s, x in vals.items():
        if x:
            out = out + ctx.enc.state_add(s[0], s[1]) * float(x)
    return out


@given(st.one_of(stopping_games(), stopping_games(contracting=True)),
       st.sampled_from(["pmax", "pmin"]))
def test_exit_bound_is_the_least_probability_of_leaving(game, objective):
    ctx, _, maybe, _ = _stage(game, objective)
    prod = naive_product(game)
    for part in levels.levels(ctx, maybe, ctx.guards):
        if part == ctx.enc.zero:
            continue
        n, q = contraction.exit_bound(ctx, part, ctx.guards)
        brute = _brute_exit(prod, _states_of(ctx, prod, part), contraction.MAX_EXIT_STEPS)
        if n:
            assert abs(brute[n] - q) < 1e-12 and q > 0
            assert all(b == 0.0 for b in brute[:n])
        else:
            assert all(b == 0.0 for b in brute)


def test_every_play_leaves_the_human_s_level_on_pickplace_lost():
    game = pickplace_game(3, 6, "lost")
    ctx, _, maybe, _ = _stage(game, "pmax")
    last = levels.levels(ctx, maybe, ctx.guards)[-1]
    n, q = contraction.exit_bound(ctx, last, ctx.guards)
    # a move of the robot, then the human's: every human action quits with 5% at least
    assert (n, round(q, 12)) == (2, 0.05)


@given(stopping_games(contracting=True), st.sampled_from(["pmax", "pmin"]),
       st.integers(0, 2**32 - 1), st.sampled_from(["random", "value", "zero"]))
def test_contraction_bound_is_above_the_value_from_any_iterate(game, objective, seed,
                                                               start):
    ctx, maxer, maybe, _ = _stage(game, objective)
    prod = naive_product(game)
    v = values(prod, objective)
    last = levels.levels(ctx, maybe, ctx.guards)[-1]
    n, q = contraction.exit_bound(ctx, last, ctx.guards)
    if not n:
        return
    inside = _states_of(ctx, prod, last)
    rng = random.Random(seed)
    x = {s: (rng.random() if start == "random" else v[s] if start == "value" else 0.0)
         for s in inside}
    exact = _add_of(ctx, prod, {s: v[s] for s in prod.pstates if s not in inside})
    bound, d = contraction.contraction_upper(ctx, last, ctx.guards, maxer,
                                             _add_of(ctx, prod, x),
                                             ctx.m.ite(last, 1.0, exact), n, q)
    enc = ctx.enc
    for s in prod.pstates:
        b = bound.eval(enc.full_assignment(s[0], s[1]))
        if s in inside:
            assert v[s] - 1e-9 <= b <= 1.0
        else:                   # outside the level: the exits' values, unchanged
            assert abs(b - v[s]) < 1e-12
    if start == "value":    # from the value itself, the bound is the value
        assert d < 1e-9
        assert all(bound.eval(enc.full_assignment(s[0], s[1])) <= v[s] + 1e-6
                   for s in inside)


def test_pickplace_lost_is_certified_by_the_contraction_bound(monkeypatch):
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    ref = explicit.solve(game, "pmax", sound=True, epsilon=1e-8)
    sub = iteration.Undecided(maybe, ctx.guards, maxer, False)
    calls = []
    real = contraction.contraction_upper

    def counted(*args):
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(contraction, "contraction_upper", counted)
    lo, up, _, cert = iteration.interval_iteration(ctx, sub, v0, 1e-6, 100_000, 1.0)
    assert cert and calls
    assert ref.lower - 1e-9 <= ctx.value_at_initial(up) <= ref.upper + 2e-6
    assert ref.lower - 2e-6 <= ctx.value_at_initial(lo) <= ref.upper + 1e-9


def test_interval_iteration_goes_on_where_the_bound_stops_improving(monkeypatch):
    """A bound that never improves hands both iterates to the two-sided iteration."""
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    ref = explicit.solve(game, "pmax", sound=True, epsilon=1e-8)
    sub = iteration.Undecided(maybe, ctx.guards, maxer, False)
    monkeypatch.setattr(contraction, "contraction_upper",
                        lambda ctx, within, guards, maxer, lower, upper, n, q: (upper, 1.0))
    lo, up, _, cert = iteration.interval_iteration(ctx, sub, v0, 1e-6, 100_000, 1.0)
    assert cert
    assert ref.lower - 1e-9 <= ctx.value_at_initial(up)
    assert ctx.value_at_initial(lo) <= ref.upper + 1e-9
    assert ctx.value_at_initial(up) - ctx.value_at_initial(lo) <= 2e-6
