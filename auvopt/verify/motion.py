"""The motion checks every kind shares: speed bounds, heading and pitch alignment,
attitude rates and jumps (notation of :mod:`auvopt.verify.checks`). Each kind's own
checks are in its module (:mod:`auvopt.verify.hover`, :mod:`auvopt.verify.torpedo`,
:mod:`auvopt.verify.glider`), registered in :mod:`auvopt.verify.kinds`."""

from __future__ import annotations

import numpy as np

from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify.core import (
    BoolArray,
    FloatArray,
    Segments,
    Tolerances,
    Violation,
    flag,
    wrap,
)

__all__ = [
    "attitude_mid",
    "check_attitude",
    "check_heading",
    "check_pitch_align",
    "check_rate",
    "jump_allowed",
    "path_angle",
    "speed_max",
]


def speed_max(name: str, seg: Segments, dist: FloatArray, speed: FloatArray, bound: float,
               tol: Tolerances) -> list[Violation]:
    """``dist <= bound * dt * (1 + speed_rtol) + eps`` on timed segments."""
    bad = seg.timed & (dist > bound * seg.dt * (1.0 + tol.speed_rtol) + seg.eps)
    return flag(name, bad, speed, bound, seg.t0, seg.where)


def attitude_mid(traj: Trajectory, seg: Segments) -> FloatArray:
    """Yaw (wrapped) and pitch at every segment's mid time, shape (n-1, 2)."""
    return traj.attitude(seg.mid)


def check_heading(seg: Segments, att: FloatArray, tol: Tolerances) -> list[Violation]:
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


def check_pitch_align(seg: Segments, att: FloatArray, tol: Tolerances) -> list[Violation]:
    """Moving segments: ``|theta(t_mid) - atan2(vz, v_h)| <= heading_align``."""
    gamma = path_angle(seg)
    err = np.abs(att[:, 1] - gamma)
    return flag("pitch_align", seg.moving & (err > tol.heading_align), err,
                tol.heading_align, seg.mid,
                lambda i: f"pitch {att[i, 1]:.9g} rad but path angle {gamma[i]:.9g} rad "
                           f"({seg.where(i)})")


def check_rate(name: str, kt: FloatArray, values: FloatArray, bound: float, tol: Tolerances
                ) -> list[Violation]:
    """Between knots with ``dt > 0``: ``|d value| <= bound * dt * (1 + rate_rtol) + angle``."""
    dt, dv = np.diff(kt), np.abs(np.diff(values))
    timed = dt > 0.0
    rate = np.divide(dv, dt, out=np.zeros_like(dv), where=timed)
    bad = timed & (dv > bound * dt * (1.0 + tol.rate_rtol) + tol.angle)
    return flag(name, bad, rate, bound, kt[:-1],
                lambda i: f"attitude knots {i}-{i + 1}, {kt[i]:.9g} s to {kt[i + 1]:.9g} s")


def jump_allowed(t: FloatArray, allowed: FloatArray, tol: Tolerances) -> BoolArray:
    """True where ``t`` is one of the ``allowed`` times (``time`` tolerance)."""
    if allowed.size == 0:
        return np.zeros(t.shape, dtype=bool)
    slack = tol.time * np.maximum(1.0, np.abs(t))
    out: BoolArray = np.any(np.abs(t[:, None] - allowed[None, :]) <= slack[:, None], axis=1)
    return out


def check_attitude(vehicle: Vehicle, traj: Trajectory, tol: Tolerances) -> list[Violation]:
    """Yaw rate and jumps at the attitude knots (every kind; a kind's own attitude checks
    are its record's ``attitude``).

    A jump is two knots with the same time; its size is the wrapped yaw difference (a
    2*pi step is no turn), and it is a violation above ``angle``.
    """
    k = np.asarray(traj.attitude_knots, dtype=float)
    kt, yaw = k[:, 0], k[:, 1]
    jump = np.diff(kt) == 0.0
    out = check_rate("max_yaw_rate", kt, yaw, vehicle.max_yaw_rate, tol)
    dyaw = np.abs(wrap(np.diff(yaw)))
    out += flag("yaw_jump", jump & (dyaw > tol.angle), dyaw, tol.angle, kt[:-1],
                lambda i: f"yaw jumps at attitude knots {i}-{i + 1}")
    return out
