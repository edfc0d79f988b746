"""The shipped and generated PDDL models are exactly docs/semantics.md's reference games.

Three layers of checks, each against :mod:`tests.reference_models` (plain
Python enumerators written from the prose of docs/semantics.md 5 and 6):

* the reference enumerators themselves reproduce every size docs/semantics.md
  publishes (deadlock, tic-tac-toe, pick-and-place 1to1 and
  pickplace-lost);
* the game the pipeline grounds from the PDDL is *isomorphic* to the
  reference game: a breadth-first walk of the IR with the plain reference
  semantics of :mod:`symsg.model.semantics` maps every IR state to its true
  atoms, and states, players, choices and successor distributions must match
  one to one;
* the explicit engine's ``model_stats`` counts and its values (Pmax 0 / 1 for
  pick-and-place, the tic-tac-toe centre move, the arch value) agree with the
  reference models' own value iteration.
"""

from __future__ import annotations

import functools
from collections import deque
from pathlib import Path

import pytest

import reference_models as R
import generate as GEN
from symsg import explicit
from symsg.frontend.pddl_parser import read_domain, read_problem
from symsg.logic.spec import read_spec
from symsg.model import semantics as sem
from symsg.model.from_pddl import build_game


# ---------------------------------------------------------------- the reference models alone

def test_deadlock_reference_size_is_the_published_one():
    assert R.counts(R.deadlock()) == R.Counts(1700, 7740, 11460, 0)


def test_tictactoe_reference_size_is_the_published_one():
    c = R.counts(R.tictactoe())
    assert (c.states, c.deadlocks) == (5478, 958)
    assert (c.choices - c.deadlocks, c.transitions - c.deadlocks) == (16167, 32591)
    assert (c.choices, c.transitions) == (17125, 33549)


@pytest.mark.parametrize("n,locs", [(1, 4), (2, 5), (2, 6), (3, 6), (3, 7)])
@pytest.mark.parametrize("scenario", ["1to1", "prob"])
def test_pickplace_reference_matches_closed_form(n, locs, scenario):
    assert R.counts(R.pickplace(n, locs, scenario)).states == R.pickplace_state_count(n, locs, scenario)


def test_pickplace_closed_form_gives_the_published_sizes():
    # docs/semantics.md 5.1: 1to1 5 x 8 has 787,500 states, 5 x 9 about 2.3 million
    assert R.pickplace_state_count(5, 8, "1to1") == 787_500
    assert round(R.pickplace_state_count(5, 9, "1to1") / 1e5) == 23


def test_pickplace_lost_reference_size_is_the_published_one():
    # docs/semantics.md 6: pickplace-lost P = 0.02, 3 x 7 has 15,250 states
    assert R.counts(R.pickplace(3, 7, "prob", lost=0.02)).states == 15_250


@pytest.mark.slow
def test_pickplace_lost_reference_size_3x11():
    assert R.counts(R.pickplace(3, 11, "prob", lost=0.02)).states == 205_578


@functools.cache
def _ttt_values(label: str, robot_max: bool) -> tuple[R.Explored, tuple[float, ...]]:
    """The reference tic-tac-toe game and the value of F label (computed once per test run)."""
    ex = R.explore(R.tictactoe())
    return ex, tuple(R.reach_values(ex, lambda s: label in ex.model.labels(s), robot_max=robot_max))


def test_tictactoe_reference_centre_is_the_best_first_move():
    ex, v = _ttt_values("RobotWin", True)
    first = {a: sum(p * v[ex.index[t]] for t, p in d.items()) for a, d in ex.choices[0]}
    assert max(first, key=first.get) == "mark 4"
    assert first["mark 4"] - sorted(first.values())[-2] > 1e-3


# ---------------------------------------------------------------- pipeline helpers

def _game(files: dict[str, str], tmp_path: Path, spec_name: str = "spec.ltlf"):
    """The IR game of generated files, through the pipeline (parse, check, ground)."""
    GEN.write(files, tmp_path)
    return build_game(read_domain(str(tmp_path / "domain.pddl")),
                      read_problem(str(tmp_path / "problem.pddl")),
                      read_spec(str(tmp_path / spec_name)))


def _atoms(game, state) -> frozenset[str]:
    out = set()
    for i, (var, x) in enumerate(zip(game.variables, state)):
        if i == game.turn_var:
            continue
        if var.kind not in ("group", "atom"):
            raise AssertionError(f"unexpected turn-model variable {var.name} in an alternate game")
        if var.atoms and var.atoms[x] is not None:
            out.add(var.atoms[x])
    return frozenset(out)


def _ir_key(game, state) -> tuple[int, frozenset[str]]:
    return state[game.turn_var], _atoms(game, state)


def _ref_key(model: R.Model, state) -> tuple[int, tuple[str, ...]]:
    return state[0], tuple(sorted(model.describe(state)))


def assert_isomorphic(game, model: R.Model, relevant=lambda atom: True) -> R.Counts:
    """Walk the IR game and the reference model in lockstep; fail at the first difference.

    States are identified by (player, true fluent atoms restricted to
    ``relevant``); each state's choices must have the same multiset of
    successor distributions.
    """
    def ikey(s):
        turn, atoms = _ir_key(game, s)
        return turn, tuple(sorted(a for a in atoms if relevant(a)))

    ref = R.explore(model)
    def rkey(s):
        turn, atoms = _ref_key(model, s)
        return turn, tuple(a for a in atoms if relevant(a))

    ref_by_key = {rkey(s): s for s in ref.states}
    assert len(ref_by_key) == len(ref.states), "reference describe() is not injective"
    s0 = tuple(game.initial)
    assert ikey(s0) == rkey(model.initial), "initial states differ"
    seen = {s0}
    queue = deque([s0])
    choices = transitions = deadlocks = 0
    while queue:
        s = queue.popleft()
        key = ikey(s)
        if key not in ref_by_key:
            raise AssertionError(f"pipeline state not in the reference model: {key}")
        r = ref_by_key[key]
        acts = sem.enabled(game, s)
        mine = []
        for a in acts:
            if a.player != s[game.turn_var]:
                raise AssertionError(f"{a.name} enabled on the other player's turn")
            dist = sem.successors(a, s)
            mine.append(sorted((ikey(t), round(p, 9)) for p, t in dist))
            for _, t in dist:
                if t not in seen:
                    seen.add(t)
                    queue.append(t)
        theirs = [sorted((rkey(t), round(p, 9)) for t, p in d.items())
                  for _, d in ref.choices[ref.index[r]]]
        if sorted(mine) != sorted(theirs):
            names = [a.name for a in acts]
            raise AssertionError(f"choices differ in {key}:\npipeline {names}\n{sorted(mine)}\n"
                                 f"reference {[n for n, _ in ref.choices[ref.index[r]]]}\n"
                                 f"{sorted(theirs)}")
        if not acts:
            deadlocks += 1
        choices += max(1, len(acts))
        transitions += sum(len(m) for m in mine) if acts else 1
    assert len(seen) == len(ref.states)
    return R.Counts(len(seen), choices, transitions, deadlocks)


def _stats(game) -> R.Counts:
    st = explicit.model_stats(game)
    return R.Counts(st["states"], st["choices"], st["transitions"], st["deadlocks"])


def _solve(game, objective: str):
    """The explicit engine's answer, with sound bounds to 1e-8 for probabilities."""
    if objective in ("pmax", "pmin"):
        return explicit.solve(game, objective, sound=True, epsilon=1e-8)
    return explicit.solve(game, objective)


def assert_value(result, expected: float, tol: float = 1e-7) -> None:
    assert result.lower - tol <= expected <= result.upper + tol, (result.lower, expected, result.upper)


def _pp_relevant(atom: str) -> bool:
    return atom.startswith("(agent-at ") or atom.startswith("(at ")


# ---------------------------------------------------------------- pick-and-place (5.1, 6)

PP_SIZES = [(2, 5), (2, 6), (3, 6)]


@pytest.mark.parametrize("n,locs", PP_SIZES)
@pytest.mark.parametrize("scenario", ["1to1", "prob"])
def test_pickplace_pipeline_is_the_reference_game(n, locs, scenario, tmp_path):
    game = _game(GEN.pickplace(n, locs, scenario), tmp_path)
    expected = R.counts(R.pickplace(n, locs, scenario))
    assert assert_isomorphic(game, R.pickplace(n, locs, scenario), _pp_relevant) == expected


@pytest.mark.parametrize("n,locs", [(2, 5), pytest.param(3, 6, marks=pytest.mark.slow)])
def test_pickplace_lost_pipeline_is_the_reference_game(n, locs, tmp_path):
    game = _game(GEN.pickplace(n, locs, "prob", lost="0.02"), tmp_path)
    model = R.pickplace(n, locs, "prob", lost=0.02)
    assert assert_isomorphic(game, model, _pp_relevant) == R.counts(model)


@pytest.mark.parametrize("n,locs", PP_SIZES + [(3, 7)])
@pytest.mark.parametrize("scenario", ["1to1", "prob"])
def test_pickplace_engine_counts(n, locs, scenario, tmp_path):
    game = _game(GEN.pickplace(n, locs, scenario), tmp_path)
    assert _stats(game) == R.counts(R.pickplace(n, locs, scenario))


def test_pickplace_lost_engine_counts(tmp_path):
    game = _game(GEN.pickplace(3, 7, "prob", lost="0.02"), tmp_path)
    assert _stats(game) == R.counts(R.pickplace(3, 7, "prob", lost=0.02))


@pytest.mark.slow
@pytest.mark.parametrize("n,locs,scenario", [(4, 7, "1to1"), (4, 7, "prob"), (3, 9, "prob")])
def test_pickplace_engine_counts_larger(n, locs, scenario, tmp_path):
    game = _game(GEN.pickplace(n, locs, scenario), tmp_path)
    expected = R.counts(R.pickplace(n, locs, scenario))
    assert expected.states == R.pickplace_state_count(n, locs, scenario)
    assert _stats(game) == expected


@pytest.mark.parametrize("n,locs,scenario,value", [(2, 5, "1to1", 0.0), (3, 6, "1to1", 0.0),
                                                   (2, 5, "prob", 1.0), (3, 6, "prob", 1.0)])
def test_pickplace_pmax_is_zero_or_one(n, locs, scenario, value, tmp_path):
    game = _game(GEN.pickplace(n, locs, scenario), tmp_path)
    assert_value(_solve(game, "pmax"), value)
    # the reference model's own value iteration says the same
    ex = R.explore(R.pickplace(n, locs, scenario))
    ref = R.reach_values(ex, lambda s: {"goalterm", "goalcleaned"} <= ex.model.labels(s))
    assert ref[0] == pytest.approx(value, abs=1e-6)


def test_pickplace_lost_pmax_is_strictly_between(tmp_path):
    game = _game(GEN.pickplace(2, 5, "prob", lost="0.02"), tmp_path)
    ex = R.explore(R.pickplace(2, 5, "prob", lost=0.02))
    ref = R.reach_values(ex, lambda s: {"goalterm", "goalcleaned"} <= ex.model.labels(s))[0]
    assert 0.5 < ref < 1 - 1e-3
    assert_value(_solve(game, "pmax"), ref)


# ---------------------------------------------------------------- deadlock (5.2)

def _dl_relevant(atom: str) -> bool:
    return atom.startswith("(agent-at ") or atom.startswith("(at ")


def test_deadlock_pipeline_is_the_reference_game(examples):
    game = examples.game("deadlock")
    assert assert_isomorphic(game, R.deadlock(), _dl_relevant) == R.Counts(1700, 7740, 11460, 0)


def test_deadlock_engine_counts(examples):
    game = examples.game("deadlock")
    assert _stats(game) == R.Counts(1700, 7740, 11460, 0)


def test_deadlock_costs_and_objective(examples):
    game = examples.game("deadlock")
    assert game.default_objective == "rmin"
    assert {a.cost for a in game.actions} == {1.0}


def test_deadlock_values(examples):
    ex = R.explore(R.deadlock())
    goal = lambda s: {"goalterm", "goalcleaned"} <= ex.model.labels(s)  # noqa: E731
    pmax = R.reach_values(ex, goal)[0]
    assert 0.99 < pmax < 1          # the robot cannot force the task almost surely ...
    assert not R.almost_sure_region(ex, goal)[0]   # ... so Rmin is infinite (PRISM)
    game = examples.game("deadlock")
    assert_value(_solve(game, "pmax"), pmax)
    assert _solve(game, "rmin").value == float("inf")


def test_deadlock_rmin_is_finite_once_the_human_has_stopped(tmp_path):
    # the same game started with the human already at term: now the robot can
    # hide the small box behind the tall one and finish almost surely
    files = GEN.deadlock()
    files["problem.pddl"] = files["problem.pddl"].replace("(agent-at h l2)", "(agent-at h term)")
    game = _game(files, tmp_path)
    ex = R.explore(R.deadlock(initial=(R.ROBOT, 3, 6, (4, 2))))
    goal = lambda s: {"goalterm", "goalcleaned"} <= ex.model.labels(s)  # noqa: E731
    expected = R.cost_values(ex, goal)[0]
    assert 10 < expected < float("inf")
    assert _solve(game, "rmin").value == pytest.approx(expected, rel=1e-5)


# ---------------------------------------------------------------- tic-tac-toe (5.3)

def test_tictactoe_pipeline_is_the_reference_game(examples):
    game = examples.game("tictactoe")
    got = assert_isomorphic(game, R.tictactoe(), lambda a: a.startswith("(mark "))
    assert got == R.Counts(5478, 17125, 33549, 958)


def test_tictactoe_engine_counts(examples):
    game = examples.game("tictactoe")
    assert _stats(game) == R.Counts(5478, 17125, 33549, 958)


def test_tictactoe_robot_opens_in_the_centre(examples):
    game = examples.game("tictactoe")
    result = _solve(game, "pmax")
    assert_value(result, _ttt_values("RobotWin", True)[1][0])
    s0 = tuple(game.initial)
    q0 = game.automaton.step(game.automaton.initial, s0)
    action = result.strategy.action(s0, q0)
    # names are "<schema> <agent> <args>"; the aimed-at cell is the first argument
    assert action is not None and action.split()[0].startswith("robot-play"), action
    assert action.split()[2] == "c22", action


def test_tictactoe_pmin_humanwin(examples):
    game = examples.game("tictactoe", "spec-humanwin.ltlf")
    ex, v = _ttt_values("HumanWin", False)
    first = {a: sum(p * v[ex.index[t]] for t, p in d.items()) for a, d in ex.choices[0]}
    assert min(first, key=first.get) == "mark 4"          # the paper: centre under Pmin too
    assert_value(_solve(game, "pmin"), v[0])


# ---------------------------------------------------------------- arch (5.4)

def _arch_describe(s) -> frozenset[str]:
    _, done, objs = s
    places = ("l1", "l2", "l3", "l4", "rg")
    atoms = {f"(at {R.ARCH_BLOCKS[o]} {places[p]})" for o, p in enumerate(objs)}
    return frozenset(atoms | ({"(done)"} if done else set()))


def _arch_model() -> R.Model:
    m = R.arch()
    return R.Model(m.name, m.initial, m.moves, m.labels, _arch_describe)


def _arch_value() -> float:
    ex = R.explore(R.arch())
    lab = ex.model.labels
    return R.reach_values(ex, lambda s: {"support1", "support2", "blue_top"} <= lab(s),
                          avoid=lambda s: "blue_top" in lab(s)
                          and not {"support1", "support2"} <= lab(s))[0]


def test_arch_pipeline_is_the_reference_game(examples):
    game = examples.game("arch")
    assert assert_isomorphic(game, _arch_model()) == R.counts(R.arch())


def test_arch_value_strictly_between_zero_and_one(examples):
    value = _arch_value()
    assert 0 < value < 1
    game = examples.game("arch")
    assert_value(_solve(game, "pmax"), value)
