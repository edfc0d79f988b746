"""Run symsg on a folder of PDDL files and record, per problem, whether it loads.

    python benchmarks/check_files.py FOLDER [--out results.csv] [--command info|solve]
           [--engine explicit] [--timeout 60] [--jobs 1] [--extra '...']

The tool a user runs on their own collection (IPC, IPPC, CoDMAP ... folders, as they are
downloaded): every ``.pddl`` file under FOLDER is read far enough to tell domains from
problems (``(define (domain`` / ``(define (problem``; a file with both is a problem with
its domain inside). Each problem is paired with a domain by the first rule that applies:

1. the problem file itself holds a ``(define (domain ...))`` (IPPC 2008's shape);
2. a file named after it: ``p01-domain.pddl``, ``domain-p01.pddl``, ``domain_p01.pddl``,
   ``p01_domain.pddl`` or ``d01.pddl`` beside ``p01.pddl``; for a numbered problem such as
   ``instance-3.pddl``, ``domain-3.pddl`` (or ``domain3``, ``domain_3``) beside it or in
   a sibling ``domains/`` folder (the layout of the potassco IPC collection);
3. ``domain.pddl`` beside it;
4. the one domain file beside it (or, failing that, in its parent folder) whose
   ``(define (domain NAME))`` is the problem's ``(:domain NAME)``.

Problems without a domain get status ``no-domain``. Each pair is run in a child process,
``load`` by default (the library's ``symsg.load(...).build()``: parse, check and ground,
no state enumeration), or ``python -m symsg info|solve PROBLEM --domain DOMAIN --json
--timeout T`` (``info`` also counts the reachable states, ``solve`` also solves the
problem's default task). Status by exit code: 0 ``accepted``, 2 ``refused`` (the first
line of the message is kept), 3 ``limit`` (time or memory), a kill ``timeout``, anything
else ``crashed``. The CSV (``--out``, default ``check_files.csv``) has one row per problem:
file, domain, status, exit code, seconds, states, players, message. A summary per status
is printed at the end.
"""

from __future__ import annotations

import argparse
import concurrent.futures as futures
import re
import sys
from collections import Counter
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:      # harness.py sits beside this script
    sys.path.insert(0, str(HERE))

import harness  # noqa: E402

COLUMNS = ["file", "domain", "status", "exit_code", "seconds", "states", "players", "message"]
_HEAD = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\s+([^\s()]+)", re.IGNORECASE)
_DOMAIN_REF = re.compile(r"\(\s*:domain\s+([^\s()]+)", re.IGNORECASE)


def _strip_comments(text: str) -> str:
    return re.sub(r";[^\n\r]*", "", text)


def classify(path: Path) -> tuple[set[str], str | None, str | None]:
    """({"domain", "problem"} found, the domain's name, the problem's (:domain NAME))."""
    try:
        text = _strip_comments(path.read_text(encoding="utf-8", errors="replace"))
    except OSError:
        return set(), None, None
    kinds, domain_name = set(), None
    for m in _HEAD.finditer(text):
        kinds.add(m.group(1).lower())
        if m.group(1).lower() == "domain" and domain_name is None:
            domain_name = m.group(2).lower()
    ref = _DOMAIN_REF.search(text)
    return kinds, domain_name, ref.group(1).lower() if ref else None


def pair(folder: Path) -> list[tuple[Path, Path | None]]:
    """Every problem file under ``folder`` with its domain file (None if none is found)."""
    files = sorted(p for p in folder.rglob("*") if p.suffix.lower() == ".pddl" and p.is_file())
    info = {p: classify(p) for p in files}
    domains = {p for p, (kinds, _, _) in info.items() if kinds == {"domain"}}
    out = []
    for p, (kinds, _, ref) in info.items():
        if "problem" not in kinds:
            continue
        if "domain" in kinds:
            out.append((p, p))
            continue
        stem = p.stem
        named = [p.with_name(n) for n in (f"{stem}-domain.pddl", f"domain-{stem}.pddl",
                                          f"domain_{stem}.pddl", f"{stem}_domain.pddl",
                                          re.sub(r"^p(\d+)", r"d\1", stem) + ".pddl")]
        num = re.search(r"(\d+)$", stem)
        if num:                      # instances/instance-3.pddl with domains/domain-3.pddl
            n = num.group(1)
            named += [where / f"domain-{n}.pddl" for where in (p.parent, p.parent.parent / "domains")]
            named += [p.with_name(f"domain{n}.pddl"), p.with_name(f"domain_{n}.pddl")]
        found = next((d for d in named if d in domains and d != p), None)
        if found is None and p.with_name("domain.pddl") in domains:
            found = p.with_name("domain.pddl")
        if found is None:
            for where in (p.parent, p.parent.parent):
                match = [d for d in domains if d.parent == where and info[d][1] == ref]
                if len(match) == 1:
                    found = match[0]
                    break
        out.append((p, found))
    return out


#: the child of ``--command load``: parse, check and ground (the IR), no state enumeration;
#: errors are reported as the command line reports them (message, exit 2 or 3)
_LOAD = """
import json, sys
import symsg
from symsg.errors import InputError, ResourceLimit
try:
    domain = sys.argv[2] if sys.argv[2] != sys.argv[1] else None   # a combined file
    game = symsg.load(sys.argv[1], domain=domain).build("explicit")
except InputError as exc:
    print(exc.render(), file=sys.stderr)
    sys.exit(2)
except ResourceLimit as exc:
    print(f"error: {exc}", file=sys.stderr)
    sys.exit(3)
info = game.ir.info
print(json.dumps({"players": info.get("players"), "ground_actions": info.get("ground_actions"),
                  "variables": info.get("variables")}))
"""


def run_one(problem: Path, domain: Path | None, command: str, engine: str, timeout: float,
            extra: list[str]) -> dict:
    row = {"file": str(problem), "domain": str(domain) if domain else "", "status": "",
           "exit_code": "", "seconds": "", "states": "", "players": "", "message": ""}
    if domain is None:
        row.update(status="no-domain", message="no domain file found (see the pairing rules)")
        return row
    if command == "load":
        args = [sys.executable, "-c", _LOAD, str(problem), str(domain)]
    else:
        args = [sys.executable, "-m", "symsg", command, str(problem), "--json", "--engine", engine,
                "--timeout", str(timeout)] + extra
        if domain != problem:
            args[4:4] = ["--domain", str(domain)]
    r = harness.run_child(args, timeout + 30)
    row["seconds"] = f"{r.wall_s:.2f}"
    if r.killed:
        row["status"] = "timeout"
        return row
    row["exit_code"] = r.returncode
    row["status"] = {0: "accepted", 2: "refused", 3: "limit"}.get(r.returncode, "crashed")
    out = harness.last_json(r.stdout) if r.returncode == 0 else None
    if out is not None:
        row["states"] = out.get("states", "")
        players = out.get("players") or out.get("grounding", {}).get("players")
        row["players"] = " ".join(players) if players else ""
    elif r.returncode != 0:
        lines = [x for x in r.stderr.splitlines() if "error" in x or "Traceback" in x]
        row["message"] = (lines[0] if lines else r.stderr.strip()[-300:])[:300]
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", type=Path, help="a folder of PDDL files (searched recursively)")
    ap.add_argument("--out", type=Path, default=Path("check_files.csv"), help="the CSV to write")
    ap.add_argument("--command", choices=["load", "info", "solve"], default="load",
                    help="load: parse, check and ground (default); info: also count the "
                         "reachable states; solve: also solve")
    ap.add_argument("--engine", default="explicit", help="the engine symsg uses (default explicit)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per problem (default 60)")
    ap.add_argument("--jobs", type=int, default=1, help="problems run in parallel (default 1)")
    ap.add_argument("--extra", default="", help="more flags for symsg, e.g. '--max-memory 2G'")
    args = ap.parse_args(argv)
    if not args.folder.is_dir():
        print(f"error: {args.folder} is not a folder", file=sys.stderr)
        return 2
    pairs = pair(args.folder)
    extra = args.extra.split()
    rows = []
    with futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
        jobs = [pool.submit(run_one, p, d, args.command, args.engine, args.timeout, extra)
                for p, d in pairs]
        for i, job in enumerate(jobs, 1):
            row = job.result()
            rows.append(row)
            print(f"[{i}/{len(jobs)}] {row['status']:<9} {row['seconds']:>7}s {row['file']}"
                  + (f"  {row['message']}" if row["message"] else ""), flush=True)
    harness.write_csv(args.out, COLUMNS, rows)
    counts = Counter(r["status"] for r in rows)
    print(f"{len(rows)} problems: " + ", ".join(f"{n} {s}" for s, n in counts.most_common())
          + f"; written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
