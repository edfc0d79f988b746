"""The command line as a user meets it: subprocesses, exit codes, JSON fields, no tracebacks."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"


# Subprocesses run outside the source tree, as a user's would: they import the installed
# package (tests/test_checkout.py runs the commands from the repository root).
NEUTRAL = "/"


def symsg(*args, input=None, timeout=300, cwd=NEUTRAL):
    return subprocess.run([sys.executable, "-m", "symsg", *map(str, args)], capture_output=True,
                          text=True, input=input, timeout=timeout, cwd=cwd)


def test_no_arguments_is_a_usage_error():
    r = symsg()
    assert r.returncode == 2
    assert "usage" in (r.stdout + r.stderr).lower()


def test_solve_without_problem_explains_what_it_needs():
    r = symsg("solve")
    assert r.returncode == 2
    assert "missing PROBLEM" in r.stderr and "example:" in r.stderr
    assert "Traceback" not in r.stderr


def test_unknown_option_and_missing_file_exit_2_without_traceback(tmp_path):
    r = symsg("solve", "x.pddl", "--frobnicate")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    r = symsg("solve", tmp_path / "nope.pddl")
    assert r.returncode == 2 and "no such problem file" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize("cmd", ["solve", "info", "export", "dfa", "simulate"])
def test_every_subcommand_help_shows_a_worked_example(cmd):
    r = symsg(cmd, "--help")
    assert r.returncode == 0
    assert "example:" in r.stdout and f"symsg {cmd}" in r.stdout


def test_internal_error_exit_1_and_traceback_only_with_debug():
    code = ("import sys, symsg.cli as c\n"
            "c.COMMANDS['dfa'] = lambda a: 1 / 0\n"
            "sys.exit(c.main(sys.argv[1:]))\n")
    r = subprocess.run([sys.executable, "-c", code, "dfa", "x.ltlf"], capture_output=True, text=True,
                       cwd=NEUTRAL)
    assert r.returncode == 1 and "internal error" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([sys.executable, "-c", code, "dfa", "x.ltlf", "--debug"], capture_output=True,
                       text=True, cwd=NEUTRAL)
    assert r.returncode == 1 and "Traceback" in r.stderr and "ZeroDivisionError" in r.stderr


def test_size_parsing():
    from symsg.cli import UsageError, parse_size

    assert parse_size("4G") == 4 * 2**30
    assert parse_size("500M") == 500 * 2**20
    assert parse_size("1024") == 1024
    with pytest.raises(UsageError):
        parse_size("lots")


SOLVE_FIELDS = {"value", "lower", "upper", "objective", "engine", "states", "choices",
                "transitions", "product_states", "iterations", "time_s"}


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_solve_json_has_the_documented_fields(engine):
    r = symsg("solve", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--engine", engine,
              "--json", "--sound")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert SOLVE_FIELDS <= data.keys()
    assert data["lower"] <= data["value"] <= data["upper"]
    assert data["upper"] - data["lower"] <= 1e-6 + 1e-12
    assert data["engine"] == engine and data["objective"] == "pmax"


def test_engines_agree_through_the_cli():
    vals = {}
    for engine in ("explicit", "symbolic"):
        r = symsg("solve", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--engine", engine,
                  "--json")
        assert r.returncode == 0, r.stderr
        vals[engine] = json.loads(r.stdout)
    for k in ("states", "choices", "transitions", "product_states"):
        assert vals["explicit"][k] == vals["symbolic"][k], k
    assert abs(vals["explicit"]["value"] - vals["symbolic"]["value"]) <= 1e-6


def test_info_json_fields_and_demo():
    r = symsg("info", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert {"states", "choices", "transitions", "deadlocks", "product_states", "variables"} <= data.keys()
    r = symsg("demo", "--json", cwd="/")
    assert r.returncode == 0, r.stderr
    assert 0.0 <= json.loads(r.stdout)["value"] <= 1.0


def test_dfa_json_fields():
    r = symsg("dfa", EX / "arch" / "spec.ltlf", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert {"states", "initial", "accepting", "atoms", "transitions"} <= d.keys()
    assert all({"from", "to", "guard"} <= t.keys() for t in d["transitions"])


def test_strategy_file_and_simulation_agree_with_the_value(tmp_path):
    strat = tmp_path / "s.json"
    r = symsg("solve", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--engine",
              "explicit", "--json", "--strategy", strat)
    assert r.returncode == 0, r.stderr
    value = json.loads(r.stdout)["value"]
    r = symsg("simulate", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--strategy",
              strat, "--human", "adversarial", "--runs", "2000", "--seed", "1", "--json")
    assert r.returncode == 0, r.stderr
    lo, hi = json.loads(r.stdout)["ci95"]
    assert lo - 0.02 <= value <= hi + 0.02


def test_interactive_simulation_through_a_pipe(tmp_path):
    strat = tmp_path / "s.json"
    r = symsg("solve", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--engine",
              "explicit", "--strategy", strat)
    assert r.returncode == 0, r.stderr
    # a wrong answer first (must be rejected and asked again), then always the first action
    answers = "zzz\n" + "1\n" * 200
    r = symsg("simulate", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--strategy",
              strat, "--human", "interactive", "--steps", "40", input=answers)
    assert r.returncode in (0, 2), r.stderr
    assert "Legal actions" in r.stdout and "not one of the numbers" in r.stdout


def test_bad_input_never_shows_a_traceback(tmp_path):
    bad = tmp_path / "problem.pddl"
    bad.write_text("(define (problem p) (:domain nowhere) (:objects a b) (:init) (:goal (and))")
    r = symsg("solve", bad)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert f"{bad}:1:" in r.stderr


def test_objective_that_contradicts_the_metric_is_an_input_error():
    r = symsg("solve", EX / "deadlock" / "problem.pddl", EX / "deadlock" / "spec.ltlf",
              "--objective", "rmax", "--engine", "explicit")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "contradicts the problem's metric" in r.stderr
    assert "problem.pddl:" in r.stderr and "^" in r.stderr
    r = symsg("solve", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "--objective", "rmin",
              "--engine", "explicit")
    assert r.returncode == 2 and "needs action costs" in r.stderr


def test_interactive_simulation_through_a_pseudo_terminal(tmp_path):
    import pty
    import select

    strat = tmp_path / "s.json"
    r = symsg("solve", EX / "tictactoe" / "problem.pddl", EX / "tictactoe" / "spec.ltlf",
              "--engine", "explicit", "--strategy", strat)
    assert r.returncode == 0, r.stderr
    master, slave = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "symsg", "simulate", EX / "tictactoe" / "problem.pddl",
                             EX / "tictactoe" / "spec.ltlf", "--strategy", strat, "--human",
                             "interactive", "--seed", "3"], stdin=slave, stdout=slave, stderr=slave,
                            cwd=NEUTRAL)
    os.close(slave)
    seen = b""
    try:
        while proc.poll() is None or select.select([master], [], [], 0.2)[0]:
            ready, _, _ = select.select([master], [], [], 30)
            if not ready:
                break
            try:
                chunk = os.read(master, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
            if seen.rstrip().endswith(b":") and b"choose 1-" in seen.splitlines()[-1]:
                os.write(master, b"1\n")
    finally:
        proc.wait(timeout=60)
        os.close(master)
    text = seen.decode(errors="replace")
    assert proc.returncode == 0, text[-2000:]
    assert "---+---+---" in text and "Legal actions" in text   # the board is drawn
    assert "outcome:" in text


@pytest.mark.slow      # ~50 s: tic-tac-toe's full JSON listing; test_strategy_files covers dd
def test_dd_strategy_file_gives_the_same_choices_as_the_json_listing(tmp_path):
    from symsg.api import load
    from symsg.io.strategy_file import load_strategy

    js, dd = tmp_path / "s.json", tmp_path / "s.dd.json"
    for path, fmt in ((js, "json"), (dd, "dd")):
        r = symsg("solve", EX / "tictactoe" / "problem.pddl", EX / "tictactoe" / "spec.ltlf",
                  "--engine", "symbolic", "--strategy", path, "--strategy-format", fmt)
        assert r.returncode == 0, r.stderr
    game = load(EX / "tictactoe" / "problem.pddl", EX / "tictactoe" / "spec.ltlf").build("explicit").ir
    table, diagram = load_strategy(game, js), load_strategy(game, dd)
    entries = list(table.items())
    assert len(entries) > 1000
    assert all(diagram.action(s, q) == a for s, q, a in entries)
    assert dd.stat().st_size < js.stat().st_size
    # simulate reads the DD file too
    r = symsg("simulate", EX / "tictactoe" / "problem.pddl", EX / "tictactoe" / "spec.ltlf",
              "--strategy", dd, "--human", "random", "--runs", "50", "--json")
    assert r.returncode == 0, r.stderr


def test_timeout_exits_3_with_the_current_bounds(tmp_path):
    gen = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                          "--objects", "4", "--locations", "8", "--scenario", "prob", "--lost", "0.02",
                          "--out", tmp_path], capture_output=True, text=True, cwd=NEUTRAL)
    assert gen.returncode == 0, gen.stderr
    # 4 x 8: the phases before iteration take a fraction of the 3 s even on a loaded
    # machine, the iteration several times more
    r = symsg("solve", tmp_path / "problem.pddl", tmp_path / "spec.ltlf", "--engine", "symbolic",
              "--sound", "--timeout", "3", "--json")
    assert r.returncode == 3, r.stderr
    assert "time limit" in r.stderr and "Traceback" not in r.stderr
    data = json.loads(r.stdout)
    assert data["error"] == data["status"] == "resource-limit" and data["limit"] == "time"
    assert data["phase"] == "iterate"          # where the limit stopped it
    assert 0.0 < data["lower"] < 1.0          # a real bound from the iteration, not a placeholder


# symbolic: the manager starts at ~10 MiB; this solve peaks just under 20 MiB
@pytest.mark.parametrize("engine,limit", [("symbolic", "12M"), ("explicit", "1M")])
def test_memory_limit_exits_3_with_a_message(tmp_path, engine, limit):
    gen = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                          "--objects", "3", "--locations", "7", "--scenario", "prob", "--lost", "0.02",
                          "--out", tmp_path], capture_output=True, text=True, cwd=NEUTRAL)
    assert gen.returncode == 0, gen.stderr
    r = symsg("solve", tmp_path / "problem.pddl", tmp_path / "spec.ltlf", "--engine", engine,
              "--max-memory", limit)
    assert r.returncode == 3, r.stderr
    assert "memory limit" in r.stderr and "Traceback" not in r.stderr


def test_progress_is_shown_on_a_terminal_and_not_on_a_pipe(tmp_path):
    import pty
    import select

    gen = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                          "--objects", "2", "--locations", "6", "--scenario", "prob", "--lost", "0.02",
                          "--out", tmp_path], capture_output=True, text=True, cwd=NEUTRAL)
    assert gen.returncode == 0, gen.stderr
    args = ["solve", tmp_path / "problem.pddl", tmp_path / "spec.ltlf", "--engine", "explicit", "--sound"]
    master, slave = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "symsg", *map(str, args)], stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=slave, cwd=NEUTRAL)
    os.close(slave)
    seen = b""
    while select.select([master], [], [], 60)[0]:
        try:
            chunk = os.read(master, 65536)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    proc.wait(timeout=60)
    os.close(master)
    assert proc.returncode == 0
    assert b"iterate" in seen and b"gap" in seen
    piped = symsg(*args)
    assert piped.returncode == 0 and "gap" not in piped.stderr


def shipped_examples():
    out = []
    for d in sorted(EX.iterdir()):
        if (d / "problem.pddl").is_file():
            for spec in sorted(d.glob("spec*.ltlf")):
                out.append((d.name, spec.name))
    return out


@pytest.mark.parametrize("name,spec", shipped_examples())
def test_every_subcommand_on_every_shipped_example(tmp_path, name, spec):
    d = EX / name
    prob, sp = d / "problem.pddl", d / spec
    info = symsg("info", prob, sp, "--engine", "explicit", "--json")
    assert info.returncode == 0, info.stderr
    stats = json.loads(info.stdout)
    solve = symsg("solve", prob, sp, "--json", "--objective", "pmax", "--strategy", tmp_path / "s.json")
    assert solve.returncode == 0, solve.stderr
    res = json.loads(solve.stdout)
    for k in ("states", "choices", "transitions", "product_states"):
        assert res[k] == stats[k], k                       # default engine (auto) == explicit counts
    assert 0.0 <= res["value"] <= 1.0
    dfa = symsg("dfa", sp, "--json")
    assert dfa.returncode == 0 and json.loads(dfa.stdout)["states"] == stats["automaton_states"]
    exp = symsg("export", prob, sp, "--format", "prism", "--out", tmp_path / "prism")
    assert exp.returncode == 0, exp.stderr
    tra = next((tmp_path / "prism").glob("*.tra")).read_text().splitlines()
    assert int(tra[0].split()[0].split(":")[0]) == stats["product_states"]   # header "S:2 C T"
    sim = symsg("simulate", prob, sp, "--strategy", tmp_path / "s.json", "--runs", "20", "--json")
    assert sim.returncode == 0, sim.stderr
    assert json.loads(sim.stdout)["runs"] == 20
