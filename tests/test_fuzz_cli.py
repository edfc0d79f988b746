"""Mutated example files through the command line: never exit code 1, never a traceback.

A seeded mutator edits the shipped examples (deletes, duplicates, inserts PDDL and LTLf
tokens, odd bytes, truncates) and runs ``symsg info`` / ``solve`` / ``dfa`` in-process on
the result; random command lines (options with odd values) run on a copy of arch. Whatever the input, the outcome is 0, 2 (a diagnostic) or 3 (a limit). The
default tier runs a few dozen cases; ``-m slow`` runs many more.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from symsg import cli

ROOT = Path(__file__).resolve().parent.parent
EX = ROOT / "examples"
CASES = [("arch", "spec.ltlf"), ("deadlock", "spec.ltlf"), ("tictactoe", "spec-humanwin.ltlf")]

TOKENS = ["(", ")", "((", "))", " ", "\n", "?x", "?b", ":effect", ":precondition", ":parameters",
          ":agent", "and", "or", "not", "when", "forall", "exists", "probabilistic", "0.5", "1.8",
          "-1", "1/0", "1e-1", "- robot", "- block", "(and)", "(not (not", "F", "G", "X", "U", "!",
          "&", "|", "->", "<->", "last", "true", "false", ":=", ";", "#", "\t", "\r", "\x00", "\ufeff",
          "é", "\u2028", "(increase (total-cost) 1)", ":turns", "(ratio 0 1)", "(human-stop 2)",
          ":metric maximize (total-cost)", "(define (domain x))", "(:domain zz)", "(at red l9)"]


def mutate(text: str, rng: random.Random) -> str:
    for _ in range(rng.randint(1, 3)):
        if not text:
            return rng.choice(TOKENS)
        i = rng.randrange(len(text))
        j = min(len(text), i + rng.randint(1, 12))
        op = rng.randrange(6)
        if op == 0:
            text = text[:i] + text[j:]                            # delete a few characters
        elif op == 1:
            text = text[:i] + rng.choice(TOKENS) + text[i:]        # insert a token
        elif op == 2:
            text = text[:i] + rng.choice(TOKENS) + text[j:]        # replace a span
        elif op == 3:
            text = text[:i] + text[i:j] * rng.randint(2, 4) + text[j:]   # repeat a span
        elif op == 4:
            text = text[:i]                                       # truncate
        else:
            lines = text.splitlines(keepends=True)
            k = rng.randrange(len(lines))
            lines.insert(rng.randrange(len(lines) + 1), lines[k])  # duplicate a line
            text = "".join(lines)
    return text


def run_case(seed: int, tmp_path: Path, capsys) -> tuple[int, str]:
    rng = random.Random(seed)
    name, spec = CASES[seed % len(CASES)]
    folder = tmp_path / f"case{seed}"
    folder.mkdir()
    files = {"domain.pddl": (EX / name / "domain.pddl").read_text(encoding="utf-8"),
             "problem.pddl": (EX / name / "problem.pddl").read_text(encoding="utf-8"),
             "spec.ltlf": (EX / name / spec).read_text(encoding="utf-8")}
    victim = rng.choice(sorted(files))
    files[victim] = mutate(files[victim], rng)
    for fname, text in files.items():
        (folder / fname).write_bytes(text.encode("utf-8", errors="surrogatepass"))
    prob, sp = str(folder / "problem.pddl"), str(folder / "spec.ltlf")
    command = rng.choice([
        ["info", prob, sp, "--engine", "explicit", "--timeout", "30"],
        ["solve", prob, sp, "--timeout", "30", "--json"],
        ["dfa", sp, "--json"],
    ] if victim == "spec.ltlf" else [
        ["info", prob, sp, "--engine", "explicit", "--timeout", "30"],
        ["solve", prob, "--timeout", "30", "-q"],
    ])
    capsys.readouterr()
    code = cli.main(command)
    err = capsys.readouterr().err
    return code, f"seed {seed}, {victim} of {name}, {' '.join(command[:1])}: exit {code}\n{err}"


def check(seed, tmp_path, capsys):
    code, report = run_case(seed, tmp_path, capsys)
    assert code in (0, 2, 3), report
    assert "Traceback" not in report and "internal error" not in report, report
    assert "Exception ignored" not in report, report


def seeds(default: int, slow: int):
    """``default`` seeds for the default tier, then ``slow`` more marked slow."""
    return [*range(default),
            *(pytest.param(s, marks=pytest.mark.slow) for s in range(default, default + slow))]


@pytest.mark.parametrize("seed", seeds(40, 2960))
def test_mutated_examples_never_crash(seed, tmp_path, capsys):
    check(seed, tmp_path, capsys)


FLAGS = ["--engine", "--objective", "--epsilon", "--timeout", "--max-memory", "--strategy",
         "--strategy-format", "--turns", "--domain", "--runs", "--steps", "--seed", "--human",
         "--out", "--format", "--max-iterations", "--json", "--dot", "-q", "-v", "--unsound"]
VALUES = ["", "0", "-1", "nan", "inf", "1e309", "abc", "0.5", "3", "explicit", "auto", "pmax",
          "rmin", "dd", "json", "ratio:0:1", "ratio:2:1", "human-stop:2", "human-budget:-1",
          "alternate,first=nobody", "/nonexistent/x", "\x00", "é"]


def random_command(seed, tmp_path, capsys):
    """Random options and values on a copy of arch (files written by the command, such as
    --strategy or --out targets, land in the test's own folder or nowhere)."""
    import shutil

    rng = random.Random(1000 + seed)
    arch = tmp_path / "arch"
    shutil.copytree(EX / "arch", arch)
    values = VALUES + [str(tmp_path), str(arch / "domain.pddl"), str(arch / "spec.ltlf"),
                       str(tmp_path / "out"), str(arch / "problem.pddl")]
    argv = [rng.choice(["solve", "info", "export", "dfa", "simulate", "demo", "nope"])]
    if rng.random() < 0.8:
        argv.append(str(arch / "problem.pddl"))
    if rng.random() < 0.5:
        argv.append(str(arch / "spec.ltlf"))
    for _ in range(rng.randint(0, 4)):
        argv += [rng.choice(FLAGS), rng.choice(values)]
    if argv[0] in ("solve", "info"):
        argv += ["--timeout", "30"]
    code = cli.main(argv)
    err = capsys.readouterr().err
    assert code in (0, 2, 3), (argv, err)
    assert "Traceback" not in err and "internal error" not in err, (argv, err)


@pytest.mark.parametrize("seed", seeds(30, 570))
def test_random_command_lines_never_crash(seed, tmp_path, capsys):
    random_command(seed, tmp_path, capsys)
