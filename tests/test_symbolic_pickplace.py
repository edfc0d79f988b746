"""The symbolic engine on the paper's pick-and-place game against tests/reference_models.py.

The IR game is built from docs/semantics.md 5.1 by ``benchmarks/scaling.py``; the
reference is an independent explicit model of the same prose. Counts must be
equal exactly (in every variable order), values to 1e-6.
"""

from __future__ import annotations

import pytest

import reference_models as ref
from scaling import pickplace_game

from symsg.symbolic import ORDERS, model_stats, solve


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("n,L,scenario", [(1, 5, "1to1"), (2, 6, "prob"), (3, 7, "1to1"),
                                          (3, 7, "prob"), (2, 6, "lost")])
def test_counts_equal_reference(n, L, scenario, order):
    lost = 0.02 if scenario == "lost" else None
    c = ref.counts(ref.pickplace(n, L, "prob" if lost else scenario, lost))
    s = model_stats(pickplace_game(n, L, scenario), order=order)
    assert (s["states"], s["choices"], s["transitions"], s["deadlocks"]) == \
        (c.states, c.choices, c.transitions, c.deadlocks)


@pytest.mark.parametrize("scenario,expected", [("1to1", 0.0), ("prob", 1.0)])
def test_paper_values_decided_qualitatively(scenario, expected):
    res = solve(pickplace_game(2, 6, scenario), check_strategy=True)
    assert res.value == expected and res.certified and res.iterations == 0
    assert res.stats["strategy_value"] == expected


def test_lost_value_matches_reference_and_strategy_attains_it():
    ex = ref.explore(ref.pickplace(2, 6, "prob", 0.02))
    goal = lambda s: s[1] == s[2] == 5 and s[3] == (2, 3)  # noqa: E731
    expected = ref.reach_values(ex, goal)[0]
    res = solve(pickplace_game(2, 6, "lost"), "pmax", epsilon=1e-8, sound=True,
                check_strategy=True)
    assert res.certified and res.lower - 1e-9 <= expected <= res.upper + 1e-9
    assert abs(res.stats["strategy_value"] - expected) < 1e-6
