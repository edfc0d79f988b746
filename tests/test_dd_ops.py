"""Every ADD operation of symsg.dd equals brute force over all 2**n assignments.

Random ADDs over <= 8 variables come from random expression trees
(tests/dd_brute.py), built once with symsg.dd and once with numpy arrays.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from dd_brute import abstract, assignment, bits, boolean_functions, brute, build, close, functions, to_array

from symsg.dd import Manager


def manager() -> Manager:
    return Manager(cache_slots=1 << 12)


@given(functions())
def test_expression_trees_match_brute_force(nt):
    n, t = nt
    m = manager()
    assert close(to_array(build(m, t), n), brute(t, n))


@given(functions(), functions(), st.sampled_from(["+", "-", "*", "/", "max", "min", "gt", "ge", "lt", "le", "eq", "ne"]))
def test_binary_operations(nt1, nt2, op):
    (n1, t1), (n2, t2) = nt1, nt2
    n = max(n1, n2)
    m = manager()
    f, g = build(m, t1), build(m, t2)
    a, b = brute(t1, n), brute(t2, n)
    if op == "/":
        g, b = g * g + 1.0, b * b + 1.0
    result = {"+": lambda: f + g, "-": lambda: f - g, "*": lambda: f * g, "/": lambda: f / g,
              "max": lambda: f.max(g), "min": lambda: f.min(g), "gt": lambda: f.gt(g),
              "ge": lambda: f.ge(g), "lt": lambda: f.lt(g), "le": lambda: f.le(g),
              "eq": lambda: f.eq(g), "ne": lambda: f.ne(g)}[op]()
    with np.errstate(all="ignore"):
        expected = {"+": a + b, "-": a - b, "*": a * b, "/": np.where(a == 0, 0.0, a / b),
                    "max": np.maximum(a, b), "min": np.minimum(a, b), "gt": a > b, "ge": a >= b,
                    "lt": a < b, "le": a <= b, "eq": a == b, "ne": a != b}[op]
    assert close(to_array(result, n), np.asarray(expected, dtype=float))


@given(functions(), st.sampled_from([0.0, 0.5, 1.0, -1.0, 0.25, 2.0, 1e-3]))
def test_operations_with_floats_and_thresholds(nt, c):
    n, t = nt
    m = manager()
    f, a = build(m, t), brute(t, n)
    cases = [(f + c, a + c), (c + f, c + a), (f - c, a - c), (c - f, c - a), (f * c, a * c),
             (c * f, c * a), (f.max(c), np.maximum(a, c)), (f.min(c), np.minimum(a, c)),
             (f.threshold_ge(c), a >= c), (f.threshold_gt(c), a > c), (f.eq(c), a == c),
             (f.ne(c), a != c), (-f, -a)]
    if c != 0:
        cases += [(f / c, a / c), (c / (f * f + 1.0), c / (a * a + 1.0))]
    for got, want in cases:
        assert close(to_array(got, n), np.asarray(want, dtype=float))


@given(boolean_functions(), boolean_functions())
def test_boolean_operators_on_01_adds(nt1, nt2):
    (n1, t1), (n2, t2) = nt1, nt2
    n = max(n1, n2)
    m = manager()
    f, g = build(m, t1), build(m, t2)
    a, b = brute(t1, n) != 0, brute(t2, n) != 0
    for got, want in [(f & g, a & b), (f | g, a | b), (f ^ g, a ^ b), (~f, ~a),
                      (f.implies(g), ~a | b), (f.nonzero(), a)]:
        assert close(to_array(got, n), want.astype(float))


@given(functions(), functions(), functions())
def test_ite_with_any_condition(ntc, ntg, nth):
    n = max(ntc[0], ntg[0], nth[0])
    m = manager()
    c, g, h = (build(m, x[1]) for x in (ntc, ntg, nth))
    got = m.ite(c, g, h)
    want = np.where(brute(ntc[1], n) != 0, brute(ntg[1], n), brute(nth[1], n))
    assert close(to_array(got, n), want)
    assert close(to_array(m.ite(c.gt(0.5), g, h), n),
                 np.where(brute(ntc[1], n) > 0.5, brute(ntg[1], n), brute(nth[1], n)))
    # `&` of ADDs that are not 0/1 is their product; as a condition it means "!= 0"
    prod = brute(ntc[1], n) * brute(ntg[1], n)
    assert close(to_array(m.ite(c & g, 1.0, h), n), np.where(prod != 0, 1.0, brute(nth[1], n)))


def test_extremum_abstraction_returning_a_cofactor_keeps_reference_counts():
    # max over x5 (the bottom variable) of ite(x5, g, g - 1) is the cofactor g, new
    # nodes that only the abstraction referenced: dropping that reference before taking
    # the result's corrupted CUDD's counts (found by value iteration)
    m = manager()
    xs = m.vars(range(6))
    for op, other in (("max", -1.0), ("min", 1.0)):
        g = xs[0] * 0.5 + xs[1] * xs[2] * 0.25 + xs[3] * 0.125 + xs[4] * 0.0625
        f = m.ite(xs[5], g, g + other)
        del g
        m.collect_garbage()
        r = f.max_abstract([5]) if op == "max" else f.min_abstract([5])
        del f
        m.collect_garbage()
        assert m.consistent()
        assert r.eval({i: 1 for i in range(6)}) == 0.5 + 0.25 + 0.125 + 0.0625
        assert 5 not in r.support()


@given(functions(), st.data())
def test_abstractions_over_random_subsets(nt, data):
    n, t = nt
    vs = data.draw(st.lists(st.integers(0, n - 1), unique=True, max_size=n))
    as_adds = data.draw(st.booleans())
    m = manager()
    f, a = build(m, t), brute(t, n)
    arg = m.vars(vs) if as_adds else vs
    assert close(to_array(f.sum_abstract(arg), n), abstract(a, n, vs, np.sum))
    assert close(to_array(f.max_abstract(arg), n), abstract(a, n, vs, np.max))
    assert close(to_array(f.min_abstract(arg), n), abstract(a, n, vs, np.min))
    assert close(to_array(f.product_abstract(arg), n), abstract(a, n, vs, np.prod))
    cube = m.cube(vs)
    assert close(to_array(f.sum_abstract(cube), n), abstract(a, n, vs, np.sum))
    s, sa = f.gt(0.4), a > 0.4
    assert close(to_array(s.or_abstract(arg), n), abstract(sa, n, vs, np.any).astype(float))
    assert close(to_array(s.and_abstract(arg), n), abstract(sa, n, vs, np.all).astype(float))


@given(functions(), functions(), st.data())
def test_fused_products(nt1, nt2, data):
    n = max(nt1[0], nt2[0])
    vs = data.draw(st.lists(st.integers(0, n - 1), unique=True, max_size=n))
    m = manager()
    f, g = build(m, nt1[1]), build(m, nt2[1])
    a, b = brute(nt1[1], n), brute(nt2[1], n)
    assert close(to_array(f.times_sum(g, vs), n), abstract(a * b, n, vs, np.sum))
    s, r = f.gt(0), g.gt(0)
    want = abstract((a > 0) & (b > 0), n, vs, np.any).astype(float)
    assert close(to_array(s.and_exists(r, vs), n), want)


@given(functions(), st.data())
def test_restrict(nt, data):
    n, t = nt
    part = data.draw(st.dictionaries(st.integers(0, n - 1), st.integers(0, 1)))
    m = manager()
    f, a = build(m, t), brute(t, n)
    g = f.restrict(part)
    assert f.restrict(m.assignment_add(part)) == g     # the prebuilt cube: the same cofactor
    assert not set(g.support()) & set(part)
    want = np.array([a[sum(((part.get(i, (k >> i) & 1)) << i) for i in range(n))] for k in range(1 << n)])
    assert close(to_array(g, n), want)


@given(functions(), st.data())
def test_permute_and_round_trip(nt, data):
    n, t = nt
    perm = data.draw(st.permutations(list(range(n))))
    mapping = dict(enumerate(perm))
    m = manager()
    f, a = build(m, t), brute(t, n)
    g = f.permute(mapping)
    # variable i of f is variable perm[i] of g: g(x) = f(y) with y_i = x_perm[i]
    want = np.array([a[sum((((k >> perm[i]) & 1) << i) for i in range(n))] for k in range(1 << n)])
    assert close(to_array(g, n), want)
    inverse = {j: i for i, j in mapping.items()}
    assert g.permute(inverse) == f


@given(functions(min_vars=2), st.data())
def test_swap(nt, data):
    n, t = nt
    vs = data.draw(st.permutations(list(range(n))))
    k = data.draw(st.integers(1, n // 2))
    xs, ys = vs[:k], vs[k:2 * k]
    m = manager()
    f, a = build(m, t), brute(t, n)
    g = f.swap(xs, ys)
    tau = list(range(n))
    for x, y in zip(xs, ys):
        tau[x], tau[y] = y, x
    want = np.array([a[sum((((j >> tau[i]) & 1) << i) for i in range(n))] for j in range(1 << n)])
    assert close(to_array(g, n), want)
    assert g.swap(xs, ys) == f
    assert f.permute({**dict(zip(xs, ys)), **dict(zip(ys, xs))}) == g


@given(functions(), st.data())
def test_compose_is_simultaneous_substitution(nt, data):
    n, t = nt
    targets = data.draw(st.lists(st.integers(0, n - 1), unique=True, min_size=1, max_size=3))
    m = manager()
    f, a = build(m, t), brute(t, n)
    subs_trees = {i: data.draw(functions(max_vars=n, min_vars=n))[1] for i in targets}
    subs = {i: build(m, st_) for i, st_ in subs_trees.items()}
    vals = {i: brute(st_, n) != 0 for i, st_ in subs_trees.items()}
    g = f.compose(subs)
    want = []
    for k in range(1 << n):
        x = [(k >> i) & 1 for i in range(n)]
        y = [int(vals[i][k]) if i in vals else x[i] for i in range(n)]
        want.append(a[sum(b << i for i, b in enumerate(y))])
    assert close(to_array(g, n), np.array(want))


def node_count_brute(a: np.ndarray, n: int) -> int:
    """Nodes of the reduced ordered diagram in the order 0, 1, ..., n-1, leaves included."""
    count = len(set(a.tolist()))
    for level in range(n):
        # cofactors after fixing variables 0..level-1, as functions of the rest
        cofs = {tuple(a[j::1 << level].tolist()) for j in range(1 << level)}
        for c in cofs:
            if c[0::2] != c[1::2]:  # depends on variable `level` (now bit 0 of the rest)
                count += 1
    return count


@given(functions())
def test_inspection(nt):
    n, t = nt
    m = manager()
    f, a = build(m, t), brute(t, n)
    assert f.node_count() == node_count_brute(a, n)
    assert f.leaves() == sorted(set(a.tolist()))
    assert f.leaf_count() == len(set(a.tolist()))
    assert f.count_minterms(n) == np.count_nonzero(a)
    assert f.count_minterms(n + 2) == 4 * np.count_nonzero(a)
    depends = [i for i in range(n) if not np.array_equal(a, abstract(a, n, [i], np.max))
               or not np.array_equal(a, abstract(a, n, [i], np.min))]
    assert list(f.support()) == depends
    items = list(f.items(range(n)))
    assert len(items) == 1 << n
    for asg, v in items:
        assert a[sum(b << i for i, b in asg.items())] == v
    if f.is_constant:
        assert f.value == a[0]


@given(functions(), functions(), st.sampled_from([1e-12, 1e-6, 1e-3, 0.1, 0.5, 1.0, 2.0]))
def test_equal_sup_norm(nt1, nt2, tol):
    n = max(nt1[0], nt2[0])
    m = manager()
    f, g = build(m, nt1[1]), build(m, nt2[1])
    a, b = brute(nt1[1], n), brute(nt2[1], n)
    assert f.equal_sup_norm(g, 10.0) == bool(np.max(np.abs(a - b)) < 10.0)
    # a looser tolerance first must not leave stale successes for a stricter one
    assert f.equal_sup_norm(g, tol) == bool(np.max(np.abs(a - b)) < tol)
    h = f + 1e-4
    assert h.equal_sup_norm(f, 1e-3) and not h.equal_sup_norm(f, 1e-5)


def representative_ok(r: np.ndarray, s: np.ndarray, n: int, actions: list[int]) -> bool:
    """r keeps, per assignment of the other variables, exactly the lexmin action assignment of s."""
    others = [i for i in range(n) if i not in actions]
    b = bits(n)
    for state in range(1 << len(others)):
        rows = [k for k in range(1 << n)
                if all(b[i, k] == (state >> j) & 1 for j, i in enumerate(others))]
        chosen = [k for k in rows if r[k] != 0]
        allowed = [k for k in rows if s[k] != 0]
        if not allowed:
            if chosen:
                return False
            continue
        lexmin = min(allowed, key=lambda k: tuple(b[i, k] for i in actions))
        if chosen != [lexmin] or r[lexmin] != 1.0:
            return False
    return True


@given(boolean_functions(), st.data())
def test_representative_picks_one_assignment_in_the_set(nt, data):
    n, t = nt
    actions = data.draw(st.lists(st.integers(0, n - 1), unique=True, min_size=1, max_size=n))
    m = manager()
    s, a = build(m, t), brute(t, n)
    r = s.representative(actions)
    assert representative_ok(to_array(r, n), a, n, actions)


@given(functions(), st.data())
def test_argmax_and_argmin_representatives(nt, data):
    n, t = nt
    actions = data.draw(st.lists(st.integers(0, n - 1), unique=True, min_size=1, max_size=n))
    m = manager()
    f, a = build(m, t), brute(t, n)
    best_max = (a == abstract(a, n, actions, np.max)).astype(float)
    best_min = (a == abstract(a, n, actions, np.min)).astype(float)
    assert representative_ok(to_array(f.argmax_representative(actions), n), best_max, n, actions)
    assert representative_ok(to_array(f.argmin_representative(actions), n), best_min, n, actions)


@given(st.integers(1, 4), st.data())
def test_variable_groups(nbits, data):
    m = manager()
    g = m.add_group("x", nbits)
    h = m.add_group("y", 2, primed=False)
    n = m.num_vars
    v = data.draw(st.integers(0, (1 << nbits) - 1))
    bound = data.draw(st.integers(0, 1 << nbits))
    values = []
    for k in range(1 << n):
        asg = assignment(k, n)
        values.append((g.decode(asg), g.decode(asg, primed=True), h.decode(asg)))
    vals = np.array(values)
    assert close(to_array(g.eq(v), n), (vals[:, 0] == v).astype(float))
    assert close(to_array(g.eq(v, primed=True), n), (vals[:, 1] == v).astype(float))
    assert close(to_array(g.value(), n), vals[:, 0].astype(float))
    assert close(to_array(h.value(), n), vals[:, 2].astype(float))
    assert close(to_array(g.in_range(bound), n), (vals[:, 0] < bound).astype(float))
    assert g.to_next(g.eq(v)) == g.eq(v, primed=True)
    assert g.to_cur(g.eq(v, primed=True)) == g.eq(v)
    assert g.eq(v).restrict(g.assignment(v)) == m.true
    # interleaved: x0 x0' x1 x1' ...
    assert [m.level(i) for i in g.cur] == [m.level(j) - 1 for j in g.next]


def test_dot_export_has_every_node():
    m = manager()
    f = m.ite(m.var(0), 0.3, m.var(1) * 2.0) + m.var(2)
    text = f.to_dot(names={0: "a", 1: "b"})
    assert text.startswith("digraph")
    labels = [line for line in text.splitlines() if "label=" in line and "shape=plaintext" not in line]
    assert len(labels) == f.node_count()
    assert text.count("->") == 1 + 2 * (f.node_count() - f.leaf_count())


@given(functions(), st.integers(-3, 40), st.sampled_from([1.0, 1 / 3, 1e-7, 123.456, -0.7]))
def test_round_down_is_floor_on_the_binary_grid(nt, k, scale):
    n, t = nt
    m = manager()
    f = build(m, t) * scale
    a = brute(t, n) * scale
    with np.errstate(all="ignore"):
        grid = 2.0 ** k
        expected = np.where(np.isfinite(a), np.floor(a * grid) / grid, a)
    got = to_array(f.round_down(k), n)
    assert np.array_equal(got, expected, equal_nan=True)     # exactly, not within a tolerance
    assert np.all((got <= a) | np.isnan(a))
    # values on the grid stay, and a coarser grid keeps fewer or as many leaves
    assert f.round_down(k).round_down(k) == f.round_down(k)
    assert f.round_down(k).leaf_count() <= f.leaf_count()
