"""The explicit engine on games whose mixed-radix codes exceed 64 bits (interned states).

A small game must never be refused for its number of variables: here 65 boolean
variables (2^65 codes) and 16 reachable states, solved against the same game with only
the variables that move, and against the closed form.
"""

from __future__ import annotations

import pytest

from symsg.explicit.statespace import build_game_graph
from symsg.model.builder import GameBuilder


def _chain(extra: int, steps: int = 14):
    """x0 .. x{steps}: the robot sets x{i+1} after x{i} with probability 0.9, else breaks;
    ``extra`` more boolean variables that no enabled action ever changes."""
    b = GameBuilder(f"wide-{extra}")
    xs = [b.variable(f"x{i}", ["false", "true"], initial="true" if i == 0 else "false")
          for i in range(steps + 1)]
    broken = b.variable("broken", ["false", "true"], initial="false")
    idle = [b.variable(f"y{j}", ["false", "true"], initial="false") for j in range(extra)]
    for i in range(steps):
        b.action("robot", f"step{i}", guard=xs[i].eq("true") & xs[i + 1].eq("false") & broken.eq("false"),
                 outcomes=[(0.9, {xs[i + 1]: "true"}), (0.1, {broken: "true"})])
    for j, y in enumerate(idle):          # never enabled: y{j} stays false
        b.action("robot", f"flip{j}", guard=y.eq("true"), outcomes=[(1.0, {y: "false"})])
    b.action("human", "wait", guard=~broken.eq("true") | broken.eq("true"), outcomes=[(1.0, {})])
    return b.build(target=xs[steps].eq("true"))


def test_65_boolean_variables_are_solved():
    from symsg.api import Game

    wide, narrow = _chain(50), _chain(0)
    assert len(wide.variables) >= 65
    gw, gn = build_game_graph(wide), build_game_graph(narrow)
    assert gw.table is not None and gn.table is None        # interned vs mixed radix
    assert gw.num_states == gn.num_states and gw.num_transitions == gn.num_transitions
    assert gw.num_states < 64
    # the same states (the extra variables stay false), and index_of finds each back
    k = len(narrow.variables)
    wide_states = {gw.state(i) for i in range(gw.num_states)}
    assert {s[:k] for s in wide_states} == {gn.state(i) for i in range(gn.num_states)}
    assert all(not any(s[k:]) for s in wide_states)
    assert all(gw.index_of(gw.state(i)) == i for i in range(gw.num_states))
    assert gw.state(0) == tuple(wide.initial)
    assert gw.index_of(tuple(1 for _ in wide.variables)) is None
    res = Game(wide, "explicit").solve("pmax")
    assert res.value == pytest.approx(0.9 ** 14, abs=1e-6)
    assert res.value == pytest.approx(Game(narrow, "explicit").solve("pmax").value, abs=1e-9)


def test_wide_games_never_crash_the_other_engines():
    """The hybrid engine's 64-bit codes cannot number these states: it refuses them by
    name (an input error, not a crash), and auto, made to skip the explicit engine,
    finishes symbolically with the same certified value."""
    from symsg.auto import engine as auto
    from symsg.errors import ModelError
    from symsg import hybrid

    wide = _chain(50)
    with pytest.raises(ModelError, match="64 bits"):
        hybrid.solve(wide, "pmax", sound=True)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(auto, "EXPLICIT_STATES", 0)
        res = auto.solve(wide, "pmax", sound=True)
    assert res.engine == "auto(symbolic)" and res.certified
    assert res.lower - 1e-9 <= 0.9 ** 14 <= res.upper + 1e-9
