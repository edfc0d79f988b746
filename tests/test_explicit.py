"""The explicit engine against brute force: counts, Prob0/Prob1, values, strategies."""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, given

from symsg import explicit
from symsg.errors import TimeLimit
from symsg.explicit.qualitative import GraphIndex, prob0, prob1
from symsg.model import ir

from games import (HUMAN, ROBOT, almost_sure, attractor, chain_value, count_strategies,
                   exact_value, explicit_game, ir_games, naive_product)


# ---------------------------------------------------------------- counts

@given(ir_games(max_vars=3))
def test_counts_equal_naive_bfs(game):
    naive = naive_product(game)
    stats = explicit.model_stats(game)
    assert (stats["states"], stats["choices"], stats["transitions"], stats["deadlocks"]) == \
        (len(naive.states), naive.choices, naive.transitions, naive.deadlocks)
    assert stats["product_states"] == len(naive.pstates)


@given(ir_games(max_vars=2))
def test_product_transitions_match_naive(game):
    naive = naive_product(game)
    product = explicit.build(game)
    for (s, q) in naive.pstates:
        i = product.index_of(s, q)
        assert i is not None
        assert product.owner[i] == naive.owner[(s, q)]
        assert bool(product.target[i]) == ((s, q) in naive.target)
        got = []
        for c in range(product.row_start[i], product.row_start[i + 1]):
            dist = {}
            for t in range(product.choice_start[c], product.choice_start[c + 1]):
                j = int(product.succ[t])
                key = (product.game_graph.state(int(product.state[j])), int(product.q[j]))
                dist[key] = round(float(product.prob[t]), 9)
            got.append((product.action_name(c), dist))
        want = [(name, {k: round(float(v), 9) for k, v in d.items()})
                for name, d, _ in naive.moves[(s, q)]]
        assert sorted(got, key=repr) == sorted(want, key=repr)
    assert product.initial == product.index_of(*naive.initial)


# ---------------------------------------------------------------- qualitative

@given(ir_games(max_vars=2))
def test_prob0_prob1_equal_graph_definitions(game):
    naive = naive_product(game)
    product = explicit.build(game)
    ix = GraphIndex(product)
    for e in (ROBOT, HUMAN):
        no = prob0(ix, product.target, e)
        yes, _ = prob1(ix, product.target, e)
        want_pos = attractor(naive, e)
        want_yes = almost_sure(naive, e)
        for p in naive.pstates:
            i = product.index_of(*p)
            assert bool(no[i]) == (p not in want_pos)
            assert bool(yes[i]) == (p in want_yes)


# ---------------------------------------------------------------- values and strategies

def _close(a, b, tol):
    if math.isinf(float(b)):
        return math.isinf(a)
    return abs(a - float(b)) <= tol


@pytest.mark.parametrize("objective", ["pmax", "pmin", "rmin", "rmax"])
@given(game=ir_games(max_vars=2, max_actions=5))
def test_values_bounds_and_strategies_equal_exact(objective, game):
    naive = naive_product(game)
    assume(count_strategies(naive) <= 256)
    exact = exact_value(naive, objective)
    plain = explicit.solve(game, objective, epsilon=1e-9)
    assert _close(plain.value, exact, 1e-6)
    sound = explicit.solve(game, objective, epsilon=1e-6, sound=True)
    if math.isinf(float(exact)):
        assert math.isinf(sound.lower) and math.isinf(sound.upper)
    else:
        assert sound.certified
        assert sound.lower <= float(exact) + 1e-12 and float(exact) <= sound.upper + 1e-12
        assert sound.upper - sound.lower <= 2e-6 * max(1.0, float(exact)) + 1e-12
    # the extracted strategies attain the value: each against a best response, and together
    product = plain.strategy.product
    choice = plain.strategy.choice
    init = product.initial
    vs_robot = explicit.strategy_values(product, objective, robot=choice)
    vs_human = explicit.strategy_values(product, objective, human=choice)
    both = explicit.strategy_values(product, objective, robot=choice, human=choice)
    for v in (vs_robot[init], vs_human[init], both[init]):
        assert _close(float(v), exact, 1e-6)
    # and the naive chain of the pair agrees exactly with the game value
    pick_r, pick_h = {}, {}
    for (s, q) in naive.pstates:
        i = product.index_of(s, q)
        c = int(choice[i]) - int(product.row_start[i])
        (pick_r if naive.owner[(s, q)] == ROBOT else pick_h)[(s, q)] = c
    assert _close(float(chain_value(naive, objective, pick_r, pick_h)), exact, 1e-6)


# ---------------------------------------------------------------- hand-computed games

def test_gamble_against_human_choice():
    # robot at 0: "safe" reaches 3 (target) w.p. 0.5 else 4 (sink); "risky" goes to human
    # state 1: "help" -> target w.p. 0.9 / sink; "block" -> 2 (robot, retries to 1 w.p. 0.6).
    # Pmax = max(0.5, value(1)); the human picks block; value(2) = 0.6 v(1) = 0.6 v(2) ... = 0
    owners = [ROBOT, HUMAN, ROBOT, ROBOT, ROBOT]
    moves = [[("safe", [(0.5, 3), (0.5, 4)]), ("risky", [(1.0, 1)])],
             [("help", [(0.9, 3), (0.1, 4)]), ("block", [(1.0, 2)])],
             [("retry", [(0.6, 1), (0.4, 4)])],
             [], []]
    game = explicit_game(owners, moves, targets=[3])
    r = explicit.solve(game, "pmax")
    assert r.value == pytest.approx(0.5)
    assert r.strategy.action(game.initial, 0) == "safe"
    # minimising, the robot fears the human's help (0.9) and plays safe as well
    r = explicit.solve(game, "pmin")
    assert r.value == pytest.approx(0.5) and r.strategy.action(game.initial, 0) == "safe"


def test_end_component_human_traps_robot():
    # 0 (robot): "stay" -> 1, "exit" -> target w.p. 0.3 else sink.
    # 1 (human): "back" -> 0, "leave" -> target. The human keeps the play in {0, 1}
    # forever if the robot keeps staying, so Pmax = 0.3 (the robot must exit), although
    # the upper bound 1 is a fixpoint on {0, 1}: only deflation brings it down.
    owners = [ROBOT, HUMAN, ROBOT, ROBOT]
    moves = [[("stay", [(1.0, 1)]), ("exit", [(0.3, 2), (0.7, 3)])],
             [("back", [(1.0, 0)]), ("leave", [(1.0, 2)])],
             [], []]
    game = explicit_game(owners, moves, targets=[2])
    plain = explicit.solve(game, "pmax")
    sound = explicit.solve(game, "pmax", sound=True, epsilon=1e-9)
    assert plain.value == pytest.approx(0.3)
    assert sound.lower <= 0.3 <= sound.upper and sound.upper - sound.lower <= 2e-9
    assert sound.strategy.action(game.initial, 0) == "exit"


def test_expected_cost_of_retries():
    # robot at 0: "try" (cost 2) reaches the target w.p. 0.25 else stays: Rmin = 2 / 0.25 = 8;
    # "shortcut" (cost 1) to human state 1, who may "stall" (cost 1, back to 0) or "pass"
    # (cost 1) to the target. Human maximises: stall -> a loop 0 -> 1 -> 0 the robot
    # would never leave, so the robot prefers "try" at 0: Rmin = 8.
    owners = [ROBOT, HUMAN, ROBOT]
    moves = [[("try", [(0.25, 2), (0.75, 0)], 2.0), ("shortcut", [(1.0, 1)], 1.0)],
             [("stall", [(1.0, 0)], 1.0), ("pass", [(1.0, 2)], 1.0)],
             []]
    game = explicit_game(owners, moves, targets=[2])
    r = explicit.solve(game, "rmin", epsilon=1e-10)
    assert r.value == pytest.approx(8.0, rel=1e-8)
    assert r.strategy.action(game.initial, 0) == "try"
    s = explicit.solve(game, "rmin", sound=True, epsilon=1e-8)
    assert s.lower <= 8.0 <= s.upper
    # maximising, the robot cannot avoid acceptance (the human passes): v0 = max(2 + 0.75 v0,
    # 1 + min(1 + v0, 1)) = 8 again
    assert explicit.solve(game, "rmax", epsilon=1e-10).value == pytest.approx(8.0, rel=1e-8)


def test_deadlock_counts_and_value():
    owners = [ROBOT, HUMAN]
    game = explicit_game(owners, [[("go", [(1.0, 1)])], []], targets=[1])
    stats = explicit.model_stats(game)
    assert stats["deadlocks"] == 1 and stats["choices"] == 2 and stats["transitions"] == 2
    assert explicit.solve(game).value == 1.0


def test_radix_overflow_interns_the_states():
    """2^65 codes, one state (a deadlock) that satisfies F true: solved, not refused."""
    big = tuple(ir.Variable(f"v{i}", tuple(str(k) for k in range(1 << 16)), "group")
                for i in range(4))
    turn = ir.Variable("turn", ("robot", "human"), "turn")
    game = ir.Game((turn,) + big, (0, 7, 65535, 0, 3), 0, (), ir.Automaton.eventually(ir.TRUE))
    res = explicit.solve(game)
    assert res.value == 1.0 and res.stats["states"] == 1


def test_timeout_raises_time_limit():
    owners = [ROBOT, HUMAN, ROBOT, ROBOT]
    moves = [[("stay", [(1.0, 1)]), ("exit", [(0.3, 2), (0.7, 3)])],
             [("back", [(1.0, 0)]), ("leave", [(1.0, 2)])], [], []]
    with pytest.raises(TimeLimit):
        explicit.solve(explicit_game(owners, moves, [2]), timeout=-1.0)
