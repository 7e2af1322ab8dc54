"""What every mission format needs: the samples, the origin, the start epoch.

Frames (``docs/models.md``, Conventions): ``x`` east, ``y`` north [m], ``z`` depth [m]
positive down. The map formats place the plane on the Earth with a
:class:`~auvopt.environment.geo.GeoFrame` (``docs/ocean_data.md`` §1) and write heights
as ``-depth`` [m] relative to the sea surface.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from datetime import UTC, datetime, timedelta
from typing import Any

import numpy as np
from numpy.typing import NDArray

from auvopt.constraints import Constraint, check_constraints
from auvopt.environment.geo import GeoFrame
from auvopt.errors import InvalidInput
from auvopt.output.document import number
from auvopt.output.thinning import thin
from auvopt.trajectory import Trajectory

__all__ = ["MAX_SAMPLES", "Origin", "Start", "Track", "constraint_lines", "geo_positions",
           "iso_time",
           "map_inputs", "need_origin", "start_epoch", "stays", "summary", "track"]

FloatArray = NDArray[np.float64]
Origin = GeoFrame | tuple[float, float]
"""The geographic origin of the plane: a GeoFrame or ``(lat, lon)`` [deg]."""
Start = str | datetime | np.datetime64
"""A start epoch: ISO 8601 text (``"2026-03-01T06:00Z"``), a datetime (naive = UTC) or
a ``numpy.datetime64``."""

MAX_SAMPLES = 1_000_000
"""Most samples a ``dt`` resampling may make."""


@dataclasses.dataclass(frozen=True)
class Track:
    """The trajectory as a format writes it.

    Attributes
    ----------
    trajectory : Trajectory
        The trajectory itself, thinned when a tolerance was given: its waypoints (and
        actions) are the marks of the map formats.
    times : ndarray, shape (n,)
        Times of the track's samples [s]: the waypoint times, or every ``dt``.
    points : ndarray, shape (n, 3)
        Positions x, y, z [m] at ``times``.
    """

    trajectory: Trajectory
    times: FloatArray
    points: FloatArray


def _sample_times(traj: Trajectory, dt: float) -> FloatArray:
    """``t0, t0 + dt, ...`` and the end time [s]."""
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not math.isfinite(dt) \
            or dt <= 0:
        raise InvalidInput(f"dt must be a finite number of seconds > 0, got {dt!r}")
    count = math.floor(traj.duration / dt) + 2
    if count > MAX_SAMPLES:
        raise InvalidInput(f"dt = {dt:g} s makes {count} samples of a {traj.duration:g} s "
                           f"trajectory, more than {MAX_SAMPLES}: choose a larger dt")
    times = traj.start_time + dt * np.arange(count - 1, dtype=float)
    times = times[times < traj.end_time - 1e-9 * max(1.0, abs(traj.end_time))]
    out: FloatArray = np.append(times, traj.end_time)
    return out


def track(traj: Trajectory, *, dt: float | None = None, tolerance: float | None = None
          ) -> Track:
    """The samples of a format.

    Parameters
    ----------
    traj : Trajectory
    dt : float, optional
        Resample the track every ``dt`` seconds (the end time included); default: the
        trajectory's own waypoints.
    tolerance : float, optional
        First thin the trajectory to the fewest waypoints within this many metres of it
        at every time (:func:`auvopt.output.thinning.thin`).

    Raises
    ------
    InvalidInput
        If ``dt`` is not positive or makes more than :data:`MAX_SAMPLES` samples, or the
        tolerance is negative.
    """
    if not isinstance(traj, Trajectory):
        raise InvalidInput(f"expected a Trajectory, got {type(traj).__name__}")
    kept = traj if tolerance is None else thin(traj, tolerance)
    if dt is None:
        return Track(kept, kept.times, kept.points)
    times = _sample_times(kept, dt)
    return Track(kept, times, kept.positions(times))


def stays(points: FloatArray) -> list[tuple[int, int]]:
    """Runs ``(first, last)`` of consecutive points at one position (to 1e-9 m).

    ``points`` has shape (n, d): pass ``[:, :2]`` for the horizontal position only. A
    hold in place (an attitude change, a wait) becomes one run.
    """
    runs = [[0, 0]]
    for k in range(1, len(points)):
        if float(np.linalg.norm(points[k] - points[runs[-1][1]])) <= 1e-9:
            runs[-1][1] = k
        else:
            runs.append([k, k])
    return [(a, b) for a, b in runs]


def need_origin(origin: Origin | None, fmt: str) -> GeoFrame:
    """The origin as a GeoFrame; InvalidInput when a map format has none."""
    if origin is None:
        raise InvalidInput(
            f"{fmt} is a map format and needs the origin of the local frame: give "
            "origin=GeoFrame(lat, lon) or (lat, lon) [deg] (--origin LAT,LON or --geo on "
            "the command line)")
    if isinstance(origin, GeoFrame):
        return origin
    try:
        lat, lon = origin
    except (TypeError, ValueError):
        raise InvalidInput(f"origin must be a GeoFrame or (lat, lon), got {origin!r}") from None
    return GeoFrame(lat, lon)


def start_epoch(start: Start | None) -> datetime | None:
    """The start epoch as an aware UTC datetime (None stays None).

    Raises
    ------
    InvalidInput
        If the text is not an ISO 8601 time.
    """
    if start is None:
        return None
    if isinstance(start, np.datetime64):
        start = str(np.datetime_as_string(start, unit="us"))
    if isinstance(start, str):
        try:
            start = datetime.fromisoformat(start.strip())
        except ValueError:
            raise InvalidInput(f"start epoch {start!r} is not an ISO 8601 time such as "
                               "'2026-03-01T06:00Z'") from None
    if not isinstance(start, datetime):
        raise InvalidInput(f"start must be an ISO 8601 time or a datetime, got {start!r}")
    return start.replace(tzinfo=UTC) if start.tzinfo is None else start.astimezone(UTC)


def iso_time(epoch: datetime, t: float) -> str:
    """``epoch + t`` seconds as ISO 8601 UTC text, e.g. ``2026-03-01T06:00:12.5Z``."""
    when = epoch + timedelta(seconds=float(t))
    text = when.replace(tzinfo=None).isoformat(timespec="microseconds")
    return text.rstrip("0").rstrip(".") + "Z"


def summary(traj: Trajectory) -> dict[str, Any]:
    """Vehicle, planner, status, energy [J] and duration [s] as plain values."""
    return {"vehicle": traj.vehicle, "planner": traj.planner, "status": str(traj.status),
            "energy_J": number(traj.energy), "duration_s": number(traj.duration)}


def geo_positions(frame: GeoFrame, points: FloatArray) -> list[tuple[float, float, float]]:
    """``(lon, lat, -depth)`` [deg, deg, m] of plane points (n, 3), longitude first as the
    map formats write them."""
    lat, lon = frame.to_geo(points[:, 0], points[:, 1])
    return [(float(lo), float(la), 0.0 - float(z)) for la, lo, z in zip(lat, lon, points[:, 2])]


def constraint_lines(frame: GeoFrame, constraints: Sequence[Constraint] | None
                     ) -> list[tuple[str, list[tuple[float, float, float]]]]:
    """``(label, positions)`` of every outline of every constraint, at the surface:
    ``(lon, lat, 0)`` [deg, deg, m] (:func:`geo_positions`)."""
    out = []
    for c in check_constraints(constraints):
        for line in c.outline():
            xy = np.asarray(line, dtype=float).reshape(-1, 2)
            pts = np.column_stack([xy, np.zeros(len(xy))])
            out.append((c.label, geo_positions(frame, pts)))
    return out


def map_inputs(traj: Trajectory, origin: Origin | None, fmt: str, *, dt: float | None,
               tolerance: float | None, start: Start | None
               ) -> tuple[GeoFrame, datetime | None, Track, dict[str, Any]]:
    """What a map format with times draws: the origin, the start epoch, the samples and the
    :func:`summary`, checked in that order (so the first bad option is the one reported).

    Raises
    ------
    InvalidInput
        As :func:`need_origin`, :func:`start_epoch` and :func:`track`.
    """
    frame = need_origin(origin, fmt)
    epoch = start_epoch(start)
    return frame, epoch, track(traj, dt=dt, tolerance=tolerance), summary(traj)
