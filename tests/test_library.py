"""The library API used as documented: load -> build -> solve, strategies, the Python builder."""

import math

import pytest

import symsg
from symsg.examples import simulate_pickplace, solve_arch, tictactoe_builder
from symsg.model import semantics as sem


def test_solve_arch_example_script():
    out = solve_arch.main()
    lo, hi = out["bounds"]
    assert lo <= out["value"] <= hi and hi - lo <= 2e-6
    assert out["first"] is not None


def test_saved_strategy_wins_every_play_of_an_almost_sure_game():
    out = simulate_pickplace.main(runs=100)
    assert out["value"] == 1.0
    assert out["wins"] == out["runs"]      # Pmax = 1: the strategy wins surely in every play


@pytest.mark.parametrize("fmt", ["json", "dd"])
def test_strategy_save_load_round_trip(tmp_path, fmt):
    ex = symsg.api.examples_dir() / "arch"
    game = symsg.load(ex / "problem.pddl", ex / "spec.ltlf").build("symbolic")
    res = game.solve("pmax")
    game.save_strategy(res, tmp_path / "s", format=fmt)
    back = game.load_strategy(tmp_path / "s")
    for state, q, action in res.strategy.items():
        assert back.action(state, q) == action


def test_python_built_game_matches_the_pddl_version():
    """Tic-tac-toe in 30 lines of Python == the PDDL tic-tac-toe (sizes and both values)."""
    ex = symsg.api.examples_dir() / "tictactoe"
    pddl = symsg.load(ex / "problem.pddl", ex / "spec.ltlf").build("explicit")
    pddl_h = symsg.load(ex / "problem.pddl", ex / "spec-humanwin.ltlf").build("explicit")
    py_r = symsg.Game(tictactoe_builder.build("robot"), "explicit")
    py_h = symsg.Game(tictactoe_builder.build("human"), "explicit")
    keys = ("states", "choices", "transitions", "deadlocks")
    a, b = pddl.stats(), py_r.stats()
    assert {k: a[k] for k in keys} == {k: b[k] for k in keys}
    assert math.isclose(pddl.solve("pmax").value, py_r.solve("pmax").value, abs_tol=1e-9)
    assert math.isclose(pddl_h.solve("pmin").value, py_h.solve("pmin").value, abs_tol=1e-9)


def test_parse_ltlf_and_dfa_from_the_top_level():
    f = symsg.parse_ltlf("F (a & X F b)")
    dfa = symsg.ltlf_to_dfa(f)
    assert dfa.accepts([{"a"}, {"b"}]) and not dfa.accepts([{"b"}, {"a"}])
    assert symsg.ltlf_to_dfa("F a").num_states == 2


def test_initial_state_is_the_product_initial_state():
    ex = symsg.api.examples_dir() / "arch"
    game = symsg.load(ex / "problem.pddl", ex / "spec.ltlf").build("explicit")
    s, q = game.initial_state()
    assert s == tuple(game.ir.initial) and q == sem.automaton_step(game.ir, game.ir.automaton.initial, s)
