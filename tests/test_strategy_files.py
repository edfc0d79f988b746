"""Strategy files (docs/strategy-format.md): checked before solving, written atomically, tied
to their task, compact, and readable back whatever engine wrote them."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

import symsg
from symsg.errors import InputError
from symsg.io import strategy_file as sf
from symsg.model import semantics as sem
from symsg.model.ir import ROBOT

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"
ARCH = (EX / "arch" / "problem.pddl", EX / "arch" / "spec.ltlf")


def symsg_cli(*args, cwd="/"):
    return subprocess.run([sys.executable, "-m", "symsg", *map(str, args)], capture_output=True,
                          text=True, timeout=300, cwd=cwd)


def test_an_unwritable_strategy_path_is_refused_before_solving(tmp_path):
    # the benchmark instance takes seconds to solve; the refusal must come before that
    for target, message in ((tmp_path / "no" / "such" / "s.json", "does not exist"),
                            (tmp_path, "is a folder")):
        t = time.perf_counter()
        r = symsg_cli("solve", *ARCH, "--strategy", target)
        assert r.returncode == 2, r.stderr
        assert message in r.stderr and "Traceback" not in r.stderr
        assert "pmax" not in r.stdout                 # nothing was solved
        assert time.perf_counter() - t < 30


def test_an_interrupted_write_leaves_the_old_file(tmp_path):
    target = tmp_path / "s.json"
    target.write_text("old content")

    def chunks():
        yield "{\"partial\": "
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sf.write_atomic(target, chunks())
    assert target.read_text() == "old content"
    assert [p.name for p in tmp_path.iterdir()] == ["s.json"]     # no temporary file left over
    sf.write_atomic(target, ["new ", "content"])
    assert target.read_text() == "new content"


def test_json_lists_exactly_the_states_with_a_real_choice_and_plays_the_same(tmp_path):
    ex = EX / "deadlock"
    game = symsg.load(ex / "problem.pddl", ex / "spec.ltlf").build("explicit")
    res = game.solve("pmax")
    game.save_strategy(res, tmp_path / "s.json")
    data = json.loads((tmp_path / "s.json").read_text())
    assert data["task"]["spec"] != "F(goal)" and data["task"]["problem"] == game.ir.name
    ir = game.ir
    full = list(res.strategy.items())
    multi = [(s, q, a) for s, q, a in full
             if len([x for x in sem.enabled(ir, s) if x.player == ROBOT]) > 1]
    assert 0 < len(multi) < len(full)                     # the filter drops something, not all
    assert len(data["entries"]) == len(multi)
    back = game.load_strategy(tmp_path / "s.json")
    assert all(back.action(s, q) == a for s, q, a in full)   # the single choices come back too


@pytest.mark.parametrize("engine,expected", [("auto", "auto(explicit)"), ("hybrid", "hybrid"),
                                             ("symbolic", "symbolic"), ("explicit", "explicit")])
def test_dd_works_for_every_engine(tmp_path, engine, expected):
    """arch: auto picks the explicit engine (a small model); the DD file (a diagram,
    overrides, or both) plays the same actions as the JSON listing of the same solve."""
    js, dd = tmp_path / "s.json", tmp_path / "s.dd"
    for path, fmt in ((js, "json"), (dd, "dd")):
        r = symsg_cli("solve", *ARCH, "--engine", engine, "--strategy", path,
                      "--strategy-format", fmt, "--json")
        assert r.returncode == 0, r.stderr
        out = json.loads(r.stdout)
        assert out["engine"] == expected
        assert out["strategy_file"] == str(path) and out["time_s"]["write"] >= 0
    data = json.loads(dd.read_text())
    assert ("overrides" in data) == (engine != "symbolic")
    game = symsg.load(*ARCH).build("explicit")
    table, diagram = game.load_strategy(js), game.load_strategy(dd)
    checked = 0
    for s, q, a in table.items():
        assert diagram.action(s, q) == a
        checked += 1
    assert checked == len(json.loads(js.read_text())["entries"]) > 0


def test_simulate_refuses_a_strategy_for_another_task(tmp_path):
    s = tmp_path / "arch.json"
    assert symsg_cli("solve", *ARCH, "--strategy", s).returncode == 0
    same = symsg_cli("simulate", *ARCH, "--strategy", s, "--runs", "5", "--json")
    assert same.returncode == 0, same.stderr
    other_spec = symsg_cli("simulate", ARCH[0], "--strategy", s)
    assert other_spec.returncode == 2
    assert "holds a strategy for another task: spec" in other_spec.stderr
    assert "(here: 'F(goal)')" in other_spec.stderr
    other_turns = symsg_cli("simulate", *ARCH, "--turns", "ratio:2:1", "--strategy", s)
    assert other_turns.returncode == 2 and "turns 'alternate first=robot'" in other_turns.stderr
    other = symsg_cli("simulate", EX / "pickplace" / "problem.pddl", EX / "pickplace" / "spec.ltlf",
                      "--strategy", s)
    assert other.returncode == 2 and "problem 'arch' (here: 'pickplace" in other.stderr


def test_a_file_that_is_not_a_strategy_is_an_input_error(tmp_path):
    game = symsg.load(*ARCH).build("explicit")
    binary = tmp_path / "b.json"
    binary.write_bytes(b"\x00\xff\xfe binary")
    old = tmp_path / "old.json"
    old.write_text(json.dumps({"format": "symsg-strategy/1", "entries": []}))
    for path, needle in ((binary, "not text"), (old, "not a symsg strategy file of this version"),
                         (tmp_path, "is a folder")):
        with pytest.raises(InputError, match=needle):
            game.load_strategy(path)
    r = symsg_cli("simulate", *ARCH, "--strategy", binary)
    assert r.returncode == 2 and "not text" in r.stderr and "Traceback" not in r.stderr
