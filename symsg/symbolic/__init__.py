"""symsg.symbolic: the symbolic (ADD) engine.

IR game -> binary encoding (``encoding``), effect-grouped substitutions and the
automaton product step (``transitions``), the model and frontier reachability
(``product``, ``reach``), game Prob0/Prob1 (``qualitative``), ADD value iteration
with optional sound bounds (``iteration``), the qualitative and numerical stages
(``stages``), strategies (``strategy``); the solve pipeline shared with the hybrid
and auto engines is ``pipeline``, the engine ``engine``. Exports :data:`ENGINE`
(the contract of :class:`symsg.model.solution.Engine`) and keyword forms of it.
"""

from symsg.symbolic.encoding import ORDERS
from symsg.symbolic.engine import ENGINE, SymbolicEngine, model_stats, solve

__all__ = ["ENGINE", "SymbolicEngine", "solve", "model_stats", "ORDERS"]
