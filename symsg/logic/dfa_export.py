"""DFA exporters: the JSON object of ``symsg dfa --json`` and Graphviz DOT.

The JSON fields are a contract (docs/cli.md): ``states`` (how many),
``initial``, ``accepting`` (sorted list), ``atoms`` (list) and
``transitions`` (a list of ``{"from": i, "to": j, "guard": "a & !b"}`` with
guards in ltlf.lark syntax, so they re-parse with ``parse_ltlf``).
``dfa_stats`` (``symsg dfa --stats``) reports sizes and the decomposition
into conjuncts without listing transitions.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from symsg.logic.guards import guard_text
from symsg.logic.printer import to_text

if TYPE_CHECKING:  # dfa_export imports dfa, never the other way round
    from symsg.logic.dfa import DFA


def guard_texts(dfa: "DFA") -> tuple[str, ...]:
    """The printed guard of every transition, in order."""
    if len(dfa.texts) == len(dfa.transitions):
        return dfa.texts
    return tuple(guard_text(g) for _, _, g in dfa.transitions)


def dfa_to_json(dfa: "DFA") -> dict:
    """The DFA as a JSON-ready dict (the ``dfa --json`` fields of docs/cli.md)."""
    return {
        "states": dfa.num_states,
        "initial": dfa.initial,
        "accepting": sorted(dfa.accepting),
        "atoms": list(dfa.atoms),
        "transitions": [{"from": src, "to": dst, "guard": text}
                        for (src, dst, _), text in zip(dfa.transitions, guard_texts(dfa))],
    }


#: the whole task's minimal DFA is counted (not printed) when its conjuncts' product is at most
_COUNT_WHOLE_UP_TO = 1 << 16


def dfa_stats(formula) -> dict:
    """States and decomposition of a task, with no transition listed (``symsg dfa --stats``).

    ``conjuncts``: each part's minimal DFA (states, transitions, accepting states;
    the parts of :func:`symsg.logic.dfa.task_automata`, the conjuncts of a
    conjunction); ``acceptance``: how the parts' acceptance combines, a formula
    over ``p1, p2, ...`` (null: all of them); ``product_bound``: the product of their states;
    ``task``: what the game uses, ``"minimal"`` (one DFA) or ``"composed"``;
    ``states``/``transitions``: the whole task's minimal DFA, counted when
    the product bound is at most 65,536 (else null).
    """
    from symsg.logic.dfa import minimal_automaton, task_automata, tree_text
    from symsg.logic.ltlf_ast import atoms
    from symsg.logic.simplify import nnf, simplify

    tasks = task_automata(formula)
    whole = None
    if tasks.dfa is not None:
        whole = (tasks.dfa.num_states, len(tasks.dfa.transitions))
    elif tasks.product_bound <= _COUNT_WHOLE_UP_TO:
        aut = minimal_automaton(simplify(nnf(simplify(formula))), tuple(sorted(atoms(formula))))
        whole = (aut.num_states, aut.num_transitions())
    return {
        "atoms": sorted(atoms(formula)),
        "conjuncts": [{"formula": to_text(c), "states": d.num_states,
                       "transitions": len(d.transitions), "accepting": len(d.accepting)}
                      for c, d in tasks.parts],
        "acceptance": (None if tasks.acceptance is None else
                       tree_text(tasks.acceptance, [f"p{i + 1}" for i in range(len(tasks.parts))])),
        "product_bound": tasks.product_bound,
        "task": "composed" if tasks.composed else "minimal",
        "states": whole[0] if whole else None,
        "transitions": whole[1] if whole else None,
    }


def _dot_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def dfa_to_dot(dfa: "DFA", name: str = "dfa") -> str:
    """The DFA in Graphviz DOT: accepting states doubly circled, guards as edge labels."""
    lines = [f"digraph {_dot_string(name)} {{", "  rankdir=LR;",
             '  node [shape=circle, fontname="Helvetica"];',
             '  edge [fontname="Helvetica"];', "  __start [shape=point, label=\"\"];"]
    for q in range(dfa.num_states):
        shape = "doublecircle" if q in dfa.accepting else "circle"
        lines.append(f"  {q} [shape={shape}];")
    lines.append(f"  __start -> {dfa.initial};")
    for (src, dst, _), text in zip(dfa.transitions, guard_texts(dfa)):
        lines.append(f"  {src} -> {dst} [label={_dot_string(text)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"
