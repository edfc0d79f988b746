"""The auto engine's choice: explicit, symbolic or hybrid, per model and per phase.

Small models go to the explicit engine: when the product of the variables' domains
and the automaton's states (a bound on the product's states, known before anything
is built) is at most :data:`EXPLICIT_STATES`, or when the symbolic build finds at
most that many reachable product states. There enumeration costs little and numpy
iteration beats decision diagrams, whose fixed costs (many effect groups, each a few
ADD operations per sweep) dominate small models such as tic-tac-toe.

Every other solve starts symbolically (:class:`symsg.symbolic.pipeline.Pipeline`): the
model, reachability and the game Prob0/Prob1 sets are built as decision
diagrams, whose size depends on the model's structure rather than on its
number of states. Then, for the numerical phase:

1. the initial state is decided by Prob0/Prob1 (the paper's benchmarks):
   the symbolic engine finishes, no iteration, symbolic strategies;
2. the undecided ("maybe") set would not fit in memory as explicit arrays
   (estimated from its minterm count and the game's transitions per state,
   against ``max_memory`` or half of the memory available): symbolic;
3. otherwise a short symbolic probe (the engine's chained sweeps from the same
   start, at most :data:`PROBE_ITERATIONS` sweeps and a time share) measures the
   value ADD: if it is small (at most 1/:data:`COMPRESSION` of the maybe states)
   and a sweep costs no more than the :data:`JACOBI_PER_SWEEP` explicit steps it
   replaces, the symbolic engine continues from the probe's iterate;
   otherwise the hybrid engine enumerates the maybe states and continues
   from the probe's iterate (a lower bound, so no work is lost).

The ADD-size rule follows from how pure ADD value iteration behaves (small value
ADDs, but matrix-vector products far larger and slower than numpy's below about
10^5 states): symbolic iteration wins only where the value
function compresses well (few distinct values, much structure), and PRISM's
hybrid engine for the cases where it does not. ``Result.engine`` is
``"auto(symbolic)"`` or ``"auto(hybrid)"``; ``Result.stats["engine_choice"]``
names the engine of every phase, the reason and the measured numbers.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import replace

import numpy as np

from symsg import explicit
from symsg.errors import MemoryLimit
from symsg.model import ir
from symsg.model.solution import Limits, Result, SolveOptions, check_objective
from symsg.symbolic.engine import SymbolicEngine
from symsg.hybrid.engine import HybridIteration, available_memory, estimate_bytes
from symsg.hybrid.space import fits_in_codes
from symsg.symbolic.pipeline import Decided, Pipeline, SymbolicIteration
from symsg.symbolic.product import DEFAULT_ORDER

log = logging.getLogger(__name__)

EXPLICIT_STATES = 100_000    # product states at most: the explicit engine
PROBE_ITERATIONS = 16        # symbolic steps measured before choosing
PROBE_SHARE = 0.25           # ... taking at most this share of the time spent so far
PROBE_MIN_S = 0.5            # ... or this many seconds, whichever is larger
COMPRESSION = 16             # value ADD "small": nodes <= maybe states / COMPRESSION
NS_PER_TRANSITION = 25.0     # explicit Bellman step cost per transition, quiet machine
#: Jacobi steps of the explicit engine that one chained symbolic sweep replaces: on
#: pickplace-lost a 1e-6 certified interval takes ~545 explicit iterations and ~55 sweeps
JACOBI_PER_SWEEP = 8
MEMORY_SHARE = 0.5           # share of the available memory the hybrid arrays may use


def _phases(numeric: str) -> dict:
    return {"build": "symbolic", "reach": "symbolic", "prob0": "symbolic", "prob1": "symbolic",
            "iterate": numeric,
            "strategy": "symbolic" if numeric == "symbolic" else
            "hybrid (explicit on the maybe states, symbolic elsewhere)"}


class AutoEngine:
    """The engine contract (:class:`~symsg.model.solution.Engine`) choosing the engine per
    model and per phase (module docstring)."""

    name = "auto"

    def __init__(self, order: str = DEFAULT_ORDER):
        self.order = order

    def model_stats(self, game: ir.Game, limits: Limits) -> dict:
        """Model statistics are built symbolically (no enumeration), as every auto solve
        starts."""
        out = SymbolicEngine(self.order).model_stats(game, limits)
        out["engine_choice"] = {"build": "symbolic", "reach": "symbolic",
                                "reason": "model statistics are counted on the decision diagrams"}
        return out

    def solve(self, game: ir.Game, objective: str, options: SolveOptions) -> Result:
        objective = check_objective(objective)
        t_start = time.perf_counter()
        bound = math.prod(float(v.size) for v in game.variables) * game.automaton.num_states
        if bound <= EXPLICIT_STATES:
            return _explicit(game, objective, f"at most {bound:,.0f} product states (the "
                             f"product of the variables' domains)", options)
        pipe = Pipeline(game, objective, options, order=self.order)
        with pipe.bounds_on_limit():
            reachable = pipe.stats["product_states"]
            if reachable <= EXPLICIT_STATES:
                timeout = options.timeout
                left = None if timeout is None else max(0.0, timeout - (time.perf_counter()
                                                                        - t_start))
                return _explicit(game, objective, f"{reachable:,} reachable product states",
                                 replace(options, timeout=left))
            return _choose(pipe, t_start)


ENGINE = AutoEngine()


def solve(game: ir.Game, objective: str = "pmax", *, order: str = DEFAULT_ORDER,
          **options) -> Result:
    """:class:`AutoEngine`'s solve with the fields of :class:`SolveOptions` as keywords."""
    return AutoEngine(order).solve(game, objective, SolveOptions(**options))



def _choose(pipe: Pipeline, t_start: float) -> Result:
    """After the symbolic build: the qualitative stage, then the numeric engine chosen
    by measuring (module docstring, steps 1-3)."""
    o = pipe.options
    st = pipe.qualitative(accepting_decides=True)
    if st.decided is not None:
        res = pipe.finish("auto(symbolic)", st, Decided())
        res.stats["engine_choice"] = dict(_phases("symbolic"), iterate="none",
                                          reason="the initial state is decided by Prob0/Prob1")
        return res
    num = pipe.maybe_count(st)
    need = estimate_bytes(pipe, num)
    avail = available_memory()
    budget = int(MEMORY_SHARE * avail) if o.max_memory is None else min(o.max_memory, avail)
    per_state = pipe.stats["transitions"] / max(1, pipe.stats["states"])
    ns = explicit_ns_per_transition(int(num * per_state))
    explicit_step = ns * 1e-9 * num * per_state
    measured = {"maybe_states": num, "hybrid_bytes_estimate": need, "memory_budget": budget,
                "explicit_ns_per_transition": ns, "explicit_step_s_estimate": explicit_step}
    if not fits_in_codes(pipe.game):
        reason = ("the product's states have no 64-bit code (the variables' domains are "
                  "too large): the hybrid engine cannot enumerate them")
        return _symbolic(pipe, st, reason, measured, None, 0)
    if need > budget:
        reason = (f"the {num} undecided states need ~{need >> 20} MiB as arrays, over the "
                  f"budget of {budget >> 20} MiB")
        return _symbolic(pipe, st, reason, measured, None, 0)
    # the probe
    limit = max(PROBE_MIN_S, PROBE_SHARE * (time.perf_counter() - t_start))
    t0 = time.perf_counter()
    v, done, nodes, last = st.v0, 0, [], 0.0
    converged = False
    while done < PROBE_ITERATIONS:
        t1 = time.perf_counter()
        v, k, converged, nn = pipe.symbolic_iterate(st, v, min(1, o.max_iterations - done))
        last = time.perf_counter() - t1 - (pipe.level_seconds if not done else 0.0)
        done += k
        nodes += nn
        if converged or (done >= 3 and nodes[-1] * COMPRESSION > num) \
                or time.perf_counter() - t0 - pipe.level_seconds > limit:
            break
    probe_s = time.perf_counter() - t0 - pipe.level_seconds
    step = last if done > 1 else probe_s     # the first sweep pays for warming caches
    half = nodes[len(nodes) // 2] if nodes else 1
    growth = nodes[-1] / max(1, half) if nodes else 1.0
    measured.update(probe_iterations=done, probe_value_nodes=nodes,
                    probe_s_per_iteration=step, probe_growth=growth,
                    probe_level_sweeps=pipe.level_sweeps)
    done += pipe.level_sweeps                # the deeper levels' sweeps count as iterations
    if converged:
        reason = f"symbolic iteration converged within the {done}-iteration probe"
        return _symbolic(pipe, st, reason, measured, v, done)
    # the ADD's growth during the first sweeps is reported but does not decide: chained,
    # rounded sweeps grow the value ADD early and then shrink it (pickplace-lost: it
    # grows several-fold over the first sweeps before it shrinks)
    small = nodes[-1] * COMPRESSION <= num
    cheap = step <= max(explicit_step, 1e-4) * JACOBI_PER_SWEEP
    if small and cheap:
        reason = (f"the value ADD stays small ({nodes[-1]} nodes for {num} undecided "
                  f"states, growth x{growth:.2f}) and a symbolic sweep ({step * 1e3:.1f} ms) "
                  f"costs at most the {JACOBI_PER_SWEEP} explicit steps it replaces "
                  f"(~{explicit_step * 1e3:.1f} ms each)")
        return _symbolic(pipe, st, reason, measured, v, done)
    why = (f"the value ADD has {nodes[-1]} nodes for {num} undecided states "
           f"(growth x{growth:.2f})" if not small else
           f"a symbolic sweep takes {step * 1e3:.1f} ms against {JACOBI_PER_SWEEP} explicit "
           f"steps of ~{explicit_step * 1e3:.1f} ms")
    reason = f"{why}; the undecided states fit in memory (~{need >> 20} MiB)"
    try:
        res = pipe.finish("auto(hybrid)", st, HybridIteration(start=v, done=done))
    except MemoryLimit as exc:
        reason = f"the hybrid stage ran out of memory ({exc}); symbolic iteration instead"
        return _symbolic(pipe, st, reason, measured, v, done)
    res.stats["engine_choice"] = dict(_phases("hybrid"), reason=reason, **measured)
    log.info("auto: hybrid (%s)", reason)
    return res


def explicit_ns_per_transition(transitions: int) -> float:
    """What an explicit Bellman step costs per transition on this machine now: the
    weighted ``np.bincount`` and ``np.maximum.reduceat`` of ``explicit.iteration.bellman``
    timed on random arrays of up to 2^20 transitions (a few ms). Measured, because the
    symbolic probe it is compared with runs under the same load; never below
    :data:`NS_PER_TRANSITION`."""
    n = max(1 << 12, min(int(transitions), 1 << 20))
    rng = np.random.default_rng(0)
    succ = rng.integers(0, n // 2, n)
    prob = rng.random(n)
    x = rng.random(n // 2)
    choice = np.sort(rng.integers(0, n // 2, n))
    starts = np.arange(0, n // 2, 4)
    t = time.perf_counter()
    cv = np.bincount(choice, weights=prob * x[succ], minlength=n // 2)
    np.maximum.reduceat(cv, starts)
    return max(NS_PER_TRANSITION, (time.perf_counter() - t) * 1e9 / n)


def _explicit(game: ir.Game, objective: str, why: str, options: SolveOptions) -> Result:
    reason = f"{why}, at most {EXPLICIT_STATES:,}: small enough to enumerate"
    log.info("auto: explicit (%s)", reason)
    res = explicit.ENGINE.solve(game, objective, options)
    res.engine = "auto(explicit)"
    res.stats["engine_choice"] = {"build": "explicit", "reach": "explicit",
                                  "prob0": "explicit", "prob1": "explicit",
                                  "iterate": "explicit", "strategy": "explicit",
                                  "reason": reason}
    return res


def _symbolic(pipe: Pipeline, st, reason: str, measured: dict, v, done: int) -> Result:
    log.info("auto: symbolic (%s)", reason)
    res = pipe.finish("auto(symbolic)", st, SymbolicIteration(v=v, done=done))
    res.stats["engine_choice"] = dict(_phases("symbolic"), reason=reason, **measured)
    return res
