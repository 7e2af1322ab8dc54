"""A :class:`~auvopt.Trajectory` as a dict of plain values, and back, exactly.

The dict is what :mod:`auvopt.output.files` writes: as one JSON document, or as the
``#`` lines and the table of a CSV file. Every float is kept as a Python float (JSON and
CSV write its ``repr``, which reads back as the very same float); a float that is not
finite is written as the string ``"inf"``, ``"-inf"`` or ``"nan"``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from auvopt.environment import Environment
from auvopt.environment.describe import describe_environment
from auvopt.errors import InvalidInput
from auvopt.trajectory import GridData, SolverStats, Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.vehicle.files import vehicle_tables
from auvopt.waypoint import Waypoint

__all__ = ["FORMAT", "UNITS", "from_document", "number", "to_document"]

FORMAT = "auvopt trajectory"
"""Value of the ``format`` key of every document."""

UNITS: Mapping[str, str] = {
    "energy": "J", "duration": "s", "waypoints": "t [s], x, y, z [m]",
    "attitude_knots": "t [s], yaw [rad] (unwrapped), pitch [rad]",
    "lumped_pitch_resets": "s", "grid.times": "s", "solver.solve_seconds": "s",
}
"""Units of the document's keys (the rows' columns add their own)."""


def number(value: float) -> float | str:
    """A float for JSON: itself if finite, else ``"inf"``, ``"-inf"`` or ``"nan"``."""
    value = float(value)
    return value if math.isfinite(value) else str(value)


def _numbers(array: Any) -> Any:
    """Nested lists of :func:`number` from an array or sequence of floats."""
    values = np.asarray(array, dtype=float)
    if values.ndim == 0:
        return number(float(values))
    return [_numbers(v) for v in values]


def _tables(tables: Mapping[str, Any]) -> dict[str, Any]:
    """A vehicle file's tables with every float through :func:`number`."""
    return {k: _tables(v) if isinstance(v, Mapping) else number(v) if isinstance(v, float)
            else v for k, v in tables.items()}


def _grid(grid: GridData | None) -> dict[str, Any] | None:
    if grid is None:
        return None
    return {"times": _numbers(grid.times), "states": _numbers(grid.states),
            "controls": _numbers(grid.controls), "state_names": list(grid.state_names),
            "control_names": list(grid.control_names),
            "phase_of_interval": [int(i) for i in grid.phase_of_interval]}


def _solver(stats: SolverStats | None) -> dict[str, Any] | None:
    if stats is None:
        return None
    out = dataclasses.asdict(stats)
    out["solve_seconds"], out["objective"] = number(stats.solve_seconds), number(stats.objective)
    return out


def _mission(mission: Sequence[Waypoint]) -> list[list[float | str | None]]:
    for w in mission:
        if not isinstance(w, Waypoint):
            raise InvalidInput(f"mission must be a sequence of Waypoint, got {type(w).__name__}")
    return [[None if w.t is None else number(w.t), *(number(c) for c in w.position)]
            for w in mission]


def _check_vehicle(traj: Trajectory, vehicle: Vehicle) -> None:
    if not isinstance(vehicle, Vehicle):
        raise InvalidInput(f"vehicle must be a Vehicle, got {type(vehicle).__name__}")
    if traj.vehicle != vehicle.name:
        raise InvalidInput(
            f"the trajectory was planned for {traj.vehicle!r}, not for {vehicle.name!r}")


def to_document(traj: Trajectory, *, mission: Sequence[Waypoint] | None = None,
                vehicle: Vehicle | None = None, environment: Environment | None = None
                ) -> dict[str, Any]:
    """The trajectory and what it was planned for, as plain values.

    Parameters
    ----------
    traj : Trajectory
    mission : sequence of Waypoint, optional
        The waypoints asked for (key ``mission``: ``[t, x, y, z]`` each, ``t`` null when
        free).
    vehicle : Vehicle, optional
        The vehicle it was planned for (key ``vehicle_parameters``: the tables of its
        vehicle file, ``docs/vehicles.md``).
    environment : Environment, optional
        The one it was planned in (key ``environment``: a one-line description).

    Returns
    -------
    dict
        ``format``, ``auvopt_version``, every field of the trajectory (``waypoints`` as
        ``[t, x, y, z]`` rows, ``attitude_knots`` as ``[t, yaw, pitch]`` rows), its
        ``duration``, ``units``, then the optional keys above.

    Raises
    ------
    InvalidInput
        If ``vehicle`` is not the trajectory's or ``mission`` holds a non-Waypoint.
    """
    import auvopt

    doc: dict[str, Any] = {
        "format": FORMAT, "auvopt_version": auvopt.__version__,
        "vehicle": traj.vehicle, "planner": traj.planner, "status": str(traj.status),
        "energy": number(traj.energy), "duration": number(traj.duration),
        "message": traj.message, "solver": _solver(traj.solver),
        "waypoints": _numbers(np.column_stack([traj.times, traj.points])),
        "actions": list(traj.actions), "attitude_knots": _numbers(traj.attitude_knots),
        "lumped_pitch_resets": _numbers(traj.lumped_pitch_resets),
        "grid": _grid(traj.grid), "units": dict(UNITS),
    }
    if mission is not None:
        doc["mission"] = _mission(mission)
    if vehicle is not None:
        _check_vehicle(traj, vehicle)
        doc["vehicle_parameters"] = _tables(vehicle_tables(vehicle))
    if environment is not None:
        doc["environment"] = describe_environment(environment)
    return doc


_NOT_A_TRAJECTORY = "not an auvopt trajectory"
_NON_FINITE = {"inf": math.inf, "-inf": -math.inf, "nan": math.nan}
"""The strings :func:`number` writes for the floats that are not finite."""


def _key(doc: Mapping[str, Any], key: str, where: str = "") -> Any:
    """``doc[key]``; ``where`` is the dotted path of ``doc`` in the document."""
    try:
        return doc[key]
    except KeyError:
        raise InvalidInput(f"{_NOT_A_TRAJECTORY}: no key {where + key!r}") from None


def _short(value: object) -> str:
    """``repr(value)``, cut to 60 characters."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _bad(name: str, expected: str, value: object) -> InvalidInput:
    """The error of key ``name`` (dotted) whose ``value`` is not ``expected``."""
    return InvalidInput(f"{_NOT_A_TRAJECTORY}: key {name!r} must be {expected}, "
                        f"got {_short(value)}")


def _as_number(value: object) -> float | None:
    """A JSON number (not a boolean) or one of ``"inf"``, ``"-inf"``, ``"nan"`` as a
    float; None for anything else."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        return _NON_FINITE.get(value)
    return None


def _float(doc: Mapping[str, Any], key: str, where: str = "") -> float:
    value = _as_number(_key(doc, key, where))
    if value is None:
        raise _bad(where + key, "a number (or 'inf', '-inf', 'nan')", doc[key])
    return value


def _string(doc: Mapping[str, Any], key: str, where: str = "") -> str:
    value = _key(doc, key, where)
    if not isinstance(value, str):
        raise _bad(where + key, "a string", value)
    return value


def _integer(doc: Mapping[str, Any], key: str, where: str = "") -> int:
    value = _key(doc, key, where)
    if isinstance(value, bool) or not isinstance(value, int):
        raise _bad(where + key, "an integer", value)
    return value


def _boolean(doc: Mapping[str, Any], key: str, where: str = "") -> bool:
    value = _key(doc, key, where)
    if not isinstance(value, bool):
        raise _bad(where + key, "true or false", value)
    return value


def _list(doc: Mapping[str, Any], key: str, where: str = "") -> list[Any]:
    value = _key(doc, key, where)
    if not isinstance(value, list):
        raise _bad(where + key, "a list", value)
    return value


def _strings(doc: Mapping[str, Any], key: str, where: str = "") -> list[str]:
    values = _list(doc, key, where)
    for i, v in enumerate(values):
        if not isinstance(v, str):
            raise _bad(f"{where}{key}[{i}]", "a string", v)
    return values


def _numbers_of(doc: Mapping[str, Any], key: str, where: str = "") -> list[float]:
    """A list of numbers (:func:`_as_number`) as floats."""
    out = []
    for i, v in enumerate(_list(doc, key, where)):
        value = _as_number(v)
        if value is None:
            raise _bad(f"{where}{key}[{i}]", "a number (or 'inf', '-inf', 'nan')", v)
        out.append(value)
    return out


def _matrix(doc: Mapping[str, Any], key: str, columns: int, where: str = "") -> np.ndarray:
    """A list of rows of ``columns`` numbers (:func:`_as_number`) as a float array
    ``(rows, columns)``."""
    name = where + key
    rows = _key(doc, key, where)
    if not isinstance(rows, list):
        raise InvalidInput(f"{name}: expected rows of {columns} numbers, got {_short(rows)}")
    out = np.empty((len(rows), columns), dtype=float)
    for i, row in enumerate(rows):
        values = [_as_number(v) for v in row] if isinstance(row, list) else []
        if len(values) != columns or any(v is None for v in values):
            raise InvalidInput(f"{name}: expected rows of {columns} numbers, row {i} is "
                               f"{_short(row)}")
        out[i] = values
    return out


def _mapping(doc: Mapping[str, Any], key: str) -> Mapping[str, Any] | None:
    """``doc[key]``: an object or null."""
    value = _key(doc, key)
    if value is not None and not isinstance(value, Mapping):
        raise _bad(key, "an object or null", value)
    return value


def _read_grid(grid: Mapping[str, Any] | None) -> GridData | None:
    if grid is None:
        return None
    at = "grid."
    states, controls = _strings(grid, "state_names", at), _strings(grid, "control_names", at)
    phases = _list(grid, "phase_of_interval", at)
    for i, v in enumerate(phases):
        if isinstance(v, bool) or not isinstance(v, int):
            raise _bad(f"{at}phase_of_interval[{i}]", "an integer", v)
    return GridData(
        times=np.array(_numbers_of(grid, "times", at), dtype=float),
        states=_matrix(grid, "states", len(states), at),
        controls=_matrix(grid, "controls", len(controls), at),
        state_names=tuple(states), control_names=tuple(controls),
        phase_of_interval=np.array(phases, dtype=np.int64))


def _read_solver(stats: Mapping[str, Any] | None) -> SolverStats | None:
    if stats is None:
        return None
    at = "solver."
    return SolverStats(
        solver=_string(stats, "solver", at), return_status=_string(stats, "return_status", at),
        success=_boolean(stats, "success", at), iterations=_integer(stats, "iterations", at),
        solve_seconds=_float(stats, "solve_seconds", at),
        objective=_float(stats, "objective", at))


def _read_status(value: object) -> Status:
    known = ", ".join(s.value for s in Status)
    if isinstance(value, str):
        try:
            return Status(value)
        except ValueError:
            pass
    raise InvalidInput(f"unknown status {value!r}: expected one of {known}")


def from_document(doc: Mapping[str, Any]) -> Trajectory:
    """The trajectory of a :func:`to_document` dict (the optional keys are not read).

    Every key is checked for its type: numbers are JSON numbers (``"inf"``, ``"-inf"``,
    ``"nan"`` for the floats that are not finite; a boolean is no number), names and
    labels strings, ``grid`` and ``solver`` objects or null.

    Raises
    ------
    InvalidInput
        If ``doc`` is not such a dict: another ``format``, a key missing, a value of the
        wrong type or shape (naming the key, dotted: ``solver.iterations``), an unknown
        status.
    """
    if not isinstance(doc, Mapping) or doc.get("format") != FORMAT:
        raise InvalidInput(f"{_NOT_A_TRAJECTORY}: expected format {FORMAT!r}")
    points = _matrix(doc, "waypoints", 4)
    return Trajectory(
        waypoints=[Waypoint(float(t), float(x), float(y), float(z)) for t, x, y, z in points],
        actions=_strings(doc, "actions"),
        energy=_float(doc, "energy"), status=_read_status(_key(doc, "status")),
        vehicle=_string(doc, "vehicle"), planner=_string(doc, "planner"),
        attitude_knots=_matrix(doc, "attitude_knots", 3),
        message=_string(doc, "message"), grid=_read_grid(_mapping(doc, "grid")),
        solver=_read_solver(_mapping(doc, "solver")),
        lumped_pitch_resets=tuple(_numbers_of(doc, "lumped_pitch_resets")))
