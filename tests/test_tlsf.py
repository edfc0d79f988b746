"""The TLSF reader of the SYNTCOMP benchmark (benchmarks/tlsf.py), on small specs written
here: each expansion is checked against a formula written out by hand, by the LTLf
semantics (tests/ltlf_oracle.py) on every trace of up to three letters."""

from __future__ import annotations

import itertools

import pytest

import tlsf as TLSF
from ltlf_oracle import holds
from symsg.logic.ltlf_parser import parse_ltlf


def _traces(atoms, max_len=3):
    letters = [frozenset(c) for k in range(len(atoms) + 1)
               for c in itertools.combinations(atoms, k)]
    for n in range(1, max_len + 1):
        yield from itertools.product(letters, repeat=n)


def same_meaning(text: str, expected: str, atoms) -> None:
    f, g = parse_ltlf(text), parse_ltlf(expected)
    for trace in _traces(atoms):
        assert holds(f, list(trace)) == holds(g, list(trace)), (text, trace)


BASIC = """
INFO {
  TITLE:       "basic"
  DESCRIPTION: "plain TLSF"
  SEMANTICS:   Finite,Moore
  TARGET:      Moore
}
MAIN {
  INPUTS { r; ; }
  OUTPUTS { g; }
  GUARANTEES {
    G (r -> X[!] g);    // strong next
    r -> X g;           /* weak next */
  }
}
"""


def test_plain_spec_signals_and_the_two_nexts():
    spec = TLSF.read_tlsf(BASIC)
    assert spec.title == "basic" and spec.semantics == "Finite,Moore"
    assert spec.inputs == ["r"] and spec.outputs == ["g"]
    # X[!] needs a next position, X does not: r at the last position violates only G(r -> X[!] g)
    same_meaning(spec.text(), "G(r -> X g) & (r -> WX g)", ("r", "g"))
    f = parse_ltlf(spec.text())
    assert not holds(f, [{"r", "g"}])
    assert holds(parse_ltlf(TLSF.to_text(spec.sections["guarantee"][1])), [{"r"}])


PARAMETRIC = """
INFO { TITLE: "bus" DESCRIPTION: "" SEMANTICS: Mealy,Finite TARGET: Mealy }
GLOBAL {
  PARAMETERS { n = 3; }
  DEFINITIONS {
    one(x) = ||[0 <= i < SIZEOF x] x[i];
    order(x) = &&[i IN {1..(SIZEOF x) - 1}] (x[i] -> x[i - 1]);
    last = n - 1;
  }
}
MAIN {
  INPUTS { go; }
  OUTPUTS { s[n]; }
  INITIALLY { go; }
  PRESET { !s[last]; }
  REQUIRE { F go; }
  ASSERT { order(s); }
  GUARANTEES { F one(s) && s[0] U s[last]; }
}
"""


def test_parameters_functions_buses_and_big_operators():
    spec = TLSF.read_tlsf(PARAMETRIC)
    assert spec.outputs == ["s_0", "s_1", "s_2"]
    expected = ("(go & G F go) -> (!s_2 & G((s_1 -> s_0) & (s_2 -> s_1)) "
                "& F(s_0 | s_1 | s_2) & (s_0 U s_2))")
    same_meaning(spec.text(), expected, ("go", "s_0", "s_1", "s_2"))


def test_parameter_override_changes_the_bus():
    spec = TLSF.read_tlsf(PARAMETRIC, params={"n": 2})
    assert spec.outputs == ["s_0", "s_1"]
    same_meaning(spec.text(), "(go & G F go) -> (!s_1 & G(s_1 -> s_0) & F(s_0 | s_1) "
                              "& (s_0 U s_1))", ("go", "s_0", "s_1"))


@pytest.mark.parametrize("body, expected", [
    ("a U b U c", "a U (b U c)"),                       # right-associative
    ("a -> b -> c", "a -> (b -> c)"),
    ("!a && b || c", "((!a) & b) | c"),
    ("a <-> b && c", "a <-> (b & c)"),
    ("X[!] a U b", "(X a) U b"),                        # unary binds tighter than U
    ("G a && F b -> c", "((G a) & (F b)) -> c"),
    ("&&[i IN {}] a", "true"),
])
def test_precedence(body, expected):
    text = TLSF.read_tlsf("MAIN { INPUTS { a; b; } OUTPUTS { c; } GUARANTEES { "
                          f"{body}; }} }}").text()
    same_meaning(text, expected, ("a", "b", "c"))


def test_unknown_names_are_refused():
    with pytest.raises(TLSF.TlsfError, match="unknown name"):
        TLSF.read_tlsf("MAIN { INPUTS { a; } OUTPUTS { } GUARANTEES { F b; } }")
    with pytest.raises(TLSF.TlsfError, match="out of"):
        TLSF.read_tlsf("MAIN { INPUTS { a[2]; } OUTPUTS { } GUARANTEES { a[2]; } }")
