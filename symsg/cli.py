"""The ``symsg`` command line (the contract: docs/cli.md).

Exit codes: 0 success, 2 bad input or usage (``path:line:col`` with a caret,
no traceback), 3 a limit (time, memory or iterations; the current bounds are
printed when there are any), 1 an internal error (the traceback with
``--debug``), 130 interrupted, 141 stdout closed by its reader. ``--json``
prints exactly one JSON object on stdout, also at exit code 3; logs and
progress go to stderr.

Only this module prints and chooses exit codes; the library raises
(:mod:`symsg.errors`). The whole command runs under the process-wide limits of
:mod:`symsg.limits`.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import random
import sys
import time

from symsg.errors import (InputError, IterationLimit, MemoryLimit, ResourceLimit, SymsgError,
                          TimeLimit)
from symsg.limits import Deadline, Interrupts, MemoryCap

EXAMPLES = {
    "solve": "symsg solve examples/arch/problem.pddl examples/arch/spec.ltlf",
    "info": "symsg info examples/pickplace/problem.pddl --json",
    "export": "symsg export examples/deadlock/problem.pddl --format prism --out /tmp/deadlock",
    "dfa": "symsg dfa examples/arch/spec.ltlf --dot",
    "simulate": "symsg simulate examples/arch/problem.pddl examples/arch/spec.ltlf "
                "--strategy arch.json --human random --runs 1000",
}


class UsageError(InputError):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # exit 2 through our own handler, with the usage line
        raise UsageError(f"{message}\n{self.format_usage().strip()}")


def _fmt(prog_help: str, example: str) -> str:
    return f"{prog_help}\n\nexample:\n  {example}"


def parse_size(text: str) -> int:
    """``4G``, ``500M``, ``80%`` (of the machine's RAM) or bytes -> bytes (positive)."""
    t = str(text).strip().upper()
    try:
        if t.endswith("%"):
            size = float(t[:-1]) / 100 * total_memory()
        else:
            mult = {"K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}
            if t and t[-1] == "B":
                t = t[:-1]
            size = float(t[:-1]) * mult[t[-1]] if t and t[-1] in mult else float(t)
        if not (math.isfinite(size) and size >= 1):
            raise ValueError
        return int(size)
    except (ValueError, OverflowError):
        raise UsageError(f"--max-memory: cannot read '{text}' as a positive size (e.g. 4G, "
                         "500M, 80%)") from None


def _size_arg(text: str) -> str:
    """argparse type of --max-memory: validated now, converted by parse_size where used."""
    try:
        parse_size(text)
    except UsageError as e:
        raise argparse.ArgumentTypeError(e.message.split(": ", 1)[1]) from None
    return text


def _checked(convert, ok, expected: str):
    """An argparse type: ``convert(text)`` if that works and ``ok`` holds, else the
    usage error "<expected>, not '<text>'"."""
    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            value = None
        if value is None or not ok(value):
            raise argparse.ArgumentTypeError(f"{expected}, not '{text}'")
        return value
    return parse


#: counts such as --runs: an integer >= 1
_positive_int = _checked(int, lambda n: n >= 1, "expected a whole number >= 1")
#: --timeout: a positive, finite number of seconds
_seconds_arg = _checked(float, lambda x: math.isfinite(x) and x > 0,
                        "expected a positive number of seconds")
#: --epsilon: in (0, 1), which also refuses nan and inf
_epsilon = _checked(float, lambda x: 0.0 < x < 1.0, "must be a number in (0, 1)")


def peak_rss_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def total_memory() -> int:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 8 * 2**30


def _common(p: argparse.ArgumentParser, spec: bool = True) -> None:
    p.add_argument("problem", metavar="PROBLEM", nargs="?", help="PDDL problem file")
    if spec:
        p.add_argument("spec", metavar="SPEC", nargs="?",
                       help="LTLf task file (default: F(goal) with the problem's :goal)")
    p.add_argument("--domain", metavar="FILE", help="PDDL domain file (default: found next to the problem)")
    p.add_argument("--turns", metavar="MODEL",
                   help="override the turn model: alternate | ratio:R:H | human-stop:P | "
                        "human-budget:K [,first=human] [,pass-when-stuck]")


def _engine_arg(p: argparse.ArgumentParser) -> None:
    from symsg.api import DEFAULT_ENGINE, ENGINES

    p.add_argument("--engine", choices=sorted(ENGINES), default=DEFAULT_ENGINE,
                   help=f"engine (default: {DEFAULT_ENGINE})")


def _verbosity(p: argparse.ArgumentParser) -> None:
    p.add_argument("-q", "--quiet", action="store_true", help="only errors on stderr")
    p.add_argument("-v", "--verbose", action="count", default=0, help="log stages (-vv: debug)")
    p.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")


def build_parser() -> argparse.ArgumentParser:
    top = _Parser(prog="symsg", formatter_class=argparse.RawDescriptionHelpFormatter,
                  description=_fmt("Synthesize robot strategies for human-robot manipulation "
                                   "games (PDDL + LTLf).", EXAMPLES["solve"]))
    from symsg import __version__

    top.add_argument("--version", action="version", version=f"symsg {__version__}")
    sub = top.add_subparsers(dest="command", parser_class=_Parser)

    def add(name, help_):
        return sub.add_parser(name, help=help_, formatter_class=argparse.RawDescriptionHelpFormatter,
                              description=_fmt(help_, EXAMPLES.get(name, "symsg demo")))

    p = add("solve", "Solve a game: optimal value, bounds and the robot's strategy.")
    _common(p)
    _engine_arg(p)
    p.add_argument("--objective", choices=["pmax", "pmin", "rmin", "rmax"],
                   help="what to optimise; default: rmin if the problem has :metric minimize (total-cost), else pmax")
    p.add_argument("--epsilon", type=_epsilon, default=1e-6,
                   help="precision, a number in (0, 1): the printed value is within epsilon "
                        "of the true value, the certified bounds at most 2 epsilon apart "
                        "(relative above 1 for costs; default 1e-6)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--sound", action="store_true",
                      help="certified bounds [lower, upper] (the default; kept for scripts)")
    mode.add_argument("--unsound", action="store_true",
                      help="plain value iteration: faster, but the value is not certified "
                           "(its error can exceed epsilon)")
    p.add_argument("--max-iterations", type=_positive_int, default=1_000_000, metavar="N",
                   help="iteration cap; sound iteration that has not closed its bounds by "
                        "then ends with exit code 3 and the bounds reached (default 1000000)")
    p.add_argument("--strategy", metavar="FILE", help="write the robot's strategy to FILE")
    p.add_argument("--check-strategy", action="store_true",
                   help="also solve the game with the robot fixed to its strategy (sound): "
                        "strategy_value and strategy_bounds in the output")
    p.add_argument("--strategy-format", choices=["json", "dot", "dd"], default="json",
                   help="json: one entry per state where the robot has a choice; dot: a graph "
                        "(small models); dd: the strategy's decision diagram (any size; "
                        "every engine); see docs/strategy-format.md")
    p.add_argument("--max-memory", metavar="SIZE", type=_size_arg,
                   help="memory limit of the whole process, e.g. 8G, 500M or 80%% of the RAM "
                        "(default: no limit)")
    p.add_argument("--timeout", metavar="S", type=_seconds_arg,
                   help="time limit in seconds for the whole command (exit code 3 when hit)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    _verbosity(p)

    p = add("info", "Model statistics (states, choices, transitions, ...), no solving.")
    _common(p)
    _engine_arg(p)
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--timeout", metavar="S", type=_seconds_arg,
                   help="time limit in seconds (exit code 3 when hit)")
    p.add_argument("--max-memory", metavar="SIZE", type=_size_arg,
                   help="memory limit of the whole process, e.g. 8G, 500M or 80%% of the RAM")
    _verbosity(p)

    p = add("demo", "Solve the shipped arch example (paper section II).")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    _verbosity(p)

    p = add("export", "Export the game (product with the task) as PRISM-games explicit files.")
    _common(p)
    p.add_argument("--format", choices=["prism"], default="prism",
                   help="prism: PRISM-games explicit files (.sta .tra .lab .trew .props)")
    p.add_argument("--out", metavar="DIR", required=False,
                   help="output folder (created if missing; the files are listed on stdout)")
    _verbosity(p)

    p = add("dfa", "Print the minimal DFA of an LTLf task.")
    p.add_argument("spec", metavar="SPEC", nargs="?", help="LTLf file")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true",
                   help="print the DFA as one JSON object (states, initial, accepting, atoms, "
                        "transitions)")
    g.add_argument("--dot", action="store_true", help="print the DFA as a Graphviz graph")
    p.add_argument("--stats", action="store_true",
                   help="states and the decomposition into conjuncts, no transitions "
                        "(with --json: one JSON object)")
    _verbosity(p)

    p = add("simulate", "Play the robot's strategy against a human model.")
    _common(p)
    p.add_argument("--strategy", metavar="FILE", required=False, help="strategy file from solve --strategy")
    p.add_argument("--human", choices=["random", "adversarial", "interactive"], default="random",
                   help="the human's behaviour: random (uniform over enabled actions), "
                        "adversarial (the optimal counter-strategy), interactive (you choose); "
                        "default random")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--steps", type=_positive_int, default=200,
                   help="maximum actions per run (default 200)")
    p.add_argument("--runs", type=_positive_int, default=1,
                   help="Monte-Carlo runs (default 1: print the trace)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    _verbosity(p)
    return top


# ---------------------------------------------------------------- helpers

def _setup_logging(args) -> None:
    level = logging.WARNING
    if getattr(args, "quiet", False):
        level = logging.ERROR
    elif getattr(args, "verbose", 0) >= 2:
        level = logging.DEBUG
    elif getattr(args, "verbose", 0) == 1:
        level = logging.INFO
    logging.basicConfig(level=level, stream=sys.stderr, format="symsg: %(message)s")


def _need(args, *names):
    for n in names:
        if getattr(args, n, None) in (None, ""):
            raise UsageError(f"symsg {args.command}: missing {n.upper()}\n"
                             f"example:\n  {EXAMPLES.get(args.command, '')}")


def _load(args):
    import symsg.api as api

    _need(args, "problem")
    problem = api.load(args.problem, getattr(args, "spec", None), args.domain, args.turns)
    return problem


def _print_warnings(game, quiet: bool) -> None:
    if quiet:
        return
    for w in game.warnings:
        print(w.render() if hasattr(w, "render") else f"warning: {w}", file=sys.stderr)


def _num(x):
    if x is None:
        return None
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


# the whole command runs under symsg.limits.Deadline (main); inside a command it is a no-op
_Deadline = Deadline


def _check_strategy_target(args) -> None:
    """Refuse an unwritable --strategy path before solving."""
    if not getattr(args, "strategy", None):
        return
    from symsg.io.strategy_file import check_target

    check_target(args.strategy)


# ---------------------------------------------------------------- commands

def cmd_solve(args, *, demo: bool = False) -> int:
    import symsg.api as api

    t0 = time.perf_counter()
    _check_strategy_target(args)
    if demo:
        prob_path, spec_path = api.demo_paths()
        problem = api.load(prob_path, spec_path)
    else:
        problem = _load(args)
    max_mem = parse_size(args.max_memory) if getattr(args, "max_memory", None) else None
    timeout = getattr(args, "timeout", None)
    engine = getattr(args, "engine", api.DEFAULT_ENGINE)
    with _Deadline(timeout):
        game = problem.build(engine)
        _print_warnings(game, args.quiet)
        res = game.solve(getattr(args, "objective", None), epsilon=getattr(args, "epsilon", 1e-6),
                         sound=not getattr(args, "unsound", False), timeout=timeout,
                         max_memory=max_mem,
                         max_iterations=getattr(args, "max_iterations", 1_000_000),
                         check_strategy=getattr(args, "check_strategy", False))
    strategy_written = None
    if getattr(args, "strategy", None):
        t_write = time.perf_counter()
        game.save_strategy(res, args.strategy, args.strategy_format)
        res.time_s["write"] = time.perf_counter() - t_write
        strategy_written = args.strategy
    total = time.perf_counter() - t0
    out = {
        "value": _num(res.value), "lower": _num(res.lower), "upper": _num(res.upper),
        "objective": res.objective, "engine": res.engine, "certified": res.certified,
        "states": res.stats.get("states"), "choices": res.stats.get("choices"),
        "transitions": res.stats.get("transitions"), "deadlocks": res.stats.get("deadlocks"),
        "product_states": res.stats.get("product_states"),
        "iterations": res.iterations, "time_s": dict(res.time_s, total=total),
        "problem": problem.paths.get("problem"), "domain": problem.paths.get("domain"),
        "spec": problem.paths.get("spec"), "strategy_file": strategy_written,
        "peak_rss_mb": round(peak_rss_mb(), 1),
    }
    for k, v in res.stats.items():
        out.setdefault(k, v)
    if getattr(args, "json", False):
        print(json.dumps(out, default=str))
        return 0
    _print_result(res, out, problem, total, strategy_written)
    return 0


#: why an expected cost is +inf (PRISM's convention, docs/semantics.md "Objectives")
INFINITE_COST = {
    "rmin": "the robot cannot make the task's satisfaction almost sure (probability 1 against "
            "every human), and a play that never satisfies it costs +inf",
    "rmax": "the robot can keep the task unsatisfied with positive probability, and a play "
            "that never satisfies it costs +inf",
}

#: the phases in pipeline order, for the human-readable time line (others follow)
PHASE_ORDER = ("parse", "ground", "build", "reach", "prob0", "prob1")


def _count(n) -> str:
    """A count for people: thousands separators (``1,234,567``); other values unchanged."""
    return f"{n:,}" if isinstance(n, int) and not isinstance(n, bool) else str(n)


def _print_result(res, out: dict, problem, total: float, strategy_written) -> None:
    """The human-readable report of ``symsg solve`` (the JSON one is ``out``)."""
    obj = res.objective
    if res.certified and res.lower != res.upper:
        val = f"{res.value:.6g} in [{res.lower:.6g}, {res.upper:.6g}]"
    else:
        val = f"{res.value:.6g}"
    cert = "certified" if res.certified else \
        "not certified: plain value iteration (--unsound), the error may exceed epsilon"
    print(f"{problem.problem.name}: {obj} = {val}  ({cert})")
    if isinstance(res.value, float) and math.isinf(res.value) and obj in INFINITE_COST:
        print(f"  {obj} is +inf: {INFINITE_COST[obj]}")
    print(f"  game: {_count(out['states'])} states, {_count(out['choices'])} choices, "
          f"{_count(out['transitions'])} transitions, {_count(out['deadlocks'])} deadlocks; "
          f"product: {_count(out['product_states'])} states")
    if tuple(res.stats.get("players") or ()) == ("robot",):
        print("  players: robot only (a single-agent domain: the game is an MDP)")
    phases = {k: v for k, v in res.time_s.items() if isinstance(v, (int, float))}
    ordered = [k for k in PHASE_ORDER if k in phases] + [k for k in phases if k not in PHASE_ORDER]
    times = ", ".join(f"{k} {phases[k]:.3f}s" for k in ordered)
    print(f"  engine: {res.engine}, {_count(res.iterations)} iterations; {times}; "
          f"total {total:.3f}s")
    choice = res.stats.get("engine_choice")
    if isinstance(choice, dict) and choice.get("reason"):
        print(f"  engine choice: {choice['reason']}")
    if strategy_written:
        print(f"  strategy written to {strategy_written}")


def _task_size(aut) -> str:
    """``a DFA of N states``, or the parts of a composed task (never their product)."""
    if not aut.parts:
        return f"a DFA of {_count(aut.num_states)} states"
    sizes = " x ".join(_count(p.num_states) for p in aut.parts)
    return f"{len(aut.parts)} composed DFAs of {sizes} states"


def cmd_info(args) -> int:
    problem = _load(args)
    max_mem = parse_size(args.max_memory) if args.max_memory else None
    with _Deadline(args.timeout):
        game = problem.build(args.engine)
        _print_warnings(game, args.quiet)
        stats = game.stats(timeout=args.timeout, max_memory=max_mem)
    ir = game.ir
    enc = []
    for v in ir.variables:
        enc.append({"name": v.name, "kind": v.kind, "values": v.size,
                    "bits": max(0, math.ceil(math.log2(v.size))) if v.size > 1 else 0,
                    "atoms": [a for a in v.atoms if a] if v.kind == "group" else None})
    out = dict(stats)
    out.update({"engine": args.engine, "variables": enc, "actions": len(ir.actions),
                "automaton_states": ir.automaton.num_states,
                "groups": [e["name"] for e in enc if e["kind"] == "group"],
                "grounding": {k: v for k, v in ir.info.items() if k != "warnings"}})
    if args.json:
        print(json.dumps(out, default=str))
        return 0
    print(f"{problem.problem.name}: {_count(stats.get('states'))} states, "
          f"{_count(stats.get('choices'))} choices, {_count(stats.get('transitions'))} transitions, "
          f"{_count(stats.get('deadlocks'))} deadlocks")
    print(f"  product with the task ({_task_size(ir.automaton)}): "
          f"{_count(stats.get('product_states'))} states")
    if tuple(ir.players) == ("robot",):
        print("  players: robot only (a single-agent domain: the game is an MDP)")
    print(f"  {_count(len(ir.actions))} ground actions; {len(enc)} variables, "
          f"{sum(e['bits'] for e in enc)} bits:")
    for e in enc:
        print(f"    {e['name']:<24} {e['kind']:<8} {e['values']:>4} values {e['bits']:>3} bits")
    return 0


def cmd_export(args) -> int:
    _need(args, "out")
    out = args.out
    if os.path.exists(out) and not os.path.isdir(out):
        raise UsageError(f"--out {out}: is a file; give a folder (it is created if missing)")
    problem = _load(args)
    game = problem.build("explicit")
    _print_warnings(game, args.quiet)
    from symsg.io.prism import export_prism

    try:
        files = export_prism(game.ir, out)
    except OSError as e:
        raise InputError(f"cannot write the PRISM files to {out}: {e.strerror or e}") from None
    if not args.quiet:
        for f in (files or {}).values():
            print(f)
    return 0


def cmd_dfa(args) -> int:
    _need(args, "spec")
    from symsg.logic.dfa import ltlf_to_dfa
    from symsg.logic.dfa_export import dfa_to_dot, dfa_to_json
    from symsg.logic.spec import read_spec

    spec = read_spec(args.spec)
    if args.stats:
        from symsg.logic.dfa_export import dfa_stats

        if args.dot:
            raise UsageError("--stats prints no graph: use it without --dot")
        st = dfa_stats(spec.formula)
        if args.json:
            print(json.dumps(st))
            return 0
        whole = (f"{st['states']} states, {st['transitions']} transitions"
                 if st["states"] is not None else "not built (too large)")
        when = ("all accept" if st["acceptance"] is None else st["acceptance"])
        print(f"{args.spec}: {len(st['conjuncts'])} part(s) over {len(st['atoms'])} atoms, "
              f"accepted when {when}; "
              f"the game uses {'their composition' if st['task'] == 'composed' else 'one minimal DFA'} "
              f"(product of the parts' DFAs <= {st['product_bound']} states)")
        for i, c in enumerate(st["conjuncts"], 1):
            print(f"  part {i}: {c['states']} states, {c['transitions']} transitions, "
                  f"{c['accepting']} accepting: {c['formula']}")
        print(f"  minimal DFA of the whole task: {whole}")
        return 0
    dfa = ltlf_to_dfa(spec.formula)
    if args.dot:
        sys.stdout.write(dfa_to_dot(dfa))
    elif args.json:
        print(json.dumps(dfa_to_json(dfa)))
    else:
        d = dfa_to_json(dfa)
        print(f"{args.spec}: {d['states']} states, initial {d['initial']}, "
              f"accepting {d['accepting']}, atoms {', '.join(d['atoms'])}")
        for t in d["transitions"]:
            print(f"  {t['from']} -> {t['to']}: {t['guard']}")
    return 0


def cmd_simulate(args) -> int:
    from symsg import simulate as simmod

    problem = _load(args)
    game = problem.build("explicit")
    _print_warnings(game, args.quiet)
    ir = game.ir
    rng = random.Random(args.seed)
    robot = game.load_strategy(args.strategy) if args.strategy else None
    if robot is None and args.human != "adversarial":
        raise UsageError("symsg simulate: --strategy FILE is needed (write one with "
                         "symsg solve ... --strategy FILE)")
    if args.human == "adversarial":
        res = game.solve(None)
        human = simmod.strategy_human(res.counter_strategy, rng)
        if robot is None:
            robot = res.strategy
    elif args.human == "interactive":
        human = simmod.interactive_human(ir, sys.stdin, sys.stdout, simmod.render_state)
    else:
        human = simmod.random_human(rng)
    if args.runs <= 1:
        run = simmod.simulate_run(ir, robot, human, rng, args.steps)
        if args.json:
            print(json.dumps({"accepted": run.accepted, "deadlocked": run.deadlocked,
                              "steps": [s.__dict__ for s in run.steps]}))
            return 0
        for i, s in enumerate(run.steps, 1):
            extra = f"  [{s.note}]" if s.note else ""
            print(f"{i:>4}. {s.player:<5} {s.action}  (p={s.outcome_prob:.4g})  "
                  f"{'; '.join(s.changes) or 'no change'}  q={s.q}{extra}")
        verdict = "task satisfied" if run.accepted else (
            "deadlock" if run.deadlocked else f"not satisfied within {args.steps} steps")
        print(f"outcome: {verdict}")
        return 0
    wins = sum(simmod.simulate_run(ir, robot, human, rng, args.steps).accepted
               for _ in range(args.runs))
    lo, hi = simmod.wilson(wins, args.runs)
    out = {"runs": args.runs, "accepted": wins, "estimate": wins / args.runs,
           "ci95": [lo, hi], "human": args.human, "steps": args.steps}
    if args.json:
        print(json.dumps(out))
    else:
        article = "an" if args.human[0] in "aeiou" else "a"
        print(f"{_count(wins)}/{_count(args.runs)} runs satisfied the task: "
              f"{wins / args.runs:.4f} (95% CI [{lo:.4f}, {hi:.4f}]) against {article} "
              f"{args.human} human")
    return 0


COMMANDS = {"solve": cmd_solve, "info": cmd_info, "export": cmd_export, "dfa": cmd_dfa,
            "simulate": cmd_simulate}


def _import_dd() -> None:
    """Import dd before the limits are set, without networkx (:mod:`symsg.deps`)."""
    from symsg.deps import import_dd

    try:
        import_dd("dd.autoref")
        import_dd("dd.cudd")
    except ImportError:
        pass                              # reported where symsg.dd needs it


def _preload(args) -> None:
    """Import what a command needs before the memory cap (their mappings are not the run's)."""
    if args.command in ("solve", "info", "demo"):
        import importlib

        import symsg.api as api

        for name in ("numpy", "unicodedata", "symsg.frontend.pddl_parser", "symsg.frontend.pddl_check",
                     "symsg.logic.spec", "symsg.logic.dfa", "symsg.model.from_pddl",
                     "symsg.io.strategy_file"):
            importlib.import_module(name)
        api.get_engine(getattr(args, "engine", api.DEFAULT_ENGINE))


def _limit_report(e: ResourceLimit, phase: str | None, want_json: bool) -> None:
    kind = ("memory" if isinstance(e, MemoryLimit) else "time" if isinstance(e, TimeLimit)
            else "iterations" if isinstance(e, IterationLimit) else None)
    phase = (e.partial or {}).get("phase") or phase     # where the engine says it stopped
    where = f" (during {phase})" if phase and "during" not in e.message else ""
    print(f"symsg: resource limit{f' ({kind} limit)' if kind else ''}: {e.message}{where}",
          file=sys.stderr)
    partial = {k: _num(v) for k, v in (e.partial or {}).items() if k != "phase"}
    if partial:
        print("symsg: partial result: " + json.dumps(partial, default=str), file=sys.stderr)
    if want_json:
        print(json.dumps({"status": "resource-limit", "error": "resource-limit", "limit": kind,
                          "message": e.message, "phase": phase, **partial}, default=str))


def _run(argv: list[str], state: dict) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    state["json"] = bool(getattr(args, "json", False))
    _setup_logging(args)
    from symsg import progress

    mode = progress.mode_for(quiet=getattr(args, "quiet", False),
                             verbose=getattr(args, "verbose", 0),
                             long_running=args.command in ("solve", "info", "demo", "export"))
    state["progress"] = tracker = progress.attach(mode)
    try:
        timeout = getattr(args, "timeout", None)
        max_mem = parse_size(args.max_memory) if getattr(args, "max_memory", None) else None
        state["max_memory"] = max_mem
        if args.command != "dfa":
            _import_dd()
        if max_mem:
            _preload(args)
        with Interrupts(), Deadline(timeout), MemoryCap(max_mem):
            if args.command == "demo":
                return cmd_solve(args, demo=True)
            return COMMANDS[args.command](args)
    finally:
        progress.detach(tracker)


def main(argv: list[str] | None = None) -> int:
    """The ``symsg`` command: returns the exit code (docs/cli.md, "Exit codes")."""
    argv = sys.argv[1:] if argv is None else argv
    state: dict = {}
    try:
        try:
            code = _handled(argv, state)
        finally:
            sys.stdout.flush()
        return code
    except BrokenPipeError:
        # the reader went away (symsg ... | head): no traceback, and no second error when
        # Python flushes stdout at exit (the recipe of Python's signal module documentation)
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError, AttributeError):
            pass
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:
        print("symsg: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


EXIT_INTERRUPTED = 130     # 128 + SIGINT, as a shell reports a process stopped by Ctrl-C
EXIT_BROKEN_PIPE = 141     # 128 + SIGPIPE, as for any command whose reader stopped reading


def _handled(argv: list[str], state: dict) -> int:
    debug = "--debug" in argv

    def limit(e: ResourceLimit) -> int:
        tracker = state.get("progress")
        if not e.partial and tracker is not None:
            # the backstop alarm stopped a phase between two of the engine's own checks:
            # the bounds it reported last are still the current ones
            fields = getattr(tracker, "fields", None) or {}
            e.partial = {k: fields[k] for k in ("lower", "upper", "iterations")
                         if fields.get(k) is not None}
        _limit_report(e, getattr(tracker, "phase", None), state.get("json", "--json" in argv))
        return 3

    try:
        return _run(argv, state)
    except SystemExit as e:  # --help / --version
        return int(e.code or 0)
    except InputError as e:
        print(e.render(), file=sys.stderr)
        return 2
    except ResourceLimit as e:
        return limit(e)
    except MemoryError:
        cap = state.get("max_memory")
        code = limit(MemoryLimit((f"memory limit of {cap / 2**20:.0f} MiB reached" if cap else
                                  "out of memory") + " (an allocation failed)"))
        if not cap:
            print("symsg: try the symbolic engine, or --max-memory", file=sys.stderr)
        return code
    except ImportError as e:
        cap = state.get("max_memory")
        if cap and "map" in str(e):          # a shared library loaded under the cap
            return limit(MemoryLimit(f"memory limit of {cap / 2**20:.0f} MiB reached (a "
                                     "library could not be loaded)"))
        return _internal(e, debug)
    except SystemError as e:
        cap = state.get("max_memory")
        if cap:   # a C extension whose allocation failed under the cap without MemoryError
            return limit(MemoryLimit(f"memory limit of {cap / 2**20:.0f} MiB reached (an "
                                     f"extension failed: {e})"))
        return _internal(e, debug)
    except (KeyboardInterrupt, BrokenPipeError):
        raise
    except SymsgError as e:
        print(e.render(), file=sys.stderr)
        return 1
    except Exception as e:
        return _internal(e, debug)


def _internal(e: Exception, debug: bool) -> int:
    """An internal error: say so, the traceback only on request; exit code 1."""
    if debug:
        import traceback

        traceback.print_exception(e)
    else:
        print(f"symsg: internal error: {type(e).__name__}: {e} (run with --debug for the "
              "traceback)", file=sys.stderr)
    return 1
