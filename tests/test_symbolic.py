"""The symbolic engine against a brute-force evaluator written here from the IR docstring.

The brute force enumerates product states with the IR's rules (first
assignment whose condition holds wins, outcomes to the same successor merged,
deadlocks as self-loops, automaton reading every visited state's label) and
solves with plain Python fixpoints and long value iteration. Random small
games come from hypothesis; every variable order is exercised.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from symsg.model import ir
from symsg import auto
from symsg.explicit import solve as explicit_solve
from symsg.symbolic import ORDERS, model_stats, solve

# ---------------------------------------------------------------- brute force


def successor(game, state, outcome):
    new = list(state)
    done = set()
    for asg in outcome.assigns:
        if asg.var in done:
            continue
        if ir.evaluate(asg.cond, state):
            new[asg.var] = asg.value
            done.add(asg.var)
    return tuple(new)


def choices_of(game, state):
    """[(action index or -1, cost, {succ: prob})] for one game state."""
    out = []
    for k, a in enumerate(game.actions):
        if ir.evaluate(a.guard, state):
            dist = {}
            for o in a.outcomes:
                s2 = successor(game, state, o)
                dist[s2] = dist.get(s2, 0.0) + o.prob
            out.append((k, a.cost, dist))
    if not out:
        out.append((-1, 0.0, {state: 1.0}))
    return out


def brute(game):
    aut = game.automaton
    s0 = tuple(game.initial)
    states, seen, stack = [], {s0}, [s0]
    while stack:
        s = stack.pop()
        states.append(s)
        for _, _, d in choices_of(game, s):
            for s2 in d:
                if s2 not in seen:
                    seen.add(s2)
                    stack.append(s2)
    ch = {s: choices_of(game, s) for s in states}
    counts = {"states": len(states), "choices": sum(len(c) for c in ch.values()),
              "transitions": sum(len(d) for c in ch.values() for _, _, d in c),
              "deadlocks": sum(1 for c in ch.values() if c[0][0] == -1)}
    p0 = (s0, aut.step(aut.initial, s0))
    prod, seen, stack = {}, {p0}, [p0]
    while stack:
        s, q = stack.pop()
        lst = []
        for k, cost, d in ch[s]:
            pd = {}
            for s2, p in d.items():
                key = (s2, aut.step(q, s2))
                pd[key] = pd.get(key, 0.0) + p
                if key not in seen:
                    seen.add(key)
                    stack.append(key)
            lst.append((k, cost, pd))
        prod[(s, q)] = lst
    counts["product_states"] = len(prod)
    return counts, prod, p0


def owner(game, ps):
    return ps[0][game.turn_var]


def attractor(game, prod, target, player):
    x = set(target)
    while True:
        new = set(x)
        for ps, lst in prod.items():
            if ps in x:
                continue
            hits = [any(t in x for t in d) for _, _, d in lst]
            if (any(hits) if owner(game, ps) == player else all(hits)):
                new.add(ps)
        if new == x:
            return x
        x = new


def almost_sure(game, prod, target, player):
    y = set(prod)
    while True:
        x = set(target)
        while True:
            new = set(x)
            for ps, lst in prod.items():
                if ps in x or ps not in y:
                    continue
                good = [all(t in y for t in d) and any(t in x for t in d) for _, _, d in lst]
                if (any(good) if owner(game, ps) == player else all(good)):
                    new.add(ps)
            if new == x:
                break
            x = new
        if x == y:
            return y
        y = x


ROLES = {"pmax": (0, 0, False), "pmin": (1, 1, False), "rmin": (1, 0, True), "rmax": (0, 1, True)}


def values(game, prod, objective, fixed=None, iters=20000, player=0):
    """Values of every product state; ``fixed``: {product state: action index} for
    ``player`` (the robot by default)."""
    maxer, reacher, reward = ROLES[objective]
    if fixed is not None:
        prod = {ps: [c for c in lst if owner(game, ps) != player or c[0] == fixed.get(ps, c[0])]
                for ps, lst in prod.items()}
    target = {ps for ps in prod if ps[1] in game.automaton.accepting}
    attr = attractor(game, prod, target, reacher)
    fin = almost_sure(game, prod, target, reacher)
    if not reward:
        v = {ps: 1.0 if ps in fin else 0.0 for ps in prod}
        maybe = [ps for ps in prod if ps in attr and ps not in fin]
    else:
        # from above (BIG >= every finite value here): a play that never accepts costs
        # +inf, so a zero-cost cycle is not free and the least fixpoint, which iteration
        # from 0 approaches, can be below the value; min(v, B(v)) from above converges
        # to it (it stays between the value and the cost of an optimal proper strategy)
        v = {ps: (0.0 if ps in target else BIG) if ps in fin else math.inf for ps in prod}
        maybe = [ps for ps in fin if ps not in target]
    for _ in range(iters):
        diff = 0.0
        for ps in maybe:
            qs = []
            for _, cost, d in prod[ps]:
                if reward and owner(game, ps) == reacher and not all(t in fin for t in d):
                    continue
                qs.append((cost if reward else 0.0) + sum(p * v[t] for t, p in d.items()))
            new = max(qs) if owner(game, ps) == maxer else min(qs)
            if reward:
                new = min(new, v[ps])
            diff = max(diff, abs(new - v[ps]) / max(1.0, abs(new)))
            v[ps] = new
        if diff < 1e-13:
            break
    if reward:
        assert all(v[ps] < BIG / 10 for ps in maybe), "reference: BIG too small"
    return v


BIG = 1e6


# ---------------------------------------------------------------- random games

@st.composite
def games(draw, costs=st.integers(0, 3)):
    nvars = draw(st.integers(1, 3))
    sizes = [draw(st.integers(1, 5)) for _ in range(nvars)]
    variables = [ir.Variable("turn", ("robot", "human"), "turn")]
    variables += [ir.Variable(f"v{i}", tuple(f"a{j}" for j in range(k)), "group")
                  for i, k in enumerate(sizes)]
    n = len(variables)

    def literal():
        var = draw(st.integers(1, n - 1))
        lit = ir.Eq(var, draw(st.integers(0, variables[var].size - 1)))
        return lit if draw(st.booleans()) else ir.Not(lit)

    def cond():
        k = draw(st.integers(0, 2))
        return ir.conj(*[literal() for _ in range(k)])

    actions = []
    for k in range(draw(st.integers(1, 9))):
        player = draw(st.integers(0, 1))
        guard = ir.conj(ir.Eq(0, player), cond())
        nout = draw(st.sampled_from([1, 2, 2, 3]))
        weights = [draw(st.integers(1, 4)) for _ in range(nout)]
        outs = []
        for w in weights:
            assigns = [ir.Assign(0, 1 - player)] if draw(st.integers(0, 3)) else []
            for _ in range(draw(st.integers(0, 2))):
                var = draw(st.integers(1, n - 1))
                c = cond() if draw(st.booleans()) else ir.TRUE
                assigns.append(ir.Assign(var, draw(st.integers(0, variables[var].size - 1)), c))
            outs.append(ir.Outcome(w / sum(weights), tuple(assigns)))
        actions.append(ir.Action(f"a{k}", player, guard, tuple(outs),
                                 cost=float(draw(costs)), schema="s"))
    nq = draw(st.integers(2, 3))
    trans = []
    for q in range(nq - 1):
        e = literal() if draw(st.booleans()) else cond()
        d1, d2 = draw(st.integers(0, nq - 1)), draw(st.integers(0, nq - 1))
        trans += [(q, d1, e), (q, d2, ir.neg(e))]
    trans.append((nq - 1, nq - 1, ir.TRUE))     # accepting, absorbing (co-safe)
    acc = frozenset({nq - 1})
    aut = ir.Automaton(nq, 0, acc, tuple(trans))
    init = tuple([0] + [draw(st.integers(0, k - 1)) for k in sizes])
    return ir.Game(tuple(variables), init, 0, tuple(actions), aut)


def close(a, b, tol=1e-6):
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= tol * max(1.0, abs(b))   # relative above 1 (test_hybrid.close)


SETTINGS = dict(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@settings(**SETTINGS)
@given(games(), st.sampled_from(ORDERS))
def test_counts_equal_brute_force(game, order):
    counts, _, _ = brute(game)
    stats = model_stats(game, order=order)
    assert {k: stats[k] for k in counts} == counts


@settings(**SETTINGS)
@given(games(), st.sampled_from(sorted(ROLES)), st.sampled_from(ORDERS))
def test_values_and_strategy_equal_brute_force(game, objective, order):
    _, prod, p0 = brute(game)
    expected = values(game, prod, objective)[p0]
    res = solve(game, objective, epsilon=1e-9, order=order, check_strategy=True)
    assert close(res.value, expected, 1e-6), (res.value, expected)
    # the robot's strategy attains the value against the best human reply
    fixed = {ps: _action_index(game, res, ps) for ps in prod if owner(game, ps) == 0}
    got = values(game, prod, objective, fixed=fixed)[p0]
    assert close(got, expected, 1e-6), (got, expected)
    assert close(res.stats["strategy_value"], expected, 1e-6)


@settings(**SETTINGS)
@given(games(), st.sampled_from(["rmin", "rmax"]), st.sampled_from(ORDERS))
def test_spoiling_strategy_attains_infinity(game, objective, order):
    """Outside the reacher's Prob1 every choice of the other player has Q-value +inf,
    so values cannot pick its move; its strategy (the robot's for rmax, the human's
    counter-strategy for rmin) is the spoiling one and makes the cost +inf at *every*
    product state where the value is +inf, and keeps the initial state's value."""
    _, prod, p0 = brute(game)
    expected = values(game, prod, objective)
    res = solve(game, objective, epsilon=1e-9, order=order, check_strategy=False)
    spoiler = ROLES[objective][0]
    strat = res.strategy if spoiler == 0 else res.counter_strategy
    fixed = {ps: _action_index(game, res, ps, strat) for ps in prod
             if owner(game, ps) == spoiler}
    got = values(game, prod, objective, fixed=fixed, player=spoiler)
    for ps in prod:
        if math.isinf(expected[ps]):
            assert math.isinf(got[ps]), (ps, got[ps])
    assert close(got[p0], expected[p0], 1e-6), (got[p0], expected[p0])


@settings(**SETTINGS)
@given(games(costs=st.sampled_from([0, 0, 0, 1, 2])), st.sampled_from(["rmin", "rmax"]),
       st.booleans())
def test_zero_cost_cycles_equal_brute_force_and_explicit(game, objective, sound):
    """Mostly free actions, so zero-cost end components are common: a play that never
    accepts costs +inf (docs/semantics.md 4), so idling in a free cycle is not free. The
    value (iterated down from a proper strategy), the sound bounds and the strategy's
    value agree with the reference, which iterates from above, and with explicit."""
    _, prod, p0 = brute(game)
    expected = values(game, prod, objective)[p0]
    res = solve(game, objective, epsilon=1e-6 if sound else 1e-9, sound=sound,
                check_strategy=True)
    ref = explicit_solve(game, objective, epsilon=1e-9)
    assert close(ref.value, expected, 1e-5 * max(1.0, abs(expected))), (ref.value, expected)
    if math.isinf(expected):
        assert math.isinf(res.value)
        return
    scale = max(1.0, abs(expected))
    if sound:
        assert res.lower - 1e-9 * scale <= expected <= res.upper + 1e-9 * scale
        if res.certified:
            assert res.upper - res.lower <= 1e-6 * scale + 1e-12
    else:
        assert close(res.value, expected, 1e-6 * scale), (res.value, expected)
    assert close(res.stats["strategy_value"], expected, 1e-5 * scale), \
        (res.stats["strategy_value"], expected)


def test_free_self_loop_is_not_free():
    """The robot may idle for free or pay 1 to accept: the least fixpoint says 0 (idle),
    but idling forever never accepts (+inf), so the value is 1 and the strategy pays."""
    variables = (ir.Variable("turn", ("robot", "human"), "turn"),
                 ir.Variable("done", ("no", "yes"), "group"))
    acts = (ir.Action("idle", 0, ir.Eq(0, 0), (ir.Outcome(1.0, (ir.Assign(0, 1),)),),
                      cost=0.0, schema="idle"),
            ir.Action("go", 0, ir.Eq(0, 0),
                      (ir.Outcome(1.0, (ir.Assign(0, 1), ir.Assign(1, 1))),),
                      cost=1.0, schema="go"),
            ir.Action("wait", 1, ir.Eq(0, 1), (ir.Outcome(1.0, (ir.Assign(0, 0),)),),
                      cost=0.0, schema="wait"))
    aut = ir.Automaton(2, 0, frozenset({1}), ((0, 1, ir.Eq(1, 1)), (0, 0, ir.Not(ir.Eq(1, 1))),
                                              (1, 1, ir.TRUE)))
    game = ir.Game(variables, (0, 0), 0, acts, aut)
    for sound in (False, True):
        res = solve(game, "rmin", sound=sound, check_strategy=True)
        assert close(res.value, 1.0) and close(res.stats["strategy_value"], 1.0)
        assert res.strategy.action((0, 0), 0) == "go"
        assert res.certified == sound
        assert res.stats["dd_nodes"]["zero_cost_ec"] > 1      # detected (not the constant 0)
        # auto (made to skip the explicit engine) probes by iterating from below (towards
        # the least fixpoint, 0 here) and then finishes symbolically through the same stage
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(auto, "EXPLICIT_STATES", 0)
            res = auto.solve(game, "rmin", sound=sound)
        assert res.engine == "auto(symbolic)" and close(res.value, 1.0)
        assert res.strategy.action((0, 0), 0) == "go"


def test_spoiling_beats_a_cycle_of_infinite_choices():
    """Rmax, robot alone: at s0, ``gamble`` accepts with 1/2 and otherwise goes to s1,
    whose only move ``back`` returns to s0; ``stall`` goes to a deadlock that never
    accepts. Every choice has Q-value +inf (v(s0) is +inf), but taking the first one
    everywhere accepts almost surely, at expected cost 3: the robot must play the
    spoiling choice ``stall``, and every engine's strategy must attain +inf."""
    from symsg.symbolic import hybrid
    variables = (ir.Variable("turn", ("robot", "human"), "turn"),
                 ir.Variable("pos", ("s0", "s1", "t", "d"), "group"))
    at = lambda k: ir.conj(ir.Eq(0, 0), ir.Eq(1, k))       # noqa: E731
    go = lambda k: (ir.Assign(1, k),)                         # noqa: E731
    acts = (ir.Action("gamble", 0, at(0), (ir.Outcome(0.5, go(2)), ir.Outcome(0.5, go(1))),
                      cost=1.0, schema="gamble"),
            ir.Action("stall", 0, at(0), (ir.Outcome(1.0, go(3)),), cost=1.0, schema="stall"),
            ir.Action("back", 0, at(1), (ir.Outcome(1.0, go(0)),), cost=1.0, schema="back"))
    aut = ir.Automaton(2, 0, frozenset({1}), ((0, 1, ir.Eq(1, 2)), (0, 0, ir.Not(ir.Eq(1, 2))),
                                              (1, 1, ir.TRUE)))
    game = ir.Game(variables, (0, 0), 0, acts, aut)
    _, prod, p0 = brute(game)
    first = {ps: min(k for k, _, _ in prod[ps]) for ps in prod}
    assert values(game, prod, "rmax", fixed=first)[p0] == pytest.approx(3.0)
    for solver in (solve, explicit_solve, hybrid.solve):
        res = solver(game, "rmax")
        assert math.isinf(res.value)
        assert res.strategy.action((0, 0), 0) == "stall", res.engine
        fixed = {ps: _action_index(game, res, ps) for ps in prod if owner(game, ps) == 0}
        assert math.isinf(values(game, prod, "rmax", fixed=fixed)[p0]), res.engine
    res = solve(game, "rmax", check_strategy=True)
    assert math.isinf(res.stats["strategy_value"])


@settings(**SETTINGS)
@given(games())
def test_split_conditional_effects_equal_their_relation(game):
    """``Effect.compile_cases``: inside the group's guard on the reachable states, the
    case-by-case cofactors give the relation's ``pre`` for a value and a set."""
    from symsg.symbolic import engine, transitions

    ctx, _ = engine.build(game)
    m, enc = ctx.m, ctx.enc
    bits = enc.state_bits
    value = m.const(0.0)
    for k, b in enumerate(bits):
        value = value + m.var(b) * float(k + 1) * 0.37
    subset = m.var(bits[0]) if bits else enc.one
    care_states = ctx.game_reach
    for g in ctx.groups:
        for _, eff in g.outcomes:
            if eff.pre_cases is None:
                continue
            care = g.guard & care_states
            split = eff.pre_cases
            for f in (value, subset):
                got = eff.pre(f)
                eff.pre_cases = None
                want = eff.pre(f)
                eff.pre_cases = split
                assert care * got == care * want
    assert transitions.compile_cases(ctx) == 0      # idempotent: nothing left to split


def _action_index(game, res, ps, strategy=None):
    name = (strategy or res.strategy).action(ps[0], ps[1])
    if name is None or name == "<deadlock>":
        return -1
    return [a.name for a in game.actions].index(name)


@settings(**SETTINGS)
@given(games(), st.sampled_from(["pmax", "pmin"]))
def test_sound_bounds_contain_value(game, objective):
    _, prod, p0 = brute(game)
    expected = values(game, prod, objective)[p0]
    res = solve(game, objective, epsilon=1e-6, sound=True)
    assert res.lower - 1e-9 <= expected <= res.upper + 1e-9
    if res.certified:
        assert res.upper - res.lower <= 1e-6
