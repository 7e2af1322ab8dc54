"""Load ocean-model currents and bathymetry from NetCDF files (optional extra ``netcdf``).

Needs ``xarray``, ``netCDF4``, ``cf-xarray`` and ``scipy`` (``pip install
"auvopt[netcdf]"``); grids in degrees also need ``pyproj`` (``auvopt[geo]``). Variables
and axes are recognised by their CF attributes (:mod:`auvopt.environment.cf`), so
CMEMS (``uo``, ``vo``), HYCOM (``water_u``, ``water_v``, packed with a ``_FillValue``) and
GEBCO/ETOPO (``elevation``) files load with no renaming; every name can still be given.
Velocities are converted to m/s from their ``units`` (``cm s-1``, ``knots``, ...:
:func:`auvopt.environment.cf.speed_factor`); a unit that is not a speed is refused, as is
a file that is not NetCDF. Axes are sorted increasing (the data reordered with them).
ROMS output (2-D ``lon_rho``/``lat_rho``, s-levels) is read by
:mod:`auvopt.environment.roms`.
``docs/ocean_data.md``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from auvopt.environment import cf
from auvopt.environment._checks import FloatArray
from auvopt.environment.currents import GriddedCurrent
from auvopt.environment.geo import GeoFrame
from auvopt.environment.regrid import (
    continuous_longitudes,
    plane_axes,
    rotate_to_plane,
    to_plane,
)
from auvopt.environment.seabed import GriddedSeabed
from auvopt.errors import InvalidInput, one_line

__all__ = ["LAND_HEIGHT", "SURFACE_ONLY_DEPTH", "is_netcdf", "load_current",
           "load_current_and_land", "load_seabed", "netcdf_problem", "open_netcdf"]

PathLike = str | os.PathLike[str]

#: the seabed given to land cells [m above the surface]: no depth ``z >= 0`` is above it
LAND_HEIGHT = 10.0
#: a surface-only product (one depth level) holds down to this depth [m]
SURFACE_ONLY_DEPTH = 11000.0
#: the first bytes of a classic NetCDF file (CDF-1, CDF-2 64-bit offset, CDF-5 64-bit data)
NETCDF3_SIGNATURES = (b"CDF\x01", b"CDF\x02", b"CDF\x05")
#: the HDF5 signature, which a NetCDF-4 file has at byte 0 or after a user block
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
#: why a file without either signature is refused
NOT_NETCDF = "neither a NetCDF-3 nor a NetCDF-4/HDF5 file"

U_NAMES = (("eastward_sea_water_velocity", "sea_water_x_velocity",
            "surface_eastward_sea_water_velocity", "baroclinic_eastward_sea_water_velocity"),
           ("u", "uo", "water_u", "ucur", "u_rho"))
V_NAMES = (("northward_sea_water_velocity", "sea_water_y_velocity",
            "surface_northward_sea_water_velocity", "baroclinic_northward_sea_water_velocity"),
           ("v", "vo", "water_v", "vcur", "v_rho"))
W_UP = ("upward_sea_water_velocity",)
W_NAMES = ("w", "wo")
DEPTH_STD = ("sea_floor_depth_below_sea_level", "sea_floor_depth_below_geoid",
             "sea_floor_depth_below_mean_sea_level", "sea_floor_depth")
HEIGHT_STD = ("height_above_mean_sea_level", "height_above_reference_ellipsoid",
              "height_above_geoid", "surface_altitude", "altitude", "height")


def _xarray() -> Any:
    """The ``xarray`` module, or InvalidInput naming the extra to install."""
    try:
        import xarray
    except ImportError as exc:
        raise InvalidInput('reading NetCDF needs xarray and netCDF4: '
                           'pip install "auvopt[netcdf]"') from exc
    return xarray


def _signature_at(path: PathLike) -> int | None:
    """Where the file at ``path`` starts like NetCDF: 0 for the classic signature (``CDF``
    and version 1, 2 or 5), else the byte of the HDF5 signature of NetCDF-4 (0, or 512,
    1024, 2048, ... after a user block); None when it has neither."""
    with open(path, "rb") as f:
        if f.read(4) in NETCDF3_SIGNATURES:
            return 0
        size, offset = os.fstat(f.fileno()).st_size, 0
        while offset + len(HDF5_SIGNATURE) <= size:
            f.seek(offset)
            if f.read(len(HDF5_SIGNATURE)) == HDF5_SIGNATURE:
                return offset
            offset = 512 if offset == 0 else 2 * offset
    return None


def is_netcdf(path: PathLike) -> bool:
    """Whether the file at ``path`` starts like NetCDF: the classic signature (``CDF``
    and version 1, 2 or 5) or, for NetCDF-4, the HDF5 signature at byte 0, 512, 1024,
    2048, ... (after a user block)."""
    return _signature_at(path) is not None


def _engine(at: int) -> str | None:
    """The xarray engine of a file whose signature is at byte ``at``: xarray's guess looks
    at byte 0 only, so after an HDF5 user block netCDF4 is named."""
    return "netcdf4" if at > 0 else None


def netcdf_problem(path: PathLike) -> str | None:
    """Why the existing file at ``path`` cannot be read as NetCDF, in one line
    (:data:`NOT_NETCDF`, or the reader's reason); None when xarray opens it (xarray
    needed)."""
    xarray = _xarray()
    at = _signature_at(path)
    if at is None:
        return NOT_NETCDF
    try:
        with xarray.open_dataset(path, engine=_engine(at)):
            return None
    except (OSError, ValueError, RuntimeError) as exc:
        return one_line(exc)


def open_netcdf(path: PathLike) -> Any:
    """The dataset at ``path`` loaded into memory (the file is closed).

    Raises
    ------
    InvalidInput
        xarray missing (naming the extra), no such file, a file that is not NetCDF
        (:func:`is_netcdf`), or one xarray cannot read, in one line naming the file.
    """
    where = os.fspath(path)
    if not os.path.isfile(path):
        raise InvalidInput(f"NetCDF file not found: {where!r}")
    xarray = _xarray()
    at = _signature_at(path)
    if at is None:
        raise InvalidInput(f"{where!r} cannot be read as NetCDF: {NOT_NETCDF}")
    try:
        with xarray.open_dataset(path, engine=_engine(at)) as ds:
            return ds.load()
    except (OSError, ValueError, RuntimeError) as exc:
        raise InvalidInput(f"{where!r} cannot be read as NetCDF: {one_line(exc)}") from None


def _open(path: PathLike) -> Any:
    """The dataset at ``path`` loaded into memory, CF axes guessed (the file is closed)."""
    return cf.with_cf(open_netcdf(path))


def _epoch(start: object) -> np.datetime64 | None:
    if start is None:
        return None
    text = str(start).strip().rstrip("Zz")
    try:
        return np.datetime64(text, "ns")
    except ValueError:
        raise InvalidInput(f"start epoch {start!r} is not an ISO 8601 time such as "
                           "'2026-03-01T06:00Z'") from None


def _frame(origin: GeoFrame | tuple[float, float] | None, axes: list[cf.Axis],
           where: str) -> GeoFrame | None:
    geo = [a for a in axes if a.degrees]
    if not geo:
        return None
    if origin is None:
        a = geo[0]
        raise InvalidInput(f"{where}: axis {a.dim!r} is in degrees; give the mission's "
                           "geographic origin (origin=(lat, lon) in Python, --origin LAT,LON "
                           "on the command line) to project it onto the plane")
    if len(geo) != 2:
        raise InvalidInput(f"{where}: only axis {geo[0].dim!r} is in degrees; both "
                           "horizontal axes must be in degrees or both in metres")
    return origin if isinstance(origin, GeoFrame) else GeoFrame(*origin)


def _arrays(ds: Any, names: list[str], axes: list[cf.Axis]) -> list[FloatArray]:
    """The variables transposed to the axes' order, float, size-1 extra dims dropped."""
    dims = [a.dim for a in axes]
    out = []
    for n in names:
        var = ds[n]
        extra = [d for d in map(str, var.dims) if d not in dims]
        out.append(np.asarray(var.isel({d: 0 for d in extra}).transpose(*dims).values,
                              dtype=np.float64))
    return out


def _sorted(axes: list[cf.Axis], arrays: list[FloatArray], frame: GeoFrame | None
            ) -> tuple[list[cf.Axis], list[FloatArray]]:
    """Axes increasing (longitudes continuous about the origin's), data reordered."""
    out = []
    for i, a in enumerate(axes):
        values = a.values
        if a.degrees and a.role == "x" and frame is not None:
            values = continuous_longitudes(values, frame.lon0)
        order = np.argsort(values, kind="stable")
        arrays = [np.take(arr, order, axis=i) for arr in arrays]
        out.append(cf.Axis(a.role, a.dim, values[order], a.degrees))
    return out, arrays


def _by_role(axes: list[cf.Axis], arrays: list[FloatArray]
             ) -> tuple[dict[str, FloatArray], list[FloatArray]]:
    """Axes and data in auvopt's order ``x, y[, z][, t]``."""
    order = [r for r in ("x", "y", "z", "t") if r in [a.role for a in axes]]
    perm = [[a.role for a in axes].index(r) for r in order]
    return ({r: axes[p].values for r, p in zip(order, perm)},
            [np.transpose(arr, perm) for arr in arrays])


def _land_and_fill(arrays: list[FloatArray], z: FloatArray
                   ) -> tuple[list[FloatArray], FloatArray | None]:
    """Fill NaN cells (land, below the seabed) and return the floor they imply.

    Water: finite in every component at every time. Below a column's deepest water level
    the deepest value holds; a column with no water (land) is still. The floor: the
    deepest water level, ``-LAND_HEIGHT`` on land; None when every cell is water.
    """
    finite = np.logical_and.reduce([np.isfinite(a) for a in arrays])
    water = finite if finite.ndim == 3 else finite.all(axis=3)
    if water.all():
        return arrays, None
    filled = []
    for a in arrays:
        b = np.where(finite, a, np.nan)
        b[:, :, 0] = np.where(np.isfinite(b[:, :, 0]), b[:, :, 0], 0.0)
        for k in range(1, b.shape[2]):
            b[:, :, k] = np.where(np.isfinite(b[:, :, k]), b[:, :, k], b[:, :, k - 1])
        filled.append(b)
    deepest = water.shape[2] - 1 - np.argmax(water[:, :, ::-1], axis=2)
    floor = np.where(water.any(axis=2), z[deepest], -LAND_HEIGHT)
    return filled, floor


def _surface_only(grid: dict[str, FloatArray], arrays: list[FloatArray]
                  ) -> list[FloatArray]:
    """A missing or single depth level: the same values down to SURFACE_ONLY_DEPTH."""
    if "z" in grid and grid["z"].size > 1:
        return arrays
    if "z" not in grid:
        arrays = [a[:, :, None] for a in arrays]
    grid["z"] = np.array([0.0, SURFACE_ONLY_DEPTH])
    return [np.concatenate([a[:, :, :1]] * 2, axis=2) for a in arrays]


def _from_surface(grid: dict[str, FloatArray], arrays: list[FloatArray]
                  ) -> list[FloatArray]:
    """A shallowest level below the surface (CMEMS: 0.494 m) holds up to it: a level at
    ``z = 0`` with its values, so that the field is smooth over every depth a vehicle
    reaches (the B-spline clamps outside its axis, a kink an optimiser cycles on)."""
    if grid["z"][0] <= 0.0:
        return arrays
    grid["z"] = np.concatenate([[0.0], grid["z"]])
    return [np.concatenate([a[:, :, :1], a], axis=2) for a in arrays]


def _steady_if_single(grid: dict[str, FloatArray], arrays: list[FloatArray]
                      ) -> list[FloatArray]:
    if "t" in grid and grid["t"].size == 1:
        del grid["t"]
        return [a[:, :, :, 0] for a in arrays]
    return arrays


def _component_names(ds: Any, names: Mapping[str, str | None], where: str
                     ) -> tuple[list[str], bool]:
    """Names of u, v[, w] in the file, and whether w is positive up (to be negated)."""
    u = cf.find_variable(ds, names.get("u"), *U_NAMES, "u", where)
    v = cf.find_variable(ds, names.get("v"), *V_NAMES, "v", where)
    if u is None or v is None:
        raise InvalidInput(f"{where}: no {'eastward' if u is None else 'northward'} velocity "
                           f"found (by standard_name or the names {U_NAMES[1] + V_NAMES[1]}); "
                           f"variables: {sorted(map(str, ds.data_vars))}; name them with "
                           "u=VARIABLE, v=VARIABLE")
    w = names.get("w")
    up = w is None and cf.find_variable(ds, None, W_UP, (), "w", where) is not None
    w = cf.find_variable(ds, w, W_UP, W_NAMES, "w", where)
    return [u, v] + ([] if w is None else [w]), up


def _in_metres_per_second(ds: Any, comps: list[str], where: str) -> None:
    """Convert the velocity variables ``comps`` of ``ds`` to m/s in place, from their
    ``units`` (:func:`auvopt.environment.cf.velocity_factor`: none is m/s; a unit that is
    not a speed is refused)."""
    for c in comps:
        factor = cf.velocity_factor(ds[c], where)
        if factor != 1.0:
            ds[c] = (ds[c].astype(np.float64) * factor).assign_attrs(
                {**ds[c].attrs, "units": "m s-1"})


def _read_current(path: PathLike, names: Mapping[str, str | None],
                  origin: GeoFrame | tuple[float, float] | None, start: object
                  ) -> tuple[GriddedCurrent, GriddedSeabed | None, bool]:
    """The current, the floor of its missing cells (ROMS: its seabed ``h``), and whether
    the file is ROMS output."""
    from auvopt.environment import roms  # imports LAND_HEIGHT from here

    where = os.fspath(path)
    ds = _open(path)
    comps, w_up = _component_names(ds, names, where)
    _in_metres_per_second(ds, comps, where)
    given = {r: str(n) for r, n in names.items() if r in "xyzt" and n is not None}
    if roms.is_roms(ds):
        return (*roms.read_current(ds, comps[0], comps[1], given, origin, _epoch(start),
                                   where), True)
    axes = cf.read_axes(ds, ds[comps[0]], given, _epoch(start), where)
    for c in comps[1:]:
        if {a.dim for a in cf.read_axes(ds, ds[c], given, None, where)} != {a.dim for a in axes}:
            raise InvalidInput(f"{where}: {c!r} is not on the axes of {comps[0]!r}")
    frame = _frame(origin, axes, where)
    axes, arrays = _sorted(axes, _arrays(ds, comps, axes), frame)
    grid, arrays = _by_role(axes, arrays)
    arrays = _steady_if_single(grid, _from_surface(grid, _surface_only(grid, arrays)))
    if w_up:
        arrays[2] = -arrays[2]
    arrays, floor = _land_and_fill(arrays, grid["z"])
    if frame is not None:
        lon, lat = grid["x"], grid["y"]
        grid["x"], grid["y"] = plane_axes(frame, lon, lat, where)
        planar = to_plane(frame, lon, lat, [*arrays, *([] if floor is None else [floor])],
                          grid["x"], grid["y"])
        arrays, floor = planar[:len(arrays)], (planar[-1] if floor is not None else None)
        arrays[0], arrays[1] = rotate_to_plane(frame, grid["x"], grid["y"], *arrays[:2])
    current = GriddedCurrent(grid["x"], grid["y"], grid["z"], arrays[0], arrays[1],
                             arrays[2] if len(arrays) > 2 else None, grid.get("t"))
    land = None if floor is None else GriddedSeabed(grid["x"], grid["y"], floor)
    return current, land, False


def load_current_and_land(path: PathLike, u: str | None = None, v: str | None = None,
                          w: str | None = None, x: str | None = None, y: str | None = None,
                          z: str | None = None, t: str | None = None, *,
                          origin: GeoFrame | tuple[float, float] | None = None,
                          start: object = None) -> tuple[GriddedCurrent, GriddedSeabed | None]:
    """A gridded current and the floor its missing cells imply.

    Cells whose velocity is NaN (``_FillValue`` decoded) are land or below the seabed:
    a column's floor is its deepest water level, land columns are ``LAND_HEIGHT`` above
    the surface (a seabed no depth ``z >= 0`` is above: an obstacle). Below the floor the
    deepest value holds and land is still water, so the field stays smooth; the floor
    keeps the vehicle out. Parameters as :func:`load_current`; the floor is None when the
    file has no missing cell. ROMS output (:mod:`auvopt.environment.roms`): the floor is
    its bathymetry ``h``, land (``mask_rho = 0``) ``LAND_HEIGHT`` above the surface.
    """
    names = {"u": u, "v": v, "w": w, "x": x, "y": y, "z": z, "t": t}
    current, floor, _ = _read_current(path, names, origin, start)
    return current, floor


def load_current(path: PathLike, u: str | None = None, v: str | None = None,
                 w: str | None = None, x: str | None = None, y: str | None = None,
                 z: str | None = None, t: str | None = None, *,
                 origin: GeoFrame | tuple[float, float] | None = None,
                 start: object = None) -> GriddedCurrent:
    """A :class:`GriddedCurrent` from a NetCDF file.

    Parameters
    ----------
    path : str or os.PathLike
        NetCDF file.
    u, v : str or None
        Eastward and northward velocity; None: found by ``standard_name``
        (``eastward_sea_water_velocity``, ...) or the usual names (``uo``, ``water_u``).
        Converted to m/s from their ``units`` (``m s-1``, ``cm s-1``, ``knots``, ``km h-1``,
        ...: :func:`auvopt.environment.cf.speed_factor`); none: m/s.
    w : str or None
        Vertical velocity positive down (an ``upward_sea_water_velocity`` is negated),
        units as ``u``; None: found the same way, else ``w = 0``.
    x, y, z, t : str or None
        Axis names; None: recognised from CF attributes. ``x, y`` in metres or in degrees
        (longitude, latitude: projected with ``origin``); ``z`` depth (``positive="up"``
        negated; none or one level: constant with depth); ``t`` datetime or seconds.
    origin : GeoFrame or (lat, lon), optional
        Geographic origin of the mission plane; needed for a grid in degrees, which is
        resampled onto a regular plane grid (:mod:`auvopt.environment.regrid`).
    start : str or numpy.datetime64, optional
        Mission time 0 as an ISO 8601 epoch (``"2026-03-01T06:00Z"``, UTC); default the
        first time step.

    Raises
    ------
    InvalidInput
        A missing file or one that is not NetCDF, a missing variable or axis, ambiguous
        units, a velocity whose units are not a speed, or missing cells (land or below the
        seabed: :func:`load_current_and_land` keeps them as an obstacle).
    """
    names = {"u": u, "v": v, "w": w, "x": x, "y": y, "z": z, "t": t}
    current, land, from_roms = _read_current(path, names, origin, start)
    if land is not None and (np.any(land.depths < 0) or not from_roms):
        n = int(np.sum(land.depths < 0))
        raise InvalidInput(f"{os.fspath(path)}: the velocity has missing (NaN or _FillValue) "
                           f"cells ({n} land nodes); load it with load_current_and_land (or "
                           "--current on the command line), which keeps land and the seabed "
                           "as an obstacle")
    return current


def _seabed_sign(ds: Any, depth: str | None, elevation: str | None, where: str
                 ) -> tuple[str, float]:
    """The bathymetry variable and the sign that turns it into depth positive down."""
    if depth is not None or elevation is not None:
        name = cf.find_variable(ds, depth or elevation, (), (), "depth", where)
        return str(name), 1.0 if depth is not None else -1.0
    name = cf.find_variable(ds, None, DEPTH_STD + HEIGHT_STD,
                            ("depth", "elevation", "deptho", "h", "bathymetry", "z"), "depth",
                            where)
    if name is None:
        raise InvalidInput(f"{where}: no bathymetry variable found (variables "
                           f"{sorted(map(str, ds.data_vars))}); name it with depth=VARIABLE "
                           "(positive down) or elevation=VARIABLE (positive up)")
    attrs = ds[name].attrs
    positive, std = str(attrs.get("positive", "")).lower(), str(attrs.get("standard_name", ""))
    if positive in ("up", "down"):
        return name, -1.0 if positive == "up" else 1.0
    if std in DEPTH_STD or std in HEIGHT_STD:
        return name, 1.0 if std in DEPTH_STD else -1.0
    if name in ("depth", "deptho", "h"):
        return name, 1.0
    if name == "elevation":
        return name, -1.0
    raise InvalidInput(f"{where}: bathymetry variable {name!r} (units "
                       f"{attrs.get('units', 'none')!r}) says neither positive='up'/'down' "
                       f"nor a depth/height standard_name; say depth={name} (positive down) "
                       f"or elevation={name} (positive up)")


def load_seabed(path: PathLike, depth: str | None = None, x: str | None = None,
                y: str | None = None, *, elevation: str | None = None,
                origin: GeoFrame | tuple[float, float] | None = None) -> GriddedSeabed:
    """A :class:`GriddedSeabed` from a NetCDF file.

    Parameters
    ----------
    path : str or os.PathLike
        NetCDF file.
    depth : str or None
        Seabed depth variable [m, positive down] on ``(x, y)``.
    elevation : str or None
        Or a height variable [m, positive up], such as GEBCO's ``elevation`` (negated).
        With neither, the variable is found by ``standard_name``, ``positive`` or the
        usual names; one whose sign is not stated is refused.
    x, y : str or None
        Axis names [m or degrees]; None: recognised from CF attributes.
    origin : GeoFrame or (lat, lon), optional
        Needed for a grid in degrees (see :func:`load_current`).

    ROMS output (:mod:`auvopt.environment.roms`), with neither ``depth`` nor
    ``elevation`` given: ``h`` on the rho points, land (``mask_rho = 0``) ``LAND_HEIGHT``
    above the surface, resampled onto the plane grid of its current.
    """
    from auvopt.environment import roms  # imports LAND_HEIGHT from here

    where = os.fspath(path)
    ds = _open(path)
    if roms.is_roms(ds) and depth is None and elevation is None:
        return roms.read_seabed(ds, origin, where)
    name, sign = _seabed_sign(ds, depth, elevation, where)
    given = {r: n for r, n in (("x", x), ("y", y)) if n is not None}
    axes = cf.read_axes(ds, ds[name], given, None, where)
    if [a.role for a in axes if a.role not in ("x", "y")]:
        raise InvalidInput(f"{where}: variable {name!r} has axes "
                           f"{tuple(a.dim for a in axes)}; a seabed needs (x, y) only")
    frame = _frame(origin, axes, where)
    axes, arrays = _sorted(axes, _arrays(ds, [name], axes), frame)
    grid, (h,) = _by_role(axes, arrays)
    h = sign * h
    if not np.all(np.isfinite(h)):
        raise InvalidInput(f"{where}: {name!r} has {int(np.sum(~np.isfinite(h)))} missing "
                           "(NaN or _FillValue) cells; a bathymetry must cover its grid")
    if frame is not None:
        lon, lat = grid["x"], grid["y"]
        grid["x"], grid["y"] = plane_axes(frame, lon, lat, where)
        (h,) = to_plane(frame, lon, lat, [h], grid["x"], grid["y"])
    return GriddedSeabed(grid["x"], grid["y"], h)
