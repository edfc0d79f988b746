"""Rules of the codebase that a reviewer would otherwise check by eye.

Docstrings and comments in symsg/ say what and why, not how fast it was once:
a timing figure ("12.3 s", "4x faster"), a date or a note about who worked on
the code ("session 5", "the brief") goes stale the day it is written; the
figures that explain a design choice live in benchmarks/results/ and the
report, and the code may point there. The scan reads every comment (tokenize)
and every string statement (module, class and function docstrings, and the
attribute docstrings after assignments) of the package.

The tests share one harness (tests/conftest.py): example counts come from the
hypothesis profiles, and imports from pytest's ``pythonpath``, never from a
test that edits ``sys.path``.
"""

from __future__ import annotations

import ast
import io
import re
import tokenize
from pathlib import Path

import pytest

import symsg

PACKAGE = Path(symsg.__file__).resolve().parent
TESTS = Path(__file__).resolve().parent

FORBIDDEN = {
    "a timing figure": re.compile(
        r"(?<![\w.])\d+(?:\.\d+)?\s?(?:s|ms|us|µs|min|minutes|seconds)\b(?![-'])"),
    "a speed ratio": re.compile(r"\d+(?:\.\d+)?(?:-\d+(?:\.\d+)?)?\s?x\s+(?:faster|slower)"),
    "a date": re.compile(r"\b20\d\d-\d\d-\d\d\b"),
    "a work note": re.compile(r"\bsessions?\b|\bthe brief\b|\bCOMMON brief\b|\bthe helpers\b",
                              re.IGNORECASE),
}


def prose(source: str) -> list[tuple[int, str]]:
    """(line, text) of every comment and every string statement in ``source``."""
    out = [(tok.start[0], tok.string)
           for tok in tokenize.generate_tokens(io.StringIO(source).readline)
           if tok.type == tokenize.COMMENT]
    for node in ast.walk(ast.parse(source)):
        if (isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)
                and isinstance(node.value.value, str)):
            out.append((node.lineno, node.value.value))
    return out


def findings(source: str) -> list[tuple[int, str, str]]:
    """(line, what, matched text) for every forbidden phrase in ``source``'s prose."""
    return [(line, what, m.group(0))
            for line, text in prose(source)
            for what, pattern in FORBIDDEN.items()
            for m in pattern.finditer(text)]


@pytest.mark.parametrize("text", [
    "# Jacobi 528 iterations 35.2 s",
    '"""Chained sweeps took 18 s."""',
    "# 1.5-4x faster than T.V'",
    "# measured 50x slower",
    "# 200 ms per sweep",
    "# see session 5",
    '"""As the brief asks."""',
    "# run on 2026-12-18",
])
def test_the_scan_finds_each_kind_of_figure(text):
    assert findings(text + "\n")


@pytest.mark.parametrize("text", [
    "# every HEARTBEAT_S seconds while it lasts",
    '"""A time limit in seconds (exit code 3)."""',
    "# 2**-7 times the last change; 1e-9 relative",
    "# pick-and-place 5 x 8, ten F goals: 30 terms instead of 59,049",
    "# at most 1/128 of the last change",
    'x = "12 s"   # a string that is code, not prose',
])
def test_the_scan_leaves_code_and_counts_alone(text):
    assert findings(text + "\n") == []


def test_symsg_prose_has_no_timing_figures_or_work_notes():
    files = sorted(PACKAGE.rglob("*.py"))
    assert len(files) > 20          # the package itself, not an empty folder
    bad = [f"{path.relative_to(PACKAGE.parent)}:{line}: {what}: {text!r}"
           for path in files
           for line, what, text in findings(path.read_text(encoding="utf-8"))]
    assert bad == [], "\n".join(bad)


def _calls(path: Path) -> list[tuple[int, str]]:
    """(line, callee) of every call in ``path`` (code only: strings are not parsed)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [(node.lineno, ast.unparse(node.func)) for node in ast.walk(tree)
            if isinstance(node, ast.Call)]


def _keywords(path: Path) -> list[tuple[int, str]]:
    """(line, name) of every keyword argument and constant dict key in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = [(node.value.lineno, node.arg) for node in ast.walk(tree)
           if isinstance(node, ast.keyword) and node.arg]
    return out + [(key.lineno, key.value) for node in ast.walk(tree) if isinstance(node, ast.Dict)
                  for key in node.keys if isinstance(key, ast.Constant)]


def test_tests_never_edit_sys_path():
    bad = [f"{path.name}:{line}: {callee}" for path in sorted(TESTS.glob("*.py"))
           for line, callee in _calls(path) if callee.startswith("sys.path.")]
    assert bad == [], bad


def test_example_counts_come_from_the_profiles():
    bad = [f"{path.name}:{line}" for path in sorted(TESTS.glob("*.py"))
           if path.name != "conftest.py"
           for line, arg in _keywords(path) if arg == "max_examples"]
    assert bad == [], bad
