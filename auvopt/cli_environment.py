"""Command-line specs of the mission environment: ``--current``, ``--seabed``, ``--avoid``.

One parser per spec kind, each returning the environment object it describes, and
:func:`build_environment` combining them into an :class:`~auvopt.Environment`
(see ``docs/environment_files.md`` for every form and file layout):

``--current SPEC`` (:func:`parse_current`)
    ``U,V[,W]`` [m/s] (:class:`~auvopt.UniformCurrent`); ``FILE.npz`` with arrays
    ``x, y, z, u, v[, w][, t]`` (:class:`~auvopt.GriddedCurrent`); ``FILE.csv`` with the
    header ``z,u,v[,w]`` (:class:`~auvopt.DepthProfileCurrent`); ``FILE.nc[:NAME=VAR,...]``
    (:func:`auvopt.environment.load_current`, needs the ``netcdf`` extra).
``--seabed SPEC`` (:func:`parse_seabed`)
    ``DEPTH`` [m] (:class:`~auvopt.FlatSeabed`); ``seamount:DEPTH,HEIGHT,X0,Y0,RADIUS``
    [m] (:class:`~auvopt.Seamount`); ``FILE.npz`` with arrays ``x, y, depth``
    (:class:`~auvopt.GriddedSeabed`); ``FILE.nc[:NAME=VAR,...]``
    (:func:`auvopt.environment.load_seabed`).
``--min-altitude M`` (:func:`parse_min_altitude`)
    Height [m] to keep above the seabed; needs ``--seabed``.
``--avoid SPEC`` (:func:`parse_avoid`, repeatable)
    ``cylinder:x=..,y=..,radius=..[,z_min=..][,z_max=..][,margin=..][,name=..]``,
    ``sphere:x=..,y=..,z=..,radius=..[,margin=..][,name=..]`` or a ``FILE.toml`` of
    ``[[zone]]`` tables with ``kind = "cylinder"`` or ``"sphere"`` and the same keys.

Every bad spec raises :class:`~auvopt.errors.InvalidInput` with one message naming the
flag, the offending text and what is expected. Coordinates ``x, y`` [m], ``z`` depth [m]
positive down.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import re
import sys
import zipfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, TypeVar

import numpy as np

from auvopt.environment import (
    CurrentField,
    Cylinder,
    DepthProfileCurrent,
    Environment,
    FlatSeabed,
    GriddedCurrent,
    GriddedSeabed,
    Seabed,
    Seamount,
    Sphere,
    UniformCurrent,
    load_current,
    load_seabed,
)
from auvopt.errors import InvalidInput

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = [
    "AVOID_FORMS",
    "CURRENT_FORMS",
    "SEABED_FORMS",
    "add_environment_arguments",
    "build_environment",
    "describe_environment",
    "environment_from_args",
    "parse_avoid",
    "parse_current",
    "parse_min_altitude",
    "parse_seabed",
]

CURRENT_FORMS = "U,V[,W] in m/s, a .npz file (x,y,z,u,v[,w][,t]), a .csv file (header " \
                "z,u,v[,w]) or a .nc file"
"""What ``--current`` takes (quoted in error messages and the help)."""

SEABED_FORMS = "a depth in m, seamount:DEPTH,HEIGHT,X0,Y0,RADIUS, a .npz file (x,y,depth) " \
               "or a .nc file"
"""What ``--seabed`` takes."""

AVOID_FORMS = ("cylinder:x=..,y=..,radius=..[,z_min=..][,z_max=..][,margin=..][,name=..], "
               "sphere:x=..,y=..,z=..,radius=..[,margin=..][,name=..] or a .toml file of "
               "[[zone]] tables")
"""What ``--avoid`` takes."""

_CURRENT_ARRAYS = ("x", "y", "z", "u", "v")
_CURRENT_OPTIONAL = ("w", "t")
_SEABED_ARRAYS = ("x", "y", "depth")
_PROFILE_COLUMNS = ("z", "u", "v")
_T = TypeVar("_T")

_NC_CURRENT_NAMES = ("u", "v", "w", "x", "y", "z", "t")
_NC_SEABED_NAMES = ("depth", "x", "y")
_SEAMOUNT_FIELDS = ("DEPTH", "HEIGHT", "X0", "Y0", "RADIUS")
_NETCDF_EXTRA = 'reading NetCDF needs xarray and netCDF4 (the netcdf extra): ' \
                'pip install "auvopt[netcdf]"'

#: required and optional keys of each zone kind, in the order of the constructor
_ZONE_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "cylinder": (("x", "y", "radius"), ("z_min", "z_max", "margin", "name")),
    "sphere": (("x", "y", "z", "radius"), ("margin", "name")),
}
_ZONE_TYPES: dict[str, Callable[..., Cylinder | Sphere]] = {"cylinder": Cylinder,
                                                           "sphere": Sphere}


def _where(flag: str, spec: str) -> str:
    """``"--current '0,x'"``: the prefix of every message about one spec."""
    return f"{flag} {spec!r}"


def _suffix(spec: str) -> str:
    """The lower-case file suffix of ``spec`` (``".npz"``), or ``""``."""
    return os.path.splitext(spec.strip())[1].lower()


def _existing_file(spec: str, where: str) -> str:
    """``spec`` stripped, if it names a file; else InvalidInput."""
    path = spec.strip()
    if not os.path.isfile(path):
        raise InvalidInput(f"{where}: no such file")
    return path


def _float(text: str, what: str, where: str) -> float:
    """``text`` as a finite float, else InvalidInput naming ``what``."""
    try:
        value = float(text)
    except ValueError:
        raise InvalidInput(f"{where}: {what} {text.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise InvalidInput(f"{where}: {what} must be finite, got {text.strip()!r}")
    return value


def _made(where: str, factory: Callable[..., _T], *args: Any, **kwargs: Any) -> _T:
    """``factory(*args, **kwargs)``; its InvalidInput prefixed with the spec it came from."""
    try:
        return factory(*args, **kwargs)
    except InvalidInput as exc:
        raise InvalidInput(f"{where}: {exc}") from None


def _names(items: Iterable[str]) -> str:
    """``"'a', 'b'"``."""
    return ", ".join(repr(i) for i in items)


# ----------------------------------------------------------------------------------------
# files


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


def _csv_profile(path: str, where: str) -> DepthProfileCurrent:
    """A depth profile from a CSV file with the header ``z,u,v[,w]``."""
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
            columns[name].append(_float(cell, f"line {number}: {name}", where))
    return _made(where, DepthProfileCurrent, columns["z"], columns["u"], columns["v"],
                 columns.get("w"))


_NC_SPEC = re.compile(r"^(?P<path>.*\.nc)(?::(?P<names>.*))?$", re.IGNORECASE | re.DOTALL)


def _nc_spec(spec: str) -> tuple[str, str | None] | None:
    """``(path, "NAME=VAR,...")`` of a ``FILE.nc[:NAME=VAR,...]`` spec, else None."""
    m = _NC_SPEC.match(spec.strip())
    return None if m is None else (m["path"], m["names"])


def _nc_names(text: str | None, allowed: Sequence[str], where: str) -> dict[str, str]:
    """The ``NAME=VAR`` renames of a NetCDF spec (names in ``allowed``)."""
    if text is None or not text.strip():
        return {}
    out: dict[str, str] = {}
    for item in text.split(","):
        key, sep, value = (s.strip() for s in item.partition("="))
        if not sep or not value:
            raise InvalidInput(f"{where}: {item.strip()!r} is not NAME=VARIABLE (NAME one of "
                               f"{', '.join(allowed)})")
        if key not in allowed:
            raise InvalidInput(f"{where}: unknown name {key!r} (one of {', '.join(allowed)})")
        out[key] = value
    return out


def _nc_variables(path: str, where: str) -> set[str]:
    """Names of every variable and dimension of a NetCDF file (xarray needed)."""
    try:
        import xarray
    except ImportError:
        raise InvalidInput(f"{where}: {_NETCDF_EXTRA}") from None
    try:
        with xarray.open_dataset(path) as ds:
            return {str(n) for n in (*ds.variables, *ds.dims)}
    except (OSError, ValueError) as exc:
        raise InvalidInput(f"{where}: not a readable NetCDF file ({_one_line(exc)})") from None


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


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


def _nc_current(spec: str, path: str, names: str | None, where: str) -> GriddedCurrent:
    """:func:`load_current` of a ``FILE.nc[:NAME=VAR,...]`` spec.

    ``w`` and ``t`` are read when renamed or when the file has a variable of that name.
    """
    renames = _nc_names(names, _NC_CURRENT_NAMES, where)
    path = _existing_file(path, where)
    found = _nc_variables(path, where)
    for optional in ("w", "t"):
        if optional not in renames and optional in found:
            renames[optional] = optional
    return _made(where, _renaming_hint(load_current, _NC_CURRENT_NAMES), path, **renames)


def _nc_seabed(path: str, names: str | None, where: str) -> GriddedSeabed:
    """:func:`load_seabed` of a ``FILE.nc[:NAME=VAR,...]`` spec."""
    renames = _nc_names(names, _NC_SEABED_NAMES, where)
    path = _existing_file(path, where)
    _nc_variables(path, where)
    return _made(where, _renaming_hint(load_seabed, _NC_SEABED_NAMES), path, **renames)


# ----------------------------------------------------------------------------------------
# current


def parse_current(spec: str, flag: str = "--current") -> CurrentField:
    """The current of a ``--current`` spec.

    Parameters
    ----------
    spec : str
        ``U,V[,W]``: a uniform current [m/s] (``W`` positive down, default 0);
        ``FILE.npz``: arrays ``x, y, z`` [m] (increasing axes), ``u, v`` [m/s] of shape
        ``(nx, ny, nz)`` or ``(nx, ny, nz, nt)``, optional ``w`` [m/s] and ``t`` [s];
        ``FILE.csv``: header ``z,u,v[,w]``, one row per depth [m, m/s];
        ``FILE.nc[:NAME=VAR,...]``: NetCDF variables ``u, v[, w]`` on axes
        ``x, y, z[, t]``, renamed by ``NAME=VAR`` (``w`` and ``t`` read when present).
    flag : str
        The option named in error messages.

    Returns
    -------
    CurrentField
        :class:`~auvopt.UniformCurrent`, :class:`~auvopt.GriddedCurrent` or
        :class:`~auvopt.DepthProfileCurrent`.

    Raises
    ------
    InvalidInput
        A malformed spec, a missing or malformed file, or xarray missing for ``.nc``; the
        message names ``flag``, ``spec`` and the expected form.
    """
    where = _where(flag, spec)
    nc = _nc_spec(spec)
    if nc is not None:
        return _nc_current(spec, nc[0], nc[1], where)
    suffix = _suffix(spec)
    if suffix == ".npz":
        a = _npz(_existing_file(spec, where), where, _CURRENT_ARRAYS, _CURRENT_OPTIONAL)
        return _made(where, GriddedCurrent, a["x"], a["y"], a["z"], a["u"], a["v"],
                     a.get("w"), a.get("t"))
    if suffix == ".csv":
        return _csv_profile(_existing_file(spec, where), where)
    fields = spec.split(",")
    if len(fields) not in (2, 3) or not all(f.strip() for f in fields):
        raise InvalidInput(f"{where}: expected {CURRENT_FORMS}")
    u, v, *w = (_float(f, name, where) for f, name in zip(fields, "UVW", strict=False))
    return _made(where, UniformCurrent, u, v, w[0] if w else 0.0)


# ----------------------------------------------------------------------------------------
# seabed


def parse_seabed(spec: str, flag: str = "--seabed") -> Seabed:
    """The seabed of a ``--seabed`` spec.

    Parameters
    ----------
    spec : str
        ``DEPTH``: a flat seabed at ``DEPTH > 0`` [m]; ``seamount:DEPTH,HEIGHT,X0,Y0,RADIUS``:
        ``h = DEPTH - HEIGHT*exp(-((x-X0)^2 + (y-Y0)^2)/RADIUS^2)`` [m];
        ``FILE.npz``: arrays ``x, y`` [m] (increasing) and ``depth`` [m] of shape
        ``(nx, ny)``; ``FILE.nc[:NAME=VAR,...]``: NetCDF variable ``depth`` on axes ``x, y``.
    flag : str
        The option named in error messages.

    Returns
    -------
    Seabed
        :class:`~auvopt.FlatSeabed`, :class:`~auvopt.Seamount` or
        :class:`~auvopt.GriddedSeabed`.

    Raises
    ------
    InvalidInput
        A malformed spec or file; the message names ``flag``, ``spec`` and what is expected.
    """
    where = _where(flag, spec)
    nc = _nc_spec(spec)
    if nc is not None:
        return _nc_seabed(nc[0], nc[1], where)
    text = spec.strip()
    if _suffix(text) == ".npz":
        a = _npz(_existing_file(text, where), where, _SEABED_ARRAYS, ())
        return _made(where, GriddedSeabed, a["x"], a["y"], a["depth"])
    kind, sep, body = text.partition(":")
    if sep and kind.strip().lower() == "seamount":
        fields = body.split(",")
        if len(fields) != len(_SEAMOUNT_FIELDS):
            raise InvalidInput(f"{where}: expected seamount:{','.join(_SEAMOUNT_FIELDS)} "
                               f"in m, got {len(fields)} field(s)")
        values = [_float(f, name, where) for f, name in zip(fields, _SEAMOUNT_FIELDS,
                                                              strict=True)]
        return _made(where, Seamount, *values)
    try:
        depth = float(text)
    except ValueError:
        raise InvalidInput(f"{where}: expected {SEABED_FORMS}") from None
    return _made(where, FlatSeabed, depth)


def parse_min_altitude(spec: str, flag: str = "--min-altitude") -> float:
    """The minimum altitude [m] of a ``--min-altitude`` spec: a finite number ``>= 0``.

    Parameters
    ----------
    spec : str
        Height to keep above the seabed [m].
    flag : str
        The option named in error messages.

    Returns
    -------
    float
        The height [m].

    Raises
    ------
    InvalidInput
        Not a number, not finite, or negative (the message names ``flag`` and ``spec``).
    """
    where = _where(flag, spec)
    try:
        value = float(spec)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0.0):
        raise InvalidInput(f"{where}: expected a height above the seabed in m, a finite "
                           f"number >= 0")
    return value


# ----------------------------------------------------------------------------------------
# no-go zones


def _zone_value(key: str, value: object, where: str) -> object:
    """A zone field: ``name`` a string, every other key a finite number."""
    if key == "name":
        if not isinstance(value, str):
            raise InvalidInput(f"{where}: name must be a string, got {value!r}")
        return value
    if isinstance(value, str):
        return _float(value, key, where)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidInput(f"{where}: {key} must be a number [m], got {value!r}")
    if not math.isfinite(value):
        raise InvalidInput(f"{where}: {key} must be finite, got {value!r}")
    return float(value)


def _zone(kind: str, fields: Mapping[str, object], where: str) -> Cylinder | Sphere:
    """A zone of ``kind`` from its fields (every key checked against the kind's keys)."""
    required, optional = _ZONE_KEYS[kind]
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
    return _made(where, _ZONE_TYPES[kind], **values)


def _inline_zone(spec: str, where: str) -> Cylinder | Sphere:
    """A zone from ``KIND:KEY=VALUE,...``."""
    kind, sep, body = spec.strip().partition(":")
    kind = kind.strip().lower()
    if not sep or kind not in _ZONE_KEYS:
        raise InvalidInput(f"{where}: expected {AVOID_FORMS}")
    fields: dict[str, str] = {}
    for item in body.split(","):
        key, eq, value = (s.strip() for s in item.partition("="))
        if not eq or not key:
            raise InvalidInput(f"{where}: {item.strip()!r} is not KEY=VALUE (expected "
                               f"{kind}:{'=..,'.join(_ZONE_KEYS[kind][0])}=..[,...])")
        if key in fields:
            raise InvalidInput(f"{where}: {key} given twice")
        fields[key] = value
    return _zone(kind, fields, where)


def _toml_zones(path: str, where: str) -> tuple[Cylinder | Sphere, ...]:
    """Every ``[[zone]]`` table of a TOML file."""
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
        if not isinstance(kind, str) or kind.strip().lower() not in _ZONE_KEYS:
            raise InvalidInput(f"{here}: kind must be \"cylinder\" or \"sphere\", got "
                               f"{kind!r}")
        zones.append(_zone(kind.strip().lower(), fields, here))
    return tuple(zones)


def parse_avoid(spec: str, flag: str = "--avoid") -> tuple[Cylinder | Sphere, ...]:
    """The no-go zone(s) of one ``--avoid`` spec.

    Parameters
    ----------
    spec : str
        ``cylinder:x=..,y=..,radius=..[,z_min=..][,z_max=..][,margin=..][,name=..]``
        (vertical cylinder; ``z_min``/``z_max`` depths [m] of its top and bottom, unbounded
        when omitted), ``sphere:x=..,y=..,z=..,radius=..[,margin=..][,name=..]`` (lengths
        [m]), or ``FILE.toml`` of ``[[zone]]`` tables with ``kind = "cylinder"`` or
        ``"sphere"`` and the same keys.
    flag : str
        The option named in error messages.

    Returns
    -------
    tuple of Cylinder or Sphere
        One zone for an inline spec, every zone of a file.

    Raises
    ------
    InvalidInput
        Unknown kind or key, a missing key, a non-number, a zone the constructor refuses
        (``radius <= 0``, ``z_min > z_max`` ...) or a malformed file; the message names
        ``flag``, ``spec`` (and the zone's number in a file) and what is expected.
    """
    where = _where(flag, spec)
    if _suffix(spec) == ".toml":
        return _toml_zones(_existing_file(spec, where), where)
    return (_inline_zone(spec, where),)


# ----------------------------------------------------------------------------------------
# environment


def build_environment(current: str | None = None, seabed: str | None = None,
                      min_altitude: str | None = None, avoid: Sequence[str] = ()
                      ) -> Environment:
    """The :class:`~auvopt.Environment` of the command-line specs (any may be absent).

    Parameters
    ----------
    current, seabed : str or None
        ``--current`` and ``--seabed`` specs (:func:`parse_current`, :func:`parse_seabed`).
    min_altitude : str or None
        ``--min-altitude`` [m]; needs ``seabed``. Default 0.
    avoid : sequence of str
        ``--avoid`` specs (:func:`parse_avoid`), zones kept in order.

    Returns
    -------
    Environment
        Calm (:attr:`~auvopt.Environment.is_calm`) when nothing is given.

    Raises
    ------
    InvalidInput
        A bad spec, or ``min_altitude`` without ``seabed``.
    """
    altitude = 0.0
    if min_altitude is not None:
        altitude = parse_min_altitude(min_altitude)
        if seabed is None:
            raise InvalidInput(f"--min-altitude {min_altitude!r}: needs --seabed (the height "
                               f"is above the seabed)")
    zones = tuple(z for spec in avoid for z in parse_avoid(spec))
    return Environment(current=None if current is None else parse_current(current),
                       seabed=None if seabed is None else parse_seabed(seabed),
                       min_altitude=altitude, zones=zones)


def environment_from_args(args: argparse.Namespace) -> Environment | None:
    """The environment of the flags added by :func:`add_environment_arguments`.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``current``, ``seabed``, ``min_altitude`` (str or None) and
        ``avoid`` (list of str or None).

    Returns
    -------
    Environment or None
        None when no flag was given (still water, no seabed, no zones).

    Raises
    ------
    InvalidInput
        A bad spec (see :func:`build_environment`).
    """
    env = build_environment(args.current, args.seabed, args.min_altitude, args.avoid or ())
    return None if env.is_calm else env


def add_environment_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--current``, ``--seabed``, ``--min-altitude`` and ``--avoid`` to ``parser``.

    The values stay text; :func:`environment_from_args` parses them (so that a bad file
    gets the full message, not argparse's ``invalid value``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The (sub-)command parser; the flags go into an ``environment`` argument group.
    """
    group = parser.add_argument_group(
        "environment", "currents, bathymetry and no-go zones (docs/environment_files.md)")
    group.add_argument("--current", metavar="SPEC", help=f"ocean current: {CURRENT_FORMS}")
    group.add_argument("--seabed", metavar="SPEC", help=f"seabed depth: {SEABED_FORMS}")
    group.add_argument("--min-altitude", metavar="M",
                       help="height to keep above the seabed [m] (needs --seabed)")
    group.add_argument("--avoid", action="append", metavar="SPEC",
                       help=f"no-go zone, repeatable: {AVOID_FORMS}")


# ----------------------------------------------------------------------------------------
# description


def _span(axis: Any, unit: str) -> str:
    return f"{float(axis[0]):g}..{float(axis[-1]):g} {unit}"


def _describe_current(c: CurrentField) -> str:
    if isinstance(c, UniformCurrent):
        return f"uniform (u, v, w) = ({c.u:g}, {c.v:g}, {c.w:g}) m/s"
    if isinstance(c, DepthProfileCurrent):
        return f"depth profile at {c.z.size} depths (z {_span(c.z, 'm')})"
    if isinstance(c, GriddedCurrent):
        axes = [("x", c.x, "m"), ("y", c.y, "m"), ("z", c.z, "m")]
        if c.t is not None:
            axes.append(("t", c.t, "s"))
        nodes = "x".join(str(a.size) for _, a, _ in axes)
        spans = ", ".join(f"{n} {_span(a, u)}" for n, a, u in axes)
        return f"gridded on {nodes} nodes ({spans})"
    return type(c).__name__


def _describe_seabed(s: Seabed, min_altitude: float) -> str:
    if isinstance(s, FlatSeabed):
        text = f"flat at {s.water_depth:g} m"
    elif isinstance(s, Seamount):
        text = (f"seamount on {s.water_depth:g} m, {s.height:g} m high at ({s.x0:g}, "
                f"{s.y0:g}), radius {s.radius:g} m")
    elif isinstance(s, GriddedSeabed):
        text = (f"gridded on {s.x.size}x{s.y.size} nodes (depth "
                f"{float(s.depths.min()):g}..{float(s.depths.max()):g} m)")
    else:
        text = type(s).__name__
    return f"{text}, min altitude {min_altitude:g} m"


def _describe_zone(z: Cylinder | Sphere) -> str:
    if isinstance(z, Sphere):
        shape = f"sphere at ({z.x:g}, {z.y:g}, {z.z:g})"
    else:
        depths = "" if not z.bounded else (
            f", z {'-inf' if z.z_min is None else f'{z.z_min:g}'}.."
            f"{'inf' if z.z_max is None else f'{z.z_max:g}'} m")
        shape = f"cylinder at ({z.x:g}, {z.y:g}){depths}"
    name = f"{z.name!r} " if z.name else ""
    return f"{name}{shape}, radius {z.radius:g} m + margin {z.margin:g} m"


def describe_environment(env: Environment) -> str:
    """One line naming what ``env`` sets: current, seabed and no-go zones.

    Parameters
    ----------
    env : Environment
        The environment to describe (lengths in m, velocities in m/s).

    Returns
    -------
    str
        For example ``"current uniform (u, v, w) = (0, 0.3, 0) m/s; seabed flat at 60 m,
        min altitude 5 m"``; ``"calm"`` when nothing is set.
    """
    parts: list[str] = []
    if env.current is not None:
        parts.append(f"current {_describe_current(env.current)}")
    if env.seabed is not None:
        parts.append(f"seabed {_describe_seabed(env.seabed, env.min_altitude)}")
    if env.zones:
        parts.append(f"{len(env.zones)} no-go zone(s): "
                     + ", ".join(_describe_zone(z) for z in env.zones))
    return "; ".join(parts) or "calm"
