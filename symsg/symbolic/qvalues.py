"""Q-values on decision diagrams: one choice's, the extremum over a player's, and the
optimal choices, shared by value iteration (``iteration``) and strategy extraction
(``strategy``).

A choice of effect group ``g`` at ``v`` is worth ``g.expect(step.back(v))`` plus the
group's cost for expected-cost objectives. Choices a player may not take are masked
(-inf before a max, +inf before a min: storm's convention) before they are folded.
"""

from __future__ import annotations

import math

from .context import Context

INF = math.inf


def q_value(g, u, reward: bool, delta: float = 0.0):
    """Q-value of one choice of group ``g`` given ``u = step.back(v)``: expectation (+ cost,
    + ``delta``: every cost raised by it, ``iteration.proper_upper_bound``)."""
    q = g.expect(u)
    c = g.cost + delta if reward else 0.0
    return q + c if c else q


def fold(m, acc, guard, q, maximise: bool):
    """``acc`` max= (min=) ``q`` where ``guard`` holds; -inf (+inf) elsewhere: the mask."""
    t = m.ite(guard, q, m.const(-INF if maximise else INF))
    return t if acc is None else (acc.max(t) if maximise else acc.min(t))


def affine_classes(items: list) -> list[tuple[float, list, float, list]]:
    """``items`` ((group, guard) pairs) in classes whose Q-values differ in one outcome only.

    A group's Q-value is ``p * u(head(s)) + T(s) + cost`` with ``head`` its most
    likely outcome and ``T`` the expectation over the others. Groups with the same
    ``p``, cost and ``T`` (the same other outcomes, as cofactors: :attr:`Effect.key`)
    form a class, and since ``x -> p * x + T + cost`` is increasing (``p > 0``) the
    extremum over a class's masked choices is ``p * ext_a mask_a(u(head_a)) + T +
    cost``: one scaling and one sum per class instead of per group (floating-point
    rounding is monotone too, so the numbers are those of the per-group fold).
    Pick-and-place with a human who quits with 5% at every step: all the human's
    moves, grasps and places are one class (``T`` = 5% "quit"). Returns
    ``(p, tail outcomes, cost, [(group, head effect, guard), ...])`` in first-seen order.
    """
    classes: dict = {}
    for g, a in items:
        outs = g.outcomes
        hi = max(range(len(outs)), key=lambda i: outs[i][0])
        p, head = outs[hi]
        tail = [outs[i] for i in range(len(outs)) if i != hi]
        keys = [(q, e.key) for q, e in tail]
        key = ((p, g.cost, tuple(sorted(keys))) if all(k is not None for _, k in keys)
               else ("group", g.index))
        cls = classes.get(key)
        if cls is None:
            cls = classes[key] = (p, tail, g.cost, [])
        cls[3].append((g, head, a))
    return list(classes.values())


def extremum(m, classes, u, reward: bool, maximise: bool, acc=None, delta: float = 0.0):
    """``acc`` max= (min=) the Q-value of every allowed choice of ``classes``
    (:func:`affine_classes`) given ``u = step.back(v)``; masked -inf (+inf) where none is."""
    for p, tail, cost, members in classes:
        x = None
        for _, head, a in members:
            x = fold(m, x, a, head.pre(u), maximise)
        if p != 1.0:
            x = x * p
        for q, eff in tail:
            t = eff.pre(u)
            x = x + (t if q == 1.0 else t * q)
        c = cost + delta if reward else 0.0
        if c:
            x = x + c
        acc = x if acc is None else (acc.max(x) if maximise else acc.min(x))
    return acc


def player_classes(ctx: Context, guards, player: int) -> list:
    """:func:`affine_classes` of ``player``'s allowed choices in ``guards``, group order."""
    return affine_classes([(g, guards[(g.index, player)]) for g in ctx.groups
                           if (g.index, player) in guards])


def bellman(ctx: Context, v, guards, maxer: int, reward: bool, delta: float = 0.0):
    """One step: max over the maximiser's allowed choices, min over the other's."""
    m = ctx.m
    u = ctx.step.back(v)
    mx = extremum(m, player_classes(ctx, guards, maxer), u, reward, True, delta=delta)
    mn = extremum(m, player_classes(ctx, guards, 1 - maxer), u, reward, False, delta=delta)
    mx = m.const(-INF) if mx is None else mx
    mn = m.const(INF) if mn is None else mn
    return m.ite(ctx.turn_is(maxer), mx, mn)


def optimal(ctx: Context, v, guards, maxer: int, reward: bool, tol: float):
    """Per (group, player): allowed choices whose Q-value is within ``tol`` (relative for
    costs) of the best choice's, ``B(v)``. Compared with ``B(v)`` rather than with ``v``,
    a state keeps an optimal choice when the iterate is not a fixpoint to within ``tol``
    (plain iteration stops when successive iterates differ by epsilon, which may exceed
    ``tol``). Exact on the reachable product states (``Context.backs``), where every
    caller uses them."""
    m = ctx.m
    u = ctx.backs(v)
    qs, best = [], [None, None]
    for g in ctx.groups:
        pair = [guards.get((g.index, p)) for p in (0, 1)]
        if pair[0] is None and pair[1] is None:
            continue
        q = q_value(g, u.of(g), reward)
        qs.append((g, pair, q))
        for p in (0, 1):
            if pair[p] is not None:
                best[p] = fold(m, best[p], pair[p], q, p == maxer)
    opt = {}
    for g, pair, q in qs:
        for p in (0, 1):
            if pair[p] is None:
                continue
            if reward:      # costs: relative; none where the best is infinite (inf - inf)
                finite = best[p].lt(math.inf) & best[p].gt(-math.inf)
                slack = m.ite(finite, best[p].max(1.0) * tol, m.const(0.0))
            else:
                slack = tol
            good = q.ge(best[p] - slack) if p == maxer else q.le(best[p] + slack)
            opt[(g.index, p)] = pair[p] & good
    return opt
