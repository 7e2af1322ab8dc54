"""Geographic coordinates: a local plane about an origin (``docs/ocean_data.md`` §1).

Missions are planned in a plane ``x`` east, ``y`` north [m], ``z`` depth [m] positive
down. :class:`GeoFrame` maps latitude/longitude (WGS 84) onto that plane and back with
the azimuthal equidistant projection about ``(lat0, lon0)`` (``pyproj``, the ``geo``
extra): distances and bearings from the origin are exact; between two other points the
plane distance differs from the geodesic one by about ``r**2 / (6 R**2)`` of it at a
distance ``r`` from the origin (``R`` the Earth's radius), 1e-5 at 50 km.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from auvopt.errors import InvalidInput, import_optional
from auvopt.waypoint import Waypoint

if TYPE_CHECKING:
    from auvopt.trajectory import Trajectory

__all__ = ["GeoFrame", "wrap_longitude"]

FloatArray = np.ndarray[Any, np.dtype[np.float64]]


def _pyproj() -> Any:
    """The ``pyproj`` module, or MissingDependency naming the extra to install."""
    return import_optional("pyproj", "geographic coordinates", "geo")


def wrap_longitude(lon: ArrayLike) -> FloatArray:
    """Longitudes [deg] wrapped into ``[-180, 180)`` (so 0-360 grids join -180-180 ones)."""
    lon = np.asarray(lon, dtype=np.float64)
    # only values outside the range change: the modulo would round the others
    out: FloatArray = np.where((lon >= -180.0) & (lon < 180.0), lon,
                               (lon + 180.0) % 360.0 - 180.0)
    return out


def _degrees(name: str, value: object, limit: float) -> float:
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidInput(f"GeoFrame.{name} must be a number [deg], got {value!r}") from None
    if not math.isfinite(out) or abs(out) > limit:
        raise InvalidInput(f"GeoFrame.{name} must lie in [-{limit:g}, {limit:g}] deg, "
                           f"got {value!r}")
    return out


@dataclass(frozen=True)
class GeoFrame:
    """The local plane about a geographic origin.

    ``x`` [m] east and ``y`` [m] north of ``(lat0, lon0)`` in the azimuthal equidistant
    projection of the WGS 84 ellipsoid; depth is unchanged.

    Parameters
    ----------
    lat0 : float
        Latitude of the origin [deg], in ``[-89, 89]`` (no polar missions).
    lon0 : float
        Longitude of the origin [deg], in ``[-180, 360]`` (wrapped to ``[-180, 180)``).
    """

    lat0: float
    lon0: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "lat0", _degrees("lat0", self.lat0, 89.0))
        lon = _degrees("lon0", self.lon0, 360.0)
        object.__setattr__(self, "lon0", float(wrap_longitude(lon)))

    @cached_property
    def _proj(self) -> Any:
        pyproj = _pyproj()
        crs = pyproj.CRS.from_proj4(f"+proj=aeqd +lat_0={self.lat0!r} +lon_0={self.lon0!r} "
                                    "+datum=WGS84 +units=m +no_defs")
        return pyproj.Transformer.from_crs("EPSG:4326", crs, always_xy=True)

    def to_local(self, lat: ArrayLike, lon: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(x, y)`` [m] of points given in degrees (longitudes in any 360 range)."""
        la = np.asarray(lat, dtype=np.float64)
        if np.any(~np.isfinite(la)) or np.any(np.abs(la) > 90.0):
            raise InvalidInput(f"latitudes must be finite and within [-90, 90] deg, got "
                               f"{la[~(np.abs(la) <= 90.0)].ravel()[:3].tolist()}")
        x, y = self._proj.transform(wrap_longitude(lon), la)
        return np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)

    def to_geo(self, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(lat, lon)`` [deg] of plane points ``(x, y)`` [m]; longitudes in
        ``[-180, 180)``."""
        lon, lat = self._proj.transform(np.asarray(x, dtype=np.float64),
                                        np.asarray(y, dtype=np.float64), direction="INVERSE")
        return np.asarray(lat, dtype=np.float64), wrap_longitude(lon)

    def waypoint(self, t: float | None, lat: float, lon: float, depth: float) -> Waypoint:
        """A :class:`~auvopt.Waypoint` at ``(lat, lon)`` [deg] and ``depth`` [m]."""
        x, y = self.to_local(lat, lon)
        return Waypoint(t, float(x), float(y), depth)

    def waypoints(self, rows: Iterable[Sequence[float | None]]) -> list[Waypoint]:
        """Waypoints from rows ``(t, lat, lon, depth)`` (``t`` None: a free time)."""
        out = []
        for i, row in enumerate(rows):
            if len(row) != 4:
                raise InvalidInput(f"geographic waypoint {i} must be (t, lat, lon, depth), "
                                   f"got {tuple(row)!r}")
            t, lat, lon, depth = row
            if lat is None or lon is None or depth is None:
                raise InvalidInput(f"geographic waypoint {i} needs lat, lon and depth, "
                                   f"got {tuple(row)!r}")
            out.append(self.waypoint(t, lat, lon, depth))
        return out

    def track(self, traj: Trajectory) -> FloatArray:
        """The trajectory's waypoints (its knots) as rows ``(t, lat, lon, depth)``
        [s, deg, deg, m].

        .. deprecated:: 0.2.0
            Use :func:`auvopt.output.geo.geo_track` ``(frame, traj)``: turning a
            trajectory into a track is the output's work. This method warns and calls it.
        """
        warnings.warn("GeoFrame.track is deprecated: use "
                      "auvopt.output.geo.geo_track(frame, traj)", DeprecationWarning,
                      stacklevel=2)
        from auvopt.output.geo import geo_track  # the output's work: imported when used

        return geo_track(self, traj)

    def geodesic_distance(self, lat: ArrayLike, lon: ArrayLike, lat2: ArrayLike,
                          lon2: ArrayLike) -> FloatArray:
        """The WGS 84 geodesic distance [m] between point pairs (``pyproj.Geod``)."""
        geod = _pyproj().Geod(ellps="WGS84")
        _, _, d = geod.inv(wrap_longitude(lon), np.asarray(lat, dtype=np.float64),
                           wrap_longitude(lon2), np.asarray(lat2, dtype=np.float64))
        return np.asarray(d, dtype=np.float64)
