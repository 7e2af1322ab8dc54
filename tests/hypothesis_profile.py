"""The Hypothesis settings every property test starts from (docs/robustness.md, "Random
examples").

Property tests are derandomized: each draws the same examples on every run (seeded from
the test itself), with no example database, so that a run, in CI or here, cannot fail on
examples another run did not draw. ``AUVOPT_NLP_RANDOM=1`` turns exploration back on: new
random examples every run (and, for tests whose settings keep the default database,
failures saved in ``.hypothesis/`` and replayed first).

``tests/conftest.py`` loads :data:`PROFILE` as Hypothesis' default, so ``@given`` tests
with no ``@settings``, or with ``@settings`` that do not say ``derandomize``, inherit it;
the profiles of ``tests/robustness/conftest.py`` and ``tests/nlp/test_nlp_properties.py``
take :data:`DERANDOMIZE` explicitly.
"""

from __future__ import annotations

import os

from hypothesis import settings

__all__ = ["DERANDOMIZE", "PROFILE", "RANDOM_VARIABLE", "explore", "load"]

#: the environment variable that turns exploration on (any value but empty or ``0``)
RANDOM_VARIABLE = "AUVOPT_NLP_RANDOM"
#: the name of the suite's default profile
PROFILE = "auvopt"


def explore() -> bool:
    """Whether :data:`RANDOM_VARIABLE` asks for random examples (set, not empty or 0)."""
    return os.environ.get(RANDOM_VARIABLE, "").strip() not in ("", "0")


#: whether property tests are derandomized in this session (the default)
DERANDOMIZE = not explore()


def load() -> None:
    """Register :data:`PROFILE` and load it as Hypothesis' default: derandomized with no
    example database, or (exploring) random with the default database."""
    if DERANDOMIZE:
        settings.register_profile(PROFILE, derandomize=True, database=None)
    else:
        settings.register_profile(PROFILE, derandomize=False)
    settings.load_profile(PROFILE)
