"""A DFA's guards as small formulas, read off its letter diagrams (:mod:`symsg.logic.diagrams`).

The DFA construction keeps letters symbolic: a state's guards are the
paths of its diagram, never a list of the 2^|AP| letters. For output a
guard reached by one path prints as that path's cube; any other becomes an
irredundant sum of products (Minato's ISOP, "Fast generation of prime-
irredundant covers from binary decision diagrams", IEICE 1993), printed as
a disjunction of conjunctions of literals, e.g. ``a & !b | c``. Both work on
hash-consed node ids in pure Python (no BDD package).

A sum of products can be exponential where the diagram is small: "every
``ai`` equals ``bi``" over n pairs has 2^n cubes and 3n nodes. So a guard is
first factored at a dominator where its diagram has one: a node ``w`` that
every path to true (to false) passes through splits the guard into
``f[w := true] & f_w`` (``f[w := false] | f_w``), two functions of disjoint
atoms, each printed the same way. "Every ``ai`` equals ``bi``" prints as a
conjunction of n two-cube sums, in n steps. The primes of a conjunction of
functions of disjoint atoms are the products of theirs, so its sum of products
multiplies the sides' cube counts where the factored form adds them; those of
a disjunction are the union of theirs, which the factored form lists.
"""

from __future__ import annotations

from symsg.logic.diagrams import FALSE, TRUE, BoolDiagrams
from symsg.logic.ltlf_ast import Formula, LAnd, LAtom, LNot, LOr, LTrue
from symsg.logic.printer import to_text
from symsg.logic.simplify import junction

#: a state whose diagram has more paths than this gets its guards by one diagram per target
_MAX_PATHS = 4096


class GuardPrinter:
    """The guards of a letter automaton (:mod:`symsg.logic.diagrams`) as small formulas.

    A guard reached by one path of the state's diagram is that path's cube
    (in ``simplify``'s canonical form: literals sorted by atom); any other is
    factored at its dominators (:meth:`BoolDiagrams.dominator`) and the rest
    printed through ISOP (:meth:`BoolDiagrams.isop`).
    """

    def __init__(self, aut):
        self.aut = aut
        self._literals: dict[tuple[int, bool], Formula] = {}
        self._texts: dict[tuple[int, bool], str] = {}
        self._bool = BoolDiagrams()
        self._isop: dict = {}
        self._formulas: dict[int, Formula] = {}
        self._guard_texts: dict[int, str] = {}
        self._counts: dict[int, int] = {}
        #: literals print by atom name; the levels need not be sorted (``dfa.atom_order``)
        self._levels_sorted = list(aut.atoms) == sorted(aut.atoms)

    def _by_name(self, cube):
        if self._levels_sorted or len(cube) < 2:
            return cube
        atoms = self.aut.atoms
        return tuple(sorted(cube, key=lambda lit: atoms[lit[0]]))

    def _literal(self, level: int, value: bool) -> Formula:
        f = self._literals.get((level, value))
        if f is None:
            a = LAtom(self.aut.atoms[level])
            f = self._literals[(level, value)] = a if value else LNot(a)
        return f

    def cube_text(self, cube) -> str:
        """``guard_text(self.cube(cube))``, from the literals' memoised texts."""
        if not cube:
            return "true"
        texts = self._texts
        out = []
        for lit in self._by_name(cube):
            t = texts.get(lit)
            if t is None:
                t = texts[lit] = guard_text(self._literal(*lit))
            out.append(t)
        return " & ".join(out)

    def cube(self, cube) -> Formula:
        """The conjunction of a cube's literals, sorted by atom name as ``simplify`` sorts."""
        if len(cube) > 1:
            lits = self._literals
            return LAnd(tuple([lits[lit] if lit in lits else self._literal(*lit)
                               for lit in self._by_name(cube)]))
        return self._literal(*cube[0]) if cube else LTrue()

    def _guard(self, f: int) -> tuple[str, Formula]:
        """(text, formula) of the guard whose Boolean diagram is ``f``: factored at its
        dominators (:meth:`_factored`), the rest as irredundant sums of products, in
        canonical form."""
        g = self._formula(f)
        text = self._guard_texts.get(f)
        if text is None:
            text = self._guard_texts[f] = to_text(g)
        return text, g

    def _formula(self, f: int) -> Formula:
        """:meth:`_guard`'s formula of ``f``, memoised per diagram node."""
        g = self._formulas.get(f)
        if g is None:
            split = self._bool.dominator(f)
            g = self._factored(f, split) if split is not None else self._isop_formula(f)
            self._formulas[f] = g
        return g

    def _isop_formula(self, f: int) -> Formula:
        """``f`` as an irredundant sum of products, its terms sorted as ``simplify`` sorts
        them (``order_key``): already in canonical form. Its text, made on the way, is
        kept for :meth:`_guard`."""
        cubes, _ = self._bool.isop(f, f, self._isop)
        if len(cubes) == 1:
            self._guard_texts[f] = self.cube_text(cubes[0])
            return self.cube(cubes[0])
        keyed = []
        for c in cubes:
            text = self.cube_text(c)
            negated_literal = len(c) == 1 and not c[0][1]
            key = (text[1:], True, text) if negated_literal else (text, False, "")
            keyed.append((key, self.cube(c)))
        keyed.sort(key=lambda k: k[0])
        self._guard_texts[f] = " | ".join(k[0][2] if k[0][1] else k[0][0] for k in keyed)
        return LOr(tuple(g for _, g in keyed))

    def _factored(self, f: int, split: tuple[int, bool]) -> Formula:
        """``f`` split at its dominator ``split`` (:meth:`BoolDiagrams.dominator`) into two
        functions of disjoint atoms, each printed as :meth:`_formula` prints it."""
        w, conjunctive = split
        head = self._bool.substitute(f, w, TRUE if conjunctive else FALSE, {})
        return junction(LAnd if conjunctive else LOr, [self._formula(u) for u in (head, w)])

    def rows(self, s: int) -> list[tuple[str, int, Formula]]:
        """``(text, target, guard)`` for state ``s``, sorted by guard text then target."""
        d = self.aut.diagrams
        root = self.aut.delta[s]
        rows = []
        if d.path_count(root, self._counts) <= _MAX_PATHS:
            for t, cs in d.paths(root).items():
                if len(cs) == 1:
                    rows.append((self.cube_text(cs[0]), t, self.cube(cs[0])))
                else:
                    text, g = self._guard(self._bool.guard(d, root, t, {}))
                    rows.append((text, t, g))
        else:
            for t in d.targets(root):
                text, g = self._guard(self._bool.guard(d, root, t, {}))
                rows.append((text, t, g))
        rows.sort(key=lambda r: (r[0], r[1]))
        return rows


def guard_text(f: Formula) -> str:
    """``to_text(f)``, with a fast path for literals and conjunctions of literals."""
    if isinstance(f, LAtom):
        return f.name
    if isinstance(f, LNot) and isinstance(f.arg, LAtom):
        return "!" + f.arg.name
    if isinstance(f, LAnd) and all(isinstance(g, LAtom) or
                                   (isinstance(g, LNot) and isinstance(g.arg, LAtom))
                                   for g in f.args) and len(f.args) > 1:
        return " & ".join(g.name if isinstance(g, LAtom) else "!" + g.arg.name for g in f.args)
    return to_text(f)
