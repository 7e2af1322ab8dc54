"""Necessary conditions of a mission: when one fails, no trajectory can fly it.

:func:`~auvopt.plan` says :class:`~auvopt.InfeasibleMission` only with such a proof,
stated in the message with its numbers (``docs/models.md`` §6):

- **mean speed**: over a leg from ``p0`` to ``p1`` in ``dt`` the mean velocity through
  the water is ``w = (p1 - p0)/dt - c`` (``c = 0`` in still water, or the uniform
  current), and the mean of velocities inside a convex speed bound lies inside it. Each
  kind states its bounds (:meth:`~auvopt.nlp.models.KindModel.speed_limits`): the speed,
  a hover vehicle's horizontal and heave speeds, a torpedo's vertical speed under its
  pitch limit, a glider's horizontal and vertical progress over its glide polar (both 0
  when its buoyancy allows no steady glide: then no arrival time reaches a waypoint it
  would have to move to);
- **a current that cannot be beaten**: with a free arrival, a uniform current at least as
  fast as the vehicle that sets away from the leg (no ``dt > 0`` has
  ``|D - c dt| <= v_max dt`` unless ``D`` lies within the cone ``D.c > 0``,
  ``sin(angle(D, c)) <= v_max/|c|``; horizontal parts for a hover vehicle);
- **the battery**: the energy of any path is at least
  ``sum over legs of k |w|^3 dt`` (Jensen: the cube of the mean speed is at most the
  mean of the cubes; hover ``k_surge |w_h|^3 + k_heave |w_z|^3``, torpedo
  ``k_surge max(|w|, min_speed)^3``; a glider's bound is 0) plus the hotel power times the
  duration.

- **land** (a :class:`~auvopt.environment.GriddedSeabed`): two consecutive waypoints in
  different components of the water, joined by no path on which the floor is at or
  below the surface (:func:`~auvopt.environment.water.land_proof`: each knot cell of the
  B-spline is at most as deep as its largest coefficient; ``docs/environment.md`` §4.1).
  No claim is made that a path through water is too long for a leg's time: the grid's
  shortest path is no lower bound on the true one.

The depth envelope, the seabed and the no-go zones of the waypoints themselves are
checked by :func:`~auvopt.mission.validate_mission` and
:meth:`~auvopt.Environment.check_mission`. Fields other than a uniform current give no
bound here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from auvopt.environment import Environment
from auvopt.environment.water import land_proof
from auvopt.errors import InfeasibleMission
from auvopt.nlp.models import model_for
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["CLEARLY_OPTIMAL", "check_battery", "check_land", "check_reachable",
           "clearly_optimal", "least_energy", "uniform_current"]

#: a result within this share of the energy lower bound needs no other guess
CLEARLY_OPTIMAL = 1e-3

RTOL = 1e-9
FloatArray = NDArray[np.float64]


def uniform_current(environment: Environment | None) -> FloatArray | None:
    """The velocity of a uniform current, ``(0, 0, 0)`` in still water, None for any
    other field (no bound is known for it)."""
    if environment is None or environment.current is None:
        return np.zeros(3)
    if not environment.current.is_uniform:
        return None
    return np.asarray(environment.current.velocity(np.zeros((1, 3)))[0], dtype=float)


def _out_of_reach(vehicle: Vehicle, d: FloatArray, c: FloatArray) -> bool:
    """No arrival time reaches displacement ``d`` (see the module docstring)."""
    if model_for(vehicle).horizontal_max_speed:
        d, c = np.append(d[:2], 0.0), np.append(c[:2], 0.0)
    v, speed, dist = vehicle.max_speed, float(np.linalg.norm(c)), float(np.linalg.norm(d))
    if speed < v or dist == 0.0:
        return False
    cos = float(np.dot(d, c)) / (dist * speed)
    return cos <= 0.0 or math.sqrt(max(0.0, 1.0 - cos * cos)) > v / speed * (1 + RTOL)


def _timed_legs(wps: Sequence[Waypoint], fixed: Sequence[bool]
                ) -> list[tuple[int, FloatArray, float, float]]:
    """``(leg, displacement, t0, dt)`` of every leg whose both times bind."""
    out = []
    for i, (a, b) in enumerate(zip(wps, wps[1:])):
        if fixed[i] and fixed[i + 1] and a.t is not None and b.t is not None and b.t > a.t:
            out.append((i, np.array(b.position) - np.array(a.position), a.t, b.t - a.t))
    return out


def _current_text(c: FloatArray) -> str:
    if not np.any(c):
        return ""
    return f" in the current of {np.linalg.norm(c):.6g} m/s ({c[0]:g}, {c[1]:g}, {c[2]:g})"


def _earliest(parts: Sequence[tuple[str, str, float, float]], t0: float, dt: float
              ) -> float | None:
    """The arrival at which every mean speed meets its bound; None when a needed speed
    has a zero bound (no arrival time is fast enough)."""
    if any(b <= 0.0 < n for _, _, n, b in parts):
        return None
    return t0 + max((n * dt / b for _, _, n, b in parts if b > 0.0), default=0.0)


def check_reachable(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: Sequence[bool],
                    environment: Environment | None) -> None:
    """Raise :class:`~auvopt.InfeasibleMission` for a leg no trajectory can fly in time (the
    mean-speed bound) or, with a free arrival, at all (a uniform current it cannot beat),
    or whose ends land separates (:func:`check_land`, first).

    ``fixed[i]``: whether waypoint ``i``'s time binds (else the leg's arrival is free).
    In still water the error's ``earliest_arrival`` is the bound's: the time at which the
    mean speeds would reach their limits.
    """
    check_land(wps, environment)
    c = uniform_current(environment)
    if c is None:
        return
    model = model_for(vehicle)
    for i, d, t0, dt in _timed_legs(wps, fixed):
        parts = model.speed_limits(vehicle, d / dt - c)
        for limit, what, need, bound in parts:
            if need > bound * (1 + RTOL):
                earliest = None if np.any(c) else _earliest(parts, t0, dt)
                until = "" if earliest is None else (
                    f"; it cannot arrive before t={earliest:.6g} s")
                if bound <= 0.0:  # e.g. a glider whose buoyancy allows no steady glide
                    until = f"; {model.no_motion_reason(vehicle)}"
                raise InfeasibleMission(
                    f"{vehicle.name}: no trajectory can fly leg {i} in {dt:g} s: it needs a "
                    f"mean {what} through the water of {need:.6g} m/s{_current_text(c)}, "
                    f"above {bound:.6g} m/s ({limit}){until}",
                    limit=limit, value=need, bound=bound, leg=i, earliest_arrival=earliest)
    for i, (a, b) in enumerate(zip(wps, wps[1:])):
        if not (fixed[i] and fixed[i + 1]):
            _check_free_leg(vehicle, i, np.array(b.position) - np.array(a.position), c)


def check_land(wps: Sequence[Waypoint], environment: Environment | None) -> None:
    """Raise :class:`~auvopt.InfeasibleMission` (``limit="land"``) when land separates
    two consecutive waypoints: every path between them crosses ground where the floor
    ``h - min_altitude`` is above the surface, so no depth ``z >= 0`` keeps it
    (:func:`~auvopt.environment.water.land_proof`, for a gridded seabed only).

    The error's ``value`` is the depth bound [m] of the separating cells that border the
    enclosed water, ``bound`` the ``min_altitude`` [m] the vehicle needs.
    """
    if environment is None or environment.seabed is None or len(wps) < 2:
        return
    proof = land_proof(environment, [(w.x, w.y) for w in wps])
    if proof is not None:
        raise InfeasibleMission(proof.message, limit="land", value=proof.deepest,
                                bound=environment.min_altitude, leg=proof.leg)


def _check_free_leg(vehicle: Vehicle, i: int, d: FloatArray, c: FloatArray) -> None:
    """A leg with a free arrival: a current that cannot be beaten, or (still water) a
    progress that no steady motion of the vehicle makes at any speed."""
    if not np.any(c):
        for limit, what, need, bound in model_for(vehicle).speed_limits(vehicle, d):
            if bound <= 0.0 < need:  # the needs scale as 1/dt: no arrival time helps
                raise InfeasibleMission(
                    f"{vehicle.name}: no arrival time reaches waypoint {i + 1}: the leg needs "
                    f"a {what} through the water, and its bound is 0 m/s ({limit}): "
                    f"{model_for(vehicle).no_motion_reason(vehicle)}",
                    limit=limit, value=need, bound=bound, leg=i)
    elif _out_of_reach(vehicle, d, c):
        raise InfeasibleMission(
            f"{vehicle.name}: no arrival time reaches waypoint {i + 1}: the current "
            f"of {np.linalg.norm(c):.6g} m/s ({c[0]:g}, {c[1]:g}, {c[2]:g}) is at least "
            f"as fast as the vehicle (max_speed={vehicle.max_speed:g} m/s) and sets "
            "away from the leg",
            limit="max_speed", value=float(np.linalg.norm(c)), bound=vehicle.max_speed,
            leg=i)


def least_energy(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: Sequence[bool],
                 environment: Environment | None) -> float:
    """The energy lower bound of the timed legs [J] (see the module docstring); 0 in a
    field other than a uniform current."""
    c = uniform_current(environment)
    if c is None:
        return 0.0
    model = model_for(vehicle)
    legs = _timed_legs(wps, fixed)
    least = sum(float(model.least_power(vehicle, d / dt - c)) * dt for _, d, _, dt in legs)
    return least + vehicle.hotel_power * sum(dt for *_, dt in legs)


def clearly_optimal(vehicle: Vehicle, waypoints: Sequence[Waypoint], energy: float,
                    environment: Environment | None) -> bool:
    """Whether a verified energy is within :data:`CLEARLY_OPTIMAL` of the lower bound of a
    mission whose every time is given: no other guess can do better than that."""
    if any(w.t is None for w in waypoints):
        return False
    bound = least_energy(vehicle, waypoints, [True] * len(waypoints), environment)
    return bound > 0 and energy <= bound * (1 + CLEARLY_OPTIMAL)


def check_battery(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: Sequence[bool],
                  environment: Environment | None) -> None:
    """Raise :class:`~auvopt.InfeasibleMission` when the energy lower bound of the timed legs
    (see the module docstring) exceeds the battery."""
    if not math.isfinite(vehicle.battery_capacity):
        return
    least = least_energy(vehicle, wps, fixed, environment)
    if least > vehicle.battery_capacity * (1 + RTOL):
        raise InfeasibleMission(
            f"{vehicle.name}: no trajectory fits the battery: the mission needs at least "
            f"{least:.6g} J (each timed leg flown at its mean speed through the water, the "
            f"least a k|v|^3 power law allows, plus hotel power), more than the battery's "
            f"{vehicle.battery_capacity:.6g} J",
            limit="battery", value=least, bound=vehicle.battery_capacity)
