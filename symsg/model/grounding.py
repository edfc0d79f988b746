"""Grounding: action schemas -> ground actions over the typed objects, pruned twice.

1. Static pruning. A predicate that occurs in no effect is *static*; its
   atoms, and equality, are decided by the initial state, so they are
   evaluated while instantiating. Parameters are bound by joining the
   schema's top-level static preconditions with the static facts (as in the
   Fast Downward translator's instantiation, Helmert 2009, section 6) before
   the remaining parameters are enumerated, so that e.g. ``(adjacent ?from
   ?to)`` never enumerates non-adjacent pairs.
2. Relaxed reachability. Ignoring deletes (and treating negative literals as
   satisfiable), a fixpoint from the initial state over-approximates the
   atoms that can ever be true and the ground actions that can ever be
   enabled; the others are dropped and unreachable atoms become false.

The agent parameter (MA-PDDL ``:agent ?a - T``) is the first argument of every
ground action; its declared type decides the player (robot or human). In a
domain where no action has an agent (classical PDDL, IPPC PPDDL) the robot
owns every action and the ground actions' arguments are the parameters alone.
"""

from __future__ import annotations

import itertools
import logging
from dataclasses import dataclass
from fractions import Fraction

from symsg.errors import SemanticError, did_you_mean
from symsg.frontend import pddl_ast as ast
from symsg.model.ground_ast import (
    PFALSE, PTRUE, AtomText, GAdd, GAnd, GDel, GEffect, GNOOP, GProb, GroundAction, GWhen, PAtom,
    PFormula, atom_text, atoms_of, conditional_adds, pand, pnot, por, relaxed_holds,
    simplify_effect, split_atom, substitute,
)
from symsg.model.ir import HUMAN, ROBOT
from symsg.model.objects import Universe

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class GroundTask:
    """The propositional task: reachable fluent atoms, initial state, pruned ground actions."""

    #: fluent atoms that may become true (relaxed reachable or initially true), in a fixed order
    atoms: tuple[AtomText, ...]
    #: true fluent atoms of the initial state
    init: frozenset[AtomText]
    #: true static atoms (static predicates' facts)
    static_true: frozenset[AtomText]
    static_predicates: frozenset[str]
    actions: tuple[GroundAction, ...]
    #: number of ground actions before relaxed-reachability pruning
    instantiated: int = 0


def _error(message: str, node, help_: str | None = None) -> SemanticError:
    e = SemanticError(message, getattr(node, "span", None))
    return e.with_help(help_) if help_ else e


def effect_predicates(domain: ast.Domain) -> frozenset[str]:
    """Predicates that occur in some add or delete effect (the fluent predicates)."""
    out: set[str] = set()

    def walk(e) -> None:
        if isinstance(e, (ast.AddEffect, ast.DeleteEffect)):
            out.add(e.atom.predicate)
        elif isinstance(e, ast.AndEffect):
            for i in e.items:
                walk(i)
        elif isinstance(e, (ast.WhenEffect, ast.ForallEffect)):
            walk(e.effect)
        elif isinstance(e, ast.ProbabilisticEffect):
            for b in e.branches:
                walk(b.effect)

    for a in domain.actions:
        if a.effect is not None:
            walk(a.effect)
    return frozenset(out)


def single_agent(domain: ast.Domain) -> bool:
    """No action has an ``:agent``: a single-agent (MDP) domain whose actions are the robot's."""
    return all(a.agent is None for a in domain.actions)


def player_of(action: ast.ActionDecl, universe: Universe, single: bool = False) -> int:
    """Robot or human, from the declared type of the action's agent (robot if ``single``)."""
    if action.agent is None:
        if single:
            return ROBOT
        raise _error(f"action '{action.name}' has no agent", action,
                     "add `:agent ?r - robot` (or `- human`) to say which player performs it, "
                     "or remove every action's agent (then the robot owns them all)")
    players = set()
    for t in action.agent.types:
        if universe.is_subtype(t, "robot"):
            players.add(ROBOT)
        elif universe.is_subtype(t, "human"):
            players.add(HUMAN)
        else:
            raise _error(f"the agent of action '{action.name}' has type '{t}', which is neither "
                         "'robot' nor 'human' nor a subtype of them", action.agent,
                         "declare the agent as `?r - robot` or `?h - human` (or a subtype)")
    if len(players) != 1:
        raise _error(f"the agent of action '{action.name}' mixes robot and human types",
                     action.agent)
    return players.pop()


class _Grounder:
    """Instantiates formulas and effects under a binding of variables to objects."""

    def __init__(self, domain: ast.Domain, universe: Universe, static_preds: frozenset[str],
                 static_true: frozenset[AtomText], function_values: dict | None = None):
        self.universe = universe
        self.function_values: dict[AtomText, Fraction] = function_values or {}
        self.static_preds = static_preds
        self.static_true = static_true
        self.objects = set(universe.objects)
        self.facts: dict[str, list[tuple[str, ...]]] = {}
        rank = {o: i for i, o in enumerate(universe.objects)}
        for t in static_true:
            pred, args = split_atom(t)
            self.facts.setdefault(pred, []).append(args)
        for fs in self.facts.values():        # declaration order: deterministic ground actions
            fs.sort(key=lambda args: tuple(rank.get(a, -1) for a in args))

    def term(self, t: ast.Term, binding: dict[str, str]) -> str:
        if isinstance(t, ast.Variable):
            if t.name not in binding:
                raise _error(f"unbound variable '?{t.name}'", t)
            return binding[t.name]
        if t.name not in self.objects:
            hint = did_you_mean(t.name, self.objects)
            raise _error(f"unknown object or constant '{t.name}'", t,
                         f"did you mean '{hint}'?" if hint else None)
        return t.name

    def formula(self, f: ast.Formula, binding: dict[str, str]) -> PFormula:
        if isinstance(f, ast.Atom):
            text = atom_text(f.predicate, (self.term(t, binding) for t in f.args))
            if f.predicate in self.static_preds:
                return PTRUE if text in self.static_true else PFALSE
            return PAtom(text)
        if isinstance(f, ast.Equals):
            return PTRUE if self.term(f.left, binding) == self.term(f.right, binding) else PFALSE
        if isinstance(f, ast.Not):
            return pnot(self.formula(f.arg, binding))
        if isinstance(f, ast.And):
            out = []
            for a in f.args:
                g = self.formula(a, binding)
                if g == PFALSE:
                    return PFALSE
                out.append(g)
            return pand(*out)
        if isinstance(f, ast.Or):
            out = []
            for a in f.args:
                g = self.formula(a, binding)
                if g == PTRUE:
                    return PTRUE
                out.append(g)
            return por(*out)
        if isinstance(f, ast.Imply):
            return por(pnot(self.formula(f.left, binding)), self.formula(f.right, binding))
        if isinstance(f, ast.Exists):
            # exists x. (S(x) & phi): only the x that satisfy the static S need expanding
            guard = f.body
            parts = [self.formula(f.body, b) for b in self.bindings(f.params, binding, guard)]
            return por(*parts)
        if isinstance(f, ast.Forall):
            # forall x. (S(x) -> phi): likewise, the other x satisfy the body vacuously
            guard = f.body.left if isinstance(f.body, ast.Imply) else None
            parts = [self.formula(f.body, b) for b in self.bindings(f.params, binding, guard)]
            return pand(*parts)
        raise TypeError(f"not a PDDL formula: {f!r}")

    def bindings(self, params: tuple[ast.TypedName, ...], binding: dict[str, str],
                 guard: ast.Formula | None = None):
        """Extensions of ``binding`` to ``params``; with ``guard``, only those that can make
        its top-level static conjuncts true (joined with the static facts)."""
        names = [p.name for p in params]
        allowed = {p.name: frozenset(self.universe.objects_of(p.types)) for p in params}
        order = {p.name: self.universe.objects_of(p.types) for p in params}
        inner = {k: v for k, v in binding.items() if k not in allowed}
        joined = _static_conjuncts(guard, self.static_preds)
        for partial in _join(joined, self.facts, allowed, inner):
            free = [n for n in names if n not in partial]
            for combo in itertools.product(*(order[n] for n in free)):
                b = dict(partial)
                b.update(zip(free, combo))
                yield b

    def effect(self, e: ast.Effect, binding: dict[str, str], top: bool,
               costs: list[Fraction]) -> GEffect:
        """Ground ``e``; unconditional top-level ``increase`` effects are collected in ``costs``."""
        if isinstance(e, ast.AddEffect):
            return GAdd(self._fluent(e.atom, binding), e.atom, e.span)
        if isinstance(e, ast.DeleteEffect):
            return GDel(self._fluent(e.atom, binding), e.atom, e.span)
        if isinstance(e, ast.AndEffect):
            items = [self.effect(i, binding, top, costs) for i in e.items]
            items = [i for i in items if i != GNOOP]
            return items[0] if len(items) == 1 else GAnd(tuple(items))
        if isinstance(e, ast.WhenEffect):
            c = self.formula(e.condition, binding)
            inner = self.effect(e.effect, binding, False, costs)
            if c == PFALSE or inner == GNOOP:
                return GNOOP
            return inner if c == PTRUE else GWhen(c, inner)
        if isinstance(e, ast.ForallEffect):
            items = [self.effect(e.effect, b, False, costs) for b in self.bindings(e.params, binding)]
            items = [i for i in items if i != GNOOP]
            return items[0] if len(items) == 1 else GAnd(tuple(items))
        if isinstance(e, ast.ProbabilisticEffect):
            total = Fraction(0)
            branches = []
            for b in e.branches:
                if b.prob < 0:
                    raise _error(f"negative probability {b.prob}", b)
                total += b.prob
                if b.prob > 0:
                    branches.append((Fraction(b.prob), self.effect(b.effect, binding, False, costs)))
            if total > 1 + Fraction(1, 10**9):
                raise _error(f"the probabilities of this effect sum to {float(total):g} > 1", e)
            return GProb(tuple(branches), e.span)
        if isinstance(e, ast.IncreaseEffect):
            if e.function != "total-cost":
                raise _error(f"unsupported numeric function '{e.function}'", e,
                             "symsg supports only `(increase (total-cost) k)`")
            if not top:
                raise _error("conditional costs are not supported", e,
                             "put `(increase (total-cost) k)` at the top level of the effect "
                             "(not inside when, forall or probabilistic)")
            amount = Fraction(e.amount)
            if e.amount_function is not None:     # IPC 2008: a static function's value
                text = self._fluent(e.amount_function, binding)
                if text not in self.function_values:
                    costs.append(None)            # undefined: the action is not applicable
                    return GNOOP
                amount = self.function_values[text]
            if amount < 0:
                raise _error(f"negative cost {amount}", e)
            costs.append(amount)
            return GNOOP
        raise TypeError(f"not a PDDL effect: {e!r}")

    def _fluent(self, atom: ast.Atom, binding: dict[str, str]) -> AtomText:
        return atom_text(atom.predicate, (self.term(t, binding) for t in atom.args))


def _static_conjuncts(f: ast.Formula | None, static_preds) -> list[ast.Atom]:
    """Positive static atoms among the top-level conjuncts of a precondition."""
    if f is None:
        return []
    if isinstance(f, ast.And):
        return [a for g in f.args for a in _static_conjuncts(g, static_preds)]
    if isinstance(f, ast.Atom) and f.predicate in static_preds and f.args:
        return [f]
    return []


def _join(static_atoms: list[ast.Atom], facts: dict[str, list[tuple[str, ...]]],
          allowed: dict[str, frozenset[str]], binding: dict[str, str]):
    """Bindings of the variables in ``static_atoms`` that make all of them true (backtracking)."""
    if not static_atoms:
        yield binding
        return
    atom, rest = static_atoms[0], static_atoms[1:]
    for fact in facts.get(atom.predicate, ()):
        if len(fact) != len(atom.args):
            continue
        b = binding
        ok = True
        for t, v in zip(atom.args, fact):
            if isinstance(t, ast.Constant):
                if t.name != v:
                    ok = False
                    break
            elif t.name in b:
                if b[t.name] != v:
                    ok = False
                    break
            elif t.name in allowed:
                if v not in allowed[t.name]:
                    ok = False
                    break
                if b is binding:
                    b = dict(binding)
                b[t.name] = v
            # a variable that is no parameter (quantified): cannot be joined here
        if ok:
            yield from _join(rest, facts, allowed, b)


def instantiate(domain: ast.Domain, problem: ast.Problem, universe: Universe) -> GroundTask:
    """All ground actions whose precondition is not statically false, then relaxed pruning."""
    static_preds = frozenset(p.name for p in domain.predicates) - effect_predicates(domain)
    init_texts = [atom_text(a.predicate, (t.name for t in a.args)) for a in problem.init]
    static_true = frozenset(t for a, t in zip(problem.init, init_texts) if a.predicate in static_preds)
    init = frozenset(t for a, t in zip(problem.init, init_texts) if a.predicate not in static_preds)
    values = {atom_text(t.predicate, (a.name for a in t.args)): Fraction(v)
              for t, v in getattr(problem, "function_values", ())}
    g = _Grounder(domain, universe, static_preds, static_true, values)
    undefined = 0
    facts = g.facts                                  # static facts, each once
    actions: list[GroundAction] = []
    single = single_agent(domain)
    for schema in domain.actions:
        player = player_of(schema, universe, single)
        params = ((schema.agent,) if schema.agent is not None else ()) + tuple(schema.parameters)
        names = [p.name for p in params]
        if len(set(names)) != len(names):
            raise _error(f"action '{schema.name}' has two parameters with the same name", schema)
        allowed = {p.name: frozenset(universe.objects_of(p.types)) for p in params}
        order = {p.name: universe.objects_of(p.types) for p in params}
        joined = _static_conjuncts(schema.precondition, static_preds)
        for partial in _join(joined, facts, allowed, {}):
            free = [n for n in names if n not in partial]
            for combo in itertools.product(*(order[n] for n in free)):
                binding = dict(partial)
                binding.update(zip(free, combo))
                pre = PTRUE if schema.precondition is None else g.formula(schema.precondition, binding)
                if pre == PFALSE:
                    continue
                costs: list[Fraction] = []
                eff = GNOOP if schema.effect is None else g.effect(schema.effect, binding, True, costs)
                if None in costs:
                    # PDDL 2.1: an action whose cost function has no value is not applicable
                    undefined += 1
                    continue
                actions.append(GroundAction(schema.name, tuple(binding[n] for n in names), player,
                                            pre, eff, sum(costs, Fraction(0)), schema.span))
    if undefined:
        log.info("%d ground actions dropped: their cost function has no value in :init", undefined)
    instantiated = len(actions)
    log.info("instantiated %d ground actions from %d schemas (%d static predicates)",
             instantiated, len(domain.actions), len(static_preds))
    reached = relaxed_reachable(init, actions)
    pruned = prune(actions, reached, {a: True for a in static_true})
    atom_order = _atom_order(domain, universe, reached)
    log.info("relaxed reachability: %d fluent atoms, %d of %d ground actions remain",
             len(atom_order), len(pruned), instantiated)
    return GroundTask(atom_order, init, static_true, static_preds, tuple(pruned), instantiated)


def ground_formula(domain: ast.Domain, universe: Universe, task: GroundTask,
                   formula: ast.Formula) -> PFormula:
    """A closed formula (e.g. the problem's goal) over the ground atoms, statics evaluated."""
    g = _Grounder(domain, universe, task.static_predicates, task.static_true)
    f = g.formula(formula, {})
    reachable = frozenset(task.atoms)
    return substitute(f, {a: False for a in set(atoms_of(f)) if a not in reachable})


def relaxed_reachable(init: frozenset[AtomText], actions: list[GroundAction]) -> frozenset[AtomText]:
    """Least fixpoint of the delete relaxation from ``init``: atoms that may ever be true."""
    reached = set(init)
    enabled = [False] * len(actions)
    pending: list[list[tuple[PFormula, AtomText]]] = [[] for _ in actions]
    changed = True
    while changed:
        changed = False
        for i, a in enumerate(actions):
            if not enabled[i]:
                if not relaxed_holds(a.pre, reached):
                    continue
                enabled[i] = True
                pending[i] = [(c, t) for c, t in conditional_adds(a.effect)]
            keep = []
            for c, t in pending[i]:
                if t in reached:
                    continue
                if relaxed_holds(c, reached):
                    reached.add(t)
                    changed = True
                else:
                    keep.append((c, t))
            pending[i] = keep
    return frozenset(reached)


def prune(actions: list[GroundAction], reached: frozenset[AtomText],
          static: dict[AtomText, bool]) -> list[GroundAction]:
    """Drop actions never enabled; fold unreachable atoms (false) into formulas and effects."""
    out = []
    for a in actions:
        if not relaxed_holds(a.pre, reached):
            continue
        known = dict(static)
        known.update((t, False) for t in set(atoms_of(a.pre)) if t not in reached)
        known.update((t, False) for t in _effect_condition_atoms(a.effect) if t not in reached)
        pre = substitute(a.pre, known)
        if pre == PFALSE:
            continue
        eff = simplify_effect(a.effect, known, reached)
        out.append(GroundAction(a.schema, a.args, a.player, pre, eff, a.cost, a.span))
    return out


def _effect_condition_atoms(e: GEffect):
    if isinstance(e, GAnd):
        for i in e.items:
            yield from _effect_condition_atoms(i)
    elif isinstance(e, GWhen):
        yield from atoms_of(e.cond)
        yield from _effect_condition_atoms(e.effect)
    elif isinstance(e, GProb):
        for _, b in e.branches:
            yield from _effect_condition_atoms(b)


def _atom_order(domain: ast.Domain, universe: Universe, atoms) -> tuple[AtomText, ...]:
    """Atoms sorted by predicate declaration, then by the objects' declaration order."""
    pred_rank = {p.name: i for i, p in enumerate(domain.predicates)}
    obj_rank = {o: i for i, o in enumerate(universe.objects)}

    def key(text: str):
        parts = text[1:-1].split()
        return (pred_rank.get(parts[0], len(pred_rank)), parts[0],
                tuple(obj_rank.get(o, len(obj_rank)) for o in parts[1:]))

    return tuple(sorted(atoms, key=key))
