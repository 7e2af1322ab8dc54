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

The file forms are read by :mod:`auvopt.cli.spec_files`. Every bad spec raises
:class:`~auvopt.errors.InvalidInput` with one message naming the flag, the offending text
and what is expected. Coordinates ``x, y`` [m], ``z`` depth [m] positive down.

The parsers need no :mod:`argparse`: they take the spec text. The one line the commands
print about an environment, :func:`~auvopt.environment.describe.describe_environment`, is
the environment's own (:mod:`auvopt.environment.describe`); it is importable from here too.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

from auvopt.cli.spec_files import (
    ZONE_KEYS,
    existing_file,
    finite_float,
    key_value_pairs,
    made,
    nc_spec,
    read_csv_profile,
    read_current_npz,
    read_nc_current,
    read_nc_seabed,
    read_seabed_npz,
    read_toml_zones,
    zone_from_fields,
)
from auvopt.environment import (
    CurrentField,
    Cylinder,
    Environment,
    FlatSeabed,
    GriddedSeabed,
    Seabed,
    Seamount,
    Sphere,
    UniformCurrent,
)
from auvopt.environment.describe import describe_environment
from auvopt.environment.ocean import with_land
from auvopt.errors import InvalidInput

__all__ = [
    "AVOID_FORMS",
    "CURRENT_FORMS",
    "SEABED_FORMS",
    "build_environment",
    "describe_environment",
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

_SEAMOUNT_FIELDS = ("DEPTH", "HEIGHT", "X0", "Y0", "RADIUS")


def _where(flag: str, spec: str) -> str:
    """``"--current '0,x'"``: the prefix of every message about one spec."""
    return f"{flag} {spec!r}"


def _suffix(spec: str) -> str:
    """The lower-case file suffix of ``spec`` (``".npz"``), or ``""``."""
    return os.path.splitext(spec.strip())[1].lower()


# ----------------------------------------------------------------------------------------
# current


def parse_current(spec: str, flag: str = "--current", *,
                  origin: tuple[float, float] | None = None, start: str | None = None
                  ) -> CurrentField:
    """The current of a ``--current`` spec.

    Parameters
    ----------
    spec : str
        ``U,V[,W]``: a uniform current [m/s] (``W`` positive down, default 0);
        ``FILE.npz``: arrays ``x, y, z`` [m] (increasing axes), ``u, v`` [m/s] of shape
        ``(nx, ny, nz)`` or ``(nx, ny, nz, nt)``, optional ``w`` [m/s] and ``t`` [s];
        ``FILE.csv``: header ``z,u,v[,w]``, one row per depth [m, m/s];
        ``FILE.nc[:NAME=VAR,...]``: NetCDF velocities on axes ``x, y[, z][, t]``,
        recognised from CF attributes or named by ``NAME=VAR`` (``NAME`` one of
        ``u, v, w, x, y, z, t``); missing cells (land) are refused here:
        :func:`build_environment` keeps them as an obstacle.
    flag : str
        The option named in error messages.
    origin : (lat, lon), optional
        Geographic origin [deg], for a NetCDF grid in degrees.
    start : str, optional
        Mission start epoch (ISO 8601), for a NetCDF time axis.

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
    nc = nc_spec(spec)
    if nc is not None:
        current, land = read_nc_current(nc[0], nc[1], where, origin, start)
        if land is not None:
            raise InvalidInput(f"{where}: the file has missing (land) cells; "
                               "build_environment keeps them as an obstacle")
        return current
    suffix = _suffix(spec)
    if suffix == ".npz":
        return read_current_npz(existing_file(spec, where), where)
    if suffix == ".csv":
        return read_csv_profile(existing_file(spec, where), where)
    fields = spec.split(",")
    if len(fields) not in (2, 3) or not all(f.strip() for f in fields):
        raise InvalidInput(f"{where}: expected {CURRENT_FORMS}")
    u, v, *w = (finite_float(f, name, where) for f, name in zip(fields, "UVW", strict=False))
    return made(where, UniformCurrent, u, v, w[0] if w else 0.0)


# ----------------------------------------------------------------------------------------
# seabed


def parse_seabed(spec: str, flag: str = "--seabed", *,
                 origin: tuple[float, float] | None = None) -> Seabed:
    """The seabed of a ``--seabed`` spec.

    Parameters
    ----------
    spec : str
        ``DEPTH``: a flat seabed at ``DEPTH > 0`` [m]; ``seamount:DEPTH,HEIGHT,X0,Y0,RADIUS``:
        ``h = DEPTH - HEIGHT*exp(-((x-X0)^2 + (y-Y0)^2)/RADIUS^2)`` [m];
        ``FILE.npz``: arrays ``x, y`` [m] (increasing) and ``depth`` [m] of shape
        ``(nx, ny)``; ``FILE.nc[:NAME=VAR,...]``: a NetCDF depth (positive down) or
        elevation (positive up, as GEBCO's) on axes ``x, y``, recognised from CF
        attributes or named (``NAME`` one of ``depth, elevation, x, y``).
    flag : str
        The option named in error messages.
    origin : (lat, lon), optional
        Geographic origin [deg], for a NetCDF grid in degrees.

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
    nc = nc_spec(spec)
    if nc is not None:
        return read_nc_seabed(nc[0], nc[1], where, origin)
    text = spec.strip()
    if _suffix(text) == ".npz":
        return read_seabed_npz(existing_file(text, where), where)
    kind, sep, body = text.partition(":")
    if sep and kind.strip().lower() == "seamount":
        fields = body.split(",")
        if len(fields) != len(_SEAMOUNT_FIELDS):
            raise InvalidInput(f"{where}: expected seamount:{','.join(_SEAMOUNT_FIELDS)} "
                               f"in m, got {len(fields)} field(s)")
        values = [finite_float(f, name, where) for f, name in zip(fields, _SEAMOUNT_FIELDS,
                                                                  strict=True)]
        return made(where, Seamount, *values)
    try:
        depth = float(text)
    except ValueError:
        raise InvalidInput(f"{where}: expected {SEABED_FORMS}") from None
    return made(where, FlatSeabed, depth)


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


def _inline_zone(spec: str, where: str) -> Cylinder | Sphere:
    """A zone from ``KIND:KEY=VALUE,...``."""
    kind, sep, body = spec.strip().partition(":")
    kind = kind.strip().lower()
    if not sep or kind not in ZONE_KEYS:
        raise InvalidInput(f"{where}: expected {AVOID_FORMS}")
    fields: dict[str, str] = {}
    form = f"KEY=VALUE (expected {kind}:{'=..,'.join(ZONE_KEYS[kind][0])}=..[,...])"
    for key, value in key_value_pairs(body, where, form):
        if key in fields:
            raise InvalidInput(f"{where}: {key} given twice")
        fields[key] = value
    return zone_from_fields(kind, fields, where)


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
        return read_toml_zones(existing_file(spec, where), where)
    return (_inline_zone(spec, where),)


# ----------------------------------------------------------------------------------------
# environment


def build_environment(current: str | None = None, seabed: str | None = None,
                      min_altitude: str | None = None, avoid: Sequence[str] = (), *,
                      origin: tuple[float, float] | None = None, start: str | None = None
                      ) -> Environment:
    """The :class:`~auvopt.Environment` of the command-line specs (any may be absent).

    Parameters
    ----------
    current, seabed : str or None
        ``--current`` and ``--seabed`` specs (:func:`parse_current`, :func:`parse_seabed`).
        A NetCDF current's missing cells are land: they join the seabed
        (:func:`auvopt.environment.ocean.with_land`).
    min_altitude : str or None
        ``--min-altitude`` [m]; needs a seabed. Default 0.
    avoid : sequence of str
        ``--avoid`` specs (:func:`parse_avoid`), zones kept in order.
    origin : (lat, lon), optional
        ``--origin``: the geographic origin, for NetCDF grids in degrees.
    start : str, optional
        ``--start``: the mission start epoch, for a NetCDF time axis.

    Returns
    -------
    Environment
        Calm (:attr:`~auvopt.Environment.is_calm`) when nothing is given.

    Raises
    ------
    InvalidInput
        A bad spec, or ``min_altitude`` without a seabed.
    """
    field, land = _current_and_land(current, origin, start)
    bed = None if seabed is None else parse_seabed(seabed, origin=origin)
    if land is not None:
        bed = with_land(bed, land)
    altitude = 0.0
    if min_altitude is not None:
        altitude = parse_min_altitude(min_altitude)
        if bed is None:
            raise InvalidInput(f"--min-altitude {min_altitude!r}: needs --seabed (the height "
                               f"is above the seabed)")
    zones = tuple(z for spec in avoid for z in parse_avoid(spec))
    return Environment(current=field, seabed=bed, min_altitude=altitude, zones=zones)


def _current_and_land(spec: str | None, origin: tuple[float, float] | None,
                      start: str | None) -> tuple[CurrentField | None, GriddedSeabed | None]:
    if spec is None:
        return None, None
    nc = nc_spec(spec)
    if nc is None:
        return parse_current(spec, origin=origin, start=start), None
    return read_nc_current(nc[0], nc[1], _where("--current", spec), origin, start)
