"""Mission files: the waypoints and settings of ``auvopt plan --mission FILE``.

TOML: ``[[waypoint]]`` tables, each with an optional time ``t`` [s] (left out, ``"-"``
or ``"free"``: a free time) and either ``x, y, z`` [m] or ``lat, lon, depth`` [deg, deg,
m], every waypoint in the same form; top-level keys ``origin = [lat, lon]`` [deg] (the
plane's origin; default for lat/lon waypoints: the first one), the environment specs of
the command line ``current``, ``seabed``, ``min_altitude``, ``avoid`` (a list) and
``start`` (``docs/environment_files.md``), ``[[constraint]]`` tables
(:mod:`auvopt.cli.constraint_tables`, ``docs/constraints.md``) and an ``[options]``
table with ``planner``,
``objective``, ``time_price`` [J/s], ``solver``, ``grid``, ``max_iter``,
``hotel_power`` [W] and ``battery_wh`` [Wh]::

    origin = [43.70, 10.30]
    current = "0.2,0,0"
    [options]
    planner = "nlp"
    [[waypoint]]
    t = 0
    lat = 43.70
    lon = 10.30
    depth = 0
    [[waypoint]]
    lat = 43.71
    lon = 10.30
    depth = 40

CSV: the header ``t,x,y,z`` or ``t,lat,lon,depth``, one waypoint per line (an empty
``t``: a free time). Every fault is one :class:`~auvopt.InvalidInput` line naming the
file, the waypoint (``[[waypoint]] 2``, zero-based) or line, and the key.
"""

from __future__ import annotations

import csv
import difflib
import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from auvopt.cli.constraint_tables import read_constraints
from auvopt.cli.specs import build_environment
from auvopt.constraints import Constraint
from auvopt.environment import Environment, with_constraints
from auvopt.environment.geo import GeoFrame
from auvopt.errors import InvalidInput, MissingDependency
from auvopt.nlp.options import SOLVERS, Objective
from auvopt.waypoint import Waypoint

__all__ = ["GEO_KEYS", "OPTION_KEYS", "PLANE_KEYS", "MissionFile", "read_mission"]

PLANE_KEYS = ("t", "x", "y", "z")
"""A waypoint in the plane: time [s], x east, y north, z depth [m]."""
GEO_KEYS = ("t", "lat", "lon", "depth")
"""A geographic waypoint: time [s], latitude, longitude [deg], depth [m]."""
OPTION_KEYS = ("planner", "objective", "time_price", "solver", "grid", "max_iter",
               "hotel_power", "battery_wh")
"""The keys of ``[options]``, named as the ``auvopt plan`` flags (``--max-iter``)."""

_TEXT_KEYS = ("current", "seabed", "start")
_TOP_KEYS = ("waypoint", "origin", *_TEXT_KEYS, "min_altitude", "avoid", "options",
             "constraint")
_CHOICES: Mapping[str, Sequence[str]] = {
    "planner": ("baseline", "nlp"), "objective": tuple(o.value for o in Objective),
    "solver": tuple(SOLVERS)}
_FREE = ("", "-", "free")

Row = tuple[float | None, float, float, float]


@dataclass(frozen=True)
class MissionFile:
    """What a mission file holds.

    Attributes
    ----------
    path : str
    waypoints : list of Waypoint
        In the plane [s, m] (lat/lon waypoints projected about ``origin``).
    geo : bool
        Whether the file gave latitude, longitude and depth.
    origin : (lat, lon) or None
        The plane's geographic origin [deg]; always set when ``geo``.
    current, seabed, min_altitude, start : str or None
        Environment specs as the flags of the same names take them.
    avoid : tuple of str
        ``--avoid`` specs.
    options : dict
        The ``[options]`` given (keys of :data:`OPTION_KEYS`), checked for type and range.
    constraints : tuple of Constraint
        The ``[[constraint]]`` tables (:mod:`auvopt.cli.constraint_tables`).
    """

    path: str
    waypoints: list[Waypoint]
    geo: bool = False
    origin: tuple[float, float] | None = None
    current: str | None = None
    seabed: str | None = None
    min_altitude: str | None = None
    start: str | None = None
    avoid: tuple[str, ...] = ()
    options: dict[str, Any] = field(default_factory=dict)
    constraints: tuple[Constraint, ...] = ()

    def environment(self) -> Environment:
        """The environment of the specs (:func:`auvopt.cli.specs.build_environment`)
        with the file's constraints; calm when the file gives none."""
        env = build_environment(self.current, self.seabed, self.min_altitude, self.avoid,
                                origin=self.origin, start=self.start)
        return with_constraints(env, self.constraints) or env


def _fail(path: str, where: str, problem: str) -> InvalidInput:
    return InvalidInput(f"{path}: {where}: {problem}" if where else f"{path}: {problem}")


def _unknown(path: str, where: str, key: str, known: Sequence[str]) -> InvalidInput:
    close = difflib.get_close_matches(key, known, n=1)
    hint = f"; did you mean '{close[0]}'?" if close else ""
    return _fail(path, where, f"unknown key '{key}'{hint} (known: {', '.join(known)})")


def _number(path: str, where: str, key: str, value: object) -> float:
    """A finite float (not a bool) for ``key``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _fail(path, where, f"key '{key}' must be a finite number, got {value!r}")
    return float(value)


def _time(path: str, where: str, value: object) -> float | None:
    """A waypoint time [s], None for a free one."""
    if value is None or (isinstance(value, str) and value.strip().lower() in _FREE):
        return None
    return _number(path, where, "t", value)


def _form(first: object) -> tuple[str, ...]:
    """The keys of the file's waypoint form, from its first waypoint."""
    return GEO_KEYS if isinstance(first, dict) and ("lat" in first or "lon" in first) \
        else PLANE_KEYS


def _toml_row(path: str, i: int, table: object, keys: tuple[str, ...]) -> Row:
    """``(t, a, b, depth)`` of ``[[waypoint]] i``."""
    where = f"[[waypoint]] {i}"
    if not isinstance(table, dict):
        raise _fail(path, where, f"must be a table, got {table!r}")
    other = GEO_KEYS if keys == PLANE_KEYS else PLANE_KEYS
    for key in table:
        if key not in keys:
            if key in other:
                raise _fail(path, where, f"key '{key}': every waypoint must give "
                            f"{', '.join(keys[1:])} as waypoint 0 does")
            raise _unknown(path, where, key, keys)
    missing = [k for k in keys[1:] if k not in table]
    if missing:
        raise _fail(path, where, f"missing key '{missing[0]}' (a waypoint has "
                    f"{', '.join(keys[1:])} and an optional t)")
    a, b, c = (_number(path, where, k, table[k]) for k in keys[1:])
    return (_time(path, where, table.get("t")), a, b, c)


def _origin(path: str, value: object) -> tuple[float, float]:
    """``origin = [lat, lon]``, range-checked."""
    if not isinstance(value, list) or len(value) != 2:
        raise _fail(path, "", f"key 'origin' must be [lat, lon] in degrees, got {value!r}")
    lat, lon = (_number(path, "", "origin", v) for v in value)
    try:
        GeoFrame(lat, lon)
    except InvalidInput as exc:
        raise _fail(path, "", f"key 'origin': {exc}") from None
    return lat, lon


def _option(path: str, key: str, value: object) -> object:
    """One ``[options]`` value, checked."""
    where = "[options]"
    if key in _CHOICES:
        if value not in _CHOICES[key]:
            raise _fail(path, where, f"key '{key}' must be one of "
                        f"{', '.join(_CHOICES[key])}, got {value!r}")
        return value
    if key in ("grid", "max_iter"):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise _fail(path, where, f"key '{key}' must be a positive integer, got {value!r}")
        return value
    if key == "battery_wh" and value == math.inf:
        return math.inf
    number = _number(path, where, key, value)
    if number < 0 or (key == "battery_wh" and number == 0):
        rule = "> 0 [Wh]" if key == "battery_wh" else ">= 0"
        raise _fail(path, where, f"key '{key}' must be {rule}, got {value!r}")
    return number


def _options(path: str, value: object) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise _fail(path, "", f"'options' must be a table, got {value!r}")
    for key in value:
        if key not in OPTION_KEYS:
            raise _unknown(path, "[options]", key, OPTION_KEYS)
    return {key: _option(path, key, v) for key, v in value.items()}


def _text(path: str, key: str, value: object) -> str:
    if not isinstance(value, str):
        flag = "--" + key.replace("_", "-")
        raise _fail(path, "", f"key '{key}' must be a string (a spec as {flag} takes), "
                    f"got {value!r}")
    return value


def _settings(path: str, data: Mapping[str, Any]) -> dict[str, Any]:
    """The keyword arguments of :class:`MissionFile` other than the waypoints."""
    out: dict[str, Any] = {k: _text(path, k, data[k]) for k in _TEXT_KEYS if k in data}
    if "min_altitude" in data:
        alt = data["min_altitude"]
        out["min_altitude"] = alt if isinstance(alt, str) else repr(
            _number(path, "", "min_altitude", alt))
    if "avoid" in data:
        avoid = data["avoid"]
        specs = [avoid] if isinstance(avoid, str) else avoid
        if not isinstance(specs, list):
            raise _fail(path, "", f"key 'avoid' must be a list of specs, got {avoid!r}")
        out["avoid"] = tuple(_text(path, "avoid", s) for s in specs)
    if "origin" in data:
        out["origin"] = _origin(path, data["origin"])
    if "options" in data:
        out["options"] = _options(path, data["options"])
    if "constraint" in data:
        out["constraints"] = data["constraint"]  # parsed once the origin is known
    return out


def _read_toml(path: str, text: str) -> tuple[list[Row], bool, dict[str, Any]]:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise _fail(path, "", f"not valid TOML ({exc})") from None
    for key in data:
        if key not in _TOP_KEYS:
            raise _unknown(path, "", key, _TOP_KEYS)
    tables = data.get("waypoint")
    if not isinstance(tables, list) or not tables:
        raise _fail(path, "", "no [[waypoint]] tables")
    keys = _form(tables[0])
    rows = [_toml_row(path, i, table, keys) for i, table in enumerate(tables)]
    return rows, keys == GEO_KEYS, _settings(path, data)


def _csv_row(path: str, line: int, fields: Sequence[str], keys: tuple[str, ...]) -> Row:
    where = f"line {line}"
    if len(fields) != 4:
        raise _fail(path, where, f"expected 4 fields {','.join(keys)}, got {len(fields)}")
    t_text = fields[0].strip()
    t = None if t_text.lower() in _FREE else _csv_number(path, where, "t", t_text)
    a, b, c = (_csv_number(path, where, k, f) for k, f in zip(keys[1:], fields[1:]))
    return (t, a, b, c)


def _csv_number(path: str, where: str, key: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise _fail(path, where, f"{key} {text.strip()!r} is not a number") from None
    return _number(path, where, key, value)


def _read_csv(path: str, text: str) -> tuple[list[Row], bool, dict[str, Any]]:
    lines = [r for r in csv.reader(text.splitlines())]
    header = tuple(f.strip().lower() for f in lines[0]) if lines else ()
    if header not in (PLANE_KEYS, GEO_KEYS):
        raise _fail(path, "line 1", f"expected the header {','.join(PLANE_KEYS)} or "
                    f"{','.join(GEO_KEYS)}, got {','.join(header)!r}")
    rows = [_csv_row(path, n, r, header) for n, r in enumerate(lines[1:], start=2) if r]
    if not rows:
        raise _fail(path, "", "no waypoints after the header")
    return rows, header == GEO_KEYS, {}


def _project(path: str, rows: Sequence[Row], origin: tuple[float, float]) -> list[Waypoint]:
    """Geographic rows on the plane about ``origin``."""
    try:
        frame = GeoFrame(*origin)
    except InvalidInput as exc:
        raise _fail(path, "origin", str(exc)) from None
    out = []
    for i, (t, lat, lon, depth) in enumerate(rows):
        try:
            out.append(frame.waypoint(t, lat, lon, depth))
        except MissingDependency:
            raise
        except InvalidInput as exc:
            raise _fail(path, f"waypoint {i}", str(exc)) from None
    return out


def _plane(path: str, rows: Sequence[Row]) -> list[Waypoint]:
    out = []
    for i, (t, x, y, z) in enumerate(rows):
        try:
            out.append(Waypoint(t, x, y, z))
        except InvalidInput as exc:
            raise _fail(path, f"waypoint {i}", str(exc)) from None
    return out


def read_mission(path: str | Path, *, origin: tuple[float, float] | None = None
                 ) -> MissionFile:
    """Read a mission file (``.toml`` or ``.csv``; the forms are in the module's text).

    Parameters
    ----------
    path : str or Path
    origin : (lat, lon), optional
        The plane's origin [deg], in place of the file's ``origin`` (the ``--origin``
        flag); lat/lon waypoints are projected about it.

    Returns
    -------
    MissionFile
        The waypoints in the plane and the settings.

    Raises
    ------
    InvalidInput
        If the file cannot be read or is malformed: one line naming the file, the
        waypoint or line and the key.
    """
    name = str(path)
    suffix = Path(name).suffix.lower()
    if suffix not in (".toml", ".csv"):
        raise _fail(name, "", "a mission file is .toml or .csv")
    try:
        text = Path(name).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise _fail(name, "", f"cannot read ({getattr(exc, 'strerror', None) or exc})"
                    ) from None
    rows, geo, settings = (_read_toml if suffix == ".toml" else _read_csv)(name, text)
    if origin is not None:
        settings["origin"] = origin
    if geo:
        settings.setdefault("origin", (rows[0][1], rows[0][2]))
    if "constraints" in settings:
        frame = None if settings.get("origin") is None else GeoFrame(*settings["origin"])
        settings["constraints"] = read_constraints(name, settings["constraints"], frame)
    if geo:
        return MissionFile(name, _project(name, rows, settings["origin"]), geo=True,
                           **settings)
    return MissionFile(name, _plane(name, rows), **settings)
