"""The auto engine: explicit, symbolic or hybrid, chosen per model and per phase.

The choice, its thresholds and the measurements it rests on are documented in
:mod:`symsg.auto.engine`; :data:`ENGINE` is the engine of the contract
(:class:`symsg.model.solution.Engine`).
"""

from symsg.auto.engine import ENGINE, AutoEngine, solve

__all__ = ["ENGINE", "AutoEngine", "solve"]
