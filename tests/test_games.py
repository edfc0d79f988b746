"""The tests' two value oracles (tests/games.py) agree with each other.

``values`` (graph fixpoints, then value iteration in floats) and ``exact_value``
(every pair of pure memoryless strategies, each chain solved over the
rationals) compute the same game value by unrelated means, so each checks the
other on every random game small enough to enumerate.
"""

from __future__ import annotations

import math

from hypothesis import assume, given
from hypothesis import strategies as st

from games import ROLES, close, count_strategies, exact_value, ir_games, naive_product, values


@given(ir_games(max_vars=2, max_domain=3, max_actions=5, costs=st.integers(0, 3)),
       st.sampled_from(sorted(ROLES)))
def test_fixpoint_oracle_equals_exact_oracle(game, objective):
    prod = naive_product(game)
    assume(count_strategies(prod) <= 256)
    exact = exact_value(prod, objective)
    got = values(prod, objective)[prod.initial]
    exact = float(exact)
    assert close(got, exact, 1e-6), (got, exact)


@given(ir_games(max_vars=2, max_actions=5), st.sampled_from(sorted(ROLES)))
def test_oracle_values_are_in_range(game, objective):
    prod = naive_product(game)
    v = values(prod, objective)
    for ps in prod.target:
        assert v[ps] == (1.0 if objective in ("pmax", "pmin") else 0.0)
    if objective in ("pmax", "pmin"):
        assert all(0.0 <= x <= 1.0 for x in v.values())
    else:
        assert all(x >= 0.0 or math.isinf(x) for x in v.values())
