"""The engine contract (``symsg.model.solution.Engine``), checked over every registered engine.

Every engine of the registry ``symsg.api.ENGINES`` is reached through the registry,
counts the same reachable game, and returns a certified result whose bounds overlap
every other engine's, with a strategy that names enabled actions, on the shipped
examples and on random games; the options are validated once, before any engine runs.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from symsg import api
from symsg.auto import engine as auto_engine
from symsg.errors import InputError
from symsg.model import ir
from symsg.model.semantics import initial_product
from symsg.model.solution import OBJECTIVES, Limits, SolveOptions

from games import ir_games

COUNTS = ("states", "choices", "transitions", "deadlocks", "product_states")
EPS = 1e-6
#: shipped examples every engine solves in a few seconds: (folder, spec file or None)
EXAMPLES = [("arch", "spec.ltlf"), ("deadlock", "spec.ltlf"), ("flat-tire", None),
            ("servers", None)]


@pytest.fixture(scope="module")
def arch(examples):
    return examples.game("arch")


def _overlap(answers: dict) -> None:
    """Every engine's certified interval overlaps every other's (floating-point slack)."""
    for name, (lo, up) in answers.items():
        for other, (lo2, up2) in answers.items():
            slack = 1e-9 * max(1.0, abs(up2)) if math.isfinite(up2) else 0.0
            assert lo <= up2 + slack, (name, other, answers)


def _certified(game: ir.Game, objective: str) -> dict:
    """Every registered engine's certified interval; and auto's again with its explicit
    shortcut for small models turned off, so that it runs the symbolic pipeline."""
    options = SolveOptions(epsilon=EPS, sound=True, max_iterations=200_000)
    runs = [(name, engine) for name, engine in api.ENGINES.items()] + [("auto-pipeline", None)]
    out = {}
    for name, engine in runs:
        if engine is None:
            with pytest.MonkeyPatch.context() as mp:
                mp.setattr(auto_engine, "EXPLICIT_STATES", 0)
                res = api.ENGINES["auto"].solve(game, objective, options)
            assert not res.engine.startswith("auto(explicit"), res.engine
        else:
            res = engine.solve(game, objective, options)
        assert res.certified, (name, objective)
        assert res.lower <= res.value <= res.upper, (name, res.lower, res.value, res.upper)
        out[name] = (res.lower, res.upper)
    return out


def test_the_registry_holds_every_engine_by_its_name():
    assert set(api.ENGINES) == {"symbolic", "explicit", "hybrid", "auto"}
    assert api.DEFAULT_ENGINE in api.ENGINES
    for name, lazy in api.ENGINES.items():
        engine = api.get_engine(name)
        assert engine is lazy.load() and engine.name == name
        assert callable(engine.solve) and callable(engine.model_stats)


def test_an_unknown_engine_is_an_input_error_naming_the_engines():
    with pytest.raises(InputError, match="unknown engine 'symbolc': expected one of symbolic"):
        api.get_engine("symbolc")


@pytest.mark.parametrize("options", [
    {"epsilon": 0.0}, {"epsilon": 1.0}, {"epsilon": float("nan")}, {"epsilon": "0.1"},
    {"max_iterations": 0}, {"max_iterations": 2.5}, {"max_iterations": True},
    {"timeout": "soon"}, {"max_memory": 1.5},
])
def test_bad_options_are_rejected_once_before_any_engine_runs(options, arch):
    with pytest.raises(InputError, match=next(iter(options))):
        SolveOptions(**options)
    game = api.Game(arch, "explicit")
    with pytest.raises(InputError):
        game.solve("pmax", **options)


def test_options_default_to_the_engines_documented_defaults():
    o = SolveOptions()
    assert (o.epsilon, o.sound, o.max_iterations, o.check_strategy) == (1e-6, False,
                                                                         1_000_000, False)
    assert (o.timeout, o.max_memory) == (None, None)
    assert isinstance(o, Limits)


@pytest.mark.parametrize("name", sorted(api.ENGINES))
def test_every_engine_counts_and_certifies_alike(name, arch):
    engine = api.ENGINES[name]
    ref = api.ENGINES["explicit"].model_stats(arch, Limits())
    stats = engine.model_stats(arch, Limits())
    assert {k: stats[k] for k in COUNTS} == {k: ref[k] for k in COUNTS}
    res = engine.solve(arch, "pmax", SolveOptions(sound=True, check_strategy=True))
    assert res.certified and res.lower <= res.value <= res.upper
    assert res.upper - res.lower <= 2e-6
    lo, up = res.stats["strategy_bounds"]
    assert lo <= res.upper + 1e-9 and res.lower <= up + 1e-9   # the strategy is optimal
    state, q = initial_product(arch)
    assert state[arch.turn_var] == ir.ROBOT            # the robot moves first in arch
    enabled = {a.name for a in arch.actions if a.player == ir.ROBOT
               and ir.evaluate(a.guard, state)}
    assert res.strategy.action(state, q) in enabled


@pytest.mark.parametrize("folder,spec", EXAMPLES)
def test_every_engine_agrees_on_the_shipped_examples(examples, folder, spec):
    game = examples.game(folder, spec)
    _overlap(_certified(game, game.default_objective or "pmax"))


@pytest.mark.parametrize("name", sorted(api.ENGINES))
def test_plain_iteration_is_never_certified(name, arch):
    res = api.ENGINES[name].solve(arch, "pmin", SolveOptions(sound=False))
    if res.iterations:
        assert not res.certified and res.bounds is None and res.lower is None
    ref = api.ENGINES["explicit"].solve(arch, "pmin", SolveOptions(sound=True))
    assert abs(res.value - ref.value) <= 1e-5


@given(ir_games(max_vars=2, max_domain=3, max_actions=5, max_q=3, costs=st.integers(0, 3)),
       st.sampled_from(OBJECTIVES))
def test_every_engine_agrees_on_random_games(game, objective):
    _overlap(_certified(game, objective))


@pytest.mark.parametrize("name", sorted(api.ENGINES))
@pytest.mark.parametrize("folder,spec,objective", [("flat-tire", None, "pmax"),
                                                   ("servers", None, "rmin")])
def test_the_strategy_check_leaves_the_answer_as_it_is(examples, name, folder, spec,
                                                       objective):
    """The check solves another game (the robot fixed); its bounds are reported apart."""
    game = examples.game(folder, spec)
    engine = api.ENGINES[name]
    for sound in (True, False):
        plain = engine.solve(game, objective, SolveOptions(sound=sound))
        checked = engine.solve(game, objective, SolveOptions(sound=sound, check_strategy=True))
        assert "strategy_bounds" in checked.stats and "strategy_bounds" not in plain.stats
        assert (checked.value, checked.lower, checked.upper, checked.iterations) == \
            (plain.value, plain.lower, plain.upper, plain.iterations), (name, sound)
