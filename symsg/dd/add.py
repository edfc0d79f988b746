"""The ADD (MTBDD) handle: one referenced CUDD node plus the manager it lives in.

An :class:`Add` is a function from assignments of the manager's binary
variables to floats. Sets and relations are 0/1 ADDs (as in PRISM's JDD);
there are no separate BDD objects. Every method returns a new Add and never
changes its operands. Each Add holds a CUDD reference from creation until the
Python object dies (``Cudd_Ref`` / ``Cudd_RecursiveDeref``) and keeps its
:class:`~symsg.dd.manager.Manager` alive; combining ADDs of two managers raises
ValueError.

Operators and names (after storm's ``Add.h``: operators only where the
meaning is unambiguous, named methods otherwise):

* arithmetic ``f + g``, ``f - g``, ``f * g``, ``f / g``, ``-f`` (an operand
  may be a float); IEEE doubles except CUDD's conventions ``0 / x == 0``,
  ``0 * inf == 0`` (so a 0/1 mask times ``inf`` is a mask) and ``f - f == 0``
  (also ``inf - inf``); ``f.max(g)``, ``f.min(g)`` pointwise.
* comparisons returning 0/1 ADDs: ``f.eq(g)``, ``f.ne(g)``, ``f.gt(g)``,
  ``f.ge(g)``, ``f.lt(g)``, ``f.le(g)`` (g an Add or a float), and
  ``f.threshold_ge(c)``, ``f.threshold_gt(c)``. Comparisons are exact (no
  rounding), see ``Manager(epsilon=...)``.
* boolean operators on 0/1 ADDs: ``f & g``, ``f | g``, ``f ^ g``, ``~f``,
  ``f.implies(g)``. ``~f`` is ``f == 0`` for any ADD; the others assume 0/1
  operands (results on other ADDs are unspecified but never crash).
* ``f == g`` / ``f != g`` are node identity, i.e. equality of functions
  (canonicity), so fixpoint loops read ``while q != q_old``. Hashable.
* abstractions over a variable set ``vs`` (a list of variable indices or
  variable ADDs, or a cube from ``Manager.cube``): ``sum_abstract``,
  ``max_abstract``, ``min_abstract``, ``or_abstract``, ``and_abstract``,
  ``product_abstract``; fused helpers ``times_sum(g, vs)`` (matrix-vector
  product) and ``and_exists(g, vs)`` (relational product on 0/1 ADDs).
* ``restrict({i: 0/1})`` cofactor, ``permute({i: j})`` rename,
  ``swap(xs, ys)``, ``compose({i: g})`` simultaneous substitution of 0/1 ADDs.
* ``representative(vs)``: keep, per assignment of the other variables, only
  the lexicographically smallest satisfying assignment of ``vs`` (strategy
  extraction); ``argmax_representative(vs)`` / ``argmin_representative(vs)``.
* inspection: ``eval(assignment)``, ``node_count()``, ``leaves()``,
  ``leaf_count()``, ``count_minterms(nvars)``, ``equal_sup_norm(g, tol)``,
  ``support()``, ``is_constant``, ``value``, ``paths()``, ``items(vs)``,
  ``to_dot()``.

Errors: a CUDD failure (NULL result) becomes :class:`symsg.errors.MemoryLimit`
(memory or node limit), :class:`symsg.errors.TimeLimit` (the manager's time
limit) or RuntimeError, and CUDD's error code is cleared, so the manager stays
usable.
"""

from __future__ import annotations

import ctypes
from collections.abc import Iterable, Iterator, Mapping
from typing import TYPE_CHECKING, Union

from symsg.dd._cudd import ADDRESSES, lib

if TYPE_CHECKING:  # pragma: no cover
    from symsg.dd.manager import Manager

VarIndex = int
Value = float
#: a variable set: a cube Add, or an iterable of indices / variable Adds
VarSet = Union["Add", Iterable[Union[int, "Add"]]]

_MIX = "cannot combine ADDs of different managers"

_ref = lib.Cudd_Ref
_deref = lib.Cudd_RecursiveDeref
_apply = lib.Cudd_addApply
_const = lib.Cudd_addConst
_cmpl = lib.Cudd_addCmpl
_ite = lib.Cudd_addIte
_cofactor = lib.Cudd_Cofactor
_node_index = lib.Cudd_NodeReadIndex
_is_const = lib.Cudd_IsConstant
_then = lib.Cudd_T
_else = lib.Cudd_E
_value = lib.Cudd_V
_new = object.__new__

PLUS = ADDRESSES["Cudd_addPlus"]
TIMES = ADDRESSES["Cudd_addTimes"]
MINUS = ADDRESSES["Cudd_addMinus"]
DIVIDE = ADDRESSES["Cudd_addDivide"]
MAXIMUM = ADDRESSES["Cudd_addMaximum"]
MINIMUM = ADDRESSES["Cudd_addMinimum"]
OR = ADDRESSES["Cudd_addOr"]
XOR = ADDRESSES["Cudd_addXor"]
XNOR = ADDRESSES["Cudd_addXnor"]
GT = ADDRESSES["Cudd_addOneZeroMaximum"]  # 1 where f > g, else 0 (exact comparison)
_ROUND_MAGIC = 1.5 * 2.0 ** 52   # x + M - M is x rounded to an integer, |x| < 2**51


def _wrap(m: "Manager", node: int | None, boolean: bool = False) -> "Add":
    """Reference a fresh CUDD result and wrap it (raises on a NULL result)."""
    if node is None:
        raise m._failure()
    _ref(node)
    a = _new(Add)
    a._m = m
    a._n = node
    a._b = boolean
    if m._guard:
        m._check_limits()  # on failure, `a` dies here and releases its node
    return a


def _number(x: object) -> float | None:
    if isinstance(x, (float, int)):
        return float(x)
    try:
        return float(x)  # numpy scalars
    except (TypeError, ValueError):
        return None


class Add:
    """A referenced ADD node. Create them with a :class:`Manager`, never directly."""

    __slots__ = ("_m", "_n", "_b")

    _m: "Manager"
    _n: int
    _b: bool  # known to be a 0/1 ADD (lets ite/compose skip a normalisation)

    def __init__(self) -> None:
        raise TypeError("create ADDs with a symsg.dd.Manager (m.var, m.const, ...)")

    def __del__(self, _deref=_deref) -> None:
        try:
            p = self._m._ptr
        except AttributeError:  # half-constructed
            return
        if p is not None:
            _deref(p, self._n)

    # ---- basics -------------------------------------------------------------------------

    @property
    def manager(self) -> "Manager":
        return self._m

    @property
    def is_constant(self) -> bool:
        return bool(_is_const(self._n))

    @property
    def value(self) -> float:
        """The value of a constant ADD (ValueError if it is not constant)."""
        if not _is_const(self._n):
            raise ValueError("value of a non-constant ADD; use eval(assignment)")
        return _value(self._n)

    @property
    def is_boolean_known(self) -> bool:
        """True if this ADD is known to be 0/1 by construction (False means: not known)."""
        return self._b

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not Add:
            return NotImplemented
        if other._m is not self._m:  # type: ignore[attr-defined]
            raise ValueError(_MIX)
        return self._n == other._n  # type: ignore[attr-defined]

    def __ne__(self, other: object) -> bool:
        if other.__class__ is not Add:
            return NotImplemented
        if other._m is not self._m:  # type: ignore[attr-defined]
            raise ValueError(_MIX)
        return self._n != other._n  # type: ignore[attr-defined]

    def __hash__(self) -> int:
        return hash(self._n)

    def __bool__(self) -> bool:
        raise TypeError("the truth value of an ADD is ambiguous; compare with m.false / m.true")

    def __repr__(self) -> str:
        if _is_const(self._n):
            return f"<Add constant {_value(self._n)!r}>"
        return f"<Add {self.node_count()} nodes, support {list(self.support())}>"

    # ---- binary operations --------------------------------------------------------------

    def _binary(self, other: object, op: int, boolean: bool = False, swap: bool = False) -> "Add":
        m = self._m
        if other.__class__ is Add:
            if other._m is not m:  # type: ignore[attr-defined]
                raise ValueError(_MIX)
            if swap:
                return _wrap(m, _apply(m._ptr, op, other._n, self._n), boolean)  # type: ignore
            return _wrap(m, _apply(m._ptr, op, self._n, other._n), boolean)  # type: ignore
        c = _number(other)
        if c is None:
            return NotImplemented
        p = m._ptr
        cn = _const(p, c)
        if cn is None:
            raise m._failure()
        _ref(cn)
        try:
            if swap:
                return _wrap(m, _apply(p, op, cn, self._n), boolean)
            return _wrap(m, _apply(p, op, self._n, cn), boolean)
        finally:
            _deref(p, cn)

    def __add__(self, other: "Add | float") -> "Add":
        return self._binary(other, PLUS)

    __radd__ = __add__

    def __sub__(self, other: "Add | float") -> "Add":
        return self._binary(other, MINUS)

    def __rsub__(self, other: float) -> "Add":
        return self._binary(other, MINUS, swap=True)

    def __mul__(self, other: "Add | float") -> "Add":
        return self._binary(other, TIMES, self._b and getattr(other, "_b", False))

    __rmul__ = __mul__

    def __truediv__(self, other: "Add | float") -> "Add":
        return self._binary(other, DIVIDE)

    def __rtruediv__(self, other: float) -> "Add":
        return self._binary(other, DIVIDE, swap=True)

    def __neg__(self) -> "Add":
        m = self._m
        return _wrap(m, lib.Cudd_addNegate(m._ptr, self._n))

    def max(self, other: "Add | float") -> "Add":
        """Pointwise maximum."""
        return self._checked(self._binary(other, MAXIMUM, self._b and getattr(other, "_b", False)))

    def min(self, other: "Add | float") -> "Add":
        """Pointwise minimum."""
        return self._checked(self._binary(other, MINIMUM, self._b and getattr(other, "_b", False)))

    @staticmethod
    def _checked(r: "Add") -> "Add":
        if r is NotImplemented:
            raise TypeError("expected an Add or a number")
        return r

    # ---- comparisons (0/1 results) ------------------------------------------------------

    def gt(self, other: "Add | float") -> "Add":
        """0/1 ADD of ``self > other``."""
        return self._checked(self._binary(other, GT, True))

    def lt(self, other: "Add | float") -> "Add":
        """0/1 ADD of ``self < other``."""
        return self._checked(self._binary(other, GT, True, swap=True))

    def ge(self, other: "Add | float") -> "Add":
        """0/1 ADD of ``self >= other`` (= not ``self < other``)."""
        return ~self.lt(other)

    def le(self, other: "Add | float") -> "Add":
        """0/1 ADD of ``self <= other``."""
        return ~self.gt(other)

    def eq(self, other: "Add | float") -> "Add":
        """0/1 ADD of ``self == other`` (exact)."""
        return self._checked(self._binary(other, XNOR, True))

    def ne(self, other: "Add | float") -> "Add":
        """0/1 ADD of ``self != other`` (exact)."""
        return ~self.eq(other)

    def threshold_ge(self, c: float) -> "Add":
        """0/1 ADD of ``self >= c``."""
        return self.ge(float(c))

    def threshold_gt(self, c: float) -> "Add":
        """0/1 ADD of ``self > c``."""
        return self.gt(float(c))

    def round_down(self, k: int) -> "Add":
        """Every value rounded down to a multiple of ``2**-k`` (+-inf kept).

        In binary floating point, by CUDD arithmetic only: ``a = x * 2**k`` (exact),
        the nearest integer ``r`` of ``a`` by adding and subtracting 1.5 * 2**52, then
        ``r - [r > a]``: exactly ``floor(a)`` for ``|a| < 2**51``, and never above
        ``a`` beyond (where the grid is finer than the doubles anyway). Merging values
        that differ below the grid is what makes an ADD smaller (value iteration's
        approximate sweeps, ``symbolic.iteration``).
        """
        s = float(2.0 ** k)
        a = self * s
        r = (a + _ROUND_MAGIC) - _ROUND_MAGIC
        r = r - r.gt(a)
        return r * (1.0 / s)

    # ---- boolean operations on 0/1 ADDs -------------------------------------------------

    # Results are flagged 0/1 only when both operands are known 0/1: the flag lets
    # ite/compose skip a normalisation, and Cudd_addIte is undefined on other ADDs.
    def __and__(self, other: "Add") -> "Add":
        return self._binary(other, TIMES, self._b and getattr(other, "_b", False))

    __rand__ = __and__

    def __or__(self, other: "Add") -> "Add":
        return self._binary(other, OR, self._b and getattr(other, "_b", False))

    __ror__ = __or__

    def __xor__(self, other: "Add") -> "Add":
        return self._binary(other, XOR, self._b and getattr(other, "_b", False))

    __rxor__ = __xor__

    def __invert__(self) -> "Add":
        """0/1 ADD of ``self == 0`` (logical not on a 0/1 ADD)."""
        m = self._m
        return _wrap(m, _cmpl(m._ptr, self._n), True)

    def and_not(self, other: "Add") -> "Add":
        """``self & ~other`` on 0/1 ADDs, in one apply (no negation of ``other`` is built)."""
        return self._checked(self._binary(other, GT, True))

    def implies(self, other: "Add") -> "Add":
        """``~self | other`` on 0/1 ADDs."""
        return (~self) | other

    def nonzero(self) -> "Add":
        """0/1 ADD of ``self != 0`` (the support set of a function)."""
        if self._b:
            return self
        return ~~self

    # ---- abstractions ---------------------------------------------------------------------

    def _abstract(self, fn, vs: VarSet, boolean: bool = False) -> "Add":
        m = self._m
        cube = m._cube_node(vs)
        try:
            return _wrap(m, fn(m._ptr, self._n, cube), boolean)
        finally:
            _deref(m._ptr, cube)

    def sum_abstract(self, vs: VarSet) -> "Add":
        """Sum over all assignments of ``vs`` (CUDD's Cudd_addExistAbstract)."""
        return self._abstract(lib.Cudd_addExistAbstract, vs)

    def product_abstract(self, vs: VarSet) -> "Add":
        """Product over all assignments of ``vs`` (Cudd_addUnivAbstract)."""
        return self._abstract(lib.Cudd_addUnivAbstract, vs, self._b)

    def and_abstract(self, vs: VarSet) -> "Add":
        """Universal quantification of ``vs`` on a 0/1 ADD."""
        return self._abstract(lib.Cudd_addUnivAbstract, vs, self._b)

    def or_abstract(self, vs: VarSet) -> "Add":
        """Existential quantification of ``vs`` on a 0/1 ADD (Cudd_addOrAbstract)."""
        return self._abstract(lib.Cudd_addOrAbstract, vs, self._b)

    def _extremum_abstract(self, vs: VarSet, op: int) -> "Add":
        # CUDD has no max/min abstraction: cofactor one variable at a time,
        # f := op(f|x=1, f|x=0), bottom-up in the current order.
        m = self._m
        p = m._ptr
        indices = m._indices(vs)
        indices.sort(key=m.level, reverse=True)
        pos, neg = m._literal_nodes(indices)
        f = self._n
        _ref(f)
        try:
            for i in indices:
                f1 = _cofactor(p, f, pos[i])
                if f1 is None:
                    raise m._failure()
                _ref(f1)
                f0 = _cofactor(p, f, neg[i])
                if f0 is None:
                    _deref(p, f1)
                    raise m._failure()
                _ref(f0)
                r = _apply(p, op, f1, f0)
                if r is not None:
                    # reference the result first: it may be f1 or f0 itself, and a node
                    # whose count drops to 0 loses its children's references (a later
                    # Cudd_Ref revives the node, not its children, nor CUDD's dead count)
                    _ref(r)
                _deref(p, f1)
                _deref(p, f0)
                if r is None:
                    raise m._failure()
                _deref(p, f)
                f = r
                if m._guard:
                    m._check_limits()
        except BaseException:
            _deref(p, f)
            raise
        a = _wrap(m, f, self._b)
        _deref(p, f)
        return a

    def max_abstract(self, vs: VarSet) -> "Add":
        """Maximum over all assignments of ``vs``."""
        return self._extremum_abstract(vs, MAXIMUM)

    def min_abstract(self, vs: VarSet) -> "Add":
        """Minimum over all assignments of ``vs``."""
        return self._extremum_abstract(vs, MINIMUM)

    def times_sum(self, other: "Add", vs: VarSet) -> "Add":
        """``(self * other).sum_abstract(vs)``: the matrix-vector product step."""
        return (self * other).sum_abstract(vs)

    def and_exists(self, other: "Add", vs: VarSet) -> "Add":
        """``(self & other).or_abstract(vs)``: the relational product of 0/1 ADDs."""
        return (self & other).or_abstract(vs)

    # ---- strategies -----------------------------------------------------------------------

    def representative(self, vs: VarSet) -> "Add":
        """Keep one satisfying assignment of ``vs`` per assignment of the other variables.

        ``self`` is read as the set ``self != 0``; the result is a 0/1 ADD below
        it that, for every assignment of the variables outside ``vs`` with some
        satisfying assignment of ``vs``, holds exactly the lexicographically
        smallest one (variables compared in the order given, 0 before 1).
        Computed symbolically with O(|vs|) DD operations: fixing the variables
        one by one, take ``x = 0`` wherever some completion with ``x = 0`` exists.
        """
        m = self._m
        order = m._indices(vs)
        g = self.nonzero()
        for k, i in enumerate(order):
            x = m.var(i)
            g0 = g.restrict({i: 0})
            g1 = g.restrict({i: 1})
            rest = order[k + 1:]
            some0 = g0.or_abstract(rest) if rest else g0
            g = m.ite(x, g1 & ~some0, g0)
        return g

    def argmax_representative(self, vs: VarSet) -> "Add":
        """0/1 ADD choosing, per assignment of the other variables, one maximising ``vs``.

        Only meaningful where ``self`` is finite or masked: mask illegal choices
        with ``-inf`` first (storm's convention); the choice is the
        lexicographically smallest among the maximisers.
        """
        return self.eq(self.max_abstract(vs)).representative(vs)

    def argmin_representative(self, vs: VarSet) -> "Add":
        """Like :meth:`argmax_representative` for the minimum (mask with ``+inf``)."""
        return self.eq(self.min_abstract(vs)).representative(vs)

    # ---- substitutions --------------------------------------------------------------------

    def restrict(self, assignment: "Mapping[int, int] | Add") -> "Add":
        """Cofactor by a partial assignment ``{variable index: 0 or 1}``, or by its 0/1 ADD
        (``Manager.assignment_add``), built once where the same cofactor recurs."""
        m = self._m
        if assignment.__class__ is Add:
            if assignment._m is not m:  # type: ignore[union-attr]
                raise ValueError("cannot combine ADDs of different managers")
            return _wrap(m, _cofactor(m._ptr, self._n, assignment._n), self._b)  # type: ignore[union-attr]
        if not assignment:
            return self
        cube = m._cube_node(list(assignment), [int(bool(v)) for v in assignment.values()])
        try:
            return _wrap(m, _cofactor(m._ptr, self._n, cube), self._b)
        finally:
            _deref(m._ptr, cube)

    def permute(self, mapping: Mapping[int, int]) -> "Add":
        """Rename variables: variable ``i`` becomes variable ``mapping[i]`` (others stay).

        The mapping should be injective on the support (e.g. current <-> next);
        a swap of two sets of variables is ``permute({x: y, y: x})`` or :meth:`swap`.
        """
        m = self._m
        m._ensure_vars(max([*mapping, *mapping.values()], default=-1) + 1)
        n = lib.Cudd_ReadSize(m._ptr)
        perm = (ctypes.c_int * n)(*range(n))
        for i, j in mapping.items():
            perm[i] = j
        return _wrap(m, lib.Cudd_addPermute(m._ptr, self._n, perm), self._b)

    def swap(self, xs: Iterable[int | "Add"], ys: Iterable[int | "Add"]) -> "Add":
        """Exchange variables ``xs[k]`` and ``ys[k]`` for every k."""
        m = self._m
        xi, yi = m._indices(xs), m._indices(ys)
        if len(xi) != len(yi):
            raise ValueError(f"swap needs two lists of equal length, got {len(xi)} and {len(yi)}")
        n = len(xi)
        pos, _ = m._literal_nodes(xi + yi, negative=False)
        xa = (ctypes.c_void_p * n)(*[pos[i] for i in xi])
        ya = (ctypes.c_void_p * n)(*[pos[i] for i in yi])
        return _wrap(m, lib.Cudd_addSwapVariables(m._ptr, self._n, xa, ya, n), self._b)

    def compose(self, substitution: Mapping[int, "Add"]) -> "Add":
        """Substitute 0/1 ADDs for variables, simultaneously: ``{index: g}``.

        A non-0/1 ``g`` is read as ``g != 0``.
        """
        m = self._m
        subs = {}
        for i, g in substitution.items():
            if g.__class__ is not Add:
                raise TypeError(f"compose: expected an Add for variable {i}, got {type(g).__name__}")
            if g._m is not m:
                raise ValueError(_MIX)
            subs[int(i)] = g.nonzero()
        if not subs:
            return self
        if len(subs) == 1:
            (i, g), = subs.items()
            m._ensure_vars(i + 1)
            return _wrap(m, lib.Cudd_addCompose(m._ptr, self._n, g._n, i), self._b)
        m._ensure_vars(max(subs) + 1)
        n = lib.Cudd_ReadSize(m._ptr)
        pos, _ = m._literal_nodes(range(n), negative=False)
        vector = (ctypes.c_void_p * n)(*[subs[i]._n if i in subs else pos[i] for i in range(n)])
        return _wrap(m, lib.Cudd_addVectorCompose(m._ptr, self._n, vector), self._b)

    # ---- inspection ---------------------------------------------------------------------

    def eval(self, assignment: Mapping[int, int]) -> float:
        """The value at an assignment (it must assign every variable on the path taken)."""
        n = self._n
        while not _is_const(n):
            i = _node_index(n)
            try:
                bit = assignment[i]
            except KeyError:
                raise ValueError(f"eval: variable {i} is not assigned") from None
            n = _then(n) if bit else _else(n)
        return _value(n)

    def node_count(self) -> int:
        """Number of nodes, constants included (Cudd_DagSize)."""
        return lib.Cudd_DagSize(self._n)

    def leaf_count(self) -> int:
        """Number of distinct constant nodes (Cudd_CountLeaves)."""
        return lib.Cudd_CountLeaves(self._n)

    def leaves(self) -> list[float]:
        """The distinct values, sorted (walks the DAG in Python: for modest ADDs)."""
        return sorted({v for _, v in self._nodes() if v is not None})

    def count_minterms(self, nvars: int) -> float:
        """Number of assignments of ``nvars`` variables where the value is non-zero."""
        return lib.Cudd_CountMinterm(self._m._ptr, self._n, int(nvars))

    def equal_sup_norm(self, other: "Add", tol: float) -> bool:
        """True iff ``|self - other| < tol`` at every assignment (strict, as CUDD's)."""
        m = self._m
        if other.__class__ is not Add:
            raise TypeError("equal_sup_norm expects an Add")
        if other._m is not m:
            raise ValueError(_MIX)
        return m._equal_sup_norm(self._n, other._n, float(tol))

    def support(self) -> tuple[int, ...]:
        """The indices of the variables the function depends on, sorted."""
        m = self._m
        arr = ctypes.POINTER(ctypes.c_int)()
        k = lib.Cudd_SupportIndices(m._ptr, self._n, ctypes.byref(arr))
        if k < 0:
            raise m._failure()
        try:
            return tuple(sorted(arr[j] for j in range(k)))
        finally:
            if k > 0:
                _libc_free(arr)

    def _nodes(self) -> Iterator[tuple[int, float | None]]:
        """(node, value or None) for every node of the DAG, each once."""
        seen = set()
        stack = [self._n]
        while stack:
            n = stack.pop()
            if n in seen:
                continue
            seen.add(n)
            if _is_const(n):
                yield n, _value(n)
            else:
                yield n, None
                stack.append(_then(n))
                stack.append(_else(n))

    def paths(self) -> Iterator[tuple[dict[int, int], float]]:
        """Every path to a leaf as (partial assignment, value); unassigned variables are free."""
        stack: list[tuple[int, dict[int, int]]] = [(self._n, {})]
        while stack:
            n, cube = stack.pop()
            if _is_const(n):
                yield cube, _value(n)
                continue
            i = _node_index(n)
            stack.append((_then(n), {**cube, i: 1}))
            stack.append((_else(n), {**cube, i: 0}))

    def items(self, vs: Iterable[int], skip_zero: bool = False) -> Iterator[tuple[dict[int, int], float]]:
        """Every full assignment of the variables ``vs`` with its value (small functions only).

        ``vs`` must include the support (ValueError otherwise).
        """
        order = list(vs)
        missing = set(self.support()) - set(order)
        if missing:
            raise ValueError(f"items: the support also has variables {sorted(missing)}")
        for cube, v in self.paths():
            if skip_zero and v == 0.0:
                continue
            free = [i for i in order if i not in cube]
            for k in range(1 << len(free)):
                a = dict(cube)
                for j, i in enumerate(free):
                    a[i] = (k >> j) & 1
                yield {i: a[i] for i in order}, v

    def to_dot(self, names: Mapping[int, str] | None = None, title: str = "f") -> str:
        """Graphviz text of the diagram (solid edge: variable = 1, dashed: 0)."""
        return self._m.to_dot({title: self}, names)


def _libc_free(ptr: object) -> None:
    # CUDD allocates with malloc (MMalloc), so the C library's free releases it.
    _LIBC.free(ptr)


_LIBC = ctypes.CDLL(None)
_LIBC.free.argtypes = [ctypes.c_void_p]
_LIBC.free.restype = None
