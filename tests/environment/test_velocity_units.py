"""The units of a current's velocity variables (docs/ocean_data.md §2): any speed is
converted to m/s, no units is m/s, anything else is refused naming the variable."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from auvopt import InvalidInput
from auvopt.cli.specs import parse_current
from auvopt.environment import GeoFrame, load_current, load_current_and_land, load_ocean
from auvopt.environment.cf import KNOT, speed_factor
from auvopt.scenarios import ocean

xr = pytest.importorskip("xarray")
pytest.importorskip("cf_xarray")

LAT = np.linspace(43.35, 43.45, 6)
LON = np.linspace(7.25, 7.35, 7)
DEPTH = np.array([0.494, 10.0, 50.0])
HOURS = np.array([0, 3])


def _cmems(path: Path, u: float, v: float, units: str | None, *, w: float | None = None,
           dtype: Any = np.float64) -> Path:
    """A CMEMS-shaped file: ``uo``, ``vo`` (and ``wo``) uniform, on ``(time, depth,
    latitude, longitude)`` in degrees, with ``units`` (None: no attribute)."""
    shape = (HOURS.size, DEPTH.size, LAT.size, LON.size)
    attrs = {} if units is None else {"units": units}
    dims = ("time", "depth", "latitude", "longitude")
    data = {"uo": (dims, np.full(shape, u, dtype=dtype),
                   {**attrs, "standard_name": "eastward_sea_water_velocity"}),
            "vo": (dims, np.full(shape, v, dtype=dtype),
                   {**attrs, "standard_name": "northward_sea_water_velocity"})}
    if w is not None:
        data["wo"] = (dims, np.full(shape, w, dtype=dtype), dict(attrs))
    xr.Dataset(data, coords={
        "time": ("time", ocean.START + HOURS.astype("timedelta64[h]"),
                 {"standard_name": "time", "axis": "T"}),
        "depth": ("depth", DEPTH, {"standard_name": "depth", "units": "m",
                                   "positive": "down", "axis": "Z"}),
        "latitude": ("latitude", LAT, {"standard_name": "latitude",
                                       "units": "degrees_north", "axis": "Y"}),
        "longitude": ("longitude", LON, {"standard_name": "longitude",
                                         "units": "degrees_east", "axis": "X"})},
        attrs={"Conventions": "CF-1.6"}).to_netcdf(path)
    return path


def _plane(path: Path, u: float, units: str | None, name: str = "u") -> Path:
    """A steady current ``name``, ``v`` on a plane grid in metres, u uniform, v = 0."""
    attrs = {} if units is None else {"units": units}
    shape = (3, 2, 2)
    xr.Dataset({name: (("z", "y", "x"), np.full(shape, u), attrs),
                "v": (("z", "y", "x"), np.zeros(shape), dict(attrs))},
               coords={"z": ("z", [0.0, 10.0, 50.0], {"units": "m", "positive": "down"}),
                       "y": [0.0, 100.0], "x": [0.0, 100.0]}).to_netcdf(path)
    return path


POINTS = np.array([[50.0, 50.0, 0.0], [10.0, 90.0, 30.0], [90.0, 10.0, 50.0]])


@pytest.mark.parametrize("units", ["cm s-1", "cm/s"])
def test_centimetres_per_second_are_converted(tmp_path: Path, units: str) -> None:
    current = load_current(_plane(tmp_path / "cm.nc", 20.0, units))
    np.testing.assert_allclose(current.u, 0.2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(current.velocity(POINTS), [[0.2, 0.0, 0.0]] * 3,
                               rtol=0, atol=1e-12)


def test_knots_are_converted_exactly(tmp_path: Path) -> None:
    current = load_current(_plane(tmp_path / "kt.nc", 2.0, "knots"))
    np.testing.assert_allclose(current.u, 2.0 * 1852.0 / 3600.0, rtol=0, atol=1e-12)
    assert KNOT == 1852.0 / 3600.0


def test_no_units_attribute_is_metres_per_second(tmp_path: Path) -> None:
    current = load_current(_plane(tmp_path / "none.nc", 0.3, None))
    np.testing.assert_allclose(current.u, 0.3, rtol=0, atol=1e-12)


@pytest.mark.parametrize(("units", "scale"), [
    ("cm s-1", 100.0), ("knots", 3600.0 / 1852.0), ("kt", 3600.0 / 1852.0),
    ("km h-1", 3.6), ("mm s-1", 1000.0), ("m/s", 1.0)])
def test_a_cmems_file_in_other_units_loads_as_its_twin_in_m_s(tmp_path: Path, units: str,
                                                              scale: float) -> None:
    """The same current written in ``units`` (values times ``scale``) and in m s-1, in
    degrees (projected and resampled onto the plane): equal fields to 1e-12 m/s."""
    pytest.importorskip("pyproj")
    frame = GeoFrame(*ocean.ORIGIN)
    u, v, w = 0.2, -0.1, 0.001
    ref = load_current(_cmems(tmp_path / "si.nc", u, v, "m s-1", w=w), origin=frame)
    other = load_current(_cmems(tmp_path / "other.nc", u * scale, v * scale, units,
                                w=w * scale), origin=frame)
    assert ref.w is not None and other.w is not None
    for mine, theirs in ((other.u, ref.u), (other.v, ref.v), (other.w, ref.w)):
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-12)
    assert float(np.max(np.hypot(other.u, other.v))) == pytest.approx(np.hypot(u, v),
                                                                      abs=1e-12)


def test_float32_centimetres_are_converted_in_double(tmp_path: Path) -> None:
    """20 cm/s stored as float32 (exact) is 0.2 m/s to 1e-12, not to float32's 1e-8."""
    path = _cmems(tmp_path / "f32.nc", 20.0, 0.0, "cm s-1", dtype=np.float32)
    pytest.importorskip("pyproj")
    current = load_current(path, origin=ocean.ORIGIN)
    assert float(np.max(np.abs(np.hypot(current.u, current.v) - 0.2))) <= 1e-12


@pytest.mark.parametrize("units", ["degC", "m", "1", "PSU", "ms-1", "kN", "m s-2"])
def test_units_that_are_not_a_speed_are_refused(tmp_path: Path, units: str) -> None:
    path = _plane(tmp_path / "bad.nc", 20.0, units, name="uo")
    message = (rf"bad\.nc: variable 'uo' has units {units!r}, not a speed "
               r"\(m s-1, cm s-1, knots, \.\.\.\)")
    with pytest.raises(InvalidInput, match=message):
        load_current(path)
    with pytest.raises(InvalidInput, match=message):
        load_current_and_land(path)
    with pytest.raises(InvalidInput, match=message):
        load_ocean(path)
    with pytest.raises(InvalidInput, match=rf"^--current .*{message}"):
        parse_current(str(path))


def test_degc_in_a_cmems_file_is_refused(tmp_path: Path) -> None:
    pytest.importorskip("pyproj")
    path = _cmems(tmp_path / "temp.nc", 14.0, 14.0, "degC")
    with pytest.raises(InvalidInput, match=r"temp\.nc: variable 'uo' has units 'degC', not a "
                                           r"speed \(m s-1, cm s-1, knots, \.\.\.\)$"):
        load_ocean(path, origin=ocean.ORIGIN)


def test_roms_velocity_in_cm_s_is_converted(tmp_path: Path) -> None:
    """ROMS output (``meter second-1``) rewritten in cm s-1 loads to the same field."""
    pytest.importorskip("pyproj")
    pytest.importorskip("scipy")
    path, cm = tmp_path / "roms.nc", tmp_path / "roms_cm.nc"
    ocean.write_roms(path, nxi=8, neta=7, levels=3, times=2)
    with xr.open_dataset(path) as ds:
        rewritten = ds.load()
    for name in ("u_eastward", "v_northward"):
        assert rewritten[name].attrs["units"] == "meter second-1"
        rewritten[name] = (rewritten[name].astype(np.float64) * 100.0).assign_attrs(
            {**rewritten[name].attrs, "units": "cm s-1"})
    rewritten.to_netcdf(cm)
    ref, _ = load_current_and_land(path, origin=ocean.ORIGIN)
    other, _ = load_current_and_land(cm, origin=ocean.ORIGIN)
    np.testing.assert_allclose(other.u, ref.u, rtol=0, atol=1e-12)
    np.testing.assert_allclose(other.v, ref.v, rtol=0, atol=1e-12)


@pytest.mark.parametrize(("units", "factor"), [
    ("m s-1", 1.0), ("m/s", 1.0), ("m.s-1", 1.0), ("m s^-1", 1.0), ("m s**-1", 1.0),
    ("m*s-1", 1.0), ("meter second-1", 1.0), ("meters/second", 1.0), ("Metres per second", 1.0),
    (" m  s-1 ", 1.0), ("cm s-1", 0.01), ("cm/s", 0.01), ("centimeter second-1", 0.01),
    ("mm s-1", 0.001), ("mm/s", 0.001), ("km h-1", 1000.0 / 3600.0), ("km/h", 1000.0 / 3600.0),
    ("km/hr", 1000.0 / 3600.0), ("m/min", 1.0 / 60.0), ("knots", KNOT), ("knot", KNOT),
    ("Knots", KNOT), ("kt", KNOT), ("kts", KNOT), ("kn", KNOT)])
def test_speed_factors(units: str, factor: float) -> None:
    got = speed_factor(units)
    assert got is not None and got == pytest.approx(factor, rel=1e-15)


@pytest.mark.parametrize("units", ["degC", "m", "1", "", "s-1", "ms-1", "Mm s-1", "kN", "KT",
                                   "m s-2", "m2 s-1", "m s", "furlong/fortnight", "Pa"])
def test_units_that_are_not_speeds_have_no_factor(units: str) -> None:
    assert speed_factor(units) is None
