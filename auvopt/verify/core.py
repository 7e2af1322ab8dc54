"""Shared types of the independent checker: violations, tolerances, segments.

:mod:`auvopt.verify` (the vehicle and mission checks) and
:mod:`auvopt.verify.environment` (currents, acceleration limits, yaw power, seabed and
no-go zones) both build on these; neither imports a planner. The notation is that of
:mod:`auvopt.verify`: segment ``i`` runs from ``t0 = t_i`` to ``t1 = t_{i+1}``,
``dt = t1 - t0``, ``dp = p_{i+1} - p_i``, ``v = dp / dt``, displacement tolerance
``eps = tol.position * max(1, |c|)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.errors import InvalidInput

__all__ = [
    "DEFAULT_TOLERANCES",
    "BoolArray",
    "FloatArray",
    "IntArray",
    "Segments",
    "Tolerances",
    "Violation",
    "flag",
    "make_segments",
    "segment_of",
    "worst_per_segment",
    "wrap",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class Violation:
    """One failed check.

    Attributes
    ----------
    name : str
        The limit or condition that failed (``"max_speed"``, ``"max_depth"``, ``"stall"``,
        ``"energy"`` ...; the full list is in :func:`auvopt.verify.verify`).
    value : float
        The offending value, in the unit of the limit (``nan`` where none exists, e.g. for
        a non-finite number).
    bound : float
        The limit it was compared with (for a tolerance check: the tolerance).
    time : float
        When it happens [s]: the sample, knot or segment start time.
    detail : str
        Where and how, in words.
    """

    name: str
    value: float
    bound: float
    time: float
    detail: str = ""

    def __str__(self) -> str:
        return (
            f"{self.name}: value {self.value:.9g} vs bound {self.bound:.9g} "
            f"at t = {self.time:.9g} s ({self.detail})"
        )


@dataclass(frozen=True)
class Tolerances:
    """Stated tolerances of :func:`auvopt.verify.verify` (all non-negative, SI units).

    Attributes
    ----------
    position : float
        Boundary conditions and displacements: a position error ``e`` (infinity norm)
        passes when ``e <= position * max(1, |c|)``, ``|c|`` the largest absolute
        coordinate involved [m per m of scale]; a no-go zone's clearance passes when
        ``>= -position * max(1, |c|)``. Default 1e-6.
    time : float
        Start/end times and allowed pitch-jump times: ``|dt| <= time * max(1, |t|)``
        [s per s of scale]. Default 1e-9.
    depth : float
        ``-depth <= z <= max_depth + depth`` and ``z <= floor(x, y) + depth`` (seabed)
        [m]. Default 1e-6.
    speed_rtol : float
        Speed bounds: ``|dp| <= v_max * dt * (1 + speed_rtol) + eps`` and
        ``|dp| >= v_min * dt * (1 - speed_rtol) - eps``; acceleration limits
        ``ds <= a * tau * (1 + speed_rtol) + eps_j/dt_j + eps_k/dt_k``. Default 1e-6.
    angle : float
        Angle bounds (``|theta| <= max_pitch + angle``, ``|theta| >= min_pitch - angle``)
        and the largest attitude step that is not a jump [rad]. Default 1e-6.
    rate_rtol : float
        Rate bounds: ``|d angle| <= rate_max * dt * (1 + rate_rtol) + angle``.
        Default 1e-6.
    buoyancy_rtol : float
        ``|B| <= max_buoyancy * (1 + buoyancy_rtol)``; also the relative slack on the
        stall discriminant. Default 1e-6.
    energy_rtol : float
        ``|E_claimed - E| <= energy_rtol * max(1, |E|)`` and
        ``E <= battery_capacity + energy_rtol * max(1, battery_capacity)`` [J]. Default 1e-6.
    heading_align : float
        Yaw (and pitch, for torpedo and glider) against the direction of motion, wrapped
        difference at the segment's mid time [rad]; also the slack of the attitude
        outside the courses of a segment and its neighbours at every other sample
        (:mod:`auvopt.verify.course`). Default 1e-4.
    still_speed : float
        A segment whose speed (through the water, with a current) is at most this
        is a hold [m/s]. Default 1e-9.
    """

    position: float = 1e-6
    time: float = 1e-9
    depth: float = 1e-6
    speed_rtol: float = 1e-6
    angle: float = 1e-6
    rate_rtol: float = 1e-6
    buoyancy_rtol: float = 1e-6
    energy_rtol: float = 1e-6
    heading_align: float = 1e-4
    still_speed: float = 1e-9

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InvalidInput(f"Tolerances.{f.name} must be a number, got {value!r}")
            if not (math.isfinite(value) and value >= 0.0):
                raise InvalidInput(f"Tolerances.{f.name} must be finite and >= 0, got {value}")


DEFAULT_TOLERANCES = Tolerances()


def wrap(a: FloatArray) -> FloatArray:
    """Wrap angles to (-pi, pi]."""
    out: FloatArray = np.pi - np.mod(np.pi - a, 2.0 * np.pi)
    return out


def flag(
    name: str,
    bad: BoolArray,
    value: ArrayLike,
    bound: ArrayLike,
    time: ArrayLike,
    where: Callable[[int], str],
) -> list[Violation]:
    """One :class:`Violation` per True entry of ``bad`` (value/bound/time broadcast)."""
    idx = np.flatnonzero(bad)
    if idx.size == 0:
        return []
    v = np.broadcast_to(np.asarray(value, dtype=float), bad.shape)
    b = np.broadcast_to(np.asarray(bound, dtype=float), bad.shape)
    t = np.broadcast_to(np.asarray(time, dtype=float), bad.shape)
    return [Violation(name, float(v[i]), float(b[i]), float(t[i]), where(int(i))) for i in idx]


@dataclass(frozen=True)
class Segments:
    """Constant-velocity segments between consecutive waypoints, shape (n-1,) each.

    Built by :func:`make_segments` either over the ground (``dp``, ``vel`` from the
    waypoints) or through the water (``dp - c dt`` and ``v - c`` with ``c`` the current
    at the chord's midpoint); ``t0``, ``t1``, ``dt`` and ``eps`` are the same in both.
    """

    t0: FloatArray
    t1: FloatArray
    dt: FloatArray
    dp: FloatArray  # (n-1, 3), through the water for water segments
    vel: FloatArray  # (n-1, 3), zero where dt == 0
    eps: FloatArray  # displacement tolerance [m]
    moving: BoolArray
    moving_h: BoolArray

    @property
    def timed(self) -> BoolArray:
        out: BoolArray = self.dt > 0.0
        return out

    @property
    def mid(self) -> FloatArray:
        out: FloatArray = 0.5 * (self.t0 + self.t1)
        return out

    @property
    def dist(self) -> FloatArray:
        out: FloatArray = np.linalg.norm(self.dp, axis=1)
        return out

    @property
    def dist_h(self) -> FloatArray:
        out: FloatArray = np.hypot(self.dp[:, 0], self.dp[:, 1])
        return out

    @property
    def speed(self) -> FloatArray:
        out: FloatArray = np.linalg.norm(self.vel, axis=1)
        return out

    @property
    def speed_h(self) -> FloatArray:
        out: FloatArray = np.hypot(self.vel[:, 0], self.vel[:, 1])
        return out

    def where(self, i: int) -> str:
        return f"segment {i}, {self.t0[i]:.9g} s to {self.t1[i]:.9g} s"


def make_segments(times: FloatArray, points: FloatArray, tol: Tolerances,
                  current: FloatArray | None = None) -> Segments:
    """Split the waypoint list into segments and classify holds and moves.

    Parameters
    ----------
    times : ndarray, shape (n,)
        Waypoint times [s], non-decreasing.
    points : ndarray, shape (n, 3)
        Waypoint positions [m].
    tol : Tolerances
        ``position`` (for ``eps``) and ``still_speed``.
    current : ndarray, shape (n-1, 3), optional
        The water's velocity ``c`` at every segment's chord midpoint [m/s]. Given, the
        segments are *water-relative*: ``v_w = dp/dt - c`` and ``dp_w = dp - c dt`` on
        timed segments (untimed ones keep ``dp`` and ``v = 0``); the classification into
        holds and moves then uses ``v_w`` and ``dp_w``. None: over the ground.

    Returns
    -------
    Segments
        ``moving``: ``dt > 0``, ``|v| > still_speed`` and ``|dp| > eps``; ``moving_h``
        the same for the horizontal parts.
    """
    dt = np.diff(times)
    dp = np.diff(points, axis=0)
    timed = dt > 0.0
    vel = np.divide(dp, dt[:, None], out=np.zeros_like(dp), where=timed[:, None])
    if current is not None:
        vel = np.where(timed[:, None], vel - current, 0.0)
        dp = np.where(timed[:, None], dp - current * dt[:, None], dp)
    scale = np.maximum(np.abs(points[:-1]).max(axis=1), np.abs(points[1:]).max(axis=1))
    eps = tol.position * np.maximum(1.0, scale)
    dist, dist_h = np.linalg.norm(dp, axis=1), np.hypot(dp[:, 0], dp[:, 1])
    speed, speed_h = np.linalg.norm(vel, axis=1), np.hypot(vel[:, 0], vel[:, 1])
    moving = timed & (speed > tol.still_speed) & (dist > eps)
    moving_h = timed & (speed_h > tol.still_speed) & (dist_h > eps)
    return Segments(times[:-1], times[1:], dt, dp, vel, eps, moving, moving_h)


def segment_of(times: FloatArray, t: FloatArray) -> NDArray[np.intp]:
    """Index of the segment whose start is the last waypoint time ``<= t``."""
    idx: NDArray[np.intp] = np.clip(np.searchsorted(times, t, side="right") - 1,
                                    0, len(times) - 2)
    return idx


def worst_per_segment(excess: FloatArray, bad: BoolArray, seg: IntArray) -> BoolArray:
    """Keep, of the ``bad`` samples, the one with the largest ``excess`` per segment.

    Parameters
    ----------
    excess : ndarray, shape (m,)
        How far each sample is beyond its bound (larger is worse).
    bad : ndarray of bool, shape (m,)
        The samples that violate the bound.
    seg : ndarray of int, shape (m,)
        The segment of each sample.

    Returns
    -------
    ndarray of bool, shape (m,)
        True at one sample per segment with a violation: the worst (the first of equals).
    """
    idx = np.flatnonzero(bad)
    worst = idx[np.lexsort((-excess[idx], seg[idx]))]
    _, first = np.unique(seg[worst], return_index=True)
    keep = np.zeros_like(bad)
    keep[worst[first]] = True
    return keep
