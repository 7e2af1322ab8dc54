"""Land in the map exports (``docs/exports.md`` §4): GeoJSON ``kind: "land"`` polygons and a
KML ``land`` folder, where the floor ``h - min_altitude`` is shallower than
``LAND_CLEARANCE``; read back with ``geojson``, ``shapely`` and ``fastkml``."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import auvopt
from auvopt import GeoFrame, Trajectory, Waypoint
from auvopt.environment import Environment, FlatSeabed, GriddedSeabed
from auvopt.environment.environment import LAND_CLEARANCE
from auvopt.errors import MissingDependency
from auvopt.output import export
from auvopt.output.formats import land as land_module

pytest.importorskip("contourpy")
geometry = pytest.importorskip("shapely.geometry")
shapely = pytest.importorskip("shapely")

FRAME = GeoFrame(43.1, 7.4)
CENTRE = (500.0, 0.0)  # the island's centre [m]
OPEN_WATER = (500.0, 400.0)  # deep water north of it [m]
HALF_SIDE = 150.0  # the island's nodes reach 150 m from its centre; 200 m is deep
MIN_ALTITUDE = 2.0


def _seabed(land: Any, step: float = 50.0) -> GriddedSeabed:
    """Depth 40 m, and -5 m (land) where ``land(dx, dy)`` holds about the centre."""
    x = np.arange(-500.0, 1500.0 + step / 2, step)
    y = np.arange(-800.0, 800.0 + step / 2, step)
    gx, gy = np.meshgrid(x, y, indexing="ij")
    depth = np.where(land(gx - CENTRE[0], gy - CENTRE[1]), -5.0, 40.0)
    return GriddedSeabed(x, y, depth)


ISLAND = Environment(seabed=_seabed(lambda dx, dy: (abs(dx) <= HALF_SIDE)
                                    & (abs(dy) <= HALF_SIDE)), min_altitude=MIN_ALTITUDE)


@pytest.fixture(scope="module")
def traj() -> Trajectory:
    """A Remus plan from west to east of the island, routed round it."""
    remus = auvopt.load_vehicle("remus")
    return auvopt.plan(remus, [Waypoint(0.0, 0.0, 0.0, 5.0), Waypoint(1000.0, 1000.0, 0.0, 5.0)],
                       environment=ISLAND)


def _geo(x: float, y: float) -> Any:
    """The shapely Point ``(lon, lat)`` of a plane point."""
    lat, lon = FRAME.to_geo(x, y)
    return geometry.Point(float(lon), float(lat))


def _local(shape: Any) -> Any:
    """A shapely geometry of ``(lon, lat[, alt])`` in plane metres."""
    def to_xy(lonlat: np.ndarray) -> np.ndarray:
        return np.column_stack(FRAME.to_local(lonlat[:, 1], lonlat[:, 0]))
    return shapely.transform(shape, to_xy)


def _land_features(doc: dict[str, Any]) -> list[dict[str, Any]]:
    return [f for f in doc["features"] if f["properties"].get("kind") == "land"]


def _placemarks(feature: Any) -> Iterator[Any]:
    for child in getattr(feature, "features", None) or ():
        if type(child).__name__ == "Placemark":
            yield child
        yield from _placemarks(child)


def _kml_land(path: Path) -> list[Any]:
    """The Placemarks of the KML ``land`` folder, read by fastkml (schema-validated)."""
    fastkml = pytest.importorskip("fastkml")
    validator = pytest.importorskip("fastkml.validator")
    assert validator.validate(file_to_validate=path) is True
    doc = fastkml.KML.parse(path, strict=True, validate=True)
    folders = [f for f in doc.features[0].features if type(f).__name__ == "Folder"]
    land = [f for f in folders if f.name == "land"]
    return list(_placemarks(land[0])) if land else []


def test_geojson_land_is_the_island(traj: Trajectory) -> None:
    geojson = pytest.importorskip("geojson")
    text = export(traj, None, "geojson", origin=FRAME, environment=ISLAND)
    checked = geojson.loads(text)
    assert checked.is_valid and checked.errors() == []
    features = _land_features(json.loads(text))
    assert len(features) == 1
    assert features[0]["properties"] == {"name": "land", "kind": "land"}
    assert features[0]["geometry"]["type"] == "Polygon"
    land = geometry.shape(features[0]["geometry"])
    assert land.is_valid and len(land.interiors) == 0
    assert land.contains(_geo(*CENTRE))
    assert not land.contains(_geo(*OPEN_WATER))
    assert not land.contains(_geo(0.0, 0.0))
    # the coast (h = LAND_CLEARANCE + min_altitude) lies between the last land node and
    # the first deep one: 150 m to 200 m from the centre along each axis
    flat = _local(land)
    x0, y0, x1, y1 = flat.bounds
    for side in (CENTRE[0] - x0, x1 - CENTRE[0], CENTRE[1] - y0, y1 - CENTRE[1]):
        assert HALF_SIDE < side < HALF_SIDE + 50.0
    assert (2 * HALF_SIDE) ** 2 < flat.area < (2 * HALF_SIDE + 100.0) ** 2


def test_geojson_coast_is_the_floor_contour(traj: Trajectory) -> None:
    doc = json.loads(export(traj, None, "geojson", origin=FRAME, environment=ISLAND))
    ring = np.array(_land_features(doc)[0]["geometry"]["coordinates"][0])
    x, y = FRAME.to_local(ring[:, 1], ring[:, 0])
    floor = ISLAND.floor(np.column_stack([x, y]))
    # the contour is linear on ~7 m cells: off by 0.16 m of floor here, allowed 1 m
    np.testing.assert_allclose(floor, LAND_CLEARANCE, rtol=0, atol=1.0)
    assert np.allclose(ring[0], ring[-1], rtol=0, atol=0)  # a closed ring


def test_the_track_does_not_cross_the_land(traj: Trajectory) -> None:
    doc = json.loads(export(traj, None, "geojson", origin=FRAME, environment=ISLAND))
    land = _local(geometry.shape(_land_features(doc)[0]["geometry"]))
    path = geometry.LineString(traj.positions(np.linspace(traj.start_time, traj.end_time,
                                                          2000))[:, :2])
    assert path.intersects(land.buffer(50.0))  # it goes round close by
    # the plan may skim the surface where the floor is between 0 and LAND_CLEARANCE (the
    # polygon's edge): a band under a metre wide on this slope (0.46 m deep here)
    assert not path.intersects(land.buffer(-2.0))


def test_kml_land_folder_holds_the_island(traj: Trajectory, tmp_path: Path) -> None:
    path = tmp_path / "plan.kml"
    export(traj, path, "kml", origin=FRAME, environment=ISLAND)
    marks = _kml_land(path)
    assert len(marks) == 1
    land = geometry.shape(marks[0].geometry)
    assert land.geom_type == "Polygon" and land.is_valid
    assert land.contains(_geo(*CENTRE))
    assert not land.contains(_geo(*OPEN_WATER))
    doc = json.loads(export(traj, None, "geojson", origin=FRAME, environment=ISLAND))
    same = geometry.shape(_land_features(doc)[0]["geometry"])
    assert land.symmetric_difference(same).area < 1e-6 * same.area


def _round_trip() -> Trajectory:
    """A baseline round the island's box (cheap; the land only needs its extent)."""
    mission = [Waypoint(0.0, 0.0, -400.0, 0.0), Waypoint(800.0, 1000.0, -400.0, 0.0),
               Waypoint(1500.0, 1000.0, 400.0, 0.0)]
    return auvopt.check_path(auvopt.load_vehicle("remus"), mission)


def test_a_lake_is_a_hole_in_both_formats(tmp_path: Path) -> None:
    ring = Environment(seabed=_seabed(lambda dx, dy: (np.hypot(dx, dy) > 100.0)
                                      & (np.hypot(dx, dy) < 250.0), step=25.0),
                       min_altitude=MIN_ALTITUDE)
    traj = _round_trip()
    doc = json.loads(export(traj, None, "geojson", origin=FRAME, environment=ring))
    features = _land_features(doc)
    assert len(features) == 1 and features[0]["geometry"]["type"] == "Polygon"
    path = tmp_path / "ring.kml"
    export(traj, path, "kml", origin=FRAME, environment=ring)
    marks = _kml_land(path)
    assert len(marks) == 1
    for land in (geometry.shape(features[0]["geometry"]), geometry.shape(marks[0].geometry)):
        assert land.is_valid and len(land.interiors) == 1
        assert not land.contains(_geo(*CENTRE))  # the lake
        assert land.contains(_geo(CENTRE[0] + 175.0, CENTRE[1]))
        assert land.contains(_geo(CENTRE[0], CENTRE[1] - 175.0))
        assert not land.contains(_geo(*OPEN_WATER))
        # RFC 7946 §3.1.6: outer ring counterclockwise, holes clockwise
        assert land.exterior.is_ccw and not land.interiors[0].is_ccw


def test_two_islands_are_a_multipolygon() -> None:
    two = Environment(seabed=_seabed(lambda dx, dy: (abs(dy) <= 100.0)
                                     & (abs(abs(dx) - 250.0) <= 100.0)),
                      min_altitude=MIN_ALTITUDE)
    doc = json.loads(export(_round_trip(), None, "geojson", origin=FRAME, environment=two))
    (feature,) = _land_features(doc)
    assert feature["geometry"]["type"] == "MultiPolygon"
    land = geometry.shape(feature["geometry"])
    assert len(land.geoms) == 2
    assert land.contains(_geo(CENTRE[0] - 250.0, 0.0))
    assert land.contains(_geo(CENTRE[0] + 250.0, 0.0))
    assert not land.contains(_geo(*CENTRE))  # the strait between them


@pytest.mark.parametrize("env", [None, Environment(seabed=FlatSeabed(30.0)),
                                 Environment(seabed=FlatSeabed(2.6), min_altitude=2.0)],
                         ids=["none", "flat", "shallow-but-passable"])
def test_no_land_no_land_feature(env: Environment | None, tmp_path: Path) -> None:
    traj = _round_trip()
    doc = json.loads(export(traj, None, "geojson", origin=FRAME, environment=env))
    assert _land_features(doc) == []
    path = tmp_path / "plan.kml"
    export(traj, path, "kml", origin=FRAME, environment=env)
    assert _kml_land(path) == []
    assert "land" not in path.read_text()


def test_without_contourpy_land_is_left_out(monkeypatch: pytest.MonkeyPatch) -> None:
    def missing(module: str, needed_for: str, extra: str) -> Any:
        raise MissingDependency(f"{needed_for} needs {module}")
    monkeypatch.setattr(land_module, "import_optional", missing)
    traj = _round_trip()
    doc = json.loads(export(traj, None, "geojson", origin=FRAME, environment=ISLAND))
    assert _land_features(doc) == []
    assert len(doc["features"]) == 1 + len(traj.times)


def test_a_bad_environment_is_refused() -> None:
    with pytest.raises(auvopt.InvalidInput, match="environment must be"):
        export(_round_trip(), None, "geojson", origin=FRAME, environment="island")
