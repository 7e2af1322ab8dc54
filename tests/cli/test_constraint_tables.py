"""``[[constraint]]`` tables of a TOML mission file (docs/constraints.md)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from auvopt import AcousticLink, AcousticRange, InvalidInput, OperatingArea
from auvopt.cli.main import main
from auvopt.cli.mission_file import read_mission

LEG = """
[[waypoint]]
t = 0
x = 0
y = 0
z = 10
[[waypoint]]
t = 200
x = 100
y = 0
z = 10
"""


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "m.toml"
    path.write_text(text + LEG)
    return path


def test_range_link_and_area_tables(tmp_path: Path) -> None:
    path = _file(tmp_path, """
[[constraint]]
type = "range"
node = [0, 0, 0]
max_range = 500
during = [0, 100]
[[constraint]]
type = "link"
name = "gateway"
node = [100, 0, 0]
frequency = 25000
source_level = 165
noise_level = 85
min_snr = 10
[[constraint]]
type = "area"
polygon = [[-10, -10], [110, -10], [110, 10], [-10, 10]]
max_depth = 50
""")
    mission = read_mission(path)
    rng, link, area = mission.constraints
    assert isinstance(rng, AcousticRange) and rng.max_range == 500.0
    assert rng.breakpoints == (0.0, 100.0)
    assert isinstance(link, AcousticLink) and link.label == "gateway"
    assert link.max_range == pytest.approx(2943.2049, rel=1e-6)
    assert isinstance(area, OperatingArea)
    assert len(mission.environment().constraints) == 3


def test_lat_lon_node_and_polygon_use_the_origin(tmp_path: Path) -> None:
    path = _file(tmp_path, """
origin = [43.4, 7.3]
[[constraint]]
type = "range"
node = {lat = 43.4, lon = 7.3, depth = 0}
max_range = 500
[[constraint]]
type = "area"
polygon = [{lat = 43.399, lon = 7.299}, {lat = 43.399, lon = 7.31},
           {lat = 43.401, lon = 7.31}, {lat = 43.401, lon = 7.299}]
""")
    rng, area = read_mission(path).constraints
    assert rng.node_position([0.0])[0] == pytest.approx([0.0, 0.0, 0.0], abs=1e-6)
    xy = area.vertices
    assert xy[:, 1].min() == pytest.approx(-111.1, rel=0.01)  # 0.001 deg of latitude
    assert math.isinf(area.max_depth)


@pytest.mark.parametrize("table, message", [
    ('type = "ring"', r"key 'type' must be one of range, link, area, got 'ring'; "
                      r"did you mean 'range'\?"),
    ('type = "range"\nnode = [0, 0, 0]', r"missing key 'max_range'"),
    ('type = "range"\nnode = [0, 0]\nmax_range = 5', r"key 'node' must be \[x, y, z\]"),
    ('type = "range"\nnode = [0, 0, 0]\nmax_range = 5\nrange = 3',
     r"unknown key 'range' for type 'range'"),
    ('type = "area"\npolygon = [[0, 0], [1, 0]]', r"key 'polygon' must be a list of >= 3 vertices"),
    ('type = "range"\nnode = {lat = 43.4, lon = 7.3, depth = 0}\nmax_range = 5',
     r"latitude and longitude need the mission's origin"),
])
def test_bad_tables_name_the_file_table_and_key(tmp_path: Path, table: str, message: str
                                                ) -> None:
    path = _file(tmp_path, "[[constraint]]\n" + table)
    with pytest.raises(InvalidInput, match=r"m.toml: \[\[constraint\]\] 0: " + message):
        read_mission(path)


def test_cli_plans_with_the_file_constraints(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    path = _file(tmp_path, """
[options]
planner = "nlp"
[[constraint]]
type = "area"
polygon = [[-10, -2], [110, -2], [110, 2], [-10, 2]]
min_depth = 5
max_depth = 12
""")
    assert main(["plan", "remus", "--mission", str(path), "--format", "csv"]) == 0
    out = capsys.readouterr().out
    header = next(line for line in out.splitlines() if not line.startswith("#"))
    assert header.startswith("time [s],x [m],y [m],z [m]")
    rows = [line.split(",") for line in out.splitlines()
            if line and not line.startswith("#")][1:]
    ys = [float(r[2]) for r in rows]
    zs = [float(r[3]) for r in rows]
    assert max(abs(y) for y in ys) <= 2 + 1e-6 and min(zs) >= 5 - 1e-6
