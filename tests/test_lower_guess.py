"""The lower bound's verified guess (``iteration._LowerGuess``): sound, and it pays.

The guess extrapolates the lower iterate's geometric tail and is accepted only where one
more sweep lifts it strictly. These tests give the check a guess above the value on a
maximiser's end component (where ``h <= B(h)`` holds and the value is lower: it must be
refused), games whose human persists for many rounds (the guess must fire and the
certified interval must still contain the exact rational value), and random games with
persistent loops of both players against the same exact value.
"""

from __future__ import annotations

import logging

from hypothesis import assume, given
from hypothesis import strategies as st

from games import exact_value, explicit_game, naive_product, values
from symsg import symbolic
from symsg.model import ir
from symsg.symbolic import engine, iteration, stages

R, H = ir.ROBOT, ir.HUMAN


def _stage(game, objective="pmax"):
    ctx, _ = engine.build(game)
    st_ = stages.stage(ctx, ctx.guards, objective, {}, {})
    assert st_.decided is None
    return ctx, st_


def _end_component_game():
    """s0 (robot): stay forever, or try (0.5 goal, 0.5 sink). Value 0.5 at s0."""
    owners = [R, R, R]
    moves = [[("stay", [(1.0, 0)]), ("try", [(0.5, 1), (0.5, 2)])],
             [("done", [(1.0, 1)])],
             [("idle", [(1.0, 2)])]]
    return explicit_game(owners, moves, targets=[1])


def test_check_refuses_a_raise_on_a_maximisers_end_component():
    ctx, st_ = _stage(_end_component_game())
    m = ctx.m
    guess = iteration._LowerGuess(ctx, st_)
    sweep = iteration.Sweeps(ctx, st_)
    lower = st_.v0
    too_high = m.ite(st_.maybe, m.const(0.9), lower)
    # h <= B(h) holds at 0.9 (staying is worth 0.9), yet the value is 0.5
    b = m.ite(st_.maybe, iteration.bellman(ctx, too_high, st_.guards, st_.maxer, False),
              too_high)
    assert (too_high.gt(b) & st_.maybe) == ctx.enc.zero
    checked, _ = guess.check(sweep, lower, too_high)
    assert checked is None
    below = m.ite(st_.maybe, m.const(0.4), lower)
    checked, _ = guess.check(sweep, lower, below)
    assert checked is not None
    assert abs(ctx.value_at_initial(checked) - 0.5) < 1e-12


def _persistent_game(p_stay: float, finish: float):
    """The robot asks (r0 -> h0); the human blocks, staying with ``p_stay`` and quitting
    otherwise (to q), or lets the robot through (to r1, a risky shortcut); at q the robot
    finishes with ``finish`` or dawdles forever. The human blocks when ``finish`` beats
    the shortcut, and the lower iterate then creeps up by ``p_stay`` per round."""
    owners = [R, H, R, R, R, R]          # r0 h0 q r1 goal sink
    moves = [[("ask", [(1.0, 1)]), ("wait", [(1.0, 0)])],
             [("block", [(p_stay, 0), (1 - p_stay, 2)]), ("let", [(1.0, 3)])],
             [("finish", [(finish, 4), (1 - finish, 5)]), ("dawdle", [(1.0, 2)])],
             [("rush", [(0.95, 4), (0.05, 5)])],
             [("done", [(1.0, 4)])],
             [("idle", [(1.0, 5)])]]
    return explicit_game(owners, moves, targets=[4])


def test_guesses_shorten_a_persistent_humans_tail(monkeypatch, caplog):
    game = _persistent_game(0.95, 0.9)
    exact = float(exact_value(naive_product(game), "pmax"))
    with caplog.at_level(logging.INFO, logger="symsg.symbolic.iteration"):
        res = symbolic.solve(game, "pmax", epsilon=1e-8, sound=True)
    assert any("verified guess" in r.getMessage() for r in caplog.records)
    assert res.certified and res.lower - 1e-12 <= exact <= res.upper + 1e-12
    monkeypatch.setattr(iteration, "GUESS_EVERY", 10**9)      # no guesses
    plain = symbolic.solve(game, "pmax", epsilon=1e-8, sound=True)
    assert plain.certified and plain.lower - 1e-12 <= exact <= plain.upper + 1e-12
    assert res.iterations < plain.iterations


_STAY = (0.8, 0.9, 0.95, 0.97)


@st.composite
def persistent_games(draw):
    """Random games of 3-6 states where moves often stay put with a high probability
    (a persistent opponent, a trembling robot), next to plain moves and end components."""
    n = draw(st.integers(3, 6))
    owners = [draw(st.sampled_from([R, H])) for _ in range(n)]
    moves = []
    for i in range(n):
        ms = []
        for k in range(draw(st.integers(1, 3))):
            kind = draw(st.integers(0, 2))
            j = draw(st.integers(0, n - 1))
            if kind == 0:                       # persistent: stay, else move on
                p = draw(st.sampled_from(_STAY))
                ms.append((f"m{k}", [(p, i), (round(1 - p, 10), j)]))
            elif kind == 1:                     # a lottery between two successors
                j2 = draw(st.integers(0, n - 1))
                ms.append((f"m{k}", [(0.5, j), (0.5, j2)]))
            else:
                ms.append((f"m{k}", [(1.0, j)]))
        moves.append(ms)
    targets = draw(st.lists(st.integers(1, n - 1), min_size=1, max_size=2, unique=True))
    return explicit_game(owners, moves, targets=targets)


@given(persistent_games(), st.sampled_from(["pmax", "pmin"]))
def test_guessed_lower_bounds_contain_the_exact_value(game, objective):
    exact = exact_value(naive_product(game), objective)
    res = symbolic.solve(game, objective, epsilon=1e-6, sound=True, max_iterations=100_000)
    assert res.certified
    if exact is not None:
        x = float(exact)
        assert res.lower - 1e-9 <= x <= res.upper + 1e-9, (res.lower, x, res.upper)


@given(persistent_games(), st.sampled_from(["pmax", "pmin"]), st.floats(0.0, 2.0),
       st.floats(0.0, 2.0))
def test_the_check_passes_only_lower_bounds(game, objective, c_robot, c_human):
    """Any guess between the lower iterate and 1 (raised by its own share on each
    player's states): where the check passes it, the checked iterate is below the
    value at every product state (the oracle's, re-rooted at each)."""
    ctx, _ = engine.build(game)
    st_ = stages.stage(ctx, ctx.guards, objective, {}, {})
    assume(st_.decided is None)
    m = ctx.m
    sweep = iteration.Sweeps(ctx, st_)
    lower = sweep(st_.v0)
    gap = 1.0 - lower
    raised = m.ite(ctx.turn_is(R), lower + gap * c_robot, lower + gap * c_human).min(1.0)
    h = m.ite(st_.maybe, raised, lower)
    checked, _ = iteration._LowerGuess(ctx, st_).check(sweep, lower, h)
    if checked is None:
        return
    prod = naive_product(game)
    exact = values(prod, objective)
    for state, q in prod.pstates:
        got = checked.eval(ctx.enc.full_assignment(state, q))
        assert got <= exact[(state, q)] + 1e-9, (state, q, got, exact[(state, q)])
