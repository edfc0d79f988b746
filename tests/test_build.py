"""The pipeline entry point: tasks (LTLf specs and goals), labels, warnings, reference sizes."""

import random
from pathlib import Path

import pytest

from symsg.errors import InputError, SemanticError
from symsg.frontend.pddl_parser import parse_problem, read_domain, read_problem
from symsg.logic.dfa import ltlf_to_dfa
from symsg.logic.ltlf_ast import eval_prop
from symsg.logic.spec import parse_spec, read_spec
from symsg.model.from_pddl import build_game
from symsg.model.ir import evaluate
from symsg.model.semantics import apply_outcome

ROOT = Path(__file__).parent.parent
DATA = Path(__file__).parent / "data" / "model"


def true_atoms(game, state):
    return {v.atoms[x] for v, x in zip(game.variables, state)
            if v.kind in ("group", "atom") and v.atoms[x] is not None}


def load(folder):
    return read_domain(str(folder / "domain.pddl")), read_problem(str(folder / "problem.pddl"))


def letter(spec, atoms, statics):
    """The DFA letter of a state: which spec atoms / names hold, evaluated independently."""
    world = atoms | statics
    out = set()
    for name in ltlf_to_dfa(spec.formula).atoms:
        f = spec.expand(name) if name in spec.names else None
        if f is not None:
            holds = eval_prop(f, {a for a in world})
        else:
            text = name if name.startswith("(") else f"({name})"
            holds = text in world
        if holds:
            out.add(name)
    return out


SPEC = """
held := (holding rob o0) | (holding rob o1)
both_up := (at o0 l3) & (at o1 l3)
F(held & X (!held U both_up)) | G !(agent-at hum l2)
"""


@pytest.mark.parametrize("folder,spec_text", [
    (ROOT / "examples" / "arch", None),
    (DATA / "pickplace", SPEC),
])
def test_automaton_agrees_with_the_dfa_on_random_plays(folder, spec_text):
    domain, problem = load(folder)
    spec = read_spec(str(folder / "spec.ltlf")) if spec_text is None else parse_spec(spec_text)
    game = build_game(domain, problem, spec)
    dfa = ltlf_to_dfa(spec.formula)
    statics = {f"({a.predicate} {' '.join(t.name for t in a.args)})".replace(" )", ")")
               for a in problem.init} - {a for v in game.variables for a in v.atoms if a}
    checked = 0
    for seed in range(30):
        rng = random.Random(seed)
        state = game.initial
        q = game.automaton.step(game.automaton.initial, state)
        trace = [letter(spec, true_atoms(game, state), statics)]
        for _ in range(rng.randint(0, 25)):
            acts = [a for a in game.actions if evaluate(a.guard, state)]
            if not acts:
                break
            act = rng.choice(acts)
            o = rng.choices(act.outcomes, weights=[o.prob for o in act.outcomes])[0]
            state = apply_outcome(o.assigns, state)
            q = game.automaton.step(q, state)
            trace.append(letter(spec, true_atoms(game, state), statics))
            assert (q in game.automaton.accepting) == dfa.accepts(trace)
            checked += 1
    assert checked > 100
    assert game.automaton.num_states == dfa.num_states


def test_labels_and_default_task():
    domain, problem = load(DATA / "pickplace")
    game = build_game(domain, problem, parse_spec(SPEC))
    names = [n for n, _ in game.labels]
    assert names[:2] == ["held", "both_up"]
    assert "(agent-at hum l2)" in names and "goal" in names
    plain = build_game(domain, problem)
    assert [n for n, _ in plain.labels] == ["goal"]
    assert plain.automaton.num_states == 2 and plain.automaton.accepting == frozenset({1})
    goal = dict(plain.labels)["goal"]
    s = list(plain.initial)
    assert not evaluate(goal, s)
    assert plain.default_objective is None


def test_spec_can_refer_to_the_problem_goal_and_nullary_predicates():
    d = read_domain(str(DATA / "workshop" / "domain.pddl"))
    p = read_problem(str(DATA / "workshop" / "problem.pddl"))
    g = build_game(d, p, parse_spec("F(goal & !lit)"))
    labels = dict(g.labels)
    state = g.initial
    assert evaluate(labels["lit"], state)               # (lit) is true initially
    assert not evaluate(labels["goal"], state)


def test_no_goal_and_no_spec_is_an_input_error():
    d, p = load(DATA / "pickplace")
    text = (DATA / "pickplace" / "problem.pddl").read_text()
    start = text.index("(:goal")
    no_goal = parse_problem(text[:start] + ")")
    with pytest.raises(InputError, match="no :goal"):
        build_game(d, no_goal)
    assert build_game(d, no_goal, parse_spec("F (free rob)")).automaton.num_states == 2


@pytest.mark.parametrize("formula,message,hint", [
    ("F (at o0 l22)", "unknown object 'l22'", "l2"),
    ("F (att o0 l2)", "unknown predicate 'att'", "at"),
    ("F (at o0)", "takes 2 argument", None),
    ("F (at l2 l2)", "must be of type obj", None),
    ("F fre", "unknown proposition", None),
])
def test_unknown_spec_atoms_are_errors_at_their_span(formula, message, hint):
    d, p = load(DATA / "pickplace")
    text = "# a comment line\n" + formula + "\n"
    with pytest.raises(SemanticError) as exc:
        build_game(d, p, parse_spec(text, "task.ltlf"))
    err = exc.value
    assert message in err.message
    assert err.span is not None and err.span.path == "task.ltlf" and err.span.line == 2
    assert err.span.col == formula.index(formula.split()[1][:1] if formula.split()[1][0] != "(" else "(") + 1
    if hint:
        assert any(hint in n.message for n in err.notes)
    assert "^" in err.render()


def test_atom_the_domain_can_never_make_true_is_a_warning():
    d, p = load(DATA / "leaky")
    # nothing ever puts an object back where... all (at o l) are reachable; (slot r x) is not
    spec = parse_spec("F (at o1 c) | F (slot r c)")
    g = build_game(d, p, spec)
    assert g.info["warnings"] == []
    p2 = parse_problem((DATA / "leaky" / "problem.pddl").read_text().replace("(slot r a)", ""))
    g2 = build_game(d, p2, parse_spec("F (slot r c)"))
    assert [w.message for w in g2.info["warnings"]] == [
        "the atom (slot r c) is never true: the domain cannot make it true and it is not true "
        "initially"]
    assert g2.info["warnings"][0].span.line == 1


def reachable_stats(game):
    """states, choices, transitions of the reachable game (docs/semantics.md section 1), by BFS."""
    seen = {game.initial}
    todo = [game.initial]
    choices = transitions = 0
    while todo:
        s = todo.pop()
        acts = [a for a in game.actions if evaluate(a.guard, s)]
        if not acts:
            choices += 1
            transitions += 1
            continue
        for a in acts:
            succ = {apply_outcome(o.assigns, s) for o in a.outcomes}
            choices += 1
            transitions += len(succ)
            for t in succ:
                if t not in seen:
                    seen.add(t)
                    todo.append(t)
    return len(seen), choices, transitions


@pytest.mark.parametrize("name,expected", [
    ("deadlock", (1700, 7740, 11460)),
    ("tictactoe", (5478, 17125, 33549)),
])
def test_reference_models_have_the_published_sizes(name, expected):
    folder = ROOT / "examples" / name
    d, p = load(folder)
    game = build_game(d, p, read_spec(str(folder / "spec.ltlf")))
    assert reachable_stats(game) == expected


def test_info_reports_counts_groups_and_times():
    d, p = load(DATA / "pickplace")
    info = build_game(d, p).info
    assert info["fluent_atoms"] == 24 and info["static_atoms"] == 5
    assert sum(info["ground_actions_per_player"].values()) == info["ground_actions"]
    assert sum(info["ground_actions_per_schema"].values()) == info["ground_actions"]
    assert {"ground", "invariants", "encode", "task"} <= set(info["time_s"])
    assert all(len(g["atoms"]) >= 2 for g in info["mutex_groups"])
