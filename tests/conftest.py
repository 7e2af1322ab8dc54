"""Fixtures shared by the test folders (a folder's own ones are in its ``conftest.py``).

Shared data without fixtures (missions, hand-built vehicles) is in ``problems.py``.
"""

from __future__ import annotations

import os
from collections.abc import Callable

import pytest

from auvopt.vehicle import Vehicle

from . import hypothesis_profile
from .problems import bundled

# Property tests draw the same examples every run unless AUVOPT_NLP_RANDOM=1
# (tests/hypothesis_profile.py, docs/robustness.md)
hypothesis_profile.load()

# No test compiles an NLP to C unless it asks to (tests/nlp/test_compiled.py): hundreds of
# structures would each cost a compile of seconds
os.environ.setdefault("AUVOPT_COMPILE", "off")


@pytest.fixture(scope="session")
def vehicle() -> Callable[..., Vehicle]:
    """``vehicle("remus", hotel_power=5.0)``: a bundled vehicle, optionally modified."""

    def make(name: str, **options: float) -> Vehicle:
        v = bundled(name)
        return v.with_options(**options) if options else v

    return make
