"""Binary encoding of an IR game's state variables and automaton state into DD variables.

The IR's variables come from PDDL atoms by :mod:`symsg.model.finite_domain`.

Each IR :class:`~symsg.model.ir.Variable` of size k gets ceil(log2 k) bits
(size 1: no bit), value ``v`` is coded in binary (most significant bit first);
unused codes are excluded by the validity set. Every state bit has a primed
copy directly below it (x0, x0', x1, x1', ...): the primed copies are used only
by relational (conditional) effects. The automaton state gets its own bits
(no primed copy: the product step is applied by cofactoring, see
``transitions.py``), on top of the order; a composed automaton
(:meth:`~symsg.model.ir.Automaton.compose`) gets one block per part instead,
above the first block of a variable the part reads (a goal's object), or on
top in the ``ir`` order (``composed.py`` steps the parts).

The variable order is a first-class choice (it decides the value ADD's size,
and PRISM-games' MTBDD engine is several times faster or slower by its order):

* ``"object-major"`` (default): the automaton bits, the turn and turn-model
  variables, then the "agent" variables (those mentioned by at least half of
  one player's actions, e.g. robot and human locations), then every other
  variable with its bits contiguous, in IR order;
* ``"bit-major"``: as above, but the remaining variables of equal bit width
  are interleaved by bit (bit k of every object together), which compresses
  few objects on many locations far better;
* ``"ir"``: the IR's variable order, unchanged (for tests).

The manager index of a bit is its level (no reordering is done by default).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from symsg.errors import InputError
from symsg.model import ir

log = logging.getLogger(__name__)

ORDERS = ("object-major", "bit-major", "ir")


def bits_for(size: int) -> int:
    """Number of bits that code ``size`` values (0 for a single value)."""
    return max(0, (size - 1).bit_length())


@dataclass(frozen=True)
class VarBits:
    """The DD variable indices of one IR variable: ``cur[k]``/``nxt[k]`` for bit k (MSB first)."""

    cur: tuple[int, ...]
    nxt: tuple[int, ...]


def _mentions(game: ir.Game) -> list[list[int]]:
    """Per variable and player: how many actions mention the variable (guard or effect)."""
    counts = [[0, 0] for _ in game.variables]
    for a in game.actions:
        used = set(ir.variables_of(a.guard))
        for o in a.outcomes:
            for asg in o.assigns:
                used.add(asg.var)
                used |= ir.variables_of(asg.cond)
        for v in used:
            counts[v][a.player if a.player in (0, 1) else 0] += 1
    return counts


def variable_order(game: ir.Game, order: str) -> list[list[tuple[int, int]]]:
    """The order of state bits as a list of blocks of (variable, bit) pairs.

    Returns the sequence of (variable index, bit position) pairs, grouped in
    blocks that a reordering should keep together.
    """
    if order not in ORDERS:
        raise InputError(f"unknown variable order '{order}': expected one of {', '.join(ORDERS)}")
    nbits = [bits_for(v.size) for v in game.variables]
    if order == "ir":
        return [[(i, k) for k in range(nbits[i])] for i in range(len(game.variables)) if nbits[i]]
    players = [sum(1 for a in game.actions if a.player == p) for p in (0, 1)]
    mentions = _mentions(game)
    lead: list[int] = []
    rest: list[int] = []
    for i, v in enumerate(game.variables):
        if not nbits[i]:
            continue
        if i == game.turn_var or v.kind in ("turn", "counter", "flag"):
            lead.append(i)
    for i, v in enumerate(game.variables):
        if not nbits[i] or i in lead:
            continue
        agent = any(players[p] and 2 * mentions[i][p] >= players[p] for p in (0, 1))
        (lead if agent else rest).append(i)
    lead.sort(key=lambda i: (i != game.turn_var, game.variables[i].kind not in ("turn", "counter", "flag"), i))
    blocks = [[(i, k) for k in range(nbits[i])] for i in lead]
    if order == "object-major":
        blocks += [[(i, k) for k in range(nbits[i])] for i in rest]
        return blocks
    # bit-major: interleave variables of equal width, bit k of every one together
    widths: dict[int, list[int]] = {}
    for i in rest:
        widths.setdefault(nbits[i], []).append(i)
    for w in sorted(widths, reverse=True):
        group = widths[w]
        blocks.append([(i, k) for k in range(w) for i in group])
    return blocks


def _part_positions(game: ir.Game, blocks: list[list[tuple[int, int]]], order: str) -> list[int]:
    """Per part of the composed automaton, the index of the block its bits go above, or -1
    (on top: the ``ir`` order, a part that reads no variable, or one that reads a lead one)."""
    first_block = {}
    for b, block in enumerate(blocks):
        for var, _ in block:
            first_block.setdefault(var, b)
    out = []
    for part in game.automaton.parts:
        read = set()
        for _, _, g in part.transitions:
            read |= ir.variables_of(g)
        where = [first_block[v] for v in read if v in first_block]
        out.append(min(where) if where and order != "ir" else -1)
    return out


class Encoding:
    """DD variables of one game: state bits (with primed copies), automaton bits, cubes, decoding."""

    def __init__(self, manager, game: ir.Game, order: str = "object-major"):
        self.m = manager
        self.game = game
        self.order_name = order
        self.nbits = [bits_for(v.size) for v in game.variables]
        blocks = variable_order(game, order)
        aut = game.automaton
        self.qbits_n = bits_for(aut.num_states)
        widths = [ir.Automaton.part_width(p) for p in aut.parts]
        # a plain automaton's bits go on top; a composed one's parts each above the
        # first block of a variable the part reads (its object's), where the order allows
        at_block = _part_positions(game, blocks, order) if aut.parts else []
        part_levels: list[list[int]] = [[] for _ in widths]
        level = 0
        for i, w in enumerate(widths):
            if at_block[i] < 0:
                part_levels[i] = list(range(level, level + w))
                level += w
        if not aut.parts:
            level = self.qbits_n
        cur: dict[tuple[int, int], int] = {}
        nxt: dict[tuple[int, int], int] = {}
        self.blocks: list[list[int]] = []
        for b, block in enumerate(blocks):
            for i, w in enumerate(widths):
                if at_block[i] == b and w:
                    part_levels[i] = list(range(level, level + w))
                    self.blocks.append(part_levels[i])
                    level += w
            idxs = []
            for pair in block:
                cur[pair] = level
                nxt[pair] = level + 1
                idxs += [level, level + 1]
                level += 2
            self.blocks.append(idxs)
        #: per part of a composed automaton, its bits in code order (most significant first)
        self.part_qbits: list[tuple[int, ...]] = [tuple(x) for x in part_levels]
        #: the automaton state's bits in code order (``q``'s binary code, MSB first)
        self.qbits: tuple[int, ...] = (tuple(i for x in part_levels for i in x) if aut.parts
                                       else tuple(range(self.qbits_n)))
        self.num_vars = level
        self.bits: list[VarBits] = [
            VarBits(tuple(cur[(i, k)] for k in range(n)), tuple(nxt[(i, k)] for k in range(n)))
            for i, n in enumerate(self.nbits)]
        self.state_bits: tuple[int, ...] = tuple(sorted(cur.values()))
        self.next_bits: tuple[int, ...] = tuple(sorted(nxt.values()))
        # make sure the manager has every variable (also those never touched)
        self._var_adds = [manager.var(i) for i in range(self.num_vars)]
        self.one = manager.true
        self.zero = manager.false
        self._eq_cache: dict = {}
        self._expr_cache: dict = {}
        self._q_cubes: dict = {}
        self.valid = self._validity()
        log.info("encoding: %d state variables -> %d state bits (+%d primed), %d automaton bits, "
                 "order %s", len(game.variables), len(self.state_bits), len(self.next_bits),
                 self.qbits_n, order)

    # ------------------------------------------------------------ basic ADDs
    def var(self, index: int):
        return self._var_adds[index]

    def vars(self, indices) -> list:
        return [self._var_adds[i] for i in indices]

    def cube_bits(self, indices, value: int, width: int):
        """0/1 ADD of ``bits == value`` (MSB first)."""
        f = self.one
        for k, idx in enumerate(indices):
            bit = (value >> (width - 1 - k)) & 1
            x = self._var_adds[idx]
            f = f & (x if bit else ~x)
        return f

    def assignment_bits(self, indices, value: int, width: int) -> dict[int, int]:
        return {idx: (value >> (width - 1 - k)) & 1 for k, idx in enumerate(indices)}

    def eq(self, var: int, value: int, primed: bool = False):
        """0/1 ADD of ``var == value`` over current (or primed) bits."""
        key = (var, value, primed)
        f = self._eq_cache.get(key)
        if f is None:
            b = self.bits[var]
            f = self.cube_bits(b.nxt if primed else b.cur, value, self.nbits[var])
            self._eq_cache[key] = f
        return f

    def q_eq(self, q: int):
        return self.cube_bits(self.qbits, q, self.qbits_n)

    def q_assign(self, q: int) -> dict[int, int]:
        return self.assignment_bits(self.qbits, q, self.qbits_n)

    def q_assign_cube(self, q: int):
        """:meth:`q_assign` as a 0/1 ADD for ``restrict``, cached."""
        f = self._q_cubes.get(q)
        if f is None:
            f = self._q_cubes[q] = self.m.assignment_add(self.q_assign(q))
        return f

    def expr(self, e: ir.Expr):
        """0/1 ADD of an IR expression over the current state bits."""
        f = self._expr_cache.get(e)
        if f is not None:
            return f
        if isinstance(e, ir.Eq):
            f = self.eq(e.var, e.value)
        elif isinstance(e, ir.Not):
            f = ~self.expr(e.arg)
        elif isinstance(e, ir.And):
            f = self.one
            for a in e.args:
                f = f & self.expr(a)
        elif isinstance(e, ir.Or):
            f = self.zero
            for a in e.args:
                f = f | self.expr(a)
        else:
            raise TypeError(f"not an IR expression: {e!r}")
        self._expr_cache[e] = f
        return f

    def _validity(self):
        f = self.one
        for i, v in enumerate(self.game.variables):
            if self.nbits[i] and v.size != 1 << self.nbits[i]:
                g = self.zero
                for val in range(v.size):
                    g = g | self.eq(i, val)
                f = f & g
        aut = self.game.automaton
        blocks = zip(aut.parts, self.part_qbits) if aut.parts else [(aut, self.qbits)]
        for part, bits in blocks:
            n = part.num_states
            if bits and n != 1 << len(bits):
                g = self.zero
                for q in range(n):
                    g = g | self.cube_bits(bits, q, len(bits))
                f = f & g
        return f

    # ------------------------------------------------------------ states
    def state_assignment(self, state, q: int | None = None) -> dict[int, int]:
        out: dict[int, int] = {}
        for i, val in enumerate(state):
            out.update(self.assignment_bits(self.bits[i].cur, val, self.nbits[i]))
        if q is not None:
            out.update(self.q_assign(q))
        return out

    def state_add(self, state, q: int | None = None):
        f = self.one
        for i, val in enumerate(state):
            if self.nbits[i]:
                f = f & self.eq(i, val)
        if q is not None:
            f = f & self.q_eq(q)
        return f

    def full_assignment(self, state, q: int = 0) -> dict[int, int]:
        """An assignment to every manager variable (primed bits 0), for ``eval``."""
        a = {i: 0 for i in range(self.num_vars)}
        a.update(self.state_assignment(state, q))
        return a

    def decode(self, assignment: dict[int, int]) -> tuple[tuple[int, ...], int]:
        state = []
        for i in range(len(self.game.variables)):
            v = 0
            for idx in self.bits[i].cur:
                v = 2 * v + assignment.get(idx, 0)
            state.append(v)
        q = 0
        for idx in self.qbits:
            q = 2 * q + assignment.get(idx, 0)
        return tuple(state), q

    def order_description(self) -> list[str]:
        """The variable order, top to bottom, as ``name[bit]`` (primed copies omitted)."""
        names = {}
        for i, b in enumerate(self.bits):
            for k, idx in enumerate(b.cur):
                names[idx] = f"{self.game.variables[i].name}[{k}]"
        if self.game.automaton.parts:          # part i of a composed task: <dfa i>[bit]
            for i, bits in enumerate(self.part_qbits):
                for k, idx in enumerate(bits):
                    names[idx] = f"<dfa {i}>[{k}]"
        else:
            for k, idx in enumerate(self.qbits):
                names[idx] = f"<dfa>[{k}]"
        return [names[i] for i in sorted(names)]
