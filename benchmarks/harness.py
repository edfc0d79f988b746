"""What every benchmark runner shares: a child process under limits, its measurements,
and the results files.

A runner (``run.py``, ``scaling.py``, ``hybrid.py``, ``check_files.py``) builds a
command line, hands it to :func:`run_child` and turns the :class:`Child` it gets back
into a row; the rows go to ``<stem>.csv`` and ``<stem>.json`` through
:func:`write_csv` and :func:`write_json`.

- **Limits.** A wall-clock timeout (the child is killed when it passes, and the run
  counts as a timeout) and, optionally, an address-space limit (``RLIMIT_AS``) set in
  the child before it starts, so an engine that runs out of memory fails there and
  not in the runner.
- **Peak memory.** The parent reaps the child with ``wait4``, whose resource usage
  gives the child's peak resident set even when it was killed (``Child.maxrss_mb``).
  A child that measures itself reports :func:`peak_rss_mb` (``getrusage`` of its own
  process), which leaves out the interpreter that started it.
- **Load.** The machine is shared: :func:`load_average` is recorded with each row so a
  reader can tell a quiet run from a busy one.
- **Output.** The solver prints one JSON object as its last line (``--json``);
  :func:`last_json` reads it.
- **Repeats.** :func:`median_row` keeps the median of each time and memory column over
  repeated runs of one instance.
"""

from __future__ import annotations

import csv
import json
import os
import resource
import statistics
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

#: the children's environment. PYTHONSAFEPATH: ``python -m symsg`` must import the
#: installed package, not a source tree in the current folder (which lacks the
#: ``symsg.grammar`` data package when symsg is installed with ``pip install .``)
CHILD_ENV = {**os.environ, "PYTHONSAFEPATH": "1"}

GIB = 1 << 30


@dataclass
class Child:
    """One finished child process: ``returncode`` is None when it was killed at the timeout."""

    returncode: int | None
    stdout: str
    stderr: str
    wall_s: float
    maxrss_mb: float

    @property
    def killed(self) -> bool:
        return self.returncode is None


def parse_size(text: str) -> int:
    """Bytes from ``8G``, ``512M``, ``64K`` or a plain number of bytes."""
    t = text.strip().upper()
    mult = {"K": 2**10, "M": 2**20, "G": 2**30}
    if t and t[-1] in mult:
        return int(float(t[:-1]) * mult[t[-1]])
    return int(t)


def _address_space(limit: int | None):
    if not limit:
        return None

    def set_limit():
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    return set_limit


def run_child(cmd: list[str], timeout: float, memory: int | None = None,
              env: dict | None = None) -> Child:
    """Run ``cmd`` with a wall-clock ``timeout`` (seconds) and an address-space limit of
    ``memory`` bytes (None: no limit); stdout and stderr go through temporary files, so a
    chatty child never blocks on a full pipe."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, text=True,
                                preexec_fn=_address_space(memory),
                                env=CHILD_ENV if env is None else env)
        deadline = t0 + timeout
        killed = False
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if not killed and time.perf_counter() > deadline:
                proc.kill()
                killed = True
            time.sleep(0.02)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)   # reaped here, not by Popen
        out.seek(0)
        err.seek(0)
        return Child(None if killed else proc.returncode, out.read(), err.read(), wall,
                     usage.ru_maxrss / 1024)


def peak_rss_mb() -> float:
    """This process's peak resident set so far, in MiB (``getrusage``; Linux counts KiB)."""
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)


def cpu_seconds() -> float:
    """User plus system CPU time of this process so far."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return round(usage.ru_utime + usage.ru_stime, 2)


def load_average() -> float | None:
    """The machine's one-minute load average (None where the platform has none)."""
    try:
        return round(os.getloadavg()[0], 2)
    except OSError:
        return None


def last_json(text: str) -> dict | None:
    """The JSON object on the last non-empty line of ``text`` (None if there is none)."""
    lines = text.strip().splitlines()
    if not lines:
        return None
    try:
        data = json.loads(lines[-1])
    except ValueError:
        return None
    return data if isinstance(data, dict) else None


def last_line(text: str, width: int = 300) -> str:
    """The last non-empty line of ``text``, cut to ``width`` characters (a short error)."""
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1][:width] if lines else ""


def write_csv(path: Path, columns: list[str], rows: list[dict]) -> Path:
    """Write ``rows`` under ``columns`` (other keys are left out; dicts and lists as JSON),
    replacing ``path`` only once the whole file is written."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: json.dumps(v) if isinstance(v, (dict, list)) else v
                        for k, v in r.items()})
    os.replace(tmp, path)
    return path


def write_json(path: Path, data) -> Path:
    """Write ``data`` as indented JSON (values JSON does not know as strings)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1, default=str) + "\n", encoding="utf-8")
    return path


def read_csv(path: Path) -> list[dict]:
    """The rows of a results CSV ([] if there is none); lines starting with ``#`` are notes."""
    if not path.is_file():
        return []
    with path.open(encoding="utf-8") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def median_row(runs: list[dict], columns: list[str]) -> dict:
    """One row for repeated runs of an instance: the last successful one, its time
    (``time_*``) and memory (``*_rss_mb``) columns the medians over the successful runs,
    and ``repeats``, the number of runs."""
    row = dict(runs[-1])
    ok = [r for r in runs if r.get("status") == "ok"]
    if ok:
        row = dict(ok[-1])
    for k in columns:
        if k.startswith("time_") or k.endswith("_rss_mb"):
            vals = [r[k] for r in ok if isinstance(r.get(k), (int, float))]
            if vals:
                row[k] = statistics.median(vals)
    row["repeats"] = len(runs)
    return row
