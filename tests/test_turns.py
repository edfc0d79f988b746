"""Turn models compiled into the IR (docs/semantics.md section 3), checked on hand-made cases."""

from fractions import Fraction
from pathlib import Path

import pytest

from symsg.errors import SemanticError
from symsg.frontend.pddl_ast import Turns
from symsg.frontend.pddl_parser import read_domain, read_problem
from symsg.model import semantics
from symsg.model.from_pddl import build_game
from symsg.model.ir import HUMAN, ROBOT, evaluate

DATA = Path(__file__).parent / "data" / "model"


def successors(action, state):
    """{successor: probability} of ``action`` in ``state`` (the reference semantics)."""
    return {s: p for p, s in semantics.successors(action, state)}


def tick(turns=None, domain=None):
    d = domain or read_domain(str(DATA / "tick" / "domain.pddl"))
    return build_game(d, read_problem(str(DATA / "tick" / "problem.pddl")), None, turns)


def enabled(game, state):
    return [a for a in game.actions if evaluate(a.guard, state)]


def owners(game, n, pick="wait"):
    """Owners of the first ``n`` moves when every player always waits."""
    state, seq = game.initial, []
    for _ in range(n):
        acts = [a for a in enabled(game, state) if pick in a.name]
        if not acts:
            seq.append(None)
            break
        assert {a.player for a in acts} == {state[game.turn_var]}
        seq.append("RH"[acts[0].player])
        (state,) = successors(acts[0], state)
    return "".join(s or "." for s in seq)


def test_default_is_alternate_robot_first():
    g = tick()
    assert [v.name for v in g.variables][:1] == ["turn"]
    assert sum(v.kind in ("turn", "counter", "flag") for v in g.variables) == 1
    assert owners(g, 6) == "RHRHRH"


def test_alternate_human_first():
    assert owners(tick(Turns("alternate", (), "human")), 5) == "HRHRH"


@pytest.mark.parametrize("r,h,first,expected", [
    (2, 1, "robot", "RRHRRHRRH"),
    (2, 1, "human", "HRRHRRH"),
    (1, 3, "robot", "RHHHRHHHR"),
    (3, 2, "robot", "RRRHHRRRHH"),
    (1, 1, "robot", "RHRH"),
])
def test_ratio_sequences_of_owners(r, h, first, expected):
    g = tick(Turns("ratio", (r, h), first))
    assert owners(g, len(expected)) == expected
    has_counter = any(v.name == "turn_count" for v in g.variables)
    assert has_counter == (max(r, h) > 1)


def test_ratio_counter_resets_when_control_changes():
    g = tick(Turns("ratio", (2, 3)))
    c = g.var_index("turn_count")
    state, seen = g.initial, []
    for _ in range(10):
        seen.append((state[g.turn_var], state[c]))
        act = [a for a in enabled(g, state) if "wait" in a.name][0]
        (state,) = successors(act, state)
    assert seen[:5] == [(ROBOT, 0), (ROBOT, 1), (HUMAN, 0), (HUMAN, 1), (HUMAN, 2)]
    assert seen[5] == (ROBOT, 0)


def test_human_stop_probabilities_and_robot_alone_afterwards():
    p = Fraction(1, 4)
    g = tick(Turns("human-stop", (p,)))
    f = g.var_index("human_stopped")
    rw = next(a for a in g.actions if a.name == "rwait r")
    hw = next(a for a in g.actions if a.name == "hwait h")
    (s1,) = successors(rw, g.initial)
    assert s1[g.turn_var] == HUMAN and s1[f] == 0
    dist = successors(hw, s1)
    assert len(dist) == 2
    stopped = next(s for s in dist if s[f] == 1)
    going = next(s for s in dist if s[f] == 0)
    assert dist[stopped] == pytest.approx(0.25) and dist[going] == pytest.approx(0.75)
    assert stopped[g.turn_var] == ROBOT and going[g.turn_var] == ROBOT
    # once stopped, the robot keeps the turn for good
    state = stopped
    for _ in range(3):
        (state,) = successors(rw, state)
        assert state[g.turn_var] == ROBOT and state[f] == 1
        assert not evaluate(hw.guard, state)
    # not stopped: the robot hands over as usual
    (back,) = successors(rw, going)
    assert back[g.turn_var] == HUMAN


@pytest.mark.parametrize("k,first,expected", [
    (2, "robot", "RHRHRRRR"),
    (2, "human", "HRHRRR"),
    (0, "robot", "RRRR"),
    (0, "human", "RRR"),
])
def test_human_budget_exhaustion(k, first, expected):
    g = tick(Turns("human-budget", (k,), first))
    assert owners(g, len(expected)) == expected
    if k == 0:
        assert all(a.player == ROBOT for a in g.actions)


def test_pass_only_when_stuck():
    # the robot can only finish (once); afterwards it is stuck
    d = read_domain(str(DATA / "tick" / "domain.pddl"))
    from dataclasses import replace
    d = replace(d, actions=tuple(a for a in d.actions if a.name != "rwait"))
    plain = tick(domain=d)
    passing = tick(Turns("alternate", (), "robot", True), domain=d)
    # without passing: robot finishes, human waits, then the robot is in a deadlock
    s = plain.initial
    for name in ("finish r", "hwait h"):
        (s,) = successors(next(a for a in plain.actions if a.name == name), s)
    assert enabled(plain, s) == []
    # with passing: the same state offers exactly the robot's pass, which hands over
    s = passing.initial
    assert [a.name for a in enabled(passing, s)] == ["finish r"]
    for name in ("finish r", "hwait h"):
        (s,) = successors(next(a for a in passing.actions if a.name == name), s)
    acts = enabled(passing, s)
    assert [a.name for a in acts] == ["<pass robot>"]
    (s2,) = successors(acts[0], s)
    assert s2[passing.turn_var] == HUMAN and s2[1:] == s[1:]


@pytest.mark.parametrize("turns", [
    Turns("ratio", (0, 1)),
    Turns("ratio", (2, Fraction(1, 2))),
    Turns("human-stop", (Fraction(3, 2),)),
    Turns("human-stop", (Fraction(-1, 2),)),
    Turns("human-budget", (-1,)),
    Turns("human-budget", (1, 2)),
    Turns("round-robin", ()),
    Turns("alternate", (), "nobody"),
])
def test_turn_parameters_out_of_range(turns):
    with pytest.raises(SemanticError):
        tick(turns)
