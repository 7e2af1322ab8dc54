"""A glider's mission as saw-tooth legs (:mod:`auvopt.geometric.sawtooth`), as a
:class:`~auvopt.Trajectory`.

Each leg is flown along the heading from its start to its end. The first leg starts
pointing there (``docs/models.md``, Conventions); a later one first turns in place at the
yaw rate limit (the ``set yaw`` hold of the rule-based plan), then glides in the time
left. Holds draw hotel power only (``docs/models.md`` §1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from auvopt.environment import Environment
from auvopt.geometric.sawtooth import Glides, band_of, earliest_duration, leg_glides
from auvopt.trajectory import Status, Trajectory, make_attitude_knots
from auvopt.vehicle import GliderParams, Vehicle
from auvopt.vehicle.power import motion_power, yaw_energy
from auvopt.waypoint import Waypoint, wrap_angle

__all__ = ["leg_band", "sawtooth_trajectory", "transit_durations"]

GEOM_EPS = 1e-9  # horizontal distances at or below this [m] count as zero


def _glider(vehicle: Vehicle) -> GliderParams:
    g = vehicle.model
    if not isinstance(g, GliderParams):
        raise TypeError(f"{vehicle.name} is not a glider")
    return g


def leg_band(vehicle: Vehicle, a: Waypoint, b: Waypoint, environment: Environment | None
             ) -> tuple[float, float]:
    """The turning-point depth band of a leg (:func:`~.sawtooth.band_of`): above the
    seabed's floor on the straight line between its ends when there is a seabed, and
    inside every constraint's :meth:`~auvopt.constraints.Constraint.depth_band`."""
    floor, top = None, 0.0
    if environment is not None and environment.seabed is not None:
        s = np.linspace(0.0, 1.0, 101)[:, None]
        xy = (1 - s) * np.array([a.x, a.y]) + s * np.array([b.x, b.y])
        floor = float(np.min(environment.floor(xy)))
    for c in environment.constraints if environment is not None else ():
        upper, lower = c.depth_band()
        top = max(top, upper)
        if math.isfinite(lower):
            floor = lower if floor is None else min(floor, lower)
    return band_of(vehicle.max_depth, a.z, b.z, floor, top)


def _turn_time(vehicle: Vehicle, yaw: float, a: Waypoint, b: Waypoint, first: bool
               ) -> tuple[float, float]:
    """The leg's heading and the time of the turn in place to it (0 on the first leg)."""
    heading = math.atan2(b.y - a.y, b.x - a.x)
    if first:
        return heading, 0.0
    delta = wrap_angle(heading - yaw)
    return yaw + delta, abs(delta) / vehicle.max_yaw_rate


def transit_durations(vehicle: Vehicle, waypoints: Sequence[Waypoint],
                      environment: Environment | None = None) -> list[float] | None:
    """The shortest time of each leg flown as a saw-tooth [s] (the turn in place of a
    later leg at the yaw rate limit included, taken as a half turn when unknown); None
    when a leg has no horizontal extent or no saw-tooth."""
    g = _glider(vehicle)
    out = []
    for i, (a, b) in enumerate(zip(waypoints, waypoints[1:])):
        h = math.hypot(b.x - a.x, b.y - a.y)
        if h <= GEOM_EPS:
            return None
        t = earliest_duration(g, vehicle.max_speed, h, a.z, b.z,
                              leg_band(vehicle, a, b, environment))
        if not math.isfinite(t):
            return None
        out.append(t + (0.0 if i == 0 else math.pi / vehicle.max_yaw_rate))
    return out


def _leg_rows(vehicle: Vehicle, a: Waypoint, b: Waypoint, t0: float, t1: float, yaw: float,
              first: bool, count: int | None, environment: Environment | None
              ) -> tuple[list[tuple[float, float, float, float, str]], float, Glides] | None:
    """Waypoint rows ``(t, x, y, z, action)`` of one leg (its end excluded) and its yaw."""
    h = math.hypot(b.x - a.x, b.y - a.y)
    if h <= GEOM_EPS:
        return None
    heading, turn = _turn_time(vehicle, yaw, a, b, first)
    glides = leg_glides(_glider(vehicle), vehicle.max_speed, h, a.z, b.z, t1 - t0 - turn,
                        leg_band(vehicle, a, b, environment), count)
    if glides is None:
        return None
    rows: list[tuple[float, float, float, float, str]] = []
    if turn > 0:
        rows.append((t0, a.x, a.y, a.z, "set yaw"))
    ex, ey = (b.x - a.x) / h, (b.y - a.y) / h
    t, s = t0 + turn, 0.0
    horizontal = glides.speed * math.cos(glides.angle)
    for z_from, z_to in zip(glides.depths, glides.depths[1:]):
        rows.append((t, a.x + s * ex, a.y + s * ey, z_from, "dive" if z_to > z_from else "rise"))
        step = abs(z_to - z_from) / math.tan(glides.angle)
        s, t = s + step, t + step / horizontal
    return rows, heading, glides


def _knots(rows: Sequence[tuple[float, float, float, float, str]], yaws: Sequence[float],
           angles: Sequence[float], t_end: float) -> list[tuple[float, float, float]]:
    """Attitude knots: the yaw turns at its rate limit through each ``set yaw`` hold; the
    pitch jumps to each glide's signed angle where the glide starts."""
    knots: list[tuple[float, float, float]] = []
    yaw, pitch = yaws[0], 0.0
    for (t, *_, action), heading, angle in zip(rows, yaws, angles):
        if action == "set yaw":  # the yaw ramps to the new heading by the next row
            knots.append((t, yaw, pitch))
            continue
        new = angle if action == "dive" else -angle
        if knots:
            knots.append((t, heading, pitch))
        knots.append((t, heading, new))
        yaw, pitch = heading, new
    knots.append((t_end, yaw, pitch))
    return knots


def sawtooth_trajectory(vehicle: Vehicle, waypoints: Sequence[Waypoint],
                        counts: Sequence[int | None] | None = None,
                        environment: Environment | None = None) -> Trajectory | None:
    """A glider's timed mission flown as saw-tooth legs (see the module docstring).

    Parameters
    ----------
    vehicle : Vehicle
        A glider.
    waypoints : sequence of Waypoint
        Every time given and increasing.
    counts : sequence of int or None, optional
        Glides per leg (None: the fewest that fit); default None for every leg.
    environment : Environment, optional
        Its seabed and its constraints' depth bands bound the depth band (the current is
        not taken into account).

    Returns
    -------
    Trajectory or None
        ``planner="sawtooth"``, ``status="baseline"``; None when a leg has no horizontal
        extent or no feasible saw-tooth in its time.
    """
    counts = list(counts) if counts is not None else [None] * (len(waypoints) - 1)
    rows: list[tuple[float, float, float, float, str]] = []
    yaws: list[float] = []
    angles: list[float] = []
    yaw = 0.0
    for i, (a, b) in enumerate(zip(waypoints, waypoints[1:])):
        leg = _leg_rows(vehicle, a, b, float(a.t), float(b.t), yaw, i == 0,  # type: ignore[arg-type]
                        counts[i], environment)
        if leg is None:
            return None
        leg_rows, heading, glides = leg
        yaws += [heading] * len(leg_rows)
        angles += [glides.angle] * len(leg_rows)
        rows += leg_rows
        yaw = heading
    end = waypoints[-1]
    t_end = float(end.t)  # type: ignore[arg-type]
    knots = _knots(rows, yaws, angles, t_end)
    points = [Waypoint(t, x, y, z) for t, x, y, z, _ in rows] + [end]
    return Trajectory(
        waypoints=points, actions=[r[4] for r in rows] + ["stop"],
        energy=_energy(vehicle, points, knots), status=Status.BASELINE, vehicle=vehicle.name,
        planner="sawtooth", attitude_knots=make_attitude_knots(knots),
        message="saw-tooth transit: straight glides at one angle and speed per leg")


def _energy(vehicle: Vehicle, points: Sequence[Waypoint],
            knots: Sequence[tuple[float, float, float]]) -> float:
    """``sum P(v) dt`` over the glides, the yaw power of the turns, hotel power [J]."""
    total = 0.0
    for p, q in zip(points, points[1:]):
        dt = float(q.t) - float(p.t)  # type: ignore[arg-type]
        if dt > 0:
            v = [(b - c) / dt for b, c in zip(q.position, p.position)]
            total += motion_power(vehicle, *v) * dt
    duration = float(points[-1].t) - float(points[0].t)  # type: ignore[arg-type]
    return total + yaw_energy(vehicle, knots) + vehicle.hotel_power * duration
