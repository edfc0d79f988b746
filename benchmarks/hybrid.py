"""Benchmark the hybrid engine and the automatic choice against the explicit and symbolic engines.

Usage::

    python benchmarks/hybrid.py                         # the default sweep (minutes)
    python benchmarks/hybrid.py --quick                 # small sizes only
    python benchmarks/hybrid.py --lost-sizes 3x7,5x8 --paper-sizes 3x7 --timeout 600
    python benchmarks/hybrid.py --lost-sizes 5x8 --paper-sizes "" --max-memory 1 --tag=-1GiB \
        --lost-engines explicit,hybrid,auto --append   # the same --max-memory for every engine
    python benchmarks/hybrid.py --lost-sizes 5x8 --paper-sizes "" --address-space 1.25 \
        --max-memory 1.1 --tag=-AS1.25GiB --lost-engines explicit,hybrid,auto --append
        # the same real memory (RLIMIT_AS) for every engine

Families (generated with ``benchmarks/generate.py`` into a cache folder):

* the quantitative family pickplace-lost (``--scenario prob --lost 0.02``,
  docs/semantics.md 6), where numerical iteration dominates: engines ``explicit``,
  ``hybrid``, ``auto``, ``symbolic``; the acceptance target is hybrid and auto
  within 1.5x of explicit;
* the paper's families (pickplace ``1to1`` and ``prob``), decided by the
  qualitative stage: ``auto`` against ``symbolic``; the target is within 1.2x.

Every run is a subprocess (one at a time: the machine is shared) with a
wall-clock timeout (``harness.run_child``); the child loads and grounds the problem, then times
``engine.solve`` alone (``solve_s``: the engine's work, parse and grounding
excluded, as they are the same for every engine) and reports the value, the
engine's phase times and its peak RSS. ``symbolic`` is run as the CLI runs it
(with its strategy check) and as ``symbolic-nocheck`` (``check_strategy=False``,
what ``hybrid`` and ``auto`` do by default), so that both comparisons are shown.
Results: ``benchmarks/results/hybrid.csv`` and ``hybrid.json`` (one row per
instance x engine, the minimum of ``--repeat`` runs).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
if str(HERE) not in sys.path:      # generate.py and harness.py sit beside this script
    sys.path.insert(0, str(HERE))

import harness  # noqa: E402

LOST_SIZES = "3x7,3x9,3x11,5x8"
PAPER_SIZES = "3x7,3x11,5x8,5x12"
LOST_ENGINES = ("explicit", "hybrid", "auto", "symbolic-nocheck", "symbolic")
PAPER_ENGINES = ("auto", "symbolic-nocheck", "symbolic")
COLUMNS = ["family", "instance", "engine", "status", "value", "lower", "upper", "engine_used",
           "states", "product_states", "maybe_states", "iterations", "solve_s", "wall_s",
           "time_s", "peak_rss_mb", "engine_choice", "error", "load_avg"]


def child(problem: str, spec: str, engine: str, objective: str,
          max_memory: int | None = None) -> None:
    """Run one solve in this process and print one JSON line (the ``--child`` mode)."""
    import symsg
    from symsg import api
    from symsg.errors import ResourceLimit
    from symsg.model.solution import SolveOptions

    name, kw = engine, {}
    if engine == "symbolic-nocheck":
        name, kw = "symbolic", {"check_strategy": False}
    if max_memory is not None:
        kw["max_memory"] = max_memory
    game = symsg.load(problem, spec).build(name).ir
    solver = api.get_engine(name)
    t0 = time.perf_counter()
    try:
        res = solver.solve(game, objective, SolveOptions(**kw))
    except (ResourceLimit, MemoryError) as exc:   # a memory limit: a result, not a crash
        print(json.dumps({"status": "limit", "error": (str(exc) or type(exc).__name__)[:300],
                          "solve_s": time.perf_counter() - t0,
                          "peak_rss_mb": harness.peak_rss_mb()}))
        return
    solve_s = time.perf_counter() - t0
    st = res.stats
    print(json.dumps({"value": res.value, "lower": res.lower, "upper": res.upper,
                      "engine_used": res.engine, "states": st.get("states"),
                      "product_states": st.get("product_states"),
                      "maybe_states": st.get("maybe_states",
                                             (st.get("engine_choice") or {}).get("maybe_states")),
                      "iterations": res.iterations, "solve_s": solve_s,
                      "time_s": {k: round(v, 4) for k, v in res.time_s.items()},
                      "peak_rss_mb": harness.peak_rss_mb(),
                      "engine_choice": st.get("engine_choice")}, default=str))


def generate(cache: Path, scenario: str, size: str, lost: float | None) -> Path:
    n, loc = size.split("x")
    tag = f"{scenario}-{size}" + (f"-lost{lost}" if lost else "")
    out = cache / tag
    if not (out / "problem.pddl").is_file():
        import generate  # benchmarks/generate.py
        generate.write(generate.pickplace(int(n), int(loc), scenario,
                                          str(lost) if lost else None), out)
    return out


def run_one(inst: Path, engine: str, objective: str, timeout: float,
            max_memory_gib: float | None = None, address_space_gib: float | None = None) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", str(inst / "problem.pddl"),
           str(inst / "spec.ltlf"), engine, objective]
    if max_memory_gib is not None:
        cmd += ["--max-memory", str(max_memory_gib)]
    load = harness.load_average()
    proc = harness.run_child(cmd, timeout, None if address_space_gib is None
                             else int(address_space_gib * harness.GIB))
    if proc.killed:
        return {"status": "timeout", "wall_s": proc.wall_s, "error": f"killed after {timeout} s",
                "load_avg": load}
    row = harness.last_json(proc.stdout) if proc.returncode == 0 else None
    if row is None:
        return {"status": "error", "wall_s": proc.wall_s, "error": harness.last_line(proc.stderr),
                "load_avg": load}
    row.setdefault("status", "ok")
    row.update(wall_s=proc.wall_s, load_avg=load)
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--child", nargs=4, metavar=("PROBLEM", "SPEC", "ENGINE", "OBJECTIVE"),
                    help=argparse.SUPPRESS)
    ap.add_argument("--lost-sizes", default=LOST_SIZES)
    ap.add_argument("--paper-sizes", default=PAPER_SIZES)
    ap.add_argument("--quick", action="store_true", help="3x7 and 3x9 only")
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--cache", default="/tmp/symsg-hybrid-bench")
    ap.add_argument("--out", default=str(RESULTS / "hybrid"))
    ap.add_argument("--lost-engines", default=",".join(LOST_ENGINES))
    ap.add_argument("--paper-engines", default=",".join(PAPER_ENGINES))
    ap.add_argument("--max-memory", type=float, default=None, metavar="GIB",
                    help="the engines' memory limit (symsg solve --max-memory), the same for all")
    ap.add_argument("--address-space", type=float, default=None, metavar="GIB",
                    help="an RLIMIT_AS for every child (the real memory, all engines alike)")
    ap.add_argument("--tag", default="", help="suffix of the instance name in the results")
    ap.add_argument("--append", action="store_true",
                    help="merge into the existing results (same instance and engine: replaced)")
    args = ap.parse_args(argv)
    if args.child:
        child(*args.child, max_memory=None if args.max_memory is None
              else int(args.max_memory * (1 << 30)))
        return 0
    if args.quick:
        args.lost_sizes, args.paper_sizes = "3x7,3x9", "3x7"
    cache = Path(args.cache)
    cache.mkdir(parents=True, exist_ok=True)
    plan = []
    for size in filter(None, args.lost_sizes.split(",")):
        inst = generate(cache, "prob", size, 0.02)
        plan += [("pickplace-lost", f"{size}-p0.02{args.tag}", inst, e)
                 for e in args.lost_engines.split(",") if e]
    for scen in ("1to1", "prob"):
        for size in filter(None, args.paper_sizes.split(",")):
            inst = generate(cache, scen, size, None)
            plan += [(f"pickplace-{scen}", f"{size}{args.tag}", inst, e)
                     for e in args.paper_engines.split(",") if e]
    rows = []
    for family, name, inst, engine in plan:
        runs = [run_one(inst, engine, "pmax", args.timeout, args.max_memory, args.address_space)
                for _ in range(args.repeat)]
        ok = [r for r in runs if r["status"] == "ok"]
        best = min(ok, key=lambda r: r["solve_s"]) if ok else runs[0]
        row = {"family": family, "instance": name, "engine": engine, **best}
        rows.append(row)
        print(f"{family:16} {name:12} {engine:17} {row['status']:7} "
              f"value={row.get('value')} solve={row.get('solve_s', float('nan')):.2f}s "
              f"wall={row['wall_s']:.2f}s rss={row.get('peak_rss_mb')}MB "
              f"used={row.get('engine_used')}", flush=True)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if args.append and out.with_suffix(".json").is_file():
        new = {(r["family"], r["instance"], r["engine"]) for r in rows}
        old = json.loads(out.with_suffix(".json").read_text(encoding="utf-8"))["rows"]
        rows = [r for r in old if (r["family"], r["instance"], r["engine"]) not in new] + rows
    harness.write_csv(out.with_suffix(".csv"), COLUMNS, rows)
    summary = ratios(rows)
    harness.write_json(out.with_suffix(".json"), {"rows": rows, "ratios": summary})
    for line in summary:
        print(line)
    return 0


def ratios(rows: list[dict]) -> list[str]:
    """Solve-time ratios: hybrid/auto vs explicit, auto vs symbolic (with and without check)."""
    by = {(r["family"], r["instance"], r["engine"]): r for r in rows}
    out = []
    for (fam, inst, eng), r in sorted(by.items()):
        if r.get("status") != "ok":
            continue
        refs = ("explicit", "symbolic-nocheck", "symbolic") if fam == "pickplace-lost" else \
            ("symbolic-nocheck", "symbolic")
        if eng not in ("hybrid", "auto"):
            continue
        for ref in refs:
            b = by.get((fam, inst, ref))
            if b and b.get("status") == "ok" and b["solve_s"] > 0:
                out.append(f"{fam} {inst}: {eng}/{ref} = {r['solve_s'] / b['solve_s']:.2f} "
                           f"({r['solve_s']:.2f} s / {b['solve_s']:.2f} s)")
            elif b:
                out.append(f"{fam} {inst}: {eng} {r['solve_s']:.2f} s; {ref} {b.get('status')}")
    return out


if __name__ == "__main__":
    sys.exit(main())
