"""The shared test harness: hypothesis profiles and the shipped examples.

Hypothesis profiles, chosen by the ``HYPOTHESIS_PROFILE`` environment variable:

* ``ci`` (the default): the number of examples that keeps the default tier
  (``pytest -q``) within a few minutes on a small machine;
* ``dev``: few examples, for a quick loop while editing;
* ``thorough``: many more examples, for a run before a release or after a
  change to an engine (``HYPOTHESIS_PROFILE=thorough pytest -q``).

Every profile lifts hypothesis' deadline and three health checks: one example
solves a game with an engine, whose first call also pays for imports and
caches, so its time says nothing about a bug (``too_slow``); a random game is
many draws (``data_too_large``); and tests that enumerate strategies keep only
the games small enough to enumerate (``filter_too_much``). A test keeps a
``@settings`` of its own only when it needs one, and says why.

Imports: pytest puts ``tests/`` and ``benchmarks/`` on ``sys.path``
(``pythonpath`` in pyproject.toml), so tests import the helper modules
(``games``, ``reference_models``) and the benchmark scripts they check
(``generate``, ``scaling``, ``run``, ``plot``) by name. Never the root: symsg
is imported as installed, with its package data (``symsg.examples``).
"""

from __future__ import annotations

import functools
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

import symsg

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

_RELAXED = dict(deadline=None, suppress_health_check=[
    HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])
PROFILES = {"ci": 30, "dev": 10, "thorough": 1000}      # name -> examples per property
for _name, _examples in PROFILES.items():
    settings.register_profile(_name, max_examples=_examples, **_RELAXED)


def pytest_configure(config):
    """Load the profile ``HYPOTHESIS_PROFILE`` names, before any test is collected."""
    profile = os.environ.get("HYPOTHESIS_PROFILE", "ci")
    if profile not in PROFILES:
        raise pytest.UsageError(f"HYPOTHESIS_PROFILE={profile!r}: expected one of "
                                f"{', '.join(PROFILES)}")
    settings.load_profile(profile)


class Examples:
    """The shipped examples (examples/NAME), each loaded and built once per test run.

    ``problem(name, spec)`` is :func:`symsg.load`'s result, ``game(name, spec)``
    the IR game it builds; ``spec=None`` loads the problem's own goal."""

    root = EXAMPLES

    def folder(self, name: str) -> Path:
        folder = EXAMPLES / name
        if not (folder / "problem.pddl").is_file():
            raise FileNotFoundError(f"no shipped example {name!r} under {EXAMPLES}")
        return folder

    @functools.cache
    def problem(self, name: str, spec: str | None = "spec.ltlf"):
        folder = self.folder(name)
        return symsg.load(folder / "problem.pddl", None if spec is None else folder / spec)

    @functools.cache
    def game(self, name: str, spec: str | None = "spec.ltlf"):
        return self.problem(name, spec).build().ir


@pytest.fixture(scope="session")
def examples() -> Examples:
    """The shipped examples, loaded and built once per test run (:class:`Examples`)."""
    return Examples()
