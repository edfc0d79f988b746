"""Benchmark: symsg's LTLf -> minimal DFA on the SYNTCOMP tlsf-fin formulas.

Give it the path of a tlsf-fin folder the user has on disk (SYNTCOMP/benchmarks'
``tlsf-fin``; it is not part of this repository). Each TLSF spec of the chosen groups is
expanded by ``benchmarks/tlsf.py`` into one LTLf formula (finite-trace semantics: TLSF's
``X[!]`` is the strong next, ``X`` the weak one), and then, each in a child process with
a timeout:

- symsg: parse, automaton (simplification, progression and minimisation, the product
  of the parts for a top-level conjunction) and guards, what ``symsg dfa`` does; with
  ``--task``, where that does not finish, the task construction of ``symsg info``
  (``task_automata``: one minimal DFA per top-level conjunct, composed in the game);
- LTLf2DFA + MONA, where both are installed (optional, never a dependency).

Where both finish, the two minimal DFAs are compared: their state counts, and their
verdicts on random traces (``--traces`` of them, lengths 1 to 8) followed through both
automata. Groups (``--groups``, default all of the first seven):

  gfand, uright       Patterns/GFand, Patterns/Uright                 (param: n)
  counter, counters   Two-player-Game/Single-Counter, Double-Counter  (param: bits)
  nim                 Two-player-Game/Nim                             (heaps_size)
  lydia, syft         Random/Lydia/case_NN_50, Random/Syft/syft_k     (folder)
  scutella, chomp     Scutella, chomp_game/parametric/generated

``--per-folder K`` keeps the first K specs (in name order) of each folder of the
nim, lydia and syft groups (0: all). Results go to ``benchmarks/results/syntcomp.csv``:
file name, group, parameters, states, per-phase times and status, never the formula.
Usage:

    python benchmarks/syntcomp.py TLSF_FIN_DIR [--timeout 10] [--groups gfand,nim]
           [--per-folder 3] [--traces 200] [--task] [--no-ltlf2dfa] [--skip-larger]
           [--match TEXT] [--out FILE]
"""

from __future__ import annotations

import argparse
import importlib.util
import pathlib
import random
import re
import time

import harness
import tlsf

_spec = importlib.util.spec_from_file_location(
    "bench_dfa", pathlib.Path(__file__).parent / "dfa.py")
_dfa_bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_dfa_bench)

RESULTS = pathlib.Path(__file__).parent / "results"

#: group -> (folder under tlsf-fin, whether --per-folder applies)
GROUPS = {
    "gfand": ("Patterns/GFand", False),
    "uright": ("Patterns/Uright", False),
    "counter": ("Two-player-Game/Single-Counter", False),
    "counters": ("Two-player-Game/Double-Counter", False),
    "nim": ("Two-player-Game/Nim", True),
    "lydia": ("Random/Lydia", True),
    "syft": ("Random/Syft", True),
    "scutella": ("Scutella", False),
    "chomp": ("chomp_game/parametric/generated", False),
}
DEFAULT_GROUPS = ("gfand", "uright", "counter", "counters", "nim", "lydia", "syft")

COLUMNS = ["file", "group", "params", "atoms", "formula_chars", "expand_s", "status",
           "states", "transitions", "parse_s", "automaton_s", "guards_s", "dfa_s",
           "task_status", "task_s", "task_parts", "task_composed",
           "ltlf2dfa_status", "ltlf2dfa_s", "ltlf2dfa_states", "states_agree",
           "traces_checked", "traces_disagree", "faster", "load_avg"]


def specs(root: pathlib.Path, groups, per_folder: int):
    """(group, path) of every selected spec, in folder and name order."""
    for g in groups:
        folder, sampled = GROUPS[g]
        by_dir: dict[pathlib.Path, list[pathlib.Path]] = {}
        for p in sorted((root / folder).rglob("*.tlsf")):
            by_dir.setdefault(p.parent, []).append(p)
        for d in sorted(by_dir):
            files = by_dir[d]
            if sampled and per_folder:
                files = files[:per_folder]
            for p in files:
                yield g, p


def params_of(group: str, path: pathlib.Path) -> str:
    """The family parameters a spec's name or folder carries (``n=12``, ``heaps=3 size=4``)."""
    nums = re.findall(r"\d+", path.stem)
    if group in ("gfand", "uright", "scutella"):
        return f"n={int(nums[0])}"
    if group in ("counter", "counters"):
        return f"bits={int(nums[0])}"
    if group == "nim":
        return f"heaps={int(nums[0])} size={int(nums[1])}"
    if group == "chomp":
        return f"n={int(nums[0])} m={int(nums[1])}"
    return f"set={path.parent.name}"


# ---------------------------------------------------------------- the children

def _measure_symsg(text: str, out, task: bool = False) -> None:
    from symsg.logic.dfa import minimal_automaton, to_dfa, task_automata
    from symsg.logic.dfa_export import dfa_to_json
    from symsg.logic.ltlf_ast import atoms
    from symsg.logic.ltlf_parser import parse_ltlf
    from symsg.logic.simplify import nnf, simplify

    t0 = time.perf_counter()
    formula = parse_ltlf(text)
    t1 = time.perf_counter()
    if task:
        tasks = task_automata(formula)
        out.put({"task_s": round(time.perf_counter() - t1, 4), "task_parts": len(tasks.parts),
                 "task_composed": tasks.composed})
        return
    aut = minimal_automaton(simplify(nnf(simplify(formula))), tuple(sorted(atoms(formula))))
    t2 = time.perf_counter()
    dfa = to_dfa(aut)
    t3 = time.perf_counter()
    out.put({"parse_s": round(t1 - t0, 4), "automaton_s": round(t2 - t1, 4),
             "guards_s": round(t3 - t2, 4), "dfa_s": round(t3 - t0, 4),
             "states": dfa.num_states, "transitions": len(dfa.transitions),
             "json": dfa_to_json(dfa) if dfa.num_states <= 5000 else None})


def _measure_task(text: str, out) -> None:
    _measure_symsg(text, out, task=True)


def _measure_mona(text: str, out, timeout: float = 3600.0) -> None:
    """LTLf2DFA's translation to MONA and MONA itself, timed together.

    MONA runs under :func:`harness.run_child` in this child's own process group (the
    parent's timeout kills both), from a temporary file: LTLf2DFA's ``to_dfa`` would run
    it in a session of its own, which outlives a kill, with a fixed 30 s limit of its own.
    """
    import os
    import sys
    import tempfile
    os.setsid()
    here = str(pathlib.Path(__file__).parent.resolve())
    sys.path[:] = [p for p in sys.path if str(pathlib.Path(p or ".").resolve()) != here]
    from ltlf2dfa.ltlf2dfa import MonaProgram, output2dot
    from ltlf2dfa.parser.ltlf import LTLfParser
    t0 = time.perf_counter()
    program = MonaProgram(LTLfParser()(text)).mona_program()
    with tempfile.NamedTemporaryFile("w", suffix=".mona", delete=False) as fh:
        fh.write(program)
    try:
        child = harness.run_child(["mona", "-q", "-u", "-w", fh.name], timeout)
    finally:
        os.unlink(fh.name)
    if child.killed or child.returncode != 0 or "DFA for formula" not in child.stdout \
            and "unsatisfiable" not in child.stdout:
        out.put({"ltlf2dfa_s": None, "dot": "", "error": harness.last_line(child.stderr)})
        return
    dot = output2dot(child.stdout.strip())
    out.put({"ltlf2dfa_s": round(time.perf_counter() - t0, 4), "dot": dot})


def _child(text: str, timeout: float, target) -> dict:
    """``target`` in a child under ``timeout`` (dfa.py's ``measure``): its dict + status."""
    return _dfa_bench.measure(text, timeout, target, own_group=target is _measure_mona)


def mona_available() -> bool:
    import shutil
    return shutil.which("mona") is not None and \
        importlib.util.find_spec("ltlf2dfa") is not None


# ---------------------------------------------------------------- comparing the DFAs

def symsg_automaton(data: dict):
    """symsg's ``dfa --json`` as (initial, accepting, {state: [(guard, target)]})."""
    from symsg.logic.ltlf_parser import parse_ltlf
    edges: dict[int, list] = {}
    for t in data["transitions"]:
        edges.setdefault(t["from"], []).append((parse_ltlf(t["guard"]), t["to"]))
    return data["initial"], set(data["accepting"]), edges


def mona_automaton(dot: str):
    """LTLf2DFA's DOT (MONA's DFA) as (initial, accepting, {state: [(guard, target)]});
    a letter no edge reads goes nowhere (rejected)."""
    from symsg.logic.ltlf_parser import parse_ltlf
    accepting: set[int] = set()
    m = re.search(r"node \[shape = doublecircle\];([^\n]*)", dot)
    if m:
        accepting = {int(x) for x in re.findall(r"\d+", m.group(1))}
    initial = int(re.search(r"init -> (\d+);", dot).group(1))
    edges: dict[int, list] = {}
    for src, dst, label in re.findall(r'^\s*(\d+) -> (\d+) \[label="([^"]*)"\];', dot, re.M):
        edges.setdefault(int(src), []).append((parse_ltlf(label.replace("~", "!")), int(dst)))
    return initial, accepting, edges


def mona_states(dot: str) -> int:
    """The states of LTLf2DFA's DOT (every numbered node an edge touches)."""
    return len({int(s) for pair in re.findall(r"^\s*(\d+) -> (\d+)", dot, re.M)
                for s in pair})


def states_agree(ours: int, dot: str) -> str:
    """``same``; ``empty-trace`` when MONA's initial state accepts (LTLf2DFA admits the
    empty trace, symsg's traces are non-empty) and the counts differ by one (symsg's
    initial state is a copy that rejects, or MONA's initial state accepts only the empty
    trace); else ``differ``."""
    theirs = mona_states(dot)
    if ours == theirs:
        return "same"
    initial, accepting, _ = mona_automaton(dot)
    return "empty-trace" if initial in accepting and abs(ours - theirs) == 1 else "differ"


def accepts(aut, trace) -> bool:
    from symsg.logic.ltlf_ast import eval_prop
    q, accepting, edges = aut[0], aut[1], aut[2]
    for letter in trace:
        for guard, dst in edges.get(q, ()):
            if eval_prop(guard, letter):
                q = dst
                break
        else:
            return False
    return q in accepting


def random_traces(atoms: list[str], count: int, seed: int, sample_letter=None):
    """``count`` traces of 1 to 8 letters; each atom true with probability one half."""
    rng = random.Random(seed)
    for _ in range(count):
        yield [frozenset(a for a in atoms if rng.random() < 0.5)
               for _ in range(rng.randint(1, 8))]


def compare(ours: dict, dot: str, atoms: list[str], count: int, seed: int) -> tuple[int, int]:
    """(traces checked, traces on which the two automata disagree)."""
    a, b = symsg_automaton(ours), mona_automaton(dot)
    bad = sum(accepts(a, t) != accepts(b, t) for t in random_traces(atoms, count, seed))
    return count, bad


# ---------------------------------------------------------------- main

#: the groups whose specs grow with their name in a folder (gfand_pb_01 ... _20)
SCALING = {"gfand", "uright", "counter", "counters", "nim", "chomp"}


def run_one(group: str, path: pathlib.Path, args, use_mona: bool,
            gave_up: set | None = None) -> dict:
    """One spec's row. ``gave_up`` holds (folder, tool) pairs that timed out on a smaller
    spec of a scaling family; with ``--skip-larger`` that tool is not run again there
    (status ``skipped``)."""
    gave_up = set() if gave_up is None else gave_up
    scaling = args.skip_larger and group in SCALING

    def run(tool: str, target) -> dict:
        if scaling and (path.parent, tool) in gave_up:
            return {"status": "skipped"}
        result = _child(text, args.timeout, target)
        if scaling and result["status"] == "timeout":
            gave_up.add((path.parent, tool))
        return result

    t0 = time.perf_counter()
    spec = tlsf.read_tlsf(path.read_text(encoding="utf-8"))
    text = spec.text()
    row = {"file": str(path.relative_to(args.root)), "group": group,
           "params": params_of(group, path), "atoms": len(spec.inputs) + len(spec.outputs),
           "formula_chars": len(text), "expand_s": round(time.perf_counter() - t0, 4),
           "load_avg": harness.load_average()}
    ours = run("symsg", _measure_symsg)
    row.update({k: v for k, v in ours.items() if k != "json"})
    if args.task and ours["status"] != "ok":
        t = run("task", _measure_task)
        row.update({"task_status": t["status"], "task_s": t.get("task_s"),
                    "task_parts": t.get("task_parts"), "task_composed": t.get("task_composed")})
    if use_mona:
        theirs = run("ltlf2dfa", _measure_mona)
        row["ltlf2dfa_status"] = theirs["status"]
        row["ltlf2dfa_s"] = theirs.get("ltlf2dfa_s")
        if theirs["status"] == "ok":
            row["ltlf2dfa_states"] = mona_states(theirs["dot"])
            if not row["ltlf2dfa_states"]:          # MONA failed or ran out of memory
                row["ltlf2dfa_status"] = theirs["status"] = "error"
                row["ltlf2dfa_s"] = None
        if ours["status"] == "ok" and theirs["status"] == "ok":
            row["states_agree"] = states_agree(row["states"], theirs["dot"])
            if ours.get("json") is not None and args.traces:
                row["traces_checked"], row["traces_disagree"] = compare(
                    ours["json"], theirs["dot"], spec.inputs + spec.outputs, args.traces,
                    seed=hash(path.name) & 0xFFFF)
        if ours["status"] == "ok":
            row["faster"] = ("symsg" if theirs["status"] != "ok"
                             or ours["dfa_s"] <= theirs["ltlf2dfa_s"] else "ltlf2dfa")
        elif theirs["status"] == "ok":
            row["faster"] = "ltlf2dfa"
    return row


def summary(rows: list[dict]) -> list[str]:
    """Per group: specs, how many finish, the slowest, and the comparison with LTLf2DFA."""
    lines = []
    for g in dict.fromkeys(r["group"] for r in rows):
        rs = [r for r in rows if r["group"] == g]
        ok = [r for r in rs if r.get("status") == "ok"]
        task = [r for r in rs if r.get("task_status") == "ok"]
        both = [r for r in ok if r.get("ltlf2dfa_status") == "ok"]
        theirs = [r for r in rs if r.get("ltlf2dfa_status") == "ok"]
        slow = max(ok, key=lambda r: float(r["dfa_s"]), default=None)
        lines.append(
            f"{g}: {len(ok)}/{len(rs)} DFAs within the timeout"
            + (f" (+{len(task)} task constructions)" if task else "")
            + (f", slowest {pathlib.Path(slow['file']).name} {slow['dfa_s']} s" if slow else "")
            + f"; LTLf2DFA {len(theirs)}/{len(rs)}, symsg faster on "
            f"{sum(r.get('faster') == 'symsg' for r in rs)}, slower on "
            f"{sum(r.get('faster') == 'ltlf2dfa' for r in rs)}; states differ on "
            f"{sum(r.get('states_agree') == 'differ' for r in both)}, traces on "
            f"{sum(int(r.get('traces_disagree') or 0) > 0 for r in both)} of {len(both)}")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", type=pathlib.Path, help="the tlsf-fin folder")
    ap.add_argument("--timeout", type=float, default=10.0)
    ap.add_argument("--groups", default=",".join(DEFAULT_GROUPS))
    ap.add_argument("--per-folder", type=int, default=3)
    ap.add_argument("--traces", type=int, default=200)
    ap.add_argument("--match", default="", help="only files whose path contains this")
    ap.add_argument("--task", action="store_true",
                    help="time task_automata where the whole DFA does not finish")
    ap.add_argument("--no-ltlf2dfa", action="store_true")
    ap.add_argument("--skip-larger", action="store_true",
                    help="in a scaling family, skip a tool on the specs after its first timeout")
    ap.add_argument("--out", type=pathlib.Path, default=RESULTS / "syntcomp.csv")
    args = ap.parse_args()
    use_mona = not args.no_ltlf2dfa and mona_available()
    rows, gave_up = [], set()
    for group, path in specs(args.root, args.groups.split(","), args.per_folder):
        if args.match not in str(path):
            continue
        try:
            row = run_one(group, path, args, use_mona, gave_up)
        except tlsf.TlsfError as e:
            row = {"file": str(path.relative_to(args.root)), "group": group,
                   "status": f"tlsf: {e}"[:120]}
        rows.append(row)
        print(f"{row['file']:60s} {row.get('status')!s:8s} states={row.get('states')} "
              f"dfa={row.get('dfa_s')}s (parse {row.get('parse_s')} aut "
              f"{row.get('automaton_s')} guards {row.get('guards_s')}) "
              f"ltlf2dfa={row.get('ltlf2dfa_s')}s/{row.get('ltlf2dfa_states')} "
              f"({row.get('ltlf2dfa_status')}) agree={row.get('states_agree')} "
              f"traces_bad={row.get('traces_disagree')}", flush=True)
        harness.write_csv(args.out, COLUMNS, rows)
    print("\n".join(summary(rows)))


if __name__ == "__main__":
    main()
