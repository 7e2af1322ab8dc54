"""Routing round land (docs/environment.md §4.1): a leg drawn across an island is planned
round it, a leg into a lake enclosed by land is refused with a proof, and a mission with
no land never meets the water-path code."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

import auvopt
from auvopt import InfeasibleMission, Waypoint
from auvopt.environment import Environment, GriddedSeabed, Seamount, load_ocean
from auvopt.nlp import guess_env
from auvopt.verify import verify

REMUS = auvopt.load_vehicle("remus")
ORIGIN = (43.40, 7.30)
M_PER_DEG = 111_195.0  # spherical metres per degree of latitude (only to shape the file)
COS = float(np.cos(np.radians(ORIGIN[0])))


def _cmems_island(path: Path, half_x: float = 550.0, half_y: float = 400.0) -> None:
    """A CMEMS-shaped current (``uo``, ``vo`` on ``(time, depth, latitude, longitude)``,
    float32, NaN over land) over 60 m of water, with an island of ``2 half_x`` by
    ``2 half_y`` metres centred 2.2 km east of the origin."""
    xr = pytest.importorskip("xarray")
    lat = ORIGIN[0] + np.arange(-3000.0, 3001.0, 100.0) / M_PER_DEG
    lon = ORIGIN[1] + np.arange(-1500.0, 6001.0, 100.0) / (M_PER_DEG * COS)
    depth = np.array([0.494, 5.08, 10.5, 21.6, 40.3, 60.0])
    north = (lat - ORIGIN[0]) * M_PER_DEG
    east = (lon - ORIGIN[1]) * M_PER_DEG * COS
    land = (np.abs(east[None, :] - 2200.0) <= half_x) & (np.abs(north[:, None]) <= half_y)
    shape = (2, depth.size, lat.size, lon.size)
    u = np.where(land[None, None], np.nan, np.full(shape, 0.05)).astype(np.float32)
    v = np.where(land[None, None], np.nan, np.full(shape, 0.02)).astype(np.float32)
    vel = {"units": "m s-1"}
    xr.Dataset(
        {"uo": (("time", "depth", "latitude", "longitude"), u,
                {**vel, "standard_name": "eastward_sea_water_velocity"}),
         "vo": (("time", "depth", "latitude", "longitude"), v,
                {**vel, "standard_name": "northward_sea_water_velocity"})},
        coords={"time": ("time", np.array(["2026-03-01T00:00", "2026-03-01T12:00"],
                                          dtype="datetime64[ns]"), {"axis": "T"}),
                "depth": ("depth", depth.astype(np.float32),
                          {"units": "m", "positive": "down", "axis": "Z"}),
                "latitude": ("latitude", lat.astype(np.float32),
                             {"units": "degrees_north", "axis": "Y"}),
                "longitude": ("longitude", lon.astype(np.float32),
                              {"units": "degrees_east", "axis": "X"})},
    ).to_netcdf(path, encoding={"uo": {"_FillValue": np.float32(np.nan)},
                                "vo": {"_FillValue": np.float32(np.nan)}})


@pytest.mark.timeout(600)
def test_remus_leg_across_an_island_is_planned_round_it(tmp_path: Path) -> None:
    pytest.importorskip("pyproj")
    pytest.importorskip("cf_xarray")
    _cmems_island(tmp_path / "cmems.nc")
    env = load_ocean(tmp_path / "cmems.nc", origin=ORIGIN, min_altitude=5.0)
    wps = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(3000.0, 4400.0, 0.0, 10.0)]
    start = time.perf_counter()
    traj = auvopt.plan(REMUS, wps, environment=env)
    wall = time.perf_counter() - start
    print(f"island plan: {traj.status}, {traj.energy:.1f} J, wall time {wall:.2f} s")
    assert str(traj.status) in ("optimal", "acceptable")
    assert verify(REMUS, traj, wps, environment=env).passed
    # the coast lies between the last land node and the first water one (100 m apart):
    # nothing comes within the island's nodes shrunk by one spacing
    xy = np.array([w.position[:2] for w in traj.waypoints])
    inside = (np.abs(xy[:, 0] - 2200.0) <= 450.0) & (np.abs(xy[:, 1]) <= 300.0)
    assert not np.any(inside)
    assert np.max(np.abs(xy[:, 1])) > 300.0  # it goes round, not through
    length = float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))
    print(f"path {length:.1f} m against the straight 4400 m")
    assert 4400.0 < length < 4400.0 + 2 * 800.0  # no longer than over the island's ends


def _lake() -> Environment:
    """60 m of water with a square ring of land (16 nodes wide, 10 m high) round a 40 m
    deep lake at (2200, 0) m; a 100 m grid (docs/environment.md §4.1)."""
    x, y = np.arange(-1000.0, 5401.0, 100.0), np.arange(-2000.0, 2001.0, 100.0)
    gx, gy = np.meshgrid(x, y, indexing="ij")
    depth = np.full(gx.shape, 60.0)
    depth[(np.abs(gx - 2200.0) <= 800.0) & (np.abs(gy) <= 800.0)] = -10.0
    depth[(np.abs(gx - 2200.0) <= 300.0) & (np.abs(gy) <= 300.0)] = 40.0
    return Environment(seabed=GriddedSeabed(x, y, depth), min_altitude=5.0)


def test_leg_into_a_lake_enclosed_by_land_is_infeasible_with_the_proof() -> None:
    env = _lake()
    wps = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(3000.0, 2200.0, 0.0, 10.0)]
    with pytest.raises(InfeasibleMission, match=r"no path through water joins waypoint 0 "
                       r".* waypoint 1 lies in water enclosed by ground .* nowhere deeper "
                       r"than .* Proof: .* B-spline") as err:
        auvopt.plan(REMUS, wps, environment=env)
    assert err.value.limit == "land" and err.value.leg == 0
    assert err.value.bound == 5.0
    assert err.value.value is not None and err.value.value < 5.0


@pytest.mark.timeout(300)
def test_lake_in_a_cmems_file_is_infeasible(tmp_path: Path) -> None:
    """The same proof for land read from NaN cells (a 1.2 x 1.2 km ring of land, 6
    nodes wide, round water) through load_ocean."""
    pytest.importorskip("pyproj")
    pytest.importorskip("cf_xarray")
    _cmems_island(tmp_path / "ring.nc", half_x=600.0, half_y=600.0)
    xr = pytest.importorskip("xarray")
    ds = xr.load_dataset(tmp_path / "ring.nc")
    north = (ds.latitude.values - ORIGIN[0]) * M_PER_DEG
    east = (ds.longitude.values - ORIGIN[1]) * M_PER_DEG * COS
    lake = (np.abs(east[None, :] - 2200.0) <= 50.0) & (np.abs(north[:, None]) <= 50.0)
    for name in ("uo", "vo"):
        ds[name] = ds[name].where(~lake[None, None], np.float32(0.01))
    ds.to_netcdf(tmp_path / "lake.nc")
    env = load_ocean(tmp_path / "lake.nc", origin=ORIGIN, min_altitude=5.0)
    wps = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(3000.0, 2200.0, 0.0, 10.0)]
    with pytest.raises(InfeasibleMission, match=r"waypoint 1 lies in water enclosed") as err:
        auvopt.plan(REMUS, wps, environment=env)
    assert err.value.limit == "land"


def test_seamount_island_is_planned_round_it() -> None:
    """Summit 20 m above the surface; the floor is at the surface 306 m from it."""
    env = Environment(seabed=Seamount(60.0, 80.0, 2200.0, 0.0, 500.0), min_altitude=5.0)
    wps = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(3000.0, 4400.0, 0.0, 10.0)]
    traj = auvopt.plan(REMUS, wps, environment=env)
    assert str(traj.status) in ("optimal", "acceptable")
    assert verify(REMUS, traj, wps, environment=env).passed
    xy = np.array([w.position[:2] for w in traj.waypoints])
    assert np.min(np.hypot(xy[:, 0] - 2200.0, xy[:, 1])) > 300.0


def test_mission_without_land_never_meets_the_water_path(monkeypatch: pytest.MonkeyPatch
                                                         ) -> None:
    """Over a seamount whose summit is under water (docs/environment.md §4) the straight
    guess is kept: the same energy to 1e-9 with the water path's search disabled."""
    env = Environment(seabed=Seamount(depth=40, height=35, x0=100, y0=0, radius=60),
                      min_altitude=3.0)
    wps = [Waypoint(0.0, 0, 0, 30), Waypoint(200.0, 200, 0, 30)]
    calls: list[int] = []
    real = guess_env.water_path

    def counted(*args: object, **kwargs: object) -> object:
        calls.append(1)
        return real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(guess_env, "water_path", counted)
    first = auvopt.plan(REMUS, wps, environment=env)
    assert calls == []
    monkeypatch.setattr(guess_env, "crosses_land", lambda *a, **k: False)
    again = auvopt.plan(REMUS, wps, environment=env)
    assert again.energy == pytest.approx(first.energy, rel=1e-9)


@pytest.mark.parametrize(("objective", "wps"), [
    ("energy", [Waypoint(0.0, -19.3, 65.5, 28.9), Waypoint(761.0, 7.8, -105.9, 4.1)]),
    ("weighted", [Waypoint(0.0, 17.9, -25.3, 4.7), Waypoint(644.0, 104.1, 93.0, 3.7)]),
])
def test_glider_leg_across_an_island_is_planned(objective: str, wps: list[Waypoint]) -> None:
    """An island (a seamount 10 m above the surface, radius 15 m) across a SeaGlider's leg
    leaves its saw-tooth no depth band on the straight line: the still-water saw-tooth is
    the guess, routed round like any other (before, no guess: a SolverError)."""
    a, b = np.array(wps[0].position), np.array(wps[1].position)
    mid = 0.5 * (a[:2] + b[:2])
    deep = max(a[2], b[2]) + 30.0
    env = Environment(seabed=Seamount(depth=deep, height=deep + 10.0, x0=float(mid[0]),
                                      y0=float(mid[1]) + 2.0, radius=15.0), min_altitude=2.0)
    glider = auvopt.load_vehicle("seaglider")
    kw = {"time_price": 1.0} if objective == "weighted" else {}
    traj = auvopt.plan(glider, wps, objective, environment=env, max_wall_time=60.0, **kw)
    assert str(traj.status) in ("optimal", "acceptable")
    asked = wps if objective == "energy" else [wps[0], wps[1].at(None)]
    assert verify(glider, traj, asked, environment=env,
                  allowed_pitch_jumps=traj.lumped_pitch_resets).passed
