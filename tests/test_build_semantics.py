"""A tiny, independent PDDL interpreter used as the oracle of the model tests.

States are frozensets of ground atom texts (closed world, static atoms
included). Semantics straight from the AST: typed objects with subtypes,
quantifiers, ``when`` read in the pre-state, PPDDL ``probabilistic`` with
the "no change" remainder, independent products of effects, delete-then-add.
It shares no code with ``symsg.model`` on purpose (it is slow and simple).
"""

from __future__ import annotations

import itertools
from fractions import Fraction

from symsg.frontend import pddl_ast as A
from symsg.model import semantics
from symsg.model.ir import evaluate


def text(pred, args):
    return "(" + " ".join([pred, *args]) + ")"


class Interp:
    def __init__(self, domain: A.Domain, problem: A.Problem):
        self.domain = domain
        self.parents = {t.name: set(t.parents) for t in domain.types}
        self.objects = []
        self.types = {}
        for tn in list(domain.constants) + list(problem.objects):
            if tn.name not in self.types:
                self.objects.append(tn.name)
                self.types[tn.name] = tn.types
        self.init = frozenset(text(a.predicate, [t.name for t in a.args]) for a in problem.init)

    def is_a(self, t, want):
        todo, seen = [t], set()
        while todo:
            x = todo.pop()
            if x == want or want == "object":
                return True
            if x not in seen:
                seen.add(x)
                todo.extend(self.parents.get(x, ()))
        return False

    def objs(self, types):
        return [o for o in self.objects if any(self.is_a(d, t) for d in self.types[o] for t in types)]

    def player(self, schema):
        t = schema.agent.types[0]
        return 0 if self.is_a(t, "robot") else 1

    def ground_actions(self):
        """Every instance of every schema (no pruning at all): (name, schema, binding)."""
        out = []
        for s in self.domain.actions:
            params = [s.agent] + list(s.parameters)
            for combo in itertools.product(*(self.objs(p.types) for p in params)):
                b = {p.name: o for p, o in zip(params, combo)}
                out.append((" ".join([s.name, *combo]), s, b))
        return out

    def term(self, t, b):
        return b[t.name] if isinstance(t, A.Variable) else t.name

    def holds(self, f, s, b):
        if f is None:
            return True
        if isinstance(f, A.Atom):
            return text(f.predicate, [self.term(t, b) for t in f.args]) in s
        if isinstance(f, A.Equals):
            return self.term(f.left, b) == self.term(f.right, b)
        if isinstance(f, A.Not):
            return not self.holds(f.arg, s, b)
        if isinstance(f, A.And):
            return all(self.holds(g, s, b) for g in f.args)
        if isinstance(f, A.Or):
            return any(self.holds(g, s, b) for g in f.args)
        if isinstance(f, A.Imply):
            return (not self.holds(f.left, s, b)) or self.holds(f.right, s, b)
        quant = all if isinstance(f, A.Forall) else any
        return quant(self.holds(f.body, s, {**b, **dict(zip([p.name for p in f.params], c))})
                     for c in itertools.product(*(self.objs(p.types) for p in f.params)))

    def effect(self, e, s, b):
        """Distribution [(prob, adds, dels)] of effect ``e`` in state ``s``."""
        if e is None:
            return [(Fraction(1), frozenset(), frozenset())]
        if isinstance(e, A.AddEffect):
            return [(Fraction(1), frozenset({text(e.atom.predicate, [self.term(t, b) for t in e.atom.args])}),
                     frozenset())]
        if isinstance(e, A.DeleteEffect):
            return [(Fraction(1), frozenset(),
                     frozenset({text(e.atom.predicate, [self.term(t, b) for t in e.atom.args])}))]
        if isinstance(e, A.IncreaseEffect):
            return [(Fraction(1), frozenset(), frozenset())]
        if isinstance(e, (A.AndEffect, A.ForallEffect)):
            if isinstance(e, A.AndEffect):
                parts = [(item, b) for item in e.items]
            else:
                parts = [(e.effect, {**b, **dict(zip([p.name for p in e.params], c))})
                         for c in itertools.product(*(self.objs(p.types) for p in e.params))]
            dist = [(Fraction(1), frozenset(), frozenset())]
            for item, bb in parts:
                sub = self.effect(item, s, bb)
                dist = [(p * q, a1 | a2, d1 | d2) for p, a1, d1 in dist for q, a2, d2 in sub]
            return dist
        if isinstance(e, A.WhenEffect):
            if self.holds(e.condition, s, b):
                return self.effect(e.effect, s, b)
            return [(Fraction(1), frozenset(), frozenset())]
        if isinstance(e, A.ProbabilisticEffect):
            dist = []
            for br in e.branches:
                dist.extend((br.prob * q, a, d) for q, a, d in self.effect(br.effect, s, b))
            rest = 1 - sum(br.prob for br in e.branches)
            if rest > 0:
                dist.append((rest, frozenset(), frozenset()))
            return dist
        raise TypeError(e)

    def successors(self, schema, b, s):
        out = {}
        for p, adds, dels in self.effect(schema.effect, s, b):
            nxt = (s - dels) | adds
            out[nxt] = out.get(nxt, 0) + p
        return {k: v for k, v in out.items() if v > 0}

    def cost(self, schema):
        def walk(e):
            if isinstance(e, A.IncreaseEffect):
                return e.amount
            if isinstance(e, A.AndEffect):
                return sum(walk(i) for i in e.items)
            return 0
        return walk(schema.effect) if schema.effect is not None else 0


# ---------------------------------------------------------------- the IR side (ir.evaluate + rule)

def ir_successors(action, state):
    """{successor: probability} of ``action`` (the IR's reference semantics)."""
    return {s: p for p, s in semantics.successors(action, state)}


def ir_atoms(game, state, constants):
    """The true atoms of an IR state: its variables' atoms plus the constant (static) ones."""
    out = set(constants)
    for v, x in zip(game.variables, state):
        if v.atoms and v.atoms[x] is not None and v.kind in ("group", "atom"):
            out.add(v.atoms[x])
    return frozenset(out)


def ir_constants(game, interp):
    represented = {a for v in game.variables for a in v.atoms if a is not None}
    return frozenset(a for a in interp.init if a not in represented)


# ---------------------------------------------------------------- the tests

import random
from pathlib import Path

import pytest

from symsg.frontend.pddl_parser import read_domain, read_problem
from symsg.model.from_pddl import build_game

DATA = Path(__file__).parent / "data" / "model"
EXAMPLES = Path(__file__).parent.parent / "examples"
DOMAINS = ["pickplace", "workshop", "blocks", "leaky",
           "examples/arch", "examples/deadlock", "examples/pickplace", "examples/pickplace-prob"]


def load(name):
    folder = EXAMPLES / name.split("/", 1)[1] if name.startswith("examples/") else DATA / name
    d = read_domain(str(folder / "domain.pddl"))
    p = read_problem(str(folder / "problem.pddl"))
    return d, p


def walk_and_compare(name, seeds=12, steps=60):
    """Random walks in lockstep: same enabled actions, same successor distributions."""
    domain, problem = load(name)
    game = build_game(domain, problem)
    interp = Interp(domain, problem)
    consts = ir_constants(game, interp)
    instances = interp.ground_actions()
    by_name = {a.name: a for a in game.actions}
    for n, schema, b in instances:
        if n in by_name:
            assert by_name[n].player == interp.player(schema)
            assert by_name[n].cost == pytest.approx(float(interp.cost(schema)))
    visited = 0
    for seed in range(seeds):
        rng = random.Random(seed)
        state = game.initial
        s_atoms, turn = interp.init, 0
        for _ in range(steps):
            assert ir_atoms(game, state, consts) == s_atoms
            assert state[game.turn_var] == turn
            visited += 1
            ir_enabled = {a.name: a for a in game.actions if evaluate(a.guard, state)}
            ref_enabled = {n: (s, b) for n, s, b in instances
                           if interp.player(s) == turn and interp.holds(s.precondition, s_atoms, b)}
            assert set(ir_enabled) == set(ref_enabled)
            if not ir_enabled:
                break
            for n, (schema, b) in ref_enabled.items():
                ref = {(k, 1 - turn): float(v) for k, v in interp.successors(schema, b, s_atoms).items()}
                got = {}
                for k, v in ir_successors(ir_enabled[n], state).items():
                    key = (ir_atoms(game, k, consts), k[game.turn_var])
                    got[key] = got.get(key, 0.0) + v
                assert got.keys() == ref.keys(), n
                for k in ref:
                    assert got[k] == pytest.approx(ref[k], abs=1e-12), n
            act = ir_enabled[rng.choice(sorted(ir_enabled))]
            succ = ir_successors(act, state)
            state = rng.choices(list(succ), weights=list(succ.values()))[0]
            s_atoms, turn = ir_atoms(game, state, consts), state[game.turn_var]
    return visited


@pytest.mark.parametrize("name", DOMAINS)
def test_ir_matches_pddl_semantics_on_random_walks(name):
    assert walk_and_compare(name) > 20


def reachable_atom_sets(name, limit=20000):
    domain, problem = load(name)
    interp = Interp(domain, problem)
    instances = [(s, b) for _, s, b in interp.ground_actions()]
    seen = {interp.init}
    todo = [interp.init]
    while todo and len(seen) < limit:
        s = todo.pop()
        for schema, b in instances:
            if interp.holds(schema.precondition, s, b):
                for nxt in interp.successors(schema, b, s):
                    if nxt not in seen:
                        seen.add(nxt)
                        todo.append(nxt)
    return seen


@pytest.mark.parametrize("name", ["blocks", "leaky", "pickplace"])
def test_mutex_groups_hold_in_every_reachable_state(name):
    """Brute force over the interpreter's reachable states (turns ignored: a superset)."""
    domain, problem = load(name)
    game = build_game(domain, problem)
    states = reachable_atom_sets(name)
    groups = [v for v in game.variables if v.kind == "group"]
    assert groups
    for v in groups:
        members = {a for a in v.atoms if a is not None}
        counts = {len(members & s) for s in states}
        assert max(counts) <= 1, v.name
        if None not in v.atoms:
            assert counts == {1}, v.name
