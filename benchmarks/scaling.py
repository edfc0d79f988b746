"""Scaling benchmark of the symbolic engine on pick-and-place (docs/semantics.md 5.1 and 6).

Usage::

    python benchmarks/scaling.py                       # the default sweep (long)
    python benchmarks/scaling.py --sizes 3x7,5x9 --scenarios 1to1,prob --timeout 120
    python benchmarks/scaling.py --sizes 3x7 --scenarios lost --engines symbolic,explicit
    python benchmarks/scaling.py --sizes 3x7,5x8 --scenarios lost \
        --engines symbolic,symbolic-sound --repeat 3 --out scaling-sound  # certified/plain
    python benchmarks/scaling.py --one 5x9 1to1 object-major   # one instance, prints JSON

Each instance runs in a subprocess (``--one``) with a wall-clock timeout and an
address-space limit (``harness.run_child``); rows go to ``benchmarks/results/scaling.csv`` and
``scaling.json`` with per-phase times and DD sizes. The game is built as IR
directly from docs/semantics.md 5.1 by :func:`pickplace_game` (rloc, hloc, turn and
one variable per object), so the benchmark measures the engine, not the PDDL
pipeline; the scenario "lost" is pickplace-lost (section 6, P = 0.02).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
if str(HERE) not in sys.path:      # harness.py sits beside this script
    sys.path.insert(0, str(HERE))

import harness  # noqa: E402

RG, HG = 0, 1


def pickplace_game(n: int, locations: int, scenario: str = "1to1", lost: float | None = None):
    """The docs/semantics.md 5.1 pick-and-place game as an IR Game (scenario 1to1, prob or lost)."""
    from symsg.model import ir

    if scenario == "lost":
        scenario, lost = "prob", 0.02 if lost is None else lost
    L = locations
    term = L - 1
    agent_vals = tuple(f"l{i}" for i in range(2, term)) + ("term",)
    obj_vals = ("rg", "hg") + tuple(f"l{i}" for i in range(2, term)) + (("lost",) if lost else ())
    TURN, R, H = 0, 1, 2
    variables = [ir.Variable("turn", ("robot", "human"), "turn"),
                 ir.Variable("rloc", agent_vals, "group"),
                 ir.Variable("hloc", agent_vals, "group")]
    variables += [ir.Variable(f"o{j}", obj_vals, "group") for j in range(n)]
    O = [3 + j for j in range(n)]

    def at(var, loc):        # agent variable == location number
        return ir.Eq(var, loc - 2)

    def obj(j, loc):         # object j at location number (0 RG, 1 HG, 2.. placements, L LOST)
        return ir.Eq(O[j], loc if loc < term else len(obj_vals) - 1)

    def flip(p):
        return ir.Assign(TURN, 1 - p)

    acts = []
    empty_rg = ir.conj(*[ir.Not(obj(j, RG)) for j in range(n)])
    empty_hg = ir.conj(*[ir.Not(obj(j, HG)) for j in range(n)])
    rturn, hturn = ir.Eq(TURN, 0), ir.Eq(TURN, 1)
    ok = 0.9 if lost is None else 1.0 - 0.1 - lost
    # robot
    acts.append(ir.Action("wait r", 0, ir.conj(rturn, at(R, term)), (ir.Outcome(1.0, (flip(0),)),),
                          cost=1.0, schema="wait"))
    for i in range(2, term + 1):
        acts.append(ir.Action(f"move r {i}", 0, ir.conj(rturn, ir.Not(at(R, term))),
                              (ir.Outcome(1.0, (flip(0), ir.Assign(R, i - 2))),), cost=1.0,
                              schema="move"))
    for j in range(n):
        for loc in range(2, term):
            outs = [ir.Outcome(ok, (flip(0), ir.Assign(O[j], RG))), ir.Outcome(0.1, (flip(0),))]
            if lost:
                outs.append(ir.Outcome(lost, (flip(0), ir.Assign(O[j], len(obj_vals) - 1))))
            acts.append(ir.Action(f"grasp r o{j} {loc}", 0,
                                  ir.conj(rturn, at(R, loc), obj(j, loc), empty_rg), tuple(outs),
                                  cost=1.0, schema="grasp"))
            acts.append(ir.Action(f"place r o{j} {loc}", 0, ir.conj(rturn, at(R, loc), obj(j, RG)),
                                  (ir.Outcome(1.0, (flip(0), ir.Assign(O[j], loc))),), cost=1.0,
                                  schema="place"))
    # human
    if scenario == "1to1":
        acts.append(ir.Action("wait h", 1, ir.conj(hturn, at(H, term)),
                              (ir.Outcome(1.0, (flip(1),)),), schema="wait"))
        for i in range(2, term + 1):
            g = ir.conj(hturn, ir.Not(at(H, term)), *([empty_hg] if i == term else []))
            acts.append(ir.Action(f"move h {i}", 1, g,
                                  (ir.Outcome(1.0, (flip(1), ir.Assign(H, i - 2))),), schema="move"))
        for j in range(n):
            for loc in range(2, term):
                acts.append(ir.Action(f"grasp h o{j} {loc}", 1,
                                      ir.conj(hturn, at(H, loc), obj(j, loc), empty_hg),
                                      (ir.Outcome(1.0, (flip(1), ir.Assign(O[j], HG))),),
                                      schema="grasp"))
                acts.append(ir.Action(f"place h o{j} {loc}", 1,
                                      ir.conj(hturn, at(H, loc), obj(j, HG)),
                                      (ir.Outcome(1.0, (flip(1), ir.Assign(O[j], loc))),),
                                      schema="place"))
    else:
        drop = tuple(ir.Assign(O[j], 2, obj(j, HG)) for j in range(n))
        acts.append(ir.Action("wait h", 1, ir.conj(hturn, at(H, term)),
                              (ir.Outcome(1.0, (flip(1),) + drop),), schema="wait"))
        quit_ = (flip(1), ir.Assign(H, term - 2))
        for i in range(2, term):
            acts.append(ir.Action(f"move h {i}", 1, ir.conj(hturn, ir.Not(at(H, term))),
                                  (ir.Outcome(0.95, (flip(1), ir.Assign(H, i - 2))),
                                   ir.Outcome(0.05, quit_)), schema="move"))
        acts.append(ir.Action(f"move h {term}", 1, ir.conj(hturn, ir.Not(at(H, term))),
                              (ir.Outcome(1.0, quit_),), schema="move"))
        for j in range(n):
            for loc in range(2, term):
                acts.append(ir.Action(f"grasp h o{j} {loc}", 1,
                                      ir.conj(hturn, at(H, loc), obj(j, loc), empty_hg),
                                      (ir.Outcome(0.95, (flip(1), ir.Assign(O[j], HG))),
                                       ir.Outcome(0.05, quit_)), schema="grasp"))
                acts.append(ir.Action(f"place h o{j} {loc}", 1,
                                      ir.conj(hturn, at(H, loc), obj(j, HG)),
                                      (ir.Outcome(0.95, (flip(1), ir.Assign(O[j], loc))),
                                       ir.Outcome(0.05, quit_)), schema="place"))
    goalterm = ir.conj(at(R, term), at(H, term))
    cleaned = ir.conj(*[obj(j, j + 2) for j in range(n)]) if n + 2 <= term else ir.FALSE
    goal = ir.conj(goalterm, cleaned)
    initial = (0, 0, 0) + (2,) * n
    name = f"pickplace-{scenario}{'-lost' if lost else ''}-{n}x{L}"
    return ir.Game(tuple(variables), initial, TURN, tuple(acts), ir.Automaton.eventually(goal),
                   labels=(("goalterm", goalterm), ("goalcleaned", cleaned)), name=name)


# ---------------------------------------------------------------- one instance (child process)

def run_one(size: str, scenario: str, order: str, engine: str, objective: str) -> dict:
    n, L = (int(x) for x in size.split("x"))
    t0 = time.perf_counter()
    game = pickplace_game(n, L, scenario)
    t_ir = time.perf_counter() - t0
    base, _, mode = engine.partition("-")         # "symbolic-sound": certified bounds
    sound = mode == "sound"
    if base == "symbolic":
        from symsg.symbolic import solve
        res = solve(game, objective, order=order, check_strategy=False, sound=sound)
    else:
        from symsg.explicit import solve
        res = solve(game, objective, sound=sound)
    total = time.perf_counter() - t0
    st = res.stats
    return {"instance": f"{scenario}-{size}", "objects": n, "locations": L, "scenario": scenario,
            "order": order, "engine": engine, "objective": objective, "status": "ok",
            "value": res.value, "lower": res.lower, "upper": res.upper,
            "states": st.get("states"), "choices": st.get("choices"),
            "transitions": st.get("transitions"), "product_states": st.get("product_states"),
            "iterations": res.iterations, "time_total_s": round(total, 3),
            "time_ir_s": round(t_ir, 3),
            **{f"time_{k}_s": round(v, 3) for k, v in res.time_s.items()},
            "dd_nodes": json.dumps(st.get("dd_nodes", {})),
            "peak_rss_mb": harness.peak_rss_mb(), "cpu_s": harness.cpu_seconds(),
            "sweeps": st.get("qualitative_sweeps")}


# ---------------------------------------------------------------- the sweep

DEFAULT_SIZES = (["3x7", "3x9", "3x11", "3x13", "5x4", "5x6", "5x8", "5x9", "5x10", "5x12",
                  "8x12", "8x16", "8x20", "10x14", "10x20"])
PHASES = ["build", "reach", "prob0", "prob1", "iterate", "strategy"]
COLUMNS = (["instance", "objects", "locations", "scenario", "order", "engine", "objective",
            "status", "value", "lower", "upper", "states", "choices", "transitions",
            "product_states", "iterations", "time_total_s", "time_ir_s"]
           + [f"time_{p}_s" for p in PHASES] + ["dd_nodes", "peak_rss_mb", "cpu_s", "wall_s",
                                                  "load_avg", "repeats", "time_total_runs_s"])


def _run(size, scenario, order, engine, timeout, memory) -> dict:
    """One child run of ``--one``, as a row (status timeout/memory/error when it fails)."""
    objective = "pmax"
    cmd = [sys.executable, str(Path(__file__)), "--one", size, scenario, order, engine,
           objective]
    row = {"instance": f"{scenario}-{size}", "scenario": scenario, "order": order,
           "engine": engine, "objective": objective, "load_avg": harness.load_average()}
    p = harness.run_child(cmd, timeout, memory,
                          env={**os.environ, "PYTHONPATH": str(HERE.parent)})
    data = harness.last_json(p.stdout) if p.returncode == 0 else None
    if p.killed:
        row["status"] = "timeout"
    elif data is not None:
        row.update(data)
    else:
        row["status"] = "memory" if "Memory" in p.stderr else "error"
        sys.stderr.write(p.stderr[-2000:])
    row["wall_s"] = round(p.wall_s, 2)
    return row


def sweep(sizes, scenarios, orders, engines, timeout, memory, out_stem, repeat=1):
    """Every instance with every engine; with ``repeat``, the engines take turns for
    ``repeat`` rounds (so that they share the machine's load) and each row holds the
    medians (``harness.median_row``)."""
    RESULTS.mkdir(parents=True, exist_ok=True)
    rows = []
    for scenario in scenarios:
        for size in sizes:
            for order in orders:
                runs: dict[str, list] = {e: [] for e in engines}
                for _ in range(repeat):
                    for engine in engines:
                        runs[engine].append(_run(size, scenario, order, engine, timeout,
                                                 memory))
                for engine in engines:
                    row = harness.median_row(runs[engine], COLUMNS)
                    row["time_total_runs_s"] = json.dumps(
                        [r.get("time_total_s") for r in runs[engine]])
                    print(json.dumps({k: row.get(k) for k in
                                      ("instance", "order", "engine", "status", "value",
                                       "states", "wall_s", "time_total_s")}), flush=True)
                    rows.append(row)
                    _write(rows, out_stem)
    return rows


def _write(rows, stem):
    harness.write_csv(RESULTS / f"{stem}.csv", COLUMNS, rows)
    harness.write_json(RESULTS / f"{stem}.json", rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--one", nargs=5, metavar=("SIZE", "SCENARIO", "ORDER", "ENGINE", "OBJ"))
    ap.add_argument("--sizes", default=",".join(DEFAULT_SIZES))
    ap.add_argument("--scenarios", default="1to1,prob")
    ap.add_argument("--orders", default="object-major")
    ap.add_argument("--engines", default="symbolic",
                    help="comma-separated: symbolic, explicit (plain iteration), "
                         "symbolic-sound, explicit-sound (certified bounds)")
    ap.add_argument("--timeout", type=float, default=900)
    ap.add_argument("--memory", type=float, default=20, help="GiB per instance")
    ap.add_argument("--out", default="scaling")
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs per instance and engine, taking turns (medians kept)")
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(run_one(*args.one)))
        return
    sweep(args.sizes.split(","), args.scenarios.split(","), args.orders.split(","),
          args.engines.split(","), args.timeout, int(args.memory * (1 << 30)), args.out,
          args.repeat)


if __name__ == "__main__":
    main()
