"""A user's mistakes and interruptions are exit codes with a message, never a traceback."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"
ARCH = (EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf")
CMD = [sys.executable, "-m", "symsg"]


def run(*args):
    return subprocess.run(CMD + [str(a) for a in args], capture_output=True, text=True,
                          timeout=300, cwd="/")


def test_export_to_an_existing_file_is_a_usage_error(tmp_path):
    target = tmp_path / "taken"
    target.write_text("keep me")
    r = run("export", *ARCH, "--out", target)
    assert r.returncode == 2, r.stderr
    assert "--out" in r.stderr and "is a file" in r.stderr and "Traceback" not in r.stderr
    assert target.read_text() == "keep me"


def test_export_lists_the_files_it_wrote(tmp_path):
    r = run("export", *ARCH, "--out", tmp_path / "prism")
    assert r.returncode == 0, r.stderr
    listed = sorted(Path(line) for line in r.stdout.split())
    assert listed == sorted((tmp_path / "prism").iterdir())
    assert {p.suffix for p in listed} >= {".sta", ".tra", ".lab"}


def test_a_binary_file_as_strategy_is_an_input_error(tmp_path):
    binary = tmp_path / "strategy.json"
    binary.write_bytes(bytes(range(256)) * 4)
    r = run("simulate", *ARCH, "--strategy", binary)
    assert r.returncode == 2, r.stderr
    assert "not a symsg strategy file" in r.stderr and "Traceback" not in r.stderr
    assert "\x00" not in r.stderr


def test_a_reader_that_stops_reading_is_no_error_message():
    """``symsg dfa ... | head -1``: the pipe closes before symsg writes."""
    proc = subprocess.Popen(CMD + ["dfa", str(EX / "tictactoe" / "spec.ltlf")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd="/")
    proc.stdout.close()                    # the reader is gone before the first line
    err = proc.stderr.read().decode()
    proc.wait(timeout=120)
    assert proc.returncode == 141, err     # 128 + SIGPIPE, as for any command in a pipe
    assert "Traceback" not in err and "BrokenPipeError" not in err and "Exception ignored" not in err


@pytest.mark.parametrize("delay", [0.25, 1.0])
def test_ctrl_c_is_exit_130_without_a_traceback(tmp_path, delay):
    gen = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                          "--objects", "3", "--locations", "8", "--scenario", "prob", "--lost",
                          "0.02", "--out", tmp_path], capture_output=True, text=True)
    assert gen.returncode == 0, gen.stderr
    proc = subprocess.Popen(CMD + ["solve", str(tmp_path / "problem.pddl"),
                                   str(tmp_path / "spec.ltlf"), "--engine", "explicit"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd="/")
    time.sleep(delay)                      # start-up, parsing, or exploring
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the solve finished before the interrupt")
    assert proc.returncode == 130, err
    assert "symsg: interrupted" in err
    assert "Traceback" not in err and "Exception ignored" not in err
