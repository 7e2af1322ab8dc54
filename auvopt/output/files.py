"""Trajectory files that read back exactly: JSON and CSV (``docs/output.md``).

Both hold the document of :func:`auvopt.output.document.to_document`: every field of the
trajectory, the auvopt version and, when given, the mission, the vehicle's parameters and
the environment. The JSON file is that document (plus ``rows``); the CSV file has one
``# key: <JSON value>`` line per key, then one row per waypoint with the unit in each
column name (``time [s]``, ``x [m]``, ...). Floats are written as their ``repr``, so
:func:`from_json` and :func:`from_csv` give back the very same trajectory.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import IO, Any

from auvopt.environment import Environment
from auvopt.environment.geo import GeoFrame
from auvopt.errors import InvalidInput
from auvopt.output.document import from_document, number, to_document
from auvopt.output.geo import geo_track
from auvopt.output.tables import UNITS, motion_rows, trajectory_rows
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["column_name", "from_csv", "from_json", "table_rows", "to_csv", "to_json",
           "write_text"]

PathOrFile = str | os.PathLike[str] | IO[str]

_TABLE_KEYS = ("waypoints", "actions", "units", "rows", "geo_waypoints")
"""Document keys the CSV file holds in its table (or in its column names), not in ``#``
lines."""


def column_name(field: str) -> str:
    """The CSV column of a row field, with its unit: ``"time [s]"``, ``"action"``."""
    unit = UNITS[field]
    return f"{field} [{unit}]" if unit else field


def table_rows(traj: Trajectory, vehicle: Vehicle | None = None,
               environment: Environment | None = None) -> list[dict[str, Any]]:
    """One row per waypoint: :func:`~auvopt.output.tables.trajectory_rows` with a
    vehicle (power columns), else :func:`~auvopt.output.tables.motion_rows`."""
    if vehicle is None:
        return list(motion_rows(traj))
    return list(trajectory_rows(traj, vehicle, environment))


def _with_geo(doc: dict[str, Any], rows: list[dict[str, Any]], traj: Trajectory,
              origin: GeoFrame | None) -> list[dict[str, Any]]:
    """With an origin: its latitude and longitude in the document, and each row's
    ``lat``, ``lon`` [deg] after ``y`` (:class:`~auvopt.environment.geo.GeoFrame`)."""
    if origin is None:
        return rows
    doc["origin"] = {"lat": origin.lat0, "lon": origin.lon0,
                     "projection": "azimuthal equidistant, WGS 84 (docs/ocean_data.md)"}
    track = geo_track(origin, traj)
    doc["geo_waypoints"] = [[number(float(v)) for v in row] for row in track]
    out = []
    for row, (_, lat, lon, _) in zip(rows, track):
        items = list(row.items())
        k = [name for name, _ in items].index("y") + 1
        out.append(dict([*items[:k], ("lat", float(lat)), ("lon", float(lon)), *items[k:]]))
    return out


def _document(traj: Trajectory, mission: Sequence[Waypoint] | None, vehicle: Vehicle | None,
              environment: Environment | None, origin: GeoFrame | None
              ) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The document and the table rows that both file formats write."""
    doc = to_document(traj, mission=mission, vehicle=vehicle, environment=environment)
    return doc, _with_geo(doc, table_rows(traj, vehicle, environment), traj, origin)


def write_text(text: str, target: PathOrFile | None) -> str:
    """``text`` to a path (created or overwritten) or an open stream (left open)."""
    if isinstance(target, (str, os.PathLike)):
        with Path(target).open("w", encoding="utf-8", newline="") as stream:
            stream.write(text)
    elif target is not None:
        target.write(text)
    return text


def to_json(traj: Trajectory, path: PathOrFile | None = None, *,
            mission: Sequence[Waypoint] | None = None, vehicle: Vehicle | None = None,
            environment: Environment | None = None, origin: GeoFrame | None = None) -> str:
    """The trajectory as a JSON document (read it back with :func:`from_json`).

    Parameters
    ----------
    traj : Trajectory
    path : str, os.PathLike or text stream, optional
        Also write the document there (a file is created or overwritten, a stream left
        open).
    mission, vehicle, environment : optional
        What it was planned for (see :func:`~auvopt.output.document.to_document`); with a
        vehicle the document also holds ``rows``, one per waypoint with the segment's
        power [W] (:func:`~auvopt.output.tables.trajectory_rows`).
    origin : GeoFrame, optional
        The geographic origin of the plane: the document then holds it and
        ``geo_waypoints`` ``[t, lat, lon, depth]`` [s, deg, deg, m] (and ``lat``, ``lon``
        in ``rows``); :func:`from_json` does not need it.

    Returns
    -------
    str
        The document, indented, newline-terminated.

    Raises
    ------
    InvalidInput
        If ``vehicle`` is not the trajectory's.
    OSError
        If the file cannot be written.
    """
    doc, rows = _document(traj, mission, vehicle, environment, origin)
    doc["units"].update({k: UNITS[k] for k in rows[0] if UNITS[k]})
    if vehicle is not None:
        doc["rows"] = [{k: number(v) if isinstance(v, float) else v for k, v in row.items()}
                       for row in rows]
    return write_text(json.dumps(doc, indent=2, allow_nan=False) + "\n", path)


def _read_text(path_or_text: str | os.PathLike[str]) -> str:
    """The text itself if it is a JSON object, else the file's text."""
    if isinstance(path_or_text, str) and path_or_text.lstrip().startswith("{"):
        return path_or_text
    try:
        return Path(path_or_text).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InvalidInput(f"no such file: {os.fspath(path_or_text)!r}") from None
    except UnicodeDecodeError as exc:
        raise InvalidInput(f"{os.fspath(path_or_text)}: not UTF-8 text ({exc})") from None


def from_json(path_or_text: str | os.PathLike[str]) -> Trajectory:
    """Read a trajectory written by :func:`to_json`.

    Parameters
    ----------
    path_or_text : str or os.PathLike
        The document itself (a string starting with ``{``) or the path of its file.

    Returns
    -------
    Trajectory
        Equal, field by field and bit by bit, to the trajectory written.

    Raises
    ------
    InvalidInput
        If the file is missing or is not such a document: not JSON, another ``format``,
        a key missing or a value of the wrong type or shape, naming the key
        (:func:`~auvopt.output.document.from_document`).
    """
    text = _read_text(path_or_text)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InvalidInput(f"not an auvopt trajectory: not valid JSON ({exc})") from None
    return from_document(doc)


def _csv_text(doc: dict[str, Any], rows: list[dict[str, Any]]) -> str:
    """``#`` lines of the document's keys, then the table."""
    out = io.StringIO()
    for key, value in doc.items():
        if key not in _TABLE_KEYS:
            out.write(f"# {key}: {json.dumps(value, allow_nan=False)}\n")
    fields = list(rows[0])
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([column_name(f) for f in fields])
    writer.writerows([[row[f] for f in fields] for row in rows])
    return out.getvalue()


def to_csv(traj: Trajectory, path: PathOrFile | None = None, *,
           mission: Sequence[Waypoint] | None = None, vehicle: Vehicle | None = None,
           environment: Environment | None = None, origin: GeoFrame | None = None) -> str:
    """The trajectory as CSV (read it back with :func:`from_csv`).

    ``# key: <JSON value>`` lines hold what the table does not (``format``,
    ``auvopt_version``, ``vehicle``, ``status``, ``energy`` [J], ``attitude_knots``,
    ``grid``, ``solver``, ...; and ``mission``, ``vehicle_parameters``, ``environment``
    when given). The table has one row per waypoint, with the columns of
    :data:`~auvopt.output.tables.MOTION_FIELDS`, or with a vehicle those of
    :data:`~auvopt.output.tables.ROW_FIELDS` (adding ``water_speed [m/s]`` and
    ``power [W]``), each named with its unit. ``pandas.read_csv(path, comment="#")``
    reads the table.

    Parameters
    ----------
    traj : Trajectory
    path : str, os.PathLike or text stream, optional
        Also write the CSV there (a file is created or overwritten, a stream left open).
    mission, vehicle, environment, origin : optional
        As for :func:`to_json`; with an origin the table also has ``lat [deg]`` and
        ``lon [deg]`` after ``y [m]``.

    Returns
    -------
    str
        The CSV text.

    Raises
    ------
    InvalidInput
        If ``vehicle`` is not the trajectory's.
    OSError
        If the file cannot be written.
    """
    doc, rows = _document(traj, mission, vehicle, environment, origin)
    doc.pop("geo_waypoints", None)  # in the table's columns
    return write_text(_csv_text(doc, rows), path)


def _split_csv(lines: Iterable[str]) -> tuple[dict[str, Any], list[str], int]:
    """The ``#`` lines as a document, the table's lines and the line number of its
    first (the header)."""
    doc: dict[str, Any] = {}
    table: list[str] = []
    first = 1
    for lineno, line in enumerate(lines, start=1):
        if not line.startswith("#") or table:
            if not table:
                first = lineno
            table.append(line)
            continue
        key, sep, value = line[1:].strip().partition(": ")
        try:
            doc[key] = json.loads(value) if sep else None
        except json.JSONDecodeError:
            raise InvalidInput(f"line {lineno}: not a '# key: <JSON value>' line") from None
    return doc, table, first


def _cell_number(text: str, column: str, lineno: int) -> float:
    """A table cell as a float (``repr`` of a float, ``inf``, ``nan``)."""
    try:
        return float(text)
    except ValueError:
        raise InvalidInput(f"line {lineno}: {column} {text!r} is not a number") from None


def _table_waypoints(table: list[str], first: int) -> tuple[list[list[float]], list[str]]:
    """``[t, x, y, z]`` and the actions of the table's rows (its header on line
    ``first``); a row with fewer or more fields than the header is refused."""
    reader = csv.reader(table)
    header = next(reader, [])
    names = [column_name(f) for f in ("time", "x", "y", "z", "action")]
    missing = [n for n in names if n not in header]
    if missing:
        raise InvalidInput(f"not an auvopt trajectory: no column {missing[0]!r}")
    index = [header.index(n) for n in names]
    points, actions = [], []
    for row in reader:
        if not row:
            continue  # a blank line
        lineno = first + reader.line_num - 1
        if len(row) != len(header):
            cut = " (the row is cut off)" if len(row) < len(header) else ""
            fields = "1 field" if len(row) == 1 else f"{len(row)} fields"
            raise InvalidInput(f"line {lineno}: {fields}, the header has {len(header)}{cut}")
        points.append([_cell_number(row[i], n, lineno) for i, n in zip(index[:4], names)])
        actions.append(row[index[4]])
    return points, actions


def from_csv(path: PathOrFile) -> Trajectory:
    """Read a trajectory written by :func:`to_csv`.

    Parameters
    ----------
    path : str, os.PathLike or text stream

    Returns
    -------
    Trajectory
        Equal, field by field and bit by bit, to the trajectory written.

    Raises
    ------
    InvalidInput
        If the file is missing or is not such a file: a ``#`` line that is not
        ``# key: <JSON value>``, a column missing, a row with fewer or more fields than the
        header or a cell that is not a number (naming the line), or a ``#`` value
        malformed (naming the key, as :func:`from_json`).
    """
    text = _read_text(Path(path)) if isinstance(path, (str, os.PathLike)) else path.read()
    doc, table, first = _split_csv(text.splitlines())
    doc["waypoints"], doc["actions"] = _table_waypoints(table, first)
    return from_document(doc)

