"""Reference (one state at a time) semantics of the game IR.

The engines implement :mod:`symsg.model.ir`'s rules vectorised or on decision
diagrams; this module implements them plainly, for simulation, for
interactive play and as the oracle of tests. Nothing here is fast.
"""

from __future__ import annotations

from symsg.model.ir import Action, Game, evaluate

State = tuple[int, ...]


def owner(game: Game, state: State) -> int:
    """The player to move in ``state`` (0 robot, 1 human)."""
    return state[game.turn_var]


def enabled(game: Game, state: State) -> list[Action]:
    """The actions enabled in ``state`` (empty for a deadlock)."""
    return [a for a in game.actions if evaluate(a.guard, state)]


def apply_outcome(assigns, state: State) -> State:
    """The successor of ``state`` under one outcome: first matching assignment per variable wins."""
    new = list(state)
    done: set[int] = set()
    for asg in assigns:
        if asg.var in done:
            continue
        if evaluate(asg.cond, state):
            new[asg.var] = asg.value
            done.add(asg.var)
    return tuple(new)


def successors(action: Action | None, state: State) -> list[tuple[float, State]]:
    """Distribution over successors (merged, in first-occurrence order); None = deadlock loop."""
    if action is None:
        return [(1.0, state)]
    dist: dict[State, float] = {}
    for o in action.outcomes:
        s2 = apply_outcome(o.assigns, state)
        dist[s2] = dist.get(s2, 0.0) + o.prob
    return [(p, s) for s, p in dist.items()]


def automaton_step(game: Game, q: int, state: State) -> int:
    return game.automaton.step(q, state)


def initial_product(game: Game) -> tuple[State, int]:
    s0 = tuple(game.initial)
    return s0, automaton_step(game, game.automaton.initial, s0)


def changed_atoms(game: Game, before: State, after: State) -> list[str]:
    """Human-readable ``var: old -> new`` for every variable that changed."""
    out = []
    for v, a, b in zip(game.variables, before, after):
        if a != b:
            out.append(f"{v.name}: {v.values[a]} -> {v.values[b]}")
    return out
