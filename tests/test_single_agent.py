"""Single-agent domains (no action has an :agent): the robot owns every action, an MDP.

The shipped IPPC-style examples (flat-tire, servers) and small PPDDL files written here
are solved by the symbolic and explicit engines and compared with a brute-force value
iteration over an MDP coded by hand from the domain's prose (it shares nothing with
symsg's grounding), so a wrong reading of conditional, nested or universal
probabilistic effects changes the value.
"""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from fractions import Fraction

import pytest

import symsg
from symsg.api import Game, examples_dir
from symsg.errors import SemanticError
from symsg.frontend.pddl_parser import parse_domain, parse_problem
from symsg.model.from_pddl import build_game


def value_iteration(initial, actions, goal, cost=None, sweeps=20000, tol=1e-13):
    """Brute force: max probability of reaching ``goal`` (or, with ``cost``, the least
    expected cost, every state assumed to reach it almost surely) over the states
    reachable from ``initial``; ``actions(s)`` lists distributions {successor: p}."""
    states, todo = {initial}, [initial]
    while todo:
        s = todo.pop()
        if goal(s):
            continue
        for dist in actions(s):
            for t in dist:
                if t not in states:
                    states.add(t)
                    todo.append(t)
    v = {s: (1.0 if goal(s) else 0.0) if cost is None else 0.0 for s in states}
    for _ in range(sweeps):
        change = 0.0
        for s in states:
            if goal(s):
                continue
            qs = [sum(p * v[t] for t, p in d.items()) + (0.0 if cost is None else cost)
                  for d in actions(s)]
            new = (max(qs) if cost is None else min(qs)) if qs else (0.0 if cost is None else float("inf"))
            change = max(change, abs(new - v[s]))
            v[s] = new
        if change < tol:
            break
    return v[initial]


def _add(dist, state, p):
    if p > 0:
        dist[state] = dist.get(state, 0.0) + p


# ---------------------------------------------------------------- flat-tire (examples/)

LINKS = {"home": ["depot"], "depot": ["town", "farm"], "farm": ["town"]}
ROUGH = {("depot", "town")}


def flat_tire_actions(s):
    """State (car place, tyre ok, carrying the spare, spare still at the depot)."""
    at, ok, carrying, spare_at_depot = s
    out = []
    if ok:
        for to in LINKS.get(at, []):
            flat = 0.5 if (at, to) in ROUGH else 0.2
            d = {}
            _add(d, (to, False, carrying, spare_at_depot), flat)
            _add(d, (to, True, carrying, spare_at_depot), 1 - flat)
            out.append(d)
    if at == "depot" and spare_at_depot and not carrying:
        out.append({(at, ok, True, False): 1.0})
    if carrying and not ok:
        d = {}
        _add(d, (at, True, False, spare_at_depot), 0.8)        # fitted
        _add(d, (at, False, False, spare_at_depot), 0.1)       # fumbled and dropped
        _add(d, (at, False, True, spare_at_depot), 0.1)        # fumbled
        out.append(d)
    return out


def _solve(problem_path, engine, objective=None):
    return symsg.load(problem_path).build(engine).solve(objective)


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_flat_tire_example_matches_brute_force(engine):
    brute = value_iteration(("home", True, False, True), flat_tire_actions,
                            lambda s: s[0] == "town")
    res = _solve(examples_dir() / "flat-tire" / "problem.pddl", engine, "pmax")
    assert 0.5 < brute < 1
    assert res.value == pytest.approx(brute, abs=1e-5)
    assert res.stats["players"] == ["robot"]


# ---------------------------------------------------------------- servers (examples/)

MACHINES = ("a", "b", "c")
NEIGHBOURS = {"a": ("b",), "b": ("a", "c"), "c": ("b",)}


def servers_actions(up):
    """State: the frozenset of machines that are up."""
    out = []
    for m in MACHINES:
        if m in up:
            continue
        hit = [n for n in NEIGHBOURS[m] if n in up]
        d = {}
        for m_up, downs in itertools.product((True, False), itertools.product((True, False), repeat=len(hit))):
            p = 0.9 if m_up else 0.1
            for down in downs:
                p *= 0.25 if down else 0.75
            after = (set(up) - {n for n, down in zip(hit, downs) if down}) | ({m} if m_up else set())
            _add(d, frozenset(after), p)
        out.append(d)
    return out


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_servers_example_rmin_matches_brute_force(engine):
    brute = value_iteration(frozenset(), servers_actions, lambda s: len(s) == 3, cost=1.0)
    res = _solve(examples_dir() / "servers" / "problem.pddl", engine)   # :metric -> rmin
    assert res.objective == "rmin"
    assert brute > 3
    assert res.value == pytest.approx(brute, rel=1e-5)


# ---------------------------------------------------------------- hand-written PPDDL here

TRIANGLE = """
(define (domain hops)
  (:requirements :typing :conditional-effects :probabilistic-effects :negative-preconditions)
  (:types cell)
  (:predicates (at ?c - cell) (next ?c ?d - cell) (broken) (slippery ?c - cell) (spare))
  (:action hop
    :parameters (?c ?d - cell)
    :precondition (and (at ?c) (next ?c ?d) (not (broken)))
    :effect (probabilistic
               3/4 (and (not (at ?c)) (at ?d)
                        (when (slippery ?d) (probabilistic 1/3 (broken))))
               1/8 (broken)))
  (:action repair
    :precondition (and (broken) (spare))
    :effect (and (not (broken)) (not (spare)))))
"""

TRIANGLE_PROBLEM = """
(define (problem hops-4) (:domain hops)
  (:objects c0 c1 c2 c3 - cell)
  (:init (at c0) (next c0 c1) (next c1 c2) (next c2 c3) (next c0 c2) (slippery c2) (spare))
  (:goal (at c3)))
"""


def hops_actions(s):
    """(cell index, broken, spare): hop moves w.p. 3/4 (then a slippery target breaks w.p.
    1/3), breaks in place w.p. 1/8, does nothing w.p. 1/8."""
    at, broken, spare = s
    nxt = {0: (1, 2), 1: (2,), 2: (3,)}
    out = []
    if not broken:
        for d in nxt.get(at, ()):
            dist = {}
            if d == 2:
                _add(dist, (d, True, spare), 0.75 / 3)
                _add(dist, (d, False, spare), 0.75 * 2 / 3)
            else:
                _add(dist, (d, False, spare), 0.75)
            _add(dist, (at, True, spare), 0.125)
            _add(dist, (at, False, spare), 0.125)
            out.append(dist)
    if broken and spare:
        out.append({(at, False, False): 1.0})
    return out


def _game(domain_text, problem_text, turns=None):
    return build_game(parse_domain(domain_text), parse_problem(problem_text), turns=turns)


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_nested_conditional_probabilistic_effects_match_brute_force(engine):
    g = _game(TRIANGLE, TRIANGLE_PROBLEM)
    brute = value_iteration((0, False, True), hops_actions, lambda s: s[0] == 3)
    res = Game(g, engine).solve("pmax")
    assert 0.3 < brute < 0.95
    assert res.value == pytest.approx(brute, abs=1e-5)


def test_the_game_is_an_mdp_that_the_robot_plays_alone():
    g = _game(TRIANGLE, TRIANGLE_PROBLEM)
    assert g.players == ("robot",) and g.info["players"] == ["robot"]
    assert g.info["turn_model"] == "robot-only"
    assert {a.player for a in g.actions} == {0}
    # the turn variable never changes: the robot moves every step
    assert all(asg.var != g.turn_var for a in g.actions for o in a.outcomes for asg in o.assigns)
    assert g.initial[g.turn_var] == 0
    two = symsg.load(examples_dir() / "arch" / "problem.pddl").build("explicit").ir
    assert two.players == ("robot", "human")


def test_an_ltlf_task_on_a_single_agent_domain():
    """F(at c2) & G !(broken): never broken on the way to c2 (the goal is not the task)."""
    from symsg.logic.spec import parse_spec

    spec = parse_spec("F (at c2) & G !(broken)")
    d, p = parse_domain(TRIANGLE), parse_problem(TRIANGLE_PROBLEM)
    g = build_game(d, p, spec)
    res = Game(g, "explicit").solve("pmax")
    # direct hop c0 -> c2: 3/4 * 2/3 per try, a 1/8 chance to retry; via c1: 3/4 then 3/4*2/3
    direct = (0.75 * 2 / 3) / (1 - 0.125)
    via = (0.75 / (1 - 0.125)) * direct
    assert res.value == pytest.approx(max(direct, via), abs=1e-6)


MIXED = """
(define (domain mixed) (:requirements :typing) (:types robot human place)
  (:predicates (at ?p - place))
  (:action go :agent ?r - robot :parameters (?p - place) :effect (at ?p))
  (:action look :parameters (?p - place) :precondition (at ?p)))
"""


def test_mixing_actions_with_and_without_agent_is_an_error():
    with pytest.raises(SemanticError, match="action 'look' has no agent") as exc:
        parse_domain(MIXED)
    text = exc.value.render()
    assert "'go'" in text and "every action an agent or none" in text
    assert exc.value.span.line == 5


def test_a_turn_model_for_a_single_agent_domain_is_an_error():
    problem = TRIANGLE_PROBLEM.replace("(:goal (at c3)))", "(:goal (at c3)) (:turns (ratio 2 1)))")
    with pytest.raises(SemanticError, match="no action of the domain has an :agent") as exc:
        _game(TRIANGLE, problem)
    assert exc.value.span is not None and exc.value.span.line == 5
    from symsg.frontend.pddl_parser import parse_turns_option

    with pytest.raises(SemanticError, match="--turns sets a turn model"):
        _game(TRIANGLE, TRIANGLE_PROBLEM, turns=parse_turns_option("alternate"))


def test_cli_json_says_players_robot(tmp_path):
    out = subprocess.run([sys.executable, "-m", "symsg", "solve",
                          str(examples_dir() / "flat-tire" / "problem.pddl"), "--engine",
                          "explicit", "--json"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["players"] == ["robot"]


def test_exact_fractions_still_sum_to_one():
    """The nested branch 0.2 * (0.5 + rest 0.5) leaves fit-spare's outcomes summing to 1."""
    g = symsg.load(examples_dir() / "flat-tire" / "problem.pddl").build("explicit").ir
    fit = next(a for a in g.actions if a.schema == "fit-spare")
    assert sorted(o.prob for o in fit.outcomes) == pytest.approx(sorted([0.8, 0.1, 0.1]))
    assert sum(Fraction(o.prob).limit_denominator(100) for o in fit.outcomes) == 1
