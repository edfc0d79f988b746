"""The explicit engine's fast paths against brute force: SCCs, MECs, sort-based set operations,
Prob1 reuse, vectorised strategy listing, and expected costs with zero-cost cycles."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from symsg import explicit
from symsg.explicit.csr import merge_sorted, unique_sorted
from symsg.explicit.mec import end_components, scc
from symsg.explicit.qualitative import GraphIndex, attractor, prob1

from games import (HUMAN, ROBOT, chain_value, count_strategies, exact_value, explicit_game,
                   ir_games, naive_product)


# ---------------------------------------------------------------- SCCs and MECs

def _reach(n, edges):
    r = np.eye(n, dtype=bool)
    for s, d in edges:
        r[s, d] = True
    for k in range(n):                                   # Warshall
        r |= r[:, k:k + 1] & r[k:k + 1, :]
    return r


@st.composite
def _graphs(draw, max_nodes=14):
    n = draw(st.integers(1, max_nodes))
    edges = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)),
                          max_size=3 * n))
    nodes = sorted(draw(st.sets(st.integers(0, n - 1), min_size=1)))
    return n, edges, nodes


@given(_graphs())
def test_scc_equals_mutual_reachability(graph):
    n, edges, nodes = graph
    inside = set(nodes)
    sub_edges = [(s, d) for s, d in edges if s in inside and d in inside]
    r = _reach(n, sub_edges)
    src = np.array([e[0] for e in edges], dtype=np.int64)
    dst = np.array([e[1] for e in edges], dtype=np.int64)
    comp = scc(n, src, dst, np.array(nodes, dtype=np.int64))
    for v in range(n):
        assert (comp[v] >= 0) == (v in inside)
    for a in nodes:
        for b in nodes:
            assert (comp[a] == comp[b]) == bool(r[a, b] and r[b, a])
    assert sorted(set(comp[nodes].tolist())) == list(range(len(set(comp[nodes].tolist()))))


def test_scc_on_a_long_cycle_and_a_long_chain():
    # one SCC of 5000 nodes (a cycle) followed by a chain of 5000 singletons
    n = 10000
    src = np.r_[np.arange(5000), np.arange(4999, 9999)]
    dst = np.r_[(np.arange(5000) + 1) % 5000, np.arange(5000, 10000)]
    comp = scc(n, src, dst, np.arange(n))
    assert len(set(comp[:5000].tolist())) == 1
    assert len(set(comp[5000:].tolist())) == 5000 and comp[0] not in set(comp[5000:].tolist())


@st.composite
def _choice_graphs(draw, max_states=6):
    n = draw(st.integers(1, max_states))
    moves = [draw(st.lists(st.lists(st.integers(-1, n - 1), min_size=1, max_size=3,
                                    unique=True), min_size=1, max_size=3))
             for _ in range(n)]
    ok = [[draw(st.booleans()) or draw(st.booleans()) for _ in m] for m in moves]
    return n, moves, ok


def _brute_mecs(n, moves, ok):
    """Maximal sets S such that every state of S has an ok choice staying in S and S is
    strongly connected under those choices (-1 successors lie outside every S)."""
    ecs = []
    for mask in range(1, 1 << n):
        s = {i for i in range(n) if mask >> i & 1}
        stay = {i: [c for c, good in zip(moves[i], ok[i]) if good and all(j in s for j in c)]
                for i in s}
        if any(not stay[i] for i in s):
            continue
        nodes = sorted(s)
        edges = [(nodes.index(i), nodes.index(j)) for i in s for c in stay[i] for j in c]
        if _reach(len(nodes), edges).all():
            ecs.append(frozenset(s))
    return {e for e in ecs if not any(e < f for f in ecs)}


@given(_choice_graphs())
def test_end_components_equal_brute_force(graph):
    n, moves, ok = graph
    row_start = np.r_[0, np.cumsum([len(m) for m in moves])]
    flat = [c for m in moves for c in m]
    choice_start = np.r_[0, np.cumsum([len(c) for c in flat])]
    succ = np.array([j for c in flat for j in c], dtype=np.int64)
    choice_ok = np.array([g for o in ok for g in o], dtype=bool)
    labels = end_components(n, row_start, choice_start, succ, choice_ok)
    got = {}
    for i, lab in enumerate(labels.tolist()):
        if lab >= 0:
            got.setdefault(lab, set()).add(i)
    assert {frozenset(v) for v in got.values()} == _brute_mecs(n, moves, ok)


@given(st.lists(st.integers(-50, 50), max_size=60), st.lists(st.integers(-50, 50), max_size=60))
def test_sort_based_set_operations_equal_numpy(a, b):
    a, b = np.array(a, dtype=np.int64), np.array(b, dtype=np.int64)
    assert np.array_equal(unique_sorted(a), np.unique(a))
    ua = np.unique(a)
    ub = np.setdiff1d(np.unique(b), ua)
    assert np.array_equal(merge_sorted(ua, ub), np.union1d(ua, ub))


# ---------------------------------------------------------------- Prob1 reuse

@given(ir_games(max_vars=2))
def test_prob1_reusing_the_positive_attractor_is_the_same(game):
    product = explicit.build(game)
    ix = GraphIndex(product)
    for e in (ROBOT, HUMAN):
        a, _ = prob1(ix, product.target, e)
        b, _ = prob1(ix, product.target, e, positive=attractor(ix, product.target, e))
        assert np.array_equal(a, b)


# ---------------------------------------------------------------- strategy listing

@given(ir_games(max_vars=3))
def test_items_agree_with_action_lookup(game):
    res = explicit.solve(game, "pmax")
    for strat, player in ((res.strategy, ROBOT), (res.counter_strategy, HUMAN)):
        items = list(strat.items(block=3))
        assert len(items) == len(strat)
        p = strat.product
        for state, q, name in items:
            i = p.index_of(state, q)
            assert p.owner[i] == player and not p.target[i]
            assert p.game_graph.state(int(p.state[i])) == state
            assert strat.action(state, q) == name


# ---------------------------------------------------------------- zero-cost cycles

def _check_cost(game, objective, value):
    plain = explicit.solve(game, objective, epsilon=1e-10)
    assert plain.value == pytest.approx(value, rel=1e-7)
    sound = explicit.solve(game, objective, epsilon=1e-8, sound=True)
    assert sound.certified and sound.lower <= value + 1e-12 <= sound.upper + 2e-12
    assert sound.upper - sound.lower <= 2e-8 * max(1.0, value)
    # the extracted strategies attain it: each against a best response
    product, choice = plain.strategy.product, plain.strategy.choice
    for fixed in ({"robot": choice}, {"human": choice}):
        v = explicit.strategy_values(product, objective, **fixed)[product.initial]
        assert v == pytest.approx(value, rel=1e-7)
    return plain


def test_zero_cost_self_loop_is_not_free():
    # robot at 0: "wait" (cost 0) stays, "go" (cost 5) reaches the target. Waiting forever
    # never accepts (cost +inf), so Rmin = 5; the least fixpoint of the Bellman operator is 0.
    game = explicit_game([ROBOT, ROBOT], [[("wait", [(1.0, 0)], 0.0), ("go", [(1.0, 1)], 5.0)],
                                          []], targets=[1])
    r = _check_cost(game, "rmin", 5.0)
    assert r.strategy.action(game.initial, 0) == "go"
    assert r.stats["zero_cost_ec_states"] == 1


def test_zero_cost_cycle_through_the_human():
    # robot r=0: "pass" (0) -> human h=1, "go" (5) -> target. h: "back" (0) -> r, "leave"
    # (1) -> target. The human, maximising cost, always goes back (a play that never
    # accepts costs the robot +inf), so the robot must go: Rmin = 5 at r (and at h).
    # The least fixpoint is 1 (r = min(h, 5), h = max(r, 1)).
    owners = [ROBOT, HUMAN, ROBOT]
    moves = [[("pass", [(1.0, 1)], 0.0), ("go", [(1.0, 2)], 5.0)],
             [("back", [(1.0, 0)], 0.0), ("leave", [(1.0, 2)], 1.0)], []]
    game = explicit_game(owners, moves, targets=[2])
    r = _check_cost(game, "rmin", 5.0)
    assert r.strategy.action(game.initial, 0) == "go"


def test_zero_cost_random_cycle_and_a_cheaper_exit_inside():
    # r1=0: "spin" (0) -> 0.5 r1 / 0.5 h, "walk" (0) -> r2, "exit" (6) -> target;
    # r2=1: "walk" (0) -> r1, "exit" (3) -> target w.p. 0.5, else r1;
    # h=2: "back" (0) -> r1, "leave" (1) -> target.
    # The human always goes back. The robot walks to r2 for free and exits there:
    # v(r2) = 3 + 0.5 v(r1) and v(r1) = v(r2) give v = 6 < 7 (exiting at r1): Rmin = 6.
    # The least fixpoint is 1 (spinning between r1 and h looks free).
    owners = [ROBOT, ROBOT, HUMAN, ROBOT]
    moves = [[("spin", [(0.5, 0), (0.5, 2)], 0.0), ("walk", [(1.0, 1)], 0.0),
              ("exit", [(1.0, 3)], 7.0)],
             [("walk back", [(1.0, 0)], 0.0), ("exit", [(0.5, 3), (0.5, 0)], 3.0)],
             [("back", [(1.0, 0)], 0.0), ("leave", [(1.0, 3)], 1.0)], []]
    game = explicit_game(owners, moves, targets=[3])
    _check_cost(game, "rmin", 6.0)


def test_zero_cost_cycle_rmax_the_human_must_leave():
    # rmax: the human minimises and must accept. r=0: "stall" (0) -> h, "finish" (1) ->
    # target; h=1: "back" (0) -> r, "go" (4) -> target. The robot stalls and the human
    # must pay 4 eventually: Rmax = 4 (the least fixpoint is 1).
    owners = [ROBOT, HUMAN, ROBOT]
    moves = [[("stall", [(1.0, 1)], 0.0), ("finish", [(1.0, 2)], 1.0)],
             [("back", [(1.0, 0)], 0.0), ("go", [(1.0, 2)], 4.0)], []]
    game = explicit_game(owners, moves, targets=[2])
    r = _check_cost(game, "rmax", 4.0)
    assert r.counter_strategy.action((HUMAN, 1), 0) == "go"


@st.composite
def _games_with_free_actions(draw):
    game = draw(ir_games(max_vars=2, max_actions=5))
    free = draw(st.lists(st.booleans(), min_size=len(game.actions),
                         max_size=len(game.actions)))
    assume(any(free))
    actions = tuple(dataclasses.replace(a, cost=0.0) if f else a
                    for a, f in zip(game.actions, free))
    return dataclasses.replace(game, actions=actions)


@pytest.mark.parametrize("objective", ["rmin", "rmax"])
@given(game=_games_with_free_actions())
def test_costs_with_free_actions_equal_exact(objective, game):
    naive = naive_product(game)
    assume(count_strategies(naive) <= 256)
    exact = exact_value(naive, objective)
    plain = explicit.solve(game, objective, epsilon=1e-10)
    sound = explicit.solve(game, objective, epsilon=1e-7, sound=True)
    if math.isinf(float(exact)):
        assert math.isinf(plain.value) and math.isinf(sound.lower)
        return
    exact = float(exact)
    assert plain.value == pytest.approx(exact, rel=1e-6, abs=1e-9)
    assert sound.certified
    assert sound.lower <= exact * (1 + 1e-12) + 1e-12
    assert exact <= sound.upper * (1 + 1e-12) + 1e-12
    # the strategy pair attains the value in the naive chain as well
    product, choice = plain.strategy.product, plain.strategy.choice
    pick_r, pick_h = {}, {}
    for (s, q) in naive.pstates:
        i = product.index_of(s, q)
        c = int(choice[i]) - int(product.row_start[i])
        (pick_r if naive.owner[(s, q)] == ROBOT else pick_h)[(s, q)] = c
    v = float(chain_value(naive, objective, pick_r, pick_h))
    assert v == pytest.approx(exact, rel=1e-6, abs=1e-9)


def test_spoiling_strategy_where_the_cost_is_infinite():
    # rmax: robot at 0 "gamble" (cost 1) -> 0 or human state 1 (0.5 each), "idle" (cost 1)
    # -> 0; the human at 1 can only finish. The robot idles forever: Rmax = +inf, but every
    # robot choice has value +inf, so only the Prob1 complement tells them apart.
    owners = [ROBOT, HUMAN, ROBOT]
    moves = [[("gamble", [(0.5, 0), (0.5, 1)]), ("idle", [(1.0, 0)])],
             [("finish", [(1.0, 2)])], []]
    game = explicit_game(owners, moves, targets=[2])
    r = explicit.solve(game, "rmax")
    assert math.isinf(r.value)
    assert r.strategy.action(game.initial, 0) == "idle"
    product = r.strategy.product
    v = explicit.strategy_values(product, "rmax", robot=r.strategy.choice)
    assert math.isinf(v[product.initial])
