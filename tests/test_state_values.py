"""Per-state values (``Result.values``, the strategy file's entries): every engine's bounds
contain each product state's exact value, and the engines' intervals overlap state by state."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from symsg import auto, explicit, symbolic
from symsg import hybrid
from games import exact_value, ir_games, naive_product

ROOT = Path(__file__).resolve().parent.parent
ENGINES = {"explicit": explicit, "symbolic": symbolic, "hybrid": hybrid, "auto": auto}
OBJECTIVES = ("pmax", "pmin", "rmin", "rmax")


def _slack(x: float) -> float:
    return 1e-9 * max(1.0, abs(x)) if math.isfinite(x) else 0.0


def _contains(bounds, x) -> bool:
    lo, up = bounds
    return lo - _slack(lo) <= x <= up + _slack(up)


@given(ir_games(max_vars=2, max_domain=3, max_actions=5, max_q=3, costs=st.integers(0, 3)),
       st.sampled_from(OBJECTIVES))
def test_state_bounds_contain_the_exact_value_of_every_state(game, objective):
    prod = naive_product(game)
    states = [p for p in prod.pstates if p not in prod.target][:6]
    exact = {p: exact_value(dataclasses.replace(prod, initial=p), objective) for p in states}
    answers = {}
    for name, mod in ENGINES.items():
        res = mod.solve(game, objective, epsilon=1e-6, sound=True, max_iterations=200_000)
        assert res.certified and res.values is not None and res.values.certified, name
        # the initial state's bounds are the result's
        init = res.values.at(*prod.initial)
        assert init is not None and _contains(init, res.lower) and _contains(init, res.upper)
        for p in states:
            b = res.values.at(*p)
            if b is None:
                continue                   # not computed: the initial state was decided
            assert b[0] <= b[1], (name, p, b)
            if exact[p] is not None:
                assert _contains(b, float(exact[p])), (name, objective, p, b, exact[p])
            answers.setdefault(p, {})[name] = b
    for p, per_engine in answers.items():
        for a, (lo, up) in per_engine.items():
            for b, (lo2, up2) in per_engine.items():
                assert lo <= up2 + _slack(up2) and lo2 <= up + _slack(up), (p, per_engine)


def _solve_cli(tmp_path: Path, engine: str, *extra: str) -> dict:
    out = tmp_path / f"{engine}{''.join(extra)}.json"
    d = tmp_path / "lost"
    if not d.exists():
        subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                        "--objects", "2", "--locations", "7", "--scenario", "prob",
                        "--lost", "0.02", "--out", str(d)], check=True, timeout=120)
    r = subprocess.run([sys.executable, "-m", "symsg", "solve", str(d / "problem.pddl"),
                        str(d / "spec.ltlf"), "--engine", engine, "--strategy", str(out),
                        *extra], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return json.loads(out.read_text())


def test_strategy_files_record_certified_bounds_that_agree_across_engines(tmp_path):
    files = {e: _solve_cli(tmp_path, e) for e in ("explicit", "symbolic", "hybrid")}
    key = lambda e: (tuple(e["state"]), e["q"])                         # noqa: E731
    ref = {key(e): e for e in files["explicit"]["entries"]}
    for name, f in files.items():
        assert f["state_values"] == "bounds"
        assert {key(e) for e in f["entries"]} == set(ref)
        for e in f["entries"]:
            assert "value" not in e and e["lower"] <= e["upper"]
            r = ref[key(e)]
            assert e["lower"] <= r["upper"] + 1e-12 and r["lower"] <= e["upper"] + 1e-12
    # undecided states carry real intervals, not only 0/1
    assert any(0 < e["lower"] < 1 for e in files["symbolic"]["entries"])


def test_unsound_strategy_files_label_values_as_estimates(tmp_path):
    f = _solve_cli(tmp_path, "symbolic", "--unsound")
    assert f["state_values"] == "estimates"
    assert all("lower" not in e and "upper" not in e for e in f["entries"])
    assert any(0 < e["value"] < 1 for e in f["entries"])


def test_saved_values_read_back_in_both_formats(tmp_path):
    import symsg

    ex = ROOT / "examples" / "arch"
    problem = symsg.load(ex / "problem.pddl", ex / "spec.ltlf")
    for engine in ("explicit", "symbolic", "hybrid"):
        game = problem.build(engine)
        res = game.solve()
        for fmt in ("json", "dd"):
            path = tmp_path / f"{engine}.{fmt}"
            game.save_strategy(res, path, fmt)
            back = game.load_strategy(path)
            checked = 0
            for state, q, _ in res.strategy.items():
                got = back.bounds(state, q)
                if fmt == "json" and got is None:
                    continue                        # one enabled action: no entry
                assert got == res.values.at(state, q), (engine, fmt, state, q)
                checked += 1
            assert checked > 0, (engine, fmt)
