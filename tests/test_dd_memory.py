"""Memory safety and resource limits of symsg.dd: reference counting, several
managers, the memory/node/time limits, reordering, and a clean interpreter exit."""

from __future__ import annotations

import gc
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from dd_brute import to_array

from symsg.dd import Manager, _cudd
from symsg.errors import MemoryLimit, ResourceLimit, TimeLimit


def run_python(code: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout)


def test_build_and_drop_100k_adds_returns_to_baseline():
    m = Manager()
    xs = m.vars(range(12))
    baseline = m.live_nodes()
    for k in range(100_000):
        i = k % 10
        f = (xs[i] * (0.5 + k % 7) + xs[i + 1]).max(xs[i + 2])
        g = f.gt(0.3) | ~xs[i]
        del f, g
    assert m.live_nodes() == baseline
    m.collect_garbage()
    assert m.live_nodes() == baseline


def test_live_nodes_count_what_is_held():
    m = Manager()
    xs = m.vars(range(20))
    baseline = m.live_nodes()
    # a linear function with distinct weights: its ADD is a full binary tree over 8 variables
    f = sum((xs[i] * float(3 ** i) for i in range(8)), m.const(0.0))
    assert m.live_nodes() - baseline >= f.node_count() - 3  # (0, 1 and x7's node may be shared)
    del f
    assert m.live_nodes() == baseline


def test_two_managers_side_by_side_and_mixing_raises():
    m1, m2 = Manager(), Manager()
    f1 = m1.var(0) + m1.var(1) * 2.0
    f2 = m2.var(1) * 3.0 - m2.var(0)
    assert to_array(f1, 2).tolist() == [0.0, 1.0, 2.0, 3.0]
    assert to_array(f2, 2).tolist() == [0.0, -1.0, 3.0, 2.0]
    for bad in (lambda: f1 + f2, lambda: f1 == f2, lambda: f1.max(f2), lambda: m1.ite(f2, f1, f1),
                lambda: f1.sum_abstract([m2.var(0)]), lambda: f1.compose({0: m2.var(1)}),
                lambda: f1.equal_sup_norm(f2, 1e-9), lambda: f1 & f2, lambda: m1.node_count([f2])):
        with pytest.raises(ValueError):
            bad()
    del m1  # f1 keeps its manager alive
    assert (f1 * 2.0).eval({0: 1, 1: 1}) == 6.0


def test_mixing_with_non_adds_is_a_type_error():
    m = Manager()
    with pytest.raises(TypeError):
        m.var(0) + "x"
    with pytest.raises(TypeError):
        bool(m.var(0))
    assert (m.var(0) == 3) is False


def test_memory_limit_raises_and_the_manager_survives():
    # In a subprocess: if CUDD misbehaved under the limit, this test must fail, not crash pytest.
    proc = run_python("""
        import math
        from symsg.dd import Manager
        from symsg.errors import MemoryLimit
        m = Manager(max_memory=48 << 20)
        xs = m.vars(range(40))
        f = m.const(0.0)
        try:
            # distinct weights: the ADD of sum w_i x_i has 2^k leaves after k variables
            for i in range(40):
                f = f + xs[i] * math.sqrt(2 + i)
        except MemoryLimit as exc:
            print("limit", exc)
        else:
            print("no limit")
        del f
        m.set_max_memory(None)  # CUDD keeps its memory for reuse: lift the limit to go on
        g = (xs[0] + xs[1]).sum_abstract([xs[0], xs[1]])
        print("after", g.value, m.stats()["live_nodes"] < 200)
    """)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("limit decision-diagram memory limit reached"), proc.stdout
    assert lines[1] == "after 4.0 True"


def test_cudd_hard_memory_limit_inside_one_set_operation():
    # One permute that would build 2^24 nodes: CUDD's own limit stops it mid-operation.
    proc = run_python("""
        from symsg.dd import Manager
        from symsg.errors import MemoryLimit
        m = Manager()
        m.set_max_memory(16 << 20, hard=40 << 20)
        n = 24
        f = m.true
        for k in range(n):  # x_k == y_k, interleaved: small
            f = f & m.var(2 * k).eq(m.var(2 * k + 1))
        try:  # all x before all y: exponential
            f.permute({**{2 * k: k for k in range(n)}, **{2 * k + 1: n + k for k in range(n)}})
            print("no limit")
        except MemoryLimit as exc:
            print("limit", exc)
        m.set_max_memory(None)
        print("after", (m.var(0) | m.var(1)).count_minterms(2), f.count_minterms(2 * n) == 2 ** n)
    """)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("limit decision-diagram memory limit reached"), proc.stdout
    assert lines[1] == "after 3.0 True"


def test_node_limit_raises_memory_limit_without_leaking():
    m = Manager(max_nodes=20_000)
    xs = m.vars(range(30))
    baseline = m.live_nodes()
    f = m.const(0.0)
    with pytest.raises(MemoryLimit):
        for i in range(30):
            f = f + xs[i] * float(3 ** i)
    del f
    assert m.live_nodes() == baseline
    assert (xs[0] + 1.0).eval({0: 1}) == 2.0


def test_time_limit_raises_time_limit():
    m = Manager(max_memory=256 << 20)  # a safety net: fail, not swap, if the time limit were ignored
    xs = m.vars(range(40))
    f = m.const(0.0)
    m.set_time_limit(0.05)
    with pytest.raises(TimeLimit) as info:
        for i in range(40):
            f = f + xs[i] * float(3 ** i)
    assert isinstance(info.value, ResourceLimit)
    m.set_time_limit(None)
    del f
    assert (xs[0] * 2.0).eval({0: 1}) == 2.0


def test_reordering_keeps_functions_and_groups():
    m = Manager()
    a = m.add_group("a", 3)
    b = m.add_group("b", 3)
    n = m.num_vars
    # a function that wants a and b interleaved: sum over bits of (a_k xor b_k)
    f = sum(((m.var(a.cur[k]) ^ m.var(b.cur[k])) * float(k + 1) for k in range(3)), m.const(0.0))
    before = to_array(f, n)
    m.reorder("sift")
    assert np.array_equal(to_array(f, n), before)
    for g in (a, b):  # each x/x' pair stays adjacent, and each group contiguous
        for c, p in zip(g.cur, g.next):
            assert abs(m.level(c) - m.level(p)) == 1
        levels = sorted(m.level(i) for i in g.cur + g.next)
        assert levels == list(range(levels[0], levels[0] + 6))
    assert sorted(m.order()) == list(range(n))
    m2 = Manager()
    xs = m2.vars(range(4))
    h = xs[0] * 1.0 + xs[3] * 2.0
    val = to_array(h, 4)
    m2.set_order([3, 2, 1, 0])
    assert m2.order() == [3, 2, 1, 0]
    assert np.array_equal(to_array(h, 4), val)


def test_stats_report_nodes_and_memory():
    m = Manager()
    f = sum((m.var(i) * float(i + 1) for i in range(10)), m.const(0.0))
    s = m.stats()
    for key in ("live_nodes", "peak_nodes", "peak_live_nodes", "memory_bytes", "vars",
                "garbage_collections", "reorderings"):
        assert key in s
    assert s["live_nodes"] >= f.node_count()
    assert s["peak_live_nodes"] >= s["live_nodes"] - 2
    assert s["memory_bytes"] > 0
    assert m.node_count([f, f]) == f.node_count()
    g = m.var(20) * 1000.5
    assert m.node_count([f, g]) == f.node_count() + g.node_count() - 1  # they share the leaf 0


def test_missing_symbols_raise_import_error_naming_dd(monkeypatch):
    class Empty:
        pass
    monkeypatch.setattr(_cudd, "lib", Empty())
    with pytest.raises(ImportError, match=r"dd==0\.6\.0"):
        _cudd._load()


def test_interpreter_exit_is_clean():
    proc = run_python("""
        from symsg.dd import Manager
        m = Manager()
        keep = [m.var(i) * 0.5 + m.var(i + 1) for i in range(50)]
        class Holder:
            pass
        h = Holder(); h.self = h; h.f = keep[0]; h.m = Manager(); h.g = h.m.var(3)
        other = Manager(); cyc = [other.var(0)]; cyc.append(cyc)
        print("ok")
    """)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "ok\n"
    assert proc.stderr == ""


def test_manager_dies_after_its_last_node():
    m = Manager()
    f = m.var(0) + 1.0
    del m
    gc.collect()
    assert f.manager.live_nodes() > 0
    assert (f * 2.0).eval({0: 0}) == 2.0
