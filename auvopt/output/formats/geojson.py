"""GeoJSON (RFC 7946): the track and the waypoints on a map (``docs/exports.md``).

One ``FeatureCollection``: a ``LineString`` feature (the track) and one ``Point`` feature
per waypoint of the trajectory. Positions are ``[longitude, latitude, elevation]``
(RFC 7946 §3.1.1: longitude first) in degrees WGS 84, from the plane through
:meth:`GeoFrame.to_geo <auvopt.environment.geo.GeoFrame.to_geo>`; the elevation [m] is
``-depth``, so it is negative under water. RFC 7946 reads the third number as the
height above the ellipsoid: here it is relative to the sea surface (the geoid), as a
depth is. Numbers are written at full precision, so the points project back onto the
plane to well below a micrometre.

With an environment whose seabed reaches the surface, land follows as one feature
(``kind`` ``"land"``), a ``Polygon`` or ``MultiPolygon`` at the surface
(:func:`~auvopt.output.formats.land.land_polygons`; none without ``contourpy``).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from datetime import datetime
from typing import Any

from auvopt.constraints import Constraint
from auvopt.environment import Environment
from auvopt.environment.geo import GeoFrame
from auvopt.output.formats.common import (
    Origin,
    Start,
    constraint_lines,
    geo_positions,
    iso_time,
    map_inputs,
)
from auvopt.output.formats.land import LandPolygon, land_polygons
from auvopt.trajectory import Trajectory

__all__ = ["geojson_document", "to_geojson"]


def _positions(frame: GeoFrame, points: Any) -> list[list[float]]:
    """``[lon, lat, -depth]`` of plane points (n, 3)."""
    return [list(p) for p in geo_positions(frame, points)]


def _marks(traj: Trajectory, frame: GeoFrame, epoch: datetime | None) -> list[dict[str, Any]]:
    """One Point feature per waypoint."""
    out = []
    coords = _positions(frame, traj.points)
    for k, (t, z, action, xyz) in enumerate(zip(traj.times, traj.points[:, 2], traj.actions,
                                                coords)):
        props: dict[str, Any] = {"index": k, "time_s": float(t), "depth_m": float(z),
                                 "action": action}
        if epoch is not None:
            props["datetime"] = iso_time(epoch, float(t))
        out.append({"type": "Feature", "geometry": {"type": "Point", "coordinates": xyz},
                    "properties": props})
    return out


def _land(polygons: list[LandPolygon]) -> list[dict[str, Any]]:
    """The land as one Polygon or MultiPolygon feature at the surface (none without)."""
    if not polygons:
        return []
    coords = [[[[lon, lat, 0.0] for lon, lat in ring] for ring in poly] for poly in polygons]
    geometry = ({"type": "Polygon", "coordinates": coords[0]} if len(coords) == 1
                else {"type": "MultiPolygon", "coordinates": coords})
    return [{"type": "Feature", "properties": {"name": "land", "kind": "land"},
             "geometry": geometry}]


def geojson_document(traj: Trajectory, origin: Origin | None, *, dt: float | None = None,
                     tolerance: float | None = None, start: Start | None = None,
                     constraints: Sequence[Constraint] | None = None,
                     environment: Environment | None = None) -> dict[str, Any]:
    """The GeoJSON FeatureCollection as a dict (see :func:`to_geojson`)."""
    frame, epoch, samples, info = map_inputs(traj, origin, "GeoJSON", dt=dt,
                                             tolerance=tolerance, start=start)
    line = {**info, "name": "track", "times_s": [float(t) for t in samples.times]}
    if epoch is not None:
        line["start"] = iso_time(epoch, samples.times[0])
    features = [{"type": "Feature", "properties": line,
                 "geometry": {"type": "LineString",
                              "coordinates": _positions(frame, samples.points)}},
                *_marks(samples.trajectory, frame, epoch),
                *({"type": "Feature", "properties": {"name": label, "kind": "constraint"},
                   "geometry": {"type": "LineString", "coordinates": [list(p) for p in line]}}
                  for label, line in constraint_lines(frame, constraints)),
                *_land(land_polygons(environment, frame, samples.points))]
    # "properties" and "origin" at the top are foreign members (RFC 7946 §6.1)
    return {"type": "FeatureCollection", "properties": info,
            "origin": {"lat": frame.lat0, "lon": frame.lon0}, "features": features}


def to_geojson(traj: Trajectory, origin: Origin | None, *, dt: float | None = None,
               tolerance: float | None = None, start: Start | None = None,
               constraints: Sequence[Constraint] | None = None,
               environment: Environment | None = None) -> str:
    """The trajectory as a GeoJSON FeatureCollection (RFC 7946).

    Parameters
    ----------
    traj : Trajectory
    origin : GeoFrame or (lat, lon)
        The geographic origin of the plane [deg] (``x`` east, ``y`` north of it).
    dt : float, optional
        Sample the track every ``dt`` seconds instead of at the waypoints.
    tolerance : float, optional
        First thin the trajectory within this many metres
        (:func:`auvopt.output.thinning.thin`); the Point features are the kept waypoints.
    start : str, datetime or numpy.datetime64, optional
        The epoch of mission time 0 (ISO 8601, UTC when no zone is given): the features
        then also carry UTC times (``datetime``, ``start``).
    constraints : sequence of Constraint, optional
        Drawn as ``LineString`` features (``name`` the constraint's label, ``kind``
        ``"constraint"``) of their outlines at the surface.
    environment : Environment, optional
        Where its seabed reaches the surface, the land is drawn as one feature (``name``
        and ``kind`` ``"land"``): a ``Polygon`` or ``MultiPolygon`` at elevation 0, lakes
        as holes (:func:`~auvopt.output.formats.land.land_polygons`: the contour of the
        floor at ``LAND_CLEARANCE`` round the track; left out when ``contourpy`` is
        not installed).

    Returns
    -------
    str
        The document, indented, newline-terminated. The ``LineString`` feature holds
        ``vehicle``, ``planner``, ``status``, ``energy_J`` [J], ``duration_s`` [s], ``name``
        and ``times_s`` (the time [s] of each position); each ``Point`` feature ``index``,
        ``time_s`` [s], ``depth_m`` [m, positive down] and ``action``. Coordinates are
        ``[lon, lat, -depth]`` [deg, deg, m].

    Raises
    ------
    InvalidInput
        Without an origin (a map format needs the origin of the local frame), or with a
        bad ``dt``, ``tolerance`` or ``start``.
    """
    doc = geojson_document(traj, origin, dt=dt, tolerance=tolerance, start=start,
                           constraints=constraints, environment=environment)
    return json.dumps(doc, indent=2, allow_nan=False) + "\n"
