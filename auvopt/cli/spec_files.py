"""Environment inputs from files: ``.npz`` grids, ``.csv`` profiles, NetCDF and TOML zones.

The readers behind the file forms of the ``--current``, ``--seabed`` and ``--avoid``
specs (:mod:`auvopt.cli.specs`; every layout in ``docs/environment_files.md``),
usable without :mod:`argparse`:

:func:`read_current_npz`, :func:`read_seabed_npz`
    Arrays ``x, y, z, u, v[, w][, t]`` (:class:`~auvopt.GriddedCurrent`) or
    ``x, y, depth`` (:class:`~auvopt.GriddedSeabed`).
:func:`read_csv_profile`
    Header ``z,u,v[,w]``, one row per depth (:class:`~auvopt.DepthProfileCurrent`).
:func:`nc_spec`, :func:`read_nc_current`, :func:`read_nc_seabed`
    ``FILE.nc[:NAME=VAR,...]`` through :func:`auvopt.environment.load_current_and_land` and
    :func:`auvopt.environment.load_seabed` (needs the ``netcdf`` extra; grids in degrees
    the ``geo`` extra and an origin).
:func:`read_toml_zones`
    ``[[zone]]`` tables with ``kind = "cylinder"`` or ``"sphere"`` (:data:`ZONE_KEYS`,
    checked by :func:`zone_from_fields`, which inline zone specs share).

Every fault raises :class:`~auvopt.errors.InvalidInput` with one message that starts with
the caller's ``where`` (the flag and spec, e.g. ``"--current 'c.npz'"``) and says what is
expected. Coordinates ``x, y`` [m], ``z`` depth [m] positive down.
"""

from __future__ import annotations

import csv
import math
import os
import re
import tomllib
import zipfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, TypeVar

import numpy as np

from auvopt.environment import (
    Cylinder,
    DepthProfileCurrent,
    GriddedCurrent,
    GriddedSeabed,
    Sphere,
    load_current_and_land,
    load_seabed,
)
from auvopt.environment.netcdf import netcdf_problem
from auvopt.errors import InvalidInput

__all__ = [
    "ZONE_KEYS",
    "existing_file",
    "finite_float",
    "key_value_pairs",
    "made",
    "nc_spec",
    "read_csv_profile",
    "read_current_npz",
    "read_nc_current",
    "read_nc_seabed",
    "read_seabed_npz",
    "read_toml_zones",
    "zone_from_fields",
]

_CURRENT_ARRAYS = ("x", "y", "z", "u", "v")
_CURRENT_OPTIONAL = ("w", "t")
_SEABED_ARRAYS = ("x", "y", "depth")
_PROFILE_COLUMNS = ("z", "u", "v")
_T = TypeVar("_T")

_NC_CURRENT_NAMES = ("u", "v", "w", "x", "y", "z", "t")
_NC_SEABED_NAMES = ("depth", "elevation", "x", "y")
_NETCDF_EXTRA = 'reading NetCDF needs xarray and netCDF4 (the netcdf extra): ' \
                'pip install "auvopt[netcdf]"'

ZONE_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "cylinder": (("x", "y", "radius"), ("z_min", "z_max", "margin", "name")),
    "sphere": (("x", "y", "z", "radius"), ("margin", "name")),
}
"""Required and optional keys of each zone kind, in the order of the constructor."""

_ZONE_TYPES: dict[str, Callable[..., Cylinder | Sphere]] = {"cylinder": Cylinder,
                                                           "sphere": Sphere}


# ----------------------------------------------------------------------------------------
# shared checks


def existing_file(spec: str, where: str) -> str:
    """``spec`` stripped, if it names a file.

    Parameters
    ----------
    spec : str
        A path, possibly with surrounding white space.
    where : str
        Prefix of the error message.

    Returns
    -------
    str
        The stripped path.

    Raises
    ------
    InvalidInput
        ``"{where}: no such file"``.
    """
    path = spec.strip()
    if not os.path.isfile(path):
        raise InvalidInput(f"{where}: no such file")
    return path


def finite_float(text: str, what: str, where: str) -> float:
    """``text`` as a finite float.

    Parameters
    ----------
    text : str
        The number as written.
    what : str
        The field named in the message (``"U"``, ``"line 3: z"``).
    where : str
        Prefix of the error message.

    Returns
    -------
    float
        The value.

    Raises
    ------
    InvalidInput
        ``text`` is not a number, or is NaN or infinite.
    """
    try:
        value = float(text)
    except ValueError:
        raise InvalidInput(f"{where}: {what} {text.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise InvalidInput(f"{where}: {what} must be finite, got {text.strip()!r}")
    return value


def made(where: str, factory: Callable[..., _T], *args: Any, **kwargs: Any) -> _T:
    """``factory(*args, **kwargs)``, its InvalidInput prefixed with the spec it came from.

    Parameters
    ----------
    where : str
        Prefix of the error message.
    factory : callable
        An environment constructor or loader.
    *args, **kwargs
        Its arguments.

    Returns
    -------
    object
        What ``factory`` returns.

    Raises
    ------
    InvalidInput
        ``"{where}: {message of factory}"``.
    """
    try:
        return factory(*args, **kwargs)
    except InvalidInput as exc:
        raise InvalidInput(f"{where}: {exc}") from None


def _names(items: Iterable[str]) -> str:
    """``"'a', 'b'"``."""
    return ", ".join(repr(i) for i in items)


# ----------------------------------------------------------------------------------------
# .npz and .csv


def _npz(path: str, where: str, required: Sequence[str], optional: Sequence[str]
         ) -> dict[str, Any]:
    """The arrays of an ``.npz`` file, exactly ``required`` plus any of ``optional``."""
    expected = ", ".join(required) + "".join(f"[, {o}]" for o in optional)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: np.asarray(data[name]) for name in data.files}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise InvalidInput(f"{where}: not a readable .npz file ({exc}); expected arrays "
                           f"{expected}") from None
    missing = [n for n in required if n not in arrays]
    if missing:
        raise InvalidInput(f"{where}: missing array(s) {_names(missing)} (expected arrays "
                           f"{expected}; has {_names(sorted(arrays))})")
    extra = sorted(set(arrays) - set(required) - set(optional))
    if extra:
        raise InvalidInput(f"{where}: unexpected array(s) {_names(extra)} (expected arrays "
                           f"{expected})")
    return arrays


def read_current_npz(path: str, where: str) -> GriddedCurrent:
    """A gridded current from an ``.npz`` file.

    Parameters
    ----------
    path : str
        File with arrays ``x, y, z`` [m] (increasing axes), ``u, v`` [m/s] of shape
        ``(nx, ny, nz)`` or ``(nx, ny, nz, nt)``, optional ``w`` [m/s] and ``t`` [s].
    where : str
        Prefix of every error message.

    Returns
    -------
    GriddedCurrent
        The field on the file's grid (time-varying when ``t`` is given).

    Raises
    ------
    InvalidInput
        An unreadable file, a missing or unexpected array, or arrays the field refuses.
    """
    a = _npz(path, where, _CURRENT_ARRAYS, _CURRENT_OPTIONAL)
    return made(where, GriddedCurrent, a["x"], a["y"], a["z"], a["u"], a["v"], a.get("w"),
                a.get("t"))


def read_seabed_npz(path: str, where: str) -> GriddedSeabed:
    """A gridded seabed from an ``.npz`` file.

    Parameters
    ----------
    path : str
        File with arrays ``x, y`` [m] (increasing) and ``depth`` [m] of shape ``(nx, ny)``.
    where : str
        Prefix of every error message.

    Returns
    -------
    GriddedSeabed
        The seabed on the file's grid.

    Raises
    ------
    InvalidInput
        An unreadable file, a missing or unexpected array, or arrays the seabed refuses.
    """
    a = _npz(path, where, _SEABED_ARRAYS, ())
    return made(where, GriddedSeabed, a["x"], a["y"], a["depth"])


def read_csv_profile(path: str, where: str) -> DepthProfileCurrent:
    """A depth profile from a CSV file with the header ``z,u,v[,w]``.

    Parameters
    ----------
    path : str
        UTF-8 text: the header ``z,u,v[,w]`` (any order, any case), then one row per depth
        [m, m/s]; blank lines and lines starting with ``#`` are skipped.
    where : str
        Prefix of every error message.

    Returns
    -------
    DepthProfileCurrent
        The profile.

    Raises
    ------
    InvalidInput
        Unreadable or empty text, a wrong header, a row of the wrong length, a non-finite
        number (named by its line), or a profile the field refuses.
    """
    try:
        with open(path, newline="", encoding="utf-8") as stream:
            lines = [(i, row) for i, row in enumerate(csv.reader(stream), start=1)
                     if row and not row[0].lstrip().startswith("#")
                     and any(cell.strip() for cell in row)]
    except (UnicodeDecodeError, csv.Error) as exc:
        raise InvalidInput(f"{where}: not a readable CSV text file ({exc}); expected the "
                           f"header z,u,v[,w]") from None
    if not lines:
        raise InvalidInput(f"{where}: empty file; expected the header z,u,v[,w] and one row "
                           f"per depth")
    header = [cell.strip().lower() for cell in lines[0][1]]
    if sorted(header) not in (sorted(_PROFILE_COLUMNS), sorted((*_PROFILE_COLUMNS, "w"))):
        raise InvalidInput(f"{where}: header must be z,u,v[,w] (any order), got "
                           f"{','.join(lines[0][1])!r}")
    columns: dict[str, list[float]] = {name: [] for name in header}
    for number, row in lines[1:]:
        if len(row) != len(header):
            raise InvalidInput(f"{where}: line {number} has {len(row)} field(s), the header "
                               f"{len(header)}")
        for name, cell in zip(header, row, strict=True):
            columns[name].append(finite_float(cell, f"line {number}: {name}", where))
    return made(where, DepthProfileCurrent, columns["z"], columns["u"], columns["v"],
                columns.get("w"))


# ----------------------------------------------------------------------------------------
# NetCDF


_NC_SPEC = re.compile(r"^(?P<path>.*\.nc)(?::(?P<names>.*))?$", re.IGNORECASE | re.DOTALL)


def nc_spec(spec: str) -> tuple[str, str | None] | None:
    """The parts of a ``FILE.nc[:NAME=VAR,...]`` spec.

    Parameters
    ----------
    spec : str
        Any spec; white space around it is ignored.

    Returns
    -------
    tuple of (str, str or None), or None
        ``(path, "NAME=VAR,...")`` (None when no ``:`` follows ``.nc``), or None when
        ``spec`` does not name a ``.nc`` file.
    """
    m = _NC_SPEC.match(spec.strip())
    return None if m is None else (m["path"], m["names"])


def key_value_pairs(text: str, where: str, form: str, need_value: bool = False
                    ) -> list[tuple[str, str]]:
    """The stripped ``(KEY, VALUE)`` items of a comma-separated ``KEY=VALUE,...`` list.

    Raises
    ------
    InvalidInput
        An item without ``=`` or a key (or, with ``need_value``, a value), naming the item
        and the expected ``form``.
    """
    out: list[tuple[str, str]] = []
    for item in text.split(","):
        key, sep, value = (s.strip() for s in item.partition("="))
        if not sep or not key or (need_value and not value):
            raise InvalidInput(f"{where}: {item.strip()!r} is not {form}")
        out.append((key, value))
    return out


def _nc_names(text: str | None, allowed: Sequence[str], where: str) -> dict[str, str]:
    """The ``NAME=VAR`` renames of a NetCDF spec (names in ``allowed``)."""
    if text is None or not text.strip():
        return {}
    out: dict[str, str] = {}
    form = f"NAME=VARIABLE (NAME one of {', '.join(allowed)})"
    for key, value in key_value_pairs(text, where, form, need_value=True):
        if key not in allowed:
            raise InvalidInput(f"{where}: unknown name {key!r} (one of {', '.join(allowed)})")
        if key in out:
            raise InvalidInput(f"{where}: {key} is given twice ({out[key]!r} and {value!r})")
        out[key] = value
    return out


def _check_netcdf(path: str, where: str) -> None:
    """Refuse a file xarray cannot read as NetCDF (xarray needed), in one line."""
    try:
        import xarray  # noqa: F401
    except ImportError:
        raise InvalidInput(f"{where}: {_NETCDF_EXTRA}") from None
    problem = netcdf_problem(path)
    if problem is not None:
        raise InvalidInput(f"{where}: not a readable NetCDF file ({problem})")


def _renaming_hint(load: Callable[..., _T], names: Sequence[str]) -> Callable[..., _T]:
    """``load`` whose InvalidInput about a missing variable says how to rename one."""
    def loaded(*args: Any, **kwargs: Any) -> _T:
        try:
            return load(*args, **kwargs)
        except InvalidInput as exc:
            if "no variable" not in str(exc) and "no axis" not in str(exc):
                raise
            raise InvalidInput(f"{exc}; name the file's variables with FILE.nc:NAME=VARIABLE,"
                               f"... (NAME one of {', '.join(names)})") from None
    return loaded


def read_nc_current(path: str, names: str | None, where: str,
                    origin: tuple[float, float] | None = None, start: str | None = None
                    ) -> tuple[GriddedCurrent, GriddedSeabed | None]:
    """:func:`~auvopt.environment.load_current_and_land` of a ``FILE.nc[:NAME=VAR,...]``
    spec.

    Parameters
    ----------
    path : str
        The NetCDF file (the first part of :func:`nc_spec`).
    names : str or None
        ``NAME=VAR,...`` renames, ``NAME`` one of ``u, v, w, x, y, z, t``; the rest are
        recognised from the file's CF attributes.
    where : str
        Prefix of every error message.
    origin : (lat, lon), optional
        Geographic origin, for a grid in degrees.
    start : str, optional
        Mission start epoch (ISO 8601).

    Returns
    -------
    (GriddedCurrent, GriddedSeabed or None)
        The field and the floor its missing cells imply (None when there are none).

    Raises
    ------
    InvalidInput
        A malformed rename, a missing or unreadable file, xarray missing, or a variable
        missing (the message says how to rename one).
    """
    renames = _nc_names(names, _NC_CURRENT_NAMES, where)
    path = existing_file(path, where)
    _check_netcdf(path, where)
    return made(where, _renaming_hint(load_current_and_land, _NC_CURRENT_NAMES), path,
                origin=origin, start=start, **renames)


def read_nc_seabed(path: str, names: str | None, where: str,
                   origin: tuple[float, float] | None = None) -> GriddedSeabed:
    """:func:`~auvopt.environment.load_seabed` of a ``FILE.nc[:NAME=VAR,...]`` spec.

    Parameters
    ----------
    path : str
        The NetCDF file (the first part of :func:`nc_spec`).
    names : str or None
        ``NAME=VAR,...`` renames, ``NAME`` one of ``depth, elevation, x, y``.
    where : str
        Prefix of every error message.
    origin : (lat, lon), optional
        Geographic origin, for a grid in degrees.

    Returns
    -------
    GriddedSeabed
        The seabed, its axes sorted increasing.

    Raises
    ------
    InvalidInput
        As :func:`read_nc_current`.
    """
    renames = _nc_names(names, _NC_SEABED_NAMES, where)
    path = existing_file(path, where)
    _check_netcdf(path, where)
    return made(where, _renaming_hint(load_seabed, _NC_SEABED_NAMES), path, origin=origin,
                **renames)


# ----------------------------------------------------------------------------------------
# no-go zones


def _zone_value(key: str, value: object, where: str) -> object:
    """A zone field: ``name`` a string, every other key a finite number."""
    if key == "name":
        if not isinstance(value, str):
            raise InvalidInput(f"{where}: name must be a string, got {value!r}")
        return value
    if isinstance(value, str):
        return finite_float(value, key, where)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidInput(f"{where}: {key} must be a number [m], got {value!r}")
    if not math.isfinite(value):
        raise InvalidInput(f"{where}: {key} must be finite, got {value!r}")
    return float(value)


def zone_from_fields(kind: str, fields: Mapping[str, object], where: str) -> Cylinder | Sphere:
    """A no-go zone of ``kind`` from its fields.

    Parameters
    ----------
    kind : str
        ``"cylinder"`` or ``"sphere"`` (a key of :data:`ZONE_KEYS`), lower case.
    fields : mapping of str to object
        The zone's keys (:data:`ZONE_KEYS`): ``name`` a string, every other value a finite
        number [m] or its text.
    where : str
        Prefix of every error message.

    Returns
    -------
    Cylinder or Sphere
        The zone.

    Raises
    ------
    InvalidInput
        An unknown or missing key, a value of the wrong type or not finite, or a zone the
        constructor refuses.
    """
    required, optional = ZONE_KEYS[kind]
    known = (*required, *optional)
    unknown = [k for k in fields if k not in known]
    if unknown:
        raise InvalidInput(f"{where}: unknown key {unknown[0]!r} ({kind} takes "
                           f"{', '.join(known)})")
    missing = [k for k in required if k not in fields]
    if missing:
        raise InvalidInput(f"{where}: missing {', '.join(missing)} ({kind} needs "
                           f"{', '.join(required)})")
    values = {k: _zone_value(k, v, where) for k, v in fields.items()}
    return made(where, _ZONE_TYPES[kind], **values)


def read_toml_zones(path: str, where: str) -> tuple[Cylinder | Sphere, ...]:
    """Every ``[[zone]]`` table of a TOML file.

    Parameters
    ----------
    path : str
        File of ``[[zone]]`` tables only, each with ``kind = "cylinder"`` or ``"sphere"``
        and that kind's keys (:func:`zone_from_fields`).
    where : str
        Prefix of every error message (followed by ``zone N`` for a bad table).

    Returns
    -------
    tuple of Cylinder or Sphere
        The zones in file order.

    Raises
    ------
    InvalidInput
        Invalid TOML, another top-level key, no zone, or a bad zone.
    """
    try:
        with open(path, "rb") as stream:
            data = tomllib.load(stream)
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInput(f"{where}: not valid TOML ({exc})") from None
    extra = sorted(set(data) - {"zone"})
    if extra:
        raise InvalidInput(f"{where}: unknown top-level key(s) {_names(extra)} (expected "
                           f"[[zone]] tables)")
    tables = data.get("zone")
    if not isinstance(tables, list) or not tables:
        raise InvalidInput(f"{where}: no [[zone]] tables (each with kind = \"cylinder\" or "
                           f"\"sphere\" and its keys)")
    zones: list[Cylinder | Sphere] = []
    for i, table in enumerate(tables, start=1):
        here = f"{where}: zone {i}"
        if not isinstance(table, dict):  # pragma: no cover - TOML arrays of tables are dicts
            raise InvalidInput(f"{here} is not a table")
        fields = dict(table)
        kind = fields.pop("kind", None)
        if not isinstance(kind, str) or kind.strip().lower() not in ZONE_KEYS:
            raise InvalidInput(f"{here}: kind must be \"cylinder\" or \"sphere\", got "
                               f"{kind!r}")
        zones.append(zone_from_fields(kind.strip().lower(), fields, here))
    return tuple(zones)
