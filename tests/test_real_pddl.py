"""PDDL as public files write it: MA-PDDL's `agent` type, undeclared parent types,
add-and-delete of one atom, repeated and shadowing variable names (docs/pddl.md)."""

from __future__ import annotations

import pytest

from symsg.api import Game
from symsg.frontend import pddl_ast as A
from symsg.frontend.pddl_check import check_domain
from symsg.frontend.pddl_format import format_domain
from symsg.frontend.pddl_parser import parse_domain, parse_problem
from symsg.model.build import build_game


def _value(domain_text, problem_text, objective="pmax", engine="explicit"):
    g = build_game(parse_domain(domain_text), parse_problem(problem_text))
    return Game(g, engine).solve(objective).value, g


# ---------------------------------------------------------------- MA-PDDL's agent type

MA = """
(define (domain relay)
  (:requirements :typing :multi-agent)
  (:types robot human - agent  box)
  (:predicates (at ?b - box) (seen ?a - agent))
  (:action push :agent ?r - robot :parameters (?b - box) :effect (at ?b))
  (:action look :agent ?h - human :parameters (?b - box) :precondition (at ?b) :effect (seen ?h))
  (:action idle :agent ?h - human))
"""
MA_PROBLEM = """
(define (problem relay-1) (:domain relay) (:objects r - robot h - human b - box)
  (:init) (:goal (and (at b) (seen h))))
"""


def test_agent_is_a_predefined_type():
    d = parse_domain(MA)
    assert check_domain(d) == []                          # no warning for 'agent'
    agent = next(t for t in d.types if t.name == "agent")
    assert agent.implicit and agent.parents == ("object",)
    value, g = _value(MA, MA_PROBLEM)
    assert g.players == ("robot", "human")
    # the human may idle for ever: the robot cannot force (seen h)
    assert value == 0.0
    assert _value(MA, MA_PROBLEM.replace("(seen h)", "(at b)"))[0] == 1.0


def test_agent_used_only_as_a_parameter_type():
    d = parse_domain(MA.replace("robot human - agent", "robot human").replace(
        "(seen ?a - agent)", "(seen ?a - agent) (ok)"))
    assert any(t.name == "agent" and t.implicit for t in d.types)


def test_format_round_trip_keeps_implicit_types_implicit():
    d = parse_domain(MA)
    text = format_domain(d)
    assert "agent -" not in text.replace("- agent", "")   # not declared by the printer
    assert parse_domain(text) == d


# ---------------------------------------------------------------- undeclared parent type

PARENT = """
(define (domain depot)
  (:requirements :typing)
  (:types truck hoist - locatable  place)
  (:predicates (at ?x - locatable ?p - place))
  (:action drive :parameters (?t - truck ?a ?b - place) :precondition (at ?t ?a)
    :effect (and (not (at ?t ?a)) (at ?t ?b))))
"""


def test_an_undeclared_parent_type_is_a_subtype_of_object_with_a_warning():
    d = parse_domain(PARENT, "depot.pddl")
    warnings = check_domain(d)
    assert len(warnings) == 1
    w = warnings[0]
    assert "type 'locatable' is used as a parent but not declared" in w.message
    assert (w.span.line, w.span.col) == (4, 25)
    problem = """(define (problem p) (:domain depot) (:objects t - truck x y - place)
                   (:init (at t x)) (:goal (at t y)))"""
    assert _value(PARENT, problem)[0] == 1.0


def test_a_misspelt_parent_still_gets_a_did_you_mean():
    text = PARENT.replace("(:types truck hoist - locatable  place)",
                          "(:types locatable place - object truck hoist - locatabel)")
    w = check_domain(parse_domain(text))
    assert len(w) == 1 and "did you mean 'locatable'?" in w[0].render()


def test_an_undeclared_type_of_a_parameter_is_still_an_error():
    from symsg.errors import SemanticError

    with pytest.raises(SemanticError, match="unknown type 'truk'"):
        parse_domain(PARENT.replace("?t - truck", "?t - truk"))


# ---------------------------------------------------------------- add and delete

ADD_DELETE = """
(define (domain printer)
  (:requirements :strips :probabilistic-effects)
  (:predicates (ready) (done) (jammed))
  (:action cycle
    :precondition (not (done))
    :effect (and (not (ready)) (done)
                 (probabilistic 1/4 (jammed) 3/4 (ready)))))
"""
ADD_DELETE_PROBLEM = "(define (problem p) (:domain printer) (:init) (:goal (and (ready) (done))))"


def test_add_and_delete_is_delete_then_add_with_a_warning():
    d = parse_domain(ADD_DELETE)
    w = check_domain(d)
    assert any("both adds and deletes (ready)" in x.message and "the delete comes first" in x.message
               for x in w)
    # the 3/4 branch adds (ready), which the unconditional delete does not cancel
    for engine in ("explicit", "symbolic"):
        assert _value(ADD_DELETE, ADD_DELETE_PROBLEM, engine=engine)[0] == pytest.approx(0.75)


def test_add_and_delete_in_one_and():
    text = ADD_DELETE.replace("(probabilistic 1/4 (jammed) 3/4 (ready))", "(ready)")
    assert any("adds and deletes (ready)" in x.message for x in check_domain(parse_domain(text)))
    assert _value(text, ADD_DELETE_PROBLEM)[0] == 1.0


# ---------------------------------------------------------------- variable names

SHADOW = """
(define (domain shadow) (:requirements :adl)
  (:types thing)
  (:predicates (p ?x - thing) (q ?x - thing) (in ?x ?x - thing))
  (:action a :parameters (?x - thing)
    :precondition (and (p ?x) (exists (?x - thing) (q ?x)))
    :effect (and (forall (?x - thing) (not (q ?x))) (in ?x ?x))))
"""


def test_repeated_names_in_a_predicate_declaration_are_accepted():
    d = parse_domain(SHADOW)
    assert [p.name for p in d.predicates[2].params] == ["x", "x"]


@pytest.mark.parametrize("init,goal,expected", [
    ("(p a) (q b)", "(in a a)", 1.0),            # exists ?x binds b, not the parameter a
    ("(p a) (q a)", "(in a a)", 1.0),
    ("(p a)", "(in a a)", 0.0),                  # no q at all: the exists fails
    ("(p a) (q a) (q b)", "(and (in a a) (not (q b)))", 1.0),   # forall ?x deletes every q
])
def test_a_quantified_variable_shadows_a_parameter(init, goal, expected):
    problem = f"(define (problem s) (:domain shadow) (:objects a b - thing) (:init {init}) (:goal {goal}))"
    assert _value(SHADOW, problem)[0] == expected


def test_parser_ast_marks_no_declared_type_implicit():
    d = parse_domain(MA)
    assert [t.name for t in d.types if not t.implicit] == ["robot", "human", "box"]
    assert A.TypeDecl("agent") == next(t for t in d.types if t.name == "agent")
