"""Mutex groups (Helmert 2009 style invariants): the groups we expect, and no unsound ones."""

from pathlib import Path

from symsg.frontend.pddl_parser import parse_domain, parse_problem, read_domain, read_problem
from symsg.model.from_pddl import build_game

DATA = Path(__file__).parent / "data" / "model"


def groups(name=None, domain=None, problem=None):
    if name is not None:
        domain = read_domain(str(DATA / name / "domain.pddl"))
        problem = read_problem(str(DATA / name / "problem.pddl"))
    g = build_game(domain, problem)
    return {frozenset(x["atoms"]): x["none"] for x in g.info["mutex_groups"]}, g


def test_pickplace_object_at_one_place_and_agents_at_one_location():
    found, game = groups("pickplace")
    locs = ["l2", "l3", "l4", "l5"]
    for o in ("o0", "o1"):
        expect = {f"(at {o} {l})" for l in locs} | {f"(holding rob {o})", f"(holding hum {o})"}
        assert found.get(frozenset(expect)) is False      # exactly one: no <none> value
    for a in ("rob", "hum"):
        expect = {f"(agent-at {a} {l})" for l in locs + ["term"]}
        assert found.get(frozenset(expect)) is False
    # every grouped atom is in exactly one group; the rest are booleans
    grouped = [a for atoms in found for a in atoms]
    assert len(grouped) == len(set(grouped))
    booleans = {v.atoms[1] for v in game.variables if v.kind == "atom"}
    assert booleans == {"(free rob)", "(free hum)"}


def test_plausible_group_that_is_not_invariant_is_not_grouped():
    found, game = groups("leaky")
    assert frozenset({"(slot r a)", "(slot r b)", "(slot r c)"}) in found
    assert not any(a.startswith("(at ") for atoms in found for a in atoms)


def test_blocks_objects_and_parameterless_hand():
    found, _ = groups("blocks")
    for b in "abc":
        expect = {f"(on {b} {y})" for y in "abc"} | {f"(ontable {b})", f"(holding {b})"}
        assert frozenset(expect) in found


GRID = """
(define (domain grid) (:requirements :typing)
  (:types robot human cell)
  (:predicates (at ?r - robot ?c - cell) (link ?a ?b - cell))
  (:action step :agent ?r - robot :parameters (?a ?b - cell)
    :precondition (and (at ?r ?a) (link ?a ?b))
    :effect (and (not (at ?r ?a)) (at ?r ?b)))
  (:action vanish :agent ?h - human :parameters (?r - robot ?a - cell)
    :precondition (at ?r ?a) :effect (not (at ?r ?a)))
  (:action appear :agent ?h - human :parameters (?r - robot ?a - cell)
    :precondition (at ?r ?a) :effect (at ?r ?a)))
"""

GRID_PROBLEM = """
(define (problem grid-1) (:domain grid)
  (:objects r - robot h - human x y z - cell)
  (:init (at r x) (link x y) (link y z))
  (:goal (at r z)))
"""


def test_group_that_can_become_empty_gets_none():
    found, game = groups(domain=parse_domain(GRID), problem=parse_problem(GRID_PROBLEM))
    assert found == {frozenset({"(at r x)", "(at r y)", "(at r z)"}): True}
    v = next(v for v in game.variables if v.kind == "group")
    assert v.values[-1] == "<none>" and v.atoms[-1] is None


def test_two_initially_true_atoms_are_not_grouped():
    two = GRID_PROBLEM.replace("(at r x)", "(at r x) (at r y)")
    found, _ = groups(domain=parse_domain(GRID), problem=parse_problem(two))
    assert found == {}


def test_unbalanced_add_is_not_grouped():
    # `appear` adds a position without deleting one: two positions become possible
    d = GRID.replace(":precondition (at ?r ?a) :effect (at ?r ?a)", ":effect (at ?r ?a)")
    found, _ = groups(domain=parse_domain(d), problem=parse_problem(GRID_PROBLEM))
    assert found == {}
