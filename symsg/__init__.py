"""symsg: symbolic synthesis of robot strategies in human-robot manipulation games.

A domain in PDDL (PPDDL probabilistic effects, MA-PDDL robot/human agents) and
a task in LTLf become a turn-based two-player stochastic game; symsg computes
the robot's optimal value (with sound bounds) and a strategy that attains it,
with a symbolic engine on decision diagrams and an explicit one on numpy.

Pipeline::

    import symsg
    problem = symsg.load("examples/arch/problem.pddl", "examples/arch/spec.ltlf")
    game = problem.build(engine="symbolic")          # or "explicit"
    result = game.solve("pmax", sound=True)
    result.value, result.bounds, result.strategy, result.stats

Games that are not written in PDDL: :class:`GameBuilder`. LTLf on its own:
:func:`parse_ltlf` and :func:`ltlf_to_dfa`.
"""

from symsg.errors import InputError, ResourceLimit, SymsgError

__version__ = "0.1.0"

# The pipeline's names are imported on first use, so that ``import symsg`` (and the
# ``symsg`` command's start-up, where Ctrl-C must already be handled) stays cheap.
_LAZY = {"load": "symsg.api", "Problem": "symsg.api", "Game": "symsg.api",
         "GameBuilder": "symsg.model.builder", "Result": "symsg.model.solution"}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'symsg' has no attribute '{name}'")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))

__all__ = ["load", "Problem", "Game", "Result", "GameBuilder", "parse_ltlf", "ltlf_to_dfa",
           "SymsgError", "InputError", "ResourceLimit", "__version__"]


def parse_ltlf(text: str, path: str = "<string>"):
    """Parse an LTLf formula (LTLf2DFA syntax; ground atoms like ``(at blue l4)`` allowed)."""
    from symsg.logic.spec import parse_ltlf as _parse

    return _parse(text, path)


def ltlf_to_dfa(formula):
    """The minimal complete DFA of an LTLf formula (a parsed formula or its text)."""
    from symsg.logic.dfa import ltlf_to_dfa as _to_dfa

    if isinstance(formula, str):
        formula = parse_ltlf(formula)
    return _to_dfa(formula)
