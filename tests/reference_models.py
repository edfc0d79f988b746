"""Independent explicit models of the paper's reference games (docs/semantics.md sections 5 and 6).

Written straight from the prose of docs/semantics.md, with no symsg code at all:
a state is a plain tuple, each model has a successor function per player,
and :func:`explore` enumerates the reachable game by breadth-first search.
The pipeline (PDDL -> grounding -> engine) must give exactly the same
states, choices and transitions; these models are the other side of that
check, and they also give exact values by a small value iteration
(:func:`reach_values`, :func:`cost_values`) for the READMEs and tests.

Counting conventions (docs/semantics.md section 1): a choice is an enabled
(state, action) pair, a transition a distinct successor of a choice with
positive probability (outcomes reaching the same successor are merged), and
a state whose mover has no move is a deadlock counted as one choice and one
transition (its self-loop).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Callable, Iterable

ROBOT, HUMAN = 0, 1

State = tuple
#: one choice: (action name, {successor: probability}) with distinct successors
Move = tuple[str, dict]


@dataclass(frozen=True)
class Model:
    """A turn-based stochastic game given by functions (state[0] is the player to move)."""

    name: str
    initial: State
    moves: Callable[[State], list[Move]]
    labels: Callable[[State], frozenset[str]]
    describe: Callable[[State], frozenset[str]] = field(default=lambda s: frozenset())


@dataclass(frozen=True)
class Counts:
    states: int
    choices: int
    transitions: int
    deadlocks: int


@dataclass
class Explored:
    """The reachable game: states in BFS order and their choices (empty list = deadlock)."""

    model: Model
    states: list[State]
    index: dict[State, int]
    choices: list[list[Move]]

    @property
    def counts(self) -> Counts:
        dead = sum(1 for c in self.choices if not c)
        ch = sum(len(c) for c in self.choices) + dead
        tr = sum(len(d) for c in self.choices for _, d in c) + dead
        return Counts(len(self.states), ch, tr, dead)


def _merge(outcomes: Iterable[tuple[float, State]]) -> dict:
    dist: dict = {}
    for p, s in outcomes:
        if p > 0:
            dist[s] = dist.get(s, 0.0) + p
    return dist


def explore(model: Model, limit: int | None = None) -> Explored:
    """Breadth-first enumeration of the states reachable from ``model.initial``."""
    states = [model.initial]
    index = {model.initial: 0}
    choices: list[list[Move]] = []
    queue = deque([model.initial])
    while queue:
        s = queue.popleft()
        ms = model.moves(s)
        choices.append(ms)
        for _, dist in ms:
            total = sum(dist.values())
            if abs(total - 1.0) > 1e-9:
                raise ValueError(f"{model.name}: probabilities of a move sum to {total} in {s}")
            for t in dist:
                if t not in index:
                    index[t] = len(states)
                    states.append(t)
                    queue.append(t)
                    if limit is not None and len(states) > limit:
                        raise ValueError(f"{model.name}: more than {limit} states")
    return Explored(model, states, index, choices)


def counts(model: Model) -> Counts:
    return explore(model).counts


# ---------------------------------------------------------------- 5.1 pick-and-place (and 6)

RG, HG = 0, 1


def pickplace(n: int, locations: int, scenario: str = "1to1", lost: float | None = None) -> Model:
    """docs/semantics.md 5.1 (``scenario`` "1to1" or "prob") and, with ``lost``, 6 (pickplace-lost).

    State: ``(turn, rloc, hloc, objects)``; locations 0 = RG, 1 = HG,
    2..L-2 placements, L-1 = TERM, and L = LOST (lost variant only).
    """
    if scenario not in ("1to1", "prob"):
        raise ValueError(f"unknown scenario {scenario!r}")
    if lost is not None and scenario != "prob":
        raise ValueError("the lost variant extends scenario 'prob'")
    if locations < 4 or n < 1:
        raise ValueError("need at least one object and four locations")
    term = locations - 1
    lost_loc = locations
    grasp_ok = 0.9 if lost is None else 1.0 - 0.1 - lost

    def held(objs: tuple, grip: int) -> int | None:
        for o, p in enumerate(objs):
            if p == grip:
                return o
        return None

    def put(objs: tuple, o: int, p: int) -> tuple:
        return objs[:o] + (p,) + objs[o + 1:]

    def robot(s: State) -> list[Move]:
        _, r, h, objs = s
        if r == term:
            return [("wait", {(HUMAN, r, h, objs): 1.0})]
        out: list[Move] = [(f"move {i}", {(HUMAN, i, h, objs): 1.0}) for i in range(2, term + 1)]
        o = held(objs, RG)
        if o is None:
            for o2, p in enumerate(objs):
                if p == r:
                    outs = [(grasp_ok, (HUMAN, r, h, put(objs, o2, RG))), (0.1, (HUMAN, r, h, objs))]
                    if lost is not None:
                        outs.append((lost, (HUMAN, r, h, put(objs, o2, lost_loc))))
                    out.append((f"grasp {o2}", _merge(outs)))
        else:
            out.append((f"place {o}", {(HUMAN, r, h, put(objs, o, r)): 1.0}))
        return out

    def human_1to1(s: State) -> list[Move]:
        _, r, h, objs = s
        if h == term:
            return [("wait", {(ROBOT, r, h, objs): 1.0})]
        o = held(objs, HG)
        out: list[Move] = [(f"move {i}", {(ROBOT, r, i, objs): 1.0})
                           for i in range(2, term + 1) if not (i == term and o is not None)]
        if o is None:
            out += [(f"grasp {o2}", {(ROBOT, r, h, put(objs, o2, HG)): 1.0})
                    for o2, p in enumerate(objs) if p == h]
        else:
            out.append((f"place {o}", {(ROBOT, r, h, put(objs, o, h)): 1.0}))
        return out

    def human_prob(s: State) -> list[Move]:
        _, r, h, objs = s
        o = held(objs, HG)
        if h == term:
            after = objs if o is None else put(objs, o, 2)
            return [("wait", {(ROBOT, r, h, after): 1.0})]
        quit_ = (ROBOT, r, term, objs)
        out: list[Move] = [(f"move {i}", _merge([(0.95, (ROBOT, r, i, objs)), (0.05, quit_)]))
                           for i in range(2, term)]
        out.append((f"move {term}", {quit_: 1.0}))
        if o is None:
            out += [(f"grasp {o2}", _merge([(0.95, (ROBOT, r, h, put(objs, o2, HG))), (0.05, quit_)]))
                    for o2, p in enumerate(objs) if p == h]
        else:
            out.append((f"place {o}", _merge([(0.95, (ROBOT, r, h, put(objs, o, h))), (0.05, quit_)])))
        return out

    human = human_1to1 if scenario == "1to1" else human_prob

    def moves(s: State) -> list[Move]:
        return robot(s) if s[0] == ROBOT else human(s)

    def labels(s: State) -> frozenset[str]:
        _, r, h, objs = s
        out = set()
        if r == term and h == term:
            out.add("goalterm")
        if all(p == o + 2 for o, p in enumerate(objs)) and n + 1 <= term - 1:
            out.add("goalcleaned")
        return frozenset(out)

    names = ["rg", "hg"] + [f"l{i}" for i in range(2, term)] + ["term", "lost"]

    def describe(s: State) -> frozenset[str]:
        _, r, h, objs = s
        atoms = {f"(agent-at r {names[r]})", f"(agent-at h {names[h]})"}
        atoms |= {f"(at o{o} {names[p]})" for o, p in enumerate(objs)}
        return frozenset(atoms)

    initial = (ROBOT, 2, 2, (2,) * n)
    label = f"pickplace-{scenario}-{n}x{locations}" + ("" if lost is None else f"-lost{lost}")
    return Model(label, initial, moves, labels, describe)


def pickplace_state_count(n: int, locations: int, scenario: str = "1to1") -> int:
    """Closed form for the state count of 5.1 (every combination is reachable).

    Objects lie on the L-3 placements or in a gripper (at most one each); in
    "1to1" the human never stands at TERM holding an object. Used to check
    :func:`pickplace` at sizes too large to enumerate quickly.
    """
    k = locations - 3
    agents = (locations - 2) ** 2
    none_held = k ** n
    one_in = n * k ** (n - 1) if n >= 1 else 0
    both = n * (n - 1) * k ** (n - 2) if n >= 2 else 0
    configs = none_held + 2 * one_in + both
    total = 2 * agents * configs
    if scenario == "1to1":
        total -= 2 * (locations - 2) * (one_in + both)
    return total


# ---------------------------------------------------------------- 5.2 manipulation with deadlock

def deadlock(initial: State = (ROBOT, 3, 2, (4, 2))) -> Model:
    """docs/semantics.md 5.2: seven locations, o0 the small box, o1 the tall box; cost 1 per step.

    State: ``(turn, rloc, hloc, (pos o0, pos o1))``; ``initial`` defaults to the paper's.
    """
    term, small = 6, 0

    def put(objs: tuple, o: int, p: int) -> tuple:
        return objs[:o] + (p,) + objs[o + 1:]

    def held(objs: tuple, grip: int) -> int | None:
        for o, p in enumerate(objs):
            if p == grip:
                return o
        return None

    def first_at(objs: tuple, loc: int) -> int | None:
        for o, p in enumerate(objs):
            if p == loc:
                return o
        return None

    def robot(s: State) -> list[Move]:
        _, r, h, objs = s
        if r == term:
            return [("wait", {(HUMAN, r, h, objs): 1.0})]
        o = held(objs, RG)
        out: list[Move] = []
        for i in range(2, term + 1):
            arrive = (HUMAN, i, h, objs)
            if i == r or i == term:
                dist = {arrive: 1.0}
            elif o == small:
                dist = _merge([(0.99, arrive), (0.01, (HUMAN, r, h, objs))])
            elif o is None and first_at(objs, i) == small:
                dist = _merge([(0.99, arrive), (0.01, (HUMAN, term, h, objs))])
            else:
                dist = {arrive: 1.0}
            out.append((f"move {i}", dist))
        if o is None:
            out += [(f"grasp {o2}", {(HUMAN, r, h, put(objs, o2, RG)): 1.0})
                    for o2, p in enumerate(objs) if p == r]
        else:
            out.append((f"place {o}", {(HUMAN, r, h, put(objs, o, r)): 1.0}))
        return out

    def human(s: State) -> list[Move]:
        _, r, h, objs = s
        o = held(objs, HG)
        if h == term:
            after = objs if o is None else put(objs, o, 2)
            return [("wait", {(ROBOT, r, h, after): 1.0})]
        quit_ = (ROBOT, r, term, objs)
        out: list[Move] = []
        for i in range(2, term):
            p = 0.9 if i in (2, 3) else 0.1
            out.append((f"move {i}", _merge([(p, (ROBOT, r, i, objs)), (1 - p, quit_)])))
        if o is None:
            out.append((f"move {term}", {quit_: 1.0}))
            out += [(f"grasp {o2}", _merge([(0.95, (ROBOT, r, h, put(objs, o2, HG))), (0.05, quit_)]))
                    for o2, p in enumerate(objs) if p == h]
        else:
            out.append((f"place {o}", _merge([(0.95, (ROBOT, r, h, put(objs, o, h))), (0.05, quit_)])))
        return out

    def moves(s: State) -> list[Move]:
        return robot(s) if s[0] == ROBOT else human(s)

    def labels(s: State) -> frozenset[str]:
        _, r, h, objs = s
        out = set()
        if r == term and h == term:
            out.add("goalterm")
        if objs == (5, 3):
            out.add("goalcleaned")
        return frozenset(out)

    names = ["rg", "hg", "l2", "l3", "l4", "l5", "term"]

    def describe(s: State) -> frozenset[str]:
        _, r, h, objs = s
        return frozenset({f"(agent-at r {names[r]})", f"(agent-at h {names[h]})",
                          f"(at o0 {names[objs[0]]})", f"(at o1 {names[objs[1]]})"})

    return Model("deadlock", initial, moves, labels, describe)


# ---------------------------------------------------------------- 5.3 tic-tac-toe

LINES = ((0, 1, 2), (3, 4, 5), (6, 7, 8), (0, 3, 6), (1, 4, 7), (2, 5, 8), (0, 4, 8), (2, 4, 6))
EMPTY = 0


def neighbours(c: int) -> list[int]:
    """Orthogonal neighbours of cell ``c`` (row-major 0..8) on the board."""
    row, col = divmod(c, 3)
    out = []
    for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        rr, cc = row + dr, col + dc
        if 0 <= rr < 3 and 0 <= cc < 3:
            out.append(rr * 3 + cc)
    return out


def winner(board: tuple) -> int | None:
    """1 (robot) or 2 (human) if that mark has a line of three, else None."""
    for a, b, c in LINES:
        if board[a] != EMPTY and board[a] == board[b] == board[c]:
            return board[a]
    return None


def tictactoe() -> Model:
    """docs/semantics.md 5.3. State ``(turn, board)``; cells 0 empty, 1 robot, 2 human."""

    def moves(s: State) -> list[Move]:
        turn, board = s
        if winner(board) is not None or EMPTY not in board:
            return []
        mark = 1 if turn == ROBOT else 2
        other = 1 - turn
        out: list[Move] = []
        for c in range(9):
            if board[c] != EMPTY:
                continue
            free = [m for m in neighbours(c) if board[m] == EMPTY]
            outs = [(1 - 0.05 * len(free), c)] + [(0.05, m) for m in free]
            dist = _merge((p, (other, board[:x] + (mark,) + board[x + 1:])) for p, x in outs)
            out.append((f"mark {c}", dist))
        return out

    def labels(s: State) -> frozenset[str]:
        w = winner(s[1])
        return frozenset({"RobotWin"} if w == 1 else {"HumanWin"} if w == 2 else set())

    def describe(s: State) -> frozenset[str]:
        atoms = set()
        for c, v in enumerate(s[1]):
            name = f"c{c // 3 + 1}{c % 3 + 1}"
            atoms.add(f"(empty {name})" if v == EMPTY else f"(mark {name} {'r' if v == 1 else 'h'})")
        return frozenset(atoms)

    return Model("tictactoe", (ROBOT, (EMPTY,) * 9), moves, labels, describe)


# ---------------------------------------------------------------- 5.4 the arch example

ARCH_PLACES = ("else", "s1", "s2", "top", "rg")
ARCH_BLOCKS = ("red", "yellow", "blue")


def arch() -> Model:
    """The arch example as shipped in examples/arch (see its README for the rules).

    State ``(turn, done, (pos red, pos yellow, pos blue))`` with places
    0 else, 1 s1 (L2), 2 s2 (L3), 3 top (L4), 4 the robot's gripper.
    Robot: grasp a block from a place (hand empty): 0.9 success, else
    nothing; place the held block on else or on a free s1/s2/top; wait.
    Human, until done: move a block between places (else, or a free
    s1/s2/top; not from the gripper): with 0.9 it moves, with 0.1 the human
    leaves for good (done) and nothing moves; wait: with 0.1 the human leaves.
    When done: a wait only (deterministic).
    """
    grip = 4

    def free(objs: tuple, p: int) -> bool:
        return p == 0 or p not in objs

    def put(objs: tuple, o: int, p: int) -> tuple:
        return objs[:o] + (p,) + objs[o + 1:]

    def moves(s: State) -> list[Move]:
        turn, done, objs = s
        if turn == ROBOT:
            out: list[Move] = [("wait", {(HUMAN, done, objs): 1.0})]
            holding = [o for o, p in enumerate(objs) if p == grip]
            if not holding:
                for o, p in enumerate(objs):
                    out.append((f"grasp {o}", _merge([(0.9, (HUMAN, done, put(objs, o, grip))),
                                                      (0.1, (HUMAN, done, objs))])))
            else:
                o = holding[0]
                for p in range(4):
                    if free(objs, p):
                        out.append((f"place {o} {p}", {(HUMAN, done, put(objs, o, p)): 1.0}))
            return out
        if done:
            return [("wait", {(ROBOT, done, objs): 1.0})]
        out = [("wait", _merge([(0.9, (ROBOT, False, objs)), (0.1, (ROBOT, True, objs))]))]
        for o, p in enumerate(objs):
            if p == grip:
                continue
            for q in range(4):
                if q != p and free(objs, q):
                    out.append((f"move {o} {q}", _merge([(0.9, (ROBOT, False, put(objs, o, q))),
                                                        (0.1, (ROBOT, True, objs))])))
        return out

    def labels(s: State) -> frozenset[str]:
        objs = s[2]
        out = set()
        if 1 in objs:
            out.add("support1")
        if 2 in objs:
            out.add("support2")
        if objs[2] == 3:
            out.add("blue_top")
        return frozenset(out)

    return Model("arch", (ROBOT, False, (1, 2, 0)), moves, labels)


# ---------------------------------------------------------------- values (for READMEs and tests)

def reach_values(ex: Explored, target: Callable[[State], bool], avoid: Callable[[State], bool]
                 = lambda s: False, robot_max: bool = True, tol: float = 1e-12,
                 max_iter: int = 100_000) -> list[float]:
    """Value of "reach ``target`` without visiting ``avoid`` first", by value iteration.

    The robot maximises (``robot_max``) or minimises, the human does the
    opposite; deadlocks are self-loops. The states where the maximiser wins
    almost surely are set to 1 first (:func:`almost_sure_region`, the Prob1
    precomputation), then Gauss-Seidel iteration from 0 converges to the
    value from below (the least fixpoint of the Bellman operator).
    """
    n = len(ex.states)
    tgt = [target(s) for s in ex.states]
    bad = [avoid(s) and not t for s, t in zip(ex.states, tgt)]
    maximiser = ROBOT if robot_max else HUMAN
    sure = almost_sure_region(ex, target, avoid, player=maximiser)
    succ = [[[(ex.index[t], p) for t, p in d.items()] for _, d in ch] for ch in ex.choices]
    v = [1.0 if t or a else 0.0 for t, a in zip(tgt, sure)]
    todo = [i for i in range(n) if not (tgt[i] or bad[i] or sure[i] or not succ[i])]
    for _ in range(max_iter):
        delta = 0.0
        for i in todo:
            vals = [sum(p * v[j] for j, p in c) for c in succ[i]]
            x = max(vals) if ex.states[i][0] == maximiser else min(vals)
            delta = max(delta, abs(x - v[i]))
            v[i] = x
        if delta < tol:
            return v
    raise RuntimeError("value iteration did not converge")


def almost_sure_region(ex: Explored, target: Callable[[State], bool],
                       avoid: Callable[[State], bool] = lambda s: False,
                       player: int = ROBOT) -> list[bool]:
    """States from which ``player`` reaches ``target`` (never visiting ``avoid`` before)
    with probability 1 against every strategy of the other player.

    The classic nested fixpoint for turn-based stochastic games (each choice
    is a random vertex), with P = the states of ``player``:
    nu Y. mu X. T | {s in P: some choice c with succ(c) <= Y and succ(c) meets X}
    | {s not in P: every choice c has succ(c) <= Y and succ(c) meets X}.
    """
    n = len(ex.states)
    tgt = [target(s) for s in ex.states]
    succ = [[list(ex.index[t] for t in d) for _, d in ch] or [[i]] for i, ch in enumerate(ex.choices)]
    robot = [s[0] == player for s in ex.states]
    y = [t or not avoid(s) for s, t in zip(ex.states, tgt)]
    while True:
        x = list(tgt)
        changed = True
        while changed:
            changed = False
            for i in range(n):
                if x[i] or not y[i]:
                    continue
                good = [all(y[j] for j in c) and any(x[j] for j in c) for c in succ[i]]
                if any(good) if robot[i] else all(good):
                    x[i] = True
                    changed = True
        if x == y:
            return y
        y = [a and b for a, b in zip(x, y)]


def cost_values(ex: Explored, target: Callable[[State], bool], cost: float = 1.0,
                tol: float = 1e-10, max_iter: int = 1_000_000) -> list[float]:
    """Rmin: the robot minimises, the human maximises the expected total cost to ``target``.

    +inf where the robot cannot force reaching the target almost surely
    (PRISM's convention); inside that region the robot keeps to choices that
    stay in it and the iteration runs from 0 (every action costs ``cost`` > 0).
    """
    n = len(ex.states)
    tgt = [target(s) for s in ex.states]
    region = almost_sure_region(ex, target)
    succ = [[[(ex.index[t], p) for t, p in d.items()] for _, d in ch] or [[(i, 1.0)]]
            for i, ch in enumerate(ex.choices)]
    robot = [s[0] == ROBOT for s in ex.states]
    v = [0.0] * n
    for _ in range(max_iter):
        delta = 0.0
        for i in range(n):
            if tgt[i] or not region[i]:
                continue
            vals = [cost + sum(p * v[j] for j, p in c) for c in succ[i]
                    if all(region[j] for j, _ in c)]
            x = min(vals) if robot[i] else max(vals)
            delta = max(delta, abs(x - v[i]))
            v[i] = x
        if delta < tol * max(1.0, max(v)):
            break
    return [v[i] if region[i] else float("inf") for i in range(n)]
