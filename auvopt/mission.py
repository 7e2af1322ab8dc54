"""Validation of user missions (shared by every planner)."""

from __future__ import annotations

from collections.abc import Sequence

from auvopt.errors import InfeasibleMission, InvalidInput
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["check_vehicle", "leg_label", "validate_mission"]


def check_vehicle(vehicle: object) -> Vehicle:
    """``vehicle`` if it is a :class:`~auvopt.Vehicle`.

    Raises
    ------
    InvalidInput
        For anything else, naming its type (a name given where the loaded vehicle is
        expected, or the arguments in the wrong order).
    """
    if not isinstance(vehicle, Vehicle):
        raise InvalidInput(f"vehicle must be a Vehicle (auvopt.load_vehicle), got "
                           f"{type(vehicle).__name__}")
    return vehicle


def leg_label(waypoints: Sequence[Waypoint], leg: int) -> str:
    """``"leg 0 ((0, 0, 0) at t=0 -> (15, 0, 40) at t=200)"`` for messages."""
    a, b = waypoints[leg], waypoints[leg + 1]

    def fmt(w: Waypoint) -> str:
        when = "free" if w.t is None else f"{w.t:g}"
        return f"({w.x:g}, {w.y:g}, {w.z:g}) at t={when}"

    return f"leg {leg} ({fmt(a)} -> {fmt(b)})"


def validate_mission(
    vehicle: Vehicle, waypoints: Sequence[Waypoint], *, require_times: bool = True
) -> list[Waypoint]:
    """Check a mission and return it as a list.

    Rules: at least two :class:`~auvopt.Waypoint` objects; the first has a time; given times
    strictly increase; when ``require_times`` every time is given; every depth satisfies
    ``0 <= z <= vehicle.max_depth``.

    Raises
    ------
    InvalidInput
        Malformed input (types, count, missing or non-increasing times).
    InfeasibleMission
        A waypoint outside the depth envelope (``limit="max_depth"`` or ``"surface"``).
    """
    check_vehicle(vehicle)
    if isinstance(waypoints, (str, bytes)) or not isinstance(waypoints, Sequence):
        raise InvalidInput(
            f"waypoints must be a sequence of Waypoint, got {type(waypoints).__name__}")
    wps = list(waypoints)
    if len(wps) < 2:
        raise InvalidInput(f"a mission needs at least 2 waypoints, got {len(wps)}")
    for i, w in enumerate(wps):
        if not isinstance(w, Waypoint):
            raise InvalidInput(f"waypoint {i} must be a Waypoint, got {type(w).__name__}")
    if wps[0].t is None:
        raise InvalidInput("the first waypoint needs a time (t=None is only for later ones)")
    if require_times:
        for i, w in enumerate(wps):
            if w.t is None:
                raise InvalidInput(f"waypoint {i} has no time; this planner needs every time")
    last_t, last_i = wps[0].t, 0
    for i, w in enumerate(wps[1:], start=1):
        if w.t is None:
            continue
        if not w.t > last_t:
            raise InvalidInput(
                f"waypoint times must increase: waypoint {i} t={w.t:g} s is not after "
                f"waypoint {last_i} t={last_t:g} s"
            )
        last_t, last_i = w.t, i
    for i, w in enumerate(wps):
        if w.z < 0.0:
            raise InfeasibleMission(
                f"waypoint {i} depth z={w.z:g} m is above the sea surface (z >= 0)",
                limit="surface", value=w.z, bound=0.0,
            )
        if w.z > vehicle.max_depth:
            raise InfeasibleMission(
                f"waypoint {i} depth z={w.z:g} m exceeds {vehicle.name}'s max_depth "
                f"{vehicle.max_depth:g} m",
                limit="max_depth", value=w.z, bound=vehicle.max_depth,
            )
    return wps
