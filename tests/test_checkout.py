"""symsg used straight from a checkout: the README's commands run from the repository root.

There ``./symsg`` shadows the installed package and has no ``grammar/`` or
``examples/`` inside it (installation maps them in). The subprocesses drop the
editable-install import hook, so that they see what a checkout next to a
``pip install .`` sees: only the source tree.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# the source tree alone: no import hook of an editable install, the checkout first on sys.path
CHECKOUT = ("import os, sys; sys.path.insert(0, os.getcwd()); "
            "sys.meta_path[:] = [f for f in sys.meta_path "
            "if 'editable' not in getattr(f, '__module__', '')]; ")


def run_in_checkout(code: str, tmp_path=None):
    env = None
    if tmp_path is not None:      # a fresh parser cache: the tables are built, then reused
        import os

        env = dict(os.environ, SYMSG_CACHE_DIR=str(tmp_path))
    return subprocess.run([sys.executable, "-c", CHECKOUT + code], capture_output=True, text=True,
                          cwd=ROOT, timeout=300, env=env)


def readme_snippet() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    return next(b for b in blocks if "symsg.load(" in b)


def test_readme_library_snippet_runs_from_the_repository_root(tmp_path):
    r = run_in_checkout(readme_snippet(), tmp_path)
    assert r.returncode == 0, r.stderr
    assert "GrammarError" not in r.stderr
    value = float(r.stdout.split()[0])
    assert 0.0 < value < 1.0


def test_python_m_symsg_solves_from_the_repository_root(tmp_path):
    code = ("import runpy; sys.argv = ['symsg', 'solve', 'examples/arch/problem.pddl', "
            "'examples/arch/spec.ltlf', '--json']; runpy.run_module('symsg', run_name='__main__')")
    first = run_in_checkout(code, tmp_path)
    assert first.returncode == 0, first.stderr
    assert "internal error" not in first.stderr
    again = run_in_checkout(code, tmp_path)          # now from the cached parser tables
    assert again.returncode == 0, again.stderr
    assert json.loads(again.stdout)["value"] == json.loads(first.stdout)["value"]
    assert list(tmp_path.glob("*.lark")), "the parser tables were not cached"


def test_demo_finds_the_examples_from_the_repository_root():
    code = ("import runpy; sys.argv = ['symsg', 'demo', '--json']; "
            "runpy.run_module('symsg', run_name='__main__')")
    r = run_in_checkout(code)
    assert r.returncode == 0, r.stderr
    assert Path(json.loads(r.stdout)["problem"]).resolve() == ROOT / "examples" / "arch" / "problem.pddl"


def test_parser_cache_follows_the_grammar(tmp_path, monkeypatch):
    from symsg import resources

    grammars = tmp_path / "grammar"
    grammars.mkdir()
    monkeypatch.setattr(resources, "grammar_dir", lambda: grammars)
    monkeypatch.setenv("SYMSG_CACHE_DIR", str(tmp_path / "cache"))
    (grammars / "toy.lark").write_text('start: "a"+\n')
    resources.lark_parser.cache_clear()
    try:
        assert resources.lark_parser("toy.lark", ("start",)).parse("aaa")
        (grammars / "toy.lark").write_text('start: "b"+\n')     # an edited grammar
        resources.lark_parser.cache_clear()
        assert resources.lark_parser("toy.lark", ("start",)).parse("bb")
    finally:
        resources.lark_parser.cache_clear()
    assert len(list((tmp_path / "cache").glob("toy-*.lark"))) == 2
    assert not list((tmp_path / "cache").glob("*.tmp"))


def test_a_cached_parser_is_not_rebuilt(tmp_path, monkeypatch):
    """The second process start reads the LALR tables instead of building them."""
    import lark

    from symsg import resources

    monkeypatch.setenv("SYMSG_CACHE_DIR", str(tmp_path))
    resources.lark_parser.cache_clear()
    try:
        resources.lark_parser("pddl.lark", ("domain", "problem"))
        assert len(list(tmp_path.glob("pddl-*.lark"))) == 1
        resources.lark_parser.cache_clear()

        def no_build(self, *a, **k):
            raise AssertionError("the parser was rebuilt despite its cache")

        monkeypatch.setattr(lark.Lark, "_build_parser", no_build)
        parser = resources.lark_parser("pddl.lark", ("domain", "problem"))
        assert parser.parse("(define (domain d))", start="domain")
    finally:
        resources.lark_parser.cache_clear()


def _python(code: str) -> list[str]:
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    return r.stdout.splitlines()


@pytest.mark.parametrize("run, ok", [
    # the command's process
    ("from symsg import cli; print(cli.main(['solve', 'examples/arch/problem.pddl', '--json', "
     "'-q']))", "0"),
    # a program that uses the library
    ("import symsg; print(symsg.load('examples/arch/problem.pddl').build('symbolic').solve()"
     ".certified)", "True"),
])
def test_dd_is_loaded_without_networkx(run, ok):
    """dd's optional networkx import is skipped (start-up time), and networkx still imports
    normally afterwards."""
    lines = _python(f"import sys; {run}; print('networkx' in sys.modules); "
                    "import networkx; print(networkx.__name__)")
    assert lines[-3:] == [ok, "False", "networkx"]
