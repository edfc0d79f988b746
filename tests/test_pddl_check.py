"""Semantic checks beyond the bad-file corpus: typing against brute force, agents, effects."""

from __future__ import annotations

import pytest
from hypothesis import given, strategies as st

from symsg.errors import SemanticError
from symsg.frontend.pddl_check import check_domain, check_problem
from symsg.frontend.pddl_parser import parse_domain, parse_problem
from symsg.model.from_pddl import build_game
from symsg.model.ir import HUMAN, ROBOT

HEAD = "(define (domain d) (:requirements :adl :probabilistic-effects :action-costs)"


def _domain(body: str, types: str = "robot human block - object") -> str:
    return f"{HEAD} (:types {types}) (:predicates (p ?x - block) (q ?x - block) (r)) {body})"


def _action(effect: str = "(r)", pre: str = "(r)", agent: str = "robot", params: str = "?b - block") -> str:
    return (f"(:action a :agent ?ag - {agent} :parameters ({params}) :precondition {pre} "
            f":effect {effect})")


# ---------------------------------------------------------------- typing vs brute force

@given(st.lists(st.integers(0, 10), min_size=1, max_size=6), st.data())
def test_object_types_in_init_match_a_brute_force_subtype_relation(parents, data):
    # type t{i} has parent t{parents[i]} if that index is smaller (a forest), else object
    parent = {f"t{i}": (f"t{p}" if p < i else "object") for i, p in enumerate(parents)}
    names = list(parent)
    want = data.draw(st.sampled_from(names))
    have = data.draw(st.sampled_from(names))

    def is_subtype(a: str, b: str) -> bool:
        while a != "object":
            if a == b:
                return True
            a = parent[a]
        return False

    types = " ".join(f"{t} - {parent[t]}" for t in names) + " robot human"
    dom = parse_domain(f"(define (domain d) (:requirements :typing) (:types {types}) "
                       f"(:predicates (p ?x - {want})))")
    prob = parse_problem(f"(define (problem x) (:domain d) (:objects o - {have}) (:init (p o)))")
    if is_subtype(have, want):
        check_problem(dom, prob)
    else:
        with pytest.raises(SemanticError, match="must be of type"):
            check_problem(dom, prob)


# ---------------------------------------------------------------- agents

@pytest.mark.parametrize("parent,player", [("robot", ROBOT), ("human", HUMAN)])
def test_agent_subtypes_are_players(parent, player):
    text = _domain(_action(agent="arm"), types=f"robot human block - object arm - {parent}")
    domain = parse_domain(text)
    assert check_domain(domain) == []
    problem = parse_problem("(define (problem x) (:domain d) (:objects a1 - arm b1 - block) "
                            "(:init (r)) (:goal (p b1)))")
    game = build_game(domain, problem, None)
    assert [(a.name, a.player) for a in game.actions] == [("a a1 b1", player)]


def test_agent_of_neither_player_is_an_error():
    text = _domain(_action(agent="arm"), types="robot human block - object arm - block")
    with pytest.raises(SemanticError, match="neither robot nor human"):
        parse_domain(text)


def test_agent_of_both_players_is_an_error():
    text = _domain(_action().replace("- robot", "- (either robot human)"))
    with pytest.raises(SemanticError, match="both robot and human"):
        parse_domain(text)


# ---------------------------------------------------------------- effects

@pytest.mark.parametrize("effect,ok", [
    ("(probabilistic 0.5 (p ?b) 0.5 (not (p ?b)))", True),
    ("(and (p ?b) (when (r) (not (p ?b))))", True),
    ("(and (p ?b) (not (q ?b)))", True),
    ("(probabilistic 1/3 (r) 1/3 (r) 1/3 (r))", True),
    ("(probabilistic 0.5 (r) 0.5000000001 (r))", True),        # within the 1e-9 tolerance
    ("(probabilistic 0.5 (r) 0.50000001 (r))", False),
    ("(probabilistic 0 (r))", True),
    ("(forall (?c - block) (when (p ?c) (not (p ?c))))", True),
    ("(forall (?c - block) (p ?d))", False),
    ("(and (increase (total-cost) 0.5))", True),
])
def test_effect_checks(effect, ok):
    text = _domain(_action(effect))
    if ok:
        parse_domain(text)
    else:
        with pytest.raises(SemanticError):
            parse_domain(text)


@pytest.mark.parametrize("effect", [
    "(and (p ?b) (not (p ?b)))",
    "(and (p ?b) (and (r) (not (p ?b))))",
    "(and (p ?b) (probabilistic 0.5 (not (p ?b))))",
])
def test_add_and_delete_in_one_outcome_is_a_warning(effect):
    from symsg.frontend.pddl_check import check_domain

    warnings = check_domain(parse_domain(_domain(_action(effect))))
    assert [w.message for w in warnings if "adds and deletes (p ?b)" in w.message]
    assert all(w.span is not None for w in warnings)


def test_quantified_variables_are_scoped():
    good = _domain(_action(pre="(exists (?c - block) (p ?c))", params=""))
    parse_domain(good)
    bad = _domain(_action(pre="(and (exists (?c - block) (p ?c)) (q ?c))", params=""))
    with pytest.raises(SemanticError, match=r"undeclared variable '\?c'"):
        parse_domain(bad)


# ---------------------------------------------------------------- problems

def test_metric_needs_action_costs():
    dom = parse_domain("(define (domain d) (:requirements :typing) (:types robot human) (:predicates (r)))")
    prob = parse_problem("(define (problem x) (:domain d) (:init) (:metric minimize (total-cost)))")
    with pytest.raises(SemanticError, match="no action costs"):
        check_problem(dom, prob)


def test_goal_quantifiers_range_over_objects():
    dom = parse_domain(_domain(_action()))
    prob = parse_problem("(define (problem x) (:domain d) (:objects b1 b2 - block) (:init) "
                         "(:goal (forall (?b - block) (p ?b))))")
    assert check_problem(dom, prob) == []


def test_problem_requirements_count_for_warnings():
    dom = parse_domain("(define (domain d) (:requirements :typing) (:types robot human block) "
                       "(:predicates (p ?x - block)))")
    text = "(define (problem x) (:domain d) {req} (:objects b - block) (:init) (:goal (not (p b))))"
    warned = check_problem(dom, parse_problem(text.format(req="")))
    assert [w.message for w in warned] == ["this uses :negative-preconditions, which the file does not declare"]
    assert check_problem(dom, parse_problem(text.format(req="(:requirements :negative-preconditions)"))) == []
