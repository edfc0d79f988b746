"""Progress of long phases on stderr: a status line on a terminal, log lines otherwise.

Engines call :func:`report` at the start of a phase and every so often inside
it (fixpoint iterations, value-iteration sweeps with the current bound gap);
the library reports its own phases (parse, ground, write). A report is a log
record on the ``symsg.progress`` logger, so it costs one ``isEnabledFor`` check
when nobody listens. The command line attaches one handler per run
(:func:`mode_for` chooses):

- ``"bar"`` (stderr is a terminal): :class:`TerminalProgress`, one updating
  tqdm status line per phase;
- ``"log"`` (stderr is not a terminal, or ``-v``): :class:`PhaseLog`, a line
  when a phase starts and a heartbeat line with the latest figures at most
  every :data:`HEARTBEAT_S` seconds while it lasts (from a timer thread, so it
  comes even when the engine is inside one long operation);
- ``"track"`` (``-q``, or a short command): :class:`PhaseTracker`, silent.

Every handler records the current ``phase``, which the command line reports
when a limit stops the run. No state lives in this module: handlers own theirs.
"""

from __future__ import annotations

import logging
import shutil
import sys
import threading
import time

LOGGER_NAME = "symsg.progress"
HEARTBEAT_S = 10.0
_log = logging.getLogger(LOGGER_NAME)
# progress records are for the progress handlers only, never for an application's logs
_log.propagate = False
_log.setLevel(logging.WARNING)


def report(phase: str, **fields) -> None:
    """``phase`` is e.g. "reach", "prob0", "prob1", "iterate"; fields like iteration=, gap=."""
    if _log.isEnabledFor(logging.INFO):
        _log.info(phase, extra={"symsg_progress": (phase, fields)})


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.3g}"
    if isinstance(v, int) and not isinstance(v, bool) and abs(v) >= 10_000:
        return f"{v:,}"
    return str(v)


def _fields(fields: dict) -> str:
    return ", ".join(f"{k} {_fmt(v)}" for k, v in fields.items())


class PhaseTracker(logging.Handler):
    """Records the current phase and its latest fields; prints nothing."""

    def __init__(self):
        super().__init__(logging.INFO)
        self.phase: str | None = None
        self.fields: dict = {}
        self.since = time.monotonic()

    def emit(self, record: logging.LogRecord) -> None:
        data = getattr(record, "symsg_progress", None)
        if data is None:
            return
        phase, fields = data
        if phase != self.phase:
            self.phase, self.since = phase, time.monotonic()
            self.started(phase, fields)
        self.fields = fields
        self.updated(phase, fields)

    def started(self, phase: str, fields: dict) -> None:
        """A new phase began (hook for subclasses)."""

    def updated(self, phase: str, fields: dict) -> None:
        """A report arrived (hook for subclasses)."""


class PhaseLog(PhaseTracker):
    """``symsg: PHASE (at T s)`` when a phase starts, and a heartbeat line while it lasts."""

    def __init__(self, stream=None, interval: float = HEARTBEAT_S):
        super().__init__()
        self._stream = stream or sys.stderr
        self._interval = interval
        self._lock = threading.Lock()
        self._start = self._last = time.monotonic()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._beat, name="symsg-heartbeat", daemon=True)
        self._thread.start()

    def _write(self, line: str) -> None:
        with self._lock:
            try:
                self._stream.write(line + "\n")
                self._stream.flush()
            except (OSError, ValueError):
                pass
            self._last = time.monotonic()

    def started(self, phase: str, fields: dict) -> None:
        self._write(f"symsg: {phase} (at {time.monotonic() - self._start:.1f} s)")

    def _beat(self) -> None:
        while not self._stop.wait(min(self._interval, 1.0)):
            now = time.monotonic()
            if self.phase is not None and now - self._last >= self._interval:
                detail = _fields(self.fields)
                self._write(f"symsg: {self.phase}: {detail + ', ' if detail else ''}"
                            f"{now - self.since:.0f} s in this phase")

    def close(self) -> None:
        self._stop.set()
        super().close()


class TerminalProgress(PhaseTracker):
    """Renders progress records as one updating tqdm status line per phase."""

    def __init__(self, stream=None):
        super().__init__()
        from tqdm import tqdm

        self._tqdm = tqdm
        self._stream = stream or sys.stderr
        self._bar = None

    def started(self, phase: str, fields: dict) -> None:
        self.close_bar()
        # a pty without a window size reports 0 columns
        # (and 0 rows, which makes tqdm hide the bar); shutil falls back to 80 x 24
        size = shutil.get_terminal_size((80, 24))
        # no monitor thread: a run under --max-memory must not need a new thread's stack
        self._bar = self._tqdm(total=None, desc=phase, file=self._stream, leave=False,
                               bar_format="{desc}{postfix} [{elapsed}]", ncols=size.columns,
                               nrows=max(size.lines, 2), mininterval=0.1)

    def updated(self, phase: str, fields: dict) -> None:
        if self._bar is not None:
            self._bar.set_postfix_str(_fields(fields), refresh=True)

    def close_bar(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def close(self) -> None:
        self.close_bar()
        super().close()


def mode_for(*, quiet: bool, verbose: int, long_running: bool, stream=None) -> str:
    """Which handler a run gets: "bar", "log" or "track" (module docstring)."""
    if quiet or not long_running:
        return "track"
    if verbose:
        return "log"
    isatty = getattr(stream or sys.stderr, "isatty", None)
    return "bar" if isatty is not None and isatty() else "log"


def attach(mode: str | bool | None) -> PhaseTracker | None:
    """Attach the handler of ``mode`` (see :func:`mode_for`); returns it, or None for None.

    ``True``/``False`` mean "a terminal bar if stderr is a terminal" / nothing.
    """
    if mode is True:
        mode = "bar" if sys.stderr.isatty() else None
    if not mode:
        return None
    if mode == "bar":
        from tqdm import tqdm

        tqdm.monitor_interval = 0
        handler: PhaseTracker = TerminalProgress()
    elif mode == "log":
        handler = PhaseLog()
    else:
        handler = PhaseTracker()
    _log.addHandler(handler)
    _log.setLevel(logging.INFO)
    _log.propagate = False
    return handler


def detach(handler: PhaseTracker | None) -> None:
    if handler is not None:
        _log.removeHandler(handler)
        handler.close()
        if not _log.handlers:
            _log.setLevel(logging.WARNING)
