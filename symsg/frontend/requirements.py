"""PDDL requirement flags: which ones symsg accepts, what they imply, what needs them.

The accepted set is the one of docs/pddl.md (PDDL 1.2/2.1 ADL flags, PPDDL's
``:probabilistic-effects`` and ``:rewards`` (read as costs), IPC 2008's ``:action-costs``,
MA-PDDL's ``:multi-agent``, CoDMAP's privacy flags and mdpsim's ``:mdp``, which do not
change the game).
Using a feature without declaring its requirement is only a *warning* (many published
files forget ``:typing`` or ``:negative-preconditions`` and planners accept them);
``:multi-agent`` is never demanded, since every symsg action has an agent.
"""

from __future__ import annotations

#: the requirement flags symsg accepts (without the leading ':')
SUPPORTED: tuple[str, ...] = (
    "strips", "typing", "negative-preconditions", "disjunctive-preconditions", "equality",
    "existential-preconditions", "universal-preconditions", "quantified-preconditions",
    "conditional-effects", "probabilistic-effects", "action-costs", "adl", "multi-agent",
    "rewards", "unfactored-privacy", "factored-privacy", "mdp",
)

#: flags of PDDL 1.2 - 3.1, PDDL+ and FOND that name features symsg does not support. Declaring
#: one is only a warning (files often declare more than they use); using the feature is an
#: error that names it, at its position.
UNSUPPORTED: dict[str, str] = {
    "derived-predicates": "derived predicates",
    "domain-axioms": "axioms",
    "durative-actions": "durative actions",
    "duration-inequalities": "duration inequalities",
    "continuous-effects": "continuous effects",
    "timed-initial-literals": "timed initial literals",
    "fluents": "numeric fluents",
    "numeric-fluents": "numeric fluents",
    "object-fluents": "object fluents",
    "constraints": "state trajectory constraints",
    "preferences": "preferences",
    "time": "PDDL+ processes and events",
    "non-deterministic": "non-deterministic (FOND) effects",
    "open-world": "open-world semantics",
    "true-negation": "true negation",
    "safety-constraints": "safety constraints",
    "expression-evaluation": "expression evaluation",
    "action-expansions": "action expansions",
    "foreach-expansions": "action expansions",
    "dag-expansions": "action expansions",
    "subgoals-through-axioms": "axioms",
    "ucpop": "axioms and safety constraints (:ucpop)",
}

_IMPLIES: dict[str, tuple[str, ...]] = {
    "quantified-preconditions": ("existential-preconditions", "universal-preconditions"),
    "adl": ("strips", "typing", "negative-preconditions", "disjunctive-preconditions",
            "equality", "quantified-preconditions", "conditional-effects"),
}


def expand(requirements) -> frozenset[str]:
    """The requirements declared plus everything they imply (``strips`` is always on)."""
    todo = list(requirements) + ["strips"]
    out: set[str] = set()
    while todo:
        r = todo.pop()
        if r not in out:
            out.add(r)
            todo.extend(_IMPLIES.get(r, ()))
    return frozenset(out)
