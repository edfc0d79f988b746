"""The hybrid engine against the explicit and symbolic engines, and the DD -> arrays export.

* ``symsg.dd.arrays``: minterm enumeration and vectorised evaluation of random
  ADDs against brute force over all assignments (``Add.eval``).
* shipped examples (through ``symsg.load(...).build("hybrid").solve()``):
  hybrid == explicit (every objective) == symbolic (default objective), values
  to 1e-6, model counts exactly; the hybrid strategy evaluated on the explicit
  product attains the value.
* random IR games (``tests/games.py``): hybrid == explicit == symbolic, sound
  bounds contain the exact value, and the robot's hybrid strategy attains it.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from symsg import explicit, symbolic
from symsg.dd import Manager, arrays
from symsg.errors import InputError
from symsg.model import ir
from symsg import hybrid
from games import close, exact_value, ir_games, naive_product

EXAMPLES = [("arch", "spec.ltlf"), ("deadlock", "spec.ltlf"), ("pickplace", "spec.ltlf"),
            ("pickplace-prob", "spec.ltlf"), ("tictactoe", "spec.ltlf"),
            ("tictactoe", "spec-humanwin.ltlf")]
OBJECTIVES = ("pmax", "pmin", "rmin", "rmax")
COUNTS = ("states", "choices", "transitions", "deadlocks", "product_states")


# ---------------------------------------------------------------- DD -> arrays

@st.composite
def random_adds(draw):
    """A random ADD over 1..6 variables (as a value table), with a random variable order."""
    n = draw(st.integers(1, 6))
    table = draw(st.lists(st.sampled_from([0.0, 0.0, 1.0, 0.5, 2.0]), min_size=1 << n,
                          max_size=1 << n))
    perm = draw(st.permutations(list(range(n))))
    return n, table, perm


def _build(m: Manager, n: int, table):
    f = m.const(0.0)
    for k, val in enumerate(table):
        if val == 0.0:
            continue
        cube = m.true
        for i in range(n):
            x = m.var(i)
            cube = cube & (x if (k >> i) & 1 else ~x)
        f = f + cube * val
    return f


@given(random_adds())
def test_minterms_and_evaluate_equal_brute_force(spec):
    n, table, perm = spec
    m = Manager()
    m.vars(range(n))
    f = _build(m, n, table)
    if n > 1:
        m.set_order(perm)
    nodes = arrays.export(f)
    weights = [1 << i for i in range(n)]
    codes = arrays.minterms(nodes, list(range(n)), weights)
    assert sorted(codes.tolist()) == [k for k, v in enumerate(table) if v != 0.0]
    assignments = np.arange(1 << n)
    got = arrays.evaluate(nodes, 1 << n, lambda var, rows: (assignments[rows] >> var) & 1)
    assert got.tolist() == [f.eval({i: (k >> i) & 1 for i in range(n)}) for k in range(1 << n)]


@given(random_adds(), st.integers(0, 3))
def test_exact_sum_equals_brute_force(spec, extra):
    n, table, perm = spec
    m = Manager()
    m.vars(range(n + extra))
    ints = [float(round(v * 3)) for v in table]
    f = _build(m, n, ints)
    if n > 1:
        m.set_order(perm + list(range(n, n + extra)))
    # every variable outside the support doubles the sum
    assert arrays.exact_sum(f, list(range(n + extra))) == int(sum(ints)) << extra


def test_exact_sum_beyond_double_precision():
    m = Manager()
    xs = m.vars(range(62))
    cube = m.true
    for x in xs:
        cube = cube & x
    f = m.const(1.0) + cube * 1.0            # 1 everywhere, 2 at one assignment
    assert arrays.exact_sum(f, range(62)) == 2 ** 62 + 1      # not a double
    with pytest.raises(ValueError):
        arrays.exact_sum(f, [1, 2])


def test_minterms_rejects_missing_variables():
    m = Manager()
    f = m.var(0) & m.var(1)
    with pytest.raises(ValueError):
        arrays.minterms(arrays.export(f), [0], [1])


# ---------------------------------------------------------------- strategies

def _strategy_choice(product, strategy, player: int) -> np.ndarray:
    """The explicit product's choice index per state that the strategy names."""
    gg = product.game_graph
    choice = product.row_start[:-1].copy()
    for i in np.flatnonzero((product.owner == player) & ~product.target):
        name = strategy.action(gg.state(int(product.state[i])), int(product.q[i]))
        assert name is not None, "the strategy has no choice in a live state of its player"
        names = [product.action_name(c) for c in range(product.row_start[i],
                                                       product.row_start[i + 1])]
        assert name in names, (name, names)
        choice[i] = product.row_start[i] + names.index(name)
    return choice


def check_strategy_attains(game: ir.Game, res, objective: str, expected: float) -> None:
    product = explicit.build(game)
    robot = _strategy_choice(product, res.strategy, ir.ROBOT)
    got = explicit.strategy_values(product, objective, robot=robot)[product.initial]
    assert close(float(got), expected, 1e-5), (got, expected)


# ---------------------------------------------------------------- shipped examples

def _cases():
    for (name, spec), obj in itertools.product(EXAMPLES, OBJECTIVES):
        slow = name == "tictactoe"       # 18 s for pmax alone: in the slow tier
        yield pytest.param(name, spec, obj, id=f"{name}-{spec}-{obj}",
                           marks=[pytest.mark.slow] if slow else [])


@pytest.mark.parametrize("name,spec,objective", list(_cases()))
def test_examples_hybrid_equals_explicit(name, spec, objective, examples):
    problem = examples.problem(name, spec)
    game = problem.build("hybrid")
    try:
        res = game.solve(objective)
    except InputError:      # the objective contradicts the problem's :metric: the engine itself
        res = hybrid.solve(game.ir, objective)
    ref = explicit.solve(game.ir, objective)
    assert res.engine == "hybrid"
    assert close(res.value, ref.value), (res.value, ref.value)
    assert {k: res.stats[k] for k in COUNTS} == {k: ref.stats[k] for k in COUNTS}
    if res.iterations:
        assert res.stats["maybe_states"] == ref.stats["maybe_states"]
    sound = hybrid.solve(game.ir, objective, sound=True)
    assert sound.lower - 1e-9 <= ref.value <= sound.upper + 1e-9 or close(sound.value, ref.value)
    check_strategy_attains(game.ir, res, objective, ref.value)


@pytest.mark.parametrize("name,spec", [pytest.param(n, s, id=f"{n}-{s}",
                                                    marks=[pytest.mark.slow] if n == "tictactoe"
                                                    else [])
                                       for n, s in EXAMPLES])
def test_examples_hybrid_equals_symbolic(name, spec, examples):
    game = examples.game(name, spec)
    obj = game.default_objective or "pmax"
    res = hybrid.solve(game, obj, check_strategy=True)
    ref = symbolic.solve(game, obj, check_strategy=False)
    assert close(res.value, ref.value), (res.value, ref.value)
    assert {k: res.stats[k] for k in COUNTS} == {k: ref.stats[k] for k in COUNTS}
    if "strategy_value" in res.stats:
        assert close(res.stats["strategy_value"], ref.value, 1e-5)


@pytest.mark.slow
def test_tictactoe_hybrid_equals_symbolic_iterated(examples):
    """pmin on tic-tac-toe: values strictly inside (0, 1), both players' choices matter."""
    game = examples.game("tictactoe")
    res = hybrid.solve(game, "pmin")
    ref = symbolic.solve(game, "pmin", check_strategy=False)
    assert res.iterations > 0 and 0.0 < res.value < 1.0
    assert close(res.value, ref.value)


# ---------------------------------------------------------------- random games

@given(ir_games(), st.sampled_from(OBJECTIVES))
def test_random_games_hybrid_equals_explicit_and_symbolic(game, objective):
    ref = explicit.solve(game, objective, epsilon=1e-9)
    res = hybrid.solve(game, objective, epsilon=1e-9, check_strategy=True)
    sym = symbolic.solve(game, objective, epsilon=1e-9, check_strategy=False)
    assert close(res.value, ref.value), (res.value, ref.value)
    assert close(res.value, sym.value), (res.value, sym.value)
    assert {k: res.stats[k] for k in COUNTS} == {k: ref.stats[k] for k in COUNTS}
    check_strategy_attains(game, res, objective, ref.value)
    if "strategy_value" in res.stats:
        assert close(res.stats["strategy_value"], ref.value, 1e-5)


@given(ir_games(max_vars=2, max_domain=3, max_actions=4, max_q=2), st.sampled_from(OBJECTIVES))
def test_random_games_sound_bounds_contain_exact_value(game, objective):
    prod = naive_product(game)
    exact = exact_value(prod, objective, limit=512)
    if exact is None:
        return
    exact = float(exact)
    res = hybrid.solve(game, objective, epsilon=1e-6, sound=True)
    if math.isinf(exact):
        assert math.isinf(res.value)
        return
    assert res.lower - 1e-9 <= exact <= res.upper + 1e-9, (res.lower, exact, res.upper)
    if res.certified:       # costs: relative precision, as the explicit engine's cost iteration
        scale = max(1.0, abs(exact)) if objective in ("rmin", "rmax") else 1.0
        assert res.upper - res.lower <= 2e-6 * scale + 1e-12


def test_strategy_items_cover_live_states(examples):
    """items() lists each live product state of the player once, with the action() answer."""
    game = examples.game("arch")
    res = hybrid.solve(game, "pmax")
    product = explicit.build(game)
    live = {(product.game_graph.state(int(product.state[i])), int(product.q[i]))
            for i in np.flatnonzero((product.owner == ir.ROBOT) & ~product.target)}
    items = list(res.strategy.items())
    keys = [(s, q) for s, q, _ in items]
    assert len(keys) == len(set(keys))
    assert live <= set(keys)
    for s, q, name in items:
        assert res.strategy.action(s, q) == name


@given(ir_games(), st.sampled_from(("rmin", "rmax")), st.data())
def test_random_games_with_free_actions_equal_explicit(game, objective, data):
    """Zero-cost actions (possible zero-cost end components): the same answer as explicit."""
    free = data.draw(st.lists(st.booleans(), min_size=len(game.actions),
                              max_size=len(game.actions)))
    acts = tuple(dataclasses.replace(a, cost=0.0) if f else a for a, f in zip(game.actions, free))
    game = dataclasses.replace(game, actions=acts)
    ref = explicit.solve(game, objective, epsilon=1e-9)
    res = hybrid.solve(game, objective, epsilon=1e-9)
    assert close(res.value, ref.value, 1e-6), (res.value, ref.value)


@given(ir_games(max_vars=2, max_domain=3, max_actions=4, max_q=2), st.sampled_from(OBJECTIVES))
def test_checking_the_strategy_leaves_the_result_alone(game, objective):
    plain = hybrid.solve(game, objective, epsilon=1e-6, sound=True)
    checked = hybrid.solve(game, objective, epsilon=1e-6, sound=True, check_strategy=True)
    assert (checked.value, checked.lower, checked.upper) == (plain.value, plain.lower, plain.upper)
    if plain.iterations and "strategy_bounds" in checked.stats:
        lo, up = checked.stats["strategy_bounds"]
        # an optimal strategy's value is the game's: the two intervals overlap
        assert lo <= plain.upper + 1e-9 * max(1.0, abs(plain.upper)) or math.isinf(lo)
