"""The engine-neutral game IR: what grounding produces and every engine solves.

A :class:`Game` is a factored turn-based stochastic game, in the style of a
PRISM-language model or a SAS+ planning task:

* finite-domain state :class:`Variable` s (a mutex group of atoms is one
  variable whose values are the group's atoms, plus ``<none>`` when the group
  may be empty; any other fluent atom is a boolean variable; the turn model
  adds a ``turn`` variable and, depending on the model, counters and flags);
* ground :class:`Action` s, each owned by one player, with a guard (an
  :data:`Expr` over ``var == value`` literals) and a distribution over
  :class:`Outcome` s; an outcome is a list of (conditional) assignments;
* the task's DFA with guards over the same literals (:class:`Automaton`), or
  the product of one DFA per conjunct of the task (a composed automaton);
* labels: the named propositions and ground atoms a user can refer to.

Semantics (both engines implement exactly this; see docs/semantics.md):

* The player to move in state ``s`` is ``s[turn_var]`` (0 robot, 1 human).
  The turn model is compiled into guards and assignments by grounding, so an
  action's guard already requires its owner's turn.
* The choices of ``s`` are the actions whose guard holds in ``s``. A state
  with no enabled action is a *deadlock*: it gets one self-loop choice
  (probability 1, cost 0, action name ``"<deadlock>"``) owned by
  ``s[turn_var]``.
* An outcome's successor: every assignment's condition is evaluated in the
  *pre*-state; for each variable, the *first* assignment in the outcome's list
  whose condition holds gives its new value; variables with no such
  assignment keep their value. (Grounding orders the assignments so that this
  rule gives PDDL's "delete, then add".) Outcome probabilities of an action
  sum to 1 (grounding adds the "no change" remainder). Outcomes of one choice
  that lead to the same successor are merged (probabilities added).
* The product with the DFA: the automaton reads the label of every visited
  state, ``s0`` included. The product's initial state is
  ``(s0, delta(dfa.initial, s0))`` and a step ``s -> s'`` moves the automaton
  from ``q`` to ``delta(q, s')``. Target = product states whose automaton state
  is accepting. Reachability of the target is the objective (co-safe LTLf).
* Model statistics (``states``, ``choices``, ``transitions``, ``deadlocks``)
  are those of the reachable game *without* the automaton; ``product_states``
  counts the reachable product.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

Prob = float
VarIndex = int
ValueIndex = int

ROBOT = 0
HUMAN = 1
PLAYERS = ("robot", "human")
#: the action name of a deadlock's self-loop (the module docstring's semantics)
DEADLOCK = "<deadlock>"


# ---------------------------------------------------------------- expressions

@dataclass(frozen=True)
class Eq:
    """``var == value`` (value is an index into ``Variable.values``)."""

    var: VarIndex
    value: ValueIndex


@dataclass(frozen=True)
class Not:
    arg: "Expr"


@dataclass(frozen=True)
class And:
    """Conjunction; ``And(())`` is true."""

    args: tuple["Expr", ...] = ()


@dataclass(frozen=True)
class Or:
    """Disjunction; ``Or(())`` is false."""

    args: tuple["Expr", ...] = ()


Expr = Union[Eq, Not, And, Or]
TRUE: Expr = And(())
FALSE: Expr = Or(())


def conj(*args: Expr) -> Expr:
    """Flattening conjunction that drops ``TRUE`` and collapses on ``FALSE``."""
    out: list[Expr] = []
    for a in args:
        if a == FALSE:
            return FALSE
        if isinstance(a, And):
            out.extend(a.args)
        else:
            out.append(a)
    return out[0] if len(out) == 1 else And(tuple(out))


def disj(*args: Expr) -> Expr:
    """Flattening disjunction that drops ``FALSE`` and collapses on ``TRUE``."""
    out: list[Expr] = []
    for a in args:
        if a == TRUE:
            return TRUE
        if isinstance(a, Or):
            out.extend(a.args)
        else:
            out.append(a)
    return out[0] if len(out) == 1 else Or(tuple(out))


def neg(a: Expr) -> Expr:
    if a == TRUE:
        return FALSE
    if a == FALSE:
        return TRUE
    if isinstance(a, Not):
        return a.arg
    return Not(a)


def evaluate(expr: Expr, state) -> bool:
    """Value of ``expr`` in ``state`` (a sequence of value indices). Reference semantics."""
    if isinstance(expr, Eq):
        return state[expr.var] == expr.value
    if isinstance(expr, Not):
        return not evaluate(expr.arg, state)
    if isinstance(expr, And):
        return all(evaluate(a, state) for a in expr.args)
    if isinstance(expr, Or):
        return any(evaluate(a, state) for a in expr.args)
    raise TypeError(f"not an IR expression: {expr!r}")


def variables_of(expr: Expr) -> frozenset[VarIndex]:
    if isinstance(expr, Eq):
        return frozenset((expr.var,))
    if isinstance(expr, Not):
        return variables_of(expr.arg)
    return frozenset().union(*(variables_of(a) for a in expr.args)) if expr.args else frozenset()


# ---------------------------------------------------------------- game

@dataclass(frozen=True)
class Variable:
    """A finite-domain state variable.

    ``kind``: ``"group"`` (a mutex group of atoms), ``"atom"`` (one boolean
    atom: values ``("false", "true")``), ``"turn"`` (values ``("robot",
    "human")``), ``"counter"`` or ``"flag"`` (turn-model state).
    ``atoms[i]`` is the ground atom (canonical text, e.g. ``"(at o1 l2)"``) that
    value ``i`` stands for, or None (``<none>``, ``false``, or turn-model values).
    """

    name: str
    values: tuple[str, ...]
    kind: str = "atom"
    atoms: tuple[str | None, ...] = ()

    @property
    def size(self) -> int:
        return len(self.values)


@dataclass(frozen=True)
class Assign:
    """``var := value`` if ``cond`` holds in the pre-state."""

    var: VarIndex
    value: ValueIndex
    cond: Expr = TRUE


@dataclass(frozen=True)
class Outcome:
    prob: Prob
    assigns: tuple[Assign, ...] = ()
    label: str = ""          # optional human-readable name of the outcome ("success", "slip")


@dataclass(frozen=True)
class Action:
    """A ground action: ``name`` is PDDL-style, e.g. ``"grasp robot1 o2 l3"``."""

    name: str
    player: int                       # ROBOT or HUMAN
    guard: Expr
    outcomes: tuple[Outcome, ...]
    cost: float = 0.0
    schema: str = ""                  # the action schema it comes from (for partitioning, stats)
    args: tuple[str, ...] = ()


class Automaton:
    """A complete deterministic automaton over state predicates.

    For each source state, the guards of its transitions are pairwise disjoint
    and cover every state of the game (complete and deterministic).

    A *composed* automaton (:meth:`compose`) is the synchronous product of
    its ``parts``, each reading the same game state; it accepts when every
    part accepts (a task that is a conjunction, one part per conjunct), or where
    its ``acceptance`` holds: a positive Boolean combination of the parts'
    acceptance (a part's index, or ``("and" | "or", (subtree, ...))``; a task
    ``A -> B`` has the parts of ``!A`` and of ``B``). Its
    state's binary code is the concatenation of the parts' codes (part 0 most
    significant, part i in :meth:`part_bits` bits), so an engine may give each
    part its own block of bits and never build the product. Codes a part
    does not use are unreachable rejecting self-loops, so ``num_states`` is a
    power of two. ``accepting`` and ``transitions`` of a composed automaton
    are computed on first use (the product of the parts'; an engine that can
    should read the parts instead).
    """

    __slots__ = ("num_states", "initial", "_accepting", "_transitions", "parts", "acceptance")

    def __init__(self, num_states: int, initial: int, accepting: frozenset[int] = frozenset(),
                 transitions: tuple[tuple[int, int, Expr], ...] = (),
                 parts: tuple["Automaton", ...] = (), acceptance=None):
        object.__setattr__(self, "num_states", num_states)
        object.__setattr__(self, "initial", initial)
        object.__setattr__(self, "_accepting", None if parts else frozenset(accepting))
        object.__setattr__(self, "_transitions", None if parts else tuple(transitions))
        object.__setattr__(self, "parts", tuple(parts))
        object.__setattr__(self, "acceptance", acceptance if parts else None)

    def __setattr__(self, name, value):
        raise AttributeError("Automaton is immutable")

    def _key(self):
        if self.parts:
            return ("parts", self.parts, self.acceptance)
        return (self.num_states, self.initial, self._accepting, self._transitions)

    def __eq__(self, other) -> bool:
        return isinstance(other, Automaton) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        if self.parts:
            return f"Automaton(parts={self.parts!r}, acceptance={self.acceptance!r})"
        return (f"Automaton({self.num_states}, {self.initial}, {set(self._accepting)!r}, "
                f"{len(self._transitions)} transitions)")

    @staticmethod
    def eventually(target: Expr) -> "Automaton":
        """The two-state automaton of ``F target``: state 1 (accepting) once target was seen."""
        return Automaton(2, 0, frozenset({1}),
                         ((0, 1, target), (0, 0, neg(target)), (1, 1, TRUE)))

    @staticmethod
    def compose(parts, acceptance=None) -> "Automaton":
        """The product of ``parts`` (plain automata) as one composed automaton, accepting
        where every part accepts, or where ``acceptance`` holds (class docstring)."""
        parts = tuple(parts)
        if not parts or any(p.parts for p in parts):
            raise ValueError("compose takes one or more plain automata")
        width = sum(Automaton.part_width(p) for p in parts)
        code = 0
        for p in parts:
            code = (code << Automaton.part_width(p)) | p.initial
        return Automaton(1 << width, code, parts=parts, acceptance=acceptance)

    @staticmethod
    def part_width(part: "Automaton") -> int:
        """The bits of one part's state code."""
        return max(0, (part.num_states - 1).bit_length())

    def part_bits(self) -> list[tuple[int, int]]:
        """Per part, (shift, width): part i's state is ``(q >> shift) & (2**width - 1)``."""
        out, shift = [], 0
        for p in reversed(self.parts):
            w = Automaton.part_width(p)
            out.append((shift, w))
            shift += w
        return out[::-1]

    def split(self, q: int) -> list[int]:
        """The parts' states of composed state ``q`` (a code a part does not use stays)."""
        return [(q >> shift) & ((1 << w) - 1) for shift, w in self.part_bits()]

    def join(self, states) -> int:
        """The composed state of the parts' states (inverse of :meth:`split`)."""
        return sum(q << shift for q, (shift, _) in zip(states, self.part_bits()))

    @property
    def accepting(self) -> frozenset[int]:
        if self._accepting is None:
            import itertools

            from symsg.logic.dfa import accepts_tree
            if self.acceptance is None:
                choices = [sorted(p.accepting) for p in self.parts]
                acc = frozenset(self.join(c) for c in itertools.product(*choices))
            else:
                acc = frozenset(
                    self.join(c) for c in itertools.product(*(range(p.num_states)
                                                             for p in self.parts))
                    if accepts_tree(self.acceptance,
                                    [q in p.accepting for p, q in zip(self.parts, c)]))
            object.__setattr__(self, "_accepting", acc)
        return self._accepting

    @property
    def transitions(self) -> tuple[tuple[int, int, Expr], ...]:
        if self._transitions is None:
            import itertools
            outs = []
            for p in self.parts:
                by_src: dict[int, list] = {q: [] for q in range(1 << Automaton.part_width(p))}
                for src, dst, g in p.transitions:
                    by_src[src].append((dst, g))
                for q in range(p.num_states, len(by_src)):
                    by_src[q] = [(q, TRUE)]          # unused code: self-loop
                outs.append(by_src)
            rows = []
            for combo in itertools.product(*(sorted(o) for o in outs)):
                src = self.join(combo)
                for edges in itertools.product(*(o[q] for o, q in zip(outs, combo))):
                    guard = conj(*(g for _, g in edges))
                    if guard != FALSE:
                        rows.append((src, self.join([d for d, _ in edges]), guard))
            object.__setattr__(self, "_transitions", tuple(rows))
        return self._transitions

    def step(self, q: int, state) -> int:
        if self.parts:
            out = []
            for p, qi in zip(self.parts, self.split(q)):
                out.append(p.step(qi, state) if qi < p.num_states else qi)
            return self.join(out)
        for src, dst, guard in self._transitions:
            if src == q and evaluate(guard, state):
                return dst
        raise ValueError(f"automaton has no transition from {q} (incomplete)")


@dataclass(frozen=True)
class Game:
    """A turn-based two-player stochastic game with a reachability (co-safe LTLf) task."""

    variables: tuple[Variable, ...]
    initial: tuple[ValueIndex, ...]
    turn_var: VarIndex
    actions: tuple[Action, ...]
    automaton: Automaton
    labels: tuple[tuple[str, Expr], ...] = ()     # exported labels (PRISM .lab), name -> predicate
    name: str = "game"
    #: "pmax" etc. suggested by the problem (e.g. :metric minimize -> "rmin"); None = no preference
    default_objective: str | None = None
    #: free-form provenance and statistics from grounding (atoms, ground actions, groups, ...)
    info: dict = field(default_factory=dict, compare=False, hash=False)

    @property
    def players(self) -> tuple[str, ...]:
        """The players of the game: ``("robot",)`` for an MDP (a single-agent domain)."""
        given = self.info.get("players")
        if given is not None:
            return tuple(given)
        return tuple(PLAYERS[p] for p in (ROBOT, HUMAN) if any(a.player == p for a in self.actions))

    def var_index(self, name: str) -> VarIndex:
        for i, v in enumerate(self.variables):
            if v.name == name:
                return i
        raise KeyError(name)

    def describe_state(self, state) -> dict[str, str]:
        """``{variable name: value name}`` of a state given as value indices."""
        return {v.name: v.values[x] for v, x in zip(self.variables, state)}

    def validate(self) -> None:
        """Structural checks (indices in range, probabilities sum to 1); raises ValueError."""
        n = len(self.variables)
        if len(self.initial) != n:
            raise ValueError("initial state has the wrong length")
        for i, (v, x) in enumerate(zip(self.variables, self.initial)):
            if not 0 <= x < v.size:
                raise ValueError(f"initial value of {v.name} out of range")
        if self.variables[self.turn_var].size != 2:
            raise ValueError("the turn variable must have two values (robot, human)")

        def check(e: Expr) -> None:
            for var in variables_of(e):
                if not 0 <= var < n:
                    raise ValueError(f"expression refers to variable {var}")

        for a in self.actions:
            check(a.guard)
            if a.player not in (ROBOT, HUMAN):
                raise ValueError(f"action {a.name}: bad player {a.player}")
            if a.cost < 0:
                raise ValueError(f"action {a.name}: negative cost")
            total = sum(o.prob for o in a.outcomes)
            if abs(total - 1.0) > 1e-9 or any(o.prob <= 0 for o in a.outcomes):
                raise ValueError(f"action {a.name}: outcome probabilities sum to {total}")
            for o in a.outcomes:
                for asg in o.assigns:
                    check(asg.cond)
                    if not 0 <= asg.var < n or not 0 <= asg.value < self.variables[asg.var].size:
                        raise ValueError(f"action {a.name}: bad assignment {asg}")
        for aut in self.automaton.parts or (self.automaton,):
            for src, dst, g in aut.transitions:
                check(g)
