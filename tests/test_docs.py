"""The repository documents itself: no pointer outside it, every docs/ page it names exists."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TREES = ["README.md", "docs", "symsg", "tests", "benchmarks", "papers", "examples", "grammar"]
# spelled in pieces, so that this file does not match itself
OUTSIDE = ["SEMANTICS" + ".md", "ARCHITECTURE" + ".md", "../" + "shared", "shared" + "/design",
           "shared" + "/paper"]


def text_files():
    for name in TREES:
        path = ROOT / name
        files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for f in files:
            if f.suffix in (".md", ".py", ".pddl", ".ltlf", ".lark", ".toml", ".txt"):
                try:
                    yield f, f.read_text(encoding="utf-8")
                except UnicodeDecodeError:
                    continue          # deliberately broken inputs of the error tests


def test_nothing_points_outside_the_repository():
    hits = [f"{f.relative_to(ROOT)}: {needle}" for f, text in text_files()
            for needle in OUTSIDE if needle in text]
    assert hits == []


def test_every_docs_page_that_is_named_exists():
    named = {m for _, text in text_files() for m in re.findall(r"\bdocs/([\w-]+\.md)\b", text)}
    assert named >= {"semantics.md", "cli.md", "domain-files.md", "strategy-format.md"}
    missing = sorted(n for n in named if not (ROOT / "docs" / n).is_file())
    assert missing == []


@pytest.mark.parametrize("page", sorted(p.name for p in (ROOT / "docs").glob("*.md")) + ["README"])
def test_relative_links_resolve(page):
    path = ROOT / "README.md" if page == "README" else ROOT / "docs" / page
    for target in re.findall(r"\]\(([^)#\s]+)\)", path.read_text(encoding="utf-8")):
        if "://" in target:
            continue
        assert (path.parent / target).exists(), f"{page}: broken link {target}"


def test_the_readme_lists_the_docs_pages():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for page in ("semantics.md", "cli.md", "domain-files.md", "strategy-format.md", "pddl.md",
                 "ltlf.md", "engines.md"):
        assert f"docs/{page}" in readme, page
