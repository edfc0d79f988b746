"""benchmarks/check_files.py, the folder runner: pairing rules and statuses on a folder
of hand-made files (a split pair, a combined file, a named pair, a refused problem and a
problem without a domain)."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest

import check_files

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"


def _folder(tmp_path: Path) -> Path:
    root = tmp_path / "coll"
    (root / "split").mkdir(parents=True)
    shutil.copy(EX / "flat-tire" / "domain.pddl", root / "split" / "domain.pddl")
    shutil.copy(EX / "flat-tire" / "problem.pddl", root / "split" / "p01.pddl")
    (root / "ippc").mkdir()
    (root / "ippc" / "p01.pddl").write_text((EX / "servers" / "domain.pddl").read_text()
                                            + (EX / "servers" / "problem.pddl").read_text())
    (root / "named").mkdir()
    shutil.copy(EX / "servers" / "domain.pddl", root / "named" / "p03-domain.pddl")
    shutil.copy(EX / "servers" / "problem.pddl", root / "named" / "p03.pddl")
    bad = (EX / "servers" / "problem.pddl").read_text().replace("(link a b)", "(link a zz)")
    (root / "named" / "p04.pddl").write_text(bad)     # no p04-domain: by (:domain servers)
    (root / "named" / "p05.pddl").write_text("(define (problem q) (:domain elsewhere) (:init) (:goal (and)))")
    return root


def test_pairing_rules(tmp_path):
    root = _folder(tmp_path)
    pairs = {p.relative_to(root).as_posix(): d and d.relative_to(root).as_posix()
             for p, d in check_files.pair(root)}
    assert pairs == {"split/p01.pddl": "split/domain.pddl", "ippc/p01.pddl": "ippc/p01.pddl",
                     "named/p03.pddl": "named/p03-domain.pddl",
                     "named/p04.pddl": "named/p03-domain.pddl", "named/p05.pddl": None}


@pytest.mark.parametrize("command", ["load", "info"])
def test_statuses_in_the_csv(tmp_path, command):
    root = _folder(tmp_path)
    out = tmp_path / "out.csv"
    assert check_files.main([str(root), "--out", str(out), "--timeout", "60", "--command", command]) == 0
    rows = {Path(r["file"]).relative_to(root).as_posix(): r for r in csv.DictReader(out.open())}
    assert {k: r["status"] for k, r in rows.items()} == {
        "split/p01.pddl": "accepted", "ippc/p01.pddl": "accepted", "named/p03.pddl": "accepted",
        "named/p04.pddl": "refused", "named/p05.pddl": "no-domain"}
    assert rows["split/p01.pddl"]["players"] == "robot"
    if command == "info":
        assert int(rows["split/p01.pddl"]["states"]) > 1
    assert "unknown object 'zz'" in rows["named/p04.pddl"]["message"]
    assert float(rows["ippc/p01.pddl"]["seconds"]) > 0
