"""A trajectory in latitude and longitude (``docs/ocean_data.md`` §1).

:func:`geo_track` gives the waypoints of a :class:`~auvopt.Trajectory` planned in the local
plane of a :class:`~auvopt.GeoFrame` as rows ``(t, lat, lon, depth)``: the rows of
``geo_waypoints`` in the trajectory files (:func:`auvopt.output.files.to_json`,
:func:`auvopt.output.files.to_csv` with an ``origin``) and of what ``auvopt plan --geo``
prints. The map formats sample their own tracks
(:func:`auvopt.output.formats.common.track`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from auvopt.environment.geo import GeoFrame
from auvopt.trajectory import Trajectory

__all__ = ["geo_track"]

FloatArray = np.ndarray[Any, np.dtype[np.float64]]


def geo_track(frame: GeoFrame, traj: Trajectory) -> FloatArray:
    """The trajectory's waypoints (its knots) in latitude and longitude.

    Parameters
    ----------
    frame : GeoFrame
        The geographic origin of the plane the trajectory was planned in (``x`` east,
        ``y`` north [m]).
    traj : Trajectory
        The trajectory.

    Returns
    -------
    ndarray, shape (n, 4)
        One row ``(t, lat, lon, depth)`` [s, deg, deg, m] per waypoint, in order;
        longitudes in ``[-180, 180)``.

    Raises
    ------
    MissingDependency
        If pyproj (the ``geo`` extra) is not installed.
    """
    pts = np.array([(w.t, w.x, w.y, w.z) for w in traj.waypoints], dtype=np.float64)
    lat, lon = frame.to_geo(pts[:, 1], pts[:, 2])
    return np.column_stack([pts[:, 0], lat, lon, pts[:, 3]])
