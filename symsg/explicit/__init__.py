"""The explicit engine: enumerated states, CSR arrays and numpy solvers.

Cross-checks the symbolic engine on every model that fits in memory. The engine
contract (:class:`symsg.model.solution.Engine`): :data:`ENGINE`, with :func:`solve`
and :func:`model_stats` taking its options as keywords; :func:`build`,
:func:`solve_product` and :func:`strategy_values` expose the product graph for tests
and exporters.
"""

from symsg.explicit.engine import (ENGINE, ExplicitEngine, ProductSolution, build, model_stats,
                                   solve, solve_product, strategy_values)

__all__ = ["ENGINE", "ExplicitEngine", "solve", "model_stats", "build", "solve_product",
           "strategy_values", "ProductSolution"]
