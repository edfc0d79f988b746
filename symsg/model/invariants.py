"""Mutex groups of fluent atoms (invariant synthesis after Helmert 2009, section 5).

Helmert, "Concise finite-domain representations for PDDL planning tasks"
(AIJ 173, 2009) finds *monotonicity invariants*: sets of atoms of which at
most one is true in every reachable state, such as "object o is at exactly
one place". A candidate is a set of *parts* ``(predicate, order, counted)``:
the invariant has k parameters; part ``P`` with ``order = (i1..ik)`` matches
atom ``P(a)`` in the instance whose parameters are ``(a[i1]..a[ik])``, and at
most one further argument position (``counted``) ranges freely. Candidates
start as single predicates with one counted position and are refined when an
action's add is unbalanced by a delete of another predicate (as in the Fast
Downward translator).

We prove candidates on the *ground* task (every instance, every ground action
that survived relaxed reachability, every probabilistic outcome separately),
which is simple and exact. Proof obligations of "at most one atom of each
instance G is true", by induction over reachable states:

* (init) the initial state makes at most one atom of G true;
* (not too heavy) no outcome can add two distinct atoms of G at once (unless
  their conditions syntactically contradict each other or the precondition);
* (balanced) every add ``(c, p)``, p in G, of an outcome of an action with
  precondition ``pre``: either p is required true by ``pre & c`` (the add
  changes nothing), or the same outcome deletes some ``q`` in G under a
  condition implied by ``pre & c`` (its top-level literals are among those of
  ``pre & c``) where q is required true by ``pre & c``. Then the true atom of
  G before the step is q, it is deleted, and p is the only one after.

Anything we cannot show syntactically counts as a failure: unsure means not
grouped. The cover of the atoms is chosen greedily (largest group first,
covered atoms removed from the others; subsets of groups stay groups). A
chosen group needs the value ``<none>`` unless it is *exactly-one*: the
initial state makes exactly one atom true, and every delete ``(c, q)``, q in
G, comes with an add ``(c', p)``, p in G, in the same outcome, with ``c'``
implied by ``pre & c & q``.
"""

from __future__ import annotations

import logging
from collections import deque
from dataclasses import dataclass
from itertools import combinations

from symsg.model.effects import GroundOutcome, Literal
from symsg.model.ground_ast import AtomText, GroundAction, PAtom, PFormula, conjuncts, pnot, split_atom

log = logging.getLogger(__name__)

MAX_CANDIDATES = 500


@dataclass(frozen=True, order=True)
class Part:
    predicate: str
    order: tuple[int, ...]      # argument position of each invariant parameter
    counted: int                # the free argument position, or -1


Candidate = frozenset  # of Part


@dataclass(frozen=True)
class MutexGroup:
    """A chosen group: at most one of ``atoms`` is true; ``none`` if possibly none is."""

    atoms: tuple[AtomText, ...]
    none: bool
    name: str = ""


@dataclass(frozen=True)
class _Step:
    """One outcome of one action, pre-digested for the proofs."""

    premises: frozenset[PFormula]        # top-level conjuncts of the precondition
    adds: tuple[Literal, ...]
    dels: tuple[Literal, ...]


def _steps(actions: list[tuple[GroundAction, tuple[GroundOutcome, ...]]]) -> list[_Step]:
    out = []
    for a, outcomes in actions:
        prem = conjuncts(a.pre)
        for o in outcomes:
            adds = tuple(l for l in o.literals if l.add)
            dels = tuple(l for l in o.literals if not l.add)
            if adds or dels:
                out.append(_Step(prem, adds, dels))
    return out


def _implied(cond: PFormula, premises: frozenset[PFormula]) -> bool:
    return conjuncts(cond) <= premises


def _required(premises: frozenset[PFormula]) -> set[AtomText]:
    return {c.name for c in premises if isinstance(c, PAtom)}


def _exclusive(c1: PFormula, c2: PFormula, premises: frozenset[PFormula]) -> bool:
    """Syntactically, ``c1 & c2 & premises`` is unsatisfiable."""
    lits = conjuncts(c1) | conjuncts(c2) | premises
    return any(pnot(x) in lits for x in lits)


class _Matcher:
    """Maps atoms to the instances of a candidate they belong to."""

    def __init__(self, cand: Candidate):
        self.by_pred: dict[str, list[Part]] = {}
        for part in cand:
            self.by_pred.setdefault(part.predicate, []).append(part)

    def keys(self, atom: AtomText) -> list[tuple[str, ...]]:
        pred, args = split_atom(atom)
        out = []
        for part in self.by_pred.get(pred, ()):
            if len(args) == len(part.order) + (part.counted >= 0):
                out.append(tuple(args[i] for i in part.order))
        return out


def _instances(cand: Candidate, atoms) -> dict[tuple[str, ...], list[AtomText]]:
    m = _Matcher(cand)
    groups: dict[tuple[str, ...], list[AtomText]] = {}
    for a in atoms:
        for k in m.keys(a):
            if a not in groups.setdefault(k, []):
                groups[k].append(a)
    return groups


def _check(cand: Candidate, atoms, init, steps: list[_Step]):
    """None if ``cand`` is proven; otherwise a list of refined candidates to try."""
    m = _Matcher(cand)
    counts: dict[tuple[str, ...], int] = {}
    for a in init:
        for k in set(m.keys(a)):
            counts[k] = counts.get(k, 0) + 1
            if counts[k] > 1:
                return []
    for st in steps:
        touched: dict[tuple[str, ...], list[Literal]] = {}
        for lit in st.adds:
            for k in set(m.keys(lit.atom)):
                touched.setdefault(k, []).append(lit)
        for key, adds in touched.items():
            for l1, l2 in combinations(adds, 2):
                if l1.atom != l2.atom and not _exclusive(l1.cond, l2.cond, st.premises):
                    return []
            for lit in adds:
                prem = st.premises | conjuncts(lit.cond)
                req = _required(prem)
                if lit.atom in req:
                    continue
                balanced = False
                proposals = []
                for d in st.dels:
                    if d.atom not in req or not _implied(d.cond, prem):
                        continue
                    if key in m.keys(d.atom):
                        balanced = True
                        break
                    proposals.extend(_extend(cand, d.atom, key))
                if not balanced:
                    return proposals
    return None


def _extend(cand: Candidate, atom: AtomText, key: tuple[str, ...]) -> list[Candidate]:
    """Candidates with a new part for ``atom``'s predicate matching ``atom`` in instance ``key``."""
    pred, args = split_atom(atom)
    if any(p.predicate == pred for p in cand):
        return []
    if len(args) - len(key) not in (0, 1):
        return []
    positions = [[i for i, a in enumerate(args) if a == v] for v in key]
    out = []

    def rec(j: int, chosen: tuple[int, ...]) -> None:
        if j == len(key):
            rest = [i for i in range(len(args)) if i not in chosen]
            out.append(cand | {Part(pred, chosen, rest[0] if rest else -1)})
            return
        for i in positions[j]:
            if i not in chosen:
                rec(j + 1, chosen + (i,))

    rec(0, ())
    return out


def find_invariants(atoms, init, actions) -> list[Candidate]:
    """Proven candidates (breadth-first refinement from single-predicate candidates)."""
    steps = _steps(actions)
    arity: dict[str, int] = {}
    for a in atoms:
        pred, args = split_atom(a)
        arity[pred] = len(args)
    queue: deque[Candidate] = deque()
    for pred in sorted(arity):
        for c in range(arity[pred]):
            queue.append(frozenset({Part(pred, tuple(i for i in range(arity[pred]) if i != c), c)}))
    seen = set(queue)
    proven: list[Candidate] = []
    checked = 0
    while queue and checked < MAX_CANDIDATES:
        cand = queue.popleft()
        checked += 1
        res = _check(cand, atoms, init, steps)
        if res is None:
            proven.append(cand)
            continue
        for nxt in res:
            if nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    log.info("invariant synthesis: %d candidates checked, %d proven", checked, len(proven))
    return proven


def choose_groups(atoms: tuple[AtomText, ...], init, actions) -> list[MutexGroup]:
    """Greedy cover of ``atoms`` by proven mutex groups (size >= 2), largest first."""
    order = {a: i for i, a in enumerate(atoms)}
    proven = find_invariants(atoms, init, actions)
    pool: list[tuple[tuple[AtomText, ...], str]] = []
    for cand in proven:
        for key, members in _instances(cand, atoms).items():
            if len(members) >= 2:
                name = "_".join((min(p.predicate for p in cand),) + key)
                pool.append((tuple(sorted(members, key=order.__getitem__)), name))
    chosen: list[tuple[tuple[AtomText, ...], str]] = []
    covered: set[AtomText] = set()
    while True:
        best = None
        for members, name in pool:
            rest = tuple(a for a in members if a not in covered)
            if len(rest) >= 2 and (best is None or len(rest) > len(best[0])):
                best = (rest, name)
        if best is None:
            break
        chosen.append(best)
        covered.update(best[0])
    steps = _steps(actions)
    groups = [MutexGroup(m, not _exactly_one(m, init, steps), name) for m, name in chosen]
    groups.sort(key=lambda g: order[g.atoms[0]])
    log.info("mutex groups: %d covering %d of %d atoms", len(groups), len(covered), len(atoms))
    return groups


def _exactly_one(members: tuple[AtomText, ...], init, steps: list[_Step]) -> bool:
    group = set(members)
    if sum(1 for a in init if a in group) != 1:
        return False
    for st in steps:
        for d in st.dels:
            if d.atom not in group:
                continue
            prem = st.premises | conjuncts(d.cond) | {PAtom(d.atom)}
            if not any(a.atom in group and _implied(a.cond, prem) for a in st.adds):
                return False
    return True
