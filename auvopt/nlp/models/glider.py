"""Gliders (SeaGlider): buoyancy-driven glides at a fixed sign of the path angle per phase.

Controls ``s = q_dyn^(1/4)`` (so ``V = s^2 sqrt(2/rho)``, smooth at ``V = 0``), path angle
``theta`` (its sign fixed per phase by the bounds: ``min_pitch <= |theta| <= max_pitch``
is disjunctive), angle of attack ``alpha`` and yaw rate ``r``. The steady glide is the
stage-local equality ``(c alpha^2 - a tan|theta| alpha) s + b = 0`` with the efficient
root ``alpha <= a tan|theta| / (2c)``; the buoyancy
``B = s^4 l^2 a alpha / cos theta <= max_buoyancy``; power ``P = B V sin|theta|`` [W]
(``docs/models.md`` §1, §3 "Glider").

The phases of a leg are the baseline's runs of dives and of climbs, or ``yoyos``
dive+climb pairs of equal duration.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar

import casadi as ca
import numpy as np

from auvopt.nlp.attitude import flown_knots
from auvopt.nlp.models.base import (
    INF,
    Bounds2,
    FloatArray,
    KindModel,
    PhaseSpan,
    direction,
    kind_params,
)
from auvopt.trajectory import Trajectory
from auvopt.vehicle import GliderParams, Kind, Vehicle
from auvopt.vehicle.power import glide_speed_range, motion_power

__all__ = ["GliderModel", "glide_progress", "glide_runs", "steady_glide_controls"]


def _speed(u: ca.SX, prm: ca.SX) -> ca.SX:
    return u[0] ** 2 * ca.sqrt(2.0 / prm[3])


def _buoyancy(u: ca.SX, prm: ca.SX) -> ca.SX:
    return u[0] ** 4 * prm[4] ** 2 * prm[0] * u[2] / ca.cos(u[1])


def steady_glide_controls(g: GliderParams, speed: FloatArray, theta: FloatArray
                          ) -> FloatArray:
    """``(s, alpha)``, shape (N, 2), of steady glides at the given speeds [m/s] and path
    angles [rad]: the efficient root of the balance, clipped at a stall (a guess)."""
    s = (0.5 * g.water_density * speed**2) ** 0.25
    tan = np.tan(np.abs(theta))
    disc = (g.polar_a * tan) ** 2 - 4 * g.polar_c * g.polar_b / np.maximum(s, 1e-12)
    alpha = (g.polar_a * tan - np.sqrt(np.maximum(disc, 0.0))) / (2 * g.polar_c)
    return np.column_stack([s, alpha])


@lru_cache(maxsize=64)
def glide_progress(g: GliderParams, max_speed: float) -> tuple[float, float]:
    """The fastest horizontal and vertical progress of a steady glide [m/s]:
    ``max v_hi(theta) cos(theta)`` and ``max v_hi(theta) sin(theta)`` over
    ``min_pitch <= theta <= max_pitch`` (``v_hi`` the top of the glide-speed range), on
    a grid of 48 angles refined to 1e-4 rad around its best point by golden sections
    (the progress is unimodal in the angle), rounded up by 1e-4 so that it stays a
    bound."""
    def best(f: Callable[[float], float]) -> float:
        grid = np.linspace(g.min_pitch, g.max_pitch, 48)
        values = [f(float(a)) for a in grid]
        k = int(np.argmax(values))
        lo, hi = float(grid[max(k - 1, 0)]), float(grid[min(k + 1, len(grid) - 1)])
        top = max(values)
        while hi - lo > 1e-4:
            m1, m2 = hi - 0.618 * (hi - lo), lo + 0.618 * (hi - lo)
            f1, f2 = f(m1), f(m2)
            top = max(top, f1, f2)
            lo, hi = (lo, m2) if f1 >= f2 else (m1, hi)
        return top * (1 + 1e-4)

    def v_hi(a: float) -> float:
        top = glide_speed_range(g, max_speed, a)[1]
        return 0.0 if math.isnan(top) else top

    return best(lambda a: v_hi(a) * math.cos(a)), best(lambda a: v_hi(a) * math.sin(a))


def glide_runs(traj: Trajectory, t0: float, t1: float) -> list[PhaseSpan]:
    """Runs of same-sign glides of a trajectory inside ``[t0, t1]``: ``(sign, start,
    end)``, sign +1 dive / -1 climb; holds join the run before them (or after, at the
    start); the first run starts at ``t0`` and the last ends at ``t1``."""
    runs: list[PhaseSpan] = []
    pts, times = traj.points, traj.times
    for k in range(len(times) - 1):
        a, b = times[k], times[k + 1]
        if a < t0 - 1e-12 or b > t1 + 1e-9 * max(1.0, abs(t1)) or b <= a:
            continue
        dz = pts[k + 1, 2] - pts[k, 2]
        moving = np.linalg.norm(pts[k + 1] - pts[k]) > 0
        sign = (1 if dz > 0 else -1) if moving else 0
        if runs and (sign == 0 or sign == runs[-1][0]):
            runs[-1] = (runs[-1][0], runs[-1][1], b)
        elif sign == 0:
            runs.append((0, a, b))
        elif runs and runs[-1][0] == 0:
            runs[-1] = (sign, runs[-1][1], b)
        else:
            runs.append((sign, a, b))
    if not runs:
        return [(1, t0, t1)]
    first = runs[0]
    runs[0] = (first[0] or 1, t0, first[2])
    runs[-1] = (runs[-1][0], runs[-1][1], t1)
    return runs


@dataclass(frozen=True)
class GliderModel(KindModel):
    """The glider kind's model (see the module docstring)."""

    kind: ClassVar[Kind] = Kind.GLIDER
    attitude_names: ClassVar[tuple[str, ...]] = ("psi",)
    control_names: ClassVar[tuple[str, ...]] = ("s", "theta", "alpha", "r")
    param_names: ClassVar[tuple[str, ...]] = ("polar_a", "polar_b", "polar_c",
                                              "water_density", "hull_length")
    current_yoyos: ClassVar[bool] = True
    time_exponents: ClassVar[tuple[float, ...]] = (0.5, 0.0, 0.0, 1.0)  # V = s^2 sqrt(2/rho)

    def params(self, vehicle: Vehicle) -> list[float]:
        g = kind_params(vehicle, GliderParams)
        return [g.polar_a, g.polar_b, g.polar_c, g.water_density, g.hull_length]

    def rates(self, u: ca.SX, prm: ca.SX) -> ca.SX:
        return u[3]

    def velocity(self, att: ca.SX, u: ca.SX, prm: ca.SX) -> ca.SX:
        return _speed(u, prm) * direction(att[0], u[1])

    def power(self, att: ca.SX, u: ca.SX, prm: ca.SX) -> ca.SX:
        return _buoyancy(u, prm) * _speed(u, prm) * ca.sin(ca.fabs(u[1]))

    def path(self, u: ca.SX, prm: ca.SX) -> ca.SX:
        a, b, c = prm[0], prm[1], prm[2]
        tan_abs = ca.tan(ca.fabs(u[1]))
        balance = (c * u[2] ** 2 - a * tan_abs * u[2]) * u[0] + b
        efficient = u[2] - a * tan_abs / (2.0 * c)
        return ca.vertcat(balance, efficient, _buoyancy(u, prm))

    def path_bounds(self, vehicle: Vehicle) -> Bounds2:
        return [0.0, -INF, 0.0], [0.0, 0.0, kind_params(vehicle, GliderParams).max_buoyancy]

    def control_bounds(self, vehicle: Vehicle, sign: int) -> Bounds2:
        g = kind_params(vehicle, GliderParams)
        s_max = (0.5 * g.water_density * vehicle.max_speed**2) ** 0.25
        lo, hi = (g.min_pitch, g.max_pitch) if sign > 0 else (-g.max_pitch, -g.min_pitch)
        alpha_max = g.polar_a * math.tan(g.max_pitch) / (2.0 * g.polar_c)
        r = vehicle.max_yaw_rate
        return [0.0, lo, 0.0, -r], [s_max, hi, alpha_max, r]

    def phases(self, baseline: Trajectory, t0: float, t1: float,
               yoyos: int | None) -> list[PhaseSpan]:
        """``yoyos`` dive+climb pairs of equal duration, else the baseline's glide runs."""
        if yoyos is None:
            return glide_runs(baseline, t0, t1)
        edges = np.linspace(t0, t1, 2 * yoyos + 1)
        return [(1 if j % 2 == 0 else -1, float(edges[j]), float(edges[j + 1]))
                for j in range(2 * yoyos)]

    def guess_controls(self, vehicle: Vehicle, vel: FloatArray, rates: FloatArray,
                       sign: FloatArray) -> FloatArray:
        """Steady glides along the chords, the angle clipped into the phase's band."""
        g = kind_params(vehicle, GliderParams)
        theta = np.arctan2(vel[:, 2], np.hypot(vel[:, 0], vel[:, 1]))
        lo, hi = g.min_pitch, g.max_pitch
        theta = np.where(sign > 0, np.clip(theta, lo, hi), np.clip(theta, -hi, -lo))
        speed = np.maximum(np.linalg.norm(vel, axis=1), 1e-3 * vehicle.max_speed)
        sa = steady_glide_controls(g, speed, theta)
        return np.column_stack([sa[:, 0], theta, sa[:, 1], rates[:, 0]])

    def chord_power(self, vehicle: Vehicle, vel: FloatArray) -> FloatArray:
        """The steady-glide power of each chord (its efficient root, chord by chord)."""
        return np.array([motion_power(vehicle, *v) for v in vel])

    def attitude_knots(self, times: FloatArray, att: FloatArray, controls: FloatArray
                       ) -> FloatArray:
        """The flown yaw through the chords' mid-time directions
        (:func:`auvopt.nlp.attitude.flown_knots`); the glide angle, a control, constant on
        each interval (a jump at every node)."""
        theta = controls[:, self.control("theta")]
        return flown_knots(times, att[:, 0], pitch_per_interval=theta)

    def no_motion_reason(self, vehicle: Vehicle) -> str:
        """No steady glide at any pitch of the band: each needs a speed above the stall
        and at most ``max_speed``, with a net buoyancy at most ``max_buoyancy``
        (``docs/models.md`` §1)."""
        g = kind_params(vehicle, GliderParams)
        return (f"proof: no steady glide exists at any pitch in [{g.min_pitch:g}, "
                f"{g.max_pitch:g}] rad, each one needing a net buoyancy above max_buoyancy"
                f"={g.max_buoyancy:g} N or a speed above max_speed={vehicle.max_speed:g} m/s "
                "(docs/models.md §1)")

    def speed_limits(self, vehicle: Vehicle, w: FloatArray
                     ) -> list[tuple[str, str, float, float]]:
        """The speed, and the horizontal and vertical progress of the fastest glides:
        every glide has ``min_pitch <= |theta| <= max_pitch`` and ``V <= v_hi(theta)``
        (:func:`auvopt.vehicle.power.glide_speed_range`), so ``|v_h| <= max v_hi cos``
        and ``|v_z| <= max v_hi sin`` over the angles; a turn in place adds nothing."""
        u_max, w_max = glide_progress(kind_params(vehicle, GliderParams), vehicle.max_speed)
        # no feasible glide at any angle: the buoyancy, not the speed, is the limit
        limit = "max_speed" if u_max > 0.0 else "max_buoyancy"
        return [*super().speed_limits(vehicle, w),
                (limit, "horizontal speed (fastest glide)", float(np.hypot(w[0], w[1])),
                 u_max),
                (limit, "vertical speed (fastest glide)", abs(float(w[2])), w_max)]
