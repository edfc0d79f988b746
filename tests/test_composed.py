"""Composed task automata: one minimal DFA per conjunct, never the product.

The composition must accept exactly what the whole task's minimal DFA accepts
(checked against the independent LTLf semantics of tests/ltlf_oracle.py), and
a game whose automaton is composed must have the same values, counts and
product as the same game with the explicit product automaton, in both
engines (checked against the fixpoint oracle of tests/games.py).
"""

from __future__ import annotations

import itertools

from hypothesis import given
from hypothesis import strategies as st

from games import close, naive_product, values, wide_games
from ltlf_oracle import formulas, holds, traces
from symsg.explicit import solve as explicit_solve
from symsg.logic.dfa import ltlf_to_dfa, task_automata
from symsg.logic.ltlf_ast import LAnd, LAtom, LImplies, LNot, LOr, substitute
from symsg.logic.printer import to_text
from symsg.logic.simplify import simplify
from symsg.model import ir
from symsg.symbolic import ORDERS, model_stats, solve

ATOMS = ("a", "b", "c")


def _letters(atoms):
    return [frozenset(a for a, bit in zip(atoms, bits) if bit)
            for bits in itertools.product((0, 1), repeat=len(atoms))]


SHORT = [list(t) for n in (1, 2, 3) for t in itertools.product(_letters(ATOMS), repeat=n)]


@st.composite
def combinations(draw):
    """A Boolean combination of random formulas: a conjunction, a disjunction, an
    implication of conjunctions (a TLSF spec's shape) or a negated conjunction."""
    fs = draw(st.lists(formulas(3, ATOMS), min_size=2, max_size=4))
    shape = draw(st.sampled_from(["and", "or", "implies", "not-and", "nested"]))
    if shape == "and":
        return LAnd(tuple(fs))
    if shape == "or":
        return LOr(tuple(fs))
    if shape == "implies":
        k = draw(st.integers(1, len(fs) - 1))
        return LImplies(LAnd(tuple(fs[:k])), LAnd(tuple(fs[k:])))
    if shape == "not-and":
        return LNot(LAnd(tuple(fs)))
    return LAnd((fs[0], LOr((fs[1], LAnd(tuple(fs[2:]) or (fs[0],))))))


@given(combinations(), st.lists(traces(ATOMS, 7), min_size=1, max_size=10))
def test_composition_accepts_what_the_minimal_dfa_accepts(f, ts):
    tasks = task_automata(f, compose_above=0)           # always compose
    whole = ltlf_to_dfa(f)
    for t in SHORT + ts:                                # every trace up to length 3
        assert tasks.accepts(t) == whole.accepts(t) == holds(f, t), (to_text(f), t)


@given(formulas(3, ATOMS), st.permutations(ATOMS), st.permutations(ATOMS))
def test_parts_equal_up_to_renaming_share_one_construction(f, p, q):
    """Copies of one formula with permuted atoms are parts of one shape: all but the first
    get the first's DFA renamed. Each must be the minimal DFA of its own part: the same
    states, the same verdict on every trace up to length 3, canonical guards whose texts
    are the printer's, and the same atoms."""
    copies = [substitute(f, {a: LAtom(b) for a, b in zip(ATOMS, perm)}) for perm in (p, q)]
    tasks = task_automata(LAnd((f, *copies)), compose_above=0)
    for part, dfa in tasks.parts:
        direct = ltlf_to_dfa(part)
        assert dfa.num_states == direct.num_states and dfa.atoms == direct.atoms
        for t in SHORT:
            assert dfa.accepts(t) == direct.accepts(t) == holds(part, t), (to_text(part), t)
        for (_, _, g), text in zip(dfa.transitions, dfa.texts):
            assert simplify(g) == g and text == to_text(g)
    assert tasks.accepts(SHORT[5]) == holds(LAnd((f, *copies)), SHORT[5])


def test_an_implication_composes_with_its_assumptions_negated():
    from symsg.logic.dfa import tree_text
    from symsg.logic.ltlf_parser import parse_ltlf
    tasks = task_automata(parse_ltlf("(G a & G b) -> (G (c & d) & F e)"), compose_above=0)
    texts = [to_text(c) for c, _ in tasks.parts]
    assert len(texts) == 5 and tree_text(tasks.acceptance) == "p0 | p1 | (p2 & p3 & p4)"
    assert all(d.num_states <= 3 for _, d in tasks.parts), texts


def test_composition_is_chosen_by_size():
    ten = LAnd(tuple(ltlf_atom_goal(i) for i in range(10)))
    tasks = task_automata(ten)
    assert tasks.composed and len(tasks.parts) == 10 and tasks.product_bound == 2 ** 10
    two = task_automata(LAnd(tuple(ltlf_atom_goal(i) for i in range(2))))
    assert not two.composed and two.dfa.num_states == 4


def ltlf_atom_goal(i):
    from symsg.logic.ltlf_parser import parse_ltlf
    return parse_ltlf(f"F g{i}")


# ---------------------------------------------------------------- games


@st.composite
def composed_games(draw):
    """A random game whose task is its automaton composed with F (v == c) and a 3-state part,
    accepted when all parts accept or by another combination of theirs."""
    game = draw(wide_games())
    var = draw(st.integers(1, len(game.variables) - 1))
    lit = ir.Eq(var, draw(st.integers(0, game.variables[var].size - 1)))
    other = ir.Eq(draw(st.integers(1, len(game.variables) - 1)), 0)
    # "lit, then later other": 0 -> 1 on lit, 1 -> 2 on other, 2 accepting sink
    seq = ir.Automaton(3, 0, frozenset({2}), (
        (0, 1, lit), (0, 0, ir.neg(lit)), (1, 2, other), (1, 1, ir.neg(other)),
        (2, 2, ir.TRUE)))
    parts = [game.automaton, ir.Automaton.eventually(lit), seq]
    parts = draw(st.permutations(parts))[:draw(st.integers(2, 3))]
    n = len(parts)
    trees = [None, ("or", tuple(range(n)))]
    if n == 3:
        trees += [("and", (0, ("or", (1, 2)))), ("or", (("and", (0, 1)), 2))]
    composed = ir.Automaton.compose(parts, draw(st.sampled_from(trees)))
    product = ir.Automaton(composed.num_states, composed.initial, composed.accepting,
                           composed.transitions)
    return (ir.Game(game.variables, game.initial, game.turn_var, game.actions, composed),
            ir.Game(game.variables, game.initial, game.turn_var, game.actions, product))


@given(composed_games(), st.sampled_from(["pmax", "pmin", "rmin"]), st.sampled_from(ORDERS))
def test_composed_task_solves_as_the_product_automaton(pair, objective, order):
    composed, product = pair
    prod = naive_product(product)
    counts = prod.counts
    assert naive_product(composed).counts == counts     # step() of the parts = the product's
    expected = values(prod, objective)[prod.initial]
    stats = model_stats(composed, order=order)
    assert {k: stats[k] for k in counts} == counts
    res = solve(composed, objective, epsilon=1e-9, order=order, check_strategy=True)
    assert close(res.value, expected, 1e-6), (res.value, expected)
    assert close(res.stats["strategy_value"], expected, 1e-6)
    ref = explicit_solve(composed, objective, epsilon=1e-9)
    assert close(ref.value, expected, 1e-6), (ref.value, expected)
    assert ref.stats.get("product_states", counts["product_states"]) == counts["product_states"]


def test_pddl_task_composed_or_not_has_the_same_value(monkeypatch):
    # the paper's arch task is a conjunction F(...) & G(...): force its composition
    import symsg
    import symsg.logic.dfa as dfa_module
    from symsg.api import examples_dir

    folder = examples_dir() / "arch"
    results = {}
    for above in (dfa_module.COMPOSE_ABOVE, 0):
        monkeypatch.setattr(dfa_module, "COMPOSE_ABOVE", above)
        game = symsg.load(folder / "problem.pddl", folder / "spec.ltlf").build("symbolic").ir
        assert bool(game.automaton.parts) == (above == 0)
        results[above] = (solve(game, "pmax", epsilon=1e-9).value,
                          explicit_solve(game, "pmax", epsilon=1e-9).value)
    (a, b), (c, d) = results.values()
    assert close(a, b, 1e-6) and close(c, d, 1e-6) and close(a, c, 1e-6)


# ---------------------------------------------------------------- symsg dfa --stats

def _run(*args):
    import subprocess
    import sys
    return subprocess.run([sys.executable, "-m", "symsg", *args], capture_output=True,
                          text=True, timeout=120)


def test_dfa_stats_reports_the_decomposition_without_transitions(tmp_path):
    # 20 eventualities: a 2^20-state minimal DFA as one automaton, 20 two-state parts
    spec = tmp_path / "goals.ltlf"
    spec.write_text(" & ".join(f"F (at o{i} g{i})" for i in range(20)) + "\n")
    r = _run("dfa", str(spec), "--stats", "--json")
    assert r.returncode == 0, r.stderr
    import json
    st = json.loads(r.stdout)
    assert st["task"] == "composed" and st["product_bound"] == 2 ** 20
    assert [c["states"] for c in st["conjuncts"]] == [2] * 20
    assert st["states"] is None and st["transitions"] is None      # nothing listed
    small = tmp_path / "small.ltlf"
    small.write_text("F a & F b & G !c\n")
    st = json.loads(_run("dfa", str(small), "--stats", "--json").stdout)
    full = json.loads(_run("dfa", str(small), "--json").stdout)
    assert st["task"] == "minimal" and st["states"] == full["states"]
    assert st["transitions"] == len(full["transitions"])


def test_dfa_stats_with_dot_is_a_usage_error(tmp_path):
    spec = tmp_path / "t.ltlf"
    spec.write_text("F a\n")
    r = _run("dfa", str(spec), "--stats", "--dot")
    assert r.returncode == 2 and "--stats" in r.stderr and "Traceback" not in r.stderr
