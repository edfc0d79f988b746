"""The installed package ships every subpackage, grammar and example file of the source tree."""

import importlib.resources
from pathlib import Path

import symsg

ROOT = Path(__file__).resolve().parent.parent


def test_pyproject_lists_every_subpackage():
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    listed = set(config["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts)
             for p in (ROOT / "symsg").rglob("__init__.py")}
    assert "symsg.symbolic" in found
    assert not found - listed, f"not in pyproject.toml's packages: {sorted(found - listed)}"


def test_installed_package_lists_every_grammar():
    source = sorted(p.name for p in (ROOT / "grammar").glob("*.lark"))
    installed = sorted(f.name for f in importlib.resources.files("symsg.grammar").iterdir()
                       if f.name.endswith(".lark"))
    assert source, "the source tree has no grammar"
    assert installed == source


def test_installed_package_ships_examples():
    source = sorted(str(p.relative_to(ROOT / "examples")) for p in (ROOT / "examples").glob("*/*.pddl"))
    root = importlib.resources.files("symsg.examples")
    installed = sorted(f"{d.name}/{f.name}" for d in root.iterdir() if d.is_dir()
                       for f in d.iterdir() if f.name.endswith(".pddl"))
    assert installed == source


def test_readme_commands_match_ci():
    readme = (ROOT / "README.md").read_text()
    cmds = [l for l in readme.splitlines() if l.startswith("python3 -m venv ")]
    assert len(cmds) >= 2
    assert "symsg demo" in cmds[0]
    assert "pytest" in cmds[1] and "[test]" in cmds[1]


def test_public_api_names():
    for name in symsg.__all__:
        assert getattr(symsg, name).__doc__ or name == "__version__"
