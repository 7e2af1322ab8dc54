"""Ocean-model files as they come (docs/ocean_data.md): CMEMS, HYCOM and GEBCO layouts in
degrees, land, start epochs, and the refusals of what is ambiguous."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import auvopt
from auvopt import InfeasibleMission, InvalidInput, Waypoint
from auvopt.environment import (
    GeoFrame,
    load_current,
    load_current_and_land,
    load_ocean,
    load_seabed,
)
from auvopt.environment.netcdf import LAND_HEIGHT
from auvopt.output.geo import geo_track
from auvopt.scenarios import ocean
from auvopt.verify import verify

xr = pytest.importorskip("xarray")
pytest.importorskip("pyproj")
pytest.importorskip("cf_xarray")

FRAME = GeoFrame(*ocean.ORIGIN)


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("ocean")
    out = {n: folder / f"{n}.nc" for n in ("cmems", "hycom", "gebco")}
    ocean.write_cmems(out["cmems"], hours=12)
    ocean.write_hycom(out["hycom"], hours=12)
    ocean.write_gebco(out["gebco"])
    return out


def _linear_file(path: Path, lon: np.ndarray, lat: np.ndarray, **attrs: Any) -> None:
    """u = lon - 7.3 + 2 (lat - 43.4), v = 0.5: linear in (lon, lat), so the bilinear
    resampling is exact at every plane node."""
    east = (lon[None, :] - 7.3 + 180.0) % 360.0 - 180.0  # the same sea in 0-360
    u = east + 2.0 * (lat[:, None] - 43.4)
    xr.Dataset({"uo": (("latitude", "longitude"), u,
                       {"standard_name": "eastward_sea_water_velocity", "units": "m s-1"}),
                "vo": (("latitude", "longitude"), np.full_like(u, 0.5),
                       {"standard_name": "northward_sea_water_velocity", "units": "m s-1"})},
               coords={"latitude": ("latitude", lat, {"units": "degrees_north"}),
                       "longitude": ("longitude", lon, {"units": "degrees_east", **attrs})}
               ).to_netcdf(path)


def test_projection_distances_match_the_geodesic_over_50_km() -> None:
    """Plane distances against pyproj's WGS 84 geodesic between random points up to 50 km
    from the origin: agree within 0.1 % (measured: about 1e-5 at worst)."""
    rng = np.random.default_rng(0)
    r, a = rng.uniform(0, 50e3, size=(2, 200)), rng.uniform(-np.pi, np.pi, size=(2, 200))
    x, y = r * np.cos(a), r * np.sin(a)
    lat, lon = FRAME.to_geo(x.ravel(), y.ravel())
    plane = np.hypot(x[0] - x[1], y[0] - y[1])
    geodesic = FRAME.geodesic_distance(lat[:200], lon[:200], lat[200:], lon[200:])
    keep = geodesic > 100.0
    assert np.max(np.abs(plane[keep] / geodesic[keep] - 1.0)) < 1e-3
    back = FRAME.to_local(lat, lon)
    np.testing.assert_allclose(back[0], x.ravel(), atol=1e-6)
    np.testing.assert_allclose(back[1], y.ravel(), atol=1e-6)


def test_geo_waypoints_and_longitudes_in_0_360() -> None:
    w = FRAME.waypoints([(0.0, 43.4, 7.3, 5.0), (None, 43.41, 367.31, 10.0)])
    assert (w[0].x, w[0].y, w[0].t) == (pytest.approx(0.0, abs=1e-9),
                                        pytest.approx(0.0, abs=1e-9), 0.0)
    assert w[1].t is None and w[1].z == 10.0
    assert FRAME.geodesic_distance(43.4, 7.3, 43.41, 7.31)[()] == pytest.approx(
        np.hypot(w[1].x, w[1].y), rel=1e-6)
    with pytest.raises(InvalidInput, match=r"GeoFrame.lat0 must lie in \[-89, 89\] deg"):
        GeoFrame(95.0, 0.0)
    with pytest.raises(InvalidInput, match=r"\(t, lat, lon, depth\)"):
        FRAME.waypoints([(0.0, 43.4, 7.3)])


@pytest.mark.parametrize("lon0", [7.1, 367.1])
def test_linear_field_in_degrees_is_exact_at_the_plane_nodes(tmp_path: Path,
                                                              lon0: float) -> None:
    """Resampled from degrees (longitudes 0-360 too) and turned into plane components by
    the meridian convergence: equal to the linear field at every node's position."""
    lon, lat = np.linspace(lon0, lon0 + 0.4, 25), np.linspace(43.25, 43.55, 19)
    _linear_file(tmp_path / "lin.nc", lon, lat)
    c = load_current(tmp_path / "lin.nc", origin=FRAME)
    gx, gy = np.meshgrid(c.x, c.y, indexing="ij")
    nlat, nlon = FRAME.to_geo(gx.ravel(), gy.ravel())
    east = (nlon - 7.3) + 2.0 * (nlat - 43.4)
    speed = np.hypot(c.u[:, :, 0].ravel(), c.v[:, :, 0].ravel())
    np.testing.assert_allclose(speed, np.hypot(east, 0.5), rtol=0, atol=1e-6)
    assert c.z.tolist() == [0.0, 11000.0]  # no depth axis: constant with depth


def test_cmems_and_hycom_load_with_no_renaming_and_agree(files: dict[str, Path]) -> None:
    """Same sea, two layouts (NaN float32 vs int16 packed at 1 mm/s with a fill value,
    -180-180 vs 0-360): the same grid, velocities within the packing step."""
    cm, cm_land = load_current_and_land(files["cmems"], origin=ocean.ORIGIN)
    hy, hy_land = load_current_and_land(files["hycom"], origin=ocean.ORIGIN)
    np.testing.assert_allclose(cm.x, hy.x, atol=0.05)  # float32 degrees in CMEMS
    np.testing.assert_allclose(cm.y, hy.y, atol=0.1)
    np.testing.assert_array_equal(cm.t, np.arange(0, 13, 3) * 3600.0)
    assert np.max(np.abs(cm.u - hy.u)) < 2e-3 and np.max(np.abs(cm.v - hy.v)) < 2e-3
    assert cm_land is not None and hy_land is not None
    assert np.min(cm_land.depths) == pytest.approx(-LAND_HEIGHT)
    assert 0.4 < np.max(np.hypot(cm.u, cm.v)) < 0.65  # the eddies peak near 0.6 m/s


def test_values_at_a_node_equal_the_file(files: dict[str, Path]) -> None:
    """At the origin (a data node of neither grid, but a plane point with known lat/lon)
    the field equals the bilinear interpolation of the written arrays."""
    c, _ = load_current_and_land(files["cmems"], origin=ocean.ORIGIN, start="2026-03-01T03:00Z")
    ds = xr.open_dataset(files["cmems"])
    expect = ds.uo.interp(latitude=ocean.ORIGIN[0], longitude=ocean.ORIGIN[1]).sel(
        time="2026-03-01T03:00").isel(depth=0)
    got = c.velocity([[0.0, 0.0, float(ocean.DEPTHS[0])]], t=0.0)[0, 0]
    # bilinear in degrees vs the cubic B-spline through the resampled nodes (~1.4 km apart)
    assert got == pytest.approx(float(expect), abs=1e-3)
    assert c.t[0] == -3 * 3600.0  # the start epoch is time 0


def test_gebco_elevation_is_read_as_depth(files: dict[str, Path]) -> None:
    s = load_seabed(files["gebco"], origin=ocean.ORIGIN)
    lat, lon = FRAME.to_geo(0.0, 0.0)
    expect = ocean.seabed_depth(lat, lon)
    assert s.depth([[0.0, 0.0]])[0] == pytest.approx(float(expect), abs=1.0)  # int16 file
    with pytest.raises(InvalidInput, match=r"axis 'lat' is in degrees; give the mission's "
                                           r"geographic origin .*--origin LAT,LON"):
        load_seabed(files["gebco"])


def test_ambiguous_files_are_refused(tmp_path: Path) -> None:
    lat, lon = np.linspace(43.3, 43.5, 5), np.linspace(7.2, 7.4, 6)
    xr.Dataset({"bathymetry": (("lat", "lon"), np.full((5, 6), 50.0), {"units": "m"})},
               coords={"lat": ("lat", lat, {"units": "degrees_north"}),
                       "lon": ("lon", lon, {"units": "degrees_east"})}
               ).to_netcdf(tmp_path / "b.nc")
    with pytest.raises(InvalidInput, match=r"'bathymetry' \(units 'm'\) says neither "
                                           r"positive='up'/'down'.*depth=bathymetry"):
        load_seabed(tmp_path / "b.nc", origin=FRAME)
    named = load_seabed(tmp_path / "b.nc", depth="bathymetry", origin=FRAME)
    np.testing.assert_allclose(named.depths, 50.0, rtol=1e-12)
    xr.Dataset({"depth": (("lat", "lon"), np.full((5, 6), 50.0))},
               coords={"lat": lat, "lon": lon}).to_netcdf(tmp_path / "nounits.nc")
    with pytest.raises(InvalidInput, match=r"axis 'lat' looks like a latitude but has no "
                                           r"units.*degrees_north.*y=lat"):
        load_seabed(tmp_path / "nounits.nc", origin=FRAME)
    xr.Dataset({"depth": (("y", "x"), np.full((5, 6), 50.0))},
               coords={"y": ("y", lat, {"units": "furlong"}), "x": ("x", lon, {"units": "m"})}
               ).to_netcdf(tmp_path / "furlong.nc")
    with pytest.raises(InvalidInput, match=r"axis 'y' \(y\) has units 'furlong'"):
        load_seabed(tmp_path / "furlong.nc")


def test_depth_axis_positive_up_and_start_epoch(tmp_path: Path) -> None:
    z = np.array([0.0, -10.0, -50.0])  # heights: depths 0, 10, 50
    u = np.broadcast_to(np.array([0.3, 0.2, 0.1])[:, None, None], (3, 2, 2)).copy()
    xr.Dataset({"u": (("z", "y", "x"), u), "v": (("z", "y", "x"), 0 * u)},
               coords={"z": ("z", z, {"positive": "up", "units": "m"}),
                       "y": [0.0, 100.0], "x": [0.0, 100.0]}).to_netcdf(tmp_path / "up.nc")
    c = load_current(tmp_path / "up.nc")
    assert c.z.tolist() == [0.0, 10.0, 50.0]
    assert c.velocity([[50.0, 50.0, 10.0]])[0, 0] == pytest.approx(0.2, abs=1e-12)
    with pytest.raises(InvalidInput, match=r"start epoch 'tomorrow' is not an ISO 8601 time"):
        load_current(tmp_path / "up.nc", start="tomorrow")
    shape = (2, 2, 2)
    xr.Dataset({"u": (("time", "y", "x"), np.zeros(shape)),
                "v": (("time", "y", "x"), np.zeros(shape))},
               coords={"time": ("time", [0.0, 3600.0], {"units": "s"}),
                       "y": [0.0, 100.0], "x": [0.0, 100.0]}).to_netcdf(tmp_path / "s.nc")
    with pytest.raises(InvalidInput, match=r"time axis 'time' has no calendar"):
        load_current(tmp_path / "s.nc", start="2026-03-01T00:00Z")


def test_land_is_an_obstacle_and_a_waypoint_on_it_is_infeasible(files: dict[str, Path]
                                                                 ) -> None:
    env = load_ocean(files["cmems"], files["gebco"], origin=ocean.ORIGIN)
    island = FRAME.waypoint(0.0, 43.37, 7.33, 5.0)
    with pytest.raises(InfeasibleMission, match=r"waypoint 1 at .* is on land") as err:
        env.check_mission([Waypoint(0.0, 0.0, 0.0, 5.0), island.at(600.0)])
    assert err.value.limit == "land"
    with pytest.raises(InvalidInput, match=r"missing \(NaN or _FillValue\) cells .* "
                                           r"load_current_and_land"):
        load_current(files["cmems"], origin=ocean.ORIGIN)


def test_mission_outside_the_data_is_refused(files: dict[str, Path]) -> None:
    env = load_ocean(files["cmems"], origin=ocean.ORIGIN)
    far = FRAME.waypoint(1800.0, 43.40, 7.90, 5.0)
    with pytest.raises(InvalidInput, match=r"waypoint 1 .* lies outside the gridded "
                                           r"current's extent"):
        env.check_mission([Waypoint(0.0, 0.0, 0.0, 5.0), far])
    with pytest.raises(InvalidInput, match=r"t=90000 s lies outside the gridded current's "
                                           r"time axis 0..43200 s"):
        env.check_mission([Waypoint(0.0, 0.0, 0.0, 5.0), Waypoint(90000.0, 100, 0, 5)])


@pytest.mark.timeout(300)
def test_remus_mission_in_lat_lon_is_planned_and_verified(files: dict[str, Path]) -> None:
    env = load_ocean(files["cmems"], files["gebco"], origin=ocean.ORIGIN,
                     start="2026-03-01T02:00Z")
    remus = auvopt.load_vehicle("remus")
    wps = FRAME.waypoints([(0.0, 43.40, 7.30, 5.0), (1800.0, 43.41, 7.315, 5.0)])
    traj = auvopt.plan(remus, wps, environment=env, grid=30)
    assert str(traj.status) in ("optimal", "acceptable")
    assert verify(remus, traj, wps, environment=env).passed
    track = geo_track(FRAME, traj)
    assert track[-1, 1:3] == pytest.approx([43.41, 7.315], abs=1e-9)


def test_shallowest_level_holds_up_to_the_surface(files: dict[str, Path]) -> None:
    """CMEMS's first level is 0.494 m: a level at z = 0 with its values is added, so the
    field is smooth where a vehicle surfaces (the spline's clamp above 0.494 m was a kink
    on which IPOPT cycled to its iteration limit)."""
    cm, _ = load_current_and_land(files["cmems"], origin=ocean.ORIGIN)
    assert cm.z[0] == 0.0 and cm.z[1] == pytest.approx(0.494, abs=1e-6)
    np.testing.assert_array_equal(cm.u[:, :, 0], cm.u[:, :, 1])


@pytest.mark.timeout(300)
def test_eddy_mission_that_rides_the_surface_current_converges(files: dict[str, Path]) -> None:
    """Seeded mission 16: the energy optimum rises to the surface to ride the current;
    before the surface level it ended at Maximum_Iterations_Exceeded (SolverError)."""
    env = load_ocean(files["cmems"], origin=ocean.ORIGIN)
    remus = auvopt.load_vehicle("remus")
    wps = FRAME.waypoints(ocean.random_missions(30, 0)[16])
    traj = auvopt.plan(remus, wps, environment=env)
    assert str(traj.status) == "optimal" and traj.solver is not None
    assert traj.solver.iterations < 100
    assert min(w.z for w in traj.waypoints) < 1.0  # it surfaces
    assert verify(remus, traj, wps, environment=env).passed


def test_csv_and_json_carry_lat_lon_and_still_read_back() -> None:
    remus = auvopt.load_vehicle("remus")
    wps = FRAME.waypoints([(0.0, 43.40, 7.30, 5.0), (300.0, 43.401, 7.302, 5.0)])
    traj = auvopt.check_path(remus, wps)
    text = traj.to_csv(vehicle=remus, origin=FRAME)
    header = next(line for line in text.splitlines() if not line.startswith("#"))
    assert header.startswith("time [s],x [m],y [m],lat [deg],lon [deg],z [m]")
    assert '# origin: {"lat": 43.4, "lon": 7.3' in text
    last = text.splitlines()[-1].split(",")
    assert (float(last[3]), float(last[4])) == (pytest.approx(43.401, abs=1e-12),
                                                pytest.approx(7.302, abs=1e-12))
    back = auvopt.Trajectory.from_csv(io.StringIO(text))
    assert back.waypoints == traj.waypoints and back.energy == traj.energy
    doc = json.loads(traj.to_json(origin=FRAME))
    assert doc["geo_waypoints"][-1][1:3] == [pytest.approx(43.401, abs=1e-12),
                                             pytest.approx(7.302, abs=1e-12)]
    assert auvopt.Trajectory.from_json(json.dumps(doc)).waypoints == traj.waypoints
