"""Checks of the motion against each kind's limits: speeds, heading and pitch alignment,
the glider's steady glide, attitude rates and jumps, the turn radius (notation of
:mod:`auvopt.verify.checks`)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from auvopt.errors import InvalidInput
from auvopt.trajectory import Trajectory
from auvopt.vehicle import GliderParams, HoverParams, TorpedoParams, Vehicle
from auvopt.verify.core import (
    BoolArray,
    FloatArray,
    Segments,
    Tolerances,
    Violation,
    flag,
    segment_of,
    wrap,
)

__all__ = [
    "attitude_mid",
    "check_attitude",
    "check_motion",
    "check_turn_radius",
    "glider_buoyancy",
    "path_angle",
    "steady_glide_buoyancy",
]


def steady_glide_buoyancy(
    model: GliderParams, speed: ArrayLike, angle: ArrayLike, rtol: float = 0.0
) -> tuple[FloatArray, BoolArray]:
    """Net buoyancy of a steady glide, angle-of-attack formulation (``docs/models.md`` §3).

    The steady-glide balance ``c*alpha^2 - a*tan|theta|*alpha + b*q^(-1/4) = 0`` with
    ``q = rho*V^2/2`` has the efficient (smaller) root
    ``alpha = 2*b' / (a*tan|theta| + sqrt(a^2*tan^2(theta) - 4*c*b'))``, ``b' = b*q^(-1/4)``,
    and ``B = q*l^2*a*alpha/cos(theta)``. Multiplied through by ``cos(theta)`` this is
    evaluated without cancellation and also at ``|theta| = pi/2``::

        B = 2*q*l^2*a*b' / (a*sin|theta| + sqrt(D)),  D = a^2*sin^2(theta) - 4*c*b'*cos^2(theta)

    It equals ``docs/models.md`` §1's ``K*(1 - sqrt(1 - 4/(lam*tan^2 theta)))``.

    Parameters
    ----------
    model : GliderParams
        Glide polar ``a, b, c``, density ``rho`` and hull length ``l``.
    speed : array_like, shape (n,)
        Glide speed ``V`` through the water [m/s].
    angle : array_like, shape (n,)
        Path angle ``theta`` [rad] (sign ignored).
    rtol : float, optional
        Stall slack: a stall is ``D < -rtol * a^2 * sin^2(theta)``; default 0 (exact).

    Returns
    -------
    buoyancy : ndarray, shape (n,)
        ``|B|`` [N]; ``nan`` where the glide stalls.
    stalled : ndarray of bool, shape (n,)
        True where no steady glide exists (no real root, or ``V <= 0``).
    """
    V = np.atleast_1d(np.asarray(speed, dtype=float))
    s = np.abs(np.sin(np.atleast_1d(np.asarray(angle, dtype=float))))
    co2 = 1.0 - s * s
    a, b, c = model.polar_a, model.polar_b, model.polar_c
    l2 = model.hull_length**2
    q = 0.5 * model.water_density * V * V
    ok_speed = V > 0.0
    qpos = np.where(ok_speed, q, 1.0)
    b_eff = b * qpos**-0.25
    disc = (a * s) ** 2 - 4.0 * c * b_eff * co2
    stalled = ~ok_speed | (disc < -rtol * (a * s) ** 2)
    denom = a * s + np.sqrt(np.maximum(disc, 0.0))
    buoy = 2.0 * qpos * l2 * a * b_eff / np.where(stalled, 1.0, denom)
    out: FloatArray = np.where(stalled, np.nan, buoy)
    return out, stalled


def _speed_max(name: str, seg: Segments, dist: FloatArray, speed: FloatArray, bound: float,
               tol: Tolerances) -> list[Violation]:
    """``dist <= bound * dt * (1 + speed_rtol) + eps`` on timed segments."""
    bad = seg.timed & (dist > bound * seg.dt * (1.0 + tol.speed_rtol) + seg.eps)
    return flag(name, bad, speed, bound, seg.t0, seg.where)


def attitude_mid(traj: Trajectory, seg: Segments) -> FloatArray:
    """Yaw (wrapped) and pitch at every segment's mid time, shape (n-1, 2)."""
    return traj.attitude(seg.mid)


def _check_heading(seg: Segments, att: FloatArray, tol: Tolerances) -> list[Violation]:
    """Horizontally moving segments: ``|wrap(psi(t_mid) - atan2(vy, vx))| <= heading_align``.

    The mid time is exact for the chord of a constant-rate turn, so it is the right
    instant to compare a straight segment with a yaw that changes along it.
    """
    course = np.arctan2(seg.vel[:, 1], seg.vel[:, 0])
    err = np.abs(wrap(att[:, 0] - course))
    return flag("heading_align", seg.moving_h & (err > tol.heading_align), err,
                tol.heading_align, seg.mid,
                lambda i: f"yaw {att[i, 0]:.9g} rad but course {course[i]:.9g} rad "
                           f"({seg.where(i)})")


def path_angle(seg: Segments) -> FloatArray:
    """Flight-path angle ``atan2(vz, v_h)`` [rad], positive descending."""
    out: FloatArray = np.arctan2(seg.vel[:, 2], seg.speed_h)
    return out


def _check_pitch_align(seg: Segments, att: FloatArray, tol: Tolerances) -> list[Violation]:
    """Moving segments: ``|theta(t_mid) - atan2(vz, v_h)| <= heading_align``."""
    gamma = path_angle(seg)
    err = np.abs(att[:, 1] - gamma)
    return flag("pitch_align", seg.moving & (err > tol.heading_align), err,
                tol.heading_align, seg.mid,
                lambda i: f"pitch {att[i, 1]:.9g} rad but path angle {gamma[i]:.9g} rad "
                           f"({seg.where(i)})")


def _check_hover(vehicle: Vehicle, model: HoverParams, seg: Segments,
                 att: FloatArray | None, tol: Tolerances) -> list[Violation]:
    """Hover: ``|u_h| <= max_speed``, ``|w| <= max_heave_speed``, surge along the yaw."""
    out = _speed_max("max_speed", seg, seg.dist_h, seg.speed_h, vehicle.max_speed, tol)
    out += _speed_max("max_heave_speed", seg, np.abs(seg.dp[:, 2]), np.abs(seg.vel[:, 2]),
                      model.max_heave_speed, tol)
    if att is not None:
        out += _check_heading(seg, att, tol)
    return out


def _check_torpedo(vehicle: Vehicle, model: TorpedoParams, seg: Segments,
                   att: FloatArray | None, tol: Tolerances) -> list[Violation]:
    """Torpedo: ``min_speed <= |v| <= max_speed``, ``|gamma| <= max_pitch``, attitude aligned.

    ``min_speed`` (when it is > 0) applies to every timed segment, holds included: a
    vehicle with a minimum speed cannot hold position. ``gamma`` is the flight-path angle;
    the pitch and yaw at mid-segment must follow the velocity.
    """
    out = _speed_max("max_speed", seg, seg.dist, seg.speed, vehicle.max_speed, tol)
    if model.min_speed > 0.0:
        slow = seg.timed & (seg.dist < model.min_speed * seg.dt * (1 - tol.speed_rtol) - seg.eps)
        out += flag("min_speed", slow, seg.speed, model.min_speed, seg.t0, seg.where)
    gamma = np.abs(path_angle(seg))
    out += flag("max_pitch", seg.moving & (gamma > model.max_pitch + tol.angle), gamma,
                model.max_pitch, seg.t0, lambda i: f"path angle, {seg.where(i)}")
    if att is not None:
        out += _check_pitch_align(seg, att, tol) + _check_heading(seg, att, tol)
    return out


def glider_buoyancy(model: GliderParams, seg: Segments, tol: Tolerances
                     ) -> tuple[FloatArray, BoolArray]:
    """``|B|`` and stall flags of every segment (computed for moving segments only)."""
    buoy = np.zeros(len(seg.dt))
    stalled = np.zeros(len(seg.dt), dtype=bool)
    m = seg.moving
    buoy[m], stalled[m] = steady_glide_buoyancy(model, seg.speed[m], path_angle(seg)[m],
                                                rtol=tol.buoyancy_rtol)
    return buoy, stalled


def _check_glider(vehicle: Vehicle, model: GliderParams, seg: Segments,
                  att: FloatArray | None, tol: Tolerances) -> list[Violation]:
    """Glider: ``V <= max_speed``; moving: ``min_pitch <= |theta| <= max_pitch``, no stall,
    ``|B| <= max_buoyancy``, attitude aligned. A hold (``V = 0``) is an in-place manoeuvre.
    """
    out = _speed_max("max_speed", seg, seg.dist, seg.speed, vehicle.max_speed, tol)
    theta = np.abs(path_angle(seg))
    where = seg.where
    out += flag("min_pitch", seg.moving & (theta < model.min_pitch - tol.angle), theta,
                model.min_pitch, seg.t0, lambda i: f"glide angle too shallow, {where(i)}")
    out += flag("max_pitch", seg.moving & (theta > model.max_pitch + tol.angle), theta,
                model.max_pitch, seg.t0, lambda i: f"glide angle too steep, {where(i)}")
    buoy, stalled = glider_buoyancy(model, seg, tol)
    speed = seg.speed  # once: a property computed anew on every access
    out += flag("stall", stalled, speed, math.nan, seg.t0,
                lambda i: f"no steady glide at V = {speed[i]:.9g} m/s, "
                           f"theta = {theta[i]:.9g} rad ({where(i)})")
    big = seg.moving & ~stalled & (buoy > model.max_buoyancy * (1.0 + tol.buoyancy_rtol))
    out += flag("max_buoyancy", big, buoy, model.max_buoyancy, seg.t0, where)
    if att is not None:
        out += _check_pitch_align(seg, att, tol) + _check_heading(seg, att, tol)
    return out


def check_motion(vehicle: Vehicle, seg: Segments, att: FloatArray | None, tol: Tolerances
                  ) -> list[Violation]:
    """Dispatch the per-segment checks on the vehicle's kind."""
    model = vehicle.model
    if isinstance(model, HoverParams):
        return _check_hover(vehicle, model, seg, att, tol)
    if isinstance(model, TorpedoParams):
        return _check_torpedo(vehicle, model, seg, att, tol)
    if isinstance(model, GliderParams):
        return _check_glider(vehicle, model, seg, att, tol)
    raise InvalidInput(f"unknown vehicle model type {type(model).__name__}")


def _check_rate(name: str, kt: FloatArray, values: FloatArray, bound: float, tol: Tolerances
                ) -> list[Violation]:
    """Between knots with ``dt > 0``: ``|d value| <= bound * dt * (1 + rate_rtol) + angle``."""
    dt, dv = np.diff(kt), np.abs(np.diff(values))
    timed = dt > 0.0
    rate = np.divide(dv, dt, out=np.zeros_like(dv), where=timed)
    bad = timed & (dv > bound * dt * (1.0 + tol.rate_rtol) + tol.angle)
    return flag(name, bad, rate, bound, kt[:-1],
                lambda i: f"attitude knots {i}-{i + 1}, {kt[i]:.9g} s to {kt[i + 1]:.9g} s")


def _jump_allowed(t: FloatArray, allowed: FloatArray, tol: Tolerances) -> BoolArray:
    """True where ``t`` is one of the ``allowed`` times (``time`` tolerance)."""
    if allowed.size == 0:
        return np.zeros(t.shape, dtype=bool)
    slack = tol.time * np.maximum(1.0, np.abs(t))
    out: BoolArray = np.any(np.abs(t[:, None] - allowed[None, :]) <= slack[:, None], axis=1)
    return out


def check_attitude(vehicle: Vehicle, traj: Trajectory, tol: Tolerances,
                    allowed_pitch_jumps: FloatArray) -> list[Violation]:
    """Yaw rate and jumps (all kinds); torpedo pitch rate, jumps and ``|theta|`` at knots.

    A jump is two knots with the same time; its size is the wrapped yaw difference (a
    2*pi step is no turn) or the plain pitch difference, and it is a violation above
    ``angle``. Torpedo pitch jumps at the ``allowed_pitch_jumps`` times are permitted.
    """
    k = np.asarray(traj.attitude_knots, dtype=float)
    kt, yaw, pitch = k[:, 0], k[:, 1], k[:, 2]
    jump = np.diff(kt) == 0.0
    out = _check_rate("max_yaw_rate", kt, yaw, vehicle.max_yaw_rate, tol)
    dyaw = np.abs(wrap(np.diff(yaw)))
    out += flag("yaw_jump", jump & (dyaw > tol.angle), dyaw, tol.angle, kt[:-1],
                lambda i: f"yaw jumps at attitude knots {i}-{i + 1}")
    model = vehicle.model
    if isinstance(model, TorpedoParams):
        out += _check_rate("max_pitch_rate", kt, pitch, model.max_pitch_rate, tol)
        dpitch = np.abs(np.diff(pitch))
        bad = jump & (dpitch > tol.angle) & ~_jump_allowed(kt[:-1], allowed_pitch_jumps, tol)
        out += flag("pitch_jump", bad, dpitch, tol.angle, kt[:-1],
                    lambda i: f"pitch jumps at attitude knots {i}-{i + 1}")
        out += flag("max_pitch", np.abs(pitch) > model.max_pitch + tol.angle, np.abs(pitch),
                    model.max_pitch, kt, lambda i: f"attitude knot {i}")
    return out


def check_turn_radius(model: TorpedoParams, traj: Trajectory, seg: Segments, tol: Tolerances
                       ) -> list[Violation]:
    """Torpedo with ``min_turn_radius = R > 0``: ``|r| <= |v| / R`` everywhere, so a
    vehicle with a turn radius cannot turn on the spot (``v = 0`` forces ``r = 0``).
    ``v`` is the speed through the water (``seg`` water-relative with a current): a
    drifting torpedo cannot turn either.

    Checked on every elementary interval between consecutive distinct waypoint and knot
    times (constant ``r`` and ``v`` there): ``|r| L <= |v| L (1 + rate_rtol) / R + angle``.
    """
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
