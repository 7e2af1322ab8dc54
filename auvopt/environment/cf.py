"""CF conventions of ocean-model files: which variable is what, in which units
(``docs/ocean_data.md`` §2).

Axes are recognised with ``cf-xarray`` (``axis``, ``standard_name``, ``units``,
``positive`` attributes, then the usual names); their units decide what they are:

- ``x``/``y``: ``degrees_east``/``degrees_north`` are geographic and need a
  :class:`~auvopt.environment.geo.GeoFrame`; ``m``/``km`` are plane metres; an axis
  without units is in metres when named like ``x``/``y`` or named by the user, and is
  refused when it is named like a longitude/latitude;
- depth: ``positive="down"`` as is, ``positive="up"`` (heights) negated; ``m`` or ``km``;
- time: ``datetime64`` becomes seconds since the mission start epoch (default: the first
  time step); a numeric time axis is taken as seconds.

A velocity's ``units`` are converted to m/s (:func:`speed_factor`): a length over a time
(``m s-1``, ``m/s``, ``m.s-1``, ``meter second-1``, ``cm s-1``, ``mm s-1``, ``km h-1``,
...) or knots (``knots``, ``knot``, ``kt``, ``kn``: 1852/3600 m/s exactly); no ``units``
attribute: m/s; any other unit (``degC``, ``m``, ``1``) is refused.

Anything else is refused with the variable, its units and the option that resolves it.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from auvopt.environment._checks import FloatArray
from auvopt.errors import InvalidInput, import_optional

__all__ = ["KNOT", "ROLES", "Axis", "find_variable", "read_axes", "speed_factor", "time_axis",
           "velocity_factor", "with_cf"]

#: axis roles in auvopt's order, with the cf-xarray names that mark them
ROLES: dict[str, tuple[str, str]] = {"x": ("X", "longitude"), "y": ("Y", "latitude"),
                                     "z": ("Z", "vertical"), "t": ("T", "time")}
METRES = {"m": 1.0, "meter": 1.0, "meters": 1.0, "metre": 1.0, "metres": 1.0, "km": 1e3}
#: one knot [m/s]: one nautical mile (1852 m, exactly) per hour
KNOT = 1852.0 / 3600.0
#: lengths of a speed's numerator [m]: symbols (case-sensitive) and names (any case,
#: singular or plural)
_LENGTH_SYMBOLS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "km": 1e3}
_LENGTH_NAMES = {"meter": 1.0, "metre": 1.0, "centimeter": 1e-2, "centimetre": 1e-2,
                 "millimeter": 1e-3, "millimetre": 1e-3, "kilometer": 1e3, "kilometre": 1e3}
#: times of a speed's denominator [s]
_TIME_SYMBOLS = {"s": 1.0, "min": 60.0, "h": 3600.0}
_TIME_NAMES = {"sec": 1.0, "second": 1.0, "minute": 60.0, "hr": 3600.0, "hour": 3600.0}
_KNOT_SYMBOLS = ("kt", "kts", "kn")
_KNOT_NAMES = ("knot", "knots")
#: LENGTH/TIME, LENGTH per TIME; LENGTH TIME-1 (separated by a space, '.' or '*'; the
#: exponent written -1, ^-1 or **-1)
_QUOTIENT = re.compile(r"([A-Za-z]+)\s*(?:/|\s+per\s+)\s*([A-Za-z]+)")
_PRODUCT = re.compile(r"([A-Za-z]+)\s*(?:\s|\.|\*)\s*([A-Za-z]+)\s*(?:\^|\*\*)?\s*-1")
DEGREES = ("degrees_east", "degree_east", "degrees_e", "degreese", "degrees_north",
           "degree_north", "degrees_n", "degreesn", "degrees", "degree")


def with_cf(ds: Any) -> Any:
    """``ds`` with CF axis attributes guessed from names where missing (cf-xarray)."""
    import_optional("cf_xarray", "reading NetCDF", "netcdf")  # registers the .cf accessor
    guessed = ds.cf.guess_coord_axis()
    for name in ds.variables:  # the guess also invents units: only the file's count
        if "units" not in ds[name].attrs:
            guessed[name].attrs.pop("units", None)
    return guessed


@dataclass(frozen=True)
class Axis:
    """One recognised axis: its dimension in the file, values in auvopt's units, and
    whether it is in degrees (``x`` longitude, ``y`` latitude)."""

    role: str
    dim: str
    values: FloatArray
    degrees: bool = False


def _role_of(ds: Any, dim: str, given: dict[str, str]) -> str | None:
    for role, name in given.items():
        if name == dim:
            return role
    axes, coords = ds.cf.axes, ds.cf.coordinates
    for role, (axis, coord) in ROLES.items():
        if role not in given and (dim in axes.get(axis, ()) or dim in coords.get(coord, ())):
            return role
    return None


def _units(var: Any) -> str:
    return str(var.attrs.get("units", "")).strip()


def _plane_axis(ds: Any, role: str, dim: str, named: bool, where: str) -> Axis:
    var = ds[dim]
    units = _units(var).lower()
    values = np.asarray(var.values, dtype=np.float64)
    if units in DEGREES:
        return Axis(role, dim, values, True)
    if not units and not named and dim in ds.cf.coordinates.get(ROLES[role][1], ()):
        raise InvalidInput(f"{where}: axis {dim!r} looks like a {ROLES[role][1]} but has no "
                           f"units; give it units 'degrees_{'east' if role == 'x' else 'north'}'"
                           f" in the file, or name it {role}={dim} to read it in metres")
    if units and units not in METRES:
        raise InvalidInput(f"{where}: axis {dim!r} ({role}) has units {units!r}; expected "
                           f"degrees_east/degrees_north or metres (m, km); name another "
                           f"axis with {role}=VARIABLE")
    return Axis(role, dim, values * METRES.get(units, 1.0))


def _depth_axis(ds: Any, dim: str, where: str) -> Axis:
    var = ds[dim]
    units = _units(var).lower()
    if units and units not in METRES:
        raise InvalidInput(f"{where}: depth axis {dim!r} has units {units!r}; expected m or "
                           f"km; name another axis with z=VARIABLE")
    positive = str(var.attrs.get("positive", "")).lower()
    std = str(var.attrs.get("standard_name", ""))
    up = positive == "up" or (not positive and std in ("altitude", "height"))
    values = np.asarray(var.values, dtype=np.float64) * METRES.get(units, 1.0)
    return Axis("z", dim, -values if up else values)


def time_axis(ds: Any, dim: str, start: np.datetime64 | None, where: str) -> Axis:
    """Time axis ``dim`` in seconds [s]: a calendar axis since ``start`` (default its first
    value), a numeric one as it is (seconds; refused with a ``start``)."""
    values = np.asarray(ds[dim].values)
    if np.issubdtype(values.dtype, np.datetime64):
        epoch = values[0] if start is None else start
        seconds = (values - epoch) / np.timedelta64(1, "s")
        return Axis("t", dim, np.asarray(seconds, dtype=np.float64))
    if start is not None:
        raise InvalidInput(f"{where}: time axis {dim!r} has no calendar (units "
                           f"{_units(ds[dim])!r}), so a start epoch cannot be placed on it; "
                           "drop the start or give the axis CF time units ('seconds since ...')")
    return Axis("t", dim, values.astype(np.float64))


def read_axes(ds: Any, var: Any, given: dict[str, str], start: np.datetime64 | None,
              where: str) -> list[Axis]:
    """The recognised axes of data variable ``var``, in its dimension order.

    ``given`` maps roles to dimension names the user named. Dimensions of length 1 that
    are not recognised are allowed (squeezed by the caller); others are refused.
    """
    for named, name in given.items():
        if name not in ds.variables:
            raise InvalidInput(f"{where}: no axis {name!r} (has "
                               f"{sorted(map(str, ds.variables))})")
        if name not in var.dims:
            raise InvalidInput(f"{where}: axis {name!r} ({named}) is not a dimension of "
                               f"{var.name!r} {tuple(map(str, var.dims))}")
    out = []
    for dim in map(str, var.dims):
        role = _role_of(ds, dim, given)
        if role is None:
            if var.sizes[dim] == 1:
                continue
            raise InvalidInput(f"{where}: variable {var.name!r} has dimension {dim!r} "
                               f"(size {var.sizes[dim]}) that is none of x/longitude, "
                               "y/latitude, depth or time; name the axes with x=, y=, z=, t=")
        if dim not in ds.variables:
            raise InvalidInput(f"{where}: dimension {dim!r} of {var.name!r} has no coordinate "
                               "values; the file needs 1-D axes (rectilinear grids only)")
        if role in ("x", "y"):
            out.append(_plane_axis(ds, role, dim, dim in given.values(), where))
        elif role == "z":
            out.append(_depth_axis(ds, dim, where))
        else:
            out.append(time_axis(ds, dim, start, where))
    roles = [a.role for a in out]
    for role in ("x", "y"):
        if role not in roles:
            raise InvalidInput(f"{where}: variable {var.name!r} has no {role} axis "
                               f"(dimensions {tuple(map(str, var.dims))}); name it with "
                               f"{role}=DIMENSION")
    if len(set(roles)) != len(roles):
        raise InvalidInput(f"{where}: variable {var.name!r} has two axes of one kind: "
                           f"{[(a.dim, a.role) for a in out]}; name them with x=, y=, z=, t=")
    return out


def find_variable(ds: Any, given: str | None, standard_names: Sequence[str],
                  names: Sequence[str], option: str, where: str) -> str | None:
    """The data variable named ``given``, else the first with one of ``standard_names``,
    else the first of ``names`` present; None when none is found."""
    if given is not None:
        if given not in ds.data_vars:
            raise InvalidInput(f"{where}: no variable {given!r} (has "
                               f"{sorted(map(str, ds.data_vars))})")
        return given
    by_std = ds.cf.standard_names
    for std in standard_names:
        hits = [str(n) for n in by_std.get(std, ()) if n in ds.data_vars]
        if len(hits) > 1:
            raise InvalidInput(f"{where}: variables {hits} all have standard_name {std!r}; "
                               f"choose one with {option}=VARIABLE")
        if hits:
            return hits[0]
    return next((n for n in names if n in ds.data_vars), None)


def _unit(token: str, symbols: dict[str, float], names: dict[str, float]) -> float | None:
    """The size of a unit ``token`` in SI: a symbol as written, a name in any case and
    singular or plural; None when it is neither."""
    if token in symbols:
        return symbols[token]
    name = token.lower()
    return names.get(name, names.get(name[:-1]) if name.endswith("s") else None)


def speed_factor(units: str) -> float | None:
    """Metres per second in one unit of the speed ``units``; None when it is not a speed.

    Parameters
    ----------
    units : str
        A ``units`` attribute: a length (``m``, ``cm``, ``mm``, ``km`` or the names
        ``meter``/``metre``, ``centimeter``, ...) over a time (``s``, ``min``, ``h`` or
        ``second``, ``minute``, ``hour``), written ``m s-1``, ``m.s-1``, ``m s^-1``,
        ``m/s`` or ``meters per second``; or knots (``knot``, ``knots``, ``kt``, ``kts``,
        ``kn``). Symbols are case-sensitive (UDUNITS: ``Mm`` is not ``mm``), names are not.

    Returns
    -------
    float or None
        The factor to m/s (``cm s-1``: 0.01; a knot: 1852/3600 exactly), or None.
    """
    text = " ".join(units.split())
    if text in _KNOT_SYMBOLS or text.lower() in _KNOT_NAMES:
        return KNOT
    match = _QUOTIENT.fullmatch(text) or _PRODUCT.fullmatch(text)
    if match is None:
        return None
    length = _unit(match.group(1), _LENGTH_SYMBOLS, _LENGTH_NAMES)
    time = _unit(match.group(2), _TIME_SYMBOLS, _TIME_NAMES)
    return None if length is None or time is None else length / time


def velocity_factor(var: Any, where: str) -> float:
    """The factor that turns velocity variable ``var`` into m/s: from its ``units``
    (:func:`speed_factor`), 1 when it has none.

    Raises
    ------
    InvalidInput
        Units that are not a speed, naming the variable and its units.
    """
    units = _units(var)
    if not units:
        return 1.0
    factor = speed_factor(units)
    if factor is None:
        raise InvalidInput(f"{where}: variable {var.name!r} has units {units!r}, not a speed "
                           "(m s-1, cm s-1, knots, ...)")
    return factor
