"""Regenerate the tables of the reproduction report from benchmarks/results/.

Usage: ``python papers/icra2024-stochastic-games/make_report.py [--check]``

The report (README.md next to this script) holds marked sections::

    <!-- table:NAME -->
    ...generated text...
    <!-- /table:NAME -->

and this script rewrites the text between each pair from the CSV files that
``benchmarks/run.py`` (and the other benchmark scripts) wrote, so no figure in a
table is typed by hand. Figures from elsewhere come from
``benchmarks/reference/``: the paper's Tables I and II (``paper-tables.csv``) and
PRISM-games 3.2.4's measurements (``prism-games-3.2.4.csv``), each file saying in
its header where its figures come from. ``--check`` exits 1 if the README is not
up to date. A missing results file leaves a note with the command that makes it.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
BENCHMARKS = ROOT / "benchmarks"
RESULTS = BENCHMARKS / "results"
REFERENCE = BENCHMARKS / "reference"
README = HERE / "README.md"
if str(BENCHMARKS) not in sys.path:
    sys.path.insert(0, str(BENCHMARKS))

import harness  # noqa: E402  (benchmarks/harness.py: the results files' reader)
import run  # noqa: E402  (benchmarks/run.py: the paper's sizes)

PAPER_SIZES = run.PAPER_SIZES["pickplace"]


def read(stem: str) -> list[dict] | None:
    """The rows of ``benchmarks/results/<stem>.csv`` (None if the file is not there)."""
    path = RESULTS / f"{stem}.csv"
    return harness.read_csv(path) if path.is_file() else None


def reference(stem: str) -> list[dict]:
    """The rows of ``benchmarks/reference/<stem>.csv``: figures from the paper or a peer."""
    return harness.read_csv(REFERENCE / f"{stem}.csv")


def num(x, digits: int = 3) -> str:
    """Compact numbers: integers with thousands separators, floats to ``digits`` places."""
    if x in (None, ""):
        return "–"
    if isinstance(x, int) or (isinstance(x, str) and x.isdigit()):
        return f"{int(x):,}" if int(x) >= 1000 else str(int(x))   # exact above 2**53
    try:
        f = float(x)
    except ValueError:
        return str(x)
    if math.isinf(f):
        return "+inf" if f > 0 else "-inf"
    if f == int(f) and abs(f) >= 1000:
        return f"{int(f):,}"
    if f == int(f) and "." not in str(x):
        return str(int(f))
    return f"{f:.{digits}f}"


def value(x) -> str:
    if x in (None, ""):
        return "–"
    f = float(x)
    if math.isinf(f):
        return "+inf"
    return f"{f:.10g}"


def secs(x) -> str:
    if x in (None, ""):
        return "–"
    f = float(x)
    return f"{f:.2f}" if f >= 0.01 else f"{f:.3f}"


def table(header: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def missing(cmd: str) -> str:
    return f"(no results yet: run `{cmd}`)"


def by(rows: list[dict], *keys: str) -> dict:
    out = {}
    for r in rows:
        out[tuple(r.get(k, "") for k in keys)] = r
    return out


def status_cell(r: dict | None, text: str) -> str:
    if r is None:
        return "not run"
    if r.get("status") != "ok":
        return r.get("status", "?")
    return text


# ---------------------------------------------------------------- the tables

def pickplace_table(sizes: list[str]) -> str:
    rows = read("pickplace")
    if rows is None:
        return missing("python benchmarks/run.py pickplace --quick")
    idx = by([r for r in rows if r.get("mode", "plain") == "plain"], "instance", "engine")
    out = []
    ordered = sorted(sizes, key=lambda z: tuple(int(x) for x in z.split("x")))
    for scen in ("1to1", "prob"):
        for size in ordered:
            name = f"pickplace-{scen}-{size}"
            s, e = idx.get((name, "symbolic")), idx.get((name, "explicit"))
            ref = s if s and s.get("status") == "ok" else e
            if ref is None:
                continue
            n, l = size.split("x")
            agree = {"True": "yes", "False": "**NO**"}.get((ref or {}).get("engines_agree"), "–")
            cells = [scen, n, l, num(ref.get("states")), num(ref.get("choices")),
                     num(ref.get("transitions")), value(ref.get("value")), agree]
            for r in (s, e):
                cells.append(status_cell(r, secs((r or {}).get("time_model_s"))))
                cells.append(status_cell(r, secs((r or {}).get("time_synth_s"))))
            cells += [status_cell(s, num((s or {}).get("peak_rss_mb"), 0)),
                      status_cell(e, num((e or {}).get("peak_rss_mb"), 0))]
            out.append(cells)
    header = ["scenario", "\\|O\\|", "\\|L\\|", "states", "choices", "transitions", "Pmax",
              "engines agree", "sym. model (s)", "sym. synthesis (s)", "expl. model (s)",
              "expl. synthesis (s)", "sym. RSS (MB)", "expl. RSS (MB)"]
    if not out:
        return missing("python benchmarks/run.py pickplace --quick")
    return table(header, out)


def _pickplace_rows() -> dict:
    """symsg's pick-and-place rows by (instance, engine); plain mode, as the paper ran."""
    return by([r for r in read("pickplace") or [] if r.get("mode", "plain") == "plain"],
              "instance", "engine")


def _same(paper: str, ours) -> str:
    if ours in (None, ""):
        return "–"
    return "=" if int(paper) == int(ours) else f"**{num(ours)}**"


def _ratio(a: float, b: float) -> str:
    """``a / b`` as a factor: one decimal below 10, whole numbers above."""
    r = a / b
    return f"{r:.1f}x" if r < 10 else f"{r:.0f}x"


def paper_tables_table() -> str:
    """The paper's Tables I and II row by row, next to symsg's counts and times."""
    idx = _pickplace_rows()
    out = []
    for p in reference("paper-tables"):
        name = f"pickplace-{p['scenario']}-{p['objects']}x{p['locations']}"
        s, e = idx.get((name, "symbolic")), idx.get((name, "explicit"))
        ref = s if s and s.get("status") == "ok" else e
        if ref is None:
            out.append([p["table"], p["scenario"], p["objects"], p["locations"],
                        num(p["states"]), "not run"] + ["–"] * 9)
            continue
        paper_total = float(p["model_construction_s"]) + float(p["synthesis_s"])
        ours = [float(r["time_model_s"]) + float(r["time_synth_s"]) for r in (s, e)
                if r and r.get("status") == "ok"]
        out.append([p["table"], p["scenario"], p["objects"], p["locations"],
                    num(p["states"]), _same(p["states"], ref.get("states")),
                    num(p["transitions"]), _same(p["transitions"], ref.get("transitions")),
                    secs(p["model_construction_s"]),
                    *[status_cell(r, secs((r or {}).get("time_model_s"))) for r in (s, e)],
                    secs(p["synthesis_s"]),
                    *[status_cell(r, secs((r or {}).get("time_synth_s"))) for r in (s, e)],
                    _ratio(paper_total, min(ours)) if ours and min(ours) > 0 else "–"])
    if not out:
        return missing("the paper's tables: benchmarks/reference/paper-tables.csv")
    return table(["table", "scenario", "\\|O\\|", "\\|L\\|", "paper states", "symsg",
                  "paper transitions", "symsg", "paper model (s)", "sym. model (s)",
                  "expl. model (s)", "paper synthesis (s)", "sym. synthesis (s)",
                  "expl. synthesis (s)", "paper / symsg (model + synthesis)"], out)


def pickplace_beyond_table() -> str:
    rows = read("pickplace")
    if rows is None:
        return missing("python benchmarks/run.py pickplace")
    extra = sorted({r["instance"].rsplit("-", 1)[1] for r in rows
                    if r["instance"].rsplit("-", 1)[1] not in PAPER_SIZES},
                   key=lambda s: tuple(int(x) for x in s.split("x")))
    if not extra:
        return missing("python benchmarks/run.py pickplace --sizes 3x13,5x10,5x12,8x12 --timeout 600")
    idx = by(rows, "instance", "engine")
    out = []
    for scen in ("1to1", "prob"):
        for size in extra:
            name = f"pickplace-{scen}-{size}"
            s, e = idx.get((name, "symbolic")), idx.get((name, "explicit"))
            ref = s if s and s.get("status") == "ok" else e
            if ref is None:
                continue
            n, l = size.split("x")
            cells = [scen, n, l, num(ref.get("states")), num(ref.get("transitions")),
                     value(ref.get("value")) if ref.get("status") == "ok" else "–"]
            for r in (s, e):
                cells.append(status_cell(r, secs((r or {}).get("time_total_s"))))
                cells.append(status_cell(r, num((r or {}).get("peak_rss_mb"), 0)))
            out.append(cells)
    return table(["scenario", "\\|O\\|", "\\|L\\|", "states", "transitions", "Pmax",
                  "symbolic wall (s)", "symbolic RSS (MB)", "explicit wall (s)",
                  "explicit RSS (MB)"], out)


def lost_table() -> str:
    rows = read("pickplace-lost")
    if rows is None:
        return missing("python benchmarks/run.py pickplace-lost --quick --sound")
    out = []
    for r in sorted(rows, key=lambda r: (int(r["objects"]), int(r["locations"]), r["mode"],
                                         r["engine"])):
        ok = r.get("status") == "ok"
        out.append([r["objects"], r["locations"], r["mode"], r["engine"], r["status"],
                    num(r.get("states")), num(r.get("transitions")),
                    value(r.get("lower")), value(r.get("upper")),
                    r.get("certified", "–") if ok else "–", num(r.get("iterations")),
                    secs(r.get("time_total_s")), num(r.get("peak_rss_mb"), 0)])
    return table(["\\|O\\|", "\\|L\\|", "mode", "engine", "status", "states", "transitions",
                  "lower", "upper", "certified", "iterations", "wall (s)", "RSS (MB)"], out)


def sound_gap_table() -> str:
    """Plain iteration's value against the certified interval of sound iteration."""
    rows = read("pickplace-lost")
    if rows is None:
        return missing("python benchmarks/run.py pickplace-lost --quick --sound")
    idx = by(rows, "instance", "engine", "mode")
    out = []
    for (inst, eng, mode), r in sorted(idx.items()):
        snd = idx.get((inst, eng, "sound"))
        if mode != "plain" or r.get("status") != "ok" or not snd or snd.get("status") != "ok":
            continue
        v, lo, hi = float(r["value"]), float(snd["lower"]), float(snd["upper"])
        inside = lo <= v <= hi
        gap = 0.0 if inside else (lo - v if v < lo else v - hi)
        out.append([inst, eng, value(v), f"[{value(lo)}, {value(hi)}]", f"{hi - lo:.1e}",
                    "yes" if inside else f"no, off by {gap:.1e}",
                    f"{num(r.get('iterations'))} / {num(snd.get('iterations'))}"])
    if not out:
        return missing("python benchmarks/run.py pickplace-lost --quick --sound")
    return table(["instance", "engine", "plain value", "sound [lower, upper]", "width",
                  "plain value inside?", "iterations plain / sound"], out)


def prism_best(family: str, size: str, epsilon: str = "1e-10") -> tuple[str, float | None]:
    """PRISM-games 3.2.4's fastest finished engine on an instance at ``epsilon`` (from
    benchmarks/reference/), as (engine, wall seconds); (engine, None) if none finished."""
    n, l = size.split("x")
    runs = [r for r in reference("prism-games-3.2.4") if r["family"] == family
            and r["objects"] == n and r["locations"] == l and r["epsilon"] == epsilon]
    done = [r for r in runs if r["status"] == "ok"]
    if done:
        best = min(done, key=lambda r: float(r["wall_s"]))
        return best["engine"].upper(), float(best["wall_s"])
    return ("/".join(sorted({r["engine"].upper() for r in runs})) or "–"), None


def certified_table() -> str:
    """The default (certified) solve per engine, the plain solve, and PRISM-games."""
    rows = read("certified")
    cmd = "python benchmarks/run.py pickplace-lost --sizes 3x7,4x7,3x11,5x8 --engines ..."
    if rows is None:
        return missing(cmd)
    idx = by(rows, "instance", "engine", "mode")
    out = []
    for (inst, eng, mode), r in sorted(idx.items(), key=lambda kv: (
            int(kv[1]["objects"]), int(kv[1]["locations"]), kv[0][2] != "sound", kv[0][1])):
        size = f"{r['objects']}x{r['locations']}"
        peer, peer_s = prism_best("pickplace-lost-0.02", size)
        ok = r.get("status") == "ok"
        wall = float(r["time_total_s"]) if ok and r.get("time_total_s") else None
        ratio = f"{peer_s / wall:.1f}x" if peer_s and wall else "–"
        cert = r.get("certified") in ("True", True)
        out.append([size, num(r.get("states")), eng, mode, r["status"],
                    value(r.get("lower")) if cert else "–",
                    value(r.get("upper")) if cert else "–",
                    value(r.get("value")) if ok else "–", "yes" if cert else "no",
                    num(r.get("iterations")), secs(r.get("time_total_s")),
                    num(r.get("peak_rss_mb"), 0),
                    f"{peer} {peer_s:g} s" if peer_s
                    else f"{peer} timeout" if peer != "–" else "not run", ratio])
    return table(["size", "states", "engine", "mode", "status", "lower", "upper", "value",
                  "certified", "iterations", "wall (s)", "RSS (MB)",
                  "PRISM-games best (not certified)", "PRISM / symsg"], out)


def scaling_sound_table() -> str:
    """Symbolic certified (interval iteration) against plain iteration, engine only."""
    small, large = read("scaling-sound"), read("scaling-sound-large")
    cmd = ("python benchmarks/scaling.py --sizes 3x7,3x9,3x11,3x13,4x8,4x10,4x11 --scenarios "
           "lost --engines symbolic,symbolic-sound --repeat 3 --out scaling-sound; the same "
           "with --sizes 3x25,5x9 --out scaling-sound-large, and 5x8,3x30 with one run each")
    if small is None and large is None:
        return missing(cmd)
    rows = (small or []) + (large or [])
    idx = by(rows, "instance", "engine")
    out = []
    for (inst, eng), r in sorted(idx.items(), key=lambda kv: (
            int(kv[1]["objects"]), int(kv[1]["locations"]))):
        snd = idx.get((inst, "symbolic-sound"))
        if eng != "symbolic" or not snd or "ok" not in (r.get("status"), snd.get("status")):
            continue
        plain_s, sound_s = float(r["time_total_s"]), float(snd["time_total_s"])
        plain_c, sound_c = float(r["cpu_s"]), float(snd["cpu_s"])
        out.append([inst, num(r.get("states")), value(r.get("value")),
                    f"[{value(snd.get('lower'))}, {value(snd.get('upper'))}]",
                    f"{num(r.get('iterations'))} / {num(snd.get('iterations'))}",
                    secs(plain_s), secs(sound_s), f"{sound_s / plain_s:.2f}",
                    f"{sound_c / plain_c:.2f}"])
    return table(["instance", "states", "plain value", "certified [lower, upper]",
                  "sweeps plain / sound", "plain (s)", "certified (s)", "ratio",
                  "CPU-time ratio"], out)


def auto_choice_table() -> str:
    """auto against every engine: its wall time over the fastest engine's."""
    rows = (read("auto-choice") or []) + [r for r in (read("certified") or [])
                                          if r.get("mode") == "sound"]
    if not rows:
        return missing("python benchmarks/run.py tictactoe --engines "
                       "auto,explicit,symbolic,hybrid --out auto-choice")
    idx: dict = {}
    for r in rows:
        if r.get("status") == "ok":
            idx.setdefault((r["instance"], r["task"]), {})[r["engine"]] = r
    out = []
    for (inst, task), per in idx.items():
        if "auto" not in per or len(per) < 2:
            continue
        times = {e: float(r["time_total_s"]) for e, r in per.items()}
        best = min((t, e) for e, t in times.items() if e != "auto")
        out.append([inst, task, num(per["auto"].get("states")), secs(times["auto"]),
                    f"{best[1]} {secs(best[0])}", f"{times['auto'] / best[0]:.2f}"])
    return table(["instance", "task", "states", "auto (s)", "fastest other engine (s)",
                  "auto / fastest"], out)


def tictactoe_table() -> str:
    rows = read("tictactoe")
    if rows is None:
        return missing("python benchmarks/run.py tictactoe")
    out = []
    for r in sorted(rows, key=lambda r: (r["task"], r["engine"])):
        out.append([r["task"], r["engine"], r["status"], value(r.get("value")),
                    f"`{r['first_move']}`" if r.get("first_move") else "–",
                    num(r.get("states")), num(r.get("choices")), num(r.get("transitions")),
                    num(r.get("deadlocks")), num(r.get("iterations")), secs(r.get("time_total_s"))])
    return table(["task", "engine", "status", "value", "robot's first move", "states",
                  "choices", "transitions", "deadlocks", "iterations", "wall (s)"], out)


def simple_table(stem: str, cmd: str) -> str:
    rows = read(stem)
    if rows is None:
        return missing(cmd)
    moves = any(r.get("first_move") for r in rows)
    out = []
    for r in sorted(rows, key=lambda r: (r["task"], r["engine"], r["mode"])):
        cells = [r["task"], r["engine"], r["mode"], r["status"], value(r.get("value")),
                 value(r.get("lower")), value(r.get("upper")), num(r.get("states")),
                 num(r.get("choices")), num(r.get("transitions")), num(r.get("iterations")),
                 secs(r.get("time_total_s"))]
        if moves:
            cells.append(f"`{r['first_move']}`" if r.get("first_move") else "–")
        out.append(cells)
    return table(["task", "engine", "mode", "status", "value", "lower", "upper", "states",
                  "choices", "transitions", "iterations", "wall (s)"]
                 + (["robot's first move"] if moves else []), out)


def _symsg_for(peer: dict) -> dict | None:
    """symsg's row for the instance of a PRISM-games measurement: pick-and-place end to end
    from PDDL (symbolic engine), pickplace-lost by the default (auto, certified)."""
    size = f"{peer['objects']}x{peer['locations']}"
    if peer["family"] == "pickplace":
        return _pickplace_rows().get((f"pickplace-{peer['scenario']}-{size}", "symbolic"))
    lost = peer["family"].rsplit("-", 1)[1]
    rows = by(read("certified") or [], "instance", "engine", "mode")
    return rows.get((f"pickplace-lost-{size}-p{lost}", "auto", "sound"))


def _interval(r: dict) -> str:
    if r.get("certified") in ("True", True) and r.get("lower") not in (None, "") and \
            r.get("lower") != r.get("upper"):
        return f"[{value(r['lower'])}, {value(r['upper'])}]"
    return value(r.get("value"))


def anchors_table() -> str:
    """Every PRISM-games 3.2.4 measurement of benchmarks/reference/ next to symsg's run of
    the same instance."""
    out = []
    for peer in sorted(reference("prism-games-3.2.4"), key=lambda r: (
            r["family"], r["scenario"], int(r["states"]), r["engine"], -float(r["epsilon"]))):
        mine = _symsg_for(peer)
        ok = mine is not None and mine.get("status") == "ok"
        prism_s, ours_s = float(peer["wall_s"]), float(mine["time_total_s"]) if ok else None
        ratio = "–"
        if ours_s:
            ratio = f"{prism_s / ours_s:.1f}x" if peer["status"] == "ok" else \
                f"> {prism_s / ours_s:.0f}x"
        scen = "lost" if peer["family"].startswith("pickplace-lost") else peer["scenario"]
        out.append([f"{scen} {peer['objects']}x{peer['locations']}", num(peer["states"]),
                    _same(peer["states"], mine.get("states")) if ok else "–",
                    peer["engine"], peer["epsilon"],
                    f"{peer['status']}, {secs(peer['wall_s'])} s, {num(peer['max_rss_mb'])} MB",
                    value(peer["value"]) if peer["value"] else "–",
                    f"{mine['engine']}, {mine['mode']}" if mine else "not run",
                    f"{secs(mine['time_total_s'])} s, {num(mine.get('peak_rss_mb'), 0)} MB"
                    if ok else status_cell(mine, ""),
                    _interval(mine) if ok else "–", ratio])
    if not out:
        return missing("the PRISM-games figures: benchmarks/reference/prism-games-3.2.4.csv")
    return table(["instance", "states (PRISM)", "symsg", "PRISM engine", "epsilon",
                  "PRISM-games (status, wall, RSS)", "PRISM value (not certified)",
                  "symsg engine, mode", "symsg (wall, RSS)", "symsg value or certified interval",
                  "PRISM / symsg wall"], out)


def scaling_table() -> str:
    rows = read("scaling")
    if rows is None:
        return missing("python benchmarks/scaling.py")
    ours = {}
    for r in read("pickplace") or []:   # the PDDL pipeline's value for the same instance
        if r.get("status") == "ok":
            ours.setdefault(r["instance"].replace("pickplace-", ""), r)
    out = []
    for r in rows:
        mine = ours.get(r.get("instance", ""))
        check = "–"
        if mine is not None and r.get("status") == "ok":
            same = abs(float(mine["value"]) - float(r["value"])) <= 1e-6 and \
                mine["states"] == r.get("states")
            check = f"{value(mine['value'])} ({'same' if same else '**DIFFERENT**'})"
        out.append([r.get("instance", ""), r.get("order", ""), r.get("engine", ""),
                    r.get("status", ""), num(r.get("states")), value(r.get("value")), check,
                    num(r.get("iterations")), secs(r.get("time_total_s")),
                    *[secs(r.get(f"time_{ph}_s")) for ph in SCALING_PHASES],
                    _nodes(r), num(r.get("peak_rss_mb"), 0)])
    return table(["instance", "order", "engine", "status", "states", "value",
                  "value via PDDL (run.py)", "iterations", "time (s)",
                  *[f"{ph} (s)" for ph in SCALING_PHASES], "DD nodes reach / prob0 / prob1",
                  "RSS (MB)"], out)


SCALING_PHASES = ("reach", "prob0", "prob1", "iterate", "strategy")


def _dd(r: dict) -> dict | None:
    """The row's DD node counts per stage ({} when absent, None when unreadable)."""
    try:
        return json.loads(r.get("dd_nodes") or "{}")
    except ValueError:
        return None


def _nodes(r: dict) -> str:
    d = _dd(r)
    return "–" if d is None else " / ".join(num(d.get(k)) for k in ("reach", "prob0", "prob1"))


def scaling_lost_table() -> str:
    """The quantitative family, symbolic against explicit, one row per instance."""
    rows = read("scaling-lost")
    if rows is None:
        return missing("python benchmarks/scaling.py --scenarios lost --engines explicit,symbolic "
                       "--out scaling-lost")
    rows = rows + (read("scaling-lost-large") or [])
    per: dict = {}
    for r in rows:
        per.setdefault(r["instance"], {})[r["engine"]] = r
    out = []
    for inst, d in per.items():
        e, s = d.get("explicit"), d.get("symbolic")
        ok = [x for x in (e, s) if x and x.get("status") == "ok"]
        agree = "–"
        if len(ok) == 2:
            # plain iteration stops at a point that depends on the scheme (Jacobi for the
            # explicit engine, chained sweeps for the symbolic one): report the gap
            agree = f"{abs(float(e['value']) - float(s['value'])):.1e}"
        ratio = "–"
        if len(ok) == 2 and float(s["time_total_s"]) > 0:
            ratio = f"{float(e['time_total_s']) / float(s['time_total_s']):.2f}"
        base = ok[0] if ok else (e or s)
        out.append([inst, num(base.get("states")), value(base.get("value")), agree,
                    *[f"{x.get('status')}, {secs(x.get('time_total_s'))} s, "
                      f"{num(x.get('peak_rss_mb'), 0)} MB" if x else "not run" for x in (e, s)],
                    secs(s.get("time_iterate_s")) if s else "–",
                    num((_dd(s) or {}).get("value")) if s else "–",
                    ratio])
    return table(["instance", "states", "Pmax", "plain values differ by", "explicit",
                  "symbolic", "symbolic iterate (s)", "value ADD nodes",
                  "explicit / symbolic time"], out)


def _explicit_bytes_per_transition(rows: list[dict]) -> float:
    """Least-squares slope of the explicit engine's peak RSS against transitions."""
    pts = [(float(r["transitions"]), float(r["peak_rss_mb"]) * 2**20) for r in rows
           if r.get("engine") == "explicit" and r.get("status") == "ok"]
    n = len(pts)
    mx, my = sum(x for x, _ in pts) / n, sum(y for _, y in pts) / n
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)


def _times(r: float) -> str:
    return f"{r:,.0f}x" if r >= 10 else f"{r:.2g}x"


def memory_table() -> str:
    """What explicit arrays would need against the symbolic engine's peak RSS, 5+ objects."""
    lost = (read("scaling-lost") or []) + (read("scaling-lost-large") or [])
    plain = read("scaling") or []
    if not lost:
        return missing("python benchmarks/scaling.py --scenarios lost --engines explicit,symbolic "
                       "--out scaling-lost")
    per_t = _explicit_bytes_per_transition(lost)
    measured = {r["instance"]: r for r in lost if r["engine"] == "explicit" and r["status"] == "ok"}
    frontier = read("frontier") or []       # certified, beyond five objects
    out = []
    for r in plain + lost + frontier:
        if r.get("engine") not in ("symbolic", "symbolic-sound") or r.get("status") != "ok" \
                or int(r["objects"]) < 5:
            continue
        ex = measured.get(r["instance"])
        need = float(ex["peak_rss_mb"]) * 2**20 if ex else per_t * float(r["transitions"])
        have = float(r["peak_rss_mb"]) * 2**20
        out.append([r["instance"], num(r["states"]), num(r["transitions"]),
                    f"{need / 2**20:,.0f} MB" + (" (measured)" if ex else ""),
                    f"{have / 2**20:,.0f} MB", _times(need / have)])
    return (f"Explicit arrays: {per_t:.0f} bytes per transition (the explicit engine's peak "
            f"RSS against transitions, least squares over its {len(measured)} runs).\n\n"
            + table(["instance", "states", "transitions", "explicit arrays would need",
                     "symbolic peak RSS", "ratio"], out))


def frontier_table() -> str:
    """pickplace-lost beyond 5 objects, certified: status, interval, time and memory."""
    rows = read("frontier")
    if rows is None:
        return missing("python benchmarks/scaling.py --sizes 6x10,8x12 --scenarios lost "
                       "--engines symbolic-sound --timeout 1200 --out frontier")
    out = []
    for r in rows:
        ok = r.get("status") == "ok"
        out.append([r["instance"], num(r.get("states")), r.get("status"),
                    f"[{value(r.get('lower'))}, {value(r.get('upper'))}]" if ok else "–",
                    num(r.get("iterations")) if ok else "–", secs(r.get("wall_s")),
                    f"{num(r.get('peak_rss_mb'), 0)} MB" if ok else "–",
                    num((_dd(r) or {}).get("value")) if ok else "–"])
    return table(["instance", "states", "status", "certified [lower, upper]", "sweeps",
                  "wall (s)", "peak RSS", "value ADD nodes"], out)


def hybrid_table() -> str:
    rows = read("hybrid")
    if rows is None:
        return missing("python benchmarks/hybrid.py")
    out = []
    for r in rows:
        out.append([r.get("family", ""), r.get("instance", ""), r.get("engine", ""),
                    r.get("status", ""), r.get("engine_used", "") or "–", num(r.get("states")),
                    num(r.get("maybe_states")), value(r.get("value")),
                    secs(r.get("solve_s")), num(r.get("peak_rss_mb"), 0)])
    return table(["family", "instance", "engine", "status", "ran", "states", "maybe states",
                  "value", "solve (s)", "RSS (MB)"], out)


TABLES = {
    "certified": certified_table,
    "auto-choice": auto_choice_table,
    "scaling-sound": scaling_sound_table,
    "paper-tables": paper_tables_table,
    "pickplace-paper": lambda: pickplace_table(PAPER_SIZES),
    "pickplace-beyond": pickplace_beyond_table,
    "pickplace-lost": lost_table,
    "sound-gap": sound_gap_table,
    "tictactoe": tictactoe_table,
    "deadlock": lambda: simple_table("deadlock", "python benchmarks/run.py deadlock"),
    "arch": lambda: simple_table("arch", "python benchmarks/run.py arch"),
    "anchors": anchors_table,
    "scaling": scaling_table,
    "scaling-lost": scaling_lost_table,
    "hybrid": hybrid_table,
    "memory": memory_table,
    "frontier": frontier_table,
}

MARK = re.compile(r"(<!-- table:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /table:(?P=name) -->)",
                  re.S)


def render(text: str) -> str:
    def repl(m: re.Match) -> str:
        make = TABLES.get(m.group("name"))
        if make is None:
            return m.group(0)
        return m.group(1) + make().rstrip("\n") + "\n" + m.group(4)
    return MARK.sub(repl, text)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if README.md is out of date")
    ap.add_argument("--readme", default=str(README))
    args = ap.parse_args(argv)
    path = Path(args.readme)
    old = path.read_text(encoding="utf-8")
    new = render(old)
    if args.check:
        return 0 if new == old else 1
    path.write_text(new, encoding="utf-8")
    names = [m.group("name") for m in MARK.finditer(new)]
    print(f"{path}: regenerated {len(names)} tables ({', '.join(names)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
