"""Symbolic strategies: one action per product state, chosen so that it attains the value.

A strategy is an ADD over the product (state and automaton bits) whose value
is 1 + the index of the chosen IR action (``len(game.actions) + 1`` for a
deadlock self-loop, 0 where the player does not move). It is built per effect
group (``choice``: 1 + group index) and then resolved to the group's lowest
enabled action, so the representative is deterministic.

The player who wants to *reach* the target (the maximiser of a probability,
the minimiser of a cost) cannot pick any value-optimal action: inside an end
component it could loop forever. It follows the progress rule: ranks of the
attractor of the target in the game restricted to optimal choices (an
opponent state needs all its optimal choices to make progress), and a state
of rank k takes an optimal choice with a successor of rank < k (inside Prob1
this is the almost-sure attractor strategy). The other player takes the first
optimal choice, except where a cost is +inf for it (outside the reacher's
Prob1): there it plays the spoiling strategy of the Prob1 fixpoint, which
avoids the target with positive probability. :func:`restricted_guards` fixes a
player's strategy; solving the remaining one-player game again is how tests and
``--check-strategy`` check it.

``SymbolicStrategy.items()`` enumerates the product states (small models);
for large models keep the ADD (``add``) and query it with ``action``.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Iterator

from symsg.model import ir

from . import qualitative
from .context import Context
from .qvalues import optimal

if TYPE_CHECKING:
    from .stages import Stage

log = logging.getLogger(__name__)



class SymbolicStrategy:
    """The Strategy protocol over a choice ADD (see the module docstring)."""

    def __init__(self, ctx: Context, player: int, add, choice):
        self.ctx = ctx
        self.player = player
        self.add = add            # 1 + action index (0: not this player's / decided)
        self.choice = choice      # 1 + group index, on the player's states
        self.node_count = add.node_count()

    def _name(self, k: int) -> str | None:
        acts = self.ctx.game.actions
        if k <= 0:
            return None
        return acts[k - 1].name if k <= len(acts) else ir.DEADLOCK

    def action(self, state: tuple[int, ...], q: int) -> str | None:
        k = int(round(self.add.eval(self.ctx.enc.full_assignment(state, q))))
        return self._name(k)

    def items(self) -> Iterator[tuple[tuple[int, ...], int, str]]:
        enc = self.ctx.enc
        support = sorted(enc.state_bits + enc.qbits)
        for assignment, val in self.add.items(support, skip_zero=True):
            state, q = enc.decode(assignment)
            name = self._name(int(round(val)))
            if name is not None:
                yield state, q, name

    def to_json(self) -> dict:
        """Per-state listing (small models) with readable variable values."""
        game = self.ctx.game
        rows = [{"state": game.describe_state(s), "q": q, "action": a} for s, q, a in self.items()]
        return {"player": ("robot", "human")[self.player], "choices": rows}


def _first(ctx: Context, states, cond_of) -> object:
    """1 + the first group (by index) whose condition holds, on ``states``."""
    enc = ctx.enc
    choice = enc.zero
    rem = states
    for g in ctx.groups:
        if rem == enc.zero:
            break
        c = cond_of(g)
        if c is None:
            continue
        sel = rem & c
        if sel != enc.zero:
            choice = choice + sel * float(g.index + 1)
            rem = rem & ~sel
    return choice, rem


def extract(ctx: Context, st: "Stage", v, guards, region, tol: float = 1e-9, progress=None):
    """Choice ADDs for both players from the values ``v``: the reacher's (``st.reacher``)
    with the progress rule inside ``region`` (module docstring).

    ``st`` gives the objective's roles, its target and, for costs, the other player's
    spoiling choice ADD outside the reacher's almost-sure region (``st.spoil``), where
    every choice has Q-value +inf and values cannot tell the one that avoids the target
    (``qualitative.almost_sure_strategy``). ``progress``, when given, is a progress
    choice ADD already computed on ``region`` (``qualitative.almost_sure_strategy`` where
    the value is 1): the ranks are not computed again.
    """
    maxer, reacher, reward, target, spoil = st.maxer, st.reacher, st.reward, st.target, st.spoil
    enc = ctx.enc
    opt = optimal(ctx, v, guards, maxer, reward, tol)
    live = ctx.reach & ~target
    choice = [enc.zero, enc.zero]
    # progress ranks for the reacher inside ``region``: the order in which the
    # chained attractor adds states (qualitative.chained)
    if progress is not None:
        ranks, choice[reacher] = 0, progress * (region & live & ctx.turn_is(reacher))
    else:
        x = target & ctx.reach
        _, ranks, choice[reacher] = qualitative.chained(
            ctx, opt, reacher, x, region & live, lambda g, u: g.some(u), record=True,
            phase="strategy")
    if spoil is not None:
        choice[1 - reacher] = choice[1 - reacher] + spoil * live
    # everything else: first optimal choice, else first allowed choice
    for p in (0, 1):
        todo = live & ctx.turn_is(p) & ~choice[p].nonzero()
        c, rem = _first(ctx, todo, lambda g: opt.get((g.index, p)))
        choice[p] = choice[p] + c
        c, rem = _first(ctx, rem, lambda g: guards.get((g.index, p)))
        choice[p] = choice[p] + c
    log.info("strategy: %d progress sweeps; choice ADDs %d / %d nodes", ranks,
             choice[0].node_count(), choice[1].node_count())
    return choice


def resolve(ctx: Context, player: int, choice) -> SymbolicStrategy:
    """Turn a group choice ADD into an action ADD (lowest enabled action of the group)."""
    enc = ctx.enc
    act = enc.zero
    for g in ctx.groups:
        sel = choice.eq(float(g.index + 1))
        if sel == enc.zero:
            continue
        act = act + sel * g.first_action
    return SymbolicStrategy(ctx, player, act, choice)


def restricted_guards(ctx: Context, guards, player: int, choice) -> dict:
    """The guards with ``player`` fixed to ``choice`` (for evaluating a strategy)."""
    out = dict(guards)
    for g in ctx.groups:
        key = (g.index, player)
        if key in out:
            sel = out[key] & choice.eq(float(g.index + 1))
            if sel == ctx.enc.zero:
                del out[key]
            else:
                out[key] = sel
    return out
