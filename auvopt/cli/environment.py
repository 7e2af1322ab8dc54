"""The environment flags of ``auvopt plan`` and ``auvopt tradeoff``: ``--current``,
``--seabed``, ``--min-altitude``, ``--avoid``, and for ocean-model data ``--origin`` and
``--start`` (``docs/ocean_data.md``).

Flags only: the specs are parsed by :mod:`auvopt.cli.specs` (every form and
file layout in ``docs/environment_files.md``).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from auvopt.cli.specs import (
    AVOID_FORMS,
    CURRENT_FORMS,
    SEABED_FORMS,
    build_environment,
)
from auvopt.environment import Environment, with_constraints
from auvopt.environment.geo import GeoFrame
from auvopt.errors import InvalidInput
from auvopt.waypoint import Waypoint

__all__ = ["add_environment_arguments", "add_frame_arguments", "environment_from_args",
           "geo_frame", "geo_waypoints", "parse_origin"]


def parse_origin(text: str) -> tuple[float, float]:
    """``"LAT,LON"`` [deg] as a pair (InvalidInput naming ``--origin`` otherwise)."""
    fields = text.split(",")
    try:
        lat, lon = (float(f) for f in fields)
    except ValueError:
        raise InvalidInput(f"--origin {text!r}: expected LAT,LON in degrees") from None
    GeoFrame(lat, lon)  # the range checks
    return lat, lon


def geo_frame(args: argparse.Namespace) -> GeoFrame | None:
    """The plane's geographic origin: ``--origin``, else (with ``--geo``) the first
    waypoint's latitude and longitude; None when neither is given."""
    if args.origin is not None:
        return GeoFrame(*parse_origin(args.origin))
    if getattr(args, "geo", False) and args.waypoint:
        first = args.waypoint[0]
        return GeoFrame(first.x, first.y)
    return None


def geo_waypoints(waypoints: Sequence[Waypoint], frame: GeoFrame) -> list[Waypoint]:
    """``-w T,LAT,LON,DEPTH`` waypoints (parsed as ``t, x=lat, y=lon, z``) on the plane."""
    return frame.waypoints([(w.t, w.x, w.y, w.z) for w in waypoints])


def environment_from_args(args: argparse.Namespace) -> Environment | None:
    """The environment of the flags added by :func:`add_environment_arguments`.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``current``, ``seabed``, ``min_altitude`` (str or None) and
        ``avoid`` (list of str or None).

    Returns
    -------
    Environment or None
        None when no flag was given (still water, no seabed, no zones).

    Raises
    ------
    InvalidInput
        A bad spec (see :func:`~auvopt.cli.specs.build_environment`).
    """
    frame = geo_frame(args)
    origin = None if frame is None else (frame.lat0, frame.lon0)
    env = build_environment(args.current, args.seabed, args.min_altitude, args.avoid or (),
                            origin=origin, start=args.start)
    env = with_constraints(env, getattr(args, "constraints", ())) or env
    return None if env.is_calm else env


def add_frame_arguments(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--origin LAT,LON`` (the plane's geographic origin) and ``--start ISO8601``
    (mission time 0 on a NetCDF time axis), which :func:`geo_frame` and
    :func:`environment_from_args` read."""
    parser.add_argument("--origin", metavar="LAT,LON",
                        help="geographic origin of the x (east) / y (north) plane [deg], for "
                             "NetCDF grids in degrees (default with --geo: the first "
                             "waypoint)")
    parser.add_argument("--start", metavar="ISO8601",
                        help="mission time 0 on a NetCDF time axis, e.g. 2026-03-01T06:00Z "
                             "(default: the first time step)")


def add_environment_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--current``, ``--seabed``, ``--min-altitude`` and ``--avoid`` to ``parser``.

    The values stay text; :func:`environment_from_args` parses them (so that a bad file
    gets the full message, not argparse's ``invalid value``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The (sub-)command parser; the flags go into an ``environment`` argument group.
    """
    group = parser.add_argument_group(
        "environment", "currents, bathymetry and no-go zones (docs/environment_files.md)")
    group.add_argument("--current", metavar="SPEC", help=f"ocean current: {CURRENT_FORMS}")
    group.add_argument("--seabed", metavar="SPEC", help=f"seabed depth: {SEABED_FORMS}")
    group.add_argument("--min-altitude", metavar="M",
                       help="height to keep above the seabed [m] (needs --seabed)")
    group.add_argument("--avoid", action="append", metavar="SPEC",
                       help=f"no-go zone, repeatable: {AVOID_FORMS}")
    add_frame_arguments(group)
