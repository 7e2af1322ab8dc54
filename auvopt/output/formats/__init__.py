"""Mission formats of the tools that fly or show plans (``docs/exports.md``).

- :mod:`~auvopt.output.formats.geojson`: GeoJSON (RFC 7946) for GIS tools and web maps;
- :mod:`~auvopt.output.formats.kml`: KML 2.2 for Google Earth;
- :mod:`~auvopt.output.formats.moos`: MOOS-IvP helm behaviours (a ``.bhv`` snippet);
- :mod:`~auvopt.output.formats.qgc`: QGroundControl ``.plan`` (MAVLink, ArduSub) and the
  ``QGC WPL 110`` waypoint file;
- :mod:`~auvopt.output.formats.ros`: ROS ``nav_msgs/Path`` in JSON or YAML.

:func:`export` writes any of them by name. GeoJSON, KML and the QGroundControl files are map
formats: they need the geographic origin of the plane
(:class:`~auvopt.environment.geo.GeoFrame`); MOOS-IvP and ROS stay in local metres.
GeoJSON and KML also draw the land of an environment
(:mod:`~auvopt.output.formats.land`).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from typing import IO

from auvopt.constraints import Constraint
from auvopt.environment import Environment
from auvopt.errors import InvalidInput
from auvopt.output.files import write_text
from auvopt.output.formats.common import Origin, Start, need_origin
from auvopt.output.formats.geojson import to_geojson
from auvopt.output.formats.kml import to_kml
from auvopt.output.formats.moos import to_moos
from auvopt.output.formats.qgc import to_qgc, to_qgc_wpl
from auvopt.output.formats.ros import to_ros_json, to_ros_yaml
from auvopt.trajectory import Trajectory

__all__ = ["FORMATS", "MAP_FORMATS", "check_format", "export", "render"]

PathOrFile = str | os.PathLike[str] | IO[str]
_Writer = Callable[[Trajectory, Origin | None, Start | None, float | None, float | None], str]

FORMATS: Mapping[str, _Writer] = {
    "geojson": lambda tr, o, s, dt, tol: to_geojson(tr, o, dt=dt, tolerance=tol, start=s),
    "kml": lambda tr, o, s, dt, tol: to_kml(tr, o, dt=dt, tolerance=tol, start=s),
    "moos": lambda tr, o, s, dt, tol: to_moos(tr, dt=dt, tolerance=tol),
    "qgc": lambda tr, o, s, dt, tol: to_qgc(tr, o, dt=dt, tolerance=tol),
    "qgc-wpl": lambda tr, o, s, dt, tol: to_qgc_wpl(tr, o, dt=dt, tolerance=tol),
    "ros-json": lambda tr, o, s, dt, tol: to_ros_json(tr, dt=dt, tolerance=tol, start=s),
    "ros-yaml": lambda tr, o, s, dt, tol: to_ros_yaml(tr, dt=dt, tolerance=tol, start=s),
}
"""The writer of each format name."""

MAP_FORMATS = frozenset({"geojson", "kml", "qgc", "qgc-wpl"})
"""The formats that need a geographic origin."""


def check_format(fmt: str, origin: Origin | None) -> None:
    """InvalidInput if ``fmt`` is unknown, or is a map format and ``origin`` is None."""
    if fmt not in FORMATS:
        raise InvalidInput(f"unknown export format {fmt!r}: expected one of "
                           f"{', '.join(FORMATS)}")
    if fmt in MAP_FORMATS:
        need_origin(origin, fmt)


def render(traj: Trajectory, format: str, *, origin: Origin | None = None,
           start: Start | None = None, dt: float | None = None,
           tolerance: float | None = None,
           constraints: Sequence[Constraint] | None = None,
           environment: Environment | None = None) -> str:
    """The text of :func:`export`, not written anywhere."""
    check_format(format, origin)
    if format in ("geojson", "kml"):
        writer = to_geojson if format == "geojson" else to_kml
        return writer(traj, origin, dt=dt, tolerance=tolerance, start=start,
                      constraints=constraints, environment=environment)
    return FORMATS[format](traj, origin, start, dt, tolerance)


def export(traj: Trajectory, path_or_stream: PathOrFile | None, format: str, *,
           origin: Origin | None = None, start: Start | None = None,
           dt: float | None = None, tolerance: float | None = None,
           constraints: Sequence[Constraint] | None = None,
           environment: Environment | None = None) -> str:
    """Write the trajectory in a mission format.

    Parameters
    ----------
    traj : Trajectory
    path_or_stream : str, os.PathLike or text stream, optional
        Where to write (a file is created or overwritten, a stream left open); None
        writes nothing.
    format : str
        One of :data:`~auvopt.output.formats.FORMATS`: ``geojson``, ``kml``, ``moos``,
        ``qgc``, ``qgc-wpl``, ``ros-json``, ``ros-yaml``.
    origin : GeoFrame or (lat, lon), optional
        The geographic origin of the plane [deg]; needed by the map formats
        (:data:`~auvopt.output.formats.MAP_FORMATS`), unused by the others.
    start : str, datetime or numpy.datetime64, optional
        The epoch of mission time 0 (ISO 8601, UTC when no zone is given): UTC times in
        GeoJSON and KML, UNIX stamps in ROS.
    dt : float, optional
        Resample every ``dt`` seconds [s] instead of using the trajectory's waypoints.
    tolerance : float, optional
        First thin the trajectory to the fewest waypoints within this many metres at any
        time (:func:`auvopt.output.thinning.thin`).
    constraints : sequence of Constraint, optional
        GeoJSON and KML draw their outlines (an operating area, an acoustic node's range);
        the other formats carry none.
    environment : Environment, optional
        GeoJSON and KML draw its land, where the seabed reaches the surface: polygons of
        the contour of the floor ``h - min_altitude`` at ``LAND_CLEARANCE`` (0.5 m)
        round the track (:func:`~auvopt.output.formats.land.land_polygons`). Land needs
        ``contourpy`` (installed with matplotlib, ``pip install 'auvopt[plot]'``):
        without it, it is left out. The other formats ignore the environment.

    Returns
    -------
    str
        The text written.

    Raises
    ------
    InvalidInput
        For an unknown format, a map format without an origin, or a bad option.
    OSError
        If the file cannot be written.

    Examples
    --------
    The paper's Remus leg, its plane's origin at 43.1 N 7.4 E, as GeoJSON text
    (``path_or_stream=None``) and as a QGroundControl waypoint file:

    >>> import json, tempfile
    >>> from pathlib import Path
    >>> import auvopt
    >>> from auvopt.output import export
    >>> remus = auvopt.load_vehicle("remus")
    >>> traj = auvopt.check_path(remus, [auvopt.Waypoint(0.0, 0.0, 0.0, 0.0),
    ...                                  auvopt.Waypoint(200.0, 15.0, 0.0, 40.0)])
    >>> doc = json.loads(export(traj, None, "geojson", origin=(43.1, 7.4)))
    >>> doc["type"], doc["features"][0]["geometry"]["type"]
    ('FeatureCollection', 'LineString')
    >>> path = Path(tempfile.mkdtemp()) / "remus.waypoints"
    >>> text = export(traj, path, "qgc-wpl", origin=(43.1, 7.4))
    >>> path.read_text().splitlines()[0]
    'QGC WPL 110'
    """
    return write_text(render(traj, format, origin=origin, start=start, dt=dt,
                             tolerance=tolerance, constraints=constraints,
                             environment=environment), path_or_stream)
