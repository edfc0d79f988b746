"""The task: an LTLf spec (or the problem's goal) -> an IR Automaton and the game's labels.

With a spec, the automaton is the minimal DFA of the spec's formula
(:func:`symsg.logic.dfa.ltlf_to_dfa`, over the spec's atoms and named
propositions), or, when the formula is a Boolean combination (a conjunction,
an implication ``A -> B``, ...) whose parts' DFAs multiply to many states,
their composition: one minimal DFA per part, accepting where the combination
holds (:func:`symsg.logic.dfa.task_automata`, :meth:`Automaton.compose`).
Each DFA atom is translated into an IR expression over the
state variables: a named proposition through its definition, a ground atom
``(pred a b)`` or a nullary predicate ``pred`` through the encoding (static
atoms are constants), and ``goal`` (unless the spec defines it) as the
problem's ``:goal``. Guards stay pairwise disjoint and complete after the
substitution, because they were so over all letters.

Without a spec the task is F(goal) (:meth:`Automaton.eventually`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from symsg.errors import InputError, SemanticError, Warning_, did_you_mean
from symsg.frontend import pddl_ast as ast
from symsg.logic import ltlf_ast as L
from symsg.model.finite_domain import FiniteDomain
from symsg.model.ground_ast import AtomText, atom_text
from symsg.model.ir import FALSE, TRUE, Automaton, Expr, conj, disj, neg
from symsg.model.objects import Universe


@dataclass(frozen=True, eq=False)
class Task:
    automaton: Automaton
    labels: tuple[tuple[str, Expr], ...]
    warnings: list[Warning_] = field(default_factory=list)
    dfa_atoms: tuple[str, ...] = ()


class AtomResolver:
    """Turns spec atoms into IR expressions, with diagnostics for atoms that name nothing."""

    def __init__(self, domain: ast.Domain, universe: Universe, encoding: FiniteDomain,
                 possible: frozenset[AtomText], goal: Expr | None, spec=None):
        self.preds = {p.name: p for p in domain.predicates}
        self.universe = universe
        self.encoding = encoding
        self.possible = possible          # atoms that may ever be true
        self.goal = goal
        self.spec = spec
        self.defs = dict(spec.definitions) if spec is not None else {}
        self.warnings: list[Warning_] = []
        self._warned: set[str] = set()

    def _error(self, name: str, message: str, hint: str | None = None) -> SemanticError:
        span = self.spec.atom_spans.get(name) if self.spec is not None else None
        e = SemanticError(message, span, source=getattr(self.spec, "source", None))
        return e.with_help(hint) if hint else e

    def ground_atom(self, name: str) -> AtomText:
        """The canonical text of the ground atom ``name`` denotes; SemanticError if none."""
        text = name.strip()
        if text.startswith("("):
            parts = text[1:-1].split()
        else:
            parts = [text]
        if not parts:
            raise self._error(name, "empty atom '()'")
        pred, args = parts[0], parts[1:]
        if pred not in self.preds:
            names = list(self.preds) + list(self.defs) + (["goal"] if self.goal is not None else [])
            hint = did_you_mean(pred, names)
            what = "predicate" if text.startswith("(") else "proposition or nullary predicate"
            raise self._error(name, f"unknown {what} '{pred}'",
                              f"did you mean '{hint}'?" if hint else None)
        decl = self.preds[pred]
        if len(args) != len(decl.params):
            raise self._error(name, f"predicate '{pred}' takes {len(decl.params)} argument(s), "
                                    f"got {len(args)}")
        for i, (a, p) in enumerate(zip(args, decl.params), 1):
            if a not in self.universe.declared:
                hint = did_you_mean(a, self.universe.objects)
                raise self._error(name, f"unknown object '{a}' in {text}",
                                  f"did you mean '{hint}'?" if hint else None)
            if not self.universe.has_type(a, p.types):
                want = p.types[0] if len(p.types) == 1 else "(either " + " ".join(p.types) + ")"
                raise self._error(name, f"object '{a}' has type {self.universe.type_text(a)}, but "
                                        f"argument {i} of '{pred}' must be of type {want}")
        return atom_text(pred, args)

    def atom(self, name: str) -> Expr:
        if name in self.defs:
            return self.prop(self.spec.expand(name))
        if name == "goal" and self.goal is not None and "goal" not in self.preds:
            return self.goal                  # the problem's :goal, unless a predicate is so named
        text = self.ground_atom(name)
        expr = self.encoding.atom(text)
        if (text not in self.possible and text not in self.encoding.constant_true
                and text not in self._warned):
            self._warned.add(text)
            span = self.spec.atom_spans.get(name) if self.spec is not None else None
            self.warnings.append(Warning_(f"the atom {text} is never true: the domain cannot make "
                                          "it true and it is not true initially", span,
                                          source=getattr(self.spec, "source", None)))
        return expr

    def prop(self, f) -> Expr:
        """A propositional LTLf formula -> IR expression."""
        if isinstance(f, L.LTrue):
            return TRUE
        if isinstance(f, L.LFalse):
            return FALSE
        if isinstance(f, L.LAtom):
            return self.atom(f.name)
        if isinstance(f, L.LNot):
            return neg(self.prop(f.arg))
        if isinstance(f, L.LAnd):
            return conj(*(self.prop(a) for a in f.args))
        if isinstance(f, L.LOr):
            return disj(*(self.prop(a) for a in f.args))
        if isinstance(f, L.LImplies):
            return disj(neg(self.prop(f.left)), self.prop(f.right))
        if isinstance(f, L.LEquiv):
            a, b = self.prop(f.left), self.prop(f.right)
            return disj(conj(a, b), conj(neg(a), neg(b)))
        raise SemanticError(f"not a propositional formula: {f!r}", getattr(f, "span", None))


def build_task(resolver: AtomResolver, spec) -> Task:
    """The automaton and labels for ``spec`` (or for F(goal) when ``spec`` is None)."""
    goal = resolver.goal
    labels: list[tuple[str, Expr]] = []
    if spec is None:
        if goal is None:
            raise InputError("the problem has no :goal and no LTLf task was given").with_help(
                "add (:goal ...) to the problem or pass an LTLf spec file")
        return Task(Automaton.eventually(goal), (("goal", goal),), resolver.warnings, ())
    from symsg.logic.dfa import task_automata

    tasks = task_automata(spec.formula)
    dfas = [tasks.dfa] if tasks.dfa is not None else [d for _, d in tasks.parts]
    dfa_atoms = sorted({a for d in dfas for a in d.atoms})
    exprs = {a: resolver.atom(a) for a in dfa_atoms}
    for name, _ in spec.definitions:
        labels.append((name, exprs[name] if name in exprs else resolver.atom(name)))
    for a in sorted(L.atoms(spec.formula)):
        if a not in resolver.defs:
            labels.append((a, exprs[a] if a in exprs else resolver.atom(a)))
    if goal is not None and all(n != "goal" for n, _ in labels):
        labels.append(("goal", goal))

    def guard(g) -> Expr:
        if isinstance(g, L.LAtom):
            return exprs[g.name]
        if isinstance(g, L.LNot):
            return neg(guard(g.arg))
        if isinstance(g, (L.LAnd, L.LOr)):
            parts = [guard(x) for x in g.args]
            return conj(*parts) if isinstance(g, L.LAnd) else disj(*parts)
        return resolver.prop(g)

    def automaton(dfa) -> Automaton:
        transitions = []
        for src, dst, g in dfa.transitions:
            e = guard(g)
            if e != FALSE:
                transitions.append((src, dst, e))
        return Automaton(dfa.num_states, dfa.initial, frozenset(dfa.accepting),
                         tuple(transitions))

    auto = automaton(dfas[0]) if tasks.dfa is not None else \
        Automaton.compose([automaton(d) for d in dfas], tasks.acceptance)
    return Task(auto, tuple(labels), resolver.warnings, tuple(dfa_atoms))
