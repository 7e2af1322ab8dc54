"""The attitude follows the motion: on a moving segment, yaw and pitch stay between the
courses of that segment and of the segments it meets (notation of
:mod:`auvopt.verify.checks`; ``docs/models.md`` §6).

Every segment ``i`` has a *reference* direction: its course (yaw ``atan2(v_y, v_x)`` when
it moves horizontally; path angle ``atan2(v_z, |v_h|)`` when it moves) with ``v`` the
velocity through the water, or, on a segment that does not move (a hold, where the kind
turns in place), the reported attitude at its mid time. The first segment's previous
reference is the attitude at the start (pinned by the ``initial_yaw`` check); the last
one has no next neighbour. On the first half of a moving segment, ``t0 <= t <= t_mid``,
the attitude must lie in ``[min(ref_{i-1}, ref_i), max(ref_{i-1}, ref_i)]``; on the second
half in the same interval of ``ref_i`` and ``ref_{i+1}``, widened by ``heading_align``:
the attitude turns monotonically from one chord's course towards the next and never
swings past them. Past the last segment the path is taken to go on turning as it turned
into it, ``ref_{n} = 2 ref_{n-1} - ref_{n-2}`` (a chord of a smooth curve ends at the
curve's tangent, half a chord's turn past the chord's own course). The neighbours are the nearest
timed segments (an untimed one, a jump, is skipped).

Yaws are compared unwrapped against the segment's own reference, anchored at the
reported yaw of its mid time (``psi(t_mid) + wrap(course - psi(t_mid))``); a neighbour's
reference is taken the short way round from it (``wrap(ref_j - ref_i)``), so a heading
that turns the long way between two chords swings outside their range. Because the
attitude is piecewise linear, its farthest excursion on a half-segment is at a knot or an
end: the check samples every knot inside the segment,
both ends (the end as the limit from inside, ``t1 - 1e-9 dt``), the mid time and the
``samples_per_segment`` interior points, so it is exact, not only dense.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify.core import (
    BoolArray,
    FloatArray,
    IntArray,
    Segments,
    Tolerances,
    Violation,
    flag,
    worst_per_segment,
    wrap,
)
from auvopt.verify.motion import path_angle

__all__ = ["check_course", "course_samples"]

_INSIDE = 1e-9  # an end sample sits this fraction of the segment inside it


def course_samples(seg: Segments, knot_t: FloatArray, n: int) -> tuple[FloatArray, IntArray]:
    """Sample times on the timed segments and the segment of each: both ends (the end
    just inside), the mid time, ``n`` interior points and every knot strictly inside."""
    timed = np.flatnonzero(seg.timed)
    t0, dt = seg.t0[timed], seg.dt[timed]
    frac = np.concatenate([[0.0, 1.0 - _INSIDE, 0.5], np.arange(1, n + 1) / (n + 1)])
    times = (t0[:, None] + dt[:, None] * frac[None, :]).ravel()
    which = np.repeat(timed, len(frac))
    inner = knot_t[(knot_t > seg.t0[0]) & (knot_t < seg.t1[-1])]
    k_seg = np.clip(np.searchsorted(seg.t0, inner, side="right") - 1, 0, len(seg.t0) - 1)
    keep = seg.timed[k_seg] & (inner > seg.t0[k_seg]) & (inner < seg.t1[k_seg])
    return np.concatenate([times, inner[keep]]), np.concatenate([which, k_seg[keep]])


def _neighbours(seg: Segments) -> tuple[IntArray, IntArray]:
    """Index of the previous and next timed segment of every segment (-1: none)."""
    n = len(seg.dt)
    idx = np.where(seg.timed, np.arange(n), -1)
    prev = np.concatenate([[-1], np.maximum.accumulate(idx)[:-1]])
    nxt_src = np.where(seg.timed, np.arange(n), n)
    nxt = np.concatenate([np.minimum.accumulate(nxt_src[::-1])[::-1][1:], [n]])
    return prev, np.where(nxt == n, -1, nxt)


def _references(direction: FloatArray, moves: BoolArray, at_mid: FloatArray,
                wrapped: bool) -> FloatArray:
    """Each segment's reference: its direction where it moves (anchored at the reported
    angle at mid time when ``wrapped``), else the reported angle at its mid time."""
    snapped = at_mid + wrap(direction - at_mid) if wrapped else direction
    out: FloatArray = np.where(moves, snapped, at_mid)
    return out


@dataclass(frozen=True)
class _Angles:
    """One angle of the reported attitude (unwrapped) at the start, at every segment's
    mid time and at the samples ``t`` (segment ``seg`` each)."""

    start: float
    at_mid: FloatArray
    t: FloatArray
    seg: IntArray
    value: FloatArray


def _check_angle(name: str, what: str, seg: Segments, angle: _Angles, direction: FloatArray,
                 moves: BoolArray, wrapped: bool, tol: Tolerances) -> list[Violation]:
    """One angle (yaw or pitch) against the references of each moving segment; offsets
    are taken from the segment's own reference (the short way round for a yaw)."""
    ref = _references(direction, moves, angle.at_mid, wrapped)
    prev, nxt = _neighbours(seg)

    def offset(other: FloatArray) -> FloatArray:
        d = other - ref
        return wrap(d) if wrapped else d

    to_prev = offset(np.where(prev >= 0, ref[np.maximum(prev, 0)], angle.start))
    # past the last segment the path is taken to go on turning as it turned into it
    to_next = np.where(nxt >= 0, offset(ref[np.maximum(nxt, 0)]), -to_prev)
    use = moves[angle.seg]
    t, i, value = angle.t[use], angle.seg[use], angle.value[use]
    other = np.where(t <= seg.mid[i], to_prev[i], to_next[i])
    rel = value - ref[i]
    lo, hi = ref[i] + np.minimum(other, 0.0), ref[i] + np.maximum(other, 0.0)
    excess = np.maximum(rel - np.maximum(other, 0.0), np.minimum(other, 0.0) - rel)
    bad = excess > tol.heading_align
    if not np.any(bad):
        return []
    bad = worst_per_segment(excess, bad, i)
    return flag(name, bad, value, np.where(value > hi, hi, lo), t,
                lambda j: f"{what} {value[j]:.9g} rad at {t[j]:.9g} s lies outside "
                          f"[{lo[j]:.9g}, {hi[j]:.9g}] rad, the courses of segment {i[j]} "
                          f"({seg.t0[i[j]]:.9g} s to {seg.t1[i[j]]:.9g} s) and of the "
                          f"segment it meets there")


def check_course(vehicle: Vehicle, traj: Trajectory, seg: Segments, tol: Tolerances,
                 samples_per_segment: int) -> list[Violation]:
    """``yaw_course`` (every kind, horizontally moving segments) and ``pitch_course``
    (torpedo and glider, moving segments): the attitude between the courses of the
    segment and of its neighbours, ``heading_align`` slack (module docstring). ``seg``
    is water-relative in a current."""
    if len(seg.dt) == 0 or not np.any(seg.timed):
        return []
    t, which = course_samples(seg, np.asarray(traj.attitude_knots, dtype=float)[:, 0],
                              samples_per_segment)
    # the attitude once at every time the check needs (unwrapped, later value at a jump)
    at = traj.attitude(np.concatenate([seg.t0[:1], seg.mid, t]), wrap=False)
    n = len(seg.mid)

    def angle(column: int) -> _Angles:
        return _Angles(float(at[0, column]), at[1:n + 1, column], t, which, at[n + 1:, column])

    course = np.arctan2(seg.vel[:, 1], seg.vel[:, 0])
    out = _check_angle("yaw_course", "yaw", seg, angle(0), course, seg.moving_h, True, tol)
    if not vehicle.model.independent_heave:  # heave moves it vertically: no pitch
        out += _check_angle("pitch_course", "pitch", seg, angle(1), path_angle(seg),
                            seg.moving, False, tol)
    return out
