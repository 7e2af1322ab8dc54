"""An :class:`~auvopt.Environment` from ocean-model files in one call
(``docs/ocean_data.md``).

The current's missing cells (land, below the seabed) become part of the seabed, so land
is an obstacle; with a bathymetry file too, the bathymetry is the seabed and the current
adds its land (its depth levels are too coarse to say more).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import numpy as np

from auvopt.environment.environment import Environment
from auvopt.environment.geo import GeoFrame
from auvopt.environment.netcdf import load_current_and_land, load_seabed
from auvopt.environment.seabed import GriddedSeabed, Seabed
from auvopt.environment.zones import Cylinder, Sphere

__all__ = ["load_ocean", "with_land"]

PathLike = str | os.PathLike[str]


def with_land(seabed: Seabed | None, floor: GriddedSeabed) -> GriddedSeabed:
    """``seabed`` with the land of a current's ``floor`` (where its depth is negative).

    A gridded ``seabed`` keeps its grid: at nodes where ``floor`` is land they take the
    shallower of the two depths; elsewhere the bathymetry holds (a current's floor is only
    as fine as its depth levels). Any other seabed is sampled on ``floor``'s grid; no
    seabed: ``floor`` itself.
    """
    if seabed is None:
        return floor
    base = seabed if isinstance(seabed, GriddedSeabed) else floor
    gx, gy = np.meshgrid(base.x, base.y, indexing="ij")
    xy = np.column_stack([gx.ravel(), gy.ravel()])
    theirs, ours = (s.depth(xy).reshape(gx.shape) for s in (floor, seabed))
    depths = np.where(theirs < 0.0, np.minimum(ours, theirs), ours)
    return GriddedSeabed(base.x, base.y, depths)


def load_ocean(current: PathLike | None = None, seabed: PathLike | None = None, *,
               origin: GeoFrame | tuple[float, float] | None = None, start: object = None,
               min_altitude: float = 0.0, zones: Sequence[Cylinder | Sphere] = (),
               current_names: Mapping[str, str] | None = None,
               seabed_names: Mapping[str, str] | None = None) -> Environment:
    """The environment of an ocean-model current file and a bathymetry file.

    Parameters
    ----------
    current : path, optional
        NetCDF current (:func:`~auvopt.environment.load_current_and_land`); its missing
        cells become land or seabed (ROMS output: its ``h`` and ``mask_rho``).
    seabed : path, optional
        NetCDF bathymetry (:func:`~auvopt.environment.load_seabed`).
    origin : GeoFrame or (lat, lon), optional
        Geographic origin of the plane, needed for grids in degrees.
    start : str or numpy.datetime64, optional
        Mission time 0 (ISO 8601, UTC); default the current's first time step.
    min_altitude : float
        Height above the seabed to keep [m], ``>= 0``.
    zones : sequence of Cylinder or Sphere
        No-go zones.
    current_names, seabed_names : mapping, optional
        Variable and axis names for the loaders (``{"u": "uo", "x": "lon"}``,
        ``{"elevation": "z"}``), where the CF attributes do not say.

    Examples
    --------
    Files shaped like a CMEMS current and a GEBCO bathymetry (written by
    :mod:`auvopt.scenarios.ocean`), read about an origin at 43.40 N 7.30 E (needs the
    ``netcdf`` and ``geo`` extras):

    >>> import tempfile
    >>> from pathlib import Path
    >>> import auvopt
    >>> from auvopt.scenarios import ocean
    >>> folder = Path(tempfile.mkdtemp())
    >>> ocean.write_cmems(folder / "cmems.nc")
    >>> ocean.write_gebco(folder / "gebco.nc")
    >>> env = auvopt.load_ocean(folder / "cmems.nc", folder / "gebco.nc",
    ...                         origin=(43.40, 7.30), min_altitude=10.0)
    >>> type(env.current).__name__, type(env.seabed).__name__, env.min_altitude
    ('GriddedCurrent', 'GriddedSeabed', 10.0)
    >>> print(f"seabed under the origin: {env.seabed.depth([[0.0, 0.0]])[0]:.1f} m")
    seabed under the origin: 490.8 m
    >>> u, v, w = env.current.velocity([[0.0, 0.0, 5.0]], 0.0)[0]
    >>> print(f"current there at 5 m: ({u:.2f}, {v:.2f}) m/s")
    current there at 5 m: (-0.39, 0.48) m/s
    """
    field, floor = None, None
    if current is not None:
        field, floor = load_current_and_land(current, origin=origin, start=start,
                                             **dict(current_names or {}))
    bed: Seabed | None = None
    if seabed is not None:
        bed = load_seabed(seabed, origin=origin, **dict(seabed_names or {}))
    if floor is not None:
        bed = with_land(bed, floor)
    return Environment(current=field, seabed=bed, min_altitude=min_altitude,
                       zones=tuple(zones))
