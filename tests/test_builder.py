"""GameBuilder and the reference IR semantics, checked against docs/semantics.md's published sizes."""

from collections import deque

import pytest

from symsg import GameBuilder, InputError
from symsg.examples import tictactoe_builder
from symsg.model import semantics as sem


def explore(game):
    """Naive BFS with the reference semantics: (states, choices, transitions, deadlocks)."""
    s0 = tuple(game.initial)
    seen = {s0}
    queue = deque([s0])
    choices = transitions = deadlocks = 0
    while queue:
        s = queue.popleft()
        acts = sem.enabled(game, s)
        if not acts:
            deadlocks += 1
            acts = [None]
        for a in acts:
            choices += 1
            for _, s2 in sem.successors(a, s):
                transitions += 1
                if s2 not in seen:
                    seen.add(s2)
                    queue.append(s2)
    return len(seen), choices, transitions, deadlocks


@pytest.mark.slow   # 10 s of pure-Python search; test_library compares this game with the PDDL one
def test_tictactoe_built_in_python_has_the_published_size():
    game = tictactoe_builder.build()
    states, choices, transitions, deadlocks = explore(game)
    # docs/semantics.md 5.3: 5,478 states, 958 without a move; 17,125 choices and 33,549
    # transitions counting the deadlock self-loops
    assert (states, deadlocks, choices, transitions) == (5478, 958, 17125, 33549)


def test_builder_outcomes_and_turns():
    b = GameBuilder("toy")
    pos = b.variable("pos", ["a", "b", "goal"], initial="a")
    b.action("robot", "advance", guard=pos.eq("a"), outcomes=[(0.9, {pos: "b"}), (0.1, {})])
    b.action("human", "wait", outcomes=[(1.0, {})])
    game = b.build(target=pos.eq("goal"))
    s0 = tuple(game.initial)
    (a,) = sem.enabled(game, s0)
    dist = dict((s, p) for p, s in sem.successors(a, s0))
    assert dist == {(1, 1): 0.9, (1, 0): 0.1}        # (turn=human, pos=b) / (turn=human, pos=a)
    assert [x.name for x in sem.enabled(game, (1, 0))] == ["wait"]


def test_builder_rejects_bad_probabilities_and_values():
    b = GameBuilder()
    v = b.variable("v", 2)
    with pytest.raises(InputError, match="sum to 1"):
        b.action("robot", "x", outcomes=[(0.5, {v: 1}), (0.6, {})])
    with pytest.raises(InputError, match="no value"):
        v.eq("7")
    with pytest.raises(InputError, match="player"):
        b.action("nobody", "x")
