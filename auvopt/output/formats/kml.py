"""KML (OGC KML 2.2): the track and the waypoints for Google Earth (``docs/exports.md``).

Plain KML 2.2 (namespace ``http://www.opengis.net/kml/2.2``, no ``gx:`` extension),
written with :mod:`xml.etree.ElementTree`. A ``Document`` holds a ``Placemark`` with the
track's ``LineString`` and a ``Folder`` of one ``Placemark`` per waypoint (a ``Point``,
with ``index``, ``time_s``, ``depth_m`` and ``action`` as ``ExtendedData``).

Coordinates are ``lon,lat,altitude`` tuples [deg, deg, m] with the altitude ``-depth``
and ``<altitudeMode>absolute</altitudeMode>`` (altitude relative to sea level). Google
Earth clamps a track below sea level to the ground (or the sea surface) unless its
altitude mode is ``absolute``; even then it draws it under the sea surface, visible only
with the surface made transparent or from below.

With a start epoch the waypoints carry a ``<TimeStamp>`` and the track a ``<TimeSpan>``
(UTC, ISO 8601), so Google Earth's time slider plays the mission.

With an environment whose seabed reaches the surface, a ``Folder`` ``land`` holds one
``Placemark`` per piece of land, a ``Polygon`` (lakes as ``innerBoundaryIs``) clamped to
the ground (:func:`~auvopt.output.formats.land.land_polygons`; none without
``contourpy``).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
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

__all__ = ["KML_NAMESPACE", "to_kml"]

KML_NAMESPACE = "http://www.opengis.net/kml/2.2"
"""The XML namespace of KML 2.2."""

ET.register_namespace("", KML_NAMESPACE)  # written as the default namespace, no prefix


def _tag(name: str) -> str:
    return f"{{{KML_NAMESPACE}}}{name}"


def _sub(parent: ET.Element, name: str, text: str | None = None) -> ET.Element:
    node = ET.SubElement(parent, _tag(name))
    if text is not None:
        node.text = text
    return node


def _coordinates(frame: GeoFrame, points: Any) -> str:
    """``lon,lat,-depth`` tuples separated by spaces, at full precision."""
    return " ".join(f"{lo!r},{la!r},{alt!r}" for lo, la, alt in geo_positions(frame, points))


def _geometry(parent: ET.Element, kind: str, coordinates: str) -> None:
    shape = _sub(parent, kind)
    _sub(shape, "altitudeMode", "absolute")
    _sub(shape, "coordinates", coordinates)


def _data(parent: ET.Element, values: dict[str, object]) -> None:
    extended = _sub(parent, "ExtendedData")
    for name, value in values.items():
        item = _sub(extended, "Data")
        item.set("name", name)
        _sub(item, "value", str(value))


def _marks(folder: ET.Element, traj: Trajectory, frame: GeoFrame,
           epoch: datetime | None) -> None:
    """One Placemark per waypoint."""
    points = traj.points
    for k, (t, action) in enumerate(zip(traj.times, traj.actions)):
        mark = _sub(folder, "Placemark")
        _sub(mark, "name", f"{k}: {action}")
        _sub(mark, "description", f"t = {float(t):g} s, depth {float(points[k, 2]):g} m")
        if epoch is not None:
            _sub(_sub(mark, "TimeStamp"), "when", iso_time(epoch, float(t)))
        _data(mark, {"index": k, "time_s": repr(float(t)),
                     "depth_m": repr(float(points[k, 2])), "action": action})
        _geometry(mark, "Point", _coordinates(frame, points[k:k + 1]))


def _constraints(doc: ET.Element, frame: GeoFrame,
                 constraints: Sequence[Constraint] | None) -> None:
    """A Folder ``constraints`` of their outlines at the surface (none without)."""
    lines = constraint_lines(frame, constraints)
    if not lines:
        return
    drawn = _sub(doc, "Folder")
    _sub(drawn, "name", "constraints")
    for label, coords in lines:
        mark = _sub(drawn, "Placemark")
        _sub(mark, "name", label)
        _geometry(mark, "LineString", " ".join(f"{lon!r},{lat!r},0" for lon, lat, _ in coords))


def _land(doc: ET.Element, polygons: list[LandPolygon]) -> None:
    """A Folder ``land`` of one Polygon Placemark per piece of land (none without)."""
    if not polygons:
        return
    folder = _sub(doc, "Folder")
    _sub(folder, "name", "land")
    for k, rings in enumerate(polygons):
        mark = _sub(folder, "Placemark")
        _sub(mark, "name", f"land {k}")
        shape = _sub(mark, "Polygon")
        for i, ring in enumerate(rings):
            boundary = _sub(shape, "outerBoundaryIs" if i == 0 else "innerBoundaryIs")
            _sub(_sub(boundary, "LinearRing"), "coordinates",
                 " ".join(f"{lon!r},{lat!r},0" for lon, lat in ring))


def to_kml(traj: Trajectory, origin: Origin | None, *, dt: float | None = None,
           tolerance: float | None = None, start: Start | None = None,
           constraints: Sequence[Constraint] | None = None,
           environment: Environment | None = None) -> str:
    """The trajectory as a KML 2.2 document.

    Parameters
    ----------
    traj : Trajectory
    origin : GeoFrame or (lat, lon)
        The geographic origin of the plane [deg].
    dt : float, optional
        Sample the track every ``dt`` seconds instead of at the waypoints.
    tolerance : float, optional
        First thin the trajectory within this many metres
        (:func:`auvopt.output.thinning.thin`); the waypoint Placemarks are the kept ones.
    start : str, datetime or numpy.datetime64, optional
        The epoch of mission time 0: adds ``<TimeStamp>`` / ``<TimeSpan>`` elements.
    constraints : sequence of Constraint, optional
        Their outlines, as ``LineString`` Placemarks (named after the constraint, at the
        surface) in a ``constraints`` Folder.
    environment : Environment, optional
        Where its seabed reaches the surface, the land: a ``land`` Folder of ``Polygon``
        Placemarks (lakes as inner boundaries), clamped to the ground
        (:func:`~auvopt.output.formats.land.land_polygons`: the contour of the floor at
        ``LAND_CLEARANCE`` round the track; left out when ``contourpy`` is not
        installed).

    Returns
    -------
    str
        The XML text (UTF-8 declaration, newline-terminated). Altitudes are ``-depth``
        [m] with ``altitudeMode`` ``absolute`` (module docstring: Google Earth clamps a
        track below sea level otherwise).

    Raises
    ------
    InvalidInput
        Without an origin (a map format needs the origin of the local frame), or with a
        bad ``dt``, ``tolerance`` or ``start``.
    """
    frame, epoch, samples, info = map_inputs(traj, origin, "KML", dt=dt, tolerance=tolerance,
                                             start=start)
    root = ET.Element(_tag("kml"))
    doc = _sub(root, "Document")
    _sub(doc, "name", f"{traj.vehicle} ({traj.planner})")
    _sub(doc, "description", ", ".join(f"{k} {v}" for k, v in info.items()))
    line = _sub(doc, "Placemark")
    _sub(line, "name", "track")
    if epoch is not None:
        span = _sub(line, "TimeSpan")
        _sub(span, "begin", iso_time(epoch, samples.times[0]))
        _sub(span, "end", iso_time(epoch, samples.times[-1]))
    _data(line, info)
    _geometry(line, "LineString", _coordinates(frame, samples.points))
    folder = _sub(doc, "Folder")
    _sub(folder, "name", "waypoints")
    _marks(folder, samples.trajectory, frame, epoch)
    _constraints(doc, frame, constraints)
    _land(doc, land_polygons(environment, frame, samples.points))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"
