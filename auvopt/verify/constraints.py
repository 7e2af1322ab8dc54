"""Every :class:`~auvopt.constraints.Constraint` at the verifier's samples
(``docs/constraints.md``; notation of :mod:`auvopt.verify.checks`).

The samples are those of the seabed and zone checks (every waypoint, every attitude knot
time inside a timed segment, the interior points ``t0 + dt k/(n+1)``; positions on the
ground chords), plus every one of the constraint's ``breakpoints`` inside the span. A
sample fails when a column of the constraint's numeric ``clearance`` is below
``-tolerance``; the violation is named after the constraint (its ``label``), one per
segment (the worst sample).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from auvopt.constraints.base import Constraint, clearance_matrix
from auvopt.trajectory import Trajectory
from auvopt.verify.core import FloatArray, IntArray, Violation, flag, worst_per_segment

__all__ = ["check_constraints"]


def _with_breakpoints(c: Constraint, traj: Trajectory, t: FloatArray, p: FloatArray,
                      seg: IntArray) -> tuple[FloatArray, FloatArray, IntArray]:
    """The samples plus the constraint's breakpoints inside the trajectory's span."""
    times = traj.times
    tb = np.asarray(c.breakpoints, dtype=float).ravel()
    tb = tb[(tb >= times[0]) & (tb <= times[-1])]
    if tb.size == 0:
        return t, p, seg
    sb = np.clip(np.searchsorted(times, tb, side="right") - 1, 0, len(times) - 2)
    return (np.concatenate([t, tb]), np.concatenate([p, traj.positions(tb)]),
            np.concatenate([seg, sb]))


def check_constraints(constraints: Sequence[Constraint], traj: Trajectory, t: FloatArray,
                      p: FloatArray, seg: IntArray) -> list[Violation]:
    """One violation per constraint and segment where its clearance is below
    ``-tolerance`` (value: the smallest clearance column; bound 0)."""
    out: list[Violation] = []
    for c in constraints:
        tc, pc, sc = _with_breakpoints(c, traj, t, p, seg)
        values = clearance_matrix(c, pc, tc)
        worst = np.min(values, axis=1) if values.shape[1] else np.full(len(tc), math.inf)
        bad = ~(worst >= -c.tolerance)
        if not np.any(bad):
            continue
        keep = worst_per_segment(np.nan_to_num(-worst, nan=math.inf), bad, sc)
        out += flag(c.label, keep, worst, 0.0, tc, _detail(c, worst, pc, tc, sc))
    return out


def _detail(c: Constraint, worst: FloatArray, p: FloatArray, t: FloatArray, seg: IntArray
            ) -> Callable[[int], str]:
    """The detail text of a violation of ``c`` at sample ``i``."""

    def where(i: int) -> str:
        return (f"constraint {c.label!r}: clearance {worst[i]:.9g} < 0 at ({p[i, 0]:.9g}, "
                f"{p[i, 1]:.9g}, {p[i, 2]:.9g}) m, t = {t[i]:.9g} s in segment {seg[i]}")

    return where
