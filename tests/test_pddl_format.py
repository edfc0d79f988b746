"""Round trip of the PDDL formatter: parse(format(ast)) == ast, and format is a fixpoint.

The ASTs are generated at random (hypothesis) over the whole AST of pddl_ast.py, not taken
from the formatter's own output, so a node the printer drops or misprints shows up as an
inequality. Parsing runs with check=False: the checks are tested elsewhere and random ASTs
mean nothing.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from pathlib import Path

from hypothesis import given, strategies as st

from symsg.frontend import pddl_ast as A
from symsg.frontend.pddl_format import format_domain, format_number, format_problem
from symsg.frontend.pddl_parser import file_kind, parse_domain, parse_problem
from symsg.frontend.requirements import SUPPORTED

KEYWORDS = {"and", "or", "not", "imply", "exists", "forall", "when", "probabilistic", "increase",
            "either", "define", "domain", "problem", "minimize", "maximize"}
names = st.from_regex(r"[a-z][a-z0-9_-]{0,5}", fullmatch=True).filter(lambda s: s not in KEYWORDS)
fractions = st.fractions(min_value=-2, max_value=2, max_denominator=40)
types = st.one_of(st.just(("object",)), st.tuples(names), st.lists(names, min_size=2, max_size=3).map(tuple))
typed = st.lists(st.builds(A.TypedName, names, types), max_size=4).map(tuple)
terms = st.one_of(st.builds(A.Variable, names), st.builds(A.Constant, names))
atoms = st.builds(A.Atom, names, st.lists(terms, max_size=3).map(tuple))

formulas = st.recursive(
    st.one_of(atoms, st.builds(A.Equals, terms, terms)),
    lambda sub: st.one_of(
        st.builds(A.Not, sub),
        st.builds(A.And, st.lists(sub, max_size=3).map(tuple)),
        st.builds(A.Or, st.lists(sub, max_size=3).map(tuple)),
        st.builds(A.Imply, sub, sub),
        st.builds(A.Exists, typed, sub),
        st.builds(A.Forall, typed, sub),
    ), max_leaves=8)

effects = st.recursive(
    st.one_of(st.builds(A.AddEffect, atoms), st.builds(A.DeleteEffect, atoms),
              st.builds(A.IncreaseEffect, names, fractions)),
    lambda sub: st.one_of(
        st.builds(A.AndEffect, st.lists(sub, max_size=3).map(tuple)),
        st.builds(A.WhenEffect, formulas, sub),
        st.builds(A.ForallEffect, typed, sub),
        st.builds(A.ProbabilisticEffect,
                  st.lists(st.builds(A.ProbBranch, fractions, sub), min_size=1, max_size=3).map(tuple)),
    ), max_leaves=8)

variables = st.builds(A.TypedName, names, types)
actions = st.builds(A.ActionDecl, names, st.none() | variables, typed, st.none() | formulas,
                    st.none() | effects)
domains = st.builds(
    A.Domain, names,
    st.lists(st.sampled_from(SUPPORTED), max_size=4).map(tuple),
    st.lists(st.builds(A.TypeDecl, names, types), max_size=4).map(tuple),
    typed,
    st.lists(st.builds(A.PredicateDecl, names, typed), max_size=4).map(tuple),
    st.lists(st.builds(A.FunctionDecl, names, typed), max_size=2).map(tuple),
    st.lists(actions, max_size=3).map(tuple),
)

turns = st.one_of(
    st.builds(A.Turns, st.just("alternate"), st.just(())),
    st.builds(A.Turns, st.just("ratio"), st.tuples(st.integers(1, 5), st.integers(1, 5))),
    st.builds(A.Turns, st.just("human-stop"),
              st.tuples(st.fractions(min_value=0, max_value=1, max_denominator=1000)
                        .filter(lambda p: p > 0))),
    st.builds(A.Turns, st.just("human-budget"), st.tuples(st.integers(0, 9))),
).flatmap(lambda t: st.builds(A.Turns, st.just(t.kind), st.just(t.params),
                              st.sampled_from(["robot", "human"]), st.booleans()))

ground_atoms = st.builds(A.Atom, names, st.lists(st.builds(A.Constant, names), max_size=3).map(tuple))
problems = st.builds(
    A.Problem, names, names,
    st.lists(st.sampled_from(SUPPORTED), max_size=3).map(tuple),
    typed,
    st.lists(ground_atoms, max_size=6).map(tuple),
    st.none() | formulas,
    st.none() | st.builds(A.Metric, st.sampled_from(["minimize", "maximize"]), names),
    st.none() | turns,
)


@given(domains)
def test_domain_round_trip(domain):
    text = format_domain(domain)
    back = parse_domain(text, check=False)
    # the parser adds the types used but not declared (undeclared parents, 'agent') as
    # implicit declarations; everything else comes back as it was
    assert replace(back, types=tuple(t for t in back.types if not t.implicit)) == domain, text
    assert all(t.parents == ("object",) for t in back.types if t.implicit)


@given(problems)
def test_problem_round_trip(problem):
    text = format_problem(problem)
    assert parse_problem(text, check=False) == problem, text


@given(st.fractions(max_denominator=10**6))
def test_numbers_print_exactly(x):
    text = format_number(x)
    assert Fraction(text) == x
    # a decimal exactly when one exists
    d = x.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    assert ("/" in text) == (d != 1)


def _real_files():
    root = Path(__file__).parent.parent
    return sorted(list((root / "tests" / "data" / "pddl").rglob("*.pddl"))
                  + list((root / "examples").rglob("*.pddl")))


def test_format_is_a_fixpoint_on_real_files():
    seen = 0
    for path in _real_files():
        text = path.read_text(encoding="utf-8-sig")
        kind = file_kind(text)
        assert kind is not None, path
        parse, fmt = (parse_problem, format_problem) if kind == "problem" else (parse_domain, format_domain)
        ast = parse(text, str(path), check=False)
        once = fmt(ast)
        again = parse(once, check=False)
        assert again == ast, path
        assert fmt(again) == once, path
        seen += 1
    assert seen >= 2
