"""Benchmark: what ``symsg dfa SPEC --json`` computes, on the scalable families of the
task-automata issue.

Families (n = size parameter):
  conj n      F a1 & ... & F an                    2^n states, 3^n transitions
  uright n    p1 U (p2 U (... U pn))               n + 1 states
  seq n       F(a1 & F(a2 & ... F an))             n + 1 states
  gfand n     G F p1 & ... & G F pn                2 states (the last letter has every p_i)
  counter n   an n-bit counter that must reach all ones (SYNTCOMP-like)
  response n  G(r1 -> F g1) & ... & G(rn -> F gn)

Each instance runs in a child process (``--timeout`` seconds at most) and
records the time of the minimal DFA and of its JSON (the two phases of
``symsg dfa --json``), states and transitions; where LTLf2DFA and MONA are
installed (optional, never a dependency), their time and states too.
Results go to benchmarks/results/dfa.csv. Usage:

    python benchmarks/dfa.py [--timeout 60] [--quick]
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import json
import multiprocessing as mp
import os
import pathlib
import queue
import signal
import time

# the sibling benchmark, loaded under another name (as "ltlf2dfa" it would be the
# LTLf2DFA package that its ``theirs`` imports)
_spec = importlib.util.spec_from_file_location(
    "bench_ltlf2dfa", pathlib.Path(__file__).parent / "ltlf2dfa.py")
_sibling = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_sibling)
conj, response, seq, theirs = _sibling.conj, _sibling.response, _sibling.seq, _sibling.theirs

RESULTS = pathlib.Path(__file__).parent / "results"


def uright(n: int) -> str:
    text = f"p{n}"
    for i in range(n - 1, 0, -1):
        text = f"p{i} U ({text})"
    return text


def gfand(n: int) -> str:
    return " & ".join(f"G F p{i}" for i in range(1, n + 1))


def counter(n: int) -> str:
    """Bits b0..b(n-1) start at 0, count up by one per step, and must reach all ones."""
    start = " & ".join(f"!b{i}" for i in range(n))
    flips = []
    for i in range(n):
        carry = " & ".join(f"b{j}" for j in range(i)) or "true"
        flips.append(f"(X b{i} <-> !(b{i} <-> ({carry})))")
    done = " & ".join(f"b{i}" for i in range(n))
    return f"{start} & G(X true -> {' & '.join(flips)}) & F({done})"


def instances(quick: bool):
    sizes = {"conj": (4, 8, 12), "uright": (5, 10, 13, 20), "seq": (5, 10, 20),
             "gfand": (5, 11, 20), "counter": (3, 5, 7), "response": (3, 5, 6)}
    if quick:
        sizes = {k: v[:2] for k, v in sizes.items()}
    build = {"conj": conj, "uright": uright, "seq": seq, "gfand": gfand, "counter": counter,
             "response": response}
    for family, ns in sizes.items():
        for n in ns:
            yield family, n, build[family](n)


def _measure(text: str, out) -> None:
    from symsg.logic.dfa import ltlf_to_dfa
    from symsg.logic.dfa_export import dfa_to_json
    from symsg.logic.ltlf_parser import parse_ltlf

    t0 = time.perf_counter()
    dfa = ltlf_to_dfa(parse_ltlf(text))
    t1 = time.perf_counter()
    json.dumps(dfa_to_json(dfa))
    t2 = time.perf_counter()
    out.put({"dfa_s": round(t1 - t0, 4), "json_s": round(t2 - t1, 4),
             "states": dfa.num_states, "transitions": len(dfa.transitions)})


def _measure_theirs(text: str, out) -> None:
    import sys
    os.setsid()                  # own process group: a timeout also ends MONA (see measure)
    here = str(pathlib.Path(__file__).parent.resolve())
    # the script's folder is on sys.path, where ltlf2dfa.py hides the LTLf2DFA package
    sys.path[:] = [p for p in sys.path if str(pathlib.Path(p or ".").resolve()) != here]
    t, states = theirs(text)
    out.put({"ltlf2dfa_s": None if t is None else round(t, 4), "ltlf2dfa_states": states})


def measure(text: str, timeout: float, target=_measure, own_group: bool = False) -> dict:
    """``target(text, queue)`` in a child process for at most ``timeout`` seconds: the dict
    it puts on the queue, with ``status`` ok, timeout or ``exit N``. The result is read
    before the child is joined (a child cannot exit while a large result is still in the
    pipe); a child that calls ``os.setsid`` (``own_group``) is killed with its group."""
    out = mp.Queue()
    p = mp.Process(target=target, args=(text, out))
    p.start()
    deadline = time.perf_counter() + timeout
    result = None
    while result is None and time.perf_counter() < deadline:
        try:
            result = out.get(timeout=0.05)
        except queue.Empty:
            if not p.is_alive() and out.empty():
                break
    if result is None:
        if p.is_alive():
            try:
                if own_group or target is _measure_theirs:
                    os.killpg(p.pid, signal.SIGKILL)
                else:
                    p.terminate()
            except ProcessLookupError:
                pass
            p.join()
            return {"dfa_s": None, "json_s": None, "states": None, "transitions": None,
                    "status": "timeout"}
        p.join()
        return {"dfa_s": None, "json_s": None, "states": None, "transitions": None,
                "status": f"exit {p.exitcode}"}
    p.join()
    return {**result, "status": "ok"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--quick", action="store_true", help="the two smallest sizes per family")
    ap.add_argument("--out", type=pathlib.Path, default=RESULTS)
    args = ap.parse_args()
    rows = []
    for family, n, text in instances(args.quick):
        row = {"family": family, "n": n, **measure(text, args.timeout)}
        mona = measure(text, args.timeout, _measure_theirs)
        row.update({"ltlf2dfa_s": mona.get("ltlf2dfa_s"),
                    "ltlf2dfa_states": mona.get("ltlf2dfa_states"),
                    "ltlf2dfa_status": mona["status"], "formula": text})
        rows.append(row)
        print(f"{family:9s} n={n:2d} {row['status']:8s} states={row['states']} "
              f"transitions={row['transitions']} dfa={row['dfa_s']}s json={row['json_s']}s "
              f"ltlf2dfa={row['ltlf2dfa_s']}s/{row['ltlf2dfa_states']} ({row['ltlf2dfa_status']})",
              flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "dfa.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
