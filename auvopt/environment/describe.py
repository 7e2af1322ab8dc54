"""One line of text naming what an :class:`~auvopt.Environment` sets.

:func:`describe_environment` is the ``environment:`` line the command line prints with a
plan (``docs/environment_files.md``, what the commands print) and what the trajectory
files keep under ``environment`` (:func:`auvopt.output.document.to_document`). Lengths in m,
velocities in m/s, times in s.
"""

from __future__ import annotations

from typing import Any

from auvopt.environment.currents import (
    CurrentField,
    DepthProfileCurrent,
    GriddedCurrent,
    UniformCurrent,
)
from auvopt.environment.environment import Environment
from auvopt.environment.seabed import FlatSeabed, GriddedSeabed, Seabed, Seamount
from auvopt.environment.zones import Cylinder, Sphere, Zone

__all__ = ["describe_environment"]


def _span(axis: Any, unit: str) -> str:
    return f"{float(axis[0]):g}..{float(axis[-1]):g} {unit}"


def _describe_current(c: CurrentField) -> str:
    if isinstance(c, UniformCurrent):
        return f"uniform (u, v, w) = ({c.u:g}, {c.v:g}, {c.w:g}) m/s"
    if isinstance(c, DepthProfileCurrent):
        return f"depth profile at {c.z.size} depths (z {_span(c.z, 'm')})"
    if isinstance(c, GriddedCurrent):
        axes = [("x", c.x, "m"), ("y", c.y, "m"), ("z", c.z, "m")]
        if c.t is not None:
            axes.append(("t", c.t, "s"))
        nodes = "x".join(str(a.size) for _, a, _ in axes)
        spans = ", ".join(f"{n} {_span(a, u)}" for n, a, u in axes)
        return f"gridded on {nodes} nodes ({spans})"
    return type(c).__name__


def _describe_seabed(s: Seabed, min_altitude: float) -> str:
    if isinstance(s, FlatSeabed):
        text = f"flat at {s.water_depth:g} m"
    elif isinstance(s, Seamount):
        text = (f"seamount on {s.water_depth:g} m, {s.height:g} m high at ({s.x0:g}, "
                f"{s.y0:g}), radius {s.radius:g} m")
    elif isinstance(s, GriddedSeabed):
        text = (f"gridded on {s.x.size}x{s.y.size} nodes (depth "
                f"{float(s.depths.min()):g}..{float(s.depths.max()):g} m)")
    else:
        text = type(s).__name__
    return f"{text}, min altitude {min_altitude:g} m"


def _describe_zone(z: Zone) -> str:
    if isinstance(z, Sphere):
        shape = f"sphere at ({z.x:g}, {z.y:g}, {z.z:g})"
    elif not isinstance(z, Cylinder):
        shape = f"{type(z).__name__} at ({z.x:g}, {z.y:g})"
    else:
        depths = "" if not z.bounded else (
            f", z {'-inf' if z.z_min is None else f'{z.z_min:g}'}.."
            f"{'inf' if z.z_max is None else f'{z.z_max:g}'} m")
        shape = f"cylinder at ({z.x:g}, {z.y:g}){depths}"
    name = f"{z.name!r} " if z.name else ""
    return f"{name}{shape}, radius {z.radius:g} m + margin {z.margin:g} m"


def describe_environment(env: Environment) -> str:
    """One line naming what ``env`` sets: current, seabed and no-go zones.

    Parameters
    ----------
    env : Environment
        The environment to describe (lengths in m, velocities in m/s).

    Returns
    -------
    str
        For example ``"current uniform (u, v, w) = (0, 0.3, 0) m/s; seabed flat at 60 m,
        min altitude 5 m"``; ``"calm"`` when nothing is set.
    """
    parts: list[str] = []
    if env.current is not None:
        parts.append(f"current {_describe_current(env.current)}")
    if env.seabed is not None:
        parts.append(f"seabed {_describe_seabed(env.seabed, env.min_altitude)}")
    if env.zones:
        parts.append(f"{len(env.zones)} no-go zone(s): "
                     + ", ".join(_describe_zone(z) for z in env.zones))
    return "; ".join(parts) or "calm"
