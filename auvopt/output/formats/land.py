"""Land on the map formats: where the seabed reaches the surface (``docs/exports.md`` §4).

Land is where the floor ``h - min_altitude`` is shallower than ``LAND_CLEARANCE`` (0.5 m,
``auvopt.environment.environment``), as in the plan view and for the routing round land
(``docs/environment.md`` §4.1). Its outline is the filled contour
``floor(x, y) < LAND_CLEARANCE`` of the floor sampled on a grid of :data:`LAND_NODES` x
:data:`LAND_NODES` nodes over the track's bounding box widened by a margin
(:data:`MARGIN_FRACTION` of its larger side, at least :data:`MIN_MARGIN`), traced by
``contourpy`` (installed with matplotlib, the ``plot`` extra). The polygons are
approximate (linear within a grid cell) and clipped to that box; lakes are holes.

Without ``contourpy``, or without a seabed that reaches the surface, there is no land.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from auvopt.environment import Environment
from auvopt.environment.environment import LAND_CLEARANCE, check_environment
from auvopt.environment.geo import GeoFrame
from auvopt.errors import MissingDependency, import_optional

__all__ = ["LAND_NODES", "MARGIN_FRACTION", "MIN_MARGIN", "land_polygons"]

FloatArray = NDArray[np.float64]
Ring = list[tuple[float, float]]
"""A closed ring of ``(lon, lat)`` [deg], its last point its first."""
LandPolygon = list[Ring]
"""One piece of land: its outer ring (counterclockwise), then its holes (clockwise)."""

LAND_NODES = 200
"""Grid nodes per side of the land sampling."""
MARGIN_FRACTION = 0.2
"""Margin round the track's bounding box, as a fraction of its larger side."""
MIN_MARGIN = 200.0
"""Least margin round the track's bounding box [m]."""


def _box(xy: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The sampling nodes along x and y [m]: the bounding box of ``xy`` and the margin."""
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    margin = max(MARGIN_FRACTION * float(np.max(hi - lo)), MIN_MARGIN)
    return (np.linspace(lo[0] - margin, hi[0] + margin, LAND_NODES),
            np.linspace(lo[1] - margin, hi[1] + margin, LAND_NODES))


def _may_have_land(env: Environment) -> bool:
    """False when there is surely no land: no seabed, or one known to stay deep."""
    if env.seabed is None:
        return False
    return env.seabed.shallowest is None or env.reaches_surface


def _rings(frame: GeoFrame, points: FloatArray, offsets: NDArray[np.uint32]) -> LandPolygon:
    """The rings of one contourpy polygon in ``(lon, lat)``."""
    lat, lon = frame.to_geo(points[:, 0], points[:, 1])
    return [[(float(lon[k]), float(lat[k])) for k in range(a, b)]
            for a, b in zip(offsets[:-1], offsets[1:])]


def land_polygons(env: Environment | None, frame: GeoFrame, points: FloatArray
                  ) -> list[LandPolygon]:
    """The land round a track, in latitude and longitude.

    Parameters
    ----------
    env : Environment or None
        The environment; land only comes from its seabed.
    frame : GeoFrame
        The geographic origin of the plane (the track's).
    points : ndarray, shape (n, 2) or (n, 3)
        The track's positions [m]; only ``x``, ``y`` are read.

    Returns
    -------
    list of list of list of (float, float)
        One polygon per piece of land, each a list of closed rings of ``(lon, lat)``
        [deg]: the outer one counterclockwise, then its holes clockwise (RFC 7946
        §3.1.6). Empty without land, or when ``contourpy`` is not installed.

    Raises
    ------
    InvalidInput
        If ``env`` is neither an Environment nor None.
    """
    env = check_environment(env)
    if env is None or not _may_have_land(env) or len(points) == 0:
        return []
    try:
        contourpy = import_optional("contourpy", "land in the map formats", "plot")
    except MissingDependency:
        return []
    gx, gy = _box(np.asarray(points, dtype=float)[:, :2])
    mx, my = np.meshgrid(gx, gy)
    floor = env.floor(np.column_stack([mx.ravel(), my.ravel()])).reshape(mx.shape)
    floor = np.ma.masked_invalid(floor)
    if not np.ma.any(floor < LAND_CLEARANCE):
        return []
    lowest = float(np.ma.min(floor)) - 1.0
    generator = contourpy.contour_generator(gx, gy, floor, fill_type="OuterOffset")
    found, offsets = generator.filled(lowest, LAND_CLEARANCE)
    return [_rings(frame, p, o) for p, o in zip(found, offsets)]
