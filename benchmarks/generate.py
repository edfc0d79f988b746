"""Generate the paper's benchmark families as PDDL domain + problem + LTLf spec.

    python benchmarks/generate.py pickplace --objects N --locations L --scenario 1to1|prob
                                  [--lost P] --out DIR
    python benchmarks/generate.py deadlock --out DIR
    python benchmarks/generate.py tictactoe --out DIR

Each writes ``domain.pddl``, ``problem.pddl`` and ``spec.ltlf`` (tic-tac-toe also
``spec-humanwin.ltlf``) so that ``symsg solve DIR/problem.pddl DIR/spec.ltlf``
needs no other flag. The games are those of docs/semantics.md 5.1 (pick-and-place,
both scenarios), 6 (pickplace-lost), 5.2 (manipulation with deadlock) and 5.3
(tic-tac-toe with trembling hands), after Wells et al., "Stochastic Games for
Interactive Manipulation Domains", ICRA 2024; tests/test_reference_models.py
checks their state, choice and transition counts against independent
enumerators. Importable: :func:`pickplace`, :func:`deadlock` and
:func:`tictactoe` return ``{file name: text}``.

Modelling choices that keep the game exactly the reference one: one action
schema per distinct distribution (so each enabled ground action is one choice
with the right outcomes); a no-op "wait" schema instead of a move to the
current location (a delete and an add of the same atom in one outcome is an
input error); positions as ``(at ?o ?p)`` over places that include the
grippers, and ``(agent-at ?a ?l)``, so that the grounder's invariant analysis
finds one finite-domain variable per object and per agent.
"""

from __future__ import annotations

import argparse
import sys
from fractions import Fraction
from pathlib import Path

Files = dict[str, str]

SCENARIOS = ("1to1", "prob")
DEFAULT_LOST = "0.02"


def prob(p: Fraction | str | float) -> str:
    """A probability as PDDL text: a finite decimal when exact, else ``n/m``."""
    f = Fraction(p)
    if f < 0 or f > 1:
        raise ValueError(f"probability {p} is not in [0, 1]")
    den = f.denominator
    twos = fives = 0
    while den % 2 == 0:
        den //= 2
        twos += 1
    while den % 5 == 0:
        den //= 5
        fives += 1
    if den != 1:
        return f"{f.numerator}/{f.denominator}"
    digits = max(twos, fives)
    if digits == 0:
        return str(f.numerator)
    return f"{float(f):.{digits}f}"


def _defs(definitions: list[tuple[str, str]], task: str, header: str) -> str:
    lines = [f"# {line}" if line else "#" for line in header.splitlines()]
    lines += [f"{name} := {body}" for name, body in definitions]
    lines.append(task)
    return "\n".join(lines) + "\n"


def _conj(atoms: list[str]) -> str:
    return " & ".join(atoms) if atoms else "true"


# ---------------------------------------------------------------- pick-and-place (5.1, 6)

_PP_ROBOT = """\
  ;; ---------------------------------------------------------------- robot
  ;; at TERM the robot's only choice is this self-loop; elsewhere it is the
  ;; "move to the current location" no-op
  (:action robot-wait
    :agent ?r - robot
    :parameters ()
    :effect (and))

  (:action robot-move
    :agent ?r - robot
    :parameters (?from ?to - location)
    :precondition (and (agent-at ?r ?from) (not (= ?from term)) (not (= ?from ?to)))
    :effect (and (not (agent-at ?r ?from)) (agent-at ?r ?to)))

  (:action robot-grasp
    :agent ?r - robot
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?r ?l) (at ?o ?l) (not (exists (?x - obj) (at ?x rg))))
    :effect {grasp})

  (:action robot-place
    :agent ?r - robot
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?r ?l) (at ?o rg) (not (= ?l term)))
    :effect (and (not (at ?o rg)) (at ?o ?l)))
"""

_PP_HUMAN_1TO1 = """\
  ;; ---------------------------------------------------------------- human (1to1)
  ;; fully adversarial: deterministic, never forced to stop
  (:action human-wait
    :agent ?h - human
    :parameters ()
    :effect (and))

  (:action human-move
    :agent ?h - human
    :parameters (?from ?to - location)
    :precondition (and (agent-at ?h ?from) (not (= ?from term)) (not (= ?from ?to))
                       (not (= ?to term)))
    :effect (and (not (agent-at ?h ?from)) (agent-at ?h ?to)))

  ;; the human may stop (go to TERM) only with an empty hand
  (:action human-leave
    :agent ?h - human
    :parameters (?from - location)
    :precondition (and (agent-at ?h ?from) (not (= ?from term))
                       (not (exists (?x - obj) (at ?x hg))))
    :effect (and (not (agent-at ?h ?from)) (agent-at ?h term)))

  (:action human-grasp
    :agent ?h - human
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?h ?l) (at ?o ?l) (not (exists (?x - obj) (at ?x hg))))
    :effect (and (not (at ?o ?l)) (at ?o hg)))

  (:action human-place
    :agent ?h - human
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?h ?l) (at ?o hg) (not (= ?l term)))
    :effect (and (not (at ?o hg)) (at ?o ?l)))
"""

_PP_HUMAN_PROB = """\
  ;; ---------------------------------------------------------------- human (prob)
  ;; every action but "leave" ends the human's intervention (hloc := TERM) with 0.05
  ;; at TERM: a self-loop that drops a held object on the drop zone (location 2)
  (:action human-idle
    :agent ?h - human
    :parameters (?d - location)
    :precondition (and (agent-at ?h term) (drop-zone ?d))
    :effect (forall (?o - obj) (when (at ?o hg) (and (not (at ?o hg)) (at ?o ?d)))))

  ;; the "move to the current location" no-op
  (:action human-stay
    :agent ?h - human
    :parameters (?l - location)
    :precondition (and (agent-at ?h ?l) (not (= ?l term)))
    :effect (probabilistic 0.05 (and (not (agent-at ?h ?l)) (agent-at ?h term))))

  (:action human-move
    :agent ?h - human
    :parameters (?from ?to - location)
    :precondition (and (agent-at ?h ?from) (not (= ?from term)) (not (= ?from ?to))
                       (not (= ?to term)))
    :effect (probabilistic 0.95 (and (not (agent-at ?h ?from)) (agent-at ?h ?to))
                           0.05 (and (not (agent-at ?h ?from)) (agent-at ?h term))))

  ;; choosing TERM is allowed even while holding an object
  (:action human-leave
    :agent ?h - human
    :parameters (?from - location)
    :precondition (and (agent-at ?h ?from) (not (= ?from term)))
    :effect (and (not (agent-at ?h ?from)) (agent-at ?h term)))

  (:action human-grasp
    :agent ?h - human
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?h ?l) (at ?o ?l) (not (exists (?x - obj) (at ?x hg))))
    :effect (probabilistic 0.95 (and (not (at ?o ?l)) (at ?o hg))
                           0.05 (and (not (agent-at ?h ?l)) (agent-at ?h term))))

  (:action human-place
    :agent ?h - human
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?h ?l) (at ?o hg) (not (= ?l term)))
    :effect (probabilistic 0.95 (and (not (at ?o hg)) (at ?o ?l))
                           0.05 (and (not (agent-at ?h ?l)) (agent-at ?h term))))
"""


def pickplace_domain(scenario: str = "1to1", lost: str | Fraction | None = None) -> str:
    """The pick-and-place domain of docs/semantics.md 5.1 (and 6 with ``lost``)."""
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}: expected 1to1 or prob")
    if lost is not None and scenario != "prob":
        raise ValueError("--lost extends scenario 'prob' (docs/semantics.md section 6)")
    move = "(and (not (at ?o ?l)) (at ?o rg))"
    if lost is None:
        name = f"pickplace-{scenario}"
        grasp = f"(probabilistic 0.9 {move})"
        constants = "term - location rg hg - gripper"
    else:
        p = Fraction(lost)
        if not 0 < p <= Fraction(9, 10):
            raise ValueError(f"--lost {lost}: must lie in (0, 0.9]")
        name = "pickplace-lost"
        grasp = (f"(probabilistic {prob(Fraction(9, 10) - p)} {move}\n"
                 f"                           {prob(p)} (and (not (at ?o ?l)) (at ?o lost)))")
        constants = "term - location rg hg - gripper lost - place"
    requirements = (":strips :typing :negative-preconditions :disjunctive-preconditions :equality\n"
                    "                 :existential-preconditions :universal-preconditions\n"
                    "                 :probabilistic-effects")
    if scenario == "prob":
        requirements += " :conditional-effects"
    predicates = "(agent-at ?a - agent ?l - location)\n               (at ?o - obj ?p - place)"
    if scenario == "prob":
        predicates += "\n               (drop-zone ?l - location)"
    intro = {
        "1to1": "scenario 1to1: the human is fully adversarial and never forced to stop",
        "prob": "scenario prob: every human action ends the human's turn for good with 0.05",
    }[scenario]
    lost_line = "" if lost is None else (
        f"\n;; pickplace-lost (docs/semantics.md 6): a robot grasp loses the object for good with "
        f"{prob(lost)}")
    return (
        f";; Pick-and-place (\"cleaning room\"), docs/semantics.md 5.1, {intro}.{lost_line}\n"
        ";; Generated by benchmarks/generate.py; places: rg (robot gripper), hg (human gripper),\n"
        ";; the placement locations and term, where an agent goes to stop.\n"
        f"(define (domain {name})\n"
        f"  (:requirements {requirements})\n"
        "  (:types robot human - agent\n"
        "          location gripper - place\n"
        "          agent place obj - object)\n"
        f"  (:constants {constants})\n"
        f"  (:predicates {predicates})\n\n"
        + _PP_ROBOT.format(grasp=grasp) + "\n"
        + (_PP_HUMAN_1TO1 if scenario == "1to1" else _PP_HUMAN_PROB)
        + ")\n")


def _pp_names(n: int, locations: int) -> tuple[list[str], list[str]]:
    objects = [f"o{i}" for i in range(n)]
    places = [f"l{i}" for i in range(2, locations - 1)]
    return objects, places


def _pp_goal_atoms(n: int, locations: int) -> list[str] | None:
    """The atoms of goalcleaned (object i at location i+2), or None if some object has no goal."""
    if n + 1 > locations - 2:
        return None
    return [f"(at o{i} l{i + 2})" for i in range(n)]


def pickplace_problem(n: int, locations: int, scenario: str = "1to1",
                      lost: str | Fraction | None = None) -> str:
    if n < 1 or locations < 4:
        raise ValueError("pickplace needs --objects >= 1 and --locations >= 4 "
                         "(locations count rg, hg and term)")
    objects, places = _pp_names(n, locations)
    domain = "pickplace-lost" if lost is not None else f"pickplace-{scenario}"
    goal = _pp_goal_atoms(n, locations)
    goal_text = "(or)" if goal is None else "(and (agent-at r term) (agent-at h term)\n" + \
        "".join(f"              {a}\n" for a in goal)[:-1] + ")"
    init = ["(agent-at r l2)", "(agent-at h l2)"] + [f"(at {o} l2)" for o in objects]
    if scenario == "prob":
        init.append("(drop-zone l2)")
    return (
        f";; docs/semantics.md 5.1: {n} objects, {locations} locations (rg, hg, "
        f"{len(places)} placements, term); generated by benchmarks/generate.py\n"
        f"(define (problem pickplace-{n}x{locations})\n"
        f"  (:domain {domain})\n"
        f"  (:objects r - robot\n"
        f"            h - human\n"
        f"            {' '.join(objects)} - obj\n"
        f"            {' '.join(places)} - location)\n"
        f"  (:init {chr(10).join(('' if i == 0 else '         ') + a for i, a in enumerate(init))})\n"
        f"  (:goal {goal_text})\n"
        "  (:turns alternate))\n")


def pickplace_spec(n: int, locations: int) -> str:
    goal = _pp_goal_atoms(n, locations)
    cleaned = "false" if goal is None else _conj(goal)
    header = ("The paper's task: both agents stopped (goalterm) with every object i at\n"
              "location i+2 (goalcleaned). docs/semantics.md 5.1.")
    if goal is None:
        header += f"\ngoalcleaned is false: {n} objects need at least {n + 3} locations."
    return _defs([("goalterm", "(agent-at r term) & (agent-at h term)"),
                  ("goalcleaned", cleaned)], "F(goalterm & goalcleaned)", header)


def pickplace_per_object_spec(n: int, locations: int) -> str | None:
    """A task with one goal per object, ``F (at o0 l2) & ... & F (at o(n-1) l(n+1))``: a
    conjunction whose minimal DFA has 2**n states (symsg composes it), or None if some
    object has no goal location."""
    goal = _pp_goal_atoms(n, locations)
    if goal is None:
        return None
    return _defs([], " & ".join(f"F {a}" for a in goal),
                 "Every object i at location i+2 at some point (not necessarily together).")


def pickplace(n: int, locations: int, scenario: str = "1to1",
              lost: str | Fraction | None = None) -> Files:
    """``{file name: text}`` of one pick-and-place instance (5.1; 6 when ``lost`` is given),
    with the per-object task as ``spec-per-object.ltlf`` where every object has a goal."""
    files = {"domain.pddl": pickplace_domain(scenario, lost),
             "problem.pddl": pickplace_problem(n, locations, scenario, lost),
             "spec.ltlf": pickplace_spec(n, locations)}
    per_object = pickplace_per_object_spec(n, locations)
    if per_object is not None:
        files["spec-per-object.ltlf"] = per_object
    return files


# ---------------------------------------------------------------- deadlock (5.2)

_DEADLOCK_DOMAIN = """\
;; Manipulation with deadlock (small box, tall box), docs/semantics.md 5.2.
;; Generated by benchmarks/generate.py. A robot that walks empty-handed to a
;; location whose first object (lowest index, static relation "lower") is a
;; small box knocks it over with 0.01 and is locked for good (sent to term);
;; carrying the small box, a move fails (the robot stays) with 0.01. Every
;; action costs 1.
(define (domain deadlock)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions :equality
                 :existential-preconditions :universal-preconditions :conditional-effects
                 :probabilistic-effects :action-costs)
  (:types robot human - agent
          location gripper - place
          agent place obj - object)
  (:constants term - location rg hg - gripper)
  (:predicates (agent-at ?a - agent ?l - location)
               (at ?o - obj ?p - place)
               (small ?o - obj)
               (lower ?o ?p - obj)
               (near ?l - location)
               (far ?l - location)
               (drop-zone ?l - location))
  (:functions (total-cost) - number)

  ;; ---------------------------------------------------------------- robot
  ;; the self-loop at term, and the no-op move elsewhere
  (:action robot-wait
    :agent ?r - robot
    :parameters ()
    :effect (increase (total-cost) 1))

  (:action robot-move-term
    :agent ?r - robot
    :parameters (?from - location)
    :precondition (and (agent-at ?r ?from) (not (= ?from term)))
    :effect (and (not (agent-at ?r ?from)) (agent-at ?r term) (increase (total-cost) 1)))

  ;; carrying the small box: 0.01 the move fails (the robot stays where it was)
  (:action robot-carry-small
    :agent ?r - robot
    :parameters (?o - obj ?from ?to - location)
    :precondition (and (agent-at ?r ?from) (at ?o rg) (small ?o) (not (= ?from term))
                       (not (= ?to term)) (not (= ?from ?to)))
    :effect (and (probabilistic 0.99 (and (not (agent-at ?r ?from)) (agent-at ?r ?to)))
                 (increase (total-cost) 1)))

  (:action robot-carry
    :agent ?r - robot
    :parameters (?o - obj ?from ?to - location)
    :precondition (and (agent-at ?r ?from) (at ?o rg) (not (small ?o)) (not (= ?from term))
                       (not (= ?to term)) (not (= ?from ?to)))
    :effect (and (not (agent-at ?r ?from)) (agent-at ?r ?to) (increase (total-cost) 1)))

  ;; empty-handed towards a small box that is the first object there
  (:action robot-move-risky
    :agent ?r - robot
    :parameters (?from ?to - location)
    :precondition (and (agent-at ?r ?from) (not (exists (?x - obj) (at ?x rg)))
                       (not (= ?from term)) (not (= ?to term)) (not (= ?from ?to))
                       (exists (?o - obj)
                         (and (small ?o) (at ?o ?to)
                              (not (exists (?p - obj) (and (lower ?p ?o) (at ?p ?to)))))))
    :effect (and (probabilistic 0.99 (and (not (agent-at ?r ?from)) (agent-at ?r ?to))
                                0.01 (and (not (agent-at ?r ?from)) (agent-at ?r term)))
                 (increase (total-cost) 1)))

  (:action robot-move
    :agent ?r - robot
    :parameters (?from ?to - location)
    :precondition (and (agent-at ?r ?from) (not (exists (?x - obj) (at ?x rg)))
                       (not (= ?from term)) (not (= ?to term)) (not (= ?from ?to))
                       (not (exists (?o - obj)
                              (and (small ?o) (at ?o ?to)
                                   (not (exists (?p - obj) (and (lower ?p ?o) (at ?p ?to))))))))
    :effect (and (not (agent-at ?r ?from)) (agent-at ?r ?to) (increase (total-cost) 1)))

  (:action robot-grasp
    :agent ?r - robot
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?r ?l) (at ?o ?l) (not (exists (?x - obj) (at ?x rg))))
    :effect (and (not (at ?o ?l)) (at ?o rg) (increase (total-cost) 1)))

  (:action robot-place
    :agent ?r - robot
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?r ?l) (at ?o rg) (not (= ?l term)))
    :effect (and (not (at ?o rg)) (at ?o ?l) (increase (total-cost) 1)))

  ;; ---------------------------------------------------------------- human
  ;; at term: a self-loop that drops a held object on the drop zone (location 2)
  (:action human-idle
    :agent ?h - human
    :parameters (?d - location)
    :precondition (and (agent-at ?h term) (drop-zone ?d))
    :effect (and (forall (?o - obj) (when (at ?o hg) (and (not (at ?o hg)) (at ?o ?d))))
                 (increase (total-cost) 1)))

  ;; moves (and the no-op) reach a near location with 0.9, a far one with 0.1;
  ;; otherwise the human goes to term
  (:action human-move-near
    :agent ?h - human
    :parameters (?from ?to - location)
    :precondition (and (agent-at ?h ?from) (near ?to) (not (= ?from term)) (not (= ?from ?to)))
    :effect (and (probabilistic 0.9 (and (not (agent-at ?h ?from)) (agent-at ?h ?to))
                                0.1 (and (not (agent-at ?h ?from)) (agent-at ?h term)))
                 (increase (total-cost) 1)))

  (:action human-move-far
    :agent ?h - human
    :parameters (?from ?to - location)
    :precondition (and (agent-at ?h ?from) (far ?to) (not (= ?from term)) (not (= ?from ?to)))
    :effect (and (probabilistic 0.1 (and (not (agent-at ?h ?from)) (agent-at ?h ?to))
                                0.9 (and (not (agent-at ?h ?from)) (agent-at ?h term)))
                 (increase (total-cost) 1)))

  (:action human-stay-near
    :agent ?h - human
    :parameters (?l - location)
    :precondition (and (agent-at ?h ?l) (near ?l))
    :effect (and (probabilistic 0.1 (and (not (agent-at ?h ?l)) (agent-at ?h term)))
                 (increase (total-cost) 1)))

  (:action human-stay-far
    :agent ?h - human
    :parameters (?l - location)
    :precondition (and (agent-at ?h ?l) (far ?l))
    :effect (and (probabilistic 0.9 (and (not (agent-at ?h ?l)) (agent-at ?h term)))
                 (increase (total-cost) 1)))

  ;; choosing term: deterministic, only with an empty hand
  (:action human-leave
    :agent ?h - human
    :parameters (?from - location)
    :precondition (and (agent-at ?h ?from) (not (= ?from term))
                       (not (exists (?x - obj) (at ?x hg))))
    :effect (and (not (agent-at ?h ?from)) (agent-at ?h term) (increase (total-cost) 1)))

  (:action human-grasp
    :agent ?h - human
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?h ?l) (at ?o ?l) (not (exists (?x - obj) (at ?x hg))))
    :effect (and (probabilistic 0.95 (and (not (at ?o ?l)) (at ?o hg))
                                0.05 (and (not (agent-at ?h ?l)) (agent-at ?h term)))
                 (increase (total-cost) 1)))

  (:action human-place
    :agent ?h - human
    :parameters (?o - obj ?l - location)
    :precondition (and (agent-at ?h ?l) (at ?o hg) (not (= ?l term)))
    :effect (and (probabilistic 0.95 (and (not (at ?o hg)) (at ?o ?l))
                                0.05 (and (not (agent-at ?h ?l)) (agent-at ?h term)))
                 (increase (total-cost) 1)))
)
"""

_DEADLOCK_PROBLEM = """\
;; docs/semantics.md 5.2: o0 is the small box, o1 the tall box; generated by benchmarks/generate.py
(define (problem deadlock)
  (:domain deadlock)
  (:objects r - robot
            h - human
            o0 o1 - obj
            l2 l3 l4 l5 - location)
  (:init (agent-at r l3) (agent-at h l2)
         (at o0 l4) (at o1 l2)
         (small o0) (lower o0 o1)
         (near l2) (near l3) (far l4) (far l5)
         (drop-zone l2)
         (= (total-cost) 0))
  (:goal (and (agent-at r term) (agent-at h term) (at o0 l5) (at o1 l3)))
  (:metric minimize (total-cost))
  (:turns alternate))
"""


def deadlock() -> Files:
    """``{file name: text}`` of the manipulation-with-deadlock game (docs/semantics.md 5.2)."""
    spec = _defs([("goalterm", "(agent-at r term) & (agent-at h term)"),
                  ("goalcleaned", "(at o0 l5) & (at o1 l3)")], "F(goalterm & goalcleaned)",
                 "docs/semantics.md 5.2: the small box o0 at l5, the tall box o1 at l3, both agents\n"
                 "stopped. Objective Rmin (the problem's metric): expected number of steps.")
    return {"domain.pddl": _DEADLOCK_DOMAIN, "problem.pddl": _DEADLOCK_PROBLEM, "spec.ltlf": spec}


# ---------------------------------------------------------------- tic-tac-toe (5.3)

_CELLS = [f"c{r}{c}" for r in (1, 2, 3) for c in (1, 2, 3)]
_LINES = ((0, 1, 2), (3, 4, 5), (6, 7, 8), (0, 3, 6), (1, 4, 7), (2, 5, 8), (0, 4, 8), (2, 4, 6))


def _ttt_adjacent() -> list[tuple[str, str]]:
    out = []
    for i in range(9):
        r, c = divmod(i, 3)
        for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
            if 0 <= r + dr < 3 and 0 <= c + dc < 3:
                out.append((_CELLS[i], _CELLS[(r + dr) * 3 + c + dc]))
    return out


def _ttt_action(player: str, k: int) -> str:
    """Play a cell with exactly k empty orthogonal neighbours ?n1 < ... < ?nk."""
    ns = [f"?n{j}" for j in range(1, k + 1)]
    params = " ".join(["?c"] + ns)
    pre = ["(empty ?c)"]
    for n in ns:
        pre += [f"(adj ?c {n})", f"(empty {n})"]
    pre += [f"(before {a} {b})" for a, b in zip(ns, ns[1:])]
    others = "".join(f" (not (= ?m {n}))" for n in ns)
    pre.append(f"(not (exists (?m - cell) (and (adj ?c ?m) (empty ?m){others})))")
    pre.append("(not (won))")
    mark = "(and (not (empty {0})) (mark {0} ?a))"
    if k == 0:
        effect = mark.format("?c")
    else:
        branches = [f"{prob(1 - Fraction(k, 20))} {mark.format('?c')}"]
        branches += [f"0.05 {mark.format(n)}" for n in ns]
        effect = "(probabilistic " + "\n                           ".join(branches) + ")"
    pre_text = "\n                       ".join(pre)
    return (f"  (:action {player}-play-{k}\n"
            f"    :agent ?a - {player}\n"
            f"    :parameters ({params} - cell)\n"
            f"    :precondition (and {pre_text})\n"
            f"    :effect {effect})\n")


def tictactoe_domain() -> str:
    actions = "\n".join(_ttt_action(p, k) for p in ("robot", "human") for k in range(5))
    return (
        ";; Tic-tac-toe with trembling hands, docs/semantics.md 5.3; generated by benchmarks/generate.py.\n"
        ";; A player picks an empty cell ?c; with k empty orthogonal neighbours the mark lands on\n"
        ";; ?c with 1 - 0.05k and on each such neighbour with 0.05. Action <player>-play-k takes\n"
        ";; the k empty neighbours as ordered parameters (static relation \"before\"), so exactly\n"
        ";; one ground action per empty cell is enabled. A won or full board has no move.\n"
        "(define (domain tictactoe)\n"
        "  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions\n"
        "                 :equality :existential-preconditions :universal-preconditions\n"
        "                 :probabilistic-effects)\n"
        "  (:types robot human - agent\n"
        "          agent cell - object)\n"
        "  (:predicates (empty ?c - cell)\n"
        "               (mark ?c - cell ?a - agent)\n"
        "               (adj ?c ?d - cell)\n"
        "               (before ?c ?d - cell)\n"
        "               (line ?x ?y ?z - cell))\n\n"
        + actions + ")\n").replace("(not (won))", _TTT_NOT_WON)


_TTT_NOT_WON = ("(not (exists (?p - agent ?x ?y ?z - cell)\n"
                "                              (and (line ?x ?y ?z) (mark ?x ?p) (mark ?y ?p)"
                " (mark ?z ?p))))")


def tictactoe_problem() -> str:
    adj = " ".join(f"(adj {a} {b})" for a, b in _ttt_adjacent())
    before = " ".join(f"(before {_CELLS[i]} {_CELLS[j]})" for i in range(9) for j in range(i + 1, 9))
    lines = " ".join(f"(line {_CELLS[a]} {_CELLS[b]} {_CELLS[c]})" for a, b, c in _LINES)
    wrap = lambda text: _wrap(text, "         ")  # noqa: E731
    return (
        ";; docs/semantics.md 5.3: the empty board, robot first; generated by benchmarks/generate.py\n"
        "(define (problem tictactoe)\n"
        "  (:domain tictactoe)\n"
        "  (:objects r - robot\n"
        "            h - human\n"
        f"            {' '.join(_CELLS)} - cell)\n"
        f"  (:init {' '.join(f'(empty {c})' for c in _CELLS)}\n"
        f"         {wrap(adj)}\n"
        f"         {wrap(before)}\n"
        f"         {wrap(lines)})\n"
        "  ;; the task F(goal) when no spec is given: a line of three robot marks\n"
        "  (:goal (exists (?x ?y ?z - cell) (and (line ?x ?y ?z) (mark ?x r) (mark ?y r) (mark ?z r))))\n"
        "  (:turns alternate))\n")


def _wrap(text: str, indent: str, width: int = 88) -> str:
    words, lines, cur = text.split(") ("), [], ""
    words = [w if w.startswith("(") else "(" + w for w in words]
    words = [w if w.endswith(")") else w + ")" for w in words]
    for w in words:
        if cur and len(indent) + len(cur) + 1 + len(w) > width:
            lines.append(cur)
            cur = w
        else:
            cur = f"{cur} {w}" if cur else w
    lines.append(cur)
    return ("\n" + indent).join(lines)


def _ttt_win(player: str) -> str:
    return " | ".join("(" + " & ".join(f"(mark {_CELLS[i]} {player})" for i in line) + ")"
                      for line in _LINES)


def tictactoe() -> Files:
    """``{file name: text}`` of tic-tac-toe with trembling hands (docs/semantics.md 5.3)."""
    defs = [("robotwin", _ttt_win("r")), ("humanwin", _ttt_win("h"))]
    return {
        "domain.pddl": tictactoe_domain(),
        "problem.pddl": tictactoe_problem(),
        "spec.ltlf": _defs(defs, "F robotwin",
                           "docs/semantics.md 5.3: Pmax[F RobotWin] (a line of three robot marks)."),
        "spec-humanwin.ltlf": _defs(defs, "F humanwin",
                                    "docs/semantics.md 5.3: Pmin[F HumanWin]: solve with "
                                    "--objective pmin."),
    }


# ---------------------------------------------------------------- command line

def write(files: Files, out: str | Path) -> list[Path]:
    """Write ``files`` into directory ``out`` (created if needed); returns the paths."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, text in files.items():
        path = folder / name
        path.write_text(text, encoding="utf-8")
        paths.append(path)
    return paths


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="generate.py", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="family", required=True)
    pp = sub.add_parser("pickplace", help="pick-and-place, docs/semantics.md 5.1 (and 6 with --lost)")
    pp.add_argument("--objects", type=int, required=True, metavar="N")
    pp.add_argument("--locations", type=int, required=True, metavar="L",
                    help="number of locations, counting rg, hg and term")
    pp.add_argument("--scenario", choices=SCENARIOS, default=None,
                    help="1to1 (default) or prob")
    pp.add_argument("--lost", nargs="?", const=DEFAULT_LOST, default=None, metavar="P",
                    help=f"pickplace-lost: a grasp loses the object with P (default {DEFAULT_LOST});"
                         " implies --scenario prob")
    pp.add_argument("--out", required=True, metavar="DIR")
    for name, text in (("deadlock", "manipulation with deadlock, docs/semantics.md 5.2"),
                       ("tictactoe", "tic-tac-toe with trembling hands, docs/semantics.md 5.3")):
        sp = sub.add_parser(name, help=text)
        sp.add_argument("--out", required=True, metavar="DIR")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.family == "pickplace":
            scenario = args.scenario or ("prob" if args.lost is not None else "1to1")
            files = pickplace(args.objects, args.locations, scenario, args.lost)
        elif args.family == "deadlock":
            files = deadlock()
        else:
            files = tictactoe()
    except ValueError as exc:
        print(f"generate.py: error: {exc}", file=sys.stderr)
        return 2
    for path in write(files, args.out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
