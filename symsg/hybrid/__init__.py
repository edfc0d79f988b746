"""The hybrid engine: symbolic model and qualitative stage, explicit numerical iteration.

PRISM's hybrid engine keeps the model as an MTBDD and the vectors explicit
(Kwiatkowska, Norman, Parker, "Probabilistic symbolic model checking with
PRISM: a hybrid approach", TACAS 2002); PRISM-games has no such engine for
games. Here the split is by state rather than by data structure:

1. the symbolic pipeline builds the model, the reachable product and the game
   Prob0/Prob1 sets (:mod:`symsg.symbolic.pipeline`, ``symbolic.stages``), which
   decide most of the state space on the paper's models and never enumerate it;
2. only the undecided ("maybe") product states are enumerated, by expanding
   the maybe-set ADD level by level into a sorted array of mixed-radix codes
   (:mod:`symsg.dd.arrays`), which is also the state index (binary search):
   :mod:`~symsg.hybrid.space`;
3. their choices and transitions are generated with the explicit engine's
   vectorised guard evaluation and outcome deltas (``explicit.statespace``);
   a successor outside the maybe set is classified by one vectorised walk of
   the Prob1 ADD and redirected to one of two sink states (value 1 / 0 for
   probabilities, 0 at the target / +inf for costs), which folds the decided
   part into constants while keeping every choice's exits visible to the end
   component analysis of sound iteration: :mod:`~symsg.hybrid.local`;
4. the explicit engine's iteration runs on that small game (plain, interval
   iteration with deflation, or cost iteration with a verified upper bound),
   and its strategy extraction (progress ranks) gives the maybe states' choices;
   decided states use the symbolic strategy (:mod:`~symsg.hybrid.strategy`).

:class:`~symsg.hybrid.engine.HybridIteration` is the pipeline's finish that does
steps 2-4, so that :mod:`symsg.auto` can start symbolically and decide, after
measuring, which engine finishes; :data:`ENGINE` is the engine of the contract.
"""

from symsg.hybrid.engine import ENGINE, HybridEngine, HybridIteration, solve

__all__ = ["ENGINE", "HybridEngine", "HybridIteration", "solve"]
