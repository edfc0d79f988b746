"""LTLf and spec-file parsing: syntax, precedence, spans, diagnostics, round trip."""

from __future__ import annotations

import functools
import pathlib
import re

import pytest
from hypothesis import given
from hypothesis import strategies as st

from symsg.errors import ParseError, SemanticError, SymsgError
from symsg.logic.ltlf_ast import (LAlways, LAnd, LAtom, LEquiv, LEventually, LFalse, LImplies,
                                  LLast, LNext, LNot, LOr, LRelease, LTrue, LUntil, LWeakNext,
                                  LWeakUntil)
from symsg.logic.ltlf_parser import parse_ltlf
from symsg.logic.printer import to_text
from symsg.logic.simplify import simplify
from symsg.logic.spec import parse_spec, read_spec

a, b, c = LAtom("a"), LAtom("b"), LAtom("c")
BAD = pathlib.Path(__file__).parent / "data" / "bad" / "ltlf"


@pytest.mark.parametrize("text, expected", [
    ("true", LTrue()), ("false", LFalse()), ("last", LLast()),
    ("!a", LNot(a)), ("~a", LNot(a)),
    ("a & b", LAnd((a, b))), ("a && b", LAnd((a, b))),
    ("a | b", LOr((a, b))), ("a || b", LOr((a, b))),
    ("a -> b", LImplies(a, b)), ("a => b", LImplies(a, b)),
    ("a <-> b", LEquiv(a, b)), ("a <=> b", LEquiv(a, b)),
    ("X a", LNext(a)), ("WX a", LWeakNext(a)), ("F a", LEventually(a)), ("G a", LAlways(a)),
    ("a U b", LUntil(a, b)), ("a R b", LRelease(a, b)), ("a W b", LWeakUntil(a, b)),
    # LTLf2DFA writes operators glued to atoms
    ("G(a->Xb)", LAlways(LImplies(a, LNext(b)))),
    ("Fa", LEventually(a)),
])
def test_every_operator_and_its_alternative_spelling(text, expected):
    assert parse_ltlf(text) == expected


@pytest.mark.parametrize("text, expected", [
    # unary binds tighter than R; R than U; U tighter than &; & than |; | than ->; -> than <->
    ("!a U b", LUntil(LNot(a), b)),
    ("F a U b", LUntil(LEventually(a), b)),
    ("a U b & c", LAnd((LUntil(a, b), c))),
    ("a & b | c", LOr((LAnd((a, b)), c))),
    ("a | b -> c", LImplies(LOr((a, b)), c)),
    ("a -> b <-> c", LEquiv(LImplies(a, b), c)),
    # as LTLf2DFA: -> left-associative, U and R right-associative, R tighter than U,
    # a chain of <-> says "all equal"
    ("a -> b -> c", LImplies(LImplies(a, b), c)),
    ("a U b U c", LUntil(a, LUntil(b, c))),
    ("a R b U c", LUntil(LRelease(a, b), c)),
    ("a U b R c", LUntil(a, LRelease(b, c))),
    ("a R b R c", LRelease(a, LRelease(b, c))),
    ("a <-> b <-> c", LOr((LAnd((a, b, c)), LAnd((LNot(a), LNot(b), LNot(c)))))),
    ("X X a", LNext(LNext(a))),
    ("(a | b) & c", LAnd((LOr((a, b)), c))),
])
def test_precedence_ladder(text, expected):
    assert parse_ltlf(text) == expected


@pytest.mark.parametrize("text, expected", [
    ("(at blue l4)", LAtom("(at blue l4)")),
    ("( AT  Blue\tL4 )", LAtom("(at blue l4)")),           # canonical: lower case, single spaces
    ("F ((at blue l4) & (at red l2))", LEventually(LAnd((LAtom("(at blue l4)"),
                                                        LAtom("(at red l2)"))))),
    ("(a U b)", LUntil(a, b)),                              # a formula, not an atom
    ("(on-table b-1)", LAtom("(on-table b-1)")),
    ("F(a)", LEventually(a)),                               # LTLf2DFA: a parenthesised atom
    ("(true)", LTrue()),
])
def test_ground_atoms_versus_parenthesised_formulas(text, expected):
    assert parse_ltlf(text) == expected


def test_spans_count_characters_across_crlf_bom_tabs_and_unicode():
    text = "\ufeff# t\u00e2che\r\n\tp := (at red l2)\r\nF  p"
    spec = parse_spec(text, "s.ltlf")
    span = spec.atom_spans["(at red l2)"]
    assert (span.line, span.col, span.end_col) == (2, 7, 18)
    assert (spec.atom_spans["p"].line, spec.atom_spans["p"].col) == (3, 4)
    assert (spec.definition_spans["p"].line, spec.definition_spans["p"].col) == (2, 2)


def test_spec_definitions_expand_recursively():
    spec = parse_spec("""
        support1 := (at red l2) | (at yellow l2)   ; either block
        both := support1 & (at red l3)              # uses an earlier name
        F(both & goalterm)
    """)
    assert spec.names == ("support1", "both")
    assert spec.expand("both") == LAnd((LOr((LAtom("(at red l2)"), LAtom("(at yellow l2)"))),
                                        LAtom("(at red l3)")))
    assert spec.expanded_formula() == LEventually(LAnd((spec.expand("both"), LAtom("goalterm"))))
    assert spec.formula == LEventually(LAnd((LAtom("both"), LAtom("goalterm"))))
    assert parse_spec(spec.to_text()) == spec
    with pytest.raises(SemanticError) as info:
        spec.expand("bath")
    assert "did you mean 'both'" in info.value.render()


def test_read_spec_reports_unreadable_files(tmp_path):
    bad = tmp_path / "latin1.ltlf"
    bad.write_bytes(b"F (at caf\xe9 l2)\n")
    with pytest.raises(SymsgError, match="UTF-8"):
        read_spec(str(bad))
    with pytest.raises(SymsgError, match="cannot read"):
        read_spec(str(tmp_path / "missing.ltlf"))


def _expectation(path: pathlib.Path) -> str:
    m = re.search(r"expect: (.*)", path.read_text(encoding="utf-8-sig").splitlines()[0])
    assert m, f"{path} has no '# expect:' line"
    return m.group(1).strip()


@pytest.mark.parametrize("path", sorted(BAD.glob("*.ltlf")), ids=lambda p: p.name)
def test_bad_input_corpus(path):
    with pytest.raises(SymsgError) as info:
        read_spec(str(path))
    err = info.value
    assert isinstance(err, (ParseError, SemanticError))
    rendered = err.render()
    assert rendered.splitlines()[0].startswith(f"{path}:{_expectation(path)}"), rendered
    # the caret line sits under the reported column of the shown source line
    caret = rendered.splitlines()[2]
    assert caret.index("^") - caret.index("|") - 2 == err.span.col - 1


def test_hints():
    def help_of(text):
        with pytest.raises(SymsgError) as info:
            parse_spec(text)
        return " ".join(n.message for n in info.value.notes)

    assert "did you mean 'last'" in help_of("G(a -> end)")
    assert "did you mean '&'" in help_of("a and b")
    assert "write 'robotwin'" in help_of("F RobotWin")
    assert "'&'" in help_of("a \u2227 b")
    assert "lower case" in help_of("F (at X l2)")


# --- round trip: parse(to_text(f)) == f for simplified formulas -------------------------------

NAMES = [LAtom(n) for n in ("a", "b", "goal_term", "x1", "(at red l2)", "(handempty h-1)")]


@functools.lru_cache(maxsize=None)
def any_formula(depth):
    base = st.sampled_from(NAMES + [LTrue(), LFalse(), LLast()])
    if depth == 0:
        return base
    sub = any_formula(depth - 1)
    return st.one_of(
        base,
        st.builds(lambda k, g: k(g), st.sampled_from([LNot, LNext, LWeakNext, LEventually,
                                                      LAlways]), sub),
        st.builds(lambda k, g, h: k(g, h), st.sampled_from([LUntil, LRelease, LWeakUntil,
                                                            LImplies, LEquiv]), sub, sub),
        st.builds(lambda k, gs: k(tuple(gs)), st.sampled_from([LAnd, LOr]),
                  st.lists(sub, min_size=2, max_size=4)))


@given(any_formula(5))
def test_printer_round_trip(f):
    s = simplify(f)
    assert parse_ltlf(to_text(s)) == s
    # the printer parenthesises nested junctions, so unsimplified formulas survive too
    assert parse_ltlf(to_text(f)) == f


@pytest.mark.parametrize("text, meaning", [
    # LTLf2DFA's readings of unparenthesised chains, on one-letter traces
    ("a -> b -> c", lambda a, b, c: (not ((not a) or b)) or c),
    ("a <-> b <-> c", lambda a, b, c: a == b == c),
])
def test_chains_mean_what_ltlf2dfa_means(text, meaning):
    import itertools

    from symsg.logic.ltlf_ast import eval_prop

    f = parse_ltlf(text)
    for bits in itertools.product((False, True), repeat=3):
        letter = {n for n, bit in zip("abc", bits) if bit}
        assert eval_prop(f, letter) == meaning(*bits), (text, letter)


@pytest.mark.parametrize("text, op", [
    ("(Y a)", "'Y' (yesterday)"), ("!(a S b)", "'S' (since)"), ("a S b", "'S' (since)"),
    ("O(a)", "'O' (once)"), ("H a", "'H' (historically)"), ("WY a", "'WY' (weak yesterday)"),
    ("G(a M b)", "'M' (strong release)"), ("(Y a) & b", "'Y' (yesterday)"),
])
def test_past_and_spot_operators_are_refused_never_atoms(text, op):
    with pytest.raises(ParseError) as exc:
        parse_ltlf(text)
    assert exc.value.message.startswith("unsupported operator") and op in exc.value.message
    assert text[exc.value.span.col - 1:].startswith(op.split("'")[1])


@pytest.mark.parametrize("text, expected", [
    ("tt", LTrue()), ("ff", LFalse()), ("tt & !ff", LAnd((LTrue(), LNot(LFalse())))),
    ("(TRUE)", LTrue()), ("F(Goal)", LEventually(LAtom("goal"))), ("ttx", LAtom("ttx")),
])
def test_lydia_constants_and_case_insensitive_parenthesised_names(text, expected):
    assert parse_ltlf(text) == expected


def test_an_operator_glued_to_a_word_is_refused():
    with pytest.raises(ParseError, match="'Goal' reads as the operator 'G' before the atom 'oal'"):
        parse_ltlf("F Goal")
    assert parse_ltlf("Fa") == LEventually(a)
