"""Tests of :mod:`auvopt.output.files` and :mod:`auvopt.output.document`: JSON and CSV
files of a trajectory that read back exactly (docs/output.md), for baseline and NLP
results of the paper's scenario with the bundled vehicles."""

from __future__ import annotations

import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

import auvopt
from auvopt import Environment, InvalidInput, Trajectory, UniformCurrent, Waypoint
from auvopt.environment.describe import describe_environment
from auvopt.output import tables
from auvopt.output.files import column_name, from_csv, to_csv

from ..problems import bundled, paper_mission, paper_trajectory

CASES = [("typhoon", "baseline"), ("remus", "baseline"), ("seaglider", "baseline"),
         ("typhoon", "nlp"), ("remus", "nlp")]


def assert_same(a: Trajectory, b: Trajectory) -> None:
    """Every field equal, bit for bit (arrays with ``==`` and the same dtype)."""
    assert b.waypoints == a.waypoints and b.actions == a.actions
    assert (b.energy, b.status, b.vehicle, b.planner, b.message) == (
        a.energy, a.status, a.vehicle, a.planner, a.message)
    assert b.status is a.status
    assert b.solver == a.solver and b.lumped_pitch_resets == a.lumped_pitch_resets
    for x, y in ((a.attitude_knots, b.attitude_knots), (a.times, b.times),
                 (a.points, b.points)):
        assert y.dtype == x.dtype and y.shape == x.shape and bool(np.all(y == x))
    assert (a.grid is None) == (b.grid is None)
    if a.grid is not None and b.grid is not None:
        for f in dataclasses.fields(a.grid):
            x, y = getattr(a.grid, f.name), getattr(b.grid, f.name)
            if isinstance(x, np.ndarray):
                assert y.dtype == x.dtype and y.shape == x.shape and bool(np.all(y == x)), f.name
            else:
                assert y == x, f.name


@pytest.mark.parametrize(("name", "planner"), CASES)
def test_json_round_trip_is_exact(name: str, planner: str, tmp_path: Path) -> None:
    traj = paper_trajectory(name, planner)
    text = traj.to_json(tmp_path / "t.json", mission=paper_mission(name), vehicle=bundled(name))
    assert (tmp_path / "t.json").read_text(encoding="utf-8") == text
    assert_same(traj, Trajectory.from_json(text))
    assert_same(traj, Trajectory.from_json(tmp_path / "t.json"))
    assert_same(traj, Trajectory.from_json(str(tmp_path / "t.json")))


@pytest.mark.parametrize(("name", "planner"), CASES)
@pytest.mark.parametrize("with_vehicle", [False, True])
def test_csv_round_trip_is_exact(name: str, planner: str, with_vehicle: bool,
                                 tmp_path: Path) -> None:
    traj = paper_trajectory(name, planner)
    vehicle = bundled(name) if with_vehicle else None
    text = traj.to_csv(tmp_path / "t.csv", mission=paper_mission(name), vehicle=vehicle)
    assert (tmp_path / "t.csv").read_text(encoding="utf-8") == text
    assert_same(traj, Trajectory.from_csv(tmp_path / "t.csv"))
    assert_same(traj, Trajectory.from_csv(io.StringIO(text)))


def test_the_nlp_cases_carry_grid_and_solver() -> None:
    """The round trips above cover the optional fields of an NLP result."""
    nlp = paper_trajectory("remus", "nlp")
    assert nlp.grid is not None and nlp.solver is not None


def test_lumped_pitch_resets_round_trip() -> None:
    """Two descending torpedo legs: the baseline lumps the pitch reset at t = 100 s."""
    mission = [Waypoint(0, 0, 0, 0), Waypoint(100, 30, 0, 20), Waypoint(200, 60, 0, 40)]
    traj = auvopt.check_path(bundled("remus"), mission)
    assert traj.lumped_pitch_resets == (100.0,)
    assert_same(traj, Trajectory.from_json(traj.to_json(mission=mission)))
    assert_same(traj, Trajectory.from_csv(io.StringIO(traj.to_csv(mission=mission))))


def test_json_holds_version_mission_vehicle_and_environment() -> None:
    remus = bundled("remus")
    traj = paper_trajectory("remus", "baseline")
    env = Environment(current=UniformCurrent(0.0, 0.1, 0.0))
    mission = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(None, 15.0, 0.0, 40.0)]
    doc = json.loads(traj.to_json(mission=mission, vehicle=remus, environment=env))
    assert doc["format"] == "auvopt trajectory"
    assert doc["auvopt_version"] == auvopt.__version__
    assert doc["mission"] == [[0.0, 0.0, 0.0, 0.0], [None, 15.0, 0.0, 40.0]]
    assert doc["environment"] == describe_environment(env)
    params = doc["vehicle_parameters"]
    assert (params["name"], params["kind"]) == ("Remus", "torpedo")
    assert params["limits"]["max_speed_m_s"] == remus.max_speed
    assert params["limits"]["max_pitch_rad"] == remus.model.max_pitch  # type: ignore[union-attr]
    assert params["power"]["battery_Wh"] == "inf"  # no battery limit; JSON has no infinity
    assert doc["units"]["energy"] == "J" and doc["units"]["power"] == "W"
    assert len(doc["rows"]) == len(traj.waypoints)


def test_json_without_the_optional_arguments_has_no_optional_keys() -> None:
    doc = json.loads(paper_trajectory("typhoon", "baseline").to_json())
    assert not {"mission", "vehicle_parameters", "environment", "rows"} & set(doc)


def test_vehicle_tables_use_the_file_keys_and_units() -> None:
    from auvopt.vehicle.files import vehicle_tables

    glider = bundled("seaglider").with_options(battery_capacity=7200.0)
    tab = vehicle_tables(glider)
    assert tab["power"]["battery_Wh"] == pytest.approx(2.0, rel=1e-15)
    assert tab["glide"]["polar_a"] == glider.model.polar_a  # type: ignore[union-attr]
    assert set(tab) == {"name", "kind", "description", "source", "limits", "power", "glide",
                        "dynamics"}


def test_csv_layout_comment_lines_then_units_in_the_header() -> None:
    traj = paper_trajectory("typhoon", "baseline")
    lines = traj.to_csv(vehicle=bundled("typhoon")).splitlines()
    comments = [line for line in lines if line.startswith("#")]
    assert lines[:len(comments)] == comments
    assert comments[0] == '# format: "auvopt trajectory"'
    assert comments[1] == f'# auvopt_version: "{auvopt.__version__}"'
    header = lines[len(comments)].split(",")
    assert header[:4] == ["time [s]", "x [m]", "y [m]", "z [m]"]
    assert header[-3:] == ["water_speed [m/s]", "power [W]", "action"]
    assert len(lines) == len(comments) + 1 + len(traj.waypoints)
    assert [column_name(f) for f in ("yaw", "speed")] == ["yaw [rad]", "speed [m/s]"]


def test_csv_without_vehicle_has_no_power_columns() -> None:
    text = paper_trajectory("typhoon", "baseline").to_csv()
    header = next(line for line in text.splitlines() if not line.startswith("#"))
    assert header == "time [s],x [m],y [m],z [m],yaw [rad],pitch [rad],speed [m/s],action"


def test_pandas_reads_the_csv_table(tmp_path: Path) -> None:
    pd = pytest.importorskip("pandas")
    traj = paper_trajectory("remus", "baseline")
    traj.to_csv(tmp_path / "t.csv", vehicle=bundled("remus"))
    df = pd.read_csv(tmp_path / "t.csv", comment="#")
    assert list(df["time [s]"]) == list(traj.times)
    assert list(df["action"]) == traj.actions


def test_non_finite_floats_round_trip_as_strings() -> None:
    base = paper_trajectory("remus", "nlp")
    assert base.solver is not None
    solver = dataclasses.replace(base.solver, objective=math.nan, solve_seconds=math.inf)
    traj = dataclasses.replace(base, energy=-math.inf, solver=solver)
    for back in (Trajectory.from_json(traj.to_json()),
                 Trajectory.from_csv(io.StringIO(traj.to_csv()))):
        assert back.energy == -math.inf
        assert back.solver is not None and math.isnan(back.solver.objective)
        assert back.solver.solve_seconds == math.inf
    assert '"energy": "-inf"' in traj.to_json()


def test_the_old_csv_and_json_writers_delegate(tmp_path: Path) -> None:
    """``auvopt.output.tables.to_csv``/``to_json`` (the CLI's, formerly ``auvopt.export``)
    write what the new writer does with the vehicle."""
    typhoon = bundled("typhoon")
    traj = paper_trajectory("typhoon", "baseline")
    tables.to_csv(traj, tmp_path / "old.csv", typhoon)
    assert (tmp_path / "old.csv").read_text(encoding="utf-8") == to_csv(traj, vehicle=typhoon)
    assert tables.to_json(traj, typhoon) == traj.to_json(vehicle=typhoon)
    assert_same(traj, from_csv(tmp_path / "old.csv"))


@pytest.mark.parametrize(("text", "needle"), [
    ('{"format": "something else"}', "expected format 'auvopt trajectory'"),
    ('{"format": "auvopt trajectory"}', "no key 'waypoints'"),
    ("{not json", "not valid JSON"),
])
def test_from_json_rejects_other_documents(text: str, needle: str) -> None:
    with pytest.raises(InvalidInput, match=needle):
        Trajectory.from_json(text)


def test_from_json_and_csv_name_what_is_wrong(tmp_path: Path) -> None:
    doc = json.loads(paper_trajectory("typhoon", "baseline").to_json())
    with pytest.raises(InvalidInput, match="unknown status 'great'"):
        Trajectory.from_json(json.dumps({**doc, "status": "great"}))
    with pytest.raises(InvalidInput, match="attitude_knots: expected rows of 3 numbers"):
        Trajectory.from_json(json.dumps({**doc, "attitude_knots": [[1.0, 2.0]]}))
    with pytest.raises(InvalidInput, match="no such file"):
        Trajectory.from_json(tmp_path / "missing.json")
    with pytest.raises(InvalidInput, match="no column 'y \\[m\\]'"):
        Trajectory.from_csv(io.StringIO('# format: "auvopt trajectory"\ntime [s],x [m]\n'))
    with pytest.raises(InvalidInput, match="line 2: not a '# key: <JSON value>' line"):
        Trajectory.from_csv(io.StringIO('# format: "auvopt trajectory"\n# a: {\n'))


def test_writing_for_another_vehicle_or_a_bad_mission_is_refused() -> None:
    traj = paper_trajectory("typhoon", "baseline")
    with pytest.raises(InvalidInput, match="planned for 'Typhoon', not for 'Remus'"):
        traj.to_json(vehicle=bundled("remus"))
    with pytest.raises(InvalidInput, match="sequence of Waypoint, got tuple"):
        traj.to_csv(mission=[(0.0, 0.0, 0.0, 0.0)])  # type: ignore[list-item]
