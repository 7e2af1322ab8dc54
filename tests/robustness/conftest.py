"""Shared setup of the robustness tests (docs/robustness.md).

Hypothesis profiles
-------------------
Two profiles, chosen with the environment variable ``HYPOTHESIS_PROFILE``:

``default`` (variable unset or ``default``)
    Keeps the whole ``tests/robustness`` directory within a few minutes on a 2-core
    machine: 200 random missions per planner-kind test for the baseline, 30 for the NLP
    (grid 10-25) and 15 for each of the NLP's other back ends (fatrop, sqp-osqp), which
    are slower per mission and are also checked by the targeted tests of ``tests/nlp``.
``nightly``
    Many more examples (``HYPOTHESIS_PROFILE=nightly pytest tests/robustness``).

Both are derandomized (the same examples every run) unless ``AUVOPT_NLP_RANDOM=1``
(``tests/hypothesis_profile.py``).

The profiles are registered here under the names ``robustness-<profile>.<role>`` (role
``baseline``, ``nlp`` or ``nlp-other``) and the selected ones again as ``robustness.<role>``; the
property tests take their settings from :func:`hypothesis.settings.get_profile`. They
are *not* loaded as Hypothesis' global default, so that the other test directories keep
their own settings when the whole suite runs in one session.

Mission counter
---------------
Every random mission that a property test runs is recorded in :data:`MISSIONS` (through
the session fixture ``missions_ran``); the totals, by planner and outcome, are printed in
the terminal summary.
"""

from __future__ import annotations

import os
from collections import Counter

import pytest
from hypothesis import HealthCheck, settings

from ..hypothesis_profile import DERANDOMIZE

PROFILE_VARIABLE = "HYPOTHESIS_PROFILE"

#: examples per property test, by profile and role
EXAMPLES: dict[str, dict[str, int]] = {
    "default": {"baseline": 200, "nlp": 30, "nlp-other": 15},
    "nightly": {"baseline": 5000, "nlp": 600, "nlp-other": 600},
}

_COMMON = settings(
    deadline=None,        # NLP solves vary in time; a deadline would only be noise
    database=None,        # no .hypothesis directory in the repository
    derandomize=DERANDOMIZE,  # the same examples every run, unless AUVOPT_NLP_RANDOM=1
    print_blob=True,      # a failure prints the blob that reproduces it
    suppress_health_check=(HealthCheck.too_slow, HealthCheck.data_too_large,
                           HealthCheck.filter_too_much),
)

for _profile, _roles in EXAMPLES.items():
    for _role, _n in _roles.items():
        settings.register_profile(f"robustness-{_profile}.{_role}", parent=_COMMON,
                                  max_examples=_n)


def selected_profile() -> str:
    """The profile named by ``HYPOTHESIS_PROFILE`` (``default`` when unset)."""
    name = os.environ.get(PROFILE_VARIABLE, "") or "default"
    if name not in EXAMPLES:
        raise pytest.UsageError(
            f"{PROFILE_VARIABLE}={name!r}: unknown profile; known: {sorted(EXAMPLES)}")
    return name


ACTIVE = selected_profile()
for _role in EXAMPLES[ACTIVE]:
    settings.register_profile(f"robustness.{_role}",
                              settings.get_profile(f"robustness-{ACTIVE}.{_role}"))


class MissionCounter:
    """Counts of random missions run, keyed ``(planner, outcome)``."""

    def __init__(self) -> None:
        self.counts: Counter[tuple[str, str]] = Counter()
        self.notes: Counter[str] = Counter()

    def record(self, planner: str, outcome: str) -> None:
        """One mission run by ``planner`` (``baseline``/``nlp``) with ``outcome``."""
        self.counts[(planner, outcome)] += 1

    def note(self, what: str) -> None:
        """Count an observation that is not a failure (e.g. NLP energy above baseline)."""
        self.notes[what] += 1

    def total(self, planner: str) -> int:
        """Missions run by ``planner``."""
        return sum(n for (p, _), n in self.counts.items() if p == planner)

    def lines(self) -> list[str]:
        """The summary printed at the end of the session."""
        out = [f"hypothesis profile: {ACTIVE}"]
        for planner in sorted({p for p, _ in self.counts}):
            parts = ", ".join(f"{o}: {n}" for (p, o), n in sorted(self.counts.items())
                              if p == planner)
            out.append(f"{planner}: {self.total(planner)} random missions ({parts})")
        out += [f"note: {what}: {n}" for what, n in sorted(self.notes.items())]
        return out


MISSIONS = MissionCounter()


@pytest.fixture(scope="session")
def missions_ran() -> MissionCounter:
    """The session's :class:`MissionCounter`."""
    return MISSIONS


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """Print how many random missions ran, by planner and outcome."""
    if not MISSIONS.counts:
        return
    terminalreporter.section("robustness: random missions")
    for line in MISSIONS.lines():
        terminalreporter.write_line(line)
