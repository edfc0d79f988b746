"""The symbolic engine's transition count on actions with many outcomes.

IPPC-style ``forall`` effects with a probabilistic effect per object give an action
2^k outcomes (here restarting a machine of a fully linked network of six: 64); the
count of distinct successors must equal the explicit engine's enumeration.
"""

from __future__ import annotations

from pathlib import Path

import symsg
from symsg.explicit import engine as explicit
from symsg.symbolic import engine as symbolic, reach

ROOT = Path(__file__).resolve().parent.parent


def _servers(tmp_path: Path, n: int) -> Path:
    machines = [f"m{i}" for i in range(n)]
    links = " ".join(f"(link {a} {b})" for a in machines for b in machines if a != b)
    (tmp_path / "domain.pddl").write_text(
        (ROOT / "examples" / "servers" / "domain.pddl").read_text(encoding="utf-8"))
    problem = tmp_path / "problem.pddl"
    problem.write_text(f"(define (problem servers-{n}) (:domain servers)\n"
                       f"  (:objects {' '.join(machines)} - machine)\n  (:init {links})\n"
                       "  (:goal (forall (?m - machine) (up ?m)))\n"
                       "  (:metric minimize (total-cost)))\n", encoding="utf-8")
    return problem


def test_many_outcomes_are_counted_as_the_explicit_engine_enumerates(tmp_path):
    game = symsg.load(_servers(tmp_path, 6)).build().ir
    assert max(len(a.outcomes) for a in game.actions) == 64
    ctx, _ = symbolic.build(game)
    got = reach.counts(ctx)
    ref = explicit.model_stats(game)
    for key in ("states", "choices", "transitions", "deadlocks", "product_states"):
        assert got[key] == ref[key], key
