"""The symbolic engine against the fixpoint oracle of tests/games.py.

The oracle enumerates product states with the reference semantics (first
assignment whose condition holds wins, outcomes to the same successor merged,
deadlocks as self-loops, automaton reading every visited state's label) and
solves with plain Python fixpoints and long value iteration. Random small
games come from ``games.ir_games`` (wider than its defaults, with free
actions); every variable order is exercised.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from games import ROLES, close, naive_product, strategy_choices, values, wide_games
from symsg.model import ir
from symsg.auto import engine as auto
from symsg.explicit import solve as explicit_solve
from symsg.symbolic import ORDERS, model_stats, solve


@given(wide_games(), st.sampled_from(ORDERS))
def test_counts_equal_brute_force(game, order):
    counts = naive_product(game).counts
    stats = model_stats(game, order=order)
    assert {k: stats[k] for k in counts} == counts


@given(wide_games(), st.sampled_from(sorted(ROLES)), st.sampled_from(ORDERS))
def test_values_and_strategy_equal_brute_force(game, objective, order):
    prod = naive_product(game)
    expected = values(prod, objective)[prod.initial]
    res = solve(game, objective, epsilon=1e-9, order=order, check_strategy=True)
    assert close(res.value, expected, 1e-6), (res.value, expected)
    # the robot's strategy attains the value against the best human reply
    got = values(prod, objective, fixed=strategy_choices(prod, res.strategy))[prod.initial]
    assert close(got, expected, 1e-6), (got, expected)
    assert close(res.stats["strategy_value"], expected, 1e-6)


@given(wide_games(), st.sampled_from(["rmin", "rmax"]), st.sampled_from(ORDERS))
def test_spoiling_strategy_attains_infinity(game, objective, order):
    """Outside the reacher's Prob1 every choice of the other player has Q-value +inf,
    so values cannot pick its move; its strategy (the robot's for rmax, the human's
    counter-strategy for rmin) is the spoiling one and makes the cost +inf at *every*
    product state where the value is +inf, and keeps the initial state's value."""
    prod = naive_product(game)
    p0 = prod.initial
    expected = values(prod, objective)
    res = solve(game, objective, epsilon=1e-9, order=order, check_strategy=False)
    spoiler = ROLES[objective][0]
    strat = res.strategy if spoiler == 0 else res.counter_strategy
    got = values(prod, objective, fixed=strategy_choices(prod, strat, spoiler), player=spoiler)
    for ps in prod.pstates:
        if math.isinf(expected[ps]):
            assert math.isinf(got[ps]), (ps, got[ps])
    assert close(got[p0], expected[p0], 1e-6), (got[p0], expected[p0])


@given(wide_games(costs=st.sampled_from([0, 0, 0, 1, 2])), st.sampled_from(["rmin", "rmax"]),
       st.booleans())
def test_zero_cost_cycles_equal_brute_force_and_explicit(game, objective, sound):
    """Mostly free actions, so zero-cost end components are common: a play that never
    accepts costs +inf (docs/semantics.md 4), so idling in a free cycle is not free. The
    value (iterated down from a proper strategy), the sound bounds and the strategy's
    value agree with the reference, which iterates from above, and with explicit."""
    prod = naive_product(game)
    expected = values(prod, objective)[prod.initial]
    res = solve(game, objective, epsilon=1e-6 if sound else 1e-9, sound=sound,
                check_strategy=True)
    ref = explicit_solve(game, objective, epsilon=1e-9)
    assert close(ref.value, expected, 1e-5 * max(1.0, abs(expected))), (ref.value, expected)
    if math.isinf(expected):
        assert math.isinf(res.value)
        return
    scale = max(1.0, abs(expected))
    if sound:
        assert res.lower - 1e-9 * scale <= expected <= res.upper + 1e-9 * scale
        if res.certified:
            assert res.upper - res.lower <= 2e-6 * scale + 1e-12
    else:
        assert close(res.value, expected, 1e-6 * scale), (res.value, expected)
    assert close(res.stats["strategy_value"], expected, 1e-5 * scale), \
        (res.stats["strategy_value"], expected)


def test_free_self_loop_is_not_free():
    """The robot may idle for free or pay 1 to accept: the least fixpoint says 0 (idle),
    but idling forever never accepts (+inf), so the value is 1 and the strategy pays."""
    variables = (ir.Variable("turn", ("robot", "human"), "turn"),
                 ir.Variable("done", ("no", "yes"), "group"))
    acts = (ir.Action("idle", 0, ir.Eq(0, 0), (ir.Outcome(1.0, (ir.Assign(0, 1),)),),
                      cost=0.0, schema="idle"),
            ir.Action("go", 0, ir.Eq(0, 0),
                      (ir.Outcome(1.0, (ir.Assign(0, 1), ir.Assign(1, 1))),),
                      cost=1.0, schema="go"),
            ir.Action("wait", 1, ir.Eq(0, 1), (ir.Outcome(1.0, (ir.Assign(0, 0),)),),
                      cost=0.0, schema="wait"))
    aut = ir.Automaton(2, 0, frozenset({1}), ((0, 1, ir.Eq(1, 1)), (0, 0, ir.Not(ir.Eq(1, 1))),
                                              (1, 1, ir.TRUE)))
    game = ir.Game(variables, (0, 0), 0, acts, aut)
    for sound in (False, True):
        res = solve(game, "rmin", sound=sound, check_strategy=True)
        assert close(res.value, 1.0) and close(res.stats["strategy_value"], 1.0)
        assert res.strategy.action((0, 0), 0) == "go"
        assert res.certified == sound
        assert res.stats["dd_nodes"]["zero_cost_ec"] > 1      # detected (not the constant 0)
        # auto (made to skip the explicit engine) probes by iterating from below (towards
        # the least fixpoint, 0 here) and then finishes symbolically through the same stage
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(auto, "EXPLICIT_STATES", 0)
            res = auto.solve(game, "rmin", sound=sound)
        assert res.engine == "auto(symbolic)" and close(res.value, 1.0)
        assert res.strategy.action((0, 0), 0) == "go"


def test_spoiling_beats_a_cycle_of_infinite_choices():
    """Rmax, robot alone: at s0, ``gamble`` accepts with 1/2 and otherwise goes to s1,
    whose only move ``back`` returns to s0; ``stall`` goes to a deadlock that never
    accepts. Every choice has Q-value +inf (v(s0) is +inf), but taking the first one
    everywhere accepts almost surely, at expected cost 3: the robot must play the
    spoiling choice ``stall``, and every engine's strategy must attain +inf."""
    from symsg import hybrid
    variables = (ir.Variable("turn", ("robot", "human"), "turn"),
                 ir.Variable("pos", ("s0", "s1", "t", "d"), "group"))
    at = lambda k: ir.conj(ir.Eq(0, 0), ir.Eq(1, k))       # noqa: E731
    go = lambda k: (ir.Assign(1, k),)                         # noqa: E731
    acts = (ir.Action("gamble", 0, at(0), (ir.Outcome(0.5, go(2)), ir.Outcome(0.5, go(1))),
                      cost=1.0, schema="gamble"),
            ir.Action("stall", 0, at(0), (ir.Outcome(1.0, go(3)),), cost=1.0, schema="stall"),
            ir.Action("back", 0, at(1), (ir.Outcome(1.0, go(0)),), cost=1.0, schema="back"))
    aut = ir.Automaton(2, 0, frozenset({1}), ((0, 1, ir.Eq(1, 2)), (0, 0, ir.Not(ir.Eq(1, 2))),
                                              (1, 1, ir.TRUE)))
    game = ir.Game(variables, (0, 0), 0, acts, aut)
    prod = naive_product(game)
    p0 = prod.initial
    first = {ps: prod.moves[ps][0][0] for ps in prod.pstates}      # gamble at s0
    assert values(prod, "rmax", fixed=first)[p0] == pytest.approx(3.0)
    for solver in (solve, explicit_solve, hybrid.solve):
        res = solver(game, "rmax")
        assert math.isinf(res.value)
        assert res.strategy.action((0, 0), 0) == "stall", res.engine
        fixed = strategy_choices(prod, res.strategy)
        assert math.isinf(values(prod, "rmax", fixed=fixed)[p0]), res.engine
    res = solve(game, "rmax", check_strategy=True)
    assert math.isinf(res.stats["strategy_value"])


@given(wide_games())
def test_split_conditional_effects_equal_their_relation(game):
    """``Effect.compile_cases``: inside the group's guard on the reachable states, the
    case-by-case cofactors give the relation's ``pre`` for a value and a set."""
    from symsg.symbolic import engine, transitions

    ctx, _ = engine.build(game)
    m, enc = ctx.m, ctx.enc
    bits = enc.state_bits
    value = m.const(0.0)
    for k, b in enumerate(bits):
        value = value + m.var(b) * float(k + 1) * 0.37
    subset = m.var(bits[0]) if bits else enc.one
    care_states = ctx.game_reach
    for g in ctx.groups:
        for _, eff in g.outcomes:
            if eff.pre_cases is None:
                continue
            care = g.guard & care_states
            split = eff.pre_cases
            for f in (value, subset):
                got = eff.pre(f)
                eff.pre_cases = None
                want = eff.pre(f)
                eff.pre_cases = split
                assert care * got == care * want
    assert transitions.compile_cases(ctx) == 0      # idempotent: nothing left to split


@given(wide_games(), st.sampled_from(["pmax", "pmin"]))
def test_sound_bounds_contain_value(game, objective):
    prod = naive_product(game)
    expected = values(prod, objective)[prod.initial]
    res = solve(game, objective, epsilon=1e-6, sound=True)
    assert res.lower - 1e-9 <= expected <= res.upper + 1e-9
    if res.certified:
        assert res.upper - res.lower <= 2e-6
