"""The chained (Gauss-Seidel) qualitative fixpoints against the breadth-first ones.

``qualitative.attractor`` / ``almost_sure`` apply one group at a time to the
growing set and close the opponent's states incrementally; the breadth-first
references (``attractor_bfs`` / ``almost_sure_bfs``) compute one layer per
iteration with the original CPre. Both must give the same sets on random
games (both players, all orders, restricted guards) and on pick-and-place,
and the choices the chained fixpoints record must form an attractor
(almost-sure) strategy on their own.
"""

from __future__ import annotations

import random

import pytest
from hypothesis import given
from hypothesis import strategies as st

from scaling import pickplace_game
from games import wide_games

from symsg.dd import Manager
from symsg.symbolic import ORDERS, engine, qualitative, reach, strategy
from symsg.symbolic.context import Context


def _random_guards(ctx, seed: int):
    """The context's guards with some (group, player) entries dropped or shrunk."""
    rnd = random.Random(seed)
    out = {}
    for key, g in ctx.guards.items():
        r = rnd.random()
        if r < 0.2:
            continue
        if r < 0.4:
            # keep the choice only where a random state bit is 1
            bit = rnd.choice(ctx.enc.state_bits)
            g = g & ctx.m.var(bit)
            if g == ctx.enc.zero:
                continue
        out[key] = g
    return out


def _check(ctx, guards):
    target = ctx.reach & ctx.accepting
    for player in (0, 1):
        a, _ = qualitative.attractor(ctx, guards, player, target)
        b, _ = qualitative.attractor_bfs(ctx, guards, player, target)
        assert a == b
        y = qualitative.almost_sure(ctx, guards, player, target, start=a)[0]
        z = qualitative.almost_sure_bfs(ctx, guards, player, target, start=b)
        assert y == z
        assert (y & ~a) == ctx.enc.zero
        # the choices recorded by Prob1's last inner fixpoint win almost surely on their own
        y2, _, progress, _ = qualitative.almost_sure_strategy(ctx, guards, player, target, start=a)
        assert y2 == y
        fixed = strategy.restricted_guards(ctx, guards, player, progress)
        assert qualitative.almost_sure_bfs(ctx, fixed, player, target) == y
        # the recorded choices alone still reach the target from the whole attractor
        x, _, choice = qualitative.chained(ctx, guards, player, target, ctx.reach,
                                           lambda g, u: g.some(u), record=True)
        assert x == a
        fixed = strategy.restricted_guards(ctx, guards, player, choice)
        assert qualitative.attractor_bfs(ctx, fixed, player, target)[0] == a


@given(wide_games(), st.sampled_from(ORDERS), st.integers(0, 10**6))
def test_chained_equals_breadth_first_on_random_games(game, order, seed):
    ctx, _ = engine.build(game, order=order)
    _check(ctx, ctx.guards)
    _check(ctx, _random_guards(ctx, seed))


@pytest.mark.parametrize("scenario", ["1to1", "prob", "lost"])
def test_chained_equals_breadth_first_on_pickplace(scenario):
    ctx, _ = engine.build(pickplace_game(3, 7, scenario))
    _check(ctx, ctx.guards)


def _reach_both(game, order="object-major"):
    ctx = Context(Manager(), game, order)
    chained, _ = reach.reachable(ctx)
    bfs, _ = reach.reachable_bfs(ctx)
    return chained, bfs


@given(wide_games(), st.sampled_from(ORDERS))
def test_chained_reachability_equals_breadth_first_on_random_games(game, order):
    chained, bfs = _reach_both(game, order)
    assert chained == bfs


@pytest.mark.parametrize("scenario", ["1to1", "prob", "lost"])
def test_chained_reachability_equals_breadth_first_on_pickplace(scenario):
    chained, bfs = _reach_both(pickplace_game(3, 7, scenario))
    assert chained == bfs
