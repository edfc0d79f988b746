"""benchmarks/generate.py: the command line, the module API, and the shipped examples.

The shipped examples under examples/ must be byte-for-byte what the generator
writes for their size (so the examples and the benchmark families cannot
drift apart); the generator's files must parse and name only atoms the spec
can resolve; bad parameters are refused with exit code 2.
"""

from __future__ import annotations

import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import generate as GEN
from symsg.frontend.pddl_parser import read_domain, read_problem
from symsg.logic.spec import read_spec
from symsg.model.from_pddl import build_game

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "benchmarks" / "generate.py"
EXAMPLES = ROOT / "examples"


#: shipped example folder -> the generator call that must reproduce it
SHIPPED = {
    "pickplace": lambda: GEN.pickplace(3, 6, "1to1"),
    "pickplace-prob": lambda: GEN.pickplace(3, 6, "prob"),
    "deadlock": GEN.deadlock,
    "tictactoe": GEN.tictactoe,
}


@pytest.mark.parametrize("folder", sorted(SHIPPED))
def test_shipped_example_is_what_the_generator_writes(folder):
    files = SHIPPED[folder]()
    for name, text in files.items():
        assert (EXAMPLES / folder / name).read_text(encoding="utf-8") == text, name
    shipped = {p.name for p in (EXAMPLES / folder).iterdir() if p.suffix in (".pddl", ".ltlf")}
    assert shipped == set(files)


@pytest.mark.parametrize("folder", sorted(SHIPPED) + ["arch"])
def test_every_example_has_a_readme_with_the_expected_value(folder):
    readme = (EXAMPLES / folder / "README.md").read_text(encoding="utf-8")
    assert "symsg solve" in readme and "Expected" in readme


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          timeout=60)


def test_cli_writes_the_same_files_as_the_module(tmp_path):
    out = tmp_path / "pp"
    r = _run("pickplace", "--objects", "2", "--locations", "6", "--scenario", "prob",
             "--lost", "0.05", "--out", str(out))
    assert r.returncode == 0, r.stderr
    for name, text in GEN.pickplace(2, 6, "prob", "0.05").items():
        assert (out / name).read_text(encoding="utf-8") == text
    assert "0.85" in (out / "domain.pddl").read_text()       # 1 - 0.1 - 0.05


def test_cli_lost_defaults(tmp_path):
    r = _run("pickplace", "--objects", "2", "--locations", "5", "--lost", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "domain.pddl").read_text() == GEN.pickplace_domain("prob", GEN.DEFAULT_LOST)


def test_cli_tictactoe_writes_both_specs(tmp_path):
    r = _run("tictactoe", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert {p.name for p in tmp_path.iterdir()} == {"domain.pddl", "problem.pddl", "spec.ltlf",
                                                   "spec-humanwin.ltlf"}


@pytest.mark.parametrize("args", [
    ["pickplace", "--objects", "0", "--locations", "6"],
    ["pickplace", "--objects", "2", "--locations", "3"],
    ["pickplace", "--objects", "2", "--locations", "6", "--scenario", "1to1", "--lost", "0.1"],
    ["pickplace", "--objects", "2", "--locations", "6", "--lost", "0.95"],
    ["pickplace", "--objects", "2", "--locations", "6", "--scenario", "sometimes"],
])
def test_cli_rejects_bad_parameters(args, tmp_path):
    r = _run(*args, "--out", str(tmp_path / "x"))
    assert r.returncode == 2
    assert not (tmp_path / "x").exists()


@given(st.fractions(min_value=0, max_value=1, max_denominator=10_000))
def test_prob_text_is_exact(p):
    assert Fraction(GEN.prob(p)) == p


def test_goalcleaned_is_false_when_some_object_has_no_goal():
    spec = GEN.pickplace_spec(3, 5)            # object 2 would need location 4 = term
    assert "goalcleaned := false" in spec
    assert "(at o1 l3)" in GEN.pickplace_spec(2, 5)


def _parse(files: dict[str, str], tmp_path: Path):
    GEN.write(files, tmp_path)
    d = read_domain(str(tmp_path / "domain.pddl"))
    p = read_problem(str(tmp_path / "problem.pddl"))
    specs = [read_spec(str(path)) for path in sorted(tmp_path.glob("*.ltlf"))]
    return d, p, specs


@given(n=st.integers(1, 4), locs=st.integers(4, 9), scenario=st.sampled_from(["1to1", "prob"]),
       lost=st.sampled_from([None, "0.02", "1/8"]))
def test_generated_pickplace_parses_and_grounds(n, locs, scenario, lost, tmp_path_factory):
    if lost is not None:
        scenario = "prob"
    d, p, specs = _parse(GEN.pickplace(n, locs, scenario, lost), tmp_path_factory.mktemp("pp"))
    assert d.name == p.domain_name
    assert len(p.objects) == 2 + n + (locs - 3)
    game = build_game(d, p, specs[0])
    # one finite-domain variable per agent and per object, plus the turn
    assert len(game.variables) == 1 + 2 + n
    assert game.automaton.num_states >= 2 or (n + 3 > locs)


def test_generated_families_parse(tmp_path):
    for i, files in enumerate((GEN.deadlock(), GEN.tictactoe())):
        d, p, specs = _parse(files, tmp_path / str(i))
        assert d.name == p.domain_name and specs
