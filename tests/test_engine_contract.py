"""The engine interface (``symsg.model.solution``), checked over every registered engine.

Every engine of ``symsg.api.ENGINES`` takes the same options with the same defaults,
counts the same reachable game, and returns a certified result with a strategy that
names enabled actions. Value agreement on random games is test_certified's.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

import symsg
from symsg import api
from symsg.model import ir
from symsg.model.semantics import initial_product

ROOT = Path(__file__).resolve().parent.parent
OPTIONS = {"epsilon": 1e-6, "sound": False, "timeout": None, "max_memory": None,
           "max_iterations": 1_000_000, "check_strategy": False}
COUNTS = ("states", "choices", "transitions", "deadlocks", "product_states")


@pytest.fixture(scope="module")
def arch():
    d = ROOT / "examples" / "arch"
    return symsg.load(d / "problem.pddl", d / "spec.ltlf").build().ir


@pytest.mark.parametrize("name", sorted(api.ENGINES))
def test_every_engine_takes_the_same_options(name):
    params = inspect.signature(api.engine_module(name).solve).parameters
    for option, default in OPTIONS.items():
        assert option in params, f"{name}.solve has no {option}"
        assert params[option].default == default, (name, option, params[option].default)
    assert set(inspect.signature(api.engine_module(name).model_stats).parameters) >= \
        {"timeout", "max_memory"}


@pytest.mark.parametrize("name", sorted(api.ENGINES))
def test_every_engine_counts_and_certifies_alike(name, arch):
    mod = api.engine_module(name)
    ref = api.engine_module("explicit").model_stats(arch)
    stats = mod.model_stats(arch)
    assert {k: stats[k] for k in COUNTS} == {k: ref[k] for k in COUNTS}
    res = mod.solve(arch, "pmax", sound=True, check_strategy=True)
    assert res.certified and res.lower <= res.value <= res.upper
    assert res.upper - res.lower <= 1e-6
    lo, up = res.stats["strategy_bounds"]
    assert lo <= res.upper + 1e-9 and res.lower <= up + 1e-9   # the strategy is optimal
    state, q = initial_product(arch)
    assert state[arch.turn_var] == ir.ROBOT            # the robot moves first in arch
    enabled = {a.name for a in arch.actions if a.player == ir.ROBOT
               and ir.evaluate(a.guard, state)}
    assert res.strategy.action(state, q) in enabled
