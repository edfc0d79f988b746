"""The benchmark harness (benchmarks/harness.py, run.py), its plots and the report.

Runs the real harness (``symsg solve --json`` as child processes) on pick-and-place
2 x 5, both scenarios and both engines, into a temporary results folder, and checks
the CSV against facts that do not come from the code under test: docs/semantics.md 5.1's
known values (Pmax 0 in "1to1", 1 in "prob") and the state, choice and transition
counts of the independent reference enumerator (tests/reference_models.py). The
PRISM-games peer path is checked with a stand-in ``prism`` script that prints a log
in PRISM's documented output format, and the log parser on a captured sample.
"""

from __future__ import annotations

import csv
import importlib.util
import json
import math
import os
import stat
import sys
from pathlib import Path

import pytest

import generate as GEN
import harness as HARNESS
import hybrid as HYBRID
import plot as PLOT
import reference_models as R
import run as RUN
import scaling as SCALING

ROOT = Path(__file__).resolve().parent.parent


def _rows(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """One harness run: pickplace 1x4 and 2x5, 1to1 and prob, symbolic and explicit."""
    tmp = tmp_path_factory.mktemp("bench")
    argv = ["pickplace", "--sizes", "1x4,2x5", "--results-dir", str(tmp / "res"),
            "--cache", str(tmp / "cache"), "--timeout", "120", "--memory", "6G"]
    code = RUN.main(argv)
    return tmp, argv, code


def test_harness_writes_every_column_and_row(sweep):
    tmp, _, code = sweep
    assert code == 0
    path = tmp / "res" / "pickplace.csv"
    with path.open() as fh:
        header = next(csv.reader(fh))
    assert header == RUN.COLUMNS
    rows = _rows(path)
    assert sorted((r["objects"], r["locations"], r["scenario"], r["engine"]) for r in rows) == \
        sorted((n, l, s, e) for n, l in (("1", "4"), ("2", "5")) for s in ("1to1", "prob")
               for e in ("symbolic", "explicit"))
    assert all(r["status"] == "ok" for r in rows), [r["error"] for r in rows]
    data = json.loads((tmp / "res" / "pickplace.json").read_text())
    assert [d["instance"] for d in data] == [r["instance"] for r in rows]


def test_harness_values_are_the_known_ones(sweep):
    rows = _rows(sweep[0] / "res" / "pickplace.csv")
    for r in rows:
        expected = {"1to1": 0.0, "prob": 1.0}[r["scenario"]]
        assert float(r["value"]) == pytest.approx(expected, abs=1e-9)
        assert float(r["lower"]) <= float(r["value"]) <= float(r["upper"])
        assert r["engines_agree"] == "True"
        assert r["objective"] == "pmax"


def test_harness_counts_equal_the_reference_model(sweep):
    rows = _rows(sweep[0] / "res" / "pickplace.csv")
    for r in rows:
        ref = R.counts(R.pickplace(int(r["objects"]), int(r["locations"]), r["scenario"]))
        got = (int(r["states"]), int(r["choices"]), int(r["transitions"]), int(r["deadlocks"]))
        assert got == (ref.states, ref.choices, ref.transitions, ref.deadlocks), r["engine"]


def test_harness_records_phases_and_memory(sweep):
    rows = _rows(sweep[0] / "res" / "pickplace.csv")
    for r in rows:
        total, model, synth = (float(r[k]) for k in ("time_total_s", "time_model_s", "time_synth_s"))
        assert 0 < model + synth <= total
        assert float(r["peak_rss_mb"]) > 10 and float(r["wait4_rss_mb"]) > 10
        if r["engine"] == "symbolic":
            assert json.loads(r["dd_nodes"])["reach"] > 0


def test_harness_resumes_without_rerunning(sweep):
    tmp, argv, _ = sweep
    before = _rows(tmp / "res" / "pickplace.csv")
    assert RUN.main(argv) == 0
    after = _rows(tmp / "res" / "pickplace.csv")
    assert [(r["instance"], r["engine"], r["time_total_s"]) for r in after] == \
        [(r["instance"], r["engine"], r["time_total_s"]) for r in before]


def test_plots_are_written(sweep):
    pytest.importorskip("matplotlib")
    tmp = sweep[0]
    assert PLOT.main(["pickplace-1to1", "pickplace-prob", "--results-dir", str(tmp / "res")]) == 0
    for name in ("pickplace-1to1", "pickplace-prob"):
        for suffix in ("time", "memory"):
            png = tmp / "res" / f"{name}-{suffix}.png"
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_curves_hold_every_engine_and_the_peers(sweep):
    """The chart's points are the sweep's rows and the reference files' rows, one line
    per object count, PRISM-games' stopped runs apart."""
    res = sweep[0] / "res"
    ref = ROOT / "benchmarks" / "reference"
    got = {c.label: c for c in PLOT.curves("pickplace-prob", "time", res, ref)}
    sweep_rows = [r for r in _rows(res / "pickplace.csv") if r["scenario"] == "prob"]
    for engine in ("symbolic", "explicit"):
        mine = {(int(r["objects"]), float(r["states"])): float(r["time_total_s"])
                for r in sweep_rows if r["engine"] == engine}
        curve = got[f"symsg {engine}"]         # the sweep ran certified (the default)
        assert {(o, x): y for o, pts in curve.points.items() for x, y in pts.items()} == mine
    prism = [r for r in HARNESS.read_csv(ref / "prism-games-3.2.4.csv")
             if r["family"] == "pickplace" and r["scenario"] == "prob"]
    peer = got["PRISM-games mtbdd, eps 1e-10"]
    assert sorted(peer.points[5].items()) == sorted(
        (float(r["states"]), float(r["wall_s"])) for r in prism if r["status"] == "ok")
    assert set(peer.stopped) == {float(r["states"]) for r in prism if r["status"] != "ok"}
    paper = got["paper (PRISM-games, authors' machine)"]
    assert set(paper.points) == {3}          # Table I: three objects; Table II is 1to1 only
    memory = {c.label for c in PLOT.curves("pickplace-prob", "memory", res, ref)}
    assert "paper (PRISM-games, authors' machine)" not in memory


# ---------------------------------------------------------------- the PRISM-games peer

PRISM_SAMPLE = """\
PRISM-games
===========

Version: 3.2.4
Date: Tue Dec 01 10:00:00 CET 2026
Command line: prism -importmodel model.all model.props -prop 1 -ex

Importing model (SMG) from "model.tra", "model.sta", "model.lab", "model.trew"...

Parsing properties file "model.props"...

4 properties:
(1) <<1>> Pmax=? [ F "accept" ]
(2) <<1>> Pmin=? [ F "accept" ]
(3) <<1>> R{"cost"}min=? [ F "accept" ]
(4) <<1>> R{"cost"}max=? [ F "accept" ]

---------------------------------------------------------------------

Model checking: <<1>> Pmax=? [ F "accept" ]

Building model...

Time for model construction: 1.912 seconds.

Type:        SMG
States:      9200 (1 initial)
Transitions: 64312

Starting probabilistic reachability (max/min)...
Prob0 (maxmin) took 0.412 seconds.
Prob1 (maxmin) took 1.871 seconds.
Value in the initial state: 0.9990975

Time for model checking: 2.515 seconds.

Result: 0.9990975 (exact floating point)
"""


def test_prism_log_parser_on_a_sample():
    got = RUN.parse_prism_output(PRISM_SAMPLE)
    assert got["peer_value"] == pytest.approx(0.9990975)
    assert got["peer_build_s"] == pytest.approx(1.912)
    assert got["peer_check_s"] == pytest.approx(2.515)
    inf = RUN.parse_prism_output(PRISM_SAMPLE.replace("Result: 0.9990975", "Result: Infinity"))
    assert math.isinf(inf["peer_value"])
    err = RUN.parse_prism_output("Error: Could not open file \"model.tra\".\n")
    assert err["peer_value"] is None and "Could not open" in err["error"]


def _fake_prism(tmp: Path, value: str) -> Path:
    script = tmp / "prism"
    script.write_text(
        "#!/bin/sh\n"
        "# stand-in for PRISM-games: checks that the exported files are there\n"
        'case "$2" in *.all) ;; *) echo "Error: expected model.all"; exit 1;; esac\n'
        'dir=$(dirname "$2")\n'
        'for f in tra sta lab; do [ -s "$dir/model.$f" ] || { echo "Error: no model.$f"; exit 1; }; done\n'
        f"echo 'Time for model construction: 0.5 seconds.'\n"
        f"echo 'Result: {value} (exact floating point)'\n")
    script.chmod(script.stat().st_mode | stat.S_IXUSR)
    return script


@pytest.mark.skipif(os.name != "posix", reason="the stand-in peer is a shell script")
def test_prism_peer_value_is_recorded_and_compared(tmp_path):
    prism = _fake_prism(tmp_path, "0.0")
    argv = ["pickplace", "--sizes", "2x5", "--scenarios", "1to1,prob", "--engines", "explicit",
            "--results-dir", str(tmp_path / "res"), "--cache", str(tmp_path / "cache"),
            "--prism", str(prism)]
    assert RUN.main(argv) == 0
    rows = {r["scenario"]: r for r in _rows(tmp_path / "res" / "pickplace.csv")}
    assert rows["1to1"]["peer"] == "prism-games"
    assert float(rows["1to1"]["peer_value"]) == 0.0
    assert rows["1to1"]["peer_mismatch"] == "False"   # ours is 0 too
    assert rows["prob"]["peer_mismatch"] == "True"    # ours is 1, the stand-in said 0


# ---------------------------------------------------------------- pure helpers

def test_solve_output_of_a_resource_limit_keeps_the_partial_bounds():
    err = ('symsg: time limit\nsymsg: partial result: {"lower": 0.25, "upper": 0.75, '
           '"iterations": 12}\n')
    row = RUN.parse_solve_output(HARNESS.Child(3, "", err, 2.0, 100.0))
    assert (row["status"], row["lower"], row["upper"], row["iterations"]) == ("limit", 0.25, 0.75, 12)
    killed = RUN.parse_solve_output(HARNESS.Child(None, "", "", 2.0, 100.0))
    assert killed["status"] == "timeout"


def test_median_row_takes_medians_of_times():
    runs = [{"status": "ok", "time_total_s": t, "peak_rss_mb": m, "value": 0.5}
            for t, m in ((3.0, 10.0), (1.0, 30.0), (2.0, 20.0))]
    row = RUN.median_row(runs)
    assert (row["time_total_s"], row["peak_rss_mb"], row["repeats"]) == (2.0, 20.0, 3)


def test_tasks_of_each_family():
    assert [t.objective for t in RUN.family_tasks("tictactoe", None)] == ["pmax", "pmin"]
    assert [t.spec for t in RUN.family_tasks("tictactoe", None)] == ["spec.ltlf", "spec-humanwin.ltlf"]
    assert [t.objective for t in RUN.family_tasks("deadlock", None)] == ["rmin", "pmax"]
    assert [t.objective for t in RUN.family_tasks("pickplace", "rmax")] == ["rmax"]
    both = RUN.family_tasks("pickplace", None, ("paper", "per-object"))
    assert [(t.name, t.spec) for t in both] == [("pmax", "spec.ltlf"),
                                                ("per-object-pmax", "spec-per-object.ltlf")]


def test_per_object_task_is_a_conjunction_of_each_objects_goal(tmp_path):
    """The generated per-object spec names exactly the problem's goal atoms, one F each."""
    files = GEN.pickplace(3, 7)
    spec = files["spec-per-object.ltlf"].splitlines()[-1]
    assert spec == "F (at o0 l2) & F (at o1 l3) & F (at o2 l4)"
    goal = files["problem.pddl"].split("(:goal")[1]
    assert all(f"(at o{i} l{i + 2})" in goal for i in range(3))
    assert "spec-per-object.ltlf" not in GEN.pickplace(3, 5)     # o2 has no goal location


def test_sound_rows_agree_when_their_intervals_meet():
    def row(engine, lo, hi, mode="sound"):
        return {"status": "ok", "instance": "i", "task": "pmax", "mode": mode, "engine": engine,
                "lower": lo, "upper": hi, "value": (lo + hi) / 2}
    meet = [row("symbolic", 0.50, 0.51), row("explicit", 0.505, 0.52)]
    apart = [row("symbolic", 0.50, 0.51), row("explicit", 0.52, 0.53)]
    RUN.mark_agreement(meet)
    RUN.mark_agreement(apart)
    assert [r["engines_agree"] for r in meet] == [True, True]
    assert [r["engines_agree"] for r in apart] == [False, False]
    plain = [row("symbolic", 0.5, 0.5, "plain"), row("explicit", 0.5 + 2e-6, 0.5 + 2e-6, "plain")]
    RUN.mark_agreement(plain)
    assert plain[0]["engines_agree"] is False


# ---------------------------------------------------------------- the shared child runner

def _python(code: str) -> list[str]:
    return [sys.executable, "-c", code]


def test_child_is_killed_at_the_timeout():
    child = HARNESS.run_child(_python("import time; time.sleep(30)"), timeout=0.5)
    assert child.killed and child.returncode is None
    assert 0.5 <= child.wall_s < 10


def test_child_output_exit_code_and_peak_memory():
    # the child holds 200 MiB, so wait4's peak RSS must be at least that much
    code = ("import sys, json; b = bytearray(200 * 2**20); b[::4096] = b'x' * len(b[::4096]); "
            "print('noise'); print(json.dumps({'states': 7})); sys.exit(3)")
    child = HARNESS.run_child(_python(code), timeout=60)
    assert child.returncode == 3 and not child.killed
    assert HARNESS.last_json(child.stdout) == {"states": 7}
    assert child.maxrss_mb >= 200


def test_child_address_space_limit_is_enforced():
    code = "b = bytearray(2 * 2**30)"        # 2 GiB under a 1 GiB address space
    child = HARNESS.run_child(_python(code), timeout=60, memory=1 << 30)
    assert child.returncode == 1 and "MemoryError" in child.stderr
    free = HARNESS.run_child(_python("b = bytearray(2**20)"), timeout=60, memory=1 << 30)
    assert free.returncode == 0


def test_results_files_round_trip(tmp_path):
    rows = [{"a": 1, "b": {"x": 2}, "extra": "left out"}, {"a": "", "b": [1, 2]}]
    path = HARNESS.write_csv(tmp_path / "r.csv", ["a", "b"], rows)
    path.write_text("# a note above the header\n" + path.read_text())
    back = HARNESS.read_csv(path)
    assert back == [{"a": "1", "b": '{"x": 2}'}, {"a": "", "b": "[1, 2]"}]
    assert not (tmp_path / "r.csv.tmp").exists()
    assert HARNESS.read_csv(tmp_path / "absent.csv") == []


def test_sizes_and_last_lines():
    assert [HARNESS.parse_size(t) for t in ("8G", "1.5g", "512M", "64K", "100")] == \
        [8 << 30, 3 << 29, 512 << 20, 64 << 10, 100]
    assert HARNESS.last_json("x\n[1, 2]\n") is None and HARNESS.last_json("") is None
    assert HARNESS.last_line("a\n\nb  \n\n") == "b"


# ---------------------------------------------------------------- the reproduction report

REPORT = ROOT / "papers" / "icra2024-stochastic-games"


def _make_report():
    spec = importlib.util.spec_from_file_location("make_report", REPORT / "make_report.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_report_is_what_make_report_writes(tmp_path):
    """The committed README is make_report.py's output on the committed results: rerunning
    it changes nothing, and --check says so (exit 0), and notices a stale table (exit 1)."""
    copy = tmp_path / "README.md"
    text = (REPORT / "README.md").read_text(encoding="utf-8")
    copy.write_text(text, encoding="utf-8")
    mk = _make_report()
    assert mk.main(["--check", "--readme", str(copy)]) == 0
    assert mk.main(["--readme", str(copy)]) == 0
    assert copy.read_text(encoding="utf-8") == text
    stale = text.replace("| II | 1to1 | 5 | 4 | 148 | = | 387 | = |", "| II | 1to1 | 5 | 4 | 1 | = | 1 | = |")
    assert stale != text
    copy.write_text(stale, encoding="utf-8")
    assert mk.main(["--check", "--readme", str(copy)]) == 1


def test_committed_counts_are_the_papers():
    """docs/semantics.md 5.1 reproduces the paper's games exactly: every row of its Tables I
    and II has a committed symsg run with the same states and transitions."""
    paper = HARNESS.read_csv(ROOT / "benchmarks" / "reference" / "paper-tables.csv")
    assert len(paper) == 14 and {r["table"] for r in paper} == {"I", "II"}
    ours = {(r["instance"], r["engine"]): r
            for r in HARNESS.read_csv(ROOT / "benchmarks" / "results" / "pickplace.csv")
            if r["status"] == "ok"}
    for p in paper:
        name = f"pickplace-{p['scenario']}-{p['objects']}x{p['locations']}"
        for engine in ("symbolic", "explicit"):
            r = ours[(name, engine)]
            assert (int(r["states"]), int(r["transitions"])) == \
                (int(p["states"]), int(p["transitions"])), (name, engine)


def test_paper_rows_match_the_reference_model_where_it_enumerates():
    """The paper's small rows against the independent enumerator (not symsg's code)."""
    for p in HARNESS.read_csv(ROOT / "benchmarks" / "reference" / "paper-tables.csv"):
        if int(p["states"]) <= 10_000:
            ref = R.counts(R.pickplace(int(p["objects"]), int(p["locations"]), p["scenario"]))
            assert (ref.states, ref.transitions) == (int(p["states"]), int(p["transitions"]))


def test_quick_sweep_covers_every_row_of_the_papers_tables():
    quick = set(RUN.QUICK["pickplace"])
    assert {f"{n}x8" for n in range(1, 6)} <= quick          # Fig. 3: 8 locations, 1-5 objects
    for p in HARNESS.read_csv(ROOT / "benchmarks" / "reference" / "paper-tables.csv"):
        assert f"{p['objects']}x{p['locations']}" in quick


# ---------------------------------------------------------------- the other runners

def test_scaling_runner_rows_through_the_harness(tmp_path):
    """scaling.py's child runs (IR built in Python) on pickplace-lost 2 x 5: the state
    count is the reference enumerator's, and the two engines' certified intervals meet."""
    stem = tmp_path / "scaling"            # an absolute stem puts the files under tmp_path
    SCALING.main(["--sizes", "2x5", "--scenarios", "lost", "--timeout", "120",
                  "--engines", "explicit-sound,symbolic-sound", "--repeat", "2",
                  "--out", str(stem)])
    rows = {r["engine"]: r for r in _rows(stem.with_suffix(".csv"))}
    assert set(rows) == {"explicit-sound", "symbolic-sound"}
    for r in rows.values():        # two runs each, the row's time their median
        runs = json.loads(r["time_total_runs_s"])
        assert int(r["repeats"]) == len(runs) == 2
        assert float(r["time_total_s"]) == pytest.approx(sum(runs) / 2, abs=1e-6)
    ref = R.counts(R.pickplace(2, 5, "prob", lost=0.02))
    for r in rows.values():
        assert r["status"] == "ok" and int(r["states"]) == ref.states
        assert float(r["peak_rss_mb"]) > 10 and float(r["load_avg"]) >= 0
    assert RUN.overlap(rows["explicit-sound"], rows["symbolic-sound"])


def test_hybrid_runner_rows_through_the_harness(tmp_path):
    """hybrid.py on pickplace-lost 2 x 5: hybrid iterates the explicit engine's equations on
    fewer states, so the plain values are equal; the ratios name both."""
    out = tmp_path / "hybrid"
    assert HYBRID.main(["--lost-sizes", "2x5", "--paper-sizes", "", "--timeout", "120",
                        "--lost-engines", "explicit,hybrid", "--cache", str(tmp_path / "c"),
                        "--out", str(out)]) == 0
    rows = {r["engine"]: r for r in _rows(out.with_suffix(".csv"))}
    assert [rows[e]["status"] for e in ("explicit", "hybrid")] == ["ok", "ok"]
    assert float(rows["hybrid"]["value"]) == pytest.approx(float(rows["explicit"]["value"]),
                                                           abs=1e-9)
    assert int(rows["hybrid"]["maybe_states"]) < int(rows["hybrid"]["states"])
    ratios = json.loads(out.with_suffix(".json").read_text())["ratios"]
    assert any("hybrid/explicit" in line for line in ratios)
