"""Process-wide backstops for ``--timeout`` and ``--max-memory`` (used by the command line).

The engines observe both limits themselves at safe points (between fixpoint
steps, sweeps and decision-diagram operations) and raise
:class:`~symsg.errors.TimeLimit` / :class:`~symsg.errors.MemoryLimit` with
their current bounds. These backstops hold the limits where no engine looks:
parsing, checking, grounding, one long operation, or memory that no engine
accounts for (numpy temporaries, Python objects).

- :class:`Deadline` arms SIGALRM a little after the time limit. Its handler
  raises TimeLimit in the main thread, except while a destructor (``__del__``)
  or a weakref callback runs: Python would print and swallow an exception
  raised there ("Exception ignored in ...") and the run would go on past its
  limit. There the handler re-arms itself a few milliseconds later instead.
- :class:`MemoryCap` caps the address space (``RLIMIT_AS``) so that the
  resident memory can grow to about the limit: the cap is the current
  address-space size plus the limit minus what is resident now (reserved but
  untouched mappings, such as thread stacks and libraries, are not charged).
  An allocation past it fails: MemoryError in Python, MemoryLimit from CUDD.

- :class:`Interrupts` does the same for Ctrl-C: KeyboardInterrupt, but not
  from inside a destructor (it is raised again a few milliseconds later).

Neither handler raises inside an import or inside code that ``exec`` runs
from a string (dataclasses build their methods so, at import time); both
retry a few milliseconds later instead. An exception raised inside an
import leaves a half-initialised module behind, and C extensions turn it
into an ImportError ("internal error"). A KeyboardInterrupt that leaves a
string ``exec`` also sets CPython's "unhandled KeyboardInterrupt" flag,
even when symsg catches it, and ``python -m symsg`` then ends by SIGINT
instead of with exit code 130.

All restore the previous state on exit, so an in-process caller (tests) is
left as it was. Nested use of :class:`Deadline` is a no-op.
"""

from __future__ import annotations

import os
import signal
import threading

from symsg.errors import TimeLimit

#: how long after ``seconds`` the backstop fires (the engines' own checks come first)
GRACE = (1.05, 1.0)
_RETRY_S = 0.005


def _must_defer(frame) -> bool:
    """Whether ``frame`` runs in a destructor, an import or string ``exec`` (module docstring)."""
    while frame is not None:
        code = frame.f_code
        name = code.co_filename
        if (code.co_name == "__del__" or name.endswith("weakref.py") or name == "<string>"
                or name.startswith("<frozen importlib")):
            return True
        frame = frame.f_back
    return False


class Deadline:
    """SIGALRM backstop of a time limit (module docstring); ``with Deadline(seconds): ...``."""

    _active = False

    def __init__(self, seconds: float | None):
        self.seconds = seconds
        self._armed = False

    def __enter__(self):
        if (self.seconds and hasattr(signal, "setitimer") and not Deadline._active
                and threading.current_thread() is threading.main_thread()):
            limit = self.seconds

            def fire(signum, frame):
                if _must_defer(frame):
                    signal.setitimer(signal.ITIMER_REAL, _RETRY_S)
                    return
                raise TimeLimit(f"time limit of {limit:g} s reached")

            self._old = signal.signal(signal.SIGALRM, fire)
            signal.setitimer(signal.ITIMER_REAL, limit * GRACE[0] + GRACE[1])
            Deadline._active = self._armed = True
        return self

    def __exit__(self, *exc):
        if self._armed:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, self._old)
            Deadline._active = self._armed = False
        return False


class Interrupts:
    """Ctrl-C as KeyboardInterrupt, deferred out of destructors (module docstring)."""

    def __init__(self):
        self._old = None

    def __enter__(self):
        if (threading.current_thread() is threading.main_thread()
                and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
            self._old = signal.signal(signal.SIGINT, self._fire)
        return self

    @staticmethod
    def _fire(signum, frame):
        if _must_defer(frame):
            threading.Timer(_RETRY_S, signal.raise_signal, (signal.SIGINT,)).start()
            return
        raise KeyboardInterrupt

    def __exit__(self, *exc):
        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)
            self._old = None
        return False


def _vm_and_rss() -> tuple[int, int] | None:
    try:
        with open("/proc/self/statm") as fh:
            size, resident = (int(x) for x in fh.read().split()[:2])
    except (OSError, ValueError):
        return None
    page = os.sysconf("SC_PAGE_SIZE")
    return size * page, resident * page


class MemoryCap:
    """RLIMIT_AS backstop of a memory limit in bytes (module docstring); a no-op where the
    platform has no ``resource`` module or no ``/proc/self/statm``."""

    def __init__(self, nbytes: int | None):
        self.nbytes = nbytes
        self._old = None

    def __enter__(self):
        if not self.nbytes:
            return self
        try:
            import resource
        except ImportError:
            return self
        sizes = _vm_and_rss()
        if sizes is None:
            return self
        vm, rss = sizes
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        cap = vm + max(self.nbytes - rss, 0)
        if hard != resource.RLIM_INFINITY:
            cap = min(cap, hard)
        if soft != resource.RLIM_INFINITY and soft <= cap:
            return self                           # a tighter cap is already in place
        resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
        self._old = (soft, hard)
        return self

    def __exit__(self, *exc):
        if self._old is not None:
            import resource

            resource.setrlimit(resource.RLIMIT_AS, self._old)
            self._old = None
        return False
