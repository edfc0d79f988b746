"""Merging groups with disjoint guards (``transitions.merge_exclusive``) and absorbing
actions that leave a variable unchanged into the groups that set it
(``transitions.absorb_unchanged``) change nothing observable: counts, qualitative sets
and values are those of one group per distinct effect (``merge=False``).

Random games rarely have two groups of one shape with disjoint guards, so the
property is also checked on pick-and-place, where ``place o at l`` for every l
merge into one group per object and player; the merged group's substitution is
compared state by state with its members' on random sets.
"""

from __future__ import annotations

import dataclasses
import random

import pytest
from hypothesis import given
from hypothesis import strategies as st

from scaling import pickplace_game
from games import wide_games

from symsg.model import ir
from symsg.symbolic import engine, qualitative, reach
from symsg.symbolic.transitions import build_groups


def _summary(game, merge: bool, sound: bool = False) -> dict:
    """``sound``: certified values, where plain iteration's stopping point depends on the
    sweep schedule, which merging changes (batches are formed from the groups)."""
    ctx, _ = engine.build(game, merge=merge)
    n = len(ctx.enc.state_bits) + len(ctx.enc.qbits)
    target = ctx.reach & ctx.accepting
    out = dict(reach.counts(ctx), groups=len(ctx.groups))
    for p in (0, 1):
        a, _ = qualitative.attractor(ctx, ctx.guards, p, target)
        y = qualitative.almost_sure(ctx, ctx.guards, p, target, start=a)[0]
        out[f"attr{p}"] = a.count_minterms(n)
        out[f"as{p}"] = y.count_minterms(n)
        out[f"attr{p}_has_initial"] = (a & ctx.initial) != ctx.enc.zero
    for obj in ("pmax", "pmin", "rmin"):
        res = engine.solve(game, obj, merge=merge, sound=sound, check_strategy=True)
        out[obj] = res.value
        out[obj + "_strategy"] = res.stats["strategy_value"]
    return out


def _same(a: dict, b: dict) -> None:
    for k in a:
        if k == "groups":
            continue
        # values are iterated to epsilon = 1e-6, and the strategy picks among the choices
        # optimal within that tolerance by group index, which merging renumbers
        tol = 1e-5 if k.startswith(("pmax", "pmin", "rmin")) else 0
        assert a[k] == pytest.approx(b[k], abs=tol), k


@given(wide_games())
def test_merging_changes_nothing_on_random_games(game):
    merged, plain = _summary(game, True), _summary(game, False)
    assert merged["groups"] <= plain["groups"]
    _same(merged, plain)


@st.composite
def games_with_a_noop(draw):
    """A random game plus PDDL's wait/move pattern built from one of its actions ``a`` and a
    variable ``x``: "set_c" (``a`` with ``x := c`` in every outcome, enabled where ``x !=
    c``) for every value c, and "stay" (``a`` without its assignments to ``x``), which
    absorb_unchanged moves into the "set_c" groups."""
    game = draw(wide_games())
    candidates = [v for v in range(len(game.variables))
                  if v != game.turn_var and game.variables[v].size > 1]
    if not game.actions or not candidates:
        return game, None
    a = draw(st.sampled_from(game.actions))
    x = draw(st.sampled_from(candidates))
    base = tuple(ir.Outcome(o.prob, tuple(s for s in o.assigns if s.var != x))
                 for o in a.outcomes)
    extra = [ir.Action("stay", a.player, a.guard, base, cost=a.cost, schema="stay")]
    for c in range(game.variables[x].size):
        outs = tuple(ir.Outcome(o.prob, o.assigns + (ir.Assign(x, c),)) for o in base)
        extra.append(ir.Action(f"set{c}", a.player, ir.conj(a.guard, ir.Not(ir.Eq(x, c))),
                               outs, cost=a.cost, schema="set"))
    game = dataclasses.replace(game, actions=game.actions + tuple(extra))
    return game, len(game.actions) - len(extra)


@given(games_with_a_noop())
def test_absorbing_noops_changes_nothing_on_random_games(case):
    game, stay = case
    merged, plain = _summary(game, True), _summary(game, False)
    _same(merged, plain)
    if stay is not None:
        ctx, _ = engine.build(game)
        parts = [(i, c) for g in ctx.groups for i, c in g.parts if i == stay]
        # absorbed (no group of its own, a part in several) unless its guard is empty
        if ctx.enc.expr(game.actions[stay].guard) != ctx.enc.zero:
            assert parts and all(c != ir.TRUE for _, c in parts)


@pytest.mark.parametrize("scenario", ["1to1", pytest.param("prob", marks=pytest.mark.slow),
                                      pytest.param("lost", marks=pytest.mark.slow)])
def test_merging_changes_nothing_on_pickplace(scenario):
    game = pickplace_game(3, 6, scenario)
    sound = scenario == "lost"
    merged, plain = _summary(game, True, sound), _summary(game, False, sound)
    # place o at l (3 objects x 3 locations, both players) becomes one group per object/player
    assert merged["groups"] < plain["groups"]
    _same(merged, plain)


def test_merged_substitution_equals_members():
    """pre(u) of a merged group == its members' pre(u), each on its own guard."""
    game = pickplace_game(3, 6, "prob")
    ctx, _ = engine.build(game)
    enc = ctx.enc
    plain = build_groups(enc, game, merge=False)
    assert len(ctx.groups) < len(plain)
    members_of = {g.index: [h for h in plain if not h.deadlock and set(h.actions) <= set(g.actions)]
                  for g in ctx.groups if not g.deadlock}
    merged = [g for g in ctx.groups if not g.deadlock and len(members_of[g.index]) > 1]
    assert merged
    rnd = random.Random(7)
    bits = enc.state_bits
    for _ in range(5):
        # a random set: a conjunction of random literals over a few state bits, or-ed
        u = enc.zero
        for _ in range(4):
            lit = enc.one
            for b in rnd.sample(bits, 4):
                v = ctx.m.var(b)
                lit = lit & (v if rnd.random() < 0.5 else ~v)
            u = u | lit
        for g in merged:
            ms = members_of[g.index]
            assert (g.guard & g.some(u)) == disjoin_members(enc, ms, lambda h: h.guard & h.some(u))
            assert (g.guard & g.all(u)) == disjoin_members(enc, ms, lambda h: h.guard & h.all(u))
            assert (g.expect(u * 1.0) * g.guard) == sum_members(enc, ms, u)
            # values that are not 0/1, constant below the members' conditions: "|" would
            # drop them (Cudd_addOr(0.5, 0) is 0)
            consts = [ctx.m.const(c) for c in (0.5, 0.3, 0.7)]
            for vals in [u * 0.5 + 0.25, u * 0.1, ~u * 0.3] + consts:
                assert (g.expect(vals) * g.guard).equal_sup_norm(
                    sum_values(enc, ms, vals), 1e-12)


def sum_values(enc, ms, v):
    out = enc.zero
    for h in ms:
        out = out + h.expect(v) * h.guard
    return out


def disjoin_members(enc, ms, f):
    out = enc.zero
    for h in ms:
        out = out | f(h)
    return out


def sum_members(enc, ms, u):
    out = enc.zero
    for h in ms:
        out = out + h.expect(u * 1.0) * h.guard
    return out
