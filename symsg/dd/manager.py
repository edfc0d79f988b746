"""The decision-diagram manager: one CUDD ``DdManager`` and its variables.

A :class:`Manager` owns a CUDD manager created with ``Cudd_Init`` (several may
coexist; nothing is global). Variables are identified by their CUDD index
(0, 1, 2, ...); an index keeps its meaning when the order changes, its
*level* is its current position in the order. Dynamic reordering is off
unless asked for (:meth:`Manager.reorder`, :meth:`Manager.enable_reordering`).

Quick tour::

    m = Manager(max_memory=2 << 30)          # MemoryLimit beyond 2 GiB
    x, y = m.var(0), m.var(1)                # 0/1 ADDs of variables
    f = m.ite(x, 0.3, m.const(0.5)) + y      # see symsg.dd.add for all operations
    loc = m.add_group("loc", bits=3)         # integer in 3 bits, interleaved primed copy
    at2 = loc.eq(2); at2_next = loc.eq(2, primed=True); v = loc.value()
    m.stats()                                # live/peak nodes, memory, GC, reorderings

Constants are exact by default: CUDD merges leaves closer than its epsilon
(1e-12 by default) and flushes smaller magnitudes to 0; we set epsilon to the
smallest subnormal so that leaves are exact doubles and only -0.0 is merged
with 0.0. Pass ``epsilon=1e-12`` (say) to trade exactness for fewer leaves.

Resource limits: ``max_memory`` and ``max_nodes`` make the first operation
that ends above them fail with :class:`symsg.errors.MemoryLimit`, and
:meth:`set_time_limit` (wall clock) makes the first operation that ends after
the deadline fail with :class:`symsg.errors.TimeLimit`; the manager stays
valid afterwards (CUDD keeps the memory it allocated for reuse, so after a
MemoryLimit raise the limit or drop the manager). These limits are checked
after every operation, from Python, because CUDD cannot safely give up in the
middle of an ADD operation:
when its node allocator returns NULL (CUDD's own limits ``Cudd_SetMaxMemory``,
``Cudd_SetMaxLive``, ``Cudd_SetTimeLimit``, or a termination callback) while an
arithmetic operator is creating a new constant in a terminal case, the apply
recursion reads that leaf as an inner node and crashes. So CUDD's hard memory
limit is only a safety net, set to 1.5 * max_memory + 256 MiB, for a single
operation that explodes; it fails cleanly (MemoryLimit) in operations on 0/1
ADDs (sets and relations: no new constants are created there) but may crash in
arithmetic on ADDs with many distinct values. CUDD's process-wide
out-of-memory handler is set to the silent one, so a failed malloc is reported
instead of CUDD's default ``exit(1)``.
"""

from __future__ import annotations

import ctypes
import logging
import sys
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from symsg.dd import _cudd
from symsg.dd._cudd import ADDRESSES, lib
from symsg.dd.add import Add, VarSet, _deref, _ref, _wrap
from symsg.dd.groups import VarGroup
from symsg.errors import MemoryLimit, TimeLimit

log = logging.getLogger(__name__)

#: the smallest positive double: as CUDD epsilon it makes constants exact
EXACT = 5e-324


@dataclass
class _Limits:
    """The limits checked after every operation."""

    max_memory: int | None = None
    max_nodes: int | None = None
    deadline: float | None = None  # a time.monotonic() value

    def active(self) -> bool:
        return self.max_memory is not None or self.max_nodes is not None or self.deadline is not None


def _install_silent_oom() -> None:
    lib.Cudd_InstallOutOfMemoryHandler(ADDRESSES["Cudd_OutOfMemSilent"])


class Manager:
    """A CUDD manager for ADDs (see the module docstring)."""

    def __init__(self, *, max_memory: int | None = None, max_nodes: int | None = None,
                 cache_slots: int = _cudd.CUDD_CACHE_SLOTS,
                 unique_slots: int = _cudd.CUDD_UNIQUE_SLOTS, epsilon: float = EXACT) -> None:
        self._ptr: int | None = None
        _install_silent_oom()
        ptr = lib.Cudd_Init(0, 0, unique_slots, cache_slots, 0)
        if not ptr:
            raise MemoryLimit("CUDD could not create a manager (out of memory)")
        self._ptr = ptr
        lib.Cudd_SetEpsilon(ptr, float(epsilon))
        lib.Cudd_AutodynDisable(ptr)
        #: referenced ADD nodes of the positive / negative literal of each variable
        self._pos: list[int] = []
        self._neg: list[int] = []
        self._groups: dict[str, VarGroup] = {}
        self._supnorm_tol = float("inf")
        self._limits = _Limits()
        #: True when a limit is set: every result is then checked by _check_limits
        self._guard = False
        if max_memory is not None:
            self.set_max_memory(max_memory)
        if max_nodes is not None:
            self.set_max_nodes(max_nodes)

    def __del__(self) -> None:
        p = getattr(self, "_ptr", None)
        if p is None:
            return
        if sys.is_finalizing():  # the process is ending: leave the memory to the OS
            return
        for n in self._pos:
            _deref(p, n)
        for n in self._neg:
            _deref(p, n)
        self._pos, self._neg = [], []
        self._ptr = None
        lib.Cudd_Quit(p)

    def __repr__(self) -> str:
        return f"<symsg.dd.Manager {self.num_vars} vars, {self.live_nodes()} live nodes>"

    # ---- errors ---------------------------------------------------------------------------

    def _failure(self) -> Exception:
        """The exception for a NULL result; clears CUDD's error code."""
        p = self._ptr
        code = lib.Cudd_ReadErrorCode(p)
        lib.Cudd_ClearErrorCode(p)
        mem = lib.Cudd_ReadMemoryInUse(p)
        if code in (_cudd.CUDD_MEMORY_OUT, _cudd.CUDD_MAX_MEM_EXCEEDED):
            limit = lib.Cudd_ReadMaxMemory(p)
            return MemoryLimit(f"decision-diagram memory limit reached ({mem / 2**20:.1f} MiB in use, "
                               f"limit {limit / 2**20:.1f} MiB)")
        if code == _cudd.CUDD_TOO_MANY_NODES:
            return MemoryLimit(f"decision-diagram node limit reached ({self.live_nodes()} live nodes)")
        if code == _cudd.CUDD_TIMEOUT_EXPIRED:
            return TimeLimit("decision-diagram time limit reached")
        if code == _cudd.CUDD_INVALID_ARG:
            return ValueError("invalid argument to a CUDD operation")
        return RuntimeError(f"CUDD operation failed (error code {code})")

    # ---- variables and constants ----------------------------------------------------------

    @property
    def num_vars(self) -> int:
        """Number of variables created so far (indices 0 .. num_vars - 1)."""
        return lib.Cudd_ReadSize(self._ptr)

    def _ensure_vars(self, n: int) -> None:
        """Create variables 0 .. n-1 and their referenced literal nodes."""
        p = self._ptr
        while len(self._pos) < n:
            i = len(self._pos)
            v = lib.Cudd_addIthVar(p, i)
            if v is None:
                raise self._failure()
            _ref(v)
            nv = lib.Cudd_addCmpl(p, v)
            if nv is None:
                _deref(p, v)
                raise self._failure()
            _ref(nv)
            self._pos.append(v)
            self._neg.append(nv)

    def var(self, i: int) -> Add:
        """The 0/1 ADD of variable ``i`` (created, with all lower indices, if new)."""
        if i < 0:
            raise ValueError(f"variable index must be >= 0, got {i}")
        if i >= len(self._pos):
            self._ensure_vars(i + 1)
        return _wrap(self, self._pos[i], True)

    def vars(self, indices: Iterable[int]) -> list[Add]:
        return [self.var(i) for i in indices]

    def new_vars(self, k: int) -> list[int]:
        """Create ``k`` fresh variables at the bottom of the order; return their indices."""
        start = max(self.num_vars, len(self._pos))
        self._ensure_vars(start + k)
        return list(range(start, start + k))

    def const(self, c: float) -> Add:
        """The constant ADD ``c``."""
        return _wrap(self, lib.Cudd_addConst(self._ptr, float(c)), c in (0, 1))

    @property
    def true(self) -> Add:
        return _wrap(self, lib.Cudd_ReadOne(self._ptr), True)

    @property
    def false(self) -> Add:
        return _wrap(self, lib.Cudd_ReadZero(self._ptr), True)

    def _as_add(self, x: Add | float) -> Add:
        if x.__class__ is Add:
            if x._m is not self:  # type: ignore[union-attr]
                raise ValueError("cannot combine ADDs of different managers")
            return x  # type: ignore[return-value]
        return self.const(float(x))  # type: ignore[arg-type]

    def ite(self, f: Add, g: Add | float, h: Add | float) -> Add:
        """``g`` where ``f != 0``, else ``h`` (f is normally a 0/1 ADD)."""
        f = self._as_add(f)
        g = self._as_add(g)
        h = self._as_add(h)
        p = self._ptr
        boolean = g._b and h._b
        if f._b:
            return _wrap(self, lib.Cudd_addIte(p, f._n, g._n, h._n), boolean)
        # Cudd_addIte needs a 0/1 condition; ~f is one for every f: ite(f,g,h) = ite(~f,h,g)
        nf = ~f
        return _wrap(self, lib.Cudd_addIte(p, nf._n, h._n, g._n), boolean)

    def _indices(self, vs: VarSet) -> list[int]:
        """Variable indices of a var set given as indices, variable ADDs or a cube ADD."""
        if vs.__class__ is Add:
            return list(vs.support())  # type: ignore[union-attr]
        out = []
        for v in vs:  # type: ignore[union-attr]
            if v.__class__ is Add:
                if v._m is not self:
                    raise ValueError("cannot combine ADDs of different managers")
                n = v._n
                if lib.Cudd_IsConstant(n) or lib.Cudd_T(n) != lib.Cudd_ReadOne(self._ptr) \
                        or lib.Cudd_E(n) != lib.Cudd_ReadZero(self._ptr):
                    raise ValueError("expected a variable ADD (m.var(i)) in a variable set")
                out.append(lib.Cudd_NodeReadIndex(n))
            else:
                i = int(v)
                if i < 0:
                    raise ValueError(f"variable index must be >= 0, got {i}")
                out.append(i)
        return out

    def _literal_nodes(self, indices: Iterable[int], negative: bool = True) -> tuple[list[int], list[int]]:
        idx = list(indices)
        if idx:
            self._ensure_vars(max(idx) + 1)
        return self._pos, self._neg

    def _cube_node(self, vs: VarSet, phases: Sequence[int] | None = None) -> int:
        """A *referenced* cube node for a var set (the caller dereferences it)."""
        p = self._ptr
        if vs.__class__ is Add and phases is None:
            if vs._m is not self:  # type: ignore[union-attr]
                raise ValueError("cannot combine ADDs of different managers")
            _ref(vs._n)  # type: ignore[union-attr]
            return vs._n  # type: ignore[union-attr]
        idx = self._indices(vs)
        n = len(idx)
        if n:
            self._ensure_vars(max(idx) + 1)
        pos = self._pos
        nodes = (ctypes.c_void_p * max(n, 1))(*[pos[i] for i in idx])
        ph = None if phases is None else (ctypes.c_int * max(n, 1))(*phases)
        cube = lib.Cudd_addComputeCube(p, nodes, ph, n)
        if cube is None:
            raise self._failure()
        _ref(cube)
        return cube

    def cube(self, vs: VarSet, values: Sequence[int] | None = None) -> Add:
        """The conjunction of the variables ``vs`` (or of literals ``v == values[k]``).

        Passing a cube instead of a list to the abstractions saves rebuilding it.
        """
        n = self._cube_node(vs, values)
        a = _wrap(self, n, True)
        _deref(self._ptr, n)
        return a

    def assignment_add(self, assignment: Mapping[int, int]) -> Add:
        """The 0/1 ADD of one (partial) assignment ``{index: 0/1}``."""
        return self.cube(list(assignment), [int(bool(b)) for b in assignment.values()])

    # ---- variable groups -----------------------------------------------------------------

    def add_group(self, name: str, bits: int, *, primed: bool = True,
                  keep_together: bool = True) -> VarGroup:
        """Declare an integer variable of ``bits`` bits (most significant first).

        With ``primed`` it gets a next-state copy, interleaved with the current
        bits (x0, x0', x1, x1', ...), the order that keeps transition relations
        small. New variables go to the bottom of the order. ``keep_together``
        makes reordering move the group as a block (each x/x' pair fixed).
        For other layouts (e.g. bit-major across objects) allocate indices with
        :meth:`new_vars` and use :meth:`group_from_indices`.
        """
        if bits < 1:
            raise ValueError(f"a variable group needs at least 1 bit, got {bits}")
        if name in self._groups:
            raise ValueError(f"variable group {name!r} already exists")
        idx = self.new_vars(bits * (2 if primed else 1))
        if primed:
            cur, nxt = tuple(idx[0::2]), tuple(idx[1::2])
        else:
            cur, nxt = tuple(idx), None
        group = self.group_from_indices(name, cur, nxt)
        if keep_together:
            if primed:
                for k in range(bits):
                    self.keep_together([cur[k], nxt[k]], fixed=True)  # type: ignore[index]
            self.keep_together(idx)
        return group

    def group_from_indices(self, name: str, cur: Sequence[int],
                           nxt: Sequence[int] | None = None) -> VarGroup:
        """Register a group over existing (or new) variable indices."""
        if name in self._groups and (self._groups[name].cur, self._groups[name].next) != \
                (tuple(cur), None if nxt is None else tuple(nxt)):
            raise ValueError(f"variable group {name!r} already exists")
        if nxt is not None and len(nxt) != len(cur):
            raise ValueError("a group's primed copy must have as many bits as the group")
        self._ensure_vars(max([*cur, *(nxt or ())]) + 1)
        group = VarGroup(name, tuple(cur), None if nxt is None else tuple(nxt), self)
        self._groups[name] = group
        return group

    @property
    def groups(self) -> dict[str, VarGroup]:
        return dict(self._groups)

    def keep_together(self, indices: Sequence[int], *, fixed: bool = False) -> None:
        """Make reordering keep these variables adjacent (an MTR group).

        They must currently be at consecutive levels. ``fixed`` also forbids
        reordering inside the group. Groups must nest or be disjoint.
        """
        idx = list(indices)
        if not idx:
            return
        self._ensure_vars(max(idx) + 1)
        levels = sorted(self.level(i) for i in idx)
        if levels != list(range(levels[0], levels[0] + len(levels))):
            raise ValueError("keep_together: the variables must be at consecutive levels")
        low = self.index_at(levels[0])
        kind = _cudd.MTR_FIXED if fixed else _cudd.MTR_DEFAULT
        if not lib.Cudd_MakeTreeNode(self._ptr, low, len(idx), kind):
            raise ValueError("keep_together: groups must nest or be disjoint")

    # ---- order and reordering ------------------------------------------------------------

    def level(self, i: int) -> int:
        """Current position of variable ``i`` in the order (0 = top)."""
        return lib.Cudd_ReadPerm(self._ptr, i)

    def index_at(self, level: int) -> int:
        return lib.Cudd_ReadInvPerm(self._ptr, level)

    def order(self) -> list[int]:
        """Variable indices from top to bottom."""
        return [self.index_at(k) for k in range(self.num_vars)]

    def set_order(self, order: Sequence[int]) -> None:
        """Move variables to the given order (a permutation of all indices)."""
        n = self.num_vars
        if sorted(order) != list(range(n)):
            raise ValueError(f"set_order needs a permutation of 0..{n - 1}")
        if not lib.Cudd_ShuffleHeap(self._ptr, (ctypes.c_int * n)(*order)):
            raise self._failure()

    def reorder(self, method: str = "sift") -> None:
        """Reorder once now (sifting by default; groups from keep_together are respected)."""
        if method not in _cudd.REORDERING:
            raise ValueError(f"unknown reordering method {method!r}; one of {sorted(_cudd.REORDERING)}")
        before = self.live_nodes()
        if not lib.Cudd_ReduceHeap(self._ptr, _cudd.REORDERING[method], 1):
            raise self._failure()
        log.info("reordered (%s): %d -> %d live nodes", method, before, self.live_nodes())

    def enable_reordering(self, method: str = "sift") -> None:
        """Let CUDD reorder automatically when the unique table grows."""
        lib.Cudd_AutodynEnable(self._ptr, _cudd.REORDERING[method])

    def disable_reordering(self) -> None:
        lib.Cudd_AutodynDisable(self._ptr)

    # ---- limits, memory, statistics --------------------------------------------------------

    def _update_guard(self) -> None:
        self._guard = self._limits.active()

    def _check_limits(self) -> None:
        """Raise MemoryLimit / TimeLimit if a limit is exceeded (called after operations)."""
        lim = self._limits
        p = self._ptr
        if lim.max_memory is not None:
            mem = lib.Cudd_ReadMemoryInUse(p)  # CUDD keeps freed nodes for reuse: a peak
            if mem > lim.max_memory:
                raise MemoryLimit(f"decision-diagram memory limit reached ({mem / 2**20:.1f} MiB "
                                  f"in use, limit {lim.max_memory / 2**20:.1f} MiB)")
        if lim.max_nodes is not None:
            live = self.live_nodes()
            if live > lim.max_nodes:
                raise MemoryLimit(f"decision-diagram node limit reached ({live} live nodes, "
                                  f"limit {lim.max_nodes})")
        if lim.deadline is not None and time.monotonic() > lim.deadline:
            raise TimeLimit("time limit reached in decision-diagram operations")

    def set_max_memory(self, nbytes: int | None, *, hard: int | None = None) -> None:
        """Operations fail with MemoryLimit once CUDD uses more than ``nbytes`` (None: no limit).

        CUDD's own hard limit, the last resort inside one operation (see the
        module docstring), is ``hard``, by default 1.5 * nbytes + 256 MiB.
        """
        self._limits.max_memory = None if nbytes is None else int(nbytes)
        if hard is None:
            hard = (1 << 62) if nbytes is None else int(nbytes) * 3 // 2 + (256 << 20)
        lib.Cudd_SetMaxMemory(self._ptr, int(hard))
        self._update_guard()

    @property
    def max_memory(self) -> int | None:
        return self._limits.max_memory

    def set_max_nodes(self, n: int | None) -> None:
        """Operations fail with MemoryLimit once more than ``n`` nodes are live (None: no limit)."""
        self._limits.max_nodes = None if n is None else int(n)
        self._update_guard()

    def set_time_limit(self, seconds: float | None) -> None:
        """From now on, operations fail with TimeLimit after ``seconds`` (wall clock; None: none).

        The check runs after each operation, so one long operation overruns it.
        """
        self._limits.deadline = None if seconds is None else time.monotonic() + float(seconds)
        self._update_guard()

    def time_left(self) -> float | None:
        """Seconds until the time limit (negative once passed), or None without a limit."""
        d = self._limits.deadline
        return None if d is None else d - time.monotonic()

    def collect_garbage(self) -> int:
        """Free dead nodes now (and clear the computed table); returns nodes freed."""
        return lib.cuddGarbageCollect(self._ptr, 1)

    def consistent(self) -> bool:
        """CUDD's own check of the unique table and reference counts (Cudd_DebugCheck; it
        prints what it finds to stderr). For tests: a reference-counting slip shows here."""
        return lib.Cudd_DebugCheck(self._ptr) == 0

    def live_nodes(self) -> int:
        """Nodes referenced (directly or below) by live ADDs, constants and variables included."""
        p = self._ptr
        return lib.Cudd_ReadKeys(p) - lib.Cudd_ReadDead(p)

    def stats(self) -> dict:
        """Node and memory statistics of the manager."""
        p = self._ptr
        return {
            "vars": self.num_vars,
            "live_nodes": self.live_nodes(),
            "node_count": lib.Cudd_ReadNodeCount(p),
            "peak_nodes": lib.Cudd_ReadPeakNodeCount(p),
            "peak_live_nodes": lib.Cudd_ReadPeakLiveNodeCount(p),
            "memory_bytes": lib.Cudd_ReadMemoryInUse(p),
            "max_memory_bytes": self._limits.max_memory,
            "garbage_collections": lib.Cudd_ReadGarbageCollections(p),
            "gc_time_s": lib.Cudd_ReadGarbageCollectionTime(p) / 1000.0,
            "reorderings": lib.Cudd_ReadReorderings(p),
            "reordering_time_s": lib.Cudd_ReadReorderingTime(p) / 1000.0,
            "cache_slots": lib.Cudd_ReadCacheSlots(p),
            "cache_hits": lib.Cudd_ReadCacheHits(p),
            "cache_lookups": lib.Cudd_ReadCacheLookUps(p),
        }

    def node_count(self, adds: Iterable[Add]) -> int:
        """Number of nodes of several ADDs together (shared nodes counted once)."""
        nodes = [self._as_add(a)._n for a in adds]
        return lib.Cudd_SharingSize((ctypes.c_void_p * max(len(nodes), 1))(*nodes), len(nodes))

    def _equal_sup_norm(self, f: int, g: int, tol: float) -> bool:
        # Cudd_EqualSupNorm caches successful comparisons without the tolerance:
        # after a looser tolerance, a stricter one could hit a stale entry.
        if tol < self._supnorm_tol:
            lib.cuddCacheFlush(self._ptr)
        self._supnorm_tol = tol
        return bool(lib.Cudd_EqualSupNorm(self._ptr, f, g, tol, 0))

    # ---- export ------------------------------------------------------------------------------

    def to_dot(self, roots: Mapping[str, Add] | Sequence[Add],
               names: Mapping[int, str] | None = None) -> str:
        """Graphviz text of several ADDs sharing nodes (solid edge: 1, dashed: 0)."""
        from symsg.dd.dot import to_dot
        if not isinstance(roots, Mapping):
            roots = {f"f{k}": a for k, a in enumerate(roots)}
        return to_dot({k: self._as_add(a) for k, a in roots.items()}, names or {})
