"""The settings of ``auvopt plan`` beyond the waypoints: ``--mission FILE`` (its values
under the flags given), the vehicle overrides ``--hotel-power`` and ``--battery-wh``, and
the number types of those flags.
"""

from __future__ import annotations

import argparse
import math

from auvopt.cli.environment import parse_origin
from auvopt.cli.mission_file import OPTION_KEYS, read_mission
from auvopt.errors import InvalidInput
from auvopt.vehicle import Vehicle

__all__ = ["WH", "apply_mission_file", "non_negative", "positive_int", "positive_or_inf",
           "source_of", "with_overrides"]

WH = 3600.0
"""Joules per watt-hour (``--battery-wh`` is in Wh, ``Vehicle.battery_capacity`` in J)."""

_ENV_TEXT = ("current", "seabed", "min_altitude", "start")


def _float(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def non_negative(text: str) -> float:
    """A finite number >= 0 (argparse type)."""
    value = _float(text)
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text!r}")
    return value


def positive_or_inf(text: str) -> float:
    """A number > 0, ``inf`` allowed (argparse type)."""
    value = _float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0 (inf: unlimited), got {text!r}")
    return value


def positive_int(text: str) -> int:
    """An integer >= 1 (argparse type)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text!r}")
    return value


def source_of(args: argparse.Namespace, name: str) -> str:
    """How the user set option ``name``: its flag (``--max-iter``) or the mission file's
    key (``m.toml [options] max_iter``)."""
    from_file: dict[str, str] = getattr(args, "from_file", {})
    return from_file.get(name, "--" + name.replace("_", "-"))


def apply_mission_file(args: argparse.Namespace) -> None:
    """Fill ``args`` from ``--mission FILE``: its waypoints, and every setting no flag gave.

    Sets ``args.waypoint`` (in the plane), ``args.origin`` (the file's, or for lat/lon
    waypoints the first one's, unless ``--origin`` is given) and ``args.from_file``
    (option name to the file key it came from). Nothing happens without ``--mission``.

    Raises
    ------
    InvalidInput
        A malformed file (:func:`~auvopt.cli.mission_file.read_mission`), or ``--geo``
        with ``--mission``.
    """
    args.from_file = {}
    if args.mission is None:
        return
    if args.geo:
        raise InvalidInput("--geo: only for -w waypoints (a mission file gives lat, lon, "
                           "depth itself)")
    origin = None if args.origin is None else parse_origin(args.origin)
    mission = read_mission(args.mission, origin=origin)
    args.waypoint = mission.waypoints
    args.constraints = mission.constraints
    if args.origin is None and mission.origin is not None:
        args.origin = ",".join(repr(v) for v in mission.origin)
    for name in _ENV_TEXT:
        if getattr(args, name) is None:
            setattr(args, name, getattr(mission, name))
    if not args.avoid and mission.avoid:
        args.avoid = list(mission.avoid)
    for name in OPTION_KEYS:
        if name in mission.options and getattr(args, name) is None:
            setattr(args, name, mission.options[name])
            args.from_file[name] = f"{mission.path} [options] {name}"


def with_overrides(vehicle: Vehicle, args: argparse.Namespace) -> Vehicle:
    """``vehicle`` with ``hotel_power`` [W] and ``battery_wh`` [Wh, stored in J] applied."""
    overrides: dict[str, float] = {}
    if args.hotel_power is not None:
        overrides["hotel_power"] = float(args.hotel_power)
    if args.battery_wh is not None:
        overrides["battery_capacity"] = float(args.battery_wh) * WH
    return vehicle.with_options(**overrides) if overrides else vehicle
