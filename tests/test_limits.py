"""--timeout and --max-memory: validated, held by every engine, reported as exit code 3."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from symsg import cli
from symsg.errors import TimeLimit
from symsg.limits import Deadline, Interrupts

ROOT = Path(__file__).resolve().parent.parent
ARCH = ROOT / "examples" / "arch" / "problem.pddl"


def run(*args):
    return subprocess.run([sys.executable, "-m", "symsg", *map(str, args)], capture_output=True,
                          text=True, timeout=300, cwd="/")


@pytest.mark.parametrize("flag,value", [("--timeout", "-1"), ("--timeout", "nan"),
                                        ("--timeout", "inf"), ("--max-memory", "0"),
                                        ("--max-memory", "garbage")])
def test_a_meaningless_limit_is_a_usage_error_naming_the_flag(flag, value):
    r = run("solve", ARCH, f"{flag}={value}")
    assert r.returncode == 2, r.stderr
    assert f"argument {flag}:" in r.stderr and f"'{value}'" in r.stderr
    assert "Traceback" not in r.stderr


@pytest.mark.parametrize("value", ["0", "-3", "1e999", "0.0", "", "  "])
def test_limits_in_process(value, capsys):
    for flag in ("--timeout", "--max-memory"):
        assert cli.main(["info", str(ARCH), f"{flag}={value}"]) == 2
        assert f"argument {flag}" in capsys.readouterr().err


def test_the_explicit_engine_holds_the_memory_limit(tmp_path):
    gen = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate.py"), "pickplace",
                          "--objects", "4", "--locations", "8", "--scenario", "prob", "--lost",
                          "0.02", "--out", tmp_path], capture_output=True, text=True)
    assert gen.returncode == 0, gen.stderr
    # unlimited, this solve peaks near 280 MB resident
    limit = 150
    # a parent of its own, so that RUSAGE_CHILDREN is this run's peak alone
    runner = ("import resource, subprocess, sys; "
              "r = subprocess.run(sys.argv[1:], capture_output=True, text=True); "
              "sys.stderr.write(r.stderr); sys.stdout.write(r.stdout); "
              "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(r.returncode)")
    r = subprocess.run([sys.executable, "-c", runner, sys.executable, "-m", "symsg", "solve",
                        tmp_path / "problem.pddl", tmp_path / "spec.ltlf", "--engine", "explicit",
                        "--max-memory", f"{limit}M", "--json"], capture_output=True, text=True,
                       cwd="/", timeout=300)
    assert r.returncode == 3, r.stderr
    assert "memory limit" in r.stderr and "Traceback" not in r.stderr
    out, peak_kib = r.stdout.splitlines()
    data = json.loads(out)
    assert data["status"] == "resource-limit" and data["limit"] == "memory"
    assert data["phase"]                                   # where it stopped
    assert int(peak_kib) / 1024 < limit * 1.1, peak_kib


def test_the_deadline_never_fires_inside_a_destructor():
    """SIGALRM landing in a ``__del__`` waits until the destructor is done: the TimeLimit
    then reaches the caller instead of being printed and ignored by Python."""
    unraisable = []
    old_hook = sys.unraisablehook
    sys.unraisablehook = lambda u: unraisable.append(u)

    class Slow:
        done = None

        def __del__(self):
            end = time.monotonic() + 1.5         # the backstop fires at ~1.01 s, in here
            while time.monotonic() < end:
                pass
            Slow.done = time.monotonic()

    try:
        with pytest.raises(TimeLimit):
            with Deadline(0.01):
                Slow()                           # dropped at once: __del__ runs now
                while time.monotonic() < (Slow.done or 0) + 5:
                    pass
        assert Slow.done is not None             # the destructor ran to its end
        assert time.monotonic() - Slow.done < 1.0    # and the limit came right after it
    finally:
        sys.unraisablehook = old_hook
    assert unraisable == []


@pytest.mark.parametrize("where", ["import", "exec"])
def test_ctrl_c_waits_for_an_import_or_a_string_exec_to_finish(tmp_path, monkeypatch, where):
    """Ctrl-C inside an import (a half-initialised module, an ImportError from a C
    extension) or inside string ``exec`` (CPython then ends ``python -m`` by SIGINT
    even though symsg caught the KeyboardInterrupt) arrives after it, as
    KeyboardInterrupt."""
    body = ("import signal, time\nsignal.raise_signal(signal.SIGINT)\n"
            "end = time.monotonic() + 0.05\nwhile time.monotonic() < end:\n    pass\n"
            "finished = True\n")
    ns: dict = {}
    # Python's own handler, as in a terminal (a background job inherits SIGINT ignored)
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        ctrl_c_in(tmp_path, monkeypatch, where, body, ns)
    finally:
        signal.signal(signal.SIGINT, old)
    assert ns.get("finished") is True
    sys.modules.pop("interrupted_module", None)


def ctrl_c_in(tmp_path, monkeypatch, where, body, ns):
    """Run ``body`` by import or exec under :class:`Interrupts`; its globals into ``ns``."""
    with pytest.raises(KeyboardInterrupt):
        with Interrupts():
            if where == "import":
                (tmp_path / "interrupted_module.py").write_text(body)
                monkeypatch.syspath_prepend(str(tmp_path))
                import interrupted_module
                ns.update(vars(interrupted_module))
            else:
                exec(body, ns)
            time.sleep(1.0)                      # the deferred interrupt lands here


def test_the_time_limit_covers_parsing(monkeypatch, capsys):
    """A phase no engine watches (here a parse that never ends) still stops at --timeout,
    with exit code 3 and the phase named, also in the JSON object."""
    import symsg.api
    from symsg import progress

    def endless_parse(*args, **kwargs):
        progress.report("parse")
        while True:
            pass

    monkeypatch.setattr(symsg.api, "load", endless_parse)
    t = time.monotonic()
    code = cli.main(["info", str(ARCH), "--timeout", "0.2", "--json"])
    out, err = capsys.readouterr()
    assert code == 3, err
    assert time.monotonic() - t < 5
    data = json.loads(out)
    assert data["limit"] == "time" and data["phase"] == "parse"
    assert "time limit" in err and "Traceback" not in err


def test_a_failed_allocation_in_an_extension_under_the_cap_is_a_memory_limit(monkeypatch,
                                                                            capsys):
    """Under --max-memory an extension may fail an allocation without a MemoryError
    (SystemError: error return without exception set): exit 3, not an internal error.
    Without a cap a SystemError stays an internal error (exit 1)."""
    import symsg.api

    def failing(*args, **kwargs):
        raise SystemError("error return without exception set")

    monkeypatch.setattr(symsg.api, "load", failing)
    assert cli.main(["solve", str(ARCH), "--max-memory", "500M"]) == 3
    assert "memory limit of 500 MiB" in capsys.readouterr().err
    assert cli.main(["solve", str(ARCH)]) == 1
    assert "internal error: SystemError" in capsys.readouterr().err
