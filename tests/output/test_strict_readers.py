"""The trajectory readers refuse what they cannot read back exactly (docs/output.md): a CSV
row cut off or too long, a cell that is not a number (naming the line), a JSON key missing
or of the wrong type (naming the key, dotted inside ``grid`` and ``solver``)."""

from __future__ import annotations

import copy
import io
import json
import re
from typing import Any

import pytest

from auvopt import InvalidInput, Trajectory

from ..problems import bundled, paper_trajectory

NUMBER = r"must be a number \(or 'inf', '-inf', 'nan'\)"


def _nlp() -> Trajectory:
    """A trajectory with every optional field: grid, solver (Remus, the paper's leg)."""
    traj = paper_trajectory("remus", "nlp")
    assert traj.grid is not None and traj.solver is not None
    return traj


def _document() -> dict[str, Any]:
    return dict(json.loads(_nlp().to_json()))


def _edited(path: str, value: Any) -> str:
    """The JSON document with the dotted key ``path`` set to ``value`` (``KeyError``:
    removed)."""
    doc = copy.deepcopy(_document())
    *parents, key = path.split(".")
    target = doc
    for p in parents:
        target = target[p]
    if value is KeyError:
        del target[key]
    else:
        target[key] = value
    return json.dumps(doc)


READ_KEYS = ["waypoints", "actions", "energy", "status", "vehicle", "planner",
             "attitude_knots", "message", "grid", "solver", "lumped_pitch_resets",
             "grid.times", "grid.states", "grid.controls", "grid.state_names",
             "grid.control_names", "grid.phase_of_interval", "solver.solver",
             "solver.return_status", "solver.success", "solver.iterations",
             "solver.solve_seconds", "solver.objective"]


@pytest.mark.parametrize("path", READ_KEYS)
def test_a_missing_key_is_named(path: str) -> None:
    with pytest.raises(InvalidInput, match=rf"^not an auvopt trajectory: no key {path!r}$"):
        Trajectory.from_json(_edited(path, KeyError))


@pytest.mark.parametrize(("path", "value", "message"), [
    ("energy", "abc", rf"key 'energy' {NUMBER}, got 'abc'"),
    ("energy", "1.5", rf"key 'energy' {NUMBER}, got '1.5'"),
    ("energy", None, rf"key 'energy' {NUMBER}, got None"),
    ("energy", True, rf"key 'energy' {NUMBER}, got True"),
    ("energy", [1.0], rf"key 'energy' {NUMBER}, got \[1.0\]"),
    ("actions", "stop", r"key 'actions' must be a list, got 'stop'"),
    ("actions", 3, r"key 'actions' must be a list, got 3"),
    ("vehicle", 3, r"key 'vehicle' must be a string, got 3"),
    ("planner", None, r"key 'planner' must be a string, got None"),
    ("message", 5, r"key 'message' must be a string, got 5"),
    ("grid", [1], r"key 'grid' must be an object or null, got \[1\]"),
    ("solver", "ipopt", r"key 'solver' must be an object or null, got 'ipopt'"),
    ("lumped_pitch_resets", 3, r"key 'lumped_pitch_resets' must be a list, got 3"),
    ("lumped_pitch_resets", ["x"], rf"key 'lumped_pitch_resets\[0\]' {NUMBER}, got 'x'"),
    ("grid.times", None, r"key 'grid.times' must be a list, got None"),
    ("grid.times", [0.0, "soon"], rf"key 'grid.times\[1\]' {NUMBER}, got 'soon'"),
    ("grid.state_names", "xy", r"key 'grid.state_names' must be a list, got 'xy'"),
    ("grid.control_names", [1], r"key 'grid.control_names\[0\]' must be a string, got 1"),
    ("grid.phase_of_interval", [0.5], r"key 'grid.phase_of_interval\[0\]' must be an "
                                      r"integer, got 0.5"),
    ("solver.iterations", "25", r"key 'solver.iterations' must be an integer, got '25'"),
    ("solver.iterations", 2.5, r"key 'solver.iterations' must be an integer, got 2.5"),
    ("solver.success", "yes", r"key 'solver.success' must be true or false, got 'yes'"),
    ("solver.solver", 3, r"key 'solver.solver' must be a string, got 3"),
    ("solver.objective", {}, rf"key 'solver.objective' {NUMBER}, got \{{\}}"),
])
def test_a_malformed_key_is_named(path: str, value: Any, message: str) -> None:
    with pytest.raises(InvalidInput, match=rf"^not an auvopt trajectory: {message}$"):
        Trajectory.from_json(_edited(path, value))


@pytest.mark.parametrize(("path", "value", "message"), [
    ("waypoints", {"a": 1}, r"waypoints: expected rows of 4 numbers, got \{'a': 1\}"),
    ("waypoints", [[0.0, 0.0, 0.0]], r"waypoints: expected rows of 4 numbers, row 0 is "
                                     r"\[0.0, 0.0, 0.0\]"),
    ("waypoints", [[0.0, 0.0, 0.0, 0.0], [True, 1.0, 0.0, 0.0]],
     r"waypoints: expected rows of 4 numbers, row 1 is \[True, 1.0, 0.0, 0.0\]"),
    ("attitude_knots", None, r"attitude_knots: expected rows of 3 numbers, got None"),
    ("grid.states", [[0.0]], r"grid.states: expected rows of 5 numbers, row 0 is \[0.0\]"),
    ("status", ["optimal"], r"unknown status \['optimal'\]: expected one of baseline, "),
])
def test_malformed_rows_and_status_are_named(path: str, value: Any, message: str) -> None:
    with pytest.raises(InvalidInput, match=f"^{message}"):
        Trajectory.from_json(_edited(path, value))


def test_the_messages_are_one_short_line() -> None:
    """A long bad value is cut: the message stays one line under 160 characters."""
    with pytest.raises(InvalidInput) as err:
        Trajectory.from_json(_edited("message", list(range(1000))))
    text = str(err.value)
    assert "\n" not in text and len(text) < 160 and text.endswith("...")


def test_non_finite_strings_and_nulls_still_read() -> None:
    """What the writer writes: ``"inf"``/``"nan"`` strings and null grid and solver."""
    back = Trajectory.from_json(_edited("energy", "inf"))
    assert back.energy == float("inf")
    base = paper_trajectory("remus", "baseline")
    assert base.grid is None and base.solver is None
    assert Trajectory.from_json(base.to_json()) == base


def _csv_lines() -> tuple[list[str], int]:
    """The CSV (with the vehicle's power columns) as lines, and the index of the header."""
    lines = _nlp().to_csv(vehicle=bundled("remus")).splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("time [s],"))
    return lines, header


def _read(lines: list[str]) -> Trajectory:
    return Trajectory.from_csv(io.StringIO("\n".join(lines) + "\n"))


@pytest.mark.parametrize("keep", [1, 4, 5, 9])
def test_a_csv_row_cut_off_is_refused_naming_its_line(keep: int) -> None:
    lines, header = _csv_lines()
    columns = len(lines[header].split(","))
    row = header + 3
    lines[row] = ",".join(lines[row].split(",")[:keep])
    fields = "1 field" if keep == 1 else f"{keep} fields"
    with pytest.raises(InvalidInput, match=rf"^line {row + 1}: {fields}, the header has "
                                           rf"{columns} \(the row is cut off\)$"):
        _read(lines)


def test_a_csv_row_cut_off_at_the_end_of_the_file_is_refused() -> None:
    """The last row, its power and action lost (as in a file truncated while written)."""
    lines, header = _csv_lines()
    columns = len(lines[header].split(","))
    lines[-1] = ",".join(lines[-1].split(",")[:3])
    with pytest.raises(InvalidInput, match=rf"^line {len(lines)}: 3 fields, the header has "
                                           rf"{columns} \(the row is cut off\)$"):
        _read(lines)


def test_a_csv_row_with_an_extra_field_is_refused() -> None:
    lines, header = _csv_lines()
    columns = len(lines[header].split(","))
    lines[header + 1] += ",1.0"
    with pytest.raises(InvalidInput, match=rf"^line {header + 2}: {columns + 1} fields, the "
                                           rf"header has {columns}$"):
        _read(lines)


def test_a_csv_cell_that_is_not_a_number_is_named() -> None:
    lines, header = _csv_lines()
    cells = lines[header + 2].split(",")
    cells[2] = "north"
    lines[header + 2] = ",".join(cells)
    with pytest.raises(InvalidInput, match=rf"^line {header + 3}: y \[m\] 'north' is not a "
                                           r"number$"):
        _read(lines)


def test_a_malformed_csv_comment_value_is_named_by_its_key() -> None:
    lines, _ = _csv_lines()
    k = next(i for i, line in enumerate(lines) if line.startswith("# energy: "))
    lines[k] = '# energy: "lots"'
    with pytest.raises(InvalidInput, match=rf"^not an auvopt trajectory: key 'energy' "
                                           rf"{NUMBER}, got 'lots'$"):
        _read(lines)
    lines = _csv_lines()[0]
    del lines[next(i for i, line in enumerate(lines) if line.startswith("# solver: "))]
    with pytest.raises(InvalidInput, match=r"^not an auvopt trajectory: no key 'solver'$"):
        _read(lines)


def test_blank_lines_in_the_csv_table_are_skipped() -> None:
    lines, header = _csv_lines()
    lines.insert(header + 2, "")
    lines.append("")
    assert _read(lines).allclose(_nlp(), rtol=0.0, atol=0.0)
    assert re.fullmatch(r"time \[s\],.*", lines[header])
