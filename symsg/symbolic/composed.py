"""The product step of a composed task automaton: one part at a time, never the product.

A composed automaton (:meth:`symsg.model.ir.Automaton.compose`) has one block
of automaton bits per part (:class:`~symsg.symbolic.encoding.Encoding`'s
``part_qbits``). Every part reads the same successor state and changes only
its own bits, so the product's substitution ``q := delta(q, s)`` is the
composition of the parts' substitutions, in any order: ``back`` and
``forward`` apply :class:`PartStep` for each part in turn. The cost is the
sum of the parts' transitions, not their product (ten ``F`` goals: 30
cofactor-and-sum terms instead of 59,049).
"""

from __future__ import annotations

from symsg.logic.dfa import accepts_tree
from symsg.model import ir

from .encoding import Encoding


class PartStep:
    """One part's step on its own bits: ``by_src[q] = [(q', guard ADD)]``."""

    def __init__(self, enc: Encoding, part: ir.Automaton, bits: tuple[int, ...]):
        self.enc = enc
        self.part = part
        self.bits = bits
        self.by_src: dict[int, list[tuple[int, object]]] = {}
        for src, dst, guard in part.transitions:
            self.by_src.setdefault(src, []).append((dst, enc.expr(guard)))
        w = len(bits)
        self._eq = [enc.cube_bits(bits, q, w) for q in range(part.num_states)]
        self._assign = [enc.m.assignment_add(enc.assignment_bits(bits, q, w))
                        for q in range(part.num_states)]
        #: the game variables the part's guards read
        self.reads = frozenset().union(*(ir.variables_of(g) for _, _, g in part.transitions))
        self.idempotent = self._idempotent()
        self._into = None

    def _idempotent(self) -> bool:
        """Whether reading a state twice moves the part as reading it once (``F a``, ``G a``:
        yes; ``X a``: no). A set that has read its states then needs no step where the
        variables the part reads did not change."""
        zero = self.enc.zero
        for src, trans in self.by_src.items():
            for dst, g in trans:
                if dst == src:
                    continue
                for dst2, g2 in self.by_src.get(dst, ()):
                    if dst2 != dst and (g & g2) != zero:
                        return False
        return True

    def back(self, v):
        """``v`` with this part's state replaced by its successor on the current state.

        ``U = sum over q' of [delta(q, s) = q'] * v|q'``, the conditions built
        once (``into``).
        """
        enc = self.enc
        if not self.bits:
            return v                        # one state: it loops on every letter
        into = self.into
        out = enc.zero
        for dst, cond in into:
            out = out + cond * v.restrict(self._assign[dst])
        return out

    @property
    def into(self) -> list[tuple[int, object]]:
        """(q', 0/1 ADD of [delta(q, s) = q']) for every target q' (cached)."""
        if self._into is None:
            conds: dict[int, object] = {}
            for src, trans in self.by_src.items():
                for dst, g in trans:
                    c = self._eq[src] & g
                    conds[dst] = conds[dst] | c if dst in conds else c
            self._into = sorted(conds.items())
        return self._into

    def forward(self, x):
        """The set ``x`` with this part's state moved to its successor on the state read."""
        enc = self.enc
        if not self.bits:
            return x
        out = enc.zero
        for src, trans in self.by_src.items():
            xs = x.restrict(self._assign[src])
            if xs == enc.zero:
                continue
            for dst, g in trans:
                out = out | (xs & g & self._eq[dst])
        return out


class ComposedStep:
    """The interface of :class:`~symsg.symbolic.transitions.ProductStep`, part by part."""

    def __init__(self, enc: Encoding, aut: ir.Automaton):
        self.enc = enc
        self.aut = aut
        self.parts = [PartStep(enc, p, bits) for p, bits in zip(aut.parts, enc.part_qbits)]

    def back(self, v, parts: tuple[int, ...] | None = None):
        """``U(s, q) = v(s, delta(q, s))``: the value of entering ``s`` with automaton state q.

        ``parts`` (:meth:`parts_for`): step only these parts, the others kept where they
        are; equal to the whole step on the successors, by one group, of the product
        states that have read their own label (every reachable one)."""
        for i, p in enumerate(self.parts):
            if parts is None or i in parts:
                v = p.back(v)
        return v

    def parts_for(self, written) -> tuple[int, ...]:
        """The parts that a step changing the variables ``written`` can move from a product
        state that has read its label: those that are not idempotent, or read one of
        them (an idempotent part that reads none sees the same label again)."""
        return tuple(i for i, p in enumerate(self.parts)
                     if p.bits and (not p.idempotent or p.reads & written))

    def forward(self, x, parts: tuple[int, ...] | None = None):
        """The product states ``(s, delta(q, s))`` for ``(s, q)`` in the 0/1 set ``x``.

        ``parts`` (:meth:`parts_for`): when ``x`` is one group's image of states that had
        read their own label, only these parts can move; the others are skipped.
        """
        for i, p in enumerate(self.parts):
            if parts is None or i in parts:
                x = p.forward(x)
        return x

    def initial(self, state) -> int:
        return self.aut.step(self.aut.initial, state)

    def accepting(self):
        """0/1 ADD of the accepting automaton states: every part accepts, or the
        automaton's ``acceptance`` holds on the parts' acceptance."""
        enc = self.enc
        sets = []
        for p in self.parts:
            g = enc.zero
            for q in p.part.accepting:
                g = g | p._eq[q]
            sets.append(g)
        return accepts_tree(self.aut.acceptance, sets)
