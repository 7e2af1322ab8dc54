"""Checks of the mission and the path: finite numbers, boundary conditions, the start
attitude, depth, the re-simulated interpolation (notation of :mod:`auvopt.verify.checks`)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify.core import (
    FloatArray,
    Segments,
    Tolerances,
    Violation,
    flag,
    segment_of,
    worst_per_segment,
    wrap,
)
from auvopt.waypoint import Waypoint

__all__ = [
    "check_depth",
    "check_initial_attitude",
    "check_mission",
    "check_position_jumps",
    "check_resimulation",
    "check_waypoints_finite",
    "knots_usable",
    "sample_times",
]


def knots_usable(traj: Trajectory) -> list[Violation]:
    """Shape, finiteness and time order of ``attitude_knots``; empty list when usable."""
    k = np.asarray(traj.attitude_knots)
    if k.ndim != 2 or k.shape[1] != 3 or k.shape[0] < 1:
        return [Violation("attitude_knots", math.nan, math.nan, traj.start_time,
                          f"attitude_knots must have shape (K >= 1, 3), got {k.shape}")]
    bad_rows = np.flatnonzero(~np.all(np.isfinite(k.astype(float)), axis=1))
    out = [Violation("finite", math.nan, math.nan, traj.start_time,
                     f"attitude knot {i} is not finite: {k[i].tolist()}") for i in bad_rows]
    if not out:
        back = np.flatnonzero(np.diff(k[:, 0]) < 0.0)
        out = [Violation("time_order", float(k[i + 1, 0]), float(k[i, 0]), float(k[i, 0]),
                         f"attitude knot {i + 1} is earlier than knot {i}") for i in back]
    return out


def check_waypoints_finite(traj: Trajectory) -> list[Violation]:
    """Waypoint times (None becomes nan) and positions finite, times non-decreasing."""
    times, points = traj.times, traj.points
    bad = ~(np.isfinite(times) & np.all(np.isfinite(points), axis=1))
    out = flag("finite", bad, math.nan, math.nan, times,
               lambda i: f"waypoint {i} has a non-finite time or coordinate")
    if not out:
        back = np.diff(times) < 0.0
        out = flag("time_order", back, times[1:], times[:-1], times[:-1],
                   lambda i: f"waypoint {i + 1} is earlier than waypoint {i}")
    return out


def _allowance(w: Waypoint, tol: Tolerances) -> float:
    """Position tolerance at ``w``: ``position * max(1, max |coordinate|)`` [m]."""
    return tol.position * max(1.0, abs(w.x), abs(w.y), abs(w.z))


def _position_error(p: FloatArray, w: Waypoint) -> float:
    """Infinity-norm error of the position ``p`` against ``w`` [m]."""
    return float(np.max(np.abs(np.asarray(p, dtype=float) - np.array(w.position))))


def _time_ok(t: float, ref: float, tol: Tolerances) -> bool:
    return abs(t - ref) <= tol.time * max(1.0, abs(ref))


def _check_end_times(traj: Trajectory, mission: Sequence[Waypoint], tol: Tolerances
                     ) -> list[Violation]:
    """``t_start == mission[0].t`` and ``t_end == mission[-1].t`` where those are given."""
    out = []
    for name, what, t, ref in (("start_time", "starts", traj.start_time, mission[0].t),
                               ("end_time", "ends", traj.end_time, mission[-1].t)):
        if ref is not None and not _time_ok(t, ref, tol):
            out.append(Violation(name, t, ref, t,
                                 f"trajectory {what} at {t:.9g} s, mission says {ref:.9g} s"))
    return out


def _match_free(traj: Trajectory, w: Waypoint, lo: int, t_hi: float, tol: Tolerances
                ) -> tuple[int | None, float]:
    """First trajectory waypoint index ``>= lo`` (time ``<= t_hi``) at ``w``'s position.

    Returns the index (None when there is none) and the matched, else smallest, error [m].
    """
    times, points = traj.times, traj.points
    cand = np.arange(lo, len(times))
    cand = cand[times[cand] <= t_hi + tol.time * max(1.0, abs(t_hi))]
    if cand.size == 0:
        return None, math.inf
    errs = np.max(np.abs(points[cand] - np.array(w.position)), axis=1)
    hits = np.flatnonzero(errs <= _allowance(w, tol))
    if hits.size == 0:
        return None, float(errs.min())
    return int(cand[hits[0]]), float(errs[hits[0]])


def check_mission(traj: Trajectory, mission: Sequence[Waypoint], tol: Tolerances
                   ) -> tuple[list[Violation], float]:
    """The trajectory visits every mission waypoint in order.

    ``mission[0]`` must be the first trajectory waypoint and ``mission[-1]`` the last;
    a timed intermediate waypoint must be at ``positions(t)``; a free-time one
    (``t=None``) at some trajectory waypoint after the previous match and no later than
    the next timed mission waypoint. Position test as in ``_allowance``.
    """
    out = _check_end_times(traj, mission, tol)
    times, points = traj.times, traj.points
    errors: list[float] = []
    cursor, slack = 0, tol.time * max(1.0, abs(traj.end_time))
    last = len(mission) - 1
    for j, w in enumerate(mission):
        if j in (0, last):
            k = 0 if j == 0 else len(times) - 1
            t_at, err = float(times[k]), _position_error(points[k], w)
        elif w.t is None:
            t_hi = next((m.t for m in mission[j + 1:] if m.t is not None), traj.end_time)
            match, err = _match_free(traj, w, cursor, t_hi, tol)
            errors.append(err)
            if match is None:
                out.append(Violation("waypoint_missed", err, _allowance(w, tol),
                                     float(times[cursor]), f"free-time mission waypoint {j} "
                                     f"{w.position} is at no trajectory waypoint in order"))
            else:
                cursor = match
            continue
        elif not traj.start_time - slack <= w.t <= traj.end_time + slack:
            out.append(Violation("waypoint_time", w.t, traj.end_time, w.t,
                                 f"mission waypoint {j} time outside the trajectory span "
                                 f"[{traj.start_time:.9g}, {traj.end_time:.9g}] s"))
            continue
        else:
            t_at, err = w.t, _position_error(traj.positions(w.t)[0], w)
            cursor = max(cursor, int(np.searchsorted(times, w.t, side="left")))
        errors.append(err)
        if err > _allowance(w, tol):
            out.append(Violation("waypoint", err, _allowance(w, tol), t_at,
                                 f"mission waypoint {j} {w.position} missed by {err:.3g} m"))
    return out, max(errors, default=0.0)


def _check_given_attitude(vehicle: Vehicle, traj: Trajectory, given: tuple[float, float],
                          tol: Tolerances) -> list[Violation]:
    """The start yaw (wrapped difference) within ``heading_align`` of the given one, and
    for a torpedo the start pitch within ``angle``."""
    yaw0, pitch0 = traj.attitude(traj.start_time)[0]
    out = []
    err = abs(float(wrap(np.array(yaw0 - given[0]))))
    if err > tol.heading_align:
        out.append(Violation("initial_yaw", err, tol.heading_align, traj.start_time,
                             f"start yaw {yaw0:.9g} rad, the given start yaw is "
                             f"{given[0]:.9g} rad"))
    if vehicle.model.pitch_state and abs(pitch0 - given[1]) > tol.angle:
        out.append(Violation("initial_pitch", abs(float(pitch0 - given[1])), tol.angle,
                             traj.start_time, f"start pitch {pitch0:.9g} rad, the given "
                             f"start pitch is {given[1]:.9g} rad"))
    return out


def check_initial_attitude(vehicle: Vehicle, traj: Trajectory, mission: Sequence[Waypoint],
                            tol: Tolerances, given: tuple[float, float] | None = None
                            ) -> list[Violation]:
    """At the start the vehicle points at its first destination, pitch 0 (``docs/models.md``,
    Conventions), or it has the ``given`` (yaw, pitch) [rad] (a re-plan from the vehicle's
    state, ``docs/replanning.md``).

    The first destination is the first mission waypoint farther than the position
    tolerance from the start horizontally (none: any yaw); a waypoint before it that moves
    by less than the tolerance but not zero may be the one the planner pointed at, so the
    yaw may point at any of those. Yaw within ``heading_align`` (wrapped); pitch
    ``|theta(t_start)| <= angle`` for the torpedo only (hover has no pitch model, the
    glider's path angle is a control).
    """
    if given is not None:
        return _check_given_attitude(vehicle, traj, given, tol)
    x0, y0 = mission[0].x, mission[0].y
    candidates: list[Waypoint] = []
    for w in mission[1:]:
        d = math.hypot(w.x - x0, w.y - y0)
        if d > 0.0:
            candidates.append(w)
        if d > _allowance(w, tol):
            break
    else:
        candidates = []  # nothing beyond the tolerance: any yaw
    yaw0, pitch0 = traj.attitude(traj.start_time)[0]
    out = []
    if candidates:
        errs = [abs(float(wrap(np.array(yaw0 - math.atan2(w.y - y0, w.x - x0)))))
                for w in candidates]
        err, want = min(errs), math.atan2(candidates[-1].y - y0, candidates[-1].x - x0)
        if err > tol.heading_align:
            out.append(Violation("initial_yaw", err, tol.heading_align, traj.start_time,
                                 f"start yaw {yaw0:.9g} rad, the first destination is at "
                                 f"{want:.9g} rad"))
    if vehicle.model.pitch_state and abs(pitch0) > tol.angle:
        out.append(Violation("initial_pitch", abs(float(pitch0)), tol.angle, traj.start_time,
                             "a torpedo starts at pitch 0"))
    return out


def sample_times(times: FloatArray, knot_times: FloatArray, n: int
                  ) -> tuple[FloatArray, FloatArray, NDArray[np.intp]]:
    """All sample times, plus the interior samples and their segment indices.

    Returns ``(all_times, interior, seg_of_interior)``: every waypoint time, every knot
    time inside the span and ``n`` equally spaced interior points per segment with
    ``dt > 0`` (``t0 + dt*k/(n+1)``, ``k = 1..n``).
    """
    dt = np.diff(times)
    seg = np.repeat(np.flatnonzero(dt > 0.0), n)
    frac = np.tile(np.arange(1, n + 1) / (n + 1.0), int(np.count_nonzero(dt > 0.0)))
    interior = times[seg] + dt[seg] * frac
    kt = knot_times[(knot_times >= times[0]) & (knot_times <= times[-1])]
    return np.unique(np.concatenate([times, kt, interior])), interior, seg


def check_depth(vehicle: Vehicle, traj: Trajectory, samples: FloatArray, tol: Tolerances
                 ) -> list[Violation]:
    """``-depth <= z(t) <= max_depth + depth`` at every sample; the worst per segment."""
    z = traj.positions(samples)[:, 2]
    seg = segment_of(traj.times, samples)
    out = []
    for name, excess, bound in (("min_depth", -z, 0.0),
                                ("max_depth", z - vehicle.max_depth, vehicle.max_depth)):
        keep = worst_per_segment(excess, excess > tol.depth, seg)
        out += flag(name, keep, z, bound, samples,
                    lambda i: f"depth z = {z[i]:.9g} m in segment {seg[i]}")
    return out


def check_resimulation(traj: Trajectory, seg: Segments, interior: FloatArray,
                        seg_of: NDArray[np.intp], tol: Tolerances) -> list[Violation]:
    """``positions(t)`` and ``velocities(t)`` agree with the waypoints.

    Positions at the interior samples against ``p_i + (t - t_i) * v_i`` within the
    segment's ``eps``; velocities at the mid times of timed segments against ``dp/dt``
    within ``speed_rtol * max(1, |v|)``.
    """
    points = traj.points
    expect = points[seg_of] + (interior - seg.t0[seg_of])[:, None] * seg.vel[seg_of]
    err = np.max(np.abs(traj.positions(interior) - expect), axis=1)
    out = flag("positions", err > seg.eps[seg_of], err, seg.eps[seg_of], interior,
               lambda i: f"Trajectory.positions disagrees with the waypoints in segment "
                          f"{seg_of[i]}")
    timed = np.flatnonzero(seg.timed)
    verr = np.max(np.abs(traj.velocities(seg.mid[timed]) - seg.vel[timed]), axis=1)
    vallow = tol.speed_rtol * np.maximum(1.0, seg.speed[timed])
    out += flag("velocities", verr > vallow, verr, vallow, seg.mid[timed],
                lambda i: f"Trajectory.velocities disagrees with the waypoints in "
                           f"segment {timed[i]}")
    return out


def check_position_jumps(seg: Segments) -> list[Violation]:
    """Two waypoints at the same time must be at the same place (within ``eps``)."""
    jump = np.max(np.abs(seg.dp), axis=1)
    return flag("position_jump", ~seg.timed & (jump > seg.eps), jump, seg.eps, seg.t0,
                lambda i: f"waypoints {i} and {i + 1} share a time but not a position")
