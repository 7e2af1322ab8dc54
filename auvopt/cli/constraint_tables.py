"""The ``[[constraint]]`` tables of a TOML mission file (``docs/constraints.md``).

Each table has a ``type`` and an optional ``name``:

- ``type = "range"``: ``node`` (``[x, y, z]`` [m] or ``{lat, lon, depth}``), ``max_range``
  [m], optional ``during = [t0, t1]`` [s] (:class:`~auvopt.constraints.AcousticRange`);
- ``type = "link"``: ``node``, ``frequency`` [Hz], ``source_level``, ``noise_level`` [dB re
  1 uPa], ``min_snr`` [dB], optional ``spreading`` (default 1.5) and ``during``
  (:class:`~auvopt.constraints.AcousticLink`);
- ``type = "area"``: ``polygon`` (``[[x, y], ...]`` [m] or ``[{lat, lon}, ...]``),
  optional ``min_depth``, ``max_depth`` [m] (:class:`~auvopt.constraints.OperatingArea`).

Latitudes and longitudes are projected about the mission's origin. Every fault is one
:class:`~auvopt.InvalidInput` line naming the file, the table (``[[constraint]] 1``,
zero-based) and the key.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from auvopt.constraints import AcousticLink, AcousticRange, Constraint, OperatingArea
from auvopt.environment.geo import GeoFrame
from auvopt.errors import InvalidInput

__all__ = ["CONSTRAINT_KEYS", "read_constraints"]

#: the keys of each ``type`` (``type`` and ``name`` are allowed in all)
CONSTRAINT_KEYS: Mapping[str, tuple[str, ...]] = {
    "range": ("node", "max_range", "during"),
    "link": ("node", "frequency", "source_level", "noise_level", "min_snr", "spreading",
             "during"),
    "area": ("polygon", "min_depth", "max_depth"),
}
_REQUIRED: Mapping[str, tuple[str, ...]] = {
    "range": ("node", "max_range"),
    "link": ("node", "frequency", "source_level", "noise_level", "min_snr"),
    "area": ("polygon",),
}


class _Table:
    """One ``[[constraint]]`` table and where it is, for the messages."""

    def __init__(self, path: str, index: int, data: Mapping[str, Any],
                 frame: GeoFrame | None) -> None:
        self.path, self.where, self.data, self.frame = path, f"[[constraint]] {index}", data, frame

    def fail(self, problem: str) -> InvalidInput:
        return InvalidInput(f"{self.path}: {self.where}: {problem}")

    def number(self, key: str, default: float | None = None) -> float:
        if key not in self.data and default is not None:
            return default
        value = self.data.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise self.fail(f"key '{key}' must be a finite number, got {value!r}")
        return float(value)

    def geo(self) -> GeoFrame:
        if self.frame is None:
            raise self.fail("latitude and longitude need the mission's origin (an "
                            "'origin = [lat, lon]' key or lat/lon waypoints)")
        return self.frame

    def node(self) -> tuple[float, float, float]:
        value = self.data["node"]
        if isinstance(value, Mapping):
            lat, lon, depth = (self._part(value, k) for k in ("lat", "lon", "depth"))
            east, north = self.geo().to_local(lat, lon)
            return float(east), float(north), depth
        if isinstance(value, list) and len(value) == 3:
            x, y, z = (self._coordinate("node", v) for v in value)
            return x, y, z
        raise self.fail(f"key 'node' must be [x, y, z] or {{lat, lon, depth}}, got {value!r}")

    def during(self) -> tuple[float, float] | None:
        if "during" not in self.data:
            return None
        value = self.data["during"]
        if not isinstance(value, list) or len(value) != 2:
            raise self.fail(f"key 'during' must be [t0, t1] [s], got {value!r}")
        t0, t1 = (self._coordinate("during", v) for v in value)
        return t0, t1

    def polygon(self) -> tuple[list[tuple[float, float]], bool]:
        value = self.data["polygon"]
        if not isinstance(value, list) or len(value) < 3:
            raise self.fail(f"key 'polygon' must be a list of >= 3 vertices, got {value!r}")
        if all(isinstance(v, Mapping) for v in value):
            return [(self._part(v, "lat"), self._part(v, "lon")) for v in value], True
        if all(isinstance(v, list) and len(v) == 2 for v in value):
            return [(self._coordinate("polygon", v[0]), self._coordinate("polygon", v[1]))
                    for v in value], False
        raise self.fail("key 'polygon' must hold [x, y] pairs [m] or {lat, lon} tables")

    def _part(self, table: Mapping[str, Any], key: str) -> float:
        if key not in table:
            raise self.fail(f"missing key '{key}' (a geographic point has lat, lon"
                            f"{', depth' if key == 'depth' or 'depth' in table else ''})")
        return self._coordinate(key, table[key])

    def _coordinate(self, key: str, value: object) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise self.fail(f"key '{key}': {value!r} is not a finite number")
        return float(value)


def _range(t: _Table, name: str | None) -> Constraint:
    kw = {"name": name} if name else {}
    return AcousticRange(t.node(), t.number("max_range"), during=t.during(), **kw)


def _link(t: _Table, name: str | None) -> Constraint:
    kw = {"name": name} if name else {}
    return AcousticLink(t.node(), t.number("frequency"), t.number("source_level"),
                        t.number("noise_level"), t.number("min_snr"),
                        spreading=t.number("spreading", 1.5), during=t.during(), **kw)


def _area(t: _Table, name: str | None) -> Constraint:
    vertices, geo = t.polygon()
    kw: dict[str, Any] = {"name": name} if name else {}
    if geo:
        kw["frame"] = t.geo()
    return OperatingArea(vertices, min_depth=t.number("min_depth", 0.0),
                         max_depth=t.number("max_depth", math.inf), **kw)


_BUILDERS: Mapping[str, Callable[[_Table, str | None], Constraint]] = {
    "range": _range, "link": _link, "area": _area}


def _one(path: str, index: int, data: object, frame: GeoFrame | None) -> Constraint:
    if not isinstance(data, Mapping):
        raise InvalidInput(f"{path}: [[constraint]] {index}: must be a table, got {data!r}")
    t = _Table(path, index, data, frame)
    given = data.get("type")
    if not isinstance(given, str) or given not in CONSTRAINT_KEYS:
        close = difflib.get_close_matches(str(given), list(CONSTRAINT_KEYS), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise t.fail(f"key 'type' must be one of {', '.join(CONSTRAINT_KEYS)}, got "
                     f"{given!r}{hint}")
    kind: str = given
    known = ("type", "name", *CONSTRAINT_KEYS[kind])
    for key in data:
        if key not in known:
            close = difflib.get_close_matches(key, known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise t.fail(f"unknown key '{key}' for type {kind!r} (known: "
                         f"{', '.join(known)}){hint}")
    for key in _REQUIRED[kind]:
        if key not in data:
            raise t.fail(f"missing key '{key}' (type {kind!r} needs "
                         f"{', '.join(_REQUIRED[kind])})")
    name = data.get("name")
    if name is not None and not isinstance(name, str):
        raise t.fail(f"key 'name' must be a string, got {name!r}")
    try:
        return _BUILDERS[kind](t, name)
    except InvalidInput as exc:
        if str(exc).startswith(path):
            raise
        raise t.fail(str(exc)) from None


def read_constraints(path: str, tables: object, frame: GeoFrame | None
                     ) -> tuple[Constraint, ...]:
    """The constraints of a file's ``[[constraint]]`` tables (module docstring).

    Parameters
    ----------
    path : str
        The file, for the messages.
    tables : object
        The parsed value of the ``constraint`` key (a list of tables).
    frame : GeoFrame or None
        Projects latitudes and longitudes (the mission's origin).

    Raises
    ------
    InvalidInput
        One line naming the file, the table and the key.
    """
    if not isinstance(tables, Sequence) or isinstance(tables, str):
        raise InvalidInput(f"{path}: 'constraint' must be [[constraint]] tables, got "
                           f"{tables!r}")
    return tuple(_one(path, i, t, frame) for i, t in enumerate(tables))
