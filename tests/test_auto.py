"""The automatic engine choice: every path it can take gives the explicit engine's answer.

The choice itself is steered by monkeypatching the thresholds of ``symsg.auto.engine``
(compression, step cost, memory), so that each path (decided,
converged in the probe, symbolic after the probe, hybrid, out of memory ->
symbolic) runs on shipped examples and on random games, and is checked
against the explicit engine (an independent implementation).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from symsg import explicit
from symsg.auto import engine as auto
from games import close, ir_games

ROOT = Path(__file__).resolve().parent.parent
OBJECTIVES = ("pmax", "pmin", "rmin", "rmax")
COUNTS = ("states", "choices", "transitions", "deadlocks", "product_states")

#: path name -> module attributes that force it
PATHS = {
    "default": {},
    "explicit": {"EXPLICIT_STATES": 10 ** 18},
    "probe": {"EXPLICIT_STATES": 0},
    "symbolic": {"COMPRESSION": 1e-12, "NS_PER_TRANSITION": 1e12,
                 "PROBE_ITERATIONS": 2, "EXPLICIT_STATES": 0},
    "hybrid": {"COMPRESSION": 1e12, "PROBE_ITERATIONS": 2, "EXPLICIT_STATES": 0},
    "memory": {"MEMORY_SHARE": 0.0, "EXPLICIT_STATES": 0},
}


def _solve(path: str, game, objective: str, **kw):
    with pytest.MonkeyPatch.context() as mp:
        for k, v in PATHS[path].items():
            mp.setattr(auto, k, v)
        return auto.solve(game, objective, **kw)


@pytest.mark.parametrize("name", ["pickplace", "pickplace-prob"])
def test_decided_examples_stay_symbolic(name, examples):
    game = examples.game(name)
    res = _solve("probe", game, "pmax")
    ref = explicit.solve(game, "pmax")
    assert res.engine == "auto(symbolic)"
    assert res.iterations == 0 and res.certified
    assert res.stats["engine_choice"]["iterate"] == "none"
    assert close(res.value, ref.value)
    assert {k: res.stats[k] for k in COUNTS} == {k: ref.stats[k] for k in COUNTS}


@pytest.mark.parametrize("path,engine", [("symbolic", "auto(symbolic)"),
                                         ("hybrid", "auto(hybrid)"),
                                         ("memory", "auto(symbolic)")])
@pytest.mark.parametrize("sound", [False, True])
def test_forced_paths_on_deadlock_example(path, engine, sound, examples):
    game = examples.game("deadlock")
    res = _solve(path, game, "pmax", sound=sound)
    ref = explicit.solve(game, "pmax")
    assert res.engine == engine
    choice = res.stats["engine_choice"]
    assert choice["iterate"] == engine[5:-1]
    assert choice["reason"]
    if path == "memory":
        assert "budget" in choice["reason"]
    else:
        assert choice["probe_iterations"] == 2
    assert close(res.value, ref.value, 1e-5)
    if sound:
        assert res.lower - 1e-9 <= ref.value <= res.upper + 1e-9
        assert res.certified and res.upper - res.lower <= 2e-6


@pytest.mark.parametrize("name", ["deadlock", "tictactoe"])
def test_small_models_go_explicit_by_their_domains(name, examples):
    game = examples.game(name)
    res = auto.solve(game, "pmax", sound=True)
    ref = explicit.solve(game, "pmax", sound=True)
    assert res.engine == "auto(explicit)"
    assert "product of the variables' domains" in res.stats["engine_choice"]["reason"]
    assert res.certified and res.lower <= ref.upper and ref.lower <= res.upper


def test_small_reachable_product_goes_explicit(examples):
    """deadlock: 3,600 product states by its domains, 1,700 reachable."""
    game = examples.game("deadlock")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(auto, "EXPLICIT_STATES", 2000)
        res = auto.solve(game, "pmax")
    assert res.engine == "auto(explicit)"
    assert "1,700 reachable product states" in res.stats["engine_choice"]["reason"]
    assert {k: res.stats[k] for k in COUNTS} == \
        {k: v for k, v in explicit.solve(game, "pmax").stats.items() if k in COUNTS}


def test_probe_convergence_finishes_symbolically(examples):
    game = examples.game("arch")             # pmax converges in 7 iterations
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(auto, "COMPRESSION", 1e-12)   # keep probing however large the ADD
        mp.setattr(auto, "PROBE_MIN_S", 1e6)
        mp.setattr(auto, "EXPLICIT_STATES", 0)
        res = auto.solve(game, "pmax")
    ref = explicit.solve(game, "pmax")
    assert res.engine == "auto(symbolic)"
    assert "converged" in res.stats["engine_choice"]["reason"]
    assert close(res.value, ref.value)


def test_hybrid_choice_reports_measurements(examples):
    game = examples.game("deadlock")
    res = _solve("hybrid", game, "pmax", check_strategy=True)
    choice = res.stats["engine_choice"]
    assert choice["maybe_states"] == res.stats["maybe_states"] > 0
    assert len(choice["probe_value_nodes"]) == choice["probe_iterations"]
    assert choice["hybrid_bytes_estimate"] <= choice["memory_budget"]
    assert close(res.stats["strategy_value"], res.value, 1e-5)


@given(ir_games(), st.sampled_from(OBJECTIVES), st.sampled_from(sorted(PATHS)), st.booleans())
def test_random_games_auto_equals_explicit(game, objective, path, sound):
    ref = explicit.solve(game, objective, epsilon=1e-9)
    res = _solve(path, game, objective, epsilon=1e-9 if not sound else 1e-7, sound=sound)
    assert close(res.value, ref.value, 1e-6), (path, res.value, ref.value)
    assert {k: res.stats[k] for k in COUNTS} == {k: ref.stats[k] for k in COUNTS}
    assert res.engine in ("auto(symbolic)", "auto(hybrid)", "auto(explicit)")
    if sound and not math.isinf(ref.value):
        # against the explicit engine's certified interval: its plain value (epsilon 1e-9,
        # relative for costs) can itself be 2e-9 below a cost of 6, below a sound lower bound
        exact = explicit.solve(game, objective, epsilon=1e-12, sound=True)
        assert exact.certified
        assert res.lower - 1e-9 <= exact.upper and exact.lower <= res.upper + 1e-9


def test_cli_json_reports_engine_choice(examples):
    d = ROOT / "examples" / "deadlock"
    out = subprocess.run([sys.executable, "-m", "symsg", "solve", str(d / "problem.pddl"),
                          str(d / "spec.ltlf"), "--engine", "auto", "--objective", "pmax",
                          "--json", "-q"], capture_output=True, text=True, timeout=120, cwd="/")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["engine"].startswith("auto(")
    assert data["engine_choice"]["iterate"] in ("symbolic", "hybrid", "explicit")
    ref = explicit.solve(examples.game("deadlock"), "pmax")
    assert close(data["value"], ref.value)
