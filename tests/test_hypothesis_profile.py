"""Every property test is derandomized by default (docs/robustness.md, "Random examples"):
the same examples every run; ``AUVOPT_NLP_RANDOM=1`` explores."""

from __future__ import annotations

import importlib
import inspect
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from . import hypothesis_profile

TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent


def _property_tests() -> list[tuple[str, Any]]:
    """``(module:name, function)`` of every ``@given`` test of the suite."""
    out = []
    for path in sorted(TESTS.rglob("test_*.py")):
        if "@given" not in path.read_text(encoding="utf-8"):
            continue
        parts = path.relative_to(REPO).with_suffix("").parts
        for k in range(2, len(parts)):  # the folders' conftest.py (profiles) first
            if (REPO.joinpath(*parts[:k]) / "conftest.py").is_file():
                importlib.import_module(".".join((*parts[:k], "conftest")))
        name = ".".join(parts)
        module = importlib.import_module(name)
        for attr, value in vars(module).items():
            if inspect.isfunction(value) and getattr(value, "is_hypothesis_test", False):
                out.append((f"{name}:{attr}", value))
    return out


def _effective(test: Any) -> settings:
    """The settings a ``@given`` test runs with: its ``@settings``, else the default."""
    own = getattr(test, "_hypothesis_internal_use_settings", None)
    return own if isinstance(own, settings) else settings()


def test_the_property_tests_are_found() -> None:
    names = [n for n, _ in _property_tests()]
    for expected in ("tests.environment.test_zones:", "tests.nlp.test_nlp_properties:",
                     "tests.robustness.test_random_missions_property:",
                     "tests.robustness.test_determinism:"):
        assert any(n.startswith(expected) for n in names), expected


@pytest.mark.skipif(hypothesis_profile.explore(), reason="AUVOPT_NLP_RANDOM is set")
def test_every_property_test_is_derandomized_by_default() -> None:
    loose = [n for n, test in _property_tests() if not _effective(test).derandomize]
    assert not loose, f"property tests that draw new examples every run: {loose}"
    assert settings().derandomize and settings().database is None


@pytest.mark.skipif(hypothesis_profile.explore(), reason="AUVOPT_NLP_RANDOM is set")
def test_a_property_test_draws_the_same_examples_twice() -> None:
    drawn: list[list[float]] = [[], []]
    for into in drawn:
        _drawing(into)()
    assert drawn[0] == drawn[1] and len(set(drawn[0])) > 10


def _drawing(into: list[float]) -> Any:
    """A property test with no ``@settings`` that records what it draws in ``into``."""
    @given(st.floats(-1e3, 1e3))
    def draw(x: float) -> None:
        into.append(x)

    return draw


def _probe(value: str | None) -> str:
    """``derandomize`` of the default and of a robustness profile in a fresh pytest-less
    interpreter with ``AUVOPT_NLP_RANDOM=value`` (None: unset)."""
    env = {k: v for k, v in os.environ.items() if k != hypothesis_profile.RANDOM_VARIABLE}
    if value is not None:
        env[hypothesis_profile.RANDOM_VARIABLE] = value
    code = textwrap.dedent("""
        from hypothesis import settings
        from tests import hypothesis_profile
        hypothesis_profile.load()
        from tests.robustness import conftest
        print(settings.default.derandomize, settings(max_examples=3).derandomize,
              settings.get_profile("robustness.nlp").derandomize)
    """)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=REPO, env=env, timeout=120, check=True)
    return done.stdout.strip()


@pytest.mark.parametrize(("value", "expected"), [(None, "True True True"),
                                                 ("", "True True True"),
                                                 ("0", "True True True"),
                                                 ("1", "False False False")])
def test_the_variable_turns_exploration_on(value: str | None, expected: str) -> None:
    assert _probe(value) == expected
