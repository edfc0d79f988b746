"""Plot the benchmarks: time and peak memory against states, log-log, one chart per family.

Usage: ``python benchmarks/plot.py [FAMILY ...] [--results-dir DIR] [--reference-dir DIR]``

Families (default: all of them): ``pickplace-1to1``, ``pickplace-prob`` (the paper's
pick-and-place, docs/semantics.md 5.1) and ``pickplace-lost`` (section 6). Each chart
shows, against the reachable states of the game:

- one curve per symsg engine, from the results files that run the family end to end
  from PDDL (``run.py``): on pick-and-place ``pickplace.csv`` (the committed rows are
  plain mode; Prob0 and Prob1 decide these games, so the values are exact) and ``auto-choice.csv`` for the
  engines that file adds, on pickplace-lost ``certified.csv`` (certified, the default);
  time is the wall time of the whole child process (interpreter start included),
  memory its peak RSS; the points of one object count are joined by a line;
- PRISM-games 3.2.4 from ``benchmarks/reference/prism-games-3.2.4.csv``, one curve per
  engine and epsilon, wall time and peak RSS of the whole process; a run stopped at its
  time limit is an open marker at the limit (the time it would need is larger);
- on pick-and-place, the paper's own figures (Tables I and II, model construction plus
  synthesis, on the authors' machine), time only.

The times of the peer and of the paper come from other runs (and the paper's from
another machine): the charts show slopes and orders of magnitude, the report's tables
the figures. Writes ``<family>-time.png`` and ``<family>-memory.png`` into the results
folder. Needs the ``benchmarks`` extra (matplotlib).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
REFERENCE = HERE / "reference"
if str(HERE) not in sys.path:      # harness.py sits beside this script
    sys.path.insert(0, str(HERE))

import harness  # noqa: E402


@dataclass(frozen=True)
class Family:
    """Where a chart's points come from."""

    title: str
    #: (results stem, instance-name prefix, engines to take from it (empty: every engine),
    #: the mode of the rows to take: ``plain``, ``sound`` or empty: any)
    sources: tuple[tuple[str, str, tuple[str, ...], str], ...]
    prism: tuple[str, str]          # (family, scenario) in the PRISM-games reference file
    paper: str | None = None        # scenario of the paper's tables, if it has this family


FAMILIES = {
    "pickplace-1to1": Family(
        "pick-and-place, 1:1 human",
        (("pickplace", "pickplace-1to1-", (), ""),
         ("auto-choice", "pickplace-1to1-", ("auto", "hybrid"), "sound")),
        ("pickplace", "1to1"), "1to1"),
    "pickplace-prob": Family(
        "pick-and-place, probabilistic human termination",
        (("pickplace", "pickplace-prob-", (), ""),
         ("auto-choice", "pickplace-prob-", ("auto", "hybrid"), "sound")),
        ("pickplace", "prob"), "prob"),
    "pickplace-lost": Family(
        "pickplace-lost (P = 0.02)",
        (("certified", "pickplace-lost-", (), "sound"),),
        ("pickplace-lost-0.02", "prob")),
}

#: the measured quantity per chart: (symsg column, PRISM-games column, axis label)
METRICS = {"time": ("time_total_s", "wall_s", "wall-clock time per run (s)"),
           "memory": ("peak_rss_mb", "max_rss_mb", "peak memory (MB)")}


@dataclass
class Curve:
    """One engine's points on a chart: ``points[objects][states]`` finished runs,
    ``stopped[states]`` runs cut at a limit. The points of one object count form one
    line (more locations, more states): sizes with other object counts lie elsewhere."""

    label: str
    points: dict[int, dict[float, float]]
    stopped: dict[float, float]
    peer: bool = False

    def lines(self) -> list[list[tuple[float, float]]]:
        return [sorted(pts.items()) for _, pts in sorted(self.points.items())]

    def size(self) -> int:
        return sum(len(pts) for pts in self.points.values())


def _number(x) -> float | None:
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def _symsg_label(r: dict) -> str:
    mode = r.get("mode") or "plain"
    return f"symsg {r['engine']}" + ("" if mode.startswith("sound") else f" ({mode})")


def curves(name: str, metric: str, results: Path = RESULTS,
           reference: Path = REFERENCE) -> list[Curve]:
    """The curves of one chart (``metric`` is ``time`` or ``memory``)."""
    fam = FAMILIES[name]
    ours_key, peer_key, _ = METRICS[metric]
    out: dict[str, Curve] = {}

    def add(label: str, objects, x, y, stopped: bool = False, peer: bool = False) -> None:
        x, y = _number(x), _number(y)
        if x is None or y is None:
            return
        c = out.setdefault(label, Curve(label, {}, {}, peer))
        y = max(y, 1e-3)                 # log axes need y > 0
        if stopped:
            c.stopped[x] = y
        else:
            c.points.setdefault(int(objects), {})[x] = y

    for stem, prefix, engines, mode in fam.sources:
        for r in harness.read_csv(results / f"{stem}.csv"):
            if r.get("status") == "ok" and r.get("instance", "").startswith(prefix) and \
                    (not engines or r.get("engine") in engines) and mode in ("", r.get("mode")):
                add(_symsg_label(r), r["objects"], r.get("states"), r.get(ours_key))
    family, scenario = fam.prism
    for r in harness.read_csv(reference / "prism-games-3.2.4.csv"):
        if r["family"] == family and r["scenario"] == scenario:
            add(f"PRISM-games {r['engine']}, eps {r['epsilon']}", r["objects"], r["states"],
                r[peer_key], stopped=r["status"] != "ok", peer=True)
    if fam.paper and metric == "time":
        for r in harness.read_csv(reference / "paper-tables.csv"):
            if r["scenario"] == fam.paper:
                add("paper (PRISM-games, authors' machine)", r["objects"], r["states"],
                    float(r["model_construction_s"]) + float(r["synthesis_s"]), peer=True)
    return [c for _, c in sorted(out.items())]


def plot_family(name: str, results: Path = RESULTS, reference: Path = REFERENCE) -> list[Path]:
    """Write ``<name>-time.png`` and ``<name>-memory.png``; charts without points are skipped."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    for metric, (_, _, ylabel) in METRICS.items():
        found = [c for c in curves(name, metric, results, reference) if c.size() or c.stopped]
        if not any(c.size() >= 2 for c in found if not c.peer):
            continue
        fig, ax = plt.subplots(figsize=(9.0, 4.8))
        cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for i, c in enumerate(found):
            style = {"linestyle": "--", "marker": "s"} if c.peer else {"marker": "o"}
            colour = cycle[i % len(cycle)]
            for j, pts in enumerate(c.lines()):
                ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour,
                        label=c.label if j == 0 else None, **style)
            if c.stopped:
                xs, ys = zip(*sorted(c.stopped.items()))
                ax.scatter(xs, ys, marker=style["marker"], facecolors="none", s=60,
                           edgecolors=colour, label=f"{c.label}: stopped at the limit")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("reachable states of the game")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{FAMILIES[name].title}: {ylabel.split(' (')[0]}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        out = results / f"{name}-{metric}.png"
        fig.tight_layout()
        fig.savefig(out, dpi=110)
        plt.close(fig)
        written.append(out)
    return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("families", nargs="*", metavar="FAMILY",
                    help=f"one of {', '.join(FAMILIES)} (default: all)")
    ap.add_argument("--results-dir", default=str(RESULTS))
    ap.add_argument("--reference-dir", default=str(REFERENCE))
    args = ap.parse_args(argv)
    unknown = [f for f in args.families if f not in FAMILIES]
    if unknown:
        ap.error(f"unknown family {unknown[0]!r}; expected one of {', '.join(FAMILIES)}")
    for name in args.families or FAMILIES:
        for out in plot_family(name, Path(args.results_dir), Path(args.reference_dir)):
            print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
