"""The library pipeline: files -> :class:`Problem` -> :class:`Game` -> :class:`Result`.

The whole pipeline in one place (parse, check, ground, build, solve), each
stage logged with its size and time::

    import symsg
    problem = symsg.load("examples/arch/problem.pddl", "examples/arch/spec.ltlf")
    game = problem.build(engine="symbolic")
    result = game.solve("pmax")            # certified: result.bounds contains the value
    print(result.value, result.bounds)
    result.strategy.action(state, q)

The domain file is the one given, else found beside the problem
(:func:`find_domain`, docs/domain-files.md), never elsewhere.
"""

from __future__ import annotations

import importlib
import logging
import os
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

from symsg.errors import InputError, IterationLimit, Note, Span, did_you_mean
from symsg.model import ir
from symsg.model.solution import (DEFAULT_MAX_ITERATIONS, Engine, Limits, Result, SolveOptions,
                                  check_objective)
from symsg.progress import report
from symsg.resources import examples_dir

log = logging.getLogger(__name__)

class LazyEngine:
    """A registered engine whose package is imported on first use, so that ``import
    symsg`` and the command line's start-up stay cheap (numpy, CUDD). It has the
    :class:`~symsg.model.solution.Engine` protocol; :meth:`load` is the engine itself."""

    def __init__(self, name: str, module: str):
        self.name = name
        self.module = module

    def load(self) -> Engine:
        """The engine object ``ENGINE`` of the package (imported now if it is not yet)."""
        return importlib.import_module(self.module).ENGINE

    def solve(self, game: ir.Game, objective: str, options: SolveOptions) -> Result:
        return self.load().solve(game, objective, options)

    def model_stats(self, game: ir.Game, limits: Limits) -> dict:
        return self.load().model_stats(game, limits)


#: the engines of ``--engine``, by name (the contract: symsg.model.solution.Engine)
ENGINES: dict[str, LazyEngine] = {name: LazyEngine(name, module) for name, module in (
    ("symbolic", "symsg.symbolic"),
    ("explicit", "symsg.explicit"),
    ("hybrid", "symsg.hybrid"),
    ("auto", "symsg.auto"),
)}
DEFAULT_ENGINE = "auto"


def get_engine(name: str) -> Engine:
    """The engine registered as ``name``, its package imported; an InputError naming the
    registered ones if there is none."""
    if name not in ENGINES:
        raise InputError(f"unknown engine '{name}': expected one of {', '.join(ENGINES)}")
    return ENGINES[name].load()


_DEFINE = re.compile(r"\(\s*define\s*\(\s*(domain|problem)\s+([^\s()]+)", re.IGNORECASE)
_DOMAIN_REF = re.compile(r"\(\s*:domain\s+([^\s()]+)", re.IGNORECASE)


def _uncommented(text: str) -> str:
    """``text`` with its ``;`` comments blanked out (same length, so offsets still hold)."""
    return re.sub(r";[^\n]*", lambda m: " " * len(m.group()), text)


def _declarations(path: Path) -> list[tuple[str, str]]:
    """The ``(define (domain|problem NAME)`` headers of a PDDL file, by a cheap scan (no parse)."""
    try:
        text = path.read_text(encoding="utf-8-sig", errors="replace")
    except OSError:
        return []
    return [(m.group(1).lower(), m.group(2).lower()) for m in _DEFINE.finditer(_uncommented(text))]


def _describe(declared: list[tuple[str, str]]) -> str:
    if not declared:
        return "no (define ...) in it"
    return ", ".join(f"domain '{n}'" if kind == "domain" else f"problem '{n}'" for kind, n in declared)


def _domain_ref(prob) -> Span | None:
    """The span of the name in the problem's ``(:domain NAME)``."""
    if not prob.source or not prob.path:
        return None
    m = _DOMAIN_REF.search(_uncommented(prob.source))
    if m is None:
        return None
    from symsg.frontend.source import LineIndex

    return LineIndex(prob.source).span(prob.path, m.start(1), m.end(1))


def find_domain(problem_path: Path, prob) -> Path:
    """The domain file of a problem found without ``--domain`` (docs/domain-files.md).

    ``domain.pddl`` in the problem's folder if it is there; else the one ``.pddl``
    file of that folder that defines the problem's domain. None or several is an
    InputError at the problem's ``(:domain ...)`` naming the files seen. Nothing
    outside the problem's folder is ever read.
    """
    folder = problem_path.parent
    name = prob.domain_name
    default = folder / "domain.pddl"
    if default.is_file() and default.resolve() != problem_path.resolve():
        return default
    seen, matches, names = [], [], []
    for cand in sorted(folder.glob("*.pddl")):
        if not cand.is_file() or cand.resolve() == problem_path.resolve():
            continue
        declared = _declarations(cand)
        names += [n for kind, n in declared if kind == "domain"]
        if ("domain", name) in declared:
            matches.append(cand)
        seen.append(f"{cand.name} ({_describe(declared)})")
    if len(matches) == 1:
        return matches[0]
    where = str(folder) if str(folder) not in ("", ".") else "the current folder"
    if matches:
        msg = (f"{len(matches)} files beside the problem define its domain '{name}' "
               f"({', '.join(m.name for m in matches)}): which one is meant is not clear")
    else:
        msg = f"no file beside the problem defines its domain '{name}'"
    err = InputError(msg, _domain_ref(prob), source=prob.source)
    err.notes.append(Note("note", f"looked in {where}: no domain.pddl; "
                                  + (f"seen: {'; '.join(seen)}" if seen else "no other .pddl file")))
    close = did_you_mean(name, names) if not matches else None
    if close:
        err.with_help(f"did you mean '{close}'? (a domain file beside the problem defines it)")
    raise err.with_help("give the domain file with --domain FILE")


@dataclass
class Problem:
    """A parsed and checked problem: PDDL domain and problem, and the task (LTLf spec or goal)."""

    domain: object              # symsg.frontend.pddl_ast.Domain
    problem: object             # symsg.frontend.pddl_ast.Problem
    spec: object | None         # symsg.logic.spec.Spec
    paths: dict = field(default_factory=dict)
    turns: object | None = None  # symsg.frontend.pddl_ast.Turns overriding the problem's
    time_s: dict = field(default_factory=dict)

    def build(self, engine: str = DEFAULT_ENGINE) -> "Game":
        """Ground the problem into the engine-neutral game IR, to be solved by ``engine``."""
        from symsg.model.from_pddl import build_game

        get_engine(engine)  # fail early on an unknown engine
        t = time.perf_counter()
        report("ground")
        game = build_game(self.domain, self.problem, self.spec, self.turns)
        dt = time.perf_counter() - t
        log.info("grounded: %d variables, %d ground actions in %.3f s",
                 len(game.variables), len(game.actions), dt)
        return Game(game, engine, dict(self.time_s, ground=dt), metric=self.problem.metric,
                    source=getattr(self.problem, "source", None), task=self.task())

    def task(self) -> dict:
        """What a strategy file records it was computed for (besides the game's fingerprint)."""
        from symsg.logic.printer import to_text

        t = self.turns or self.problem.turns
        turns = None
        if t is not None:
            turns = " ".join([t.kind, *map(str, t.params), f"first={t.first}"]
                             + (["pass-when-stuck"] if t.pass_when_stuck else []))
        return {"problem": self.problem.name, "domain": self.domain.name,
                "spec": to_text(self.spec.formula) if self.spec is not None else "F(goal)",
                "turns": turns}


@dataclass
class Game:
    """A grounded game (IR) bound to an engine."""

    ir: ir.Game
    engine: str = DEFAULT_ENGINE
    time_s: dict = field(default_factory=dict)
    metric: object | None = None     # the problem's :metric (pddl_ast.Metric), for checks
    source: str | None = None        # the problem file's text, for diagnostics
    task: dict = field(default_factory=dict)   # Problem.task(), recorded in strategy files

    @property
    def warnings(self) -> list:
        return list(self.ir.info.get("warnings", []))

    def stats(self, *, timeout: float | None = None, max_memory: int | None = None) -> dict:
        """Model statistics without solving: states, choices, transitions, deadlocks, ..."""
        stats = get_engine(self.engine).model_stats(self.ir, Limits(timeout, max_memory))
        stats.setdefault("time_s", {}).update(self.time_s)
        return stats

    def solve(self, objective: str | None = None, *, epsilon: float = 1e-6, sound: bool = True,
              timeout: float | None = None, max_memory: int | None = None,
              max_iterations: int = DEFAULT_MAX_ITERATIONS,
              check_strategy: bool = False) -> Result:
        """Solve for the initial state; ``objective`` defaults to the problem's (pmax or rmin).

        Sound by default: the result's ``[lower, upper]`` is proven to contain the value,
        ``upper - lower <= 2 epsilon`` (relative above 1 for costs), so ``value``, their
        midpoint, is within epsilon of the true value. When sound iteration
        does not get there within ``max_iterations``, :class:`~symsg.errors.IterationLimit`
        carries the bounds reached. ``sound=False`` is plain value iteration, whose
        result is not certified (``lower``/``upper`` None).
        """
        obj = check_objective(objective or self.ir.default_objective or "pmax")
        options = SolveOptions(epsilon=epsilon, sound=sound, timeout=timeout,
                               max_memory=max_memory, max_iterations=max_iterations,
                               check_strategy=check_strategy)
        self._check_against_metric(obj)
        res = get_engine(self.engine).solve(self.ir, obj, options)
        res.stats.setdefault("players", list(self.ir.players))
        for k, v in self.time_s.items():
            res.time_s.setdefault(k, v)
        if sound and not res.certified:
            raise IterationLimit(
                f"sound iteration did not bring the bounds within 2 epsilon (epsilon = "
                f"{epsilon:g}) in {res.iterations} iterations (--max-iterations "
                f"{max_iterations})",
                partial={"phase": "iterate", "iterations": res.iterations,
                         "lower": res.iterates.get("lower")})
        return res

    def save_strategy(self, result: Result, path: str | os.PathLike, format: str = "json") -> None:
        """Write ``result.strategy`` to ``path`` (docs/strategy-format.md): "json" (the states
        where the robot has a real choice), "dot" (a picture), or "dd" (any size; symbolic and
        hybrid engines). The file is replaced only once it is complete."""
        from symsg.io.strategy_file import write_strategy

        report("write")
        value = result.value
        if value != value or value in (float("inf"), float("-inf")):
            value = str(value)
        write_strategy(self.ir, result.strategy, path, format, objective=result.objective,
                       value=value, task=self.task, state_values=result.values)

    def load_strategy(self, path: str | os.PathLike):
        """A strategy saved by :meth:`save_strategy` (json or dd), with ``action(state, q)``;
        an InputError if it was computed for another problem, task or turn model."""
        from symsg.io.strategy_file import load_strategy

        return load_strategy(self.ir, str(path), self.task)

    def initial_state(self) -> tuple[tuple[int, ...], int]:
        """The initial product state ``(state, q)`` to query a strategy with."""
        from symsg.model.semantics import initial_product

        return initial_product(self.ir)

    def _check_against_metric(self, obj: str) -> None:
        """An objective that contradicts the problem's :metric is an input error."""
        m = self.metric
        if m is None:
            if obj in ("rmin", "rmax") and not any(a.cost for a in self.ir.actions):
                raise InputError(f"objective {obj} needs action costs, but no action of this "
                                 "problem has a cost").with_help(
                    "add (increase (total-cost) k) to the actions' effects and "
                    "(:metric minimize (total-cost)) to the problem")
            return
        if (m.direction == "minimize" and obj == "rmax") or (m.direction == "maximize" and obj == "rmin"):
            raise InputError(f"objective {obj} contradicts the problem's metric "
                             f"'{m.direction} ({m.function})'", m.span, source=self.source).with_help(
                f"use --objective {'rmin' if m.direction == 'minimize' else 'rmax'}, or a "
                "probability objective (pmax/pmin)")


def load(problem: str | os.PathLike, spec: str | os.PathLike | None = None,
         domain: str | os.PathLike | None = None, turns=None) -> Problem:
    """Read and check a PDDL problem (and its domain) and an optional LTLf spec file.

    ``turns`` is a :class:`symsg.frontend.pddl_ast.Turns` or a ``--turns`` string
    (``alternate``, ``ratio:R:H``, ``human-stop:P``, ``human-budget:K``, ...).
    """
    times: dict[str, float] = {}
    t = time.perf_counter()
    report("parse")
    ppath = Path(problem)
    if ppath.is_dir():
        raise InputError(f"{ppath} is a directory; give the problem file")
    if not ppath.is_file():
        raise InputError(f"no such problem file: {ppath}")
    from symsg.frontend import pddl_parser

    prob, inline = pddl_parser.read_task(str(ppath))      # the domain may be in the same file
    if domain is not None:
        dpath = Path(domain)
        if dpath.is_dir():
            raise InputError(f"the domain file {dpath} is a folder")
        if not dpath.is_file():
            raise InputError(f"no such domain file: {dpath}")
        dom = _read_domain_of(dpath, prob)
    elif inline is not None:
        dpath, dom = ppath, inline
        if dom.name != prob.domain_name:
            raise InputError(f"{ppath} defines domain '{dom.name}', but its problem is of domain "
                             f"'{prob.domain_name}'")
    else:
        dpath = find_domain(ppath, prob)
        dom = _read_domain_of(dpath, prob)
    sp = None
    if spec is not None:
        from symsg.logic.spec import read_spec

        spath = Path(spec)
        if not spath.exists():
            raise InputError(f"no such spec file: {spath}")
        sp = read_spec(str(spath))
    if isinstance(turns, str):
        turns = pddl_parser.parse_turns_option(turns)
    times["parse"] = time.perf_counter() - t
    log.info("parsed %s (%d actions), %s (%d objects) in %.3f s", dpath, len(dom.actions), ppath,
             len(prob.objects), times["parse"])
    paths = {"problem": str(ppath), "domain": str(dpath), "spec": str(spec) if spec else None}
    return Problem(dom, prob, sp, paths, turns, times)


def _read_domain_of(dpath: Path, prob):
    """Parse ``dpath`` and check that it defines the problem's domain (else say what it defines)."""
    from symsg.frontend import pddl_parser

    try:
        empty = not _uncommented(dpath.read_text(encoding="utf-8-sig", errors="replace")).strip()
    except OSError as e:
        raise InputError(f"cannot read the domain file {dpath}: {e.strerror or e}") from None
    if empty:
        raise InputError(f"the domain file {dpath} is empty", _domain_ref(prob),
                         source=prob.source).with_help(
            f"it should hold (define (domain {prob.domain_name}) ...), or give another file "
            "with --domain FILE")
    dom = pddl_parser.read_domain(str(dpath))
    if dom.name != prob.domain_name:
        err = InputError(f"this problem is of domain '{prob.domain_name}', but {dpath} defines "
                         f"domain '{dom.name}'", _domain_ref(prob), source=prob.source)
        if did_you_mean(prob.domain_name, [dom.name]):
            err.with_help(f"did you mean '{dom.name}'?")
        raise err.with_help("correct the problem's (:domain ...), or give the domain file "
                            "with --domain FILE")
    return dom


def demo_paths() -> tuple[Path, Path]:
    """The shipped arch example (docs/semantics.md 5.4): problem and spec."""
    d = examples_dir() / "arch"
    return d / "problem.pddl", d / "spec.ltlf"
