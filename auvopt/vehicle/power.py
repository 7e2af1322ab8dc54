"""Power models of ``docs/models.md`` §1 in plain numpy (shared by the baseline and the studies).

The NLP writes the same physics in CasADi (``auvopt.nlp.models``); the independent
checker (``auvopt.verify``) has its own implementation.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # the parameter classes call this module's glide polar
    from auvopt.vehicle.params import GliderParams, Vehicle

__all__ = [
    "glide_buoyancy",
    "glide_speed_range",
    "motion_power",
    "stall_speed",
    "yaw_energy",
    "yaw_power",
]


def stall_speed(g: GliderParams, theta: float) -> float:
    """Slowest steady glide at path angle ``theta`` [m/s].

    A steady glide exists iff ``lam tan^2 theta >= 4`` with ``lam = a^2 q^(1/4)/(b c)``,
    i.e. ``q >= (4 b c / (a^2 tan^2 theta))^4`` and ``V = sqrt(2 q / rho)``.
    """
    tan2 = math.tan(abs(theta)) ** 2
    if tan2 == 0.0:
        return math.inf
    q_min = (4.0 * g.polar_b * g.polar_c / (g.polar_a**2 * tan2)) ** 4
    return math.sqrt(2.0 * q_min / g.water_density)


def glide_buoyancy(g: GliderParams, speed: float, theta: float) -> float:
    """Net buoyancy of a steady glide [N], ``nan`` past a stall.

    ``B = K (1 - sqrt(1 - 4/(lam tan^2 theta)))`` with ``q = rho V^2/2``,
    ``lam = a^2 q^(1/4)/(b c)``, ``K = q l^2 a^2 sin|theta| / (2 c cos^2 theta)``.
    """
    th = abs(theta)
    q = 0.5 * g.water_density * speed**2
    if q <= 0.0 or th == 0.0:
        return math.nan
    lam = g.polar_a**2 * q**0.25 / (g.polar_b * g.polar_c)
    disc = 1.0 - 4.0 / (lam * math.tan(th) ** 2)
    if disc < 0.0:
        return math.nan
    k = q * g.hull_length**2 * g.polar_a**2 * math.sin(th) / (2.0 * g.polar_c * math.cos(th) ** 2)
    return k * (1.0 - math.sqrt(disc))


def _bisect(f: Callable[[float], bool], good: float, bad: float) -> float:
    """Boundary between ``good`` (``f`` true) and ``bad`` (``f`` false) to 1e-12 relative."""
    for _ in range(200):
        mid = 0.5 * (good + bad)
        if f(mid):
            good = mid
        else:
            bad = mid
        if abs(bad - good) <= 1e-12 * max(abs(good), abs(bad)):
            break
    return good


@lru_cache(maxsize=8192)  # the saw-tooth and the proofs ask for the same angles again
def glide_speed_range(g: GliderParams, max_speed: float, theta: float) -> tuple[float, float]:
    """Speeds ``[v_lo, v_hi]`` of feasible steady glides at ``theta`` [m/s].

    Feasible: no stall (``V >= stall_speed``), ``V <= max_speed`` and
    ``B(V, theta) <= max_buoyancy``. ``B`` dips by about 5 % just above the stall and then
    grows with ``V``, so the feasible set is an interval around the dip; its ends are found
    by bisection to 1e-12 relative. Returns ``(nan, nan)`` when no speed is feasible.
    """
    v_stall = stall_speed(g, theta)
    if not v_stall <= max_speed:
        return (math.nan, math.nan)
    grid = v_stall * (max_speed / v_stall) ** np.linspace(0.0, 1.0, 400)
    grid[0] = v_stall
    b = np.array([glide_buoyancy(g, float(v), theta) for v in grid])
    i_min = int(np.nanargmin(b))
    if not b[i_min] <= g.max_buoyancy:
        return (math.nan, math.nan)

    def ok(v: float) -> bool:
        return glide_buoyancy(g, v, theta) <= g.max_buoyancy

    v_best = float(grid[i_min])
    v_lo = v_stall if ok(v_stall) else _bisect(ok, v_best, v_stall)
    v_hi = max_speed if ok(max_speed) else _bisect(ok, v_best, max_speed)
    return (v_lo, v_hi)


def motion_power(vehicle: Vehicle, vx: float, vy: float, vz: float) -> float:
    """Propulsion power at a constant velocity ``(vx, vy, vz)`` [W], hotel excluded.

    The kind's law, ``propulsion_power`` of its parameter class: hover
    ``k_heave |w|^3 + k_surge |u_h|^3``; torpedo ``k_surge |v|^3``; glider
    ``|B| |V sin theta|`` with the steady-glide buoyancy (``nan`` past a stall).
    Zero velocity costs nothing.
    """
    return vehicle.model.propulsion_power(math.hypot(vx, vy), vz)


def yaw_power(vehicle: Vehicle, rate: float) -> float:
    """Power of turning at the yaw rate ``rate = dpsi/dt`` [rad/s]: ``k_yaw*|rate|^3`` [W].

    Added to :func:`motion_power` by every planner (``Vehicle.k_yaw`` [W s^3/rad^3], 0 by
    default, so turns cost nothing unless the vehicle says otherwise). A yaw change of
    ``dpsi`` at a constant rate over ``dt`` s therefore costs
    ``k_yaw*|dpsi|^3/dt^2`` [J].

    Parameters
    ----------
    vehicle : Vehicle
        Supplies ``k_yaw``.
    rate : float
        Yaw rate [rad/s], either sign.

    Returns
    -------
    float
        Power [W], >= 0.
    """
    return vehicle.k_yaw * abs(rate) ** 3


def yaw_energy(vehicle: Vehicle, knots: Sequence[Sequence[float]]) -> float:
    """Yaw energy [J] of a piecewise-linear attitude through ``(t, yaw, pitch)`` knots.

    ``E = sum over knot intervals of k_yaw*|r|^3*dt = k_yaw*|dpsi|^3/dt^2``, ``r = dpsi/dt``
    the interval's constant yaw rate (:func:`yaw_power`); the yaw is the unwrapped one of
    ``Trajectory.attitude_knots``. Intervals of zero duration (instantaneous attitude
    changes) are skipped, and pitch changes cost nothing.

    Parameters
    ----------
    vehicle : Vehicle
        Supplies ``k_yaw`` [W s^3/rad^3].
    knots : sequence of (t, yaw, pitch)
        Time-ordered knots [s, rad, rad] (rows of ``Trajectory.attitude_knots``).

    Returns
    -------
    float
        Energy [J], 0 when ``k_yaw = 0``.
    """
    if vehicle.k_yaw == 0.0:
        return 0.0
    total = 0.0
    for (ta, ya, *_), (tb, yb, *_) in zip(knots, knots[1:]):
        dt = float(tb) - float(ta)
        if dt > 0.0:
            total += yaw_power(vehicle, (float(yb) - float(ya)) / dt) * dt
    return total
