"""``auvopt closed-loop`` takes the mission as ``auvopt plan`` does (docs/replanning.md):
``--mission FILE``, ``--geo`` waypoints about ``--origin``, and draws ``--plot FILE``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from auvopt.cli import main
from auvopt.environment.geo import GeoFrame
from tests.cli.test_cli import assert_one_error_line, hide_matplotlib, run

LEG = ["-w", "0,0,0,0", "-w", "200,15,0,40"]
WIND = ["--current", "0.1,0.05", "--forecast-current", "0.07,0.035", "--replan-every", "40"]
ORIGIN = (43.4, 7.3)
#: the numbers of a result that do not depend on the wall clock
NUMBERS = ("open_loop_error_m", "open_loop_energy_J", "closed_loop_error_m",
           "closed_loop_energy_J")


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, Any]:
    code, out, err = run(capsys, "closed-loop", *argv, "--json", "-")
    assert code == 0, err
    doc: dict[str, Any] = json.loads(out)
    return doc


def _same_loop(a: dict[str, Any], b: dict[str, Any], tol: float = 0.0) -> None:
    """The same closed loop: errors and energies, re-plan times and statuses, tracks."""
    for key in NUMBERS:
        assert a[key] == pytest.approx(b[key], rel=tol, abs=tol), key
    assert [r["status"] for r in a["replans"]] == [r["status"] for r in b["replans"]]
    for times in (lambda d: [r["time_s"] for r in d["replans"]], lambda d: d["track"]["time_s"]):
        np.testing.assert_allclose(times(a), times(b), rtol=tol, atol=tol)
    np.testing.assert_allclose(a["track"]["position_m"], b["track"]["position_m"], rtol=tol,
                               atol=tol)


@pytest.fixture(scope="module")
def flags_loop(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The reference, computed once: the leg and the currents as flags."""
    path = tmp_path_factory.mktemp("closed_loop") / "loop.json"
    assert main(["closed-loop", "remus", *LEG, *WIND, "--grid", "20", "--json",
                 str(path)]) == 0
    doc: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    return doc


def _toml(path: Path, text: str) -> str:
    path.write_text(text, encoding="utf-8")
    return str(path)


MISSION_TOML = """\
current = "0.1,0.05"
[options]
grid = 20
[[waypoint]]
t = 0
x = 0
y = 0
z = 0
[[waypoint]]
t = 200
x = 15
y = 0
z = 40
"""


def test_a_toml_mission_flies_as_its_flags(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                           flags_loop: dict[str, Any]) -> None:
    """The file's waypoints, its ``current`` (the truth, as --current) and its grid."""
    mission = _toml(tmp_path / "leg.toml", MISSION_TOML)
    doc = _json(capsys, "remus", "--mission", mission, "--forecast-current", "0.07,0.035",
                "--replan-every", "40")
    _same_loop(doc, flags_loop)
    assert doc["open_loop_error_m"] == pytest.approx(6.708, abs=1e-3)  # 0.3 |c| 200 s


def test_a_csv_mission_and_flags_over_the_file(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str],
                                               flags_loop: dict[str, Any]) -> None:
    mission = tmp_path / "leg.csv"
    mission.write_text("t,x,y,z\n0,0,0,0\n200,15,0,40\n", encoding="utf-8")
    doc = _json(capsys, "remus", "--mission", str(mission), *WIND, "--grid", "20")
    _same_loop(doc, flags_loop)
    toml = _toml(tmp_path / "calm.toml", MISSION_TOML.replace('"0.1,0.05"', '"0,0"'))
    _same_loop(_json(capsys, "remus", "--mission", toml, *WIND), flags_loop)  # flag wins


def test_mission_file_hotel_power_goes_to_the_vehicle(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str],
                                                      flags_loop: dict[str, Any]) -> None:
    """``hotel_power = 5`` [W]: 5 W x 200 s = 1000 J more in each loop, up to what the
    solves converge to: a constant added to the objective moves the first plan by 4e-4 J
    (measured) and the re-plans by 0.08 J in 1135 J."""
    mission = _toml(tmp_path / "hotel.toml",
                    MISSION_TOML.replace("grid = 20", "grid = 20\nhotel_power = 5.0"))
    doc = _json(capsys, "remus", "--mission", mission, "--forecast-current", "0.07,0.035",
                "--replan-every", "40")
    assert doc["open_loop_energy_J"] - flags_loop["open_loop_energy_J"] == pytest.approx(
        1000.0, abs=1e-2)
    assert doc["closed_loop_energy_J"] - flags_loop["closed_loop_energy_J"] == pytest.approx(
        1000.0, abs=1.0)
    assert doc["closed_loop_error_m"] == pytest.approx(flags_loop["closed_loop_error_m"],
                                                       abs=0.05)


def test_geo_waypoints_about_the_origin(capsys: pytest.CaptureFixture[str],
                                        flags_loop: dict[str, Any]) -> None:
    """``--geo`` waypoints T,LAT,LON,DEPTH: the leg's plane end (15, 0, 40) in degrees about
    ``--origin``, and about the first waypoint when no origin is given."""
    pytest.importorskip("pyproj")
    frame = GeoFrame(*ORIGIN)
    lat, lon = (float(v[0]) for v in frame.to_geo([15.0], [0.0]))
    geo = ["-w", f"0,{ORIGIN[0]},{ORIGIN[1]},0", "-w", f"200,{lat!r},{lon!r},40"]
    for origin in (["--origin", f"{ORIGIN[0]},{ORIGIN[1]}"], []):
        code, out, err = run(capsys, "closed-loop", "remus", "--geo", *geo, *origin, *WIND,
                             "--grid", "20")
        assert code == 0, err
        assert out.splitlines()[-1].startswith(
            "positions in metres east (x) and north (y) of 43.4, 7.3; the open loop ends at "
            "lat=")
        doc = _json(capsys, "remus", "--geo", *geo, *origin, *WIND, "--grid", "20")
        _same_loop(doc, flags_loop, tol=1e-6)
        assert doc["goal_m"] == pytest.approx([15.0, 0.0, 40.0], abs=1e-6)


def test_origin_puts_a_netcdf_current_in_degrees_on_the_plane(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A current on a latitude/longitude grid needs --origin, as for auvopt plan."""
    xr = pytest.importorskip("xarray")
    pytest.importorskip("pyproj")
    pytest.importorskip("cf_xarray")
    lat, lon = [43.395, 43.405], [7.295, 7.305]
    path = tmp_path / "uniform.nc"
    xr.Dataset({"uo": (("latitude", "longitude"), [[0.1, 0.1], [0.1, 0.1]],
                       {"standard_name": "eastward_sea_water_velocity", "units": "m s-1"}),
                "vo": (("latitude", "longitude"), [[0.05, 0.05], [0.05, 0.05]],
                       {"standard_name": "northward_sea_water_velocity", "units": "m s-1"})},
               coords={"latitude": ("latitude", lat, {"units": "degrees_north"}),
                       "longitude": ("longitude", lon, {"units": "degrees_east"})}
               ).to_netcdf(path)
    argv = ["closed-loop", "remus", *LEG, "--current", str(path), "--replan-every", "100",
            "--grid", "16"]
    code, out, err = run(capsys, *argv)
    assert_one_error_line(code, out, err, "axis 'latitude' is in degrees; give the mission's "
                                          "geographic origin")
    code, out, err = run(capsys, *argv, "--origin", f"{ORIGIN[0]},{ORIGIN[1]}")
    assert code == 0, err
    open_error = float(out.splitlines()[1].split()[2])
    assert open_error == pytest.approx(22.361, abs=0.05)  # blind: |c| 200 s, on the plane


def test_plot_draws_the_plan_and_both_flown_loops(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str],
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    """The plan view: the plan (dashed) and the open and closed loops flown, labelled
    with their energies and misses, the true current's arrows."""
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    saved: list[Any] = []
    original = Figure.savefig

    def keep(fig: Any, *args: Any, **kwargs: Any) -> Any:
        saved.append(fig)
        return original(fig, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", keep)
    path = tmp_path / "loop.png"
    code, out, err = run(capsys, "closed-loop", "remus", *LEG, *WIND, "--grid", "20",
                         "--plot", str(path), "--json", str(tmp_path / "loop.json"))
    assert code == 0, err
    assert out.splitlines()[1].startswith("open loop")
    assert f"auvopt: wrote {path}" in err
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    doc = json.loads((tmp_path / "loop.json").read_text(encoding="utf-8"))
    (fig,) = saved
    (ax,) = fig.axes
    assert ax.get_title() == "plan view"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0].startswith("current at z=")
    assert labels[1].startswith("plan with the forecast: ")
    assert labels[2] == (f"open loop flown: {doc['open_loop_energy_J']:.5g} J, misses by "
                         f"{doc['open_loop_error_m']:.3g} m")
    assert labels[3] == (f"closed loop flown, 5 re-plans: {doc['closed_loop_energy_J']:.5g} "
                         f"J, misses by {doc['closed_loop_error_m']:.3g} m")
    styles = {line.get_label(): line.get_linestyle() for line in ax.get_lines()}
    assert [styles[label] for label in labels[1:4]] == ["--", "-", "-"]
    flown = next(line for line in ax.get_lines() if line.get_label() == labels[3])
    assert flown.get_xydata()[-1] == pytest.approx(doc["track"]["position_m"][-1][:2],
                                                   abs=1e-9)


@pytest.mark.parametrize(("extra", "needle"), [
    (["--plot", "loop.txt"], "cannot tell the figure format of 'loop.txt'"),
    (["--plot", "/no/such/dir/loop.png"], "--plot /no/such/dir/loop.png: no such directory"),
    (["--json", "-", "--plot", "-"], "cannot tell the figure format of '-'"),
])
def test_bad_plot_paths_are_refused_before_flying(extra: list[str], needle: str,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "closed-loop", "remus", *LEG, *extra)
    assert_one_error_line(code, out, err, needle)


def test_plot_without_matplotlib_names_the_extra(monkeypatch: pytest.MonkeyPatch,
                                                 tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    hide_matplotlib(monkeypatch)
    code, out, err = run(capsys, "closed-loop", "remus", *LEG, "--plot",
                         str(tmp_path / "loop.png"))
    assert_one_error_line(code, out, err, "matplotlib")
    assert not (tmp_path / "loop.png").exists()


@pytest.mark.parametrize(("files", "argv", "needle"), [
    ({"b.toml": MISSION_TOML.replace("grid = 20", 'planner = "baseline"')},
     ["--mission", "{dir}/b.toml"], "b.toml [options] planner 'baseline': closed-loop plans "
                                    "with the nlp planner only"),
    ({"leg.toml": MISSION_TOML}, ["--mission", "{dir}/leg.toml", "--geo"],
     "--geo: only for -w waypoints"),
    ({"leg.toml": MISSION_TOML}, ["--mission", "{dir}/leg.toml", *LEG],
     "argument -w/--waypoint: not allowed with argument --mission"),
    ({}, ["--mission", "{dir}/none.toml"], "none.toml: cannot read"),
    ({"one.csv": "t,x,y,z\n0,0,0,0\n"}, ["--mission", "{dir}/one.csv"],
     "at least two"),
    ({}, [], "one of the arguments -w/--waypoint --mission is required"),
    ({}, [*LEG, "--geo", "--origin", "43.4"], "--origin '43.4': expected LAT,LON in degrees"),
])
def test_bad_missions_are_one_line_exit_2(files: dict[str, str], argv: list[str], needle: str,
                                          tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    for name, text in files.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    args = [a.replace("{dir}", str(tmp_path)) for a in argv]
    code, out, err = run(capsys, "closed-loop", "remus", *args)
    assert_one_error_line(code, out, err, needle.replace("{dir}", str(tmp_path)))
