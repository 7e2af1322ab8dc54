"""``check_path``: the leg-by-leg rule-based planner (``docs/models.md`` §2)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace

from auvopt.baseline.glider import glider_leg
from auvopt.baseline.hover import hover_leg
from auvopt.baseline.legs import Leg
from auvopt.baseline.schedule import (
    GEOM_EPS,
    LegResult,
    Move,
    Primitive,
    earliest_arrival,
    schedule,
)
from auvopt.baseline.torpedo import torpedo_leg
from auvopt.errors import InfeasibleMission
from auvopt.mission import leg_label, validate_mission
from auvopt.trajectory import Status, Trajectory, make_attitude_knots
from auvopt.vehicle import Kind, Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["LEG_RULES", "check_path", "initial_heading", "leg_earliest_arrival"]

LEG_RULES: dict[Kind, Callable[[Vehicle, Leg], list[Primitive]]] = {
    Kind.HOVER: hover_leg,
    Kind.TORPEDO: torpedo_leg,
    Kind.GLIDER: glider_leg,
}
"""The rule of each kind that turns a leg into holds and moves, one line per kind."""


def initial_heading(waypoints: Sequence[Waypoint]) -> float:
    """Yaw at the start: toward the first waypoint not straight above/below the start
    (0 when every waypoint is) [rad]."""
    w0 = waypoints[0]
    for w in waypoints[1:]:
        if math.hypot(w.x - w0.x, w.y - w0.y) > GEOM_EPS:
            return math.atan2(w.y - w0.y, w.x - w0.x)
    return 0.0


#: what every refusal of the rules says: it is a verdict on the rules, not on the mission
RULES_CANNOT = "the paper's rules cannot fly this (docs/models.md §2; auvopt.plan may)"


def _with_leg(err: InfeasibleMission, leg: int, label: str) -> InfeasibleMission:
    """The refusal of a leg's rule, naming the leg and saying it is the rules'."""
    text = str(err) if err.leg is not None else f"{label}: {err}"
    return InfeasibleMission(f"{text}; {RULES_CANNOT}", limit=err.limit, value=err.value,
                             bound=err.bound, leg=leg if err.leg is None else err.leg,
                             earliest_arrival=err.earliest_arrival)


def _check_depths(vehicle: Vehicle, prims: list[Primitive], i: int, label: str) -> None:
    """Every point a leg's manoeuvres reach lies in ``0 <= z <= max_depth`` (checked
    before the timing: a leg that breaks the surface does so at any arrival time)."""
    for p in prims:
        z = p.target[2] if isinstance(p, Move) else None
        if z is not None and not 0.0 <= z <= vehicle.max_depth:
            name, bound = ("surface", 0.0) if z < 0 else ("max_depth", vehicle.max_depth)
            raise InfeasibleMission(
                f"{vehicle.name}, {label}: the manoeuvre reaches depth z={z:.6g} m outside "
                f"[0, {vehicle.max_depth:g}] m ({name})", limit=name, value=z, bound=bound,
                leg=i)


def _plan_leg(vehicle: Vehicle, wps: Sequence[Waypoint], i: int, yaw: float,
              pitch: float, t_end: float) -> LegResult:
    a, b = wps[i], wps[i + 1]
    label = leg_label(wps, i)
    leg = Leg(a.position, b.position, yaw, first=(i == 0))
    try:
        prims = LEG_RULES[vehicle.kind](vehicle, leg)
        _check_depths(vehicle, prims, i, label)
        return schedule(vehicle, prims, a.position, float(a.t), t_end,  # type: ignore[arg-type]
                        yaw, pitch, i, label)
    except InfeasibleMission as err:
        raise _with_leg(err, i, label) from None


def leg_earliest_arrival(vehicle: Vehicle, p0: Waypoint, p1: Waypoint, yaw: float,
                         first: bool = False) -> float:
    """Earliest time [s] the baseline reaches ``p1`` from ``p0`` (at ``p0.t``) with heading
    ``yaw``: every fixed manoeuvre plus each flexible move at its top speed."""
    prims = LEG_RULES[vehicle.kind](vehicle, Leg(p0.position, p1.position, yaw, first=first))
    return earliest_arrival(prims, p0.position, float(p0.t))  # type: ignore[arg-type]


def check_path(vehicle: Vehicle, waypoints: Sequence[Waypoint]) -> Trajectory:
    """Rule-based trajectory through timed waypoints (the paper's ``CheckPath``).

    Each leg ``S = (t0, p0) -> E = (t1, p1)`` is flown with the fixed pattern of the
    vehicle's kind (dive, rotate, go straight; see :func:`auvopt.baseline.hover.hover_leg`,
    :func:`~auvopt.baseline.torpedo.torpedo_leg`, :func:`~auvopt.baseline.glider.glider_leg`),
    every manoeuvre at its maximum rate; the heading carries over between legs and the
    vehicle starts pointing at its first destination, pitch 0, at rest. Energy is
    ``sum of P(v) * duration`` over the straight segments, plus the yaw power
    ``k_yaw*|r|^3 * duration`` of every rotation (``r`` the rate its attitude knots show,
    ``max_yaw_rate``), plus ``hotel_power * duration``. The vehicle's
    ``max_acceleration`` and ``max_deceleration`` are ignored (every speed changes at
    once): with finite ones the baseline is not a feasible fallback of the optimiser.

    Parameters
    ----------
    vehicle : Vehicle
    waypoints : sequence of Waypoint
        At least two, every time given and strictly increasing, ``0 <= z <= max_depth``.

    Returns
    -------
    Trajectory
        ``status="baseline"``; its waypoints are exactly the baseline's points, each with
        the action that starts there (``"stop"`` last). Verified by
        :func:`auvopt.verify.verify` before it is returned (without the acceleration
        bounds, which the rules ignore).

    Raises
    ------
    InvalidInput
        Malformed waypoints.
    InfeasibleMission
        A waypoint outside the depth envelope (no trajectory reaches it); or the paper's
        rules cannot fly a leg, which says nothing of other trajectories (the message says
        so): the error names the limit, both numbers, the leg, and for an early arrival
        the earliest arrival the rules can make (``err.earliest_arrival``).

    Examples
    --------
    The paper's Remus leg: the rules pitch down, dive at the pitch limit past the stop,
    reset the pitch, turn round and come back:

    >>> import auvopt
    >>> remus = auvopt.load_vehicle("remus")
    >>> mission = [auvopt.Waypoint(t=0.0, x=0.0, y=0.0, z=0.0),
    ...            auvopt.Waypoint(t=200.0, x=15.0, y=0.0, z=40.0)]
    >>> base = auvopt.check_path(remus, mission)
    >>> base.actions
    ['set pitch', 'go straight', 'set pitch', 'set yaw', 'go straight', 'stop']
    >>> print(f"{base.energy:.1f} J")
    10978.2 J

    An arrival too early for the rules raises, naming the limit and the earliest arrival
    they can make:

    >>> early = [mission[0], auvopt.Waypoint(t=5.0, x=15.0, y=0.0, z=40.0)]
    >>> try:
    ...     auvopt.check_path(remus, early)
    ... except auvopt.InfeasibleMission as err:
    ...     print(err.limit, f"{err.earliest_arrival:.1f} s")
    arrival_time 41.0 s
    """
    from auvopt.verify import verify  # the checker is independent of this module

    wps = validate_mission(vehicle, waypoints)
    yaw, pitch = initial_heading(wps), 0.0
    knots: list[tuple[float, float, float]] = [(float(wps[0].t), yaw, pitch)]  # type: ignore[arg-type]
    starts: list[tuple[float, tuple[float, float, float], str]] = []
    resets: list[float] = []
    energy = 0.0
    for i in range(len(wps) - 1):
        t_end = float(wps[i + 1].t)  # type: ignore[arg-type]
        res = _plan_leg(vehicle, wps, i, yaw, pitch, t_end)
        starts += res.starts
        knots += res.knots
        energy += res.energy
        yaw, pitch = res.yaw, res.pitch
        if vehicle.model.pitch_state and pitch != 0.0 and i < len(wps) - 2:
            knots.append((t_end, yaw, 0.0))  # the reset whose time the set-pitch hold paid
            resets.append(t_end)
            pitch = 0.0
    duration = float(wps[-1].t) - float(wps[0].t)  # type: ignore[arg-type]
    energy += vehicle.hotel_power * duration
    if energy > vehicle.battery_capacity:
        raise InfeasibleMission(
            f"{vehicle.name}: the baseline needs {energy:.6g} J, more than the battery's "
            f"{vehicle.battery_capacity:.6g} J; {RULES_CANNOT}", limit="battery", value=energy,
            bound=vehicle.battery_capacity)
    points = [Waypoint(t, *p) for t, p, _ in starts] + [wps[-1]]
    traj = Trajectory(
        waypoints=points, actions=[a for _, _, a in starts] + ["stop"], energy=energy,
        status=Status.BASELINE, vehicle=vehicle.name, planner="baseline",
        attitude_knots=make_attitude_knots(knots), lumped_pitch_resets=tuple(resets),
        message="rule-based baseline (Franchi et al., WNS3 2018)",
    )
    # the rules ignore acceleration bounds, so they are not checked here
    checked = vehicle
    if math.isfinite(vehicle.max_acceleration) or math.isfinite(vehicle.max_deceleration):
        checked = replace(vehicle, max_acceleration=math.inf, max_deceleration=math.inf)
    verify(checked, traj, wps, allowed_pitch_jumps=resets).raise_if_failed()
    return traj


