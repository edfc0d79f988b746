"""The PDDL parser on real files: AST content, positions, encodings, robustness."""

from __future__ import annotations

import importlib.resources
import re
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, strategies as st

from symsg.errors import SymsgError
from symsg.frontend import pddl_ast as A
from symsg.frontend.pddl_check import check_problem
from symsg.frontend.pddl_parser import file_kind, parse_domain, parse_problem, read_domain, read_problem

ROOT = Path(__file__).parent.parent
FIXTURE = ROOT / "tests" / "data" / "pddl" / "pickplace"
DOMAIN_TEXT = (FIXTURE / "domain.pddl").read_text(encoding="utf-8")
PROBLEM_TEXT = (FIXTURE / "problem.pddl").read_text(encoding="utf-8")


def _walk(node):
    """Every AST node below ``node`` (dataclasses, through tuples)."""
    yield node
    for name in getattr(node, "__dataclass_fields__", {}):
        value = getattr(node, name)
        for v in value if isinstance(value, tuple) else (value,):
            if hasattr(v, "__dataclass_fields__"):
                yield from _walk(v)


def test_grammar_is_installed_with_the_package():
    files = {p.name for p in importlib.resources.files("symsg.grammar").iterdir()}
    assert "pddl.lark" in files


def test_fixture_domain_content():
    d = read_domain(str(FIXTURE / "domain.pddl"))
    assert d.name == "pickplace-test"
    assert "probabilistic-effects" in d.requirements and "multi-agent" in d.requirements
    assert {t.name: t.parents for t in d.types}["robot"] == ("agent",)
    owners = {a.name: a.agent.types for a in d.actions}
    assert owners == {"move": ("robot",), "grasp": ("robot",), "place": ("robot",),
                      "sweep": ("human",), "wait": ("human",)}
    grasp = next(a for a in d.actions if a.name == "grasp")
    probs = [n for n in _walk(grasp.effect) if isinstance(n, A.ProbabilisticEffect)]
    assert [b.prob for b in probs[0].branches] == [Fraction(9, 10), Fraction(1, 10)]
    costs = [n.amount for n in _walk(grasp.effect) if isinstance(n, A.IncreaseEffect)]
    assert costs == [2]
    sweep = next(a for a in d.actions if a.name == "sweep")
    assert any(isinstance(n, A.ForallEffect) for n in _walk(sweep.effect))
    assert any(isinstance(n, A.WhenEffect) for n in _walk(sweep.effect))
    assert [p.name for p in sweep.parameters] == ["l", "to"]      # no '?'


def test_fixture_problem_content():
    p = read_problem(str(FIXTURE / "problem.pddl"))
    assert p.domain_name == "pickplace-test"
    assert A.Atom("free", (A.Constant("arm"),)) in p.init
    assert all(a.predicate != "=" for a in p.init)              # (= (total-cost) 0) dropped
    assert p.metric == A.Metric("minimize", "total-cost")
    assert p.turns == A.Turns("ratio", (2, 1), "human", True)
    assert check_problem(read_domain(str(FIXTURE / "domain.pddl")), p) == []


def test_case_and_number_spellings_do_not_matter():
    shouted = DOMAIN_TEXT.upper().replace("1/10", "0.1")
    assert parse_domain(shouted) == parse_domain(DOMAIN_TEXT)


@pytest.mark.parametrize("transform", [
    lambda t: t.replace("\n", "\r\n"),
    lambda t: "\ufeff" + t,
    lambda t: t.replace("    ", "\t"),
    lambda t: t.replace("\n", "\r"),
    lambda t: "; ünïcödé ✓ 日本\n" + t.replace("\n", " ; ✓\n"),
], ids=["crlf", "bom", "tabs", "cr", "non-ascii-comments"])
def test_encodings_give_the_same_ast_and_consistent_spans(transform):
    text = transform(DOMAIN_TEXT)
    d = parse_domain(text, "x.pddl")
    assert d == parse_domain(DOMAIN_TEXT)
    # independent column check: every atom's span starts at '(' followed by its predicate
    lines = text.lstrip("\ufeff").splitlines()
    n = 0
    for node in _walk(d):
        if isinstance(node, A.Atom) and node.span is not None:
            rest = lines[node.span.line - 1][node.span.col - 1:]
            assert re.match(r"\(\s*" + re.escape(node.predicate), rest, re.IGNORECASE), rest
            n += 1
    assert n > 20


def test_every_node_with_a_span_points_at_itself():
    """The text under an atom's or a formula's span, parsed again, is the same node."""
    d = parse_domain(DOMAIN_TEXT)
    lines = DOMAIN_TEXT.splitlines()
    for a in d.actions:
        pre = a.precondition
        s = pre.span
        snippet = "\n".join(lines[s.line - 1:s.end_line])
        snippet = snippet[s.col - 1:len(snippet) - len(lines[s.end_line - 1]) + s.end_col - 1]
        wrapped = f"(define (domain x) (:action y :agent ?r - robot :precondition {snippet}))"
        assert parse_domain(wrapped, check=False).actions[0].precondition == pre


def test_keywords_are_names_where_no_keyword_is_expected():
    text = """(define (domain either) (:types either)
      (:predicates (at ?x - either) (android))
      (:action and :agent ?r - robot :parameters (?either - either)
        :precondition (and (at ?either) (android)) :effect (not (android))))"""
    d = parse_domain(text, check=False)
    assert d.types == (A.TypeDecl("either"),)
    assert d.actions[0].name == "and"
    assert d.actions[0].precondition.args[1] == A.Atom("android")


def test_file_kind():
    assert file_kind(DOMAIN_TEXT) == "domain"
    assert file_kind(PROBLEM_TEXT) == "problem"
    assert file_kind("; nothing") is None


def test_missing_requirement_is_a_warning_not_an_error():
    from symsg.frontend.pddl_check import check_domain

    text = DOMAIN_TEXT.replace(":equality", "").replace(":conditional-effects", "")
    warnings = check_domain(parse_domain(text))
    msgs = sorted(w.message for w in warnings)
    assert msgs == ["this uses :conditional-effects, which the file does not declare",
                    "this uses :equality, which the file does not declare"]
    assert all(w.span is not None and "^" in w.render() for w in warnings)


def _example_pairs():
    out = []
    for problem in sorted((ROOT / "examples").glob("*/problem*.pddl")):
        domain = problem.parent / "domain.pddl"
        if domain.exists():
            out.append((domain, problem))
    return out


def test_every_shipped_example_is_checked():
    # an empty parameter list would make the next test a silent skip
    folders = {p.parent for p in (ROOT / "examples").glob("*/problem*.pddl")}
    assert folders and {problem.parent for _, problem in _example_pairs()} == folders


@pytest.mark.parametrize("domain,problem", _example_pairs())
def test_shipped_examples_parse_and_check(domain, problem):
    d = read_domain(str(domain))
    p = read_problem(str(problem))
    assert d.actions and p.objects
    # MA-PDDL: every action has an agent, or (a single-agent MDP) none has
    assert len({a.agent is None for a in d.actions}) == 1
    check_problem(d, p)


@given(st.data())
def test_mutated_files_fail_only_with_symsg_errors(data):
    """Random edits of a real file either parse or raise a positioned SymsgError, never
    another exception (the CLI must never show a traceback)."""
    text = data.draw(st.sampled_from([DOMAIN_TEXT, PROBLEM_TEXT]))
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        j = min(len(text), i + data.draw(st.integers(0, 8)))
        ins = data.draw(st.sampled_from(["", "(", ")", "?", "-", " x ", ":", "0.5", "é", "\t", "\r\n",
                                         "(and", "(not", "1/0", ";"]))
        text = text[:i] + ins + text[j:]
    parse = parse_problem if text is PROBLEM_TEXT or "(problem" in text[:80] else parse_domain
    try:
        parse(text, "m.pddl")
    except SymsgError as err:
        assert err.span is not None
        err.render()


@pytest.mark.parametrize("cut", ["(gave-up)|)\n  (:functions", "(increase (total-cost) 1))|)\n\n  (:action grasp",
                                 "(at ?b ?to)))|)\n                 (probabilistic"])
def test_a_missing_close_paren_is_reported_at_its_opening(cut):
    """Drop the ')' marked '|' in an indented file: the error points at the '(' it closed,
    found here by matching parentheses in the original text."""
    from symsg.errors import ParseError

    i = DOMAIN_TEXT.index(cut.replace("|", "")) + cut.index("|")
    assert DOMAIN_TEXT[i] == ")"
    text = DOMAIN_TEXT[:i] + DOMAIN_TEXT[i + 1:]
    depth, opener = 0, None
    for j in range(i, -1, -1):
        if DOMAIN_TEXT[j] == ")":
            depth += 1
        elif DOMAIN_TEXT[j] == "(":
            depth -= 1
            if depth == 0:
                opener = j
                break
    with pytest.raises(ParseError, match="never closed") as info:
        parse_domain(text)
    line = DOMAIN_TEXT.count("\n", 0, opener) + 1
    col = opener - DOMAIN_TEXT.rfind("\n", 0, opener)
    assert (info.value.span.line, info.value.span.col) == (line, col)


def test_a_truncated_file_points_at_the_innermost_open_paren():
    from symsg.errors import ParseError

    text = DOMAIN_TEXT.rstrip()[:-1]          # drop the final ')' of (define
    with pytest.raises(ParseError, match="never closed") as info:
        parse_domain(text)
    assert (info.value.span.line, info.value.span.col) == (4, 1)
