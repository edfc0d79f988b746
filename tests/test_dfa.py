"""The DFA construction on known families, and its JSON/DOT exports."""

from __future__ import annotations

import itertools
import json
import re

import pytest

from ltlf_oracle import holds           # the independent reference semantics
from symsg.errors import InputError
from symsg.logic.dfa import ltlf_to_dfa
from symsg.logic.dfa_export import dfa_to_dot, dfa_to_json
from symsg.logic.ltlf_ast import eval_prop
from symsg.logic.ltlf_parser import parse_ltlf


def sequencing(n: int) -> str:
    text = f"a{n}"
    for i in range(n - 1, 0, -1):
        text = f"a{i} & F({text})"
    return f"F({text})"


def all_traces(atoms, max_len):
    alphabet = [frozenset(a for a, b in zip(atoms, bits) if b)
                for bits in itertools.product((0, 1), repeat=len(atoms))]
    for n in range(1, max_len + 1):
        yield from (list(t) for t in itertools.product(alphabet, repeat=n))


@pytest.mark.parametrize("n", range(1, 9))
def test_sequencing_task_has_n_plus_1_states(n):
    # the minimal DFA counts how many steps are done: 0..n
    assert ltlf_to_dfa(parse_ltlf(sequencing(n))).num_states == n + 1


@pytest.mark.parametrize("n", range(1, 6))
def test_conjunction_of_eventualities_has_2_to_the_n_states(n):
    # the minimal DFA remembers which subset of the a_i has been seen
    text = " & ".join(f"F a{i}" for i in range(n))
    assert ltlf_to_dfa(parse_ltlf(text)).num_states == 2 ** n


@pytest.mark.parametrize("text, states", [
    ("false", 1),          # rejecting sink only
    ("true", 2),           # initial (empty trace rejected) and accepting sink
    ("last", 3),           # exactly one letter
    ("X true", 3),         # at least two letters
    ("G a", 3),
    ("a U b", 3),
])
def test_small_formulas_sizes(text, states):
    # sizes of the minimal DFAs derived by hand from the semantics
    assert ltlf_to_dfa(parse_ltlf(text)).num_states == states


ARCH = "F(s1 & s2 & top) & G(!(s1 & s2) -> !top)"


def test_arch_task_agrees_with_semantics_on_all_short_traces():
    f = parse_ltlf(ARCH)
    dfa = ltlf_to_dfa(f)
    for t in all_traces(("s1", "s2", "top"), 4):
        assert dfa.accepts(t) == holds(f, t)


def test_empty_trace_is_an_input_error():
    with pytest.raises(InputError):
        ltlf_to_dfa(parse_ltlf("true")).accepts([])


def test_json_has_exactly_the_documented_fields_and_reparses():
    f = parse_ltlf("G(a -> X b) & F c")
    dfa = ltlf_to_dfa(f)
    data = json.loads(json.dumps(dfa_to_json(dfa)))
    assert set(data) == {"states", "initial", "accepting", "atoms", "transitions"}
    assert data["atoms"] == ["a", "b", "c"]
    for row in data["transitions"]:
        assert set(row) == {"from", "to", "guard"}
    # rebuild the automaton from the JSON alone and compare with the semantics
    guards = [(r["from"], r["to"], parse_ltlf(r["guard"])) for r in data["transitions"]]
    for t in all_traces(("a", "b", "c"), 3):
        q = data["initial"]
        for letter in t:
            (q,) = [dst for src, dst, g in guards if src == q and eval_prop(g, letter)]
        assert (q in data["accepting"]) == holds(f, t)


def test_dot_lists_every_state_and_transition():
    dfa = ltlf_to_dfa(parse_ltlf("a U (b & X c)"))
    dot = dfa_to_dot(dfa)
    assert dot.startswith("digraph")
    assert len(re.findall(r"^\s+\d+ -> \d+ \[label=", dot, re.M)) == len(dfa.transitions)
    assert dot.count("doublecircle") == len(dfa.accepting)
    assert "__start -> 0;" in dot


def test_dfa_command_keeps_named_propositions_as_atoms(tmp_path, capsys):
    from symsg.cli import main

    spec = tmp_path / "arch.ltlf"
    spec.write_text("support1 := (at red l2) | (at yellow l2)\n"
                    "support2 := (at red l3) | (at yellow l3)\n"
                    "blue_top := (at blue l4)\n"
                    "F(support1 & support2 & blue_top) & G(!(support1 & support2) -> !blue_top)\n")
    assert main(["dfa", str(spec), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["atoms"] == ["blue_top", "support1", "support2"]
    assert data["states"] == ltlf_to_dfa(parse_ltlf(ARCH)).num_states
    assert main(["dfa", str(spec), "--dot"]) == 0
    assert capsys.readouterr().out.startswith("digraph")


# --- optional: language equivalence with LTLf2DFA + MONA (skipped unless installed) -----------

CORPUS = ["F a", "G a", "a U b", "a R b", "X a", "WX a", "G(a -> X b)", "F(a & F b)",
          "F a & F b", "G(a -> F b)", "(a U b) & G !c", "F(a & last)", ARCH.replace("top", "t")]


def _ltlf2dfa_dfa(text):
    """LTLf2DFA's DFA as (initial, accepting, [(src, dst, guard)]) from its DOT output."""
    ltlf2dfa_parser = pytest.importorskip("ltlf2dfa.parser.ltlf")
    import shutil
    if shutil.which("mona") is None:
        pytest.skip("mona is not installed")
    dot = ltlf2dfa_parser.LTLfParser()(text).to_dfa()
    # "node [shape = doublecircle]; 1; 2; 4;": every number up to the end of the line
    accepting = {int(q) for line in re.findall(r"node \[shape = doublecircle\];([^\n]*)", dot)
                 for q in re.findall(r"\d+", line)}
    initial = int(re.search(r"init -> (\d+);", dot).group(1))
    edges = [(int(s), int(d), parse_ltlf(g.replace("~", "!")))
             for s, d, g in re.findall(r'(\d+) -> (\d+) \[label="([^"]*)"\]', dot)]
    return initial, accepting, edges


@pytest.mark.parametrize("text", CORPUS)
def test_language_equivalence_with_ltlf2dfa(text):
    initial, accepting, edges = _ltlf2dfa_dfa(text)
    ours = ltlf_to_dfa(parse_ltlf(text))
    atoms = sorted(set(ours.atoms))
    alphabet = [frozenset(a for a, b in zip(atoms, bits) if b)
                for bits in itertools.product((0, 1), repeat=len(atoms))]
    # LTLf traces are non-empty: MONA's automaton also decides the empty word (it accepts
    # it for G a, where ours, which is never asked about it, rejects), so acceptance is
    # compared on every pair reached after at least one letter
    seen, todo = set(), [(ours.initial, initial)]
    while todo:  # product exploration: acceptance must agree on every reachable pair
        p, q = todo.pop()
        for x in alphabet:
            pair = (ours.step(p, x), next(d for s, d, g in edges if s == q and eval_prop(g, x)))
            if pair not in seen:
                assert (pair[0] in ours.accepting) == (pair[1] in accepting), text
                seen.add(pair)
                todo.append(pair)
    assert len({p for p, _ in seen} | {ours.initial}) == ours.num_states


def uright(n: int) -> str:
    text = f"p{n}"
    for i in range(n - 1, 0, -1):
        text = f"p{i} U ({text})"
    return text


def _progression_states(text: str) -> int:
    from symsg.logic.ltlf_ast import atoms
    from symsg.logic.progression import Progression, atom_manager, progression_automaton
    from symsg.logic.simplify import nnf, simplify

    f = simplify(nnf(simplify(parse_ltlf(text))))
    names = tuple(sorted(atoms(f)))
    bdd, var_of = atom_manager(names)
    return progression_automaton(Progression(bdd, var_of, f), names).num_states


@pytest.mark.parametrize("n", [3, 6, 13, 20])
def test_nested_until_is_minimal_during_progression(n):
    # p1 U (p2 U ... U pn): the minimal DFA remembers the lowest i whose p_i U ... is
    # still open (n - 1 values), plus the initial state and the accepting and
    # rejecting sinks: n + 1 states. Progression must not visit the 2^(n-1) + 1
    # combinations of open obligations.
    assert ltlf_to_dfa(parse_ltlf(uright(n))).num_states == n + 1
    assert _progression_states(uright(n)) <= n + 2


def test_nested_until_agrees_with_semantics_on_all_short_traces():
    f = parse_ltlf(uright(4))
    dfa = ltlf_to_dfa(f)
    for t in all_traces(("p1", "p2", "p3", "p4"), 3):
        assert dfa.accepts(t) == holds(f, t)


def test_conjunction_of_always_eventually_stays_small():
    # on finite traces G F p holds iff p holds at the last position, so the
    # conjunction accepts the traces whose last letter has every p_i: the initial
    # state is the "last letter lacks some p_i" state, and one accepting state
    f = parse_ltlf(" & ".join(f"G F p{i}" for i in range(30)))
    dfa = ltlf_to_dfa(f)
    assert dfa.num_states == 2
    full = frozenset(f"p{i}" for i in range(30))
    assert dfa.accepts([frozenset(), full]) and not dfa.accepts([full, frozenset({"p0"})])


def test_conjunction_of_eventualities_counts_its_transitions():
    # a state is the set of goals seen; from a state with j goals open every
    # subset of them can be seen next, so 2^j targets: sum_j C(k, j) 2^j = 3^k edges
    k = 9
    dfa = ltlf_to_dfa(parse_ltlf(" & ".join(f"F a{i}" for i in range(k))))
    assert dfa.num_states == 2 ** k and len(dfa.transitions) == 3 ** k
    assert len({(s, t) for s, t, _ in dfa.transitions}) == 3 ** k
