"""The glider kind's checks and power (notation of :mod:`auvopt.verify.checks`): the
steady glide, its angle and buoyancy, the attitude along the velocity; its record is in
:mod:`auvopt.verify.kinds`."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from auvopt.vehicle import GliderParams, Vehicle
from auvopt.verify.core import (
    BoolArray,
    FloatArray,
    Segments,
    Tolerances,
    Violation,
    flag,
)
from auvopt.verify.motion import check_heading, check_pitch_align, path_angle, speed_max

__all__ = ["check_motion", "glider_buoyancy", "segment_power", "steady_glide_buoyancy"]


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


def glider_buoyancy(model: GliderParams, seg: Segments, tol: Tolerances
                     ) -> tuple[FloatArray, BoolArray]:
    """``|B|`` and stall flags of every segment (computed for moving segments only)."""
    buoy = np.zeros(len(seg.dt))
    stalled = np.zeros(len(seg.dt), dtype=bool)
    m = seg.moving
    buoy[m], stalled[m] = steady_glide_buoyancy(model, seg.speed[m], path_angle(seg)[m],
                                                rtol=tol.buoyancy_rtol)
    return buoy, stalled


def check_motion(vehicle: Vehicle, model: GliderParams, seg: Segments,
                 att: FloatArray | None, tol: Tolerances) -> list[Violation]:
    """Glider: ``V <= max_speed``; moving: ``min_pitch <= |theta| <= max_pitch``, no stall,
    ``|B| <= max_buoyancy``, attitude aligned. A hold (``V = 0``) is an in-place manoeuvre.
    """
    out = speed_max("max_speed", seg, seg.dist, seg.speed, vehicle.max_speed, tol)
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
        out += check_pitch_align(seg, att, tol) + check_heading(seg, att, tol)
    return out


def segment_power(model: GliderParams, seg: Segments, tol: Tolerances) -> FloatArray:
    """Propulsion power of every segment [W]: ``|B| |V sin theta| = |B| |w|`` on moving
    segments, 0 on holds; ``nan`` for a stalled glide."""
    w = np.abs(seg.vel[:, 2])
    buoy, stalled = glider_buoyancy(model, seg, tol)
    out: FloatArray = np.where(stalled, np.nan, np.where(seg.moving, buoy * w, 0.0))
    return out
