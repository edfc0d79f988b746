"""User mistakes in PDDL and LTLf files, through the command line: exit code 2, a message
at the mistake, never a traceback (docs/pddl.md, docs/ltlf.md)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from symsg.api import examples_dir

PROBLEM = "(define (problem x) (:domain d) (:init (p)) (:goal (q)))\n"
DOMAIN = "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p) (q))\n  {action})\n"
ACTION = "(:action a :parameters () :precondition (p) :effect (q))"


def symsg(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "symsg", *map(str, args)], capture_output=True,
                          text=True, timeout=120, cwd=cwd)


def _pddl(tmp_path, domain_text, problem_text=PROBLEM):
    d = tmp_path / "domain.pddl"
    d.write_bytes(domain_text.encode("utf-8") if isinstance(domain_text, str) else domain_text)
    p = tmp_path / "problem.pddl"
    p.write_text(problem_text, encoding="utf-8")
    return p, d


def _fails(r, first: str):
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    lines = [x for x in r.stderr.splitlines() if ": error: " in x or x.startswith("error: ")]
    assert lines and first in lines[0], r.stderr
    return r.stderr


def test_an_extra_close_paren_is_reported_where_it_closes_the_definition(tmp_path):
    text = DOMAIN.format(action=ACTION).replace("(:predicates (p) (q))", "(:predicates (p) (q)))")
    err = _fails(symsg("solve", *_pddl(tmp_path, text)[:1], "--domain", tmp_path / "domain.pddl"),
                 "domain.pddl:3:24: error: this ')' closes the whole (define ...), but the file goes on")
    assert "the text from 4:3 on is outside the definition" in err


def test_a_misspelt_keyword_is_named_with_did_you_mean(tmp_path):
    action = "(:action a :parameters () :precondition (p) :effect (probabilstic 0.5 (q)))"
    err = _fails(symsg("solve", _pddl(tmp_path, DOMAIN.format(action=action))[0]),
                 "error: unknown keyword 'probabilstic'")
    assert "did you mean 'probabilistic'?" in err


def test_an_untyped_agent_is_reported_at_the_agent(tmp_path):
    action = "(:action a\n    :agent ?r\n    :parameters ()\n    :effect (q))"
    err = _fails(symsg("solve", _pddl(tmp_path, DOMAIN.format(action=action))[0]),
                 "domain.pddl:5:12: error: the agent ?r has no type")
    assert "':agent ?r - robot'" in err


def test_cr_only_line_endings_report_the_right_line(tmp_path):
    text = DOMAIN.format(action=ACTION.replace("(p) :effect", "(pp) :effect")).replace("\n", "\r")
    _fails(symsg("solve", _pddl(tmp_path, text)[0]), "domain.pddl:4:44: error: unknown predicate 'pp'")


def test_non_utf8_ltlf_has_a_position(tmp_path):
    spec = tmp_path / "task.ltlf"
    spec.write_bytes(b"a := (p)\nF (q) & \xff b\n")
    _fails(symsg("dfa", spec), "task.ltlf:2:9: error: the file is not valid UTF-8 (byte 0xff)")


@pytest.mark.parametrize("formula,message", [
    ("a S b", "2:3: error: unsupported operator: past-time operator 'S' (since)"),
    ("G (a M b)", "2:6: error: unsupported operator: Spot's operator 'M' (strong release)"),
    ("!(Y a)", "2:3: error: unsupported operator: past-time operator 'Y' (yesterday)"),
])
def test_past_and_spot_operators_are_unsupported_operators(tmp_path, formula, message):
    spec = tmp_path / "task.ltlf"
    spec.write_text(f"# a comment\n{formula}\n", encoding="utf-8")
    _fails(symsg("dfa", spec), message)


def test_a_directory_is_named_as_a_directory(tmp_path):
    problem, domain = _pddl(tmp_path, DOMAIN.format(action=ACTION))
    _fails(symsg("solve", tmp_path), "is a directory; give the problem file")
    _fails(symsg("solve", problem, "--domain", tmp_path), "is a folder")
    _fails(symsg("solve", problem, tmp_path), "is a directory, not a file")


def test_binary_input_never_prints_its_bytes(tmp_path):
    problem, domain = _pddl(tmp_path, b"(define (domain \x00\x01\x02 d))\n")
    r = symsg("solve", problem, "--domain", domain)
    err = _fails(r, "domain.pddl is a binary file, not text (a NUL byte at 1:17)")
    assert "\x00" not in err and "\x01" not in err


def test_a_long_line_is_clipped_in_the_excerpt(tmp_path):
    action = "(:action a :parameters () :precondition (and " + "(p) " * 60000 + "(pq)) :effect (q))"
    err = _fails(symsg("solve", _pddl(tmp_path, DOMAIN.format(action=action))[0]),
                 "error: unknown predicate 'pq'")
    assert max(len(line) for line in err.splitlines()) < 200
    caret = next(line for line in err.splitlines() if "^" in line)
    excerpt = err.splitlines()[err.splitlines().index(caret) - 1]
    col = caret.index("^")
    assert excerpt[col:col + 2] == "pq"


def test_deep_pddl_nesting_is_a_clean_error(tmp_path):
    pre = "(and " * 5000 + "(p)" + ")" * 5000
    _fails(symsg("solve", _pddl(tmp_path, DOMAIN.format(action=ACTION.replace("(p) :effect", pre + " :effect")))[0]),
           "error: nesting too deep: more than 128 nested parentheses")
    pre = "(not " * 5000 + "(p)" + ")" * 5000
    _fails(symsg("solve", _pddl(tmp_path, DOMAIN.format(action=ACTION.replace("(p) :effect", pre + " :effect")))[0]),
           "error: nesting too deep")


@pytest.mark.parametrize("formula", ["!" * 5000 + "a", "F " * 5000 + "a", "(" * 5000 + "a" + ")" * 5000,
                                     "a U " * 5000 + "b"])
def test_deep_ltlf_nesting_is_a_clean_error(tmp_path, formula):
    spec = tmp_path / "task.ltlf"
    spec.write_text(formula + "\n", encoding="utf-8")
    _fails(symsg("dfa", spec), "error: nesting too deep: more than 128")


def test_nesting_just_below_the_bound_is_read(tmp_path):
    spec = tmp_path / "task.ltlf"
    spec.write_text("F " * 120 + "(car-at town)\n", encoding="utf-8")
    r = symsg("solve", examples_dir() / "flat-tire" / "problem.pddl", spec, "--engine", "explicit", "--json")
    assert r.returncode == 0, r.stderr
