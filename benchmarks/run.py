"""Benchmark harness: sweep a family over sizes, run symsg per instance and engine, record.

Usage::

    python benchmarks/run.py pickplace --quick                 # the paper's sizes, minutes
    python benchmarks/run.py pickplace --sizes 3x7,5x9 --scenarios 1to1,prob \
        --engines symbolic,explicit --timeout 600 --memory 8G --repeat 3
    python benchmarks/run.py pickplace-lost --sizes 3x7,3x9 --lost 0.02
    python benchmarks/run.py deadlock ; python benchmarks/run.py tictactoe
    python benchmarks/run.py arch                              # the shipped example
    python benchmarks/run.py pickplace --prism /opt/prism-games/bin/prism   # optional peer

Each instance is generated with ``benchmarks/generate.py`` into a cache folder, then
``symsg solve --json`` runs as a subprocess with a wall-clock timeout and an address-space
limit (``RLIMIT_AS``); the child reports its own peak RSS (``peak_rss_mb``) and ``wait4``
gives the kernel's figure even when the child is killed (``wait4_rss_mb``). Results go to
``<results dir>/<family>.csv`` and ``.json``: one row per instance x task x engine x mode,
the median of ``--repeat`` runs. Rows already present with status ``ok`` or ``limit`` are
skipped (resumable; ``--force`` reruns). The task is the spec file and objective: a family
may have several (tic-tac-toe: Pmax[F RobotWin] and Pmin[F HumanWin]; deadlock: Rmin and
Pmax). After a sweep, rows of the same instance and task from different engines are
compared (``engines_agree``; values within 1e-6, infinities equal).

Peers, used only when the user points the harness at an installation (never required,
never downloaded): ``--prism PATH`` runs PRISM-games on our exported explicit files
(``symsg export ... --format prism``: ``model.{tra,sta,lab,trew}`` imported with
``-importmodel model.all``, the query picked from ``model.props`` with ``-prop K``); the
peer's value goes next to ours and ``peer_mismatch`` flags a difference above 1e-6.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
if str(HERE) not in sys.path:      # generate.py and harness.py sit beside this script
    sys.path.insert(0, str(HERE))

import harness  # noqa: E402
from harness import CHILD_ENV, parse_size  # noqa: E402,F401  (parse_size: the CLI's sizes)

COLUMNS = ["family", "instance", "objects", "locations", "scenario", "task", "engine", "mode",
           "status", "value", "lower", "upper", "objective", "certified", "decided_by",
           "states", "choices", "transitions", "deadlocks", "product_states", "iterations",
           "time_total_s", "time_model_s", "time_synth_s",
           "time_parse_s", "time_ground_s", "time_build_s", "time_reach_s", "time_prob0_s",
           "time_prob1_s", "time_iterate_s", "time_strategy_s", "time_check_s",
           "peak_rss_mb", "wait4_rss_mb", "dd_nodes", "dd_peak_live_nodes", "order",
           "first_move", "engines_agree", "repeats", "error", "date", "load_avg",
           "peer", "peer_value", "peer_time_s", "peer_build_s", "peer_check_s", "peer_mismatch"]

#: phases that make up "model construction" (paper's wording) and "synthesis"
MODEL_PHASES = ("parse", "ground", "build", "reach")
SYNTH_PHASES = ("prob0", "prob1", "iterate", "strategy")

# The paper's pick-and-place sizes (Fig. 3 and Tables I/II): |O| = 3 over 5..13
# locations, |L| = 8 over 1..5 objects, and |O| = 5 over 4..9 locations (its Python
# generator ran out of memory at 5 x 10), both scenarios. --quick runs exactly these.
PAPER_SIZES = {
    "pickplace": ["3x5", "3x6", "3x7", "3x8", "3x9", "3x10", "3x11", "3x13",
                  "1x8", "2x8", "4x8", "5x8", "5x4", "5x5", "5x6", "5x7", "5x9"],
}
QUICK = {
    "pickplace": PAPER_SIZES["pickplace"],
    "pickplace-lost": ["2x5", "3x6", "3x7"],
    "deadlock": ["-"],
    "tictactoe": ["-"],
    "arch": ["-"],
}
FULL = {
    "pickplace": PAPER_SIZES["pickplace"] + ["3x16", "5x10", "5x12", "6x10", "8x12", "8x16",
                                             "10x14", "10x20"],
    "pickplace-lost": ["3x7", "3x9", "3x11", "4x8", "5x8", "5x9"],
    "deadlock": ["-"],
    "tictactoe": ["-"],
    "arch": ["-"],
}
FAMILIES = tuple(QUICK)

PRISM_PROPERTY_INDEX = {"pmax": 1, "pmin": 2, "rmin": 3, "rmax": 4}  # order of model.props


@dataclass(frozen=True)
class Task:
    """What to solve on an instance: a spec file and an objective."""

    name: str
    spec: str
    objective: str | None   # None: the CLI's default (the problem's metric, else pmax)


#: --tasks of the pick-and-place families: the paper's task, or one F goal per object
PICKPLACE_TASKS = {"paper": "spec.ltlf", "per-object": "spec-per-object.ltlf"}


def family_tasks(family: str, objective: str | None,
                 pickplace_tasks: tuple[str, ...] = ("paper",)) -> list[Task]:
    """The tasks of a family; ``objective`` (from --objective) replaces the defaults;
    ``pickplace_tasks`` names the pick-and-place tasks (:data:`PICKPLACE_TASKS`)."""
    if family == "tictactoe":
        tasks = [Task("robotwin-pmax", "spec.ltlf", "pmax"),
                 Task("humanwin-pmin", "spec-humanwin.ltlf", "pmin")]
        if objective:
            tasks = [Task(f"{t.name.split('-')[0]}-{objective}", t.spec, objective) for t in tasks]
        return tasks
    if family == "deadlock":
        objs = [objective] if objective else ["rmin", "pmax"]
        return [Task(o, "spec.ltlf", o) for o in objs]
    obj = objective or "pmax"
    if family.startswith("pickplace") and tuple(pickplace_tasks) != ("paper",):
        return [Task(obj if t == "paper" else f"{t}-{obj}", PICKPLACE_TASKS[t], obj)
                for t in pickplace_tasks]
    return [Task(obj, "spec.ltlf", obj)]


def instance_name(family: str, size: str, scenario: str, lost: float) -> str:
    if family == "pickplace":
        return f"pickplace-{scenario}-{size}"
    if family == "pickplace-lost":
        return f"pickplace-lost-{size}-p{lost:g}"
    return family


def instance_dir(cache: Path, family: str, size: str, scenario: str, lost: float) -> Path:
    """Generate the instance's files (always rewritten: cheap, and never stale)."""
    import generate  # benchmarks/generate.py

    out = cache / instance_name(family, size, scenario, lost)
    if family.startswith("pickplace"):
        n, l = (int(x) for x in size.lower().split("x"))
        files = generate.pickplace(n, l, "prob" if family == "pickplace-lost" else scenario,
                                   str(lost) if family == "pickplace-lost" else None)
    elif family == "deadlock":
        files = generate.deadlock()
    elif family == "arch":  # the shipped example (docs/semantics.md 5.4), copied
        src = HERE.parent / "examples" / "arch"
        files = {p.name: p.read_text(encoding="utf-8") for p in src.iterdir()
                 if p.suffix in (".pddl", ".ltlf")}
    else:
        files = generate.tictactoe()
    generate.write(files, out)
    return out


def solve_command(inst: Path, task: Task, engine: str, timeout: float, memory: int | None,
                  extra: list[str], strategy: Path | None = None) -> list[str]:
    spec = inst / task.spec
    cmd = [sys.executable, "-m", "symsg", "solve", str(inst / "problem.pddl")]
    if spec.is_file():
        cmd.append(str(spec))
    cmd += ["--engine", engine, "--json", "-q", "--timeout", str(timeout)]
    if memory:
        cmd += ["--max-memory", str(int(memory * 0.9))]
    if task.objective:
        cmd += ["--objective", task.objective]
    if strategy is not None:
        cmd += ["--strategy", str(strategy)]
    return cmd + extra


def parse_solve_output(proc: harness.Child) -> dict:
    """A result row from one ``symsg solve --json`` child run (see ``harness.run_child``)."""
    row: dict = {"time_total_s": round(proc.wall_s, 4),
                 "wait4_rss_mb": round(proc.maxrss_mb, 1)}
    code, out, err = proc.returncode, proc.stdout, proc.stderr
    if code == 0:
        data = harness.last_json(out)
        if data is None:
            row.update(status="bad-output", error=(out.strip() or err.strip())[-300:])
            return row
        row["status"] = "ok"
        for k in ("value", "lower", "upper", "objective", "certified", "decided_by", "states",
                  "choices", "transitions", "deadlocks", "product_states", "iterations",
                  "peak_rss_mb"):
            row[k] = data.get(k)
        times = data.get("time_s") or {}
        for phase, v in times.items():
            if f"time_{phase}_s" in COLUMNS and phase != "total":
                row[f"time_{phase}_s"] = v
        row["time_model_s"] = round(sum(times.get(p, 0.0) for p in MODEL_PHASES), 6)
        row["time_synth_s"] = round(sum(times.get(p, 0.0) for p in SYNTH_PHASES), 6)
        if data.get("dd_nodes") is not None:
            row["dd_nodes"] = json.dumps(data["dd_nodes"], sort_keys=True)
        manager = data.get("manager") or {}
        row["dd_peak_live_nodes"] = manager.get("peak_live_nodes")
        variables = data.get("variables")
        if isinstance(variables, dict):
            row["order"] = variables.get("order_name")
    elif code == 3 or code is None:
        row["status"] = "limit" if code == 3 else "timeout"
        m = re.search(r"(\{.*\"lower\".*\})", err)
        if m:
            try:
                part = json.loads(m.group(1))
                row["lower"], row["upper"] = part.get("lower"), part.get("upper")
                row["iterations"] = part.get("iterations")
            except ValueError:
                pass
        row["error"] = harness.last_line(err) or ("killed at the timeout" if code is None else "")
    else:
        row["status"] = f"error({code})"
        row["error"] = harness.last_line(err) or out.strip()[-300:]
    return row


def first_move(inst: Path, task: Task, strategy_file: Path) -> str | None:
    """The robot's action at the initial product state ``(s0, delta(q0, L(s0)))``, read from
    a strategy file of ``solve``."""
    import symsg

    spec = inst / task.spec
    problem = symsg.load(inst / "problem.pddl", spec if spec.is_file() else None)
    game = problem.build("explicit").ir
    initial = game.describe_state(game.initial)
    q0 = game.automaton.step(game.automaton.initial, game.initial)  # the product's initial q
    data = json.loads(strategy_file.read_text())
    moves = sorted({e["action"] for e in data["entries"]
                    if e["state"] == initial and int(e["q"]) == q0})
    return " | ".join(moves) if moves else None


# ---------------------------------------------------------------- peers

def parse_prism_output(text: str) -> dict:
    """Value and times from PRISM(-games)' log: ``Result: ...``, ``Time for ...: X seconds.``

    PRISM prints the checked property's value at the initial state as
    ``Result: 0.99 (exact floating point)`` or ``Result: Infinity``, and the phases as
    ``Time for model construction: 1.23 seconds.`` / ``Time for model checking: ...``.
    """
    out: dict = {"peer_value": None}
    m = re.search(r"^Result:\s*([-+]?(?:[0-9.]+(?:[eE][-+]?[0-9]+)?|Infinity|NaN))", text, re.M)
    if m:
        tok = m.group(1)
        out["peer_value"] = math.inf if tok == "Infinity" else float(tok)
    for key, phase in (("peer_build_s", "model construction"), ("peer_check_s", "model checking")):
        m = re.search(rf"Time for {phase}:\s*([0-9.eE+-]+)\s*seconds", text)
        if m:
            out[key] = float(m.group(1))
    if out["peer_value"] is None:
        m = re.search(r"^Error:\s*(.*)$", text, re.M)
        if m:
            out["error"] = "peer: " + m.group(1)[:200]
    return out


def run_prism(prism: str, inst: Path, task: Task, objective: str, timeout: float,
              prism_args: list[str]) -> dict:
    """PRISM-games on our exported explicit files (optional peer)."""
    out = inst / "prism"
    spec = inst / task.spec
    cmd = [sys.executable, "-m", "symsg", "export", str(inst / "problem.pddl")]
    if spec.is_file():
        cmd.append(str(spec))
    subprocess.run(cmd + ["--format", "prism", "--out", str(out), "-q"], check=True,
                   timeout=timeout, capture_output=True, env=CHILD_ENV)
    args = [prism, "-importmodel", str(out / "model.all"), str(out / "model.props"),
            "-prop", str(PRISM_PROPERTY_INDEX[objective])] + prism_args
    proc = harness.run_child(args, timeout)
    row = {"peer": "prism-games", "peer_time_s": round(proc.wall_s, 3)}
    row.update(parse_prism_output(proc.stdout + "\n" + proc.stderr))
    return row


def mismatch(a, b, tol: float = 1e-6) -> bool | None:
    try:
        x, y = float(a), float(b)
    except (TypeError, ValueError):
        return None
    if math.isinf(x) or math.isinf(y):
        return x != y
    return abs(x - y) > tol


# ---------------------------------------------------------------- results files

def load_rows(path: Path) -> list[dict]:
    return harness.read_csv(path)


def write_rows(results: Path, stem: str, rows: list[dict]) -> tuple[Path, Path]:
    return (harness.write_csv(results / f"{stem}.csv", COLUMNS, rows),
            harness.write_json(results / f"{stem}.json", [{k: r.get(k) for k in COLUMNS}
                                                          for r in rows]))


def row_key(r: dict) -> tuple:
    return (r.get("instance"), r.get("task"), r.get("engine"), r.get("mode"))


def overlap(a: dict, b: dict, slack: float = 1e-9) -> bool:
    """Whether two rows' [lower, upper] intervals meet (floating-point slack allowed)."""
    try:
        return float(a["lower"]) <= float(b["upper"]) + slack and \
            float(b["lower"]) <= float(a["upper"]) + slack
    except (TypeError, ValueError, KeyError):
        return False


def mark_agreement(rows: list[dict]) -> None:
    """Set ``engines_agree`` on ok rows of one instance, task and mode across engines:
    values within 1e-6 (plain), or overlapping certified intervals (sound)."""
    groups: dict = {}
    for r in rows:
        if r.get("status") == "ok":
            groups.setdefault((r["instance"], r["task"], r["mode"]), []).append(r)
    for group in groups.values():
        engines = {r["engine"] for r in group}
        for r in group:
            if len(engines) < 2:
                r["engines_agree"] = ""
                continue
            if str(r.get("mode", "")).startswith("sound"):   # certified intervals must meet
                r["engines_agree"] = all(overlap(r, o) for o in group)
            else:
                r["engines_agree"] = not any(mismatch(r["value"], o["value"]) for o in group)


def median_row(runs: list[dict]) -> dict:
    return harness.median_row(runs, COLUMNS)


# ---------------------------------------------------------------- the sweep

def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("family", choices=FAMILIES)
    ap.add_argument("--quick", action="store_true",
                    help="the paper's sizes (pickplace), a few small ones otherwise")
    ap.add_argument("--sizes", help="comma-separated NxL list (pickplace families)")
    ap.add_argument("--scenarios", default="1to1,prob", help="pickplace: 1to1,prob")
    ap.add_argument("--lost", type=float, default=0.02, help="pickplace-lost: P (default 0.02)")
    ap.add_argument("--engines", default="symbolic,explicit")
    ap.add_argument("--tasks", default="paper",
                    help="pickplace families: paper (F goal), per-object (one F goal per "
                         "object, composed), or both comma-separated")
    ap.add_argument("--objective", choices=["pmax", "pmin", "rmin", "rmax"],
                    help="passed to symsg solve (default: the family's tasks)")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--sound", action="store_true",
                      help="certified bounds: symsg solve's default (kept for scripts)")
    mode.add_argument("--unsound", action="store_true",
                      help="symsg solve --unsound (plain value iteration, not certified)")
    ap.add_argument("--epsilon", type=float, help="symsg solve --epsilon")
    ap.add_argument("--timeout", type=float, default=600, help="seconds per run (default 600)")
    ap.add_argument("--memory", default="8G", help="address-space limit per run (default 8G)")
    ap.add_argument("--repeat", type=int, default=1, help="runs per instance (median kept)")
    ap.add_argument("--cache", default=str(Path(tempfile.gettempdir()) / "symsg-bench"),
                    help="where generated instances go")
    ap.add_argument("--results-dir", default=str(RESULTS), help="default benchmarks/results")
    ap.add_argument("--out", help="results file stem (default: the family name)")
    ap.add_argument("--force", action="store_true", help="rerun rows already in the results")
    ap.add_argument("--first-move", action="store_true",
                    help="record the robot's first move (default for tictactoe)")
    ap.add_argument("--prism", help="path to a PRISM-games 'prism' script (optional peer)")
    ap.add_argument("--prism-args", default="-ex",
                    help="extra PRISM flags (default '-ex': its explicit engine)")
    ap.add_argument("--extra", default="", help="extra flags for symsg solve")
    return ap


def main(argv=None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    family = args.family
    stem = args.out or family
    results = Path(args.results_dir)
    sizes = args.sizes.split(",") if args.sizes else (QUICK if args.quick else FULL)[family]
    if not family.startswith("pickplace"):
        sizes = ["-"]
    scenarios = args.scenarios.split(",") if family == "pickplace" else \
        (["prob"] if family == "pickplace-lost" else ["-"])
    engines = args.engines.split(",")
    memory = parse_size(args.memory) if args.memory else None
    unknown = set(args.tasks.split(",")) - set(PICKPLACE_TASKS)
    if unknown:
        parser.error(f"--tasks: unknown {', '.join(sorted(unknown))}; "
                 f"expected {', '.join(PICKPLACE_TASKS)}")
    tasks = family_tasks(family, args.objective, tuple(args.tasks.split(",")))
    extra = args.extra.split()
    if args.unsound:
        extra.append("--unsound")
    if args.epsilon is not None:
        extra += ["--epsilon", repr(args.epsilon)]
    mode = "plain" if args.unsound else "sound"
    if args.epsilon is not None:
        mode += f"-eps{args.epsilon:g}"
    want_first = args.first_move or family in ("tictactoe", "arch")
    cache = Path(args.cache)
    rows = load_rows(results / f"{stem}.csv")
    done = {row_key(r) for r in rows if r.get("status") in ("ok", "limit", "timeout")}
    for size in sizes:
        for scen in scenarios:
            inst = instance_dir(cache, family, size, scen, args.lost)
            for task in tasks:
                for eng in engines:
                    key = (inst.name, task.name, eng, mode)
                    if key in done and not args.force:
                        continue
                    runs = []
                    for i in range(max(1, args.repeat)):
                        strat = inst / f"strategy-{task.name}-{eng}.json" \
                            if want_first and i == 0 else None
                        cmd = solve_command(inst, task, eng, args.timeout, memory, extra, strat)
                        load = harness.load_average()
                        runs.append(parse_solve_output(
                            harness.run_child(cmd, args.timeout + 30, memory)))
                        runs[-1]["load_avg"] = load
                        if strat is not None and runs[-1].get("status") == "ok":
                            runs[-1]["first_move"] = first_move(inst, task, strat)
                    row = median_row(runs)
                    n, l = size.lower().split("x") if "x" in size else ("", "")
                    row.update({"family": family, "instance": inst.name, "objects": n,
                                "locations": l, "scenario": scen, "task": task.name,
                                "engine": eng, "mode": mode,
                                "date": time.strftime("%Y-%m-%d %H:%M")})
                    if args.prism and row.get("status") == "ok":
                        row.update(run_prism(args.prism, inst, task, row["objective"],
                                             args.timeout, args.prism_args.split()))
                        row["peer_mismatch"] = mismatch(row.get("peer_value"), row.get("value"))
                    rows = [r for r in rows if row_key(r) != key] + [row]
                    mark_agreement(rows)
                    write_rows(results, stem, rows)
                    print(f"{inst.name:<28} {task.name:<14} {eng:<9} {row.get('status'):<8} "
                          f"value={row.get('value')} states={row.get('states')} "
                          f"t={row.get('time_total_s')}s rss={row.get('peak_rss_mb')}MB"
                          + (f" first={row['first_move']}" if row.get("first_move") else ""),
                          flush=True)
    mark_agreement(rows)
    csv_path, _ = write_rows(results, stem, rows)
    bad = [r for r in rows if r.get("engines_agree") in (False, "False")]
    print(f"results: {csv_path}" + (f" ({len(bad)} rows where the engines disagree)" if bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
