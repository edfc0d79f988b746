"""Partitioned transition structures: IR actions as substitutions, grouped by effect.

No monolithic T(s, a, s') is built. Ground actions with the same outcome
distribution (probabilities and assignments) and the same cost are merged into
one :class:`Group` whose guard is the union of their guards: wherever two such
actions are both enabled they have the same successors, so every max/min over
choices (and every exists/forall over choices in the qualitative fixpoints)
is the same over groups as over actions. Counting still distinguishes the
actions: a group keeps the number of its actions enabled in each state. An
action that leaves a variable unchanged may belong to several groups, each
where the variable has one value (:func:`absorb_unchanged`: "wait" is "move
to here"), and groups with disjoint guards and one shape are merged into one
(:func:`merge_exclusive`).

Each outcome is an :class:`Effect`. An effect whose assignments are all
unconditional is applied backwards as a cofactor (``V(s[x := v]) =
V|x=v``, no next-state variables, cheaper than the
product with a transition relation, T.V') and forwards as ``(exists x. S) * [x = v]``. A
conditional effect gets a relation over the current bits and the primed bits of
the variables it changes only (the frame of the other variables is implicit).

The product with the automaton (:class:`ProductStep`) is applied to a value
or set once per step: ``U(s, q) = V(s, delta(q, s))`` by cofactoring the
automaton bits, so the per-action work never touches them.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

from symsg.model import ir

from .encoding import Encoding

log = logging.getLogger(__name__)

#: var -> ((condition, value), ...): the first condition that holds gives the new value
VarEffect = tuple[int, tuple[tuple[ir.Expr, int], ...]]


def normalise_outcome(game: ir.Game, outcome: ir.Outcome) -> tuple[VarEffect, ...]:
    """The outcome's assignments per variable, in IR order, cut after an unconditional one."""
    per: dict[int, list[tuple[ir.Expr, int]]] = {}
    done: set[int] = set()
    for asg in outcome.assigns:
        if asg.var in done or asg.cond == ir.FALSE:
            continue
        if game.variables[asg.var].size <= 1:
            continue
        per.setdefault(asg.var, []).append((asg.cond, asg.value))
        if asg.cond == ir.TRUE:
            done.add(asg.var)
    out = []
    for var in sorted(per):
        entries = per[var]
        if len(entries) == 1 and entries[0][0] == ir.TRUE:
            pass
        out.append((var, tuple(entries)))
    return tuple(out)


class Effect:
    """One outcome's successor function, compiled for an encoding."""

    def __init__(self, enc: Encoding, assigns: tuple[VarEffect, ...], cases=None):
        self.enc = enc
        #: for a merge of simple effects (:func:`merge_exclusive`): (condition ADD, effect)
        #: per member, the conditions disjoint; ``pre``/``post`` then work member by member
        self.cases = cases
        #: ``cases`` valid inside a care set only, used by ``pre`` (:meth:`compile_cases`)
        self.pre_cases = None
        self.assigns = assigns
        self.vars = tuple(v for v, _ in assigns)
        self.simple = all(len(c) == 1 and c[0][0] == ir.TRUE for _, c in assigns)
        self.cur_bits = [i for v in self.vars for i in enc.bits[v].cur]
        self.nxt_bits = [i for v in self.vars for i in enc.bits[v].nxt]
        if self.simple:
            self.cofactor: dict[int, int] = {}
            self.new_cube = enc.one
            for var, ((_, val),) in assigns:
                self.cofactor.update(enc.assignment_bits(enc.bits[var].cur, val, enc.nbits[var]))
                self.new_cube = self.new_cube & enc.eq(var, val)
            #: the cofactor as a 0/1 ADD, built once (``pre`` runs it many times per sweep)
            self.cofactor_cube = enc.m.assignment_add(self.cofactor)
        else:
            self.swap = {}
            for c, n in zip(self.cur_bits, self.nxt_bits):
                self.swap[c] = n
                self.swap[n] = c
            rel = enc.one
            for var in self.vars:
                part = enc.zero
                for val in range(enc.game.variables[var].size):
                    part = part | (self.new_value(var, val) & enc.eq(var, val, primed=True))
                rel = rel & part
            self.relation = rel
        self._cur_vars = enc.vars(self.cur_bits)
        self._nxt_vars = enc.vars(self.nxt_bits)

    @property
    def identity(self) -> bool:
        return not self.vars

    @property
    def key(self):
        """A hashable name of the successor function when it is the same everywhere (a
        simple effect or the identity: a cofactor), else None: :meth:`pre` of a case
        split is 0 outside its care set, so it cannot stand for another group's effect."""
        if not self.vars:
            return ()
        if self.simple:
            return tuple(sorted(self.cofactor.items()))
        return None

    @property
    def splittable(self) -> bool:
        """Conditional and not split yet (:meth:`compile_cases`)."""
        return not (self.simple or self.cases is not None or self.pre_cases is not None
                    or not self.vars)

    def compile_cases(self, care, limit: int = 16) -> bool:
        """Split a conditional effect into unconditional ones where ``care`` holds.

        Each combination of branches (the first condition that holds, or none:
        unchanged) of the changed variables is a case, its condition the
        conjunction; combinations that are empty inside ``care`` (a group's
        guard on the reachable states: "at most one object in the gripper") are
        dropped. With at most ``limit`` cases, :meth:`pre` then cofactors case by
        case instead of multiplying by the relation and abstracting the primed
        bits: pick-and-place's "the human leaves and drops what it holds" (one
        case per object) is a large share of value iteration by its relation. Outside
        ``care`` the result is 0 (callers mask by the guard and the reachable
        states); :meth:`post` keeps the relation (reachability runs before).
        """
        if not self.splittable:
            return False
        enc = self.enc
        per_var = []
        for var, conds in self.assigns:
            branches, rem = [], enc.one
            for cond, val in conds:
                c = enc.expr(cond)
                branches.append((rem & c, val))
                rem = rem & ~c
            branches.append((rem, None))
            per_var.append((var, branches))
        cases: list = []

        def split(i, cond, assigns):
            if len(cases) > limit:
                return
            if i == len(per_var):
                cases.append((cond, Effect(enc, tuple((v, ((ir.TRUE, val),))
                                                      for v, val in assigns))))
                return
            var, branches = per_var[i]
            for c, val in branches:
                sub = cond & c
                if sub != enc.zero:
                    split(i + 1, sub, assigns if val is None else assigns + [(var, val)])

        split(0, care, [])
        if len(cases) > limit:
            return False
        self.pre_cases = cases
        return True

    def new_value(self, var: int, value: int):
        """0/1 ADD over the pre-state: the new value of ``var`` is ``value``."""
        enc = self.enc
        conds = dict(self.assigns).get(var, ())
        res = enc.zero
        rem = enc.one
        for cond, val in conds:
            c = enc.expr(cond)
            if val == value:
                res = res | (rem & c)
            rem = rem & ~c
        return res | (rem & enc.eq(var, value))

    def pre(self, f):
        """``f`` evaluated at the successor: ``g(s) = f(succ(s))`` (values or 0/1 sets)."""
        if not self.vars:
            return f
        if self.simple:
            return f.restrict(self.cofactor_cube)
        cases = self.cases if self.cases is not None else self.pre_cases
        if cases is not None:
            # the conditions are disjoint: one if-then-else per case, 0 where none holds
            # (one operation per case, where masking and summing took two)
            m = self.enc.m
            out = self.enc.zero
            for cond, eff in reversed(cases):
                out = m.ite(cond, f.restrict(eff.cofactor_cube), out)
            return out      # no case: empty care set
        return (f.permute(self.swap) * self.relation).sum_abstract(self._nxt_vars)

    def post(self, states):
        """The image of a 0/1 set of states under this effect."""
        if not self.vars:
            return states
        if self.simple:
            return states.or_abstract(self._cur_vars) & self.new_cube
        if self.cases is not None:
            out = None
            for cond, eff in self.cases:
                sub = states & cond
                if sub == self.enc.zero:
                    continue
                g = eff.post(sub)
                out = g if out is None else out | g
            return self.enc.zero if out is None else out
        return (states & self.relation).or_abstract(self._cur_vars).permute(self.swap)


@dataclass
class Group:
    """Actions with one outcome distribution and cost; ``actions`` are indices into game.actions."""

    index: int
    actions: list[int]
    outcomes: list[tuple[float, Effect]]
    cost: float
    guard: object = None              # 0/1 ADD: some action of the group is enabled
    enabled_count: object = None      # ADD: how many actions of the group are enabled
    deadlock: bool = False
    first_action: object = None       # ADD: 1 + index of the lowest enabled action (0: none)
    _distinct: object = field(default=None, repr=False)
    #: (action index, condition) per member: the action belongs to the group where its guard
    #: and the condition hold (``ir.TRUE``, or ``x = c`` for an action absorbed by
    #: :func:`absorb_unchanged`); filled by :func:`build_groups`
    parts: list = field(default_factory=list)

    def some(self, u):
        """States where some outcome's successor is in the 0/1 set ``u`` (ignores the guard)."""
        f = None
        for _, eff in self.outcomes:
            g = eff.pre(u)
            f = g if f is None else f | g
        return f

    def all(self, u):
        """States where every outcome's successor is in the 0/1 set ``u`` (ignores the guard)."""
        f = None
        for _, eff in self.outcomes:
            g = eff.pre(u)
            f = g if f is None else f & g
        return f

    def expect(self, u):
        """Expected value of ``u`` at the successor (ignores guard and cost)."""
        f = None
        for p, eff in self.outcomes:
            g = eff.pre(u)
            g = g if p == 1.0 else g * p
            f = g if f is None else f + g
        return f

    def image(self, states):
        f = None
        for _, eff in self.outcomes:
            g = eff.post(states)
            f = g if f is None else f | g
        return f

    def distinct_successors(self, enc: Encoding):
        """ADD over the pre-state: the number of distinct successors of one choice.

        Outcomes differ only in the variables they change, so this counts, per
        pre-state, the distinct new values of those variables: the successor relations
        of all outcomes (unchanged variables kept equal) are disjoined and summed over
        the primed bits, one operation per outcome (comparing outcomes pairwise was
        quadratic in their number, and IPPC-style ``forall`` effects have hundreds)."""
        if self._distinct is None:
            effs = [e for _, e in self.outcomes]
            changed = sorted({v for e in effs for v in e.vars})
            if len(effs) == 1 or not changed:
                self._distinct = enc.one * 1.0
            else:
                union = enc.zero
                for e in effs:
                    union = union | _successor_relation(enc, e, changed)
                nxt = [i for v in changed for i in enc.bits[v].nxt]
                self._distinct = (union * 1.0).sum_abstract(enc.vars(nxt))
        return self._distinct


def _successor_relation(enc: Encoding, e: Effect, variables: list[int]):
    """0/1 ADD over current and primed bits of ``variables``: ``e``'s successor (a
    variable ``e`` leaves alone keeps its value)."""
    rel = enc.one
    for var in variables:
        part = enc.zero
        for val in range(enc.game.variables[var].size):
            now = e.new_value(var, val) if var in e.vars else enc.eq(var, val)
            part = part | (now & enc.eq(var, val, primed=True))
        rel = rel & part
    return rel


def _shape(g: Group) -> tuple:
    """What a merge must preserve: cost, and per outcome its probability and changed variables."""
    return (g.cost, tuple(sorted((p, e.vars) for p, e in g.outcomes)))


def _merged_effect(enc: Encoding, members: list[tuple[ir.Expr, object, Effect]]) -> Effect:
    """One effect doing ``effect_m`` where ``cond_m`` holds (the conditions are disjoint);
    members are (condition as IR, the same condition as an ADD, effect)."""
    assigns = []
    for var in members[0][2].vars:
        per = [(cond, dict(eff.assigns)[var]) for cond, _, eff in members]
        if all(len(es) == 1 and es[0][0] == ir.TRUE for _, es in per) and \
                len({es[0][1] for _, es in per}) == 1:
            assigns.append((var, per[0][1]))         # the same unconditional value for all
            continue
        assigns.append((var, tuple((ir.conj(cond, c), v) for cond, es in per for c, v in es)))
    cases = None
    same = all(len(es) == 1 and es[0][0] == ir.TRUE for _, es in assigns)
    if not same and all(eff.simple for _, _, eff in members):
        # (the same effect for every member, the human quitting: one shared cofactor)
        cases = [(guard, eff) for _, guard, eff in members]
    return Effect(enc, tuple(assigns), cases)


def merge_exclusive(enc: Encoding, game: ir.Game, groups: list[Group]) -> list[Group]:
    """Merge groups of the same shape whose guards are pairwise disjoint into one group.

    In every state at most one member is enabled, so the merged group is still
    one choice per state, with the member's distribution: outcome k of the
    merged group applies outcome k of the enabled member (a conditional
    effect: member by member when the members' effects are unconditional,
    ``Effect.cases``, else through a relation over the changed variables' bits).
    Pick-and-place's ``place o at l`` for every l (the agent's location
    decides l) become one group per object: the chained fixpoints batch and
    close over one group per object instead of one per (object, location).
    """
    classes: list[list[Group]] = []
    unions: list[object] = []
    by_shape: dict = {}
    for g in groups:
        candidates = by_shape.setdefault(_shape(g), [])
        for ci in candidates:
            if (unions[ci] & g.guard) == enc.zero:
                classes[ci].append(g)
                unions[ci] = unions[ci] | g.guard
                break
        else:
            candidates.append(len(classes))
            classes.append([g])
            unions.append(g.guard)
    out: list[Group] = []
    for members in classes:
        if len(members) == 1:
            g = members[0]
            g.index = len(out)
            out.append(g)
            continue
        outs = []
        sorted_outs = [sorted(g.outcomes, key=lambda pe: (pe[0], pe[1].vars, repr(pe[1].assigns)))
                       for g in members]
        conds = [ir.disj(*[ir.conj(game.actions[i].guard, c) for i, c in g.parts])
                 for g in members]
        for k in range(len(sorted_outs[0])):
            p = sorted_outs[0][k][0]
            outs.append((p, _merged_effect(enc, [(c, m.guard, so[k][1]) for c, m, so
                                                 in zip(conds, members, sorted_outs)])))
        g = Group(len(out), sorted({i for m in members for i in m.actions}), outs,
                  members[0].cost, parts=[pc for m in members for pc in m.parts])
        g.guard = enc.zero
        g.enabled_count = enc.zero
        g.first_action = enc.zero
        for m in members:
            g.guard = g.guard | m.guard
            g.enabled_count = g.enabled_count + m.enabled_count
            g.first_action = g.first_action + m.first_action
        out.append(g)
    return out


def _distribution(outcomes) -> tuple:
    """An action's outcome distribution, ``(prob, normalise_outcome(...))`` pairs, as a
    hashable key (outcomes to the same successor function merged)."""
    merged: dict = {}
    for prob, key in outcomes:
        merged[key] = merged.get(key, 0.0) + prob
    return tuple(sorted(merged.items(), key=lambda kv: repr(kv[0])))


def absorb_unchanged(enc: Encoding, game: ir.Game, norm: list, keyed: dict) -> int:
    """Move actions that leave a variable unchanged into the groups that set it, value by value.

    ``norm``: per action, its ``(prob, normalise_outcome(...))`` pairs; ``keyed``:
    (distribution, cost) -> [(action index, ir.TRUE)], updated in place.
    An action that does not change ``x`` in some outcome does, where ``x = c``,
    exactly what it would do with ``x := c`` added to those outcomes. If for every
    value ``c`` its guard allows, that distribution is another group's, the action
    joins those groups, each where ``x = c``, and has no group of its own. PDDL's
    "wait" (enabled everywhere) next to "move ?from ?to" with ``?from != ?to``, and
    "the human stays" next to "the human moves": as its own group the no-op's
    Q-value is the whole value function, and the maximum over "move to l for l !=
    here" and "stay" depends on where the agent is, whereas over "move to l (here
    included)" it does not, and the value ADD's products stay smaller. Only
    unconditional assignments count: an outcome with a conditional assignment to
    ``x`` keeps the action out for ``x``. Returns how many actions were absorbed.
    """
    sizes = [v.size for v in game.variables]
    absorbed = 0
    for idx, a in enumerate(game.actions):
        outs = norm[idx]
        own = (_distribution(outs), float(a.cost))
        guard = None
        for x in range(len(game.variables)):
            if x == game.turn_var or sizes[x] <= 1:
                continue
            entries = [dict(key).get(x) for _, key in outs]
            if all(e is not None for e in entries) or \
                    any(e is not None and (len(e) != 1 or e[0][0] != ir.TRUE) for e in entries):
                continue
            if guard is None:
                guard = enc.expr(a.guard)
            targets = []
            for c in range(sizes[x]):
                if (guard & enc.eq(x, c)) == enc.zero:
                    continue
                aug = [(p, key if dict(key).get(x) is not None
                        else tuple(sorted(key + ((x, ((ir.TRUE, c),)),))))
                       for p, key in outs]
                k = (_distribution(aug), float(a.cost))
                if k == own or k not in keyed:
                    targets = None
                    break
                targets.append((k, c))
            if not targets:
                continue
            keyed[own] = [(i, cond) for i, cond in keyed[own] if i != idx]
            if not keyed[own]:
                del keyed[own]
            for k, c in targets:
                keyed[k].append((idx, ir.Eq(x, c)))
            absorbed += 1
            break
    return absorbed


def build_groups(enc: Encoding, game: ir.Game, merge: bool = True) -> list[Group]:
    """Group the game's actions by (outcome distribution, cost) (:func:`absorb_unchanged`
    first), merge disjoint groups of one shape (:func:`merge_exclusive`); add the
    deadlock group last."""
    norm = [[(o.prob, normalise_outcome(game, o)) for o in a.outcomes] for a in game.actions]
    keyed: dict = {}
    for idx, a in enumerate(game.actions):
        keyed.setdefault((_distribution(norm[idx]), float(a.cost)), []).append((idx, ir.TRUE))
    absorbed = absorb_unchanged(enc, game, norm, keyed) if merge else 0
    groups: list[Group] = []
    any_guard = enc.zero
    for (dist, cost), parts in keyed.items():
        parts = sorted(parts, key=lambda ic: ic[0])
        outs = [(p, Effect(enc, eff)) for eff, p in dist]
        g = Group(len(groups), sorted({i for i, _ in parts}), outs, cost, parts=parts)
        guard = enc.zero
        count = enc.zero
        first = enc.zero
        for idx, cond in reversed(parts):
            ga = enc.expr(ir.conj(game.actions[idx].guard, cond))
            guard = guard | ga
            count = count + ga
            first = enc.m.ite(ga, enc.m.const(float(idx + 1)), first)
        g.guard, g.enabled_count, g.first_action = guard, count, first
        any_guard = any_guard | guard
        groups.append(g)
    if absorbed:
        log.info("transitions: %d actions that leave a variable unchanged absorbed into the "
                 "groups that set it", absorbed)
    n_plain = len(groups)
    if merge:
        groups = merge_exclusive(enc, game, groups)
    dead = Group(len(groups), [], [(1.0, Effect(enc, ()))], 0.0, deadlock=True)
    dead.guard = ~any_guard
    dead.enabled_count = dead.guard
    dead.first_action = dead.guard * float(len(game.actions) + 1)
    groups.append(dead)
    log.info("transitions: %d actions in %d effect groups (%d before merging; + deadlock), "
             "guard nodes %d", len(game.actions), len(groups) - 1, n_plain,
             sum(g.guard.node_count() for g in groups))
    return groups


def shape_of(g: Group) -> tuple[int, ...]:
    """The variables some outcome of ``g`` changes."""
    return tuple(sorted({v for _, e in g.outcomes for v in e.vars}))


def batches_by_shape(items: list, group_of=lambda it: it) -> list[list]:
    """``items`` (groups, or tuples holding one) batched by :func:`shape_of`, in order."""
    out: dict = {}
    for it in items:
        out.setdefault(shape_of(group_of(it)), []).append(it)
    return list(out.values())


def interleave(others: list[list], connectors: list[list]) -> list[list]:
    """Every batch of ``others`` followed by all ``connectors`` (:func:`split_connectors`)."""
    if not connectors:
        return others
    return [b for o in others for b in [o] + connectors]


def split_connectors(batches: list[list]) -> tuple[list[list], list[list]]:
    """(connectors, others): the widest batches (most groups, at least 2) and the rest.

    The widest batch of a player is its many alternative choices that change
    the same variables: the agent's moves in pick-and-place (move to l, for
    every l). Moves connect the other steps of a plan (move, grasp, move,
    place), so the chained fixpoints apply the connectors after every other
    batch: one sweep then follows a whole plan instead of one step of it, and
    the fixpoints (Prob0, reachability) take fewer sweeps. No connectors (all
    batches of one width) gives the plain order.
    """
    widest = max((len(b) for b in batches), default=0)
    connectors = [b for b in batches if len(b) == widest]
    others = [b for b in batches if len(b) < widest]
    if widest < 2 or not others:
        return [], batches
    return connectors, others


class ProductStep:
    """The automaton's step on the successor's label, applied to whole sets or values."""

    def __init__(self, enc: Encoding, aut: ir.Automaton):
        self.enc = enc
        self.aut = aut
        self.by_src: dict[int, list[tuple[int, object]]] = {}
        for src, dst, guard in aut.transitions:
            self.by_src.setdefault(src, []).append((dst, enc.expr(guard)))

    def back(self, v, parts=None):
        """``U(s, q) = v(s, delta(q, s))``: the value of entering ``s`` with automaton state q.
        (``parts`` is :class:`~symsg.symbolic.composed.ComposedStep`'s; one automaton is
        always stepped whole.)"""
        enc = self.enc
        if not enc.qbits:
            f = enc.zero
            for dst, g in self.by_src.get(0, []):
                f = f + g * v
            return f
        cof = {dst: v.restrict(enc.q_assign_cube(dst)) for dst in range(self.aut.num_states)}
        out = enc.zero
        for src, trans in self.by_src.items():
            part = enc.zero
            for dst, g in trans:
                part = part + g * cof[dst]
            out = out + enc.q_eq(src) * part
        return out

    def forward(self, x, parts=None):
        """The product states ``(s, delta(q, s))`` for ``(s, q)`` in the 0/1 set ``x``
        (``parts`` as in :meth:`back`)."""
        enc = self.enc
        if not enc.qbits:
            return x
        out = enc.zero
        for src, trans in self.by_src.items():
            xs = x.restrict(enc.q_assign_cube(src))
            for dst, g in trans:
                out = out | (xs & g & enc.q_eq(dst))
        return out

    def initial(self, state) -> int:
        return self.aut.step(self.aut.initial, state)


def compile_cases(ctx) -> int:
    """:meth:`Effect.compile_cases` for every conditional effect, inside its group's guard on
    the reachable states (after reachability); returns how many were split."""
    care_states = ctx.game_reach if ctx.game_reach is not None else ctx.reach
    done = 0
    for g in ctx.groups:
        care = None
        for _, eff in g.outcomes:
            if not eff.splittable:
                continue
            if care is None:
                care = g.guard & care_states
            done += eff.compile_cases(care)
    return done
