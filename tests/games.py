"""Test helpers: small IR games (hand-built and random) and brute-force oracles.

Stable API (tests across files import it):

* ``explicit_game(owners, moves, targets, initial=0, name="tiny") -> Game``: an IR
  game from an explicit graph. ``owners[i]`` is 0 (robot) or 1 (human);
  ``moves[i]`` is a list of ``(action_name, [(prob, successor), ...])`` or
  ``(action_name, [(prob, successor), ...], cost)``; an empty list makes a
  deadlock. The task is F(state in targets). Variables: ``turn`` and ``s``.
* ``ir_games(...)``: a hypothesis strategy of random small IR games (a few
  variables, random guards and conditional outcomes, both players, deadlocks,
  random complete automata, positive action costs).
* ``naive_product(game) -> NaiveProduct``: the reachable game and product by a
  plain Python BFS over ``ir.evaluate`` (the oracle for counts), with exact
  ``Fraction`` probabilities.
* ``exact_value(prod, objective)``: the game value at the initial product state
  by enumerating pure memoryless strategies of both players and solving each
  induced Markov chain exactly over the rationals (``None`` if too many).
* ``chain_value(prod, objective, robot, human)``: exact value of one strategy pair.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction

from hypothesis import strategies as st

from symsg.model import ir

ROBOT, HUMAN = ir.ROBOT, ir.HUMAN


# ---------------------------------------------------------------- hand-built games

def explicit_game(owners, moves, targets, initial: int = 0, name: str = "tiny") -> ir.Game:
    n = len(owners)
    svar = ir.Variable("s", tuple(f"s{i}" for i in range(n)), "group")
    turn = ir.Variable("turn", ("robot", "human"), "turn")
    actions = []
    for i, ms in enumerate(moves):
        for k, move in enumerate(ms):
            aname, dist = move[0], move[1]
            cost = move[2] if len(move) > 2 else 1.0
            outs = tuple(ir.Outcome(p, (ir.Assign(1, j), ir.Assign(0, owners[j])))
                         for p, j in dist)
            actions.append(ir.Action(aname, owners[i],
                                     ir.And((ir.Eq(0, owners[i]), ir.Eq(1, i))), outs, cost))
    target = ir.disj(*(ir.Eq(1, t) for t in targets))
    return ir.Game((turn, svar), (owners[initial], initial), 0, tuple(actions),
                   ir.Automaton.eventually(target), (("goal", target),), name)


# ---------------------------------------------------------------- random games

_DISTS = ((1.0,), (0.5, 0.5), (0.25, 0.75), (0.1, 0.9), (0.2, 0.3, 0.5), (0.5, 0.25, 0.25))


@st.composite
def _expr(draw, sizes, depth=0):
    kind = draw(st.sampled_from(("eq", "eq", "not", "and", "or") if depth < 2 else ("eq",)))
    if kind == "eq":
        v = draw(st.integers(1, len(sizes) - 1))
        return ir.Eq(v, draw(st.integers(0, sizes[v] - 1)))
    if kind == "not":
        return ir.Not(draw(_expr(sizes, depth + 1)))
    args = tuple(draw(st.lists(_expr(sizes, depth + 1), min_size=1, max_size=2)))
    return ir.And(args) if kind == "and" else ir.Or(args)


@st.composite
def ir_games(draw, max_vars: int = 2, max_domain: int = 3, max_actions: int = 6,
             max_q: int = 3, min_cost: int = 1):
    """Random small games: both players have actions, the automaton starts non-accepting.

    Action costs are drawn from ``min_cost .. 3``: ``min_cost=0`` gives zero-cost cycles."""
    nv = draw(st.integers(1, max_vars))
    sizes = [2] + [draw(st.integers(2, max_domain)) for _ in range(nv)]
    dead = nv + 1                 # a flag some outcomes raise: play stops (a deadlock)
    variables = (ir.Variable("turn", ("robot", "human"), "turn"),) + tuple(
        ir.Variable(f"v{i}", tuple(str(x) for x in range(sizes[i])), "group")
        for i in range(1, nv + 1)) + (ir.Variable("dead", ("false", "true"), "atom"),)
    initial = (draw(st.integers(0, 1)),) + tuple(draw(st.integers(0, sizes[i] - 1))
                                                 for i in range(1, nv + 1)) + (0,)
    literal = st.builds(lambda v, x: ir.Eq(v, x % sizes[v]), st.integers(1, nv),
                        st.integers(0, max_domain - 1))
    condition = st.one_of(st.just(ir.TRUE), st.just(ir.TRUE), literal, _expr(sizes))
    actions = []
    n_actions = draw(st.integers(2, max(2, max_actions)))
    for k in range(n_actions):
        player = k % 2 if k < 2 else draw(st.integers(0, 1))
        guard = ir.conj(ir.Eq(0, player), ir.Eq(dead, 0), draw(condition))
        dist = draw(st.sampled_from(_DISTS))
        outs = []
        for p in dist:
            assigns = []
            for _ in range(draw(st.integers(1, 2))):
                v = draw(st.integers(1, nv))
                cond = draw(st.one_of(st.just(ir.TRUE), st.just(ir.TRUE), literal))
                assigns.append(ir.Assign(v, draw(st.integers(0, sizes[v] - 1)), cond))
            if draw(st.integers(0, 4)):
                assigns.append(ir.Assign(0, 1 - player))         # pass the turn (usually)
            if len(dist) > 1 and not draw(st.integers(0, 3)):
                assigns.append(ir.Assign(dead, 1))
            outs.append(ir.Outcome(p, tuple(assigns)))
        actions.append(ir.Action(f"a{k}", player, guard, tuple(outs),
                                 float(draw(st.integers(min_cost, 3)))))
    nq = draw(st.integers(2, max(2, max_q)))
    trap = nq - 1 if nq > 2 and draw(st.booleans()) else None   # a rejecting sink (G !bad)
    trans = []
    for q in range(nq):
        if q == trap:
            trans.append((q, q, ir.TRUE))
            continue
        g = draw(st.one_of(literal, _expr(sizes)))
        trans.append((q, draw(st.integers(0, nq - 1)), g))
        trans.append((q, draw(st.integers(0, nq - 1)), ir.Not(g)))
    last = nq - 1 if trap is None else nq - 2
    accepting = frozenset(draw(st.lists(st.integers(1, last), min_size=1, max_size=2)))
    aut = ir.Automaton(nq, 0, accepting, tuple(trans))
    return ir.Game(variables, initial, 0, tuple(actions), aut, (), "random")


# ---------------------------------------------------------------- naive oracle

def _frac(p: float) -> Fraction:
    return Fraction(p).limit_denominator(10**6)


def _successor(state, assigns):
    new = list(state)
    done = set()
    for a in assigns:
        if a.var not in done and ir.evaluate(a.cond, state):
            new[a.var] = a.value
            done.add(a.var)
    return tuple(new)


def game_choices(game: ir.Game, state):
    """[(action name, {succ: Fraction}, cost)] of a state; the deadlock self-loop if none."""
    out = []
    for a in game.actions:
        if ir.evaluate(a.guard, state):
            dist: dict = {}
            for o in a.outcomes:
                s2 = _successor(state, o.assigns)
                dist[s2] = dist.get(s2, Fraction(0)) + _frac(o.prob)
            out.append((a.name, dist, a.cost))
    return out or [("<deadlock>", {state: Fraction(1)}, 0.0)]


@dataclass
class NaiveProduct:
    states: list                 # game states (tuples), BFS order
    choices: int
    transitions: int
    deadlocks: int
    pstates: list                # product states (state, q)
    owner: dict
    target: set
    moves: dict                  # (state, q) -> [(name, {(s2, q2): Fraction}, cost)]
    initial: tuple


def naive_product(game: ir.Game) -> NaiveProduct:
    s0 = tuple(game.initial)
    seen = {s0: None}
    queue = [s0]
    choices = transitions = deadlocks = 0
    table = {}
    for s in queue:
        ch = game_choices(game, s)
        table[s] = ch
        deadlocks += ch[0][0] == "<deadlock>"
        choices += len(ch)
        for _, dist, _ in ch:
            transitions += len(dist)
            for s2 in dist:
                if s2 not in seen:
                    seen[s2] = None
                    queue.append(s2)
    aut = game.automaton
    p0 = (s0, aut.step(aut.initial, s0))
    pseen = {p0: None}
    pqueue = [p0]
    moves = {}
    for s, q in pqueue:
        lst = []
        for name, dist, cost in table[s]:
            d2 = {}
            for s2, p in dist.items():
                key = (s2, aut.step(q, s2))
                d2[key] = d2.get(key, Fraction(0)) + p
                if key not in pseen:
                    pseen[key] = None
                    pqueue.append(key)
            lst.append((name, d2, cost))
        moves[(s, q)] = lst
    owner = {p: p[0][game.turn_var] for p in pqueue}
    target = {p for p in pqueue if p[1] in aut.accepting}
    return NaiveProduct(queue, choices, transitions, deadlocks, pqueue, owner, target, moves, p0)


def _solve_linear(a, b):
    """Solve a x = b exactly (Gauss-Jordan over Fractions); a is square and non-singular."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        piv = next(r for r in range(c, n) if m[r][c] != 0)
        m[c], m[piv] = m[piv], m[c]
        inv = 1 / m[c][c]
        m[c] = [x * inv for x in m[c]]
        for r in range(n):
            if r != c and m[r][c] != 0:
                f = m[r][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [m[i][n] for i in range(n)]


def chain_value(prod: NaiveProduct, objective: str, robot: dict, human: dict):
    """Exact value at the initial state of the chain where each player plays the given
    choice index per product state (``robot[p]``, ``human[p]``)."""
    pick = {**robot, **human}
    # states reachable in the chain
    reach = [prod.initial]
    seen = {prod.initial}
    for p in reach:
        if p in prod.target:
            continue
        _, dist, _ = prod.moves[p][pick.get(p, 0)]
        for p2 in dist:
            if p2 not in seen:
                seen.add(p2)
                reach.append(p2)
    # states that reach the target with positive probability
    can = set(p for p in reach if p in prod.target)
    changed = True
    while changed:
        changed = False
        for p in reach:
            if p not in can and any(p2 in can for p2 in prod.moves[p][pick.get(p, 0)][1]):
                can.add(p)
                changed = True
    if objective in ("pmax", "pmin"):
        unknown = [p for p in reach if p in can and p not in prod.target]
        idx = {p: i for i, p in enumerate(unknown)}
        a = [[Fraction(0)] * len(unknown) for _ in unknown]
        b = [Fraction(0)] * len(unknown)
        for p, i in idx.items():
            a[i][i] += 1
            for p2, pr in prod.moves[p][pick.get(p, 0)][1].items():
                if p2 in prod.target:
                    b[i] += pr
                elif p2 in idx:
                    a[i][idx[p2]] -= pr
        x = _solve_linear(a, b) if unknown else []
        if prod.initial in prod.target:
            return Fraction(1)
        return x[idx[prod.initial]] if prod.initial in idx else Fraction(0)
    # expected cost: finite iff the target is reached almost surely
    if prod.initial in prod.target:
        return Fraction(0)
    sure = set(p for p in reach if p in prod.target)
    # almost sure = no reachable state outside `can`
    bad = [p for p in reach if p not in can]
    if bad:
        # reaching a state that cannot reach the target has positive probability
        return float("inf")
    unknown = [p for p in reach if p not in sure]
    idx = {p: i for i, p in enumerate(unknown)}
    a = [[Fraction(0)] * len(unknown) for _ in unknown]
    b = [Fraction(0)] * len(unknown)
    for p, i in idx.items():
        name, dist, cost = prod.moves[p][pick.get(p, 0)]
        a[i][i] += 1
        b[i] += _frac(cost)
        for p2, pr in dist.items():
            if p2 in idx:
                a[i][idx[p2]] -= pr
    x = _solve_linear(a, b)
    return x[idx[prod.initial]]


def strategy_space(prod: NaiveProduct, player: int):
    states = [p for p in prod.pstates if prod.owner[p] == player and p not in prod.target
              and len(prod.moves[p]) > 1]
    return states, [range(len(prod.moves[p])) for p in states]


def count_strategies(prod: NaiveProduct) -> int:
    total = 1
    for player in (ROBOT, HUMAN):
        for r in strategy_space(prod, player)[1]:
            total *= len(r)
    return total


def exact_value(prod: NaiveProduct, objective: str, limit: int = 4096):
    """max_robot min_human (pmax, rmax) or min_robot max_human (pmin, rmin) over pure
    memoryless strategies, solved exactly; None if there are more than ``limit`` pairs."""
    if count_strategies(prod) > limit:
        return None
    rs, rr = strategy_space(prod, ROBOT)
    hs, hr = strategy_space(prod, HUMAN)
    robot_max = objective in ("pmax", "rmax")
    outer = []
    for rc in itertools.product(*rr):
        robot = dict(zip(rs, rc))
        vals = [chain_value(prod, objective, robot, dict(zip(hs, hc)))
                for hc in itertools.product(*hr)]
        outer.append(min(vals) if robot_max else max(vals))
    return max(outer) if robot_max else min(outer)
