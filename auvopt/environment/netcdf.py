"""Load gridded currents and bathymetry from NetCDF files (optional extra ``netcdf``).

Needs ``xarray`` and a NetCDF engine (``netCDF4`` or ``scipy``):
``pip install "auvopt[netcdf]"``. Each data variable is transposed to the order of the
named axes, the axes are sorted increasing (the data reordered with them), and a
``datetime64`` time axis becomes seconds since its first entry.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from auvopt.environment._checks import FloatArray
from auvopt.environment.currents import GriddedCurrent
from auvopt.environment.seabed import GriddedSeabed
from auvopt.errors import InvalidInput

__all__ = ["load_current", "load_seabed"]

PathLike = str | os.PathLike[str]


def _xarray() -> Any:
    """The ``xarray`` module, or InvalidInput naming the extra to install."""
    try:
        import xarray
    except ImportError as exc:
        raise InvalidInput('reading NetCDF needs xarray and netCDF4: '
                           'pip install "auvopt[netcdf]"') from exc
    return xarray


def _open(path: PathLike) -> Any:
    """The dataset at ``path`` loaded into memory (the file is closed on return)."""
    if not os.path.isfile(path):
        raise InvalidInput(f"NetCDF file not found: {os.fspath(path)!r}")
    with _xarray().open_dataset(path) as ds:
        return ds.load()


def _variable(ds: Any, name: str, dims: list[str], path: PathLike) -> Any:
    """Data variable ``name`` transposed to ``dims`` (InvalidInput if absent or mismatched)."""
    if name not in ds.variables:
        raise InvalidInput(f"{os.fspath(path)}: no variable {name!r} "
                           f"(has {sorted(map(str, ds.variables))})")
    var = ds[name]
    if sorted(map(str, var.dims)) != sorted(dims):
        raise InvalidInput(f"{os.fspath(path)}: variable {name!r} has dimensions "
                           f"{tuple(map(str, var.dims))}, expected {tuple(dims)}")
    return var.transpose(*dims)


def _axis(ds: Any, name: str, path: PathLike) -> FloatArray:
    """Axis ``name`` as float seconds/metres (``datetime64``: seconds since the first entry)."""
    if name not in ds.variables:
        raise InvalidInput(f"{os.fspath(path)}: no axis {name!r} "
                           f"(has {sorted(map(str, ds.variables))})")
    values = np.asarray(ds[name].values)
    if np.issubdtype(values.dtype, np.datetime64):
        values = (values - values[0]) / np.timedelta64(1, "s")
    out: FloatArray = values.astype(np.float64)
    return out


def load_current(path: PathLike, u: str = "u", v: str = "v", w: str | None = None,
                 x: str = "x", y: str = "y", z: str = "z", t: str | None = None
                 ) -> GriddedCurrent:
    """A :class:`GriddedCurrent` from the variables of a NetCDF file.

    Parameters
    ----------
    path : str or os.PathLike
        NetCDF file.
    u, v : str
        Names of the horizontal velocity variables [m/s] on dimensions ``(x, y, z[, t])``
        (any order).
    w : str or None
        Name of the vertical velocity variable [m/s, positive down]; None: ``w = 0``.
    x, y, z : str
        Names of the axes (dimension coordinates) [m]; ``z`` is depth, positive down.
    t : str or None
        Name of the time axis [s]; None: a steady field.
    """
    ds = _open(path)
    dims = [x, y, z] + ([] if t is None else [t])
    for d in dims:
        _axis(ds, d, path)
    ds = ds.sortby(dims)
    us, vs = (_variable(ds, n, dims, path).values for n in (u, v))
    ws = None if w is None else _variable(ds, w, dims, path).values
    return GriddedCurrent(_axis(ds, x, path), _axis(ds, y, path), _axis(ds, z, path), us, vs,
                          ws, None if t is None else _axis(ds, t, path))


def load_seabed(path: PathLike, depth: str = "depth", x: str = "x", y: str = "y"
                ) -> GriddedSeabed:
    """A :class:`GriddedSeabed` from a NetCDF file.

    Parameters
    ----------
    path : str or os.PathLike
        NetCDF file.
    depth : str
        Name of the seabed depth variable [m, positive down] on dimensions ``(x, y)``.
    x, y : str
        Names of the axes [m].
    """
    ds = _open(path)
    for d in (x, y):
        _axis(ds, d, path)
    ds = ds.sortby([x, y])
    h = _variable(ds, depth, [x, y], path).values
    return GriddedSeabed(_axis(ds, x, path), _axis(ds, y, path), h)
