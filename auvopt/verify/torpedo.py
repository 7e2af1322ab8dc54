"""The torpedo kind's checks and power (notation of :mod:`auvopt.verify.checks`): speed
between its minimum and maximum, path angle, attitude along the velocity, pitch rate and
jumps, the turn radius; its record is in :mod:`auvopt.verify.kinds`."""

from __future__ import annotations

import numpy as np

from auvopt.trajectory import Trajectory
from auvopt.vehicle import TorpedoParams, Vehicle
from auvopt.verify.core import (
    FloatArray,
    Segments,
    Tolerances,
    Violation,
    flag,
    segment_of,
)
from auvopt.verify.motion import (
    check_heading,
    check_pitch_align,
    check_rate,
    jump_allowed,
    path_angle,
    speed_max,
)

__all__ = ["check_attitude", "check_motion", "check_turn_radius", "segment_power"]


def check_motion(vehicle: Vehicle, model: TorpedoParams, seg: Segments,
                 att: FloatArray | None, tol: Tolerances) -> list[Violation]:
    """Torpedo: ``min_speed <= |v| <= max_speed``, ``|gamma| <= max_pitch``, attitude aligned.

    ``min_speed`` (when it is > 0) applies to every timed segment, holds included: a
    vehicle with a minimum speed cannot hold position. ``gamma`` is the flight-path angle;
    the pitch and yaw at mid-segment must follow the velocity.
    """
    out = speed_max("max_speed", seg, seg.dist, seg.speed, vehicle.max_speed, tol)
    if model.min_speed > 0.0:
        slow = seg.timed & (seg.dist < model.min_speed * seg.dt * (1 - tol.speed_rtol) - seg.eps)
        out += flag("min_speed", slow, seg.speed, model.min_speed, seg.t0, seg.where)
    gamma = np.abs(path_angle(seg))
    out += flag("max_pitch", seg.moving & (gamma > model.max_pitch + tol.angle), gamma,
                model.max_pitch, seg.t0, lambda i: f"path angle, {seg.where(i)}")
    if att is not None:
        out += check_pitch_align(seg, att, tol) + check_heading(seg, att, tol)
    return out


def segment_power(model: TorpedoParams, seg: Segments, tol: Tolerances) -> FloatArray:
    """Propulsion power of every segment [W]: ``k_surge |v|^3``."""
    out: FloatArray = model.k_surge * seg.speed**3
    return out


def check_attitude(model: TorpedoParams, traj: Trajectory, tol: Tolerances,
                   allowed_pitch_jumps: FloatArray) -> list[Violation]:
    """Pitch rate, pitch jumps and ``|theta| <= max_pitch`` at the attitude knots.

    A jump is two knots with the same time, a violation above ``angle``; the jumps at the
    ``allowed_pitch_jumps`` times are permitted.
    """
    k = np.asarray(traj.attitude_knots, dtype=float)
    kt, pitch = k[:, 0], k[:, 2]
    jump = np.diff(kt) == 0.0
    out = check_rate("max_pitch_rate", kt, pitch, model.max_pitch_rate, tol)
    dpitch = np.abs(np.diff(pitch))
    bad = jump & (dpitch > tol.angle) & ~jump_allowed(kt[:-1], allowed_pitch_jumps, tol)
    out += flag("pitch_jump", bad, dpitch, tol.angle, kt[:-1],
                lambda i: f"pitch jumps at attitude knots {i}-{i + 1}")
    out += flag("max_pitch", np.abs(pitch) > model.max_pitch + tol.angle, np.abs(pitch),
                model.max_pitch, kt, lambda i: f"attitude knot {i}")
    return out


def check_turn_radius(model: TorpedoParams, traj: Trajectory, seg: Segments, tol: Tolerances
                      ) -> list[Violation]:
    """With ``min_turn_radius = R > 0`` (none otherwise): ``|r| <= |v| / R`` everywhere, so a
    vehicle with a turn radius cannot turn on the spot (``v = 0`` forces ``r = 0``).
    ``v`` is the speed through the water (``seg`` water-relative with a current): a
    drifting torpedo cannot turn either.

    Checked on every elementary interval between consecutive distinct waypoint and knot
    times (constant ``r`` and ``v`` there): ``|r| L <= |v| L (1 + rate_rtol) / R + angle``.
    """
    if not model.min_turn_radius > 0:
        return []
    times = traj.times
    k = np.asarray(traj.attitude_knots, dtype=float)
    kt, yaw = k[:, 0], k[:, 1]
    if len(kt) < 2:
        return []  # a constant attitude never turns
    inner = kt[(kt > traj.start_time) & (kt < traj.end_time)]
    bp = np.unique(np.concatenate([times, inner]))
    length, mid = np.diff(bp), 0.5 * (bp[:-1] + bp[1:])
    ki = np.searchsorted(kt, mid, side="right") - 1
    inside = (ki >= 0) & (ki <= len(kt) - 2)
    kc = np.clip(ki, 0, len(kt) - 2)
    dkt, dyaw = np.diff(kt), np.abs(np.diff(yaw))
    # an interval strictly between breakpoints lies inside one knot interval with dt > 0
    rate = np.where(inside, dyaw[kc] / np.where(dkt[kc] > 0.0, dkt[kc], 1.0), 0.0)
    j = segment_of(times, mid)
    speed = seg.speed[j]
    limit = speed / model.min_turn_radius
    bad = rate * length > limit * length * (1 + tol.rate_rtol) + tol.angle
    return flag("min_turn_radius", bad, rate, limit, bp[:-1],
                lambda i: f"turn radius {speed[i] / max(rate[i], 1e-300):.6g} m "
                           f"< {model.min_turn_radius:.6g} m, {bp[i]:.9g} s to {bp[i + 1]:.9g} s")
