"""Playing a robot strategy against a human model, step by step or Monte-Carlo.

Human models: ``random`` (uniform among the enabled actions), ``adversarial``
(the human's optimal counter-strategy, computed by solving the game), and
``interactive`` (a person chooses at a prompt). The robot follows its
strategy; where the strategy has no entry (a state outside the computed
region), it picks its first enabled action and the trace says so.

A Monte-Carlo estimate counts the runs that reach an accepting automaton state
within the step bound, with a Wilson 95% interval; with the adversarial human
it must agree with the computed Pmax value (tests check that).
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field
from typing import Callable, TextIO

from symsg.errors import InputError
from symsg.model import semantics as sem
from symsg.model.ir import ROBOT, Game

HUMAN_MODELS = ("random", "adversarial", "interactive")


@dataclass
class Step:
    player: str
    action: str
    outcome_prob: float
    changes: list[str]
    q: int
    note: str = ""


@dataclass
class Run:
    steps: list[Step] = field(default_factory=list)
    accepted: bool = False
    deadlocked: bool = False


def _pick(dist, rng: random.Random):
    r = rng.random()
    acc = 0.0
    for p, s in dist:
        acc += p
        if r < acc:
            return p, s
    return dist[-1]


def simulate_run(game: Game, robot, human: Callable, rng: random.Random, steps: int) -> Run:
    """One play of at most ``steps`` actions; ``human(state, q, actions) -> Action``."""
    state, q = sem.initial_product(game)
    run = Run()
    acc = game.automaton.accepting
    for _ in range(steps):
        if q in acc:
            run.accepted = True
            return run
        actions = sem.enabled(game, state)
        player = sem.owner(game, state)
        note = ""
        if not actions:
            run.deadlocked = True
            return run
        if player == ROBOT:
            name = robot.action(state, q) if robot is not None else None
            chosen = next((a for a in actions if a.name == name), None)
            if chosen is None:
                chosen = actions[0]
                note = "no strategy entry here: first enabled action"
        else:
            chosen = human(state, q, actions)
        p, nxt = _pick(sem.successors(chosen, state), rng)
        q2 = sem.automaton_step(game, q, nxt)
        run.steps.append(Step(("robot", "human")[player], chosen.name, p,
                              sem.changed_atoms(game, state, nxt), q2, note))
        state, q = nxt, q2
    run.accepted = q in acc
    return run


def random_human(rng: random.Random):
    return lambda state, q, actions: rng.choice(actions)


def strategy_human(strategy, rng: random.Random):
    def choose(state, q, actions):
        name = strategy.action(state, q) if strategy is not None else None
        for a in actions:
            if a.name == name:
                return a
        return rng.choice(actions)
    return choose


def interactive_human(game: Game, inp: TextIO, out: TextIO, render: Callable | None = None):
    """A person picks the human's actions: the legal ones are listed and numbered."""
    def choose(state, q, actions):
        if render is not None:
            out.write(render(game, state) + "\n")
        out.write("Your move (human). Legal actions:\n")
        for i, a in enumerate(actions, 1):
            out.write(f"  {i:>3}) {a.name}\n")
        while True:
            out.write(f"choose 1-{len(actions)}: ")
            out.flush()
            line = inp.readline()
            if not line:
                raise InputError("input ended before the game did")
            line = line.strip()
            if line.isdigit() and 1 <= int(line) <= len(actions):
                return actions[int(line) - 1]
            match = [a for a in actions if a.name == line]
            if match:
                return match[0]
            out.write(f"  '{line}' is not one of the numbers 1-{len(actions)}; try again\n")
    return choose


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def render_state(game: Game, state) -> str:
    """The state for a person: a board for tic-tac-toe, a location table for pick-and-place.

    Tic-tac-toe is recognised by nine cell variables whose atoms are ``(empty cRC)`` /
    ``(mark cRC P)``; otherwise every current atom ``(pred thing place)`` is listed under its
    place, which gives the pick-and-place domains' "what is where" table.
    """
    atoms = []
    for v, x in zip(game.variables, state):
        a = v.atoms[x] if v.atoms and x < len(v.atoms) else None
        if a is None and v.kind == "atom" and x == 1:
            a = f"({v.name})"
        if a:
            atoms.append(a.strip("()").split())
    cells = {}
    for parts in atoms:
        if parts[0] == "mark" and len(parts) == 3:
            cells[parts[1]] = "X" if parts[2].startswith("r") else "O"
        elif parts[0] == "empty" and len(parts) == 2:
            cells[parts[1]] = " "
    turn = game.variables[game.turn_var].values[state[game.turn_var]]
    if len(cells) == 9:
        keys = sorted(cells)
        rows = [" " + " | ".join(cells[k] for k in keys[3 * r:3 * r + 3]) for r in range(3)]
        return "\n---+---+---\n".join(rows) + f"\n(X robot, O human; {turn} to move)"
    places: dict[str, list[str]] = {}
    other = []
    for parts in atoms:
        if len(parts) == 3:
            places.setdefault(parts[2], []).append(parts[1] if parts[0] in ("at", "agent-at")
                                                   else f"{parts[0]}:{parts[1]}")
        else:
            other.append("(" + " ".join(parts) + ")")
    width = max([len("place")] + [len(k) for k in places])
    lines = [f"  {'place':<{width}}  contents"]
    lines += [f"  {k:<{width}}  {' '.join(sorted(v))}" for k, v in sorted(places.items())]
    if other:
        lines.append("  also true: " + " ".join(other))
    lines.append(f"  ({turn} to move)")
    return "\n".join(lines)
