"""Certified by default: every engine's default answer is proven, and the engines agree.

Random games with zero-cost cycles, probability-1 cycles, deadlocks and end components of
both players; each engine's sound answer must be certified, its interval must contain the
exact rational value of ``games.exact_value`` (when the game is small enough to enumerate
strategies) and overlap every other engine's interval. The two regression games are
random games on which the hybrid engine once reported ``rmin = inf in [lower, inf]``.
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

import symsg
from symsg import auto, explicit, symbolic
from symsg.api import Game
from symsg.errors import IterationLimit
from symsg.model import ir
from symsg import hybrid
from games import exact_value, ir_games, naive_product

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
ENGINES = {"explicit": explicit, "symbolic": symbolic, "hybrid": hybrid, "auto": auto}
OBJECTIVES = ("pmax", "pmin", "rmin", "rmax")
EPS = 1e-6


def _slack(x: float) -> float:
    """Floating-point slack of a comparison with an exact value near ``x``."""
    return 1e-9 * max(1.0, abs(x)) if math.isfinite(x) else 0.0


def _width_ok(lo: float, up: float, reward: bool) -> bool:
    if lo == up:
        return True
    return up - lo <= 2 * EPS * (max(1.0, abs(lo)) if reward else 1.0)


def _certified_answers(game: ir.Game, objective: str) -> dict:
    out = {}
    for name, mod in ENGINES.items():
        res = mod.solve(game, objective, epsilon=EPS, sound=True, max_iterations=200_000)
        assert res.certified, f"{name} {objective}: not certified"
        assert res.lower <= res.value <= res.upper, (name, res.lower, res.value, res.upper)
        assert _width_ok(res.lower, res.upper, objective in ("rmin", "rmax")), \
            (name, res.lower, res.upper)
        out[name] = (res.lower, res.upper)
    return out


def _assert_agree(answers: dict, exact=None) -> None:
    for name, (lo, up) in answers.items():
        if exact is not None:
            x = float(exact)
            assert lo - _slack(x) <= x <= up + _slack(x), (name, lo, x, up)
        for other, (lo2, up2) in answers.items():
            assert lo <= up2 + _slack(up2) and lo2 <= up + _slack(up), (name, other, answers)


@given(ir_games(max_vars=2, max_domain=3, max_actions=6, max_q=3, costs=st.integers(0, 3)),
       st.sampled_from(OBJECTIVES))
def test_every_engine_certifies_the_exact_value(game, objective):
    answers = _certified_answers(game, objective)
    _assert_agree(answers, exact_value(naive_product(game), objective))


@given(ir_games(max_vars=3, max_domain=5, max_actions=12, max_q=4, costs=st.integers(0, 3)),
       st.sampled_from(OBJECTIVES))
def test_certified_intervals_overlap_on_larger_games(game, objective):
    _assert_agree(_certified_answers(game, objective))


def _regression_game(name: str) -> ir.Game:
    text = (DATA / name).read_text(encoding="utf-8")
    body = "\n".join(line for line in text.splitlines() if not line.startswith("#"))
    return eval(body, dict(vars(ir)))  # a repr of frozen IR dataclasses


@pytest.mark.parametrize("name", ["zero_cost_rmin_1.ir", "zero_cost_rmin_2.ir"])
def test_zero_cost_cycles_are_certified_finite(name):
    game = _regression_game(name)
    answers = _certified_answers(game, "rmin")
    ref = explicit.solve(game, "rmin", epsilon=1e-12, sound=True)
    assert ref.certified and math.isfinite(ref.upper)
    _assert_agree(answers, (ref.lower + ref.upper) / 2)


def test_library_default_is_certified():
    d = ROOT / "examples" / "arch"
    res = symsg.load(d / "problem.pddl", d / "spec.ltlf").build().solve()
    assert res.certified and res.bounds == (res.lower, res.upper)
    assert res.lower <= res.value <= res.upper


def test_unsound_results_carry_no_bounds():
    game = _regression_game("zero_cost_rmin_1.ir")
    res = explicit.solve(game, "rmin", epsilon=EPS, sound=False)
    assert not res.certified
    assert res.lower is None and res.upper is None and res.bounds is None


def test_an_iteration_cap_is_a_resource_limit_with_the_lower_bound():
    game = Game(_regression_game("zero_cost_rmin_1.ir"), "explicit")
    with pytest.raises(IterationLimit) as info:
        game.solve("rmin", max_iterations=3)
    lower = info.value.partial["lower"]
    exact = explicit.solve(game.ir, "rmin", epsilon=1e-12, sound=True)
    assert lower is not None and lower <= exact.upper


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "symsg", *args], capture_output=True,
                          text=True, cwd=ROOT, timeout=300)


def _pickplace_lost(tmp_path: Path, objects: int, locations: int) -> Path:
    out = tmp_path / f"lost{objects}x{locations}"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                    "--objects", str(objects), "--locations", str(locations), "--scenario",
                    "prob", "--lost", "0.02", "--out", str(out)], check=True, timeout=120)
    return out


def test_default_solve_is_within_epsilon_of_the_value(tmp_path):
    """pickplace-lost 3 x 7: plain iteration stops ~2e-5 below the value; the default is
    certified and within 1e-6 of the explicit engine's value at epsilon 1e-12."""
    d = _pickplace_lost(tmp_path, 3, 7)
    ref = explicit.solve(symsg.load(d / "problem.pddl", d / "spec.ltlf").build().ir, "pmax",
                         epsilon=1e-12, sound=True)
    assert ref.certified
    exact = (ref.lower + ref.upper) / 2
    r = _cli("solve", str(d / "problem.pddl"), str(d / "spec.ltlf"), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["certified"] is True
    assert out["lower"] - 1e-12 <= exact <= out["upper"] + 1e-12
    assert abs(out["value"] - exact) <= 1e-6
    r = _cli("solve", str(d / "problem.pddl"), str(d / "spec.ltlf"), "--json", "--unsound")
    plain = json.loads(r.stdout)
    assert plain["certified"] is False and plain["lower"] is None and plain["upper"] is None


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "1", "1e-6x"])
def test_epsilon_must_be_in_the_open_unit_interval(value):
    r = _cli("solve", "examples/arch/problem.pddl", f"--epsilon={value}")
    assert r.returncode == 2
    assert "--epsilon" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize("value", ["0", "-5", "many"])
def test_max_iterations_must_be_positive(value):
    r = _cli("solve", "examples/arch/problem.pddl", f"--max-iterations={value}")
    assert r.returncode == 2 and "--max-iterations" in r.stderr


def test_iteration_cap_is_exit_3_with_json(tmp_path):
    d = _pickplace_lost(tmp_path, 3, 7)
    r = _cli("solve", str(d / "problem.pddl"), str(d / "spec.ltlf"), "--engine", "explicit",
             "--max-iterations", "5", "--json")
    assert r.returncode == 3, r.stderr
    out = json.loads(r.stdout)
    assert out["error"] == "resource-limit" and 0.0 <= out["lower"] <= 0.9378339863
