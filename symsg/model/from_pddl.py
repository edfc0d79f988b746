"""The game IR from PDDL: domain + problem (+ LTLf spec, turn model) -> game IR.

Games written in Python instead are built with :mod:`symsg.model.builder`.

One function shows the whole pipeline (as pyperplan does): check, type the
objects, ground (static join, relaxed reachability), expand effects into
outcome distributions, synthesise mutex groups (Helmert 2009), encode atoms
as finite-domain variables, compile the turn model, translate the task into
an automaton. Every phase logs its sizes and is timed in ``game.info``.

A domain in which no action has an ``:agent`` (classical PDDL, IPPC PPDDL) is a
single-agent game, an MDP: the robot owns every action and moves every step
(``game.info["players"] == ["robot"]``, turn model ``robot-only``).
"""

from __future__ import annotations

import logging
import time
from fractions import Fraction

from symsg.errors import SemanticError, Warning_, did_you_mean
from symsg.frontend import pddl_ast as ast
from symsg.model.effects import expand_effect
from symsg.model.finite_domain import make_finite_domain
from symsg.model.grounding import ground_formula, instantiate, single_agent
from symsg.model.invariants import choose_groups
from symsg.model.ir import FALSE, PLAYERS, ROBOT, Action, Game, Outcome
from symsg.model.objects import make_universe
from symsg.model.task import AtomResolver, build_task
from symsg.model.turns import TurnModel, turn_model

log = logging.getLogger(__name__)


def _run_frontend_checks(domain: ast.Domain, problem: ast.Problem) -> list[Warning_]:
    """The frontend's cross-file checks, when that module is present; returns its warnings."""
    try:
        from symsg.frontend import pddl_check
    except ImportError:
        return []
    check = getattr(pddl_check, "check_problem", None)
    found = check(domain, problem) if check is not None else None
    return list(found or [])


def check_init(domain: ast.Domain, problem: ast.Problem, universe) -> None:
    """Every initial atom names a declared predicate with objects of the declared types."""
    preds = {p.name: p for p in domain.predicates}
    src = problem.source
    for a in problem.init:
        if a.predicate not in preds:
            hint = did_you_mean(a.predicate, preds)
            e = SemanticError(f"unknown predicate '{a.predicate}' in :init", a.span, source=src)
            raise e.with_help(f"did you mean '{hint}'?") if hint else e
        decl = preds[a.predicate]
        if len(a.args) != len(decl.params):
            raise SemanticError(f"predicate '{a.predicate}' takes {len(decl.params)} argument(s), "
                                f"got {len(a.args)}", a.span, source=src)
        for i, (t, p) in enumerate(zip(a.args, decl.params), 1):
            if isinstance(t, ast.Variable):
                raise SemanticError(f"variable '?{t.name}' in :init", t.span or a.span, source=src)
            if t.name not in universe.declared:
                hint = did_you_mean(t.name, universe.objects)
                e = SemanticError(f"unknown object '{t.name}'", t.span or a.span, source=src)
                raise e.with_help(f"did you mean '{hint}'?") if hint else e
            if not universe.has_type(t.name, p.types):
                want = " or ".join(p.types)
                raise SemanticError(f"object '{t.name}' has type {universe.type_text(t.name)}, but "
                                    f"argument {i} of '{a.predicate}' must be of type {want}",
                                    t.span or a.span, source=src)


def _turn_model(turns: ast.Turns | None, single: bool, problem: ast.Problem) -> TurnModel:
    """The checked turn model; in a single-agent domain the robot moves every step.

    That is the human-budget-0 model (one ``turn`` variable, always robot). A turn model
    given for a single-agent domain is an error: it would have no human to hand over to.
    """
    if not single:
        return turn_model(turns)
    if turns is not None:
        where = "the problem's (:turns ...) section" if turns is problem.turns else "--turns"
        raise SemanticError(f"{where} sets a turn model, but no action of the domain has an "
                            ":agent: the robot owns every action and moves every step",
                            turns.span, source=problem.source if turns is problem.turns else None)\
            .with_help("remove the turn model, or give every action an :agent (MA-PDDL)")
    return TurnModel("human-budget", ROBOT, False, budget=0)


def build_game(domain: ast.Domain, problem: ast.Problem, spec=None,
               turns: ast.Turns | None = None) -> Game:
    """The game of ``problem`` in ``domain`` with task ``spec`` (default F(goal)).

    ``turns`` overrides the problem's turn model (default: alternate, robot first).
    """
    times: dict[str, float] = {}
    warnings: list[Warning_] = []
    t0 = time.perf_counter()

    def lap(phase: str) -> None:
        nonlocal t0
        now = time.perf_counter()
        times[phase] = now - t0
        t0 = now

    warnings.extend(_run_frontend_checks(domain, problem))
    single = single_agent(domain)
    model = _turn_model(turns if turns is not None else problem.turns, single, problem)
    universe = make_universe(domain, problem)
    check_init(domain, problem, universe)
    lap("check")

    task = instantiate(domain, problem, universe)
    lap("ground")

    expanded = [(a, expand_effect(a.effect)) for a in task.actions]
    lap("effects")

    groups = choose_groups(task.atoms, task.init, expanded)
    lap("invariants")

    turn_vars = model.variables
    enc = make_finite_domain(task.atoms, groups, task.static_true, len(turn_vars))
    base: list[Action] = []
    for a, outcomes in expanded:
        merged: dict[tuple, Fraction] = {}
        for o in outcomes:
            key = enc.assigns(o.literals)
            merged[key] = merged.get(key, Fraction(0)) + o.prob
        outs = tuple(Outcome(float(p), key) for key, p in merged.items())
        guard = enc.formula(a.pre)
        if guard == FALSE:
            continue
        base.append(Action(a.name, a.player, guard, outs, float(a.cost), a.schema, a.args))
    actions = [c for c in (model.apply(a) for a in base) if c is not None]
    if model.pass_when_stuck:
        actions.extend(model.pass_actions(base))
    variables = turn_vars + enc.variables
    initial = model.initial + enc.initial(task.init)
    lap("encode")

    goal = None
    if problem.goal is not None:
        goal = enc.formula(ground_formula(domain, universe, task, problem.goal))
        if goal == FALSE:
            warnings.append(Warning_("the goal can never be true in this problem",
                                     problem.goal.span, source=problem.source))
    possible = frozenset(task.atoms)
    resolver = AtomResolver(domain, universe, enc, possible, goal, spec)
    tk = build_task(resolver, spec)
    warnings.extend(tk.warnings)
    lap("task")

    metric = problem.metric
    # PPDDL's (:metric maximize (reward)) is read as minimize (total-cost) when some action
    # loses reward, else the task is only to reach the goal (docs/pddl.md)
    default_objective = ("rmin" if metric is not None and metric.direction == "minimize"
                         and metric.function == "total-cost"
                         and (not metric.reward or any(a.cost for a in base)) else None)
    per_schema: dict[str, int] = {}
    per_player = {p: 0 for p in PLAYERS}
    for a in base:
        per_schema[a.schema] = per_schema.get(a.schema, 0) + 1
        per_player[PLAYERS[a.player]] += 1
    info = {
        "atoms": len(task.static_true) + len(task.atoms),
        "static_atoms": len(task.static_true),
        "fluent_atoms": len(task.atoms),
        "ground_actions": len(base),
        "ground_actions_instantiated": task.instantiated,
        "ground_actions_per_schema": per_schema,
        "ground_actions_per_player": per_player,
        "variables": len(variables),
        "variable_kinds": {k: sum(1 for v in variables if v.kind == k)
                           for k in sorted({v.kind for v in variables})},
        "mutex_groups": [{"name": v.name, "atoms": [a for a in v.atoms if a is not None],
                          "none": None in v.atoms} for v in enc.variables if v.kind == "group"],
        "players": ["robot"] if single else list(PLAYERS),
        "turn_model": "robot-only" if single else model.kind,
        "dfa_atoms": list(tk.dfa_atoms),
        "warnings": warnings,
        "time_s": times,
    }
    game = Game(tuple(variables), tuple(initial), 0, tuple(actions), tk.automaton, tk.labels,
                problem.name, default_objective, info)
    game.validate()
    log.info("game %s: %d variables (%d groups), %d actions, automaton with %d states; %s",
             game.name, len(variables), len(info["mutex_groups"]), len(actions),
             tk.automaton.num_states, ", ".join(f"{k} {v:.3f}s" for k, v in times.items()))
    for w in warnings:                   # the CLI shows them; here they are only logged
        log.info("warning: %s", w.message)
    return game
