"""Grounding: typed objects, static and relaxed pruning, effect expansion, costs, bad input."""

from dataclasses import replace
from fractions import Fraction
from itertools import product
from pathlib import Path

import pytest

from symsg.errors import SemanticError
from symsg.frontend import pddl_ast as A
from symsg.frontend.pddl_parser import parse_domain, parse_problem, read_domain, read_problem
from symsg.model.from_pddl import build_game, check_init
from symsg.model.effects import expand_effect
from symsg.model.ground_ast import GAdd, GAnd, GDel, GProb, GWhen, PAtom
from symsg.model.grounding import instantiate, player_of
from symsg.model.objects import make_universe

DATA = Path(__file__).parent / "data" / "model"


def load(name):
    return (read_domain(str(DATA / name / "domain.pddl")),
            read_problem(str(DATA / name / "problem.pddl")))


def test_objects_of_a_type_include_subtypes_constants_and_either():
    d, p = load("workshop")
    u = make_universe(d, p)
    assert u.objects_of(("item",)) == ("p1", "p2", "t1")
    assert u.objects_of(("spot",)) == ("bench", "shelf", "door")       # the constant comes first
    assert u.objects_of(("robot", "human")) == ("r1", "h1")
    assert set(u.objects_of(("object",))) == set(u.objects)
    assert u.is_subtype("tool", "item") and not u.is_subtype("item", "tool")


def test_static_preconditions_are_joined_not_enumerated():
    d, p = load("workshop")
    task = instantiate(d, p, make_universe(d, p))
    go = [a for a in task.actions if a.schema == "go"]
    links = {tuple(x.name for x in a.args) for a in p.init if a.predicate == "link"}
    assert {a.args[1:] for a in go} == links          # exactly one `go` per static link
    walk = [a for a in task.actions if a.schema == "walk"]
    assert {a.args[1:] for a in walk} == {l for l in links if l[0] != l[1]}   # equality pruned
    assert "link" in task.static_predicates and "lit" not in task.static_predicates


UNREACHABLE = """
(define (domain dead) (:requirements :typing :negative-preconditions)
  (:types robot human)
  (:predicates (a) (b) (c) (d))
  (:action ab :agent ?r - robot :parameters () :precondition (a) :effect (b))
  (:action cd :agent ?r - robot :parameters () :precondition (c) :effect (d))
  (:action dc :agent ?h - human :parameters () :precondition (d) :effect (c))
  (:action nb :agent ?h - human :parameters () :precondition (not (b))
    :effect (when (d) (a))))
"""


def test_relaxed_reachability_drops_actions_and_atoms():
    d = parse_domain(UNREACHABLE)
    p = parse_problem("(define (problem p) (:domain dead) (:objects r - robot h - human)"
                      " (:init (a)) (:goal (b)))")
    task = instantiate(d, p, make_universe(d, p))
    assert task.instantiated == 4
    assert sorted(a.schema for a in task.actions) == ["ab", "nb"]
    assert set(task.atoms) == {"(a)", "(b)"}
    nb = next(a for a in task.actions if a.schema == "nb")
    assert nb.effect == GAnd(())          # (when (d) ...) can never fire
    g = build_game(d, p)
    assert g.info["ground_actions"] == 2 and g.info["fluent_atoms"] == 2


def _outcomes(effect):
    return {(o.prob, frozenset((l.atom, l.add, l.cond) for l in o.literals))
            for o in expand_effect(effect)}


def test_independent_probabilistic_effects_multiply_and_remainders_are_no_change():
    e = GAnd((GProb(((Fraction(1, 10), GAdd("(x)")),)),
              GProb(((Fraction(1, 5), GDel("(y)")), (Fraction(3, 10), GAdd("(y)"))))))
    got = _outcomes(e)
    x, dy, ay = ("(x)", True, A.And()), ("(y)", False, A.And()), ("(y)", True, A.And())
    from symsg.model.ground_ast import PTRUE
    x, dy, ay = ("(x)", True, PTRUE), ("(y)", False, PTRUE), ("(y)", True, PTRUE)
    want = {}
    for (p1, s1), (p2, s2) in product([(Fraction(1, 10), {x}), (Fraction(9, 10), set())],
                                      [(Fraction(1, 5), {dy}), (Fraction(3, 10), {ay}),
                                       (Fraction(1, 2), set())]):
        want[frozenset(s1 | s2)] = want.get(frozenset(s1 | s2), 0) + p1 * p2
    assert got == {(p, k) for k, p in want.items()}
    assert sum(p for p, _ in got) == 1


def test_probabilistic_inside_when_gets_the_condition_and_identical_outcomes_merge():
    c = PAtom("(c)")
    e = GWhen(c, GProb(((Fraction(1, 2), GAdd("(x)")), (Fraction(1, 4), GAdd("(x)")))))
    assert _outcomes(e) == {(Fraction(3, 4), frozenset({("(x)", True, c)})),
                            (Fraction(1, 4), frozenset())}


def test_add_and_delete_follow_delete_then_add_as_written_and_by_coincidence():
    d = parse_domain("""
      (define (domain m) (:requirements :typing) (:types robot human l)
        (:predicates (at ?x - l))
        (:action move :agent ?r - robot :parameters (?a ?b - l) :precondition (at ?a)
          :effect (and (not (at ?a)) (at ?b))))""")
    p = parse_problem("(define (problem q) (:domain m) (:objects r - robot h - human x y - l)"
                      " (:init (at x)) (:goal (at y)))")
    g = build_game(d, p)                                    # move r x x is a no-op
    noop = next(a for a in g.actions if a.name == "move r x x")
    at = next(v for v in g.variables if v.kind == "group")
    idx = g.variables.index(at)
    assert all(asg.value == at.values.index("(at x)") for o in noop.outcomes
               for asg in o.assigns if asg.var == idx)
    bad = replace(d.actions[0], effect=A.AndEffect((
        A.DeleteEffect(A.Atom("at", (A.Variable("a"),))),
        A.AddEffect(A.Atom("at", (A.Variable("a"),))))))
    u = make_universe(d, p)
    task = instantiate(replace(d, actions=(bad,)), p, u)
    for a in task.actions:
        for o in expand_effect(a.effect):          # the delete and the add both stay
            assert {lit.add for lit in o.literals} == {True, False}
    g = build_game(replace(d, actions=(bad,)), p)  # and the add wins: (at x) stays true
    idx, var = next((i, v) for i, v in enumerate(g.variables) if "(at x)" in v.atoms)
    true = var.atoms.index("(at x)")
    assert g.initial[idx] == true
    assert all(asg.value == true for a in g.actions for o in a.outcomes
               for asg in o.assigns if asg.var == idx)


def test_costs_unconditional_and_conditional():
    d, p = load("workshop")
    g = build_game(d, p)
    costs = {a.schema: a.cost for a in g.actions}
    assert costs["go"] == 2 and costs["pick"] == 1 and costs["walk"] == 0
    assert g.default_objective == "rmin"
    bad = replace(d.actions[0], effect=A.WhenEffect(
        A.Atom("lit"), A.IncreaseEffect("total-cost", Fraction(1))))
    with pytest.raises(SemanticError, match="conditional costs are not supported"):
        instantiate(replace(d, actions=(bad,) + d.actions[1:]), p, make_universe(d, p))


def test_agent_type_decides_the_player_and_a_missing_agent_is_an_error():
    d, p = load("workshop")
    u = make_universe(d, p)
    assert {a.name: player_of(a, u) for a in d.actions}["walk"] == 1
    assert {a.name: player_of(a, u) for a in d.actions}["go"] == 0
    with pytest.raises(SemanticError) as exc:
        player_of(replace(d.actions[0], agent=None), u)
    assert "add `:agent ?r - robot`" in exc.value.notes[0].message
    with pytest.raises(SemanticError, match="neither"):
        player_of(replace(d.actions[0], agent=A.TypedName("r", ("spot",))), u)


def test_objects_of_the_wrong_type_in_init():
    d, p = load("workshop")
    u = make_universe(d, p)
    wrong = replace(p, init=p.init + (A.Atom("pos", (A.Constant("r1"), A.Constant("p1"))),))
    with pytest.raises(SemanticError, match="must be of type spot"):
        check_init(d, wrong, u)
    unknown = replace(p, init=p.init + (A.Atom("lit", (A.Constant("r9"),)),))
    with pytest.raises(SemanticError):
        check_init(d, unknown, u)
    # end to end through the parser and the checks: an error at the offending line
    text = (DATA / "workshop" / "problem.pddl").read_text().replace("(pos r1 shelf)", "(pos r1 p1)")
    with pytest.raises(SemanticError) as exc:
        build_game(d, parse_problem(text, "problem.pddl"))
    assert exc.value.span is not None and exc.value.span.line == 4


def pickplace_problem(n, locs):
    objs = " ".join(f"o{i}" for i in range(n))
    ls = " ".join(f"l{i}" for i in range(2, locs + 2))
    init = " ".join(f"(at o{i} l2) (placement l{j})" for i in range(n) for j in range(2, locs + 2))
    return parse_problem(f"""(define (problem big) (:domain pickplace)
      (:objects rob - robot hum - human {objs} - obj {ls} term - loc)
      (:init (agent-at rob l2) (agent-at hum l2) (free rob) (free hum) (term term) {init})
      (:goal (agent-at rob term)))""")


def test_large_pickplace_grounds_to_the_expected_counts():
    """10 objects x 20 locations (the timing is a benchmark; here only the exact counts)."""
    d = read_domain(str(DATA / "pickplace" / "domain.pddl"))
    n, L = 10, 20
    g = build_game(d, pickplace_problem(n, L))
    per = g.info["ground_actions_per_schema"]
    assert per["move"] == L * (L + 1) and per["hmove"] == L * (L + 1)
    assert per["grasp"] == per["hgrasp"] == per["place"] == per["hplace"] == n * L
    assert per["stay"] == per["hstay"] == 1
    assert len(g.info["mutex_groups"]) == n + 2
