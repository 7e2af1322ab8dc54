"""ns-3 export: waypoint files and ``ns3::WaypointMobilityModel`` (``docs/ns3.md``).

An auvopt :class:`~auvopt.Trajectory` is already in the form ns-3's
``WaypointMobilityModel`` moves through: timed positions with straight, constant-velocity
motion in 3-D between them. This module hands it over in two ways:

- :func:`write_waypoints` / :func:`load_waypoints`: a plain-text *waypoint file*, one
  waypoint per line, ``time x y z`` in seconds and metres, whitespace-separated, every
  number at full (``repr``) precision, ``#`` comment lines; read it in C++ into
  ``WaypointMobilityModel::AddWaypoint`` (``docs/ns3_waypoints.cc``) or back in Python;
- :func:`install`: add the waypoints to a ``WaypointMobilityModel`` through the ns-3
  Python bindings (the ``ns3`` wheel, ``pip install 'auvopt[ns3]'``). The bindings are
  imported on the first call only: the import takes about 10 s and the wheel is about
  0.5 GB installed.

Frame: the file and :func:`install` keep auvopt's frame unchanged, ``x``, ``y``
horizontal and ``z`` **depth, positive down** (``docs/models.md``, Conventions). ns-3
attaches no meaning to the axes of a ``Vector``; a scenario whose ``z`` points up must
negate ``z`` itself.

``Ns2MobilityHelper`` is no target: its ``setdest`` command is 2-D only and mishandles
depth changes.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from auvopt.environment.geo import GeoFrame
from auvopt.errors import AuvoptError, InvalidInput, one_line
from auvopt.output.thinning import thin
from auvopt.trajectory import Trajectory
from auvopt.waypoint import Waypoint

__all__ = [
    "FILE_KIND",
    "INSTALL_HINT",
    "Ns3Unavailable",
    "format_waypoints",
    "install",
    "load_waypoints",
    "write_waypoints",
]

FILE_KIND = "auvopt ns-3 waypoint file (ns3::WaypointMobilityModel)"
"""First comment line of every file :func:`write_waypoints` writes."""

INSTALL_HINT = "pip install 'auvopt[ns3]'"
"""How to get the ns-3 Python bindings."""

PathLike = str | os.PathLike[str]


class Ns3Unavailable(AuvoptError, ImportError):
    """The ns-3 Python bindings (``from ns import ns``) cannot be imported.

    Install them with ``pip install 'auvopt[ns3]'`` (the ``ns3`` wheel).
    """


def _import_ns() -> Any:
    """The ns-3 bindings' ``ns`` namespace, imported on first use.

    Raises
    ------
    Ns3Unavailable
        If ``from ns import ns`` fails: not installed, or installed but failing to load
        (the wheel's loader raises a plain ``Exception``, e.g. when it finds a second
        ns-3 build under the current directory, ``PATH`` or ``LD_LIBRARY_PATH``).
    """
    try:
        from ns import ns
    except ImportError as exc:
        raise Ns3Unavailable(
            f"the ns-3 Python bindings are not installed ({type(exc).__name__}: {exc}); "
            f"install them with: {INSTALL_HINT}") from exc
    except Exception as exc:  # the wheel's loader raises bare Exception
        raise Ns3Unavailable(
            f"the ns-3 Python bindings failed to load ({type(exc).__name__}: "
            f"{one_line(str(exc))})") from exc
    return ns


# ----------------------------------------------------------------------------------------
# waypoint files


def _header(traj: Trajectory, tolerance: float | None, n_original: int,
            origin: GeoFrame | None = None) -> list[str]:
    """The ``#`` comment lines that open a waypoint file."""
    from auvopt import __version__

    lines = [
        FILE_KIND,
        "format: one waypoint per line: time x y z (whitespace-separated)",
        "units: time [s], x y z [m]",
        "frame: x, y horizontal; z depth, positive down (sea surface z = 0)",
        *([] if origin is None else [
            f"origin: lat {origin.lat0!r} deg, lon {origin.lon0!r} deg (x east, y north: "
            "azimuthal equidistant projection of WGS 84 about it)"]),
        "motion: straight lines at constant velocity between waypoints",
        f"vehicle: {traj.vehicle}",
        f"planner: {traj.planner}",
        f"status: {traj.status}",
        f"energy: {float(traj.energy)!r} J",
        f"duration: {traj.duration!r} s",
        f"waypoints: {len(traj.waypoints)}",
    ]
    if tolerance is not None:
        lines.append(f"thinned: tolerance {tolerance!r} m, {len(traj.waypoints)} of "
                     f"{n_original} waypoints kept")
    if traj.message:
        lines.append(f"message: {one_line(traj.message)}")
    lines.append(f"auvopt: {__version__}")
    return [f"# {line}" for line in lines]


def _check_ns3_times(waypoints: Sequence[Waypoint], where: str) -> list[float]:
    """The waypoint times [s]; each must exist and be later than the one before.

    ns-3 aborts the process on waypoints that are not in strictly increasing time order.
    """
    times: list[float] = []
    for i, w in enumerate(waypoints):
        if w.t is None:
            raise InvalidInput(f"{where}: waypoint {i} has no time (free arrival time)")
        if times and not w.t > times[-1]:
            raise InvalidInput(
                f"{where}: waypoint {i} at t={w.t!r} s is not later than waypoint {i - 1} "
                f"at t={times[-1]!r} s (ns-3 needs strictly increasing times)")
        times.append(float(w.t))
    if not times:
        raise InvalidInput(f"{where}: no waypoints")
    return times


def write_waypoints(
    trajectory: Trajectory,
    path: PathLike,
    *,
    tolerance: float | None = None,
    origin: GeoFrame | None = None,
) -> Path:
    """Write a trajectory as an ns-3 waypoint file.

    The file has ``#`` comment lines (what the file is, units, frame, vehicle, planner,
    status, energy [J], duration [s], number of waypoints, the thinning if any, the
    trajectory's message, the auvopt version), then one line ``time x y z`` per
    waypoint: time [s], position [m] (``z`` depth, positive down), each number written
    as Python's ``repr`` of the float, so that reading it back gives the very same
    float.

    Parameters
    ----------
    trajectory : Trajectory
        A planned trajectory (baseline or NLP).
    path : str or os.PathLike
        The file to create or overwrite.
    tolerance : float or None
        If given, write :func:`auvopt.output.thinning.thin` ``(trajectory, tolerance)``
        instead: the fewest waypoints within ``tolerance`` metres of the trajectory at
        every time. None (default) writes every waypoint.
    origin : GeoFrame, optional
        The plane's geographic origin, written as an ``origin:`` comment line.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InvalidInput
        If the waypoint times are not strictly increasing (ns-3 would abort), or
        ``tolerance`` is negative or not finite.
    OSError
        If the file cannot be written.
    """
    text = format_waypoints(trajectory, tolerance=tolerance, origin=origin)
    out = Path(path)
    with out.open("w", encoding="utf-8", newline="\n") as stream:
        stream.write(text)
    return out


def format_waypoints(trajectory: Trajectory, *, tolerance: float | None = None,
                     origin: GeoFrame | None = None) -> str:
    """The text of the ns-3 waypoint file :func:`write_waypoints` writes (newline-terminated).

    Raises
    ------
    InvalidInput
        As :func:`write_waypoints`.
    """
    traj = trajectory if tolerance is None else thin(trajectory, tolerance)
    _check_ns3_times(traj.waypoints, f"trajectory of {traj.vehicle}")
    lines = _header(traj, tolerance, len(trajectory.waypoints), origin)
    lines += [f"{float(w.t)!r} {w.x!r} {w.y!r} {w.z!r}"  # type: ignore[arg-type]
              for w in traj.waypoints]
    return "\n".join(lines) + "\n"


def _parse_line(text: str, where: str) -> Waypoint:
    """One ``time x y z`` line (comment already stripped) as a :class:`Waypoint`."""
    fields = text.split()
    if len(fields) != 4:
        raise InvalidInput(
            f"{where}: expected 4 numbers 'time x y z', got {len(fields)} field(s): {text!r}")
    try:
        t, x, y, z = (float(f) for f in fields)
    except ValueError:
        raise InvalidInput(f"{where}: not a number in {text!r}") from None
    if not all(math.isfinite(v) for v in (t, x, y, z)):
        raise InvalidInput(f"{where}: not a finite number in {text!r}")
    return Waypoint(t, x, y, z)


def load_waypoints(path: PathLike) -> list[Waypoint]:
    """Read an ns-3 waypoint file (as written by :func:`write_waypoints`).

    Blank lines are skipped, and so is everything from a ``#`` to the end of its line.
    Every other line must be four numbers ``time x y z`` (time [s], position [m]),
    separated by whitespace, with strictly increasing times.

    Parameters
    ----------
    path : str or os.PathLike
        The waypoint file.

    Returns
    -------
    list of Waypoint
        In file order, at least one.

    Raises
    ------
    InvalidInput
        If a line is malformed (not four numbers, not finite, time not later than the
        line before), the file is not UTF-8 text, or it has no waypoint. The message
        names the file, the line number and the line's text.
    OSError
        If the file cannot be read.
    """
    src = Path(path)
    try:
        text = src.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise InvalidInput(f"{src}: not a UTF-8 text file ({exc})") from None
    waypoints: list[Waypoint] = []
    last: tuple[int, float] | None = None
    for lineno, line in enumerate(text.splitlines(), start=1):
        body = line.split("#", 1)[0].strip()
        if not body:
            continue
        where = f"{src}, line {lineno}"
        w = _parse_line(body, where)
        t = float(w.t)  # type: ignore[arg-type]
        if last is not None and not t > last[1]:
            raise InvalidInput(
                f"{where}: time {t!r} s is not later than {last[1]!r} s on line {last[0]} "
                f"(ns-3 needs strictly increasing times): {body!r}")
        waypoints.append(w)
        last = (lineno, t)
    if not waypoints:
        raise InvalidInput(f"{src}: no waypoints (every line is blank or a comment)")
    return waypoints


# ----------------------------------------------------------------------------------------
# ns-3 Python bindings


def _time_steps(ns: Any, times: Sequence[float]) -> list[Any]:
    """``ns.Seconds(t)`` for every time, checked to be strictly increasing in ns-3 steps.

    ns-3 rounds times to its resolution (1 ns by default); two waypoints closer than that
    would collide and make ns-3 abort.
    """
    out = [ns.Seconds(t) for t in times]
    steps = [int(t.GetTimeStep()) for t in out]
    for i in range(1, len(steps)):
        if steps[i] <= steps[i - 1]:
            raise InvalidInput(
                f"waypoints {i - 1} and {i} (t={times[i - 1]!r} s, t={times[i]!r} s) fall "
                "on the same ns-3 time step (resolution too coarse)")
    return out


def _check_model(ns: Any, model: Any, first: Any, start: float) -> None:
    """Refuse what would make ns-3 abort: a model with pending waypoints at or after the
    first new one, or a start before the simulator's current time."""
    if not hasattr(model, "AddWaypoint"):
        raise InvalidInput(
            f"{type(model).__name__} is not an ns3::WaypointMobilityModel (no AddWaypoint)")
    now = ns.Simulator.Now()
    if int(first.GetTimeStep()) < int(now.GetTimeStep()):
        raise InvalidInput(
            f"the trajectory starts at t={start!r} s, before the simulator's current time "
            f"{now.GetSeconds()!r} s")
    left = int(model.WaypointsLeft())
    if left > 0:
        raise InvalidInput(
            f"the mobility model still holds {left} pending waypoint(s); install into a "
            "fresh WaypointMobilityModel (ns-3 aborts on waypoints out of time order)")
    pending = model.GetNextWaypoint().time
    if int(pending.GetTimeStep()) >= int(first.GetTimeStep()):
        raise InvalidInput(
            f"the mobility model's next waypoint at t={pending.GetSeconds()!r} s is not "
            f"before the trajectory's start t={start!r} s")


def install(trajectory: Trajectory | Sequence[Waypoint], mobility_model: Any) -> int:
    """Add every waypoint to an ns-3 ``WaypointMobilityModel``.

    For each waypoint ``(t, x, y, z)``: ``mobility_model.AddWaypoint(ns.Waypoint(
    ns.Seconds(t), ns.Vector(x, y, z)))``, in auvopt's frame (``z`` depth, positive
    down). The model then moves exactly like :meth:`~auvopt.Trajectory.positions` (straight,
    constant-velocity segments), up to ns-3's time resolution (1 ns by default). It
    stays at the first waypoint before its time and at the last one after.

    Parameters
    ----------
    trajectory : Trajectory or sequence of Waypoint
        What to install: a trajectory (e.g. :func:`auvopt.output.thinning.thin`'s result) or
        waypoints (e.g. from :func:`load_waypoints`), with strictly increasing times
        [s] not before the simulator's current time.
    mobility_model : ns.WaypointMobilityModel
        A ``Ptr<WaypointMobilityModel>`` of the ns-3 Python bindings, e.g.
        ``ns.CreateObject[ns.WaypointMobilityModel]()``, with no pending waypoints.

    Returns
    -------
    int
        The number of waypoints added.

    Raises
    ------
    Ns3Unavailable
        If the ns-3 Python bindings are not installed (``pip install 'auvopt[ns3]'``).
    InvalidInput
        If a time is missing or not strictly increasing (also after ns-3's rounding),
        the first time is before the simulator's current time, the model has pending
        waypoints at or after the first new one, or it is not a waypoint model. Nothing
        is added then: ns-3 itself would abort the process.
    """
    waypoints = list(trajectory.waypoints if isinstance(trajectory, Trajectory)
                     else trajectory)
    if not all(isinstance(w, Waypoint) for w in waypoints):
        raise InvalidInput("install() needs a Trajectory or a sequence of Waypoint")
    times = _check_ns3_times(waypoints, "install")
    ns = _import_ns()
    ns_times = _time_steps(ns, times)
    _check_model(ns, mobility_model, ns_times[0], times[0])
    for t, w in zip(ns_times, waypoints, strict=True):
        mobility_model.AddWaypoint(ns.Waypoint(t, ns.Vector(w.x, w.y, w.z)))
    return len(waypoints)
