"""The one home of the tests' random games and oracles (every test file imports them).

* ``explicit_game(owners, moves, targets, initial=0, name="tiny") -> Game``: an IR
  game from an explicit graph. ``owners[i]`` is 0 (robot) or 1 (human);
  ``moves[i]`` is a list of ``(action_name, [(prob, successor), ...])`` or
  ``(action_name, [(prob, successor), ...], cost)``; an empty list makes a
  deadlock. The task is F(state in targets). Variables: ``turn`` and ``s``.
* ``ir_games(...)``: a hypothesis strategy of random small IR games (a few
  variables, random guards and conditional outcomes, both players, deadlocks,
  co-safe or any complete automata, costs from a given range).
* ``naive_product(game) -> NaiveProduct``: the reachable game and product by a
  plain BFS with the reference semantics (:mod:`symsg.model.semantics`, which
  no engine uses), with exact ``Fraction`` probabilities; ``.counts`` are the
  engines' ``model_stats`` counts.
* ``values(prod, objective, fixed=None, player=ROBOT)``: every product state's
  value by graph fixpoints and long value iteration in floats; with ``fixed``
  (a strategy, :func:`strategy_choices`), the value it attains against the best
  reply. Any size, every state.
* ``exact_value(prod, objective)``: the game value at the initial product state
  by enumerating pure memoryless strategies of both players and solving each
  induced Markov chain exactly over the rationals (``None`` if too many); the
  two oracles agree where both apply (``tests/test_games.py``).
* ``chain_value(prod, objective, robot, human)``: exact value of one strategy pair.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from fractions import Fraction

from hypothesis import strategies as st

from symsg.model import ir
from symsg.model.semantics import apply_outcome

ROBOT, HUMAN = ir.ROBOT, ir.HUMAN
DEADLOCK = ir.DEADLOCK           # the name of a deadlock's self-loop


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
def _weights(draw):
    """A distribution of 1 to 3 outcomes with integer weights (thirds, sevenths, ...)."""
    weights = [draw(st.integers(1, 4)) for _ in range(draw(st.sampled_from((1, 2, 2, 3))))]
    return tuple(w / sum(weights) for w in weights)


def _co_safe(draw, nq, condition):
    """Transitions where the last state accepts and absorbs (a co-safe task)."""
    trans = []
    for q in range(nq - 1):
        g = draw(condition)
        trans += [(q, draw(st.integers(0, nq - 1)), g),
                  (q, draw(st.integers(0, nq - 1)), ir.neg(g))]
    trans.append((nq - 1, nq - 1, ir.TRUE))
    return frozenset({nq - 1}), trans


def _general(draw, nq, condition):
    """Any complete automaton: accepting states need not absorb; maybe a rejecting sink."""
    trap = nq - 1 if nq > 2 and draw(st.booleans()) else None   # a rejecting sink (G !bad)
    trans = []
    for q in range(nq):
        if q == trap:
            trans.append((q, q, ir.TRUE))
            continue
        g = draw(condition)
        trans.append((q, draw(st.integers(0, nq - 1)), g))
        trans.append((q, draw(st.integers(0, nq - 1)), ir.Not(g)))
    last = nq - 1 if trap is None else nq - 2
    return frozenset(draw(st.lists(st.integers(1, last), min_size=1, max_size=2))), trans


@st.composite
def ir_games(draw, max_vars: int = 2, max_domain: int = 3, max_actions: int = 6,
             max_q: int = 3, costs=st.integers(1, 3)):
    """Random small games: both players have actions, the automaton starts non-accepting.

    Variables ``v1 .. vN`` (N <= ``max_vars``) of 2 .. ``max_domain`` values (now and
    then a single value), and a flag ``dead`` that some outcomes raise and every guard
    excludes (a deadlock). Guards and assignment conditions are random propositional
    formulas; outcomes come from fixed or integer-weight distributions, usually pass
    the turn, and may leave the state unchanged. Costs are drawn from ``costs`` (a
    strategy of integers: include 0 for zero-cost cycles). The automaton is either
    co-safe (its last state accepts and absorbs) or any complete one."""
    nv = draw(st.integers(1, max_vars))
    sizes = [2] + [draw(st.integers(2, max(2, max_domain))) if draw(st.integers(0, 4)) else 1
                   for _ in range(nv)]
    dead = nv + 1
    variables = (ir.Variable("turn", ("robot", "human"), "turn"),) + tuple(
        ir.Variable(f"v{i}", tuple(str(x) for x in range(sizes[i])), "group")
        for i in range(1, nv + 1)) + (ir.Variable("dead", ("false", "true"), "atom"),)
    initial = (draw(st.integers(0, 1)),) + tuple(draw(st.integers(0, sizes[i] - 1))
                                                 for i in range(1, nv + 1)) + (0,)
    literal = st.builds(lambda v, x: ir.Eq(v, x % sizes[v]), st.integers(1, nv),
                        st.integers(0, max_domain - 1))
    literals = st.lists(st.one_of(literal, literal.map(ir.Not)), max_size=2).map(
        lambda lits: ir.conj(*lits))
    condition = st.one_of(st.just(ir.TRUE), literal, literals, _expr(sizes))
    actions = []
    for k in range(draw(st.integers(2, max(2, max_actions)))):
        player = k % 2 if k < 2 else draw(st.integers(0, 1))
        guard = ir.conj(ir.Eq(0, player), ir.Eq(dead, 0), draw(condition))
        dist = draw(st.one_of(st.sampled_from(_DISTS), _weights()))
        outs = []
        for p in dist:
            assigns = []
            for _ in range(draw(st.integers(0, 2))):
                v = draw(st.integers(1, nv))
                cond = draw(st.one_of(st.just(ir.TRUE), st.just(ir.TRUE), literal, literals))
                assigns.append(ir.Assign(v, draw(st.integers(0, sizes[v] - 1)), cond))
            if draw(st.integers(0, 4)):
                assigns.append(ir.Assign(0, 1 - player))         # pass the turn (usually)
            if len(dist) > 1 and not draw(st.integers(0, 3)):
                assigns.append(ir.Assign(dead, 1))
            outs.append(ir.Outcome(p, tuple(assigns)))
        actions.append(ir.Action(f"a{k}", player, guard, tuple(outs),
                                 float(draw(costs)), schema="s"))
    nq = draw(st.integers(2, max(2, max_q)))
    accepting, trans = (_co_safe if draw(st.booleans()) else _general)(draw, nq, condition)
    aut = ir.Automaton(nq, 0, accepting, tuple(trans))
    return ir.Game(variables, initial, 0, tuple(actions), aut, (), "random")


def wide_games(costs=st.integers(0, 3)):
    """:func:`ir_games` with more and larger variables and more actions (up to 9), and free
    actions by default: the symbolic engine's tests, where a game costs little to solve."""
    return ir_games(max_vars=3, max_domain=5, max_actions=9, costs=costs)


# ---------------------------------------------------------------- naive oracle

def _frac(p: float) -> Fraction:
    return Fraction(p).limit_denominator(10**6)


def game_choices(game: ir.Game, state):
    """[(action name, {succ: Fraction}, cost)] of a state; the deadlock self-loop if none."""
    out = []
    for a in game.actions:
        if ir.evaluate(a.guard, state):
            dist: dict = {}
            for o in a.outcomes:
                s2 = apply_outcome(o.assigns, state)
                dist[s2] = dist.get(s2, Fraction(0)) + _frac(o.prob)
            out.append((a.name, dist, a.cost))
    return out or [(DEADLOCK, {state: Fraction(1)}, 0.0)]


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

    @property
    def counts(self) -> dict:
        """The engines' ``model_stats`` counts of the game and its product."""
        return {"states": len(self.states), "choices": self.choices,
                "transitions": self.transitions, "deadlocks": self.deadlocks,
                "product_states": len(self.pstates)}


def naive_product(game: ir.Game) -> NaiveProduct:
    s0 = tuple(game.initial)
    seen = {s0: None}
    queue = [s0]
    choices = transitions = deadlocks = 0
    table = {}
    for s in queue:
        ch = game_choices(game, s)
        table[s] = ch
        deadlocks += ch[0][0] == DEADLOCK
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


# ---------------------------------------------------------------- fixpoint oracle

#: objective -> (maximiser, reacher, costs?): who maximises, who wants to reach the target
ROLES = {"pmax": (ROBOT, ROBOT, False), "pmin": (HUMAN, HUMAN, False),
         "rmin": (HUMAN, ROBOT, True), "rmax": (ROBOT, HUMAN, True)}
BIG = 1e6


def _float_moves(prod: NaiveProduct, fixed: dict | None, player: int) -> dict:
    """(state, q) -> [(name, {succ: float}, cost)], ``player``'s choices cut to ``fixed``."""
    out = {}
    for ps, lst in prod.moves.items():
        keep = [(name, {t: float(p) for t, p in dist.items()}, cost) for name, dist, cost in lst]
        if fixed is not None and prod.owner[ps] == player:
            keep = [c for c in keep if c[0] == fixed.get(ps, c[0])]
        out[ps] = keep
    return out


def attractor(prod: NaiveProduct, player: int, moves: dict | None = None,
              within: set | None = None) -> set:
    """States from which ``player`` reaches the target with positive probability (the
    textbook positive attractor; ``moves``: a subset of ``prod.moves``); with ``within``,
    only inside it, by choices whose every successor stays in it."""
    moves = prod.moves if moves is None else moves
    x = set(prod.target)
    while True:
        new = set(x)
        for ps, lst in moves.items():
            if ps in x or (within is not None and ps not in within):
                continue
            ok = [any(t in x for t in d) and (within is None or all(t in within for t in d))
                  for _, d, _ in lst]
            if any(ok) if prod.owner[ps] == player else all(ok):
                new.add(ps)
        if new == x:
            return x
        x = new


def almost_sure(prod: NaiveProduct, player: int, moves: dict | None = None) -> set:
    """States from which ``player`` reaches the target with probability 1: the greatest
    ``Y`` equal to the attractor of the target within ``Y``."""
    y = set(prod.moves if moves is None else moves)
    while True:
        x = attractor(prod, player, moves, within=y)
        if x == y:
            return y
        y = x


def values(prod: NaiveProduct, objective: str, fixed: dict | None = None,
           player: int = ROBOT, iters: int = 20000) -> dict:
    """The value of every product state, by graph fixpoints and long value iteration.

    ``fixed``: {product state: action name} for ``player``'s states (its strategy);
    the other player then plays its best reply. Probabilities: 1 on the reacher's
    almost-sure region, 0 outside its attractor, iteration from 0 in between. Costs:
    +inf outside the reacher's almost-sure region (a play that never accepts costs
    +inf, so a zero-cost cycle is not free); inside, ``min(v, B(v))`` iterated from
    above (from BIG, above every finite value here) converges to the value, where
    iteration from 0 would approach the least fixpoint, which can be below it."""
    maxer, reacher, reward = ROLES[objective]
    moves = _float_moves(prod, fixed, player)
    target = prod.target
    attr = attractor(prod, reacher, moves)
    fin = almost_sure(prod, reacher, moves)
    if not reward:
        v = {ps: 1.0 if ps in fin else 0.0 for ps in moves}
        maybe = [ps for ps in moves if ps in attr and ps not in fin]
    else:
        v = {ps: (0.0 if ps in target else BIG) if ps in fin else math.inf for ps in moves}
        maybe = [ps for ps in fin if ps not in target]
    for _ in range(iters):
        diff = 0.0
        for ps in maybe:
            qs = []
            for _, d, cost in moves[ps]:
                if reward and prod.owner[ps] == reacher and not all(t in fin for t in d):
                    continue
                qs.append((cost if reward else 0.0) + sum(p * v[t] for t, p in d.items()))
            new = max(qs) if prod.owner[ps] == maxer else min(qs)
            if reward:
                new = min(new, v[ps])
            diff = max(diff, abs(new - v[ps]) / max(1.0, abs(new)))
            v[ps] = new
        if diff < 1e-13:
            break
    if reward:
        assert all(v[ps] < BIG / 10 for ps in maybe), "oracle: BIG too small"
    return v


def strategy_choices(prod: NaiveProduct, strategy, player: int = ROBOT) -> dict:
    """{product state: action name} of ``strategy`` (``.action(state, q)``) at
    ``player``'s states, for :func:`values`' ``fixed``; no action is the deadlock move."""
    return {ps: strategy.action(ps[0], ps[1]) or DEADLOCK
            for ps in prod.pstates if prod.owner[ps] == player}


def close(a: float, b: float, tol: float = 1e-6) -> bool:
    """Equal within ``tol``, relative above 1 (expected costs of 50 and more meet an absolute
    1e-6 only by chance under a relative stopping rule); infinities only to themselves."""
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= tol * max(1.0, abs(b))
