"""Bad trajectory files and arguments of the trajectory writers and what the user gets
(the table is docs/robustness.md; the machinery is ``tests/bad_input.py``)."""

from __future__ import annotations

import io
import json

import pytest

from auvopt import InvalidInput, Trajectory, Waypoint

from ..bad_input import REMUS, Row, check_library_error, library_rows
from ..problems import paper_trajectory


def _typhoon() -> Trajectory:
    return paper_trajectory("typhoon", "baseline")


def _cut_csv() -> io.StringIO:
    """Typhoon's baseline CSV with its last row cut off after ``z [m]`` (line 16)."""
    lines = _typhoon().to_csv().splitlines()
    lines[-1] = ",".join(lines[-1].split(",")[:4])
    return io.StringIO("\n".join(lines) + "\n")


def _json_with(key: str, value: object) -> str:
    """Typhoon's baseline JSON document with ``key`` set to ``value`` (None: removed)."""
    doc = json.loads(_typhoon().to_json())
    if value is None:
        del doc[key]
    else:
        doc[key] = value
    return json.dumps(doc)


def _file_rows() -> list[Row]:
    return [
        Row("trajectory-file-other-format", lambda: Trajectory.from_json('{"format": "x"}'),
            InvalidInput, ("not an auvopt trajectory", "expected format 'auvopt trajectory'")),
        Row("trajectory-file-missing", lambda: Trajectory.from_json("/nonexistent/t.json"),
            InvalidInput, ("no such file", "/nonexistent/t.json")),
        Row("trajectory-file-not-json", lambda: Trajectory.from_json("{oops"),
            InvalidInput, ("not valid JSON",)),
        Row("trajectory-csv-no-columns",
            lambda: Trajectory.from_csv(io.StringIO('# format: "auvopt trajectory"\na,b\n')),
            InvalidInput, ("no column 'time [s]'",)),
        Row("trajectory-csv-row-cut-off", lambda: Trajectory.from_csv(_cut_csv()),
            InvalidInput, ("line 16: 4 fields, the header has 8 (the row is cut off)",)),
        Row("trajectory-file-key-missing",
            lambda: Trajectory.from_json(_json_with("attitude_knots", None)),
            InvalidInput, ("not an auvopt trajectory: no key 'attitude_knots'",)),
        Row("trajectory-file-key-malformed",
            lambda: Trajectory.from_json(_json_with("energy", "lots")), InvalidInput,
            ("not an auvopt trajectory: key 'energy' must be a number", "got 'lots'")),
        Row("trajectory-file-other-vehicle", lambda: _typhoon().to_json(vehicle=REMUS),
            InvalidInput, ("planned for 'Typhoon', not for 'Remus'",)),
        Row("trajectory-file-mission-not-waypoints",
            lambda: _typhoon().to_csv(mission=[Waypoint(0, 0, 0, 0), (1, 2, 3, 4)]),  # type: ignore[list-item]
            InvalidInput, ("mission must be a sequence of Waypoint, got tuple",)),
    ]


ROWS: list[Row] = _file_rows()  # Python only: the command line reads no trajectory file


@pytest.mark.parametrize("row", library_rows(ROWS))
def test_bad_input_raises_one_library_error(row: Row) -> None:
    check_library_error(row)
