"""Which domain file a problem is solved against (docs/domain-files.md), through the CLI."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ARCH = ROOT / "examples" / "arch"


def symsg(*args, cwd="/"):
    return subprocess.run([sys.executable, "-m", "symsg", *map(str, args)], capture_output=True,
                          text=True, timeout=300, cwd=cwd)


def folder(tmp_path: Path, name: str, problem_domain: str = "arch", **files: str) -> Path:
    """A folder with arch's problem (its ``(:domain ...)`` set) and the given files."""
    d = tmp_path / name
    d.mkdir()
    text = (ARCH / "problem.pddl").read_text().replace("(:domain arch)", f"(:domain {problem_domain})")
    assert f"(:domain {problem_domain})" in text
    (d / "problem.pddl").write_text(text)
    for fname, content in files.items():
        (d / fname.replace("_", ".")).write_text(content)
    return d / "problem.pddl"


def domain_text(name: str = "arch") -> str:
    return (ARCH / "domain.pddl").read_text().replace("(domain arch)", f"(domain {name})")


def assert_input_error(r, *needles):
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr
    for n in needles:
        assert n in r.stderr, (n, r.stderr)


def test_a_problem_alone_is_never_solved_against_a_shipped_domain(tmp_path):
    prob = folder(tmp_path, "alone")
    r = symsg("solve", prob)
    # the arch domain ships with symsg, but it lies outside the problem's folder
    assert_input_error(r, "problem.pddl:4:12: error: no file beside the problem defines its "
                          "domain 'arch'", "no other .pddl file", "--domain FILE")


def test_domain_pddl_beside_the_problem_is_used(tmp_path):
    prob = folder(tmp_path, "plain", domain_pddl=domain_text())
    r = symsg("solve", prob, "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["domain"] == str(prob.parent / "domain.pddl")


def test_the_one_file_that_defines_the_domain_is_used(tmp_path):
    prob = folder(tmp_path, "named", **{"arch-domain_pddl": domain_text(),
                                        "other_pddl": domain_text("table")})
    r = symsg("solve", prob, "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["domain"] == str(prob.parent / "arch-domain.pddl")


def test_two_files_defining_the_domain_are_an_error_naming_both(tmp_path):
    prob = folder(tmp_path, "two", a_pddl=domain_text(), b_pddl=domain_text())
    r = symsg("solve", prob)
    assert_input_error(r, "2 files beside the problem define its domain 'arch' (a.pddl, b.pddl)",
                       "(:domain arch)")
    chosen = symsg("solve", prob, "--domain", prob.parent / "b.pddl", "--json")
    assert chosen.returncode == 0, chosen.stderr


def test_a_misspelt_domain_name_says_which_domain_is_there(tmp_path):
    prob = folder(tmp_path, "typo", problem_domain="arhc", domain_pddl=domain_text())
    r = symsg("solve", prob)
    assert_input_error(r, "problem.pddl:4:12: error: this problem is of domain 'arhc', but",
                       "defines domain 'arch'", "did you mean 'arch'?")
    # the same without domain.pddl: the candidates seen and their domains are listed
    prob2 = folder(tmp_path, "typo2", problem_domain="arhc", **{"blocks_pddl": domain_text()})
    r2 = symsg("solve", prob2)
    assert_input_error(r2, "no file beside the problem defines its domain 'arhc'",
                       "seen: blocks.pddl (domain 'arch')", "did you mean 'arch'?")


def test_an_empty_domain_pddl_is_reported_as_empty(tmp_path):
    prob = folder(tmp_path, "empty", domain_pddl="; nothing yet\n\n")
    r = symsg("solve", prob)
    assert_input_error(r, "the domain file", "domain.pddl is empty", "(define (domain arch) ...)")


def test_a_domain_file_never_comes_from_the_current_folder(tmp_path):
    prob = folder(tmp_path, "sub")
    shutil.copy(ARCH / "domain.pddl", tmp_path / "domain.pddl")
    r = symsg("solve", prob, cwd=tmp_path)
    assert_input_error(r, "no file beside the problem")


def test_explicit_domain_that_is_missing_or_a_folder(tmp_path):
    prob = folder(tmp_path, "given")
    assert_input_error(symsg("solve", prob, "--domain", tmp_path / "nope.pddl"),
                       "no such domain file")
    assert_input_error(symsg("solve", prob, "--domain", tmp_path), "is a folder")
