"""Topological levels (``symbolic.levels``): absorbing values against brute force, levels
closed under every move, and the levelled iterations against the explicit engine."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from games import game_choices, naive_product, wide_games
from scaling import pickplace_game
from test_symbolic_sweeps import _stage, _trace_sizes

from symsg import explicit
from symsg.model import ir
from symsg.symbolic import contraction, engine, iteration, levels


@st.composite
def stopping_games(draw, contracting: bool = False):
    """Random graph games on states ``s0 .. s(n-1)`` with a flag ``stop`` that some outcomes
    raise and none lowers: ``stop = 1`` is absorbing; moves may be allowed before it,
    after it or both, so the stopped game differs from the rest (pick-and-place's human
    at TERM in small). The target is a set of states, reached in either phase.
    ``contracting``: every move before the stop raises it with positive probability (the
    human who quits with 5% at every step), so every play leaves that phase."""
    n = draw(st.integers(3, 7))
    owners = [draw(st.integers(0, 1)) for _ in range(n)]
    variables = (ir.Variable("turn", ("robot", "human"), "turn"),
                 ir.Variable("s", tuple(f"s{i}" for i in range(n)), "group"),
                 ir.Variable("stop", ("false", "true"), "atom"))
    state = st.integers(0, n - 1)
    goal = st.integers(0, n - 2)
    actions = []
    for i in range(n):
        if i == n - 1:      # a trap that misses the target, for undecided states
            actions.append(ir.Action(f"m{i}", owners[i], ir.conj(ir.Eq(0, owners[i]),
                                     ir.Eq(1, i)), (ir.Outcome(1.0, ()),), 1.0))
            continue
        for k in range(draw(st.integers(1, 3))):
            probs = draw(st.sampled_from([(1.0,), (0.5, 0.5), (0.3, 0.7), (0.2, 0.3, 0.5)]))
            r = draw(st.sampled_from([0.25, 0.5] if contracting else [0.0, 0.25, 0.25, 0.5]))
            outs = []
            for p in probs:
                j = draw(state)
                step = (ir.Assign(1, j), ir.Assign(0, owners[j]))
                outs.append(ir.Outcome(p * (1 - r), step))
                if r:
                    outs.append(ir.Outcome(p * r, step + (ir.Assign(2, 1),)))
            # contracting: a move before the stop in every state (no deadlock's loop)
            when = (None if contracting and k == 0
                    else draw(st.sampled_from([None, None, 0, 1])))
            guard = ir.conj(ir.Eq(0, owners[i]), ir.Eq(1, i),
                            *(() if when is None else (ir.Eq(2, when),)))
            actions.append(ir.Action(f"m{i}_{k}", owners[i], guard, tuple(outs), 1.0))
    targets = draw(st.lists(goal, min_size=1, max_size=2))
    target = ir.disj(*(ir.Eq(1, t) for t in targets))
    return ir.Game(variables, (owners[0], 0, 0), 0, tuple(actions),
                   ir.Automaton.eventually(target), (("goal", target),), "stopping")


def _brute_absorbing(game) -> set:
    """(variable, value) that holds at some reachable state and not at all, and that no
    outcome of any enabled action (or a deadlock's loop) leaves."""
    states = naive_product(game).states
    out = set()
    for var, v in enumerate(game.variables):
        if var == game.turn_var:
            continue
        for c in range(v.size):
            holds = [s for s in states if s[var] == c]
            if not holds or len(holds) == len(states):
                continue
            if all(s2[var] == c for s in holds for _, dist, _ in game_choices(game, s)
                   for s2 in dist):
                out.add((var, c))
    return out


@given(st.one_of(wide_games(), stopping_games()))
def test_absorbing_values_are_exactly_those_no_move_leaves(game):
    ctx, _ = engine.build(game)
    found = set(levels.absorbing_values(ctx, ctx.guards, ctx.reach))
    sizes = {i for i, n in enumerate(ctx.enc.nbits) if n}
    # a variable of one value has no bit: it never changes and never splits anything
    assert found == {(var, c) for var, c in _brute_absorbing(game) if var in sizes}


@given(stopping_games(), st.sampled_from(["pmax", "pmin"]))
def test_levels_partition_the_undecided_states_and_no_move_goes_up(game, objective):
    ctx, maxer, maybe, _ = _stage(game, objective)
    parts = levels.levels(ctx, maybe, ctx.guards)
    prod = naive_product(game)
    enc = ctx.enc

    def level_of(p):
        a = enc.full_assignment(p[0], p[1])
        hits = [k for k, part in enumerate(parts) if part.eval(a) != 0]
        assert len(hits) <= 1
        return hits[0] if hits else None

    for p in prod.pstates:
        k = level_of(p)
        assert (k is not None) == (maybe.eval(enc.full_assignment(p[0], p[1])) != 0)
        if k is None:
            continue
        for _, dist, _ in prod.moves[p]:
            for p2 in dist:
                k2 = level_of(p2)
                assert k2 is None or k2 <= k      # a deeper level (solved before) or decided


@given(st.one_of(stopping_games(), stopping_games(contracting=True)),
       st.sampled_from(["pmax", "pmin"]))
def test_levelled_iterations_reach_the_explicit_value(game, objective):
    ctx, maxer, maybe, v0 = _stage(game, objective)
    ref = explicit.solve(game, objective, sound=True, epsilon=1e-8)
    sub = iteration.Undecided(maybe, ctx.guards, maxer, False)
    lo, up, _, cert = iteration.interval_iteration(ctx, sub, v0, 1e-7, 100_000, 1.0)
    assert cert
    assert ctx.value_at_initial(lo) <= ref.upper + 1e-9
    assert ctx.value_at_initial(up) >= ref.lower - 1e-9
    v, _, ok = iteration.levelled_value_iteration(ctx, sub, v0, 1e-10, 100_000)
    assert ok and ctx.value_at_initial(v) == pytest.approx(ref.value, abs=1e-6)


def test_the_stopped_human_is_a_level_of_its_own_on_pickplace_lost(monkeypatch):
    game = pickplace_game(3, 6, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    names = {(game.variables[var].name, game.variables[var].values[c])
             for var, c in levels.absorbing_values(ctx, ctx.guards, maybe)}
    assert ("hloc", "term") in names
    assert levels.levels(ctx, maybe, ctx.guards)[-1] != maybe
    ref = explicit.solve(game, "pmax", sound=True, epsilon=1e-8)
    sub = iteration.Undecided(maybe, ctx.guards, maxer, False)
    runs = {}
    # the levels alone, without the contraction bound on the human's level
    monkeypatch.setattr(contraction, "exit_bound", lambda *args, **kw: (0, 0.0))
    for split in (True, False):
        if not split:
            monkeypatch.setattr(levels, "levels", lambda ctx, maybe, guards: [maybe])
        lo, up, n, cert = iteration.interval_iteration(ctx, sub, v0, 1e-6, 100_000, 1.0)
        assert cert
        assert ref.lower - 1e-9 <= ctx.value_at_initial(up)
        assert ctx.value_at_initial(lo) <= ref.upper + 1e-9
        runs[split] = n
    # the robot alone converges in a few sweeps; with it, the rest takes fewer
    assert runs[True] < runs[False]


def test_the_first_sweeps_of_a_later_level_round_after_every_batch(monkeypatch):
    monkeypatch.setattr(iteration, "ROUND_MIN_NODES", 0)      # round every value ADD
    game = pickplace_game(3, 7, "lost")
    ctx, maxer, maybe, v0 = _stage(game, "pmax")
    ref = explicit.solve(game, "pmax", sound=True, epsilon=1e-8)
    sub = iteration.Undecided(maybe, ctx.guards, maxer, False)
    v, _, sweep = iteration.deeper_levels_first(ctx, sub, v0, 1e-8, 100_000, "chained")
    assert sweep.batch_rounding == iteration.LEVEL_BATCH_ROUNDING and sweep.grid
    sizes = _trace_sizes(monkeypatch, "_min")
    peaks, results = {}, {}
    for rounding in (0, 1):
        sweep.batch_rounding = rounding
        sizes.clear()
        results[rounding] = sweep(v)
        peaks[rounding] = max(sizes)
    assert sweep.batch_rounding == 0          # counted down
    assert peaks[1] < peaks[0]
    # rounded down, never below the start: between it and the unrounded sweep's result
    assert (v - results[1]).gt(1e-15) == ctx.enc.zero
    assert (results[1] - results[0]).gt(1e-15) == ctx.enc.zero
    # a grid so coarse that rounding would undo every batch: the batches' changes stay
    monkeypatch.setattr(iteration, "BATCH_GROWTH", 0)
    monkeypatch.setattr(iteration, "LOOP_PASSES", 0)         # the batches alone
    sweep.grid, sweep.batch_rounding = 0, 1
    coarse = sweep(v)
    assert coarse != v and (v - coarse).gt(1e-15) == ctx.enc.zero
    lo, up, _, cert = iteration.interval_iteration(ctx, sub, v0, 1e-6, 100_000, 1.0)
    assert cert
    assert ctx.value_at_initial(lo) <= ref.upper + 1e-9
    assert ctx.value_at_initial(up) >= ref.lower - 1e-9
