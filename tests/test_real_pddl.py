"""PDDL as public files write it: MA-PDDL's `agent` type, undeclared parent types,
add-and-delete of one atom, repeated and shadowing variable names (docs/pddl.md)."""

from __future__ import annotations

import re
from fractions import Fraction

import pytest

from symsg.api import Game
from symsg.frontend import pddl_ast as A
from symsg.frontend.pddl_check import check_domain
from symsg.frontend.pddl_format import format_domain
from symsg.frontend.pddl_parser import parse_domain, parse_problem
from symsg.model.from_pddl import build_game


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


# ---------------------------------------------------------------- refused features, by name

FEATURE_DOMAIN = """(define (domain d) (:requirements :strips)
  (:predicates (p) (q ?x))
  {section}
  (:action a :parameters (?x) :precondition {pre} :effect {eff}))"""


@pytest.mark.parametrize("section,pre,eff,message,at", [
    ("(:derived (q ?x) (p))", "(p)", "(p)", "derived predicates (:derived) are not supported", ":derived"),
    ("(:durative-action m :parameters () :duration (= ?duration 1)\n  :condition (at start (p)) :effect (at end (p)))",
     "(p)", "(p)", "durative actions (:durative-action) are not supported", ":durative-action"),
    ("(:constraints (always (p)))", "(p)", "(p)", "state trajectory constraints (:constraints) are not supported", ":constraints"),
    ("(:axiom :vars (?x) :context (p) :implies (q ?x))", "(p)", "(p)", "axioms (:axiom) are not supported", ":axiom"),
    ("", "(> (fuel ?x) 1)", "(p)", "numeric conditions are not supported", "(> (fuel"),
    ("", "(= (fuel ?x) 1)", "(p)", "numeric conditions are not supported", "(= (fuel"),
    ("", "(preference p1 (p))", "(p)", "preferences (preference ...) are not supported", "(preference"),
    ("", "(p)", "(assign (fuel ?x) 3)", "numeric fluents (fuel) are not supported", "(assign"),
    ("", "(p)", "(scale-up (total-cost) 2)", "numeric effects (scale-up ...) are not supported", "(scale-up"),
    ("", "(p)", "(increase (total-cost) (fuel ?x))", "unknown function 'fuel'", "fuel"),
    ("", "(p)", "(increase (total-cost) (* 2 (fuel ?x)))", "the amount of (increase (total-cost) ...) must be a number", "(* 2"),
    ("", "(p)", "(decrease (total-cost) 1)", "(decrease (total-cost) ...) lowers the cost", "(decrease"),
    ("", "(p)", "(oneof (p) (q ?x))", "non-deterministic effects (oneof) are not supported", "(oneof"),
    ("", "(p)", "(increase (reward) 5)", "a reward gained by an action is not supported", "(increase (reward)"),
])
def test_an_unsupported_feature_is_refused_by_name_at_its_position(section, pre, eff, message, at):
    from symsg.errors import InputError

    text = FEATURE_DOMAIN.format(section=section, pre=pre, eff=eff)
    with pytest.raises(InputError) as exc:
        parse_domain(text, "d.pddl")
    err = exc.value
    assert err.message == message
    line = text.splitlines()[err.span.line - 1]
    assert line[err.span.col - 1:].startswith(at)


def test_declaring_an_unsupported_requirement_is_only_a_warning():
    text = FEATURE_DOMAIN.format(section="", pre="(p)", eff="(p)").replace(
        ":strips", ":strips :derived-predicates :fluents")
    w = check_domain(parse_domain(text))
    msgs = [x.message for x in w]
    assert any(":derived-predicates, but symsg does not support derived predicates" in m for m in msgs)
    assert any(":fluents, but symsg does not support numeric fluents" in m for m in msgs)
    assert all(x.span is not None and x.span.line == 1 for x in w if "declares" in x.message)


@pytest.mark.parametrize("extra,message", [
    ("(:constraints (always (p)))", "state trajectory constraints (:constraints) are not supported"),
    ("(:length (:serial 5))", "the plan length hint (:length) is not supported"),
    ("(:metric minimize (+ (total-cost) 1))", "metric expressions are not supported"),
])
def test_unsupported_problem_sections_are_refused_by_name(extra, message):
    from symsg.errors import InputError

    with pytest.raises(InputError, match=re.escape(message)):
        parse_problem(f"(define (problem p) (:domain d) (:init) (:goal (p)) {extra})")


def test_timed_initial_literals_are_refused_by_name():
    from symsg.errors import InputError

    with pytest.raises(InputError, match=r"timed initial literals \(at t \.\.\.\) are not supported") as exc:
        parse_problem("(define (problem p) (:domain d)\n  (:init (p) (at 10 (q)))\n  (:goal (p)))")
    assert (exc.value.span.line, exc.value.span.col) == (2, 14)


# ---------------------------------------------------------------- one file, domain and problem

def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_a_file_with_domain_and_problem_is_solved_as_it_is(tmp_path):
    import symsg
    from symsg.api import examples_dir

    ex = examples_dir() / "flat-tire"
    combined = (ex / "domain.pddl").read_text() + "\n" + (ex / "problem.pddl").read_text()
    path = _write(tmp_path, "p01.pddl", combined)
    together = symsg.load(path).build("explicit").solve("pmax").value
    apart = symsg.load(ex / "problem.pddl").build("explicit").solve("pmax").value
    assert together == pytest.approx(apart, abs=1e-12) and together > 0.5
    # the problem first, then the domain, works too
    path2 = _write(tmp_path, "p02.pddl", (ex / "problem.pddl").read_text() + (ex / "domain.pddl").read_text())
    assert symsg.load(path2).build("explicit").solve("pmax").value == pytest.approx(apart, abs=1e-12)


def test_a_file_with_two_problems_or_no_problem_is_an_error(tmp_path):
    from symsg.errors import InputError
    from symsg.frontend.pddl_parser import read_task

    two = MA + MA_PROBLEM + MA_PROBLEM.replace("relay-1", "relay-2")
    with pytest.raises(InputError, match=r"this file holds 2 problems \('relay-1', 'relay-2'\)") as exc:
        read_task(str(_write(tmp_path, "two.pddl", two)))
    assert exc.value.span.line > 10
    with pytest.raises(InputError, match="this file holds 2 domains"):
        read_task(str(_write(tmp_path, "dom.pddl", MA + MA.replace("domain relay", "domain other"))))
    with pytest.raises(InputError) as exc:
        read_task(str(_write(tmp_path, "dom1.pddl", MA)))
    assert "this is a domain file, but a problem file was expected here" in exc.value.render()
    problem, domain = read_task(str(_write(tmp_path, "plain.pddl", MA_PROBLEM)))
    assert domain is None and problem.name == "relay-1"


# ---------------------------------------------------------------- CoDMAP's :private

PRIVATE = """
(define (domain relay)
  (:requirements :typing :multi-agent :unfactored-privacy)
  (:types robot human - agent  box)
  (:predicates (at ?b - box)
     (:private ?a - human (seen ?a - agent)))
  (:action push :agent ?r - robot :parameters (?b - box) :effect (at ?b))
  (:action look :agent ?h - human :parameters (?b - box) :precondition (at ?b) :effect (seen ?h))
  (:action idle :agent ?h - human))
"""


def test_private_predicates_and_objects_are_read():
    problem = """(define (problem relay-1) (:domain relay)
      (:objects r - robot (:private h h - human) b - box)
      (:init) (:goal (at b)))"""
    d, p = parse_domain(PRIVATE), parse_problem(problem)
    assert [x.name for x in d.predicates] == ["at", "seen"]
    assert [o.name for o in p.objects] == ["r", "h", "b"]
    assert Game(build_game(d, p), "explicit").solve("pmax").value == 1.0


# ---------------------------------------------------------------- PPDDL rewards as costs

REWARDS = """
(define (domain grab)
  (:requirements :typing :probabilistic-effects :rewards)
  (:types block)
  (:predicates (on-table ?b - block) (holding ?b - block) (hand-empty))
  (:action pick :parameters (?b - block) :precondition (and (on-table ?b) (hand-empty))
    :effect (and (probabilistic 3/4 (and (holding ?b) (not (on-table ?b)) (not (hand-empty))))
                 (decrease (reward) 2))))
(define (problem grab-1) (:domain grab) (:objects a - block) (:init (on-table a) (hand-empty) (= (reward) 0))
  (:goal (holding a)) (:goal-reward 1000) (:metric maximize (reward)))
"""


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_ppddl_rewards_are_costs_and_the_objective_is_rmin(tmp_path, engine):
    import symsg

    path = _write(tmp_path, "grab.pddl", REWARDS)
    game = symsg.load(path).build(engine)
    assert any("the goal reward 1000 is not used" in w.message for w in game.warnings)
    res = game.solve()
    # each pick loses 2 and succeeds w.p. 3/4: 2 * 4/3 expected
    assert res.objective == "rmin" and res.value == pytest.approx(8 / 3, rel=1e-5)


def test_ppddl_goal_reward_without_costs_means_pmax(tmp_path):
    import symsg

    path = _write(tmp_path, "grab.pddl", REWARDS.replace("(decrease (reward) 2)", ""))
    game = symsg.load(path).build("explicit")
    assert any("the default objective is pmax" in str(w.notes) for w in game.warnings)
    res = game.solve()
    assert res.objective == "pmax" and res.value == 1.0


# ---------------------------------------------------------------- numbers and messages

def test_decimal_exponents_are_probabilities():
    d = parse_domain(FEATURE_DOMAIN.format(section="", pre="(p)", eff="(probabilistic 1e-1 (p) 9E-1 (q ?x))"))
    assert [b.prob for b in d.actions[0].effect.branches] == [Fraction(1, 10), Fraction(9, 10)]


def test_a_single_probability_above_one_says_so():
    from symsg.errors import InputError

    with pytest.raises(InputError) as exc:
        parse_domain(FEATURE_DOMAIN.format(section="", pre="(p)", eff="(probabilistic 1.8 (p))"))
    assert exc.value.message == "the probability 1.8 is more than 1"
    assert "1.8 = 1.8" not in exc.value.render()


def test_a_misspelt_keyword_is_reported_at_the_keyword():
    from symsg.errors import InputError

    with pytest.raises(InputError) as exc:
        parse_domain(FEATURE_DOMAIN.format(section="", pre="(p)", eff="(probabilstic 0.5 (p))"))
    assert exc.value.message == "unknown keyword 'probabilstic'"
    assert "did you mean 'probabilistic'?" in exc.value.render()
    assert exc.value.span.col == FEATURE_DOMAIN.format(section="", pre="(p)", eff="(probabilstic").splitlines()[3].index("probabilstic") + 1


def test_expected_lists_fit_the_form_they_are_in():
    from symsg.errors import InputError

    with pytest.raises(InputError) as exc:
        parse_domain(FEATURE_DOMAIN.format(section="", pre="(p)", eff="(when (and (p) ?x) (p))"))
    assert exc.value.message == "unexpected '?x' in (and ...); expected one of: '(', ')', a name"
    with pytest.raises(InputError) as exc:
        parse_problem("(define (problem p) (:domain d) (:objects - board a) (:init) (:goal (p)))")
    assert "a typed list names the objects before their type" in exc.value.render()


# ---------------------------------------------------------------- checker cost

def test_the_line_index_is_built_once_per_file(monkeypatch):
    """The checks look up thousands of positions; each must not rebuild the index."""
    from symsg.frontend import source

    built = []
    real = source.LineIndex.__init__

    def counting(self, text):
        built.append(len(text))
        real(self, text)

    monkeypatch.setattr(source.LineIndex, "__init__", counting)
    source.line_index.cache_clear()
    actions = "\n".join(f"  (:action a{i} :parameters (?x - t) :precondition (and (p ?x) (q ?x))"
                        f" :effect (and (not (p ?x)) (q ?x)))" for i in range(300))
    text = f"(define (domain big) (:requirements :typing) (:types t) (:predicates (p ?x - t) (q ?x - t))\n{actions})"
    d = parse_domain(text)
    assert len(d.actions) == 300
    assert len(built) <= 2


def test_ippc_2008_bare_reward_fluent(tmp_path):
    """IPPC 2008's blocksworld writes (decrease reward 1), without parentheses."""
    import symsg

    path = _write(tmp_path, "grab.pddl", REWARDS.replace("(decrease (reward) 2)", "(decrease reward 2)"))
    res = symsg.load(path).build("explicit").solve()
    assert res.objective == "rmin" and res.value == pytest.approx(8 / 3, rel=1e-5)


def test_a_bare_zero_ary_atom_is_read_with_a_warning():
    """mdpsim's files (IPPC 2008 rectangle-tireworld) write `dead` for (dead)."""
    text = FEATURE_DOMAIN.format(section="", pre="(and (p) (not dead))", eff="(when (p) dead)").replace(
        "(q ?x))", "(q ?x) (dead))")
    d = parse_domain(text)
    w = [x for x in check_domain(d) if "written without parentheses" in x.message]
    assert len(w) == 2 and w[0].span.line == 4
    problem = "(define (problem s) (:domain d) (:objects o) (:init (p)) (:goal (dead)))"
    assert _value(text, problem)[0] == 1.0


# ---------------------------------------------------------------- older IPC files

def test_pddl_1_2_vars_are_more_parameters():
    text = FEATURE_DOMAIN.format(section="", pre="(q ?y)", eff="(and (p) (not (q ?y)))").replace(
        ":parameters (?x)", ":parameters (?x) :vars (?y)")
    d = parse_domain(text)
    assert [p.name for p in d.actions[0].parameters] == ["x", "y"]
    problem = "(define (problem s) (:domain d) (:objects o1 o2) (:init (q o2)) (:goal (and (p) (not (q o2)))))"
    assert _value(text, problem)[0] == 1.0


def test_negative_initial_literals_restate_the_closed_world():
    from symsg.errors import InputError

    problem = "(define (problem s) (:domain d) (:objects o) (:init (not (p)) (q o)) (:goal (p)))"
    assert parse_problem(problem).init == parse_problem(problem.replace("(not (p)) ", "")).init
    with pytest.raises(InputError, match="both true and false in :init"):
        parse_problem(problem.replace("(q o)", "(q o) (p)"))


def test_a_lisp_in_package_header_is_ignored():
    text = '(in-package "PDDL")\n' + FEATURE_DOMAIN.format(section="", pre="(p)", eff="(pq)")
    from symsg.errors import InputError

    with pytest.raises(InputError) as exc:           # positions are those of the file
        parse_domain(text)
    assert exc.value.span.line == 5 and "unknown predicate 'pq'" in exc.value.message


def test_a_type_declared_twice_has_both_parents():
    text = FEATURE_DOMAIN.format(section="", pre="(p)", eff="(p)").replace(
        "(:requirements :strips)", "(:requirements :strips :typing) (:types area place - object area - surface surface)")
    d = parse_domain(text)
    w = [x for x in check_domain(d) if "declared twice" in x.message]
    assert len(w) == 1 and "its parents are surface" in w[0].message
    problem = ("(define (problem s) (:domain d) (:objects a1 - area) (:init) "
               "(:goal (forall (?s - surface) (p))))")
    from symsg.model.objects import make_universe

    assert make_universe(d, parse_problem(problem)).objects_of(("surface",)) == ("a1",)


def test_an_object_repeating_a_constant_of_the_same_type_is_one_object():
    from symsg.frontend.pddl_check import check_problem

    text = FEATURE_DOMAIN.format(section="(:constants c1 - object)", pre="()", eff="(p)")
    problem = "(define (problem s) (:domain d) (:objects c1 o) (:init) (:goal (p)))"
    w = check_problem(parse_domain(text), parse_problem(problem))
    assert any("also a constant of the domain" in x.message for x in w)
    assert _value(text, problem)[0] == 1.0


# ---------------------------------------------------------------- IPC 2008 action costs

ROADS = """
(define (domain roads)
  (:requirements :typing :action-costs)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place))
  (:functions (total-cost) - number (road-length ?a ?b - place) - number)
  (:action drive :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (road-length ?a ?b)))))
"""
ROADS_PROBLEM = """
(define (problem roads-1) (:domain roads) (:objects a b c d - place)
  (:init (at a) (road a b) (road b d) (road a c) (road c d) (road a d)
         (= (road-length a b) 2) (= (road-length b d) 3) (= (road-length a c) 1)
         (= (road-length c d) 1.5) (= (road-length a d) 7) (= (total-cost) 0))
  (:goal (at d)) (:metric minimize (total-cost)))
"""


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_costs_from_static_functions(engine):
    value, g = _value(ROADS, ROADS_PROBLEM, "rmin", engine)
    assert value == pytest.approx(2.5)                 # a -> c -> d: 1 + 1.5
    assert sorted(a.cost for a in g.actions) == [1, 1.5, 2, 3, 7]


def test_an_undefined_cost_makes_the_action_inapplicable():
    problem = ROADS_PROBLEM.replace("(= (road-length c d) 1.5) ", "")
    value, g = _value(ROADS, problem, "rmin")
    assert value == pytest.approx(5)                   # a -> b -> d; drive c d has no cost
    assert not any(a.name == "drive c d" for a in g.actions)


def test_format_round_trip_of_function_costs():
    from symsg.frontend.pddl_format import format_problem

    d, p = parse_domain(ROADS), parse_problem(ROADS_PROBLEM)
    assert parse_domain(format_domain(d)) == d
    assert parse_problem(format_problem(p)) == p and len(p.function_values) == 5


def test_an_undeclared_cost_function_is_an_error():
    from symsg.errors import InputError

    with pytest.raises(InputError, match="unknown function 'road-lenght'") as exc:
        parse_domain(ROADS.replace("(road-length ?a ?b)))", "(road-lenght ?a ?b)))"))
    assert "did you mean 'road-length'" in exc.value.render()


def test_a_file_opening_with_comment_rulers_parses_fast():
    """Regression: the (in-package ...) check backtracked exponentially on ';;;;...' lines."""
    import time

    # 26 semicolons: the old pattern took about 2^26 steps on them, the new one 26
    text = ";" * 26 + "\n" + FEATURE_DOMAIN.format(section="", pre="(p)", eff="(p)")
    t0 = time.perf_counter()
    parse_domain(text)
    assert time.perf_counter() - t0 < 2.0
    header = (";" * 40 + "\n") + '(in-package "PDDL")\n'
    assert parse_domain(header + FEATURE_DOMAIN.format(section="", pre="(p)", eff="(p)")).name == "d"
