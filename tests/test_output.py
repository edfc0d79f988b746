"""What the commands print for people: progress off a terminal, counts, names, reasons, help."""

from __future__ import annotations

import argparse
import io
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from symsg import cli, progress

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"


def run(*args):
    return subprocess.run([sys.executable, "-m", "symsg", *map(str, args)], capture_output=True,
                          text=True, timeout=300, cwd="/")


def test_a_piped_run_logs_each_phase_in_order():
    r = run("solve", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf")
    assert r.returncode == 0, r.stderr
    phases = re.findall(r"^symsg: (.+?) \(at [0-9.]+ s\)$", r.stderr, re.M)
    assert phases[:2] == ["parse", "ground"] and len(phases) >= 3, r.stderr   # then the engine's
    assert len(phases) == len(set(phases))            # one line per phase, not per report
    quiet = run("solve", EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf", "-q")
    assert quiet.returncode == 0 and quiet.stderr == ""


def test_heartbeat_lines_come_at_most_once_per_interval():
    stream = io.StringIO()
    handler = progress.PhaseLog(stream, interval=0.4)
    log = progress._log
    log.addHandler(handler)
    old_level = log.level
    log.setLevel("INFO")
    try:
        progress.report("iterate", iteration=12_345, gap=0.25)
        time.sleep(1.5)                                # no report for a while: heartbeats
    finally:
        progress.detach(handler)
        log.setLevel(old_level)
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("symsg: iterate (at ")
    beats = [l for l in lines[1:] if "s in this phase" in l]
    assert 2 <= len(beats) <= 4, lines                 # 1.5 s / 0.4 s, give or take one
    assert "iteration 12,345, gap 0.25" in beats[-1]


def test_human_output_names_the_problem_and_groups_digits(tmp_path):
    gen = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                          "--objects", "3", "--locations", "7", "--scenario", "1to1", "--out",
                          tmp_path], capture_output=True, text=True)
    assert gen.returncode == 0, gen.stderr
    r = run("solve", tmp_path / "problem.pddl", tmp_path / "spec.ltlf")
    assert r.returncode == 0, r.stderr
    first, game = r.stdout.splitlines()[:2]
    assert first.startswith("pickplace-3x7: pmax = ")        # the problem's name, not its file
    assert "8,480 states" in game and "40,896 choices" in game
    assert "((" not in r.stdout and "))" not in r.stdout
    times = re.search(r"iterations; (.*); total", r.stdout).group(1)
    names = [t.split()[0] for t in times.split(", ")]
    assert names[:3] == ["parse", "ground", "build"]            # pipeline order
    info = run("info", tmp_path / "problem.pddl", tmp_path / "spec.ltlf")
    assert info.stdout.startswith("pickplace-3x7: 8,480 states, 40,896 choices")


def test_an_infinite_expected_cost_says_why():
    r = run("solve", EX / "deadlock" / "problem.pddl", "--objective", "rmin")
    assert r.returncode == 0, r.stderr
    assert "rmin = inf" in r.stdout
    assert "rmin is +inf: the robot cannot make the task's satisfaction almost sure" in r.stdout


def test_simulate_counts_and_grammar():
    arch = (EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf")
    r = run("simulate", *arch, "--human", "adversarial", "--runs", "20")
    assert r.returncode == 0, r.stderr
    assert "against an adversarial human" in r.stdout
    for flag in ("--runs", "--steps"):
        bad = run("simulate", *arch, "--human", "adversarial", flag, "0")
        assert bad.returncode == 2 and f"argument {flag}: expected a whole number >= 1" in bad.stderr


def _actions(parser: argparse.ArgumentParser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                for a in _actions(sub):
                    yield f"{name} {a[0]}", a[1]
        else:
            yield "/".join(action.option_strings) or action.dest, action


def test_every_option_has_help_text():
    missing = [name for name, a in _actions(cli.build_parser())
               if not a.help or a.help == argparse.SUPPRESS]
    assert missing == []


@pytest.mark.parametrize("command", ["solve", "info", "export", "dfa", "simulate", "demo"])
def test_help_of_every_command_lists_every_option(command, capsys):
    assert cli.main([command, "--help"]) == 0
    text = capsys.readouterr().out
    assert "example:" in text
    for name, action in _actions(cli.build_parser()):
        if name.startswith(command + " --"):
            assert name.split()[1].split("/")[0] in text
