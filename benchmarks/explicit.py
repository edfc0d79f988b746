"""Benchmark the explicit engine on pick-and-place (docs/semantics.md 5.1): build + solve, time, peak RSS.

Usage::

    python benchmarks/explicit.py --objects 5 --locations 9            # IR built directly
    python benchmarks/explicit.py --problem DIR                        # DIR/problem.pddl + spec.ltlf
    python benchmarks/explicit.py ... --objective pmax --sound --out benchmarks/results/explicit.jsonl
    python benchmarks/generate.py pickplace --objects 5 --locations 8 --scenario prob \
        --lost 0.02 --out /tmp/lost58                                   # quantitative family
    python benchmarks/explicit.py --problem /tmp/lost58 --sound --name pickplace-lost-5x8

The direct builder follows docs/semantics.md 5.1 exactly (variables rloc, hloc, turn
and each object's position; scenario "1to1" or "prob"), so the engine can be
measured independently of the PDDL front end; ``--problem`` goes through
``symsg.api.load`` (grounding included in the reported time). Peak memory is
the process's maximum resident set size (``harness.peak_rss_mb``).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from pathlib import Path

from symsg.model import ir

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:      # harness.py sits beside this script
    sys.path.insert(0, str(HERE))

import harness  # noqa: E402


def pickplace_game(n: int, num_locations: int, scenario: str = "1to1") -> ir.Game:
    """The 5.1 pick-and-place game as an IR Game (locations 0 RG, 1 HG, 2..L-2, L-1 TERM)."""
    if scenario not in ("1to1", "prob"):
        raise ValueError("scenario must be 1to1 or prob")
    L = num_locations
    TERM = L - 1
    places = range(2, TERM)                     # placement locations
    agent_locs = tuple(str(i) for i in range(2, L))
    variables = [ir.Variable("turn", ("robot", "human"), "turn"),
                 ir.Variable("rloc", agent_locs, "group"),
                 ir.Variable("hloc", agent_locs, "group")]
    variables += [ir.Variable(f"o{j}", tuple(str(i) for i in range(L - 1)), "group")
                  for j in range(n)]
    TURN, R, H = 0, 1, 2
    obj = [3 + j for j in range(n)]

    def at(var, loc):                            # agent variable value index of a location
        return ir.Eq(var, loc - 2)

    def flip(to):
        return ir.Assign(TURN, to)

    empty = {g: ir.conj(*(ir.neg(ir.Eq(o, g)) for o in obj)) for g in (0, 1)}
    actions: list[ir.Action] = []
    ROBOT, HUMAN = ir.ROBOT, ir.HUMAN
    my = {ROBOT: ir.Eq(TURN, ROBOT), HUMAN: ir.Eq(TURN, HUMAN)}
    # robot
    actions.append(ir.Action("rstay", ROBOT, ir.conj(my[ROBOT], at(R, TERM)),
                             (ir.Outcome(1.0, (flip(HUMAN),)),)))
    for i in range(2, L):
        actions.append(ir.Action(f"rmove l{i}", ROBOT, ir.conj(my[ROBOT], ir.neg(at(R, TERM))),
                                 (ir.Outcome(1.0, (ir.Assign(R, i - 2), flip(HUMAN))),)))
    for j, o in enumerate(obj):
        here = ir.disj(*(ir.conj(ir.Eq(o, l), at(R, l)) for l in places))
        actions.append(ir.Action(f"rgrasp o{j}", ROBOT, ir.conj(my[ROBOT], empty[0], here),
                                 (ir.Outcome(0.9, (ir.Assign(o, 0), flip(HUMAN))),
                                  ir.Outcome(0.1, (flip(HUMAN),)))))
        actions.append(ir.Action(
            f"rplace o{j}", ROBOT, ir.conj(my[ROBOT], ir.Eq(o, 0), ir.neg(at(R, TERM))),
            (ir.Outcome(1.0, tuple(ir.Assign(o, l, at(R, l)) for l in places) + (flip(HUMAN),)),)))
    # human
    if scenario == "1to1":
        actions.append(ir.Action("hstay", HUMAN, ir.conj(my[HUMAN], at(H, TERM)),
                                 (ir.Outcome(1.0, (flip(ROBOT),)),)))
        for i in range(2, L):
            g = ir.conj(my[HUMAN], ir.neg(at(H, TERM)), empty[1] if i == TERM else ir.TRUE)
            actions.append(ir.Action(f"hmove l{i}", HUMAN, g,
                                     (ir.Outcome(1.0, (ir.Assign(H, i - 2), flip(ROBOT))),)))
        for j, o in enumerate(obj):
            here = ir.disj(*(ir.conj(ir.Eq(o, l), at(H, l)) for l in places))
            actions.append(ir.Action(f"hgrasp o{j}", HUMAN, ir.conj(my[HUMAN], empty[1], here),
                                     (ir.Outcome(1.0, (ir.Assign(o, 1), flip(ROBOT))),)))
            actions.append(ir.Action(
                f"hplace o{j}", HUMAN, ir.conj(my[HUMAN], ir.Eq(o, 1), ir.neg(at(H, TERM))),
                (ir.Outcome(1.0, tuple(ir.Assign(o, l, at(H, l)) for l in places)
                            + (flip(ROBOT),)),)))
    else:
        drop = tuple(ir.Assign(o, 2, ir.Eq(o, 1)) for o in obj)
        actions.append(ir.Action("hstay", HUMAN, ir.conj(my[HUMAN], at(H, TERM)),
                                 (ir.Outcome(1.0, drop + (flip(ROBOT),)),)))
        stop = ir.Assign(H, TERM - 2)
        for i in range(2, TERM):
            actions.append(ir.Action(f"hmove l{i}", HUMAN, ir.conj(my[HUMAN], ir.neg(at(H, TERM))),
                                     (ir.Outcome(0.95, (ir.Assign(H, i - 2), flip(ROBOT))),
                                      ir.Outcome(0.05, (stop, flip(ROBOT))))))
        actions.append(ir.Action(f"hmove l{TERM}", HUMAN, ir.conj(my[HUMAN], ir.neg(at(H, TERM))),
                                 (ir.Outcome(1.0, (stop, flip(ROBOT))),)))
        for j, o in enumerate(obj):
            here = ir.disj(*(ir.conj(ir.Eq(o, l), at(H, l)) for l in places))
            actions.append(ir.Action(f"hgrasp o{j}", HUMAN, ir.conj(my[HUMAN], empty[1], here),
                                     (ir.Outcome(0.95, (ir.Assign(o, 1), flip(ROBOT))),
                                      ir.Outcome(0.05, (stop, flip(ROBOT))))))
            actions.append(ir.Action(
                f"hplace o{j}", HUMAN, ir.conj(my[HUMAN], ir.Eq(o, 1), ir.neg(at(H, TERM))),
                (ir.Outcome(0.95, tuple(ir.Assign(o, l, at(H, l)) for l in places)
                            + (flip(ROBOT),)),
                 ir.Outcome(0.05, (stop, flip(ROBOT))))))
    goalterm = ir.conj(at(R, TERM), at(H, TERM))
    goalcleaned = ir.conj(*(ir.Eq(o, j + 2) for j, o in enumerate(obj)))
    initial = (0, 0, 0) + (2,) * n
    return ir.Game(tuple(variables), initial, TURN, tuple(actions),
                   ir.Automaton.eventually(ir.conj(goalterm, goalcleaned)),
                   (("goalterm", goalterm), ("goalcleaned", goalcleaned)),
                   f"pickplace-{scenario}-{n}x{L}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=5)
    ap.add_argument("--locations", type=int, default=9)
    ap.add_argument("--scenario", choices=("1to1", "prob"), default="1to1")
    ap.add_argument("--problem", type=Path, help="folder with problem.pddl and spec.ltlf")
    ap.add_argument("--objective", default="pmax")
    ap.add_argument("--sound", action="store_true")
    ap.add_argument("--epsilon", type=float, default=1e-6)
    ap.add_argument("--timeout", type=float)
    ap.add_argument("--out", type=Path, help="append the result (JSON lines) to this file")
    ap.add_argument("--name", help="benchmark name in the result (default: the model's name)")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        stream=sys.stderr, format="%(name)s: %(message)s")
    from symsg import explicit

    t0 = time.perf_counter()
    if args.problem is not None:
        from symsg.api import load
        spec = args.problem / "spec.ltlf"
        game = load(args.problem / "problem.pddl", spec if spec.exists() else None) \
            .build("explicit").ir
        name = args.name or args.problem.name
    else:
        game = pickplace_game(args.objects, args.locations, args.scenario)
        name = game.name
    t_model = time.perf_counter() - t0
    res = explicit.solve(game, args.objective, epsilon=args.epsilon, sound=args.sound,
                         timeout=args.timeout)
    wall = time.perf_counter() - t0
    peak = harness.peak_rss_mb() * 2**20
    row = {"benchmark": name, "engine": "explicit", "objective": res.objective,
           "sound": args.sound, "value": res.value, "lower": res.lower, "upper": res.upper,
           "certified": res.certified, "states": res.stats["states"],
           "choices": res.stats["choices"], "transitions": res.stats["transitions"],
           "product_states": res.stats["product_states"], "iterations": res.iterations,
           "model_s": round(t_model, 3), "time_s": {k: round(v, 3) for k, v in res.time_s.items()},
           "wall_s": round(wall, 3), "peak_rss_mb": round(peak / 2**20, 1),
           "bytes_per_transition": round(peak / max(1, res.stats["transitions"]), 1)}
    print(json.dumps(row))
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        with open(args.out, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(row) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
