"""The water path round land and the proof that none exists (docs/environment.md §4.1)."""

from __future__ import annotations

import numpy as np
import pytest

from auvopt.environment import Environment, FlatSeabed, GriddedSeabed, Seamount
from auvopt.environment.water import crosses_land, land_proof, water_path


def _grid(island: tuple[float, float], lake: float = 0.0) -> Environment:
    """60 m of water on a 100 m grid, a block of land (10 m high, half sizes ``island``)
    at (2200, 0) m, optionally with a 40 m deep lake of half size ``lake`` inside."""
    x, y = np.arange(-1000.0, 5401.0, 100.0), np.arange(-2000.0, 2001.0, 100.0)
    gx, gy = np.meshgrid(x, y, indexing="ij")
    depth = np.full(gx.shape, 60.0)
    depth[(np.abs(gx - 2200.0) <= island[0]) & (np.abs(gy) <= island[1])] = -10.0
    if lake:
        depth[(np.abs(gx - 2200.0) <= lake) & (np.abs(gy) <= lake)] = 40.0
    return Environment(seabed=GriddedSeabed(x, y, depth), min_altitude=5.0)


def _dense(points: np.ndarray, step: float = 2.0) -> np.ndarray:
    """Points every ``step`` metres along a polyline."""
    out = [points[:1]]
    for a, b in zip(points, points[1:]):
        n = max(2, int(np.ceil(np.hypot(*(b - a)) / step)) + 1)
        out.append(a + np.linspace(0.0, 1.0, n)[1:, None] * (b - a))
    return np.vstack(out)


def test_water_path_round_an_island_keeps_the_floor_and_is_short() -> None:
    env = _grid((550.0, 400.0))
    a, b = np.array([0.0, 0.0, 10.0]), np.array([4400.0, 0.0, 10.0])
    assert crosses_land(env, a, b)
    path = water_path(env, a, b)
    assert path is not None
    np.testing.assert_array_equal(path.points[[0, -1]], [a[:2], b[:2]])
    # every point of it (not only the grid's) in water 10 m deep plus the margin
    assert np.min(env.floor(_dense(path.points))) >= 10.0 + 0.5
    assert len(path.points) <= 6  # string pulled: a few corners, not the grid's steps
    # no longer than the leg bent round the island's land nodes grown by two cells
    # (x 1.45..2.95 km, |y| <= 600 m), and longer than the straight leg
    crude = 2 * np.hypot(1450.0, 600.0) + 1500.0
    assert 4400.0 < path.length < crude
    assert path.length == pytest.approx(np.sum(np.hypot(*np.diff(path.points, axis=0).T)),
                                        rel=1e-12)


def test_water_path_round_a_seamount_island() -> None:
    env = Environment(seabed=Seamount(60.0, 80.0, 2200.0, 0.0, 500.0), min_altitude=5.0)
    a, b = np.array([0.0, 0.0, 10.0]), np.array([4400.0, 0.0, 10.0])
    assert crosses_land(env, a, b)
    path = water_path(env, a, b)
    assert path is not None
    assert np.min(env.floor(_dense(path.points))) >= 10.5
    # the floor is 10.5 m deep 385 m from the summit: the path round that circle is
    # 2 * (tangent + arc); the polyline is at most a few per cent longer
    r, half = 385.0, 2200.0
    tangent = np.sqrt(half**2 - r**2)
    circle = 2 * (tangent + r * (np.pi / 2 - np.arccos(r / half)))
    assert circle * (1 - 1e-3) < path.length < circle * 1.03


def test_no_water_path_into_a_lake_and_the_proof() -> None:
    env = _grid((800.0, 800.0), lake=300.0)
    a, b = np.array([0.0, 0.0, 10.0]), np.array([2200.0, 0.0, 10.0])
    assert water_path(env, a, b, max_nodes=20_000) is None
    proof = land_proof(env, [a[:2], b[:2]])
    assert proof is not None and proof.leg == 0
    assert proof.deepest < env.min_altitude
    assert "waypoint 1 lies in water enclosed" in proof.message


def test_no_proof_where_water_joins_the_waypoints() -> None:
    assert land_proof(_grid((550.0, 400.0)), [[0.0, 0.0], [4400.0, 0.0]]) is None
    # a lake whose ring is too thin for the convex-hull bound (3 nodes): no claim
    thin = _grid((400.0, 400.0), lake=200.0)
    assert land_proof(thin, [[0.0, 0.0], [2200.0, 0.0]]) is None
    # analytic seabeds give no proof
    env = Environment(seabed=Seamount(60.0, 80.0, 2200.0, 0.0, 500.0), min_altitude=5.0)
    assert land_proof(env, [[0.0, 0.0], [2200.0, 0.0]]) is None


def test_without_land_the_straight_leg_is_water() -> None:
    env = Environment(seabed=FlatSeabed(50.0))
    assert not crosses_land(env, [0.0, 0.0], [1000.0, 0.0])
    path = water_path(env, [0.0, 0.0, 5.0], [1000.0, 0.0, 5.0], max_nodes=10_000)
    assert path is not None
    assert path.length == pytest.approx(1000.0, rel=1e-12)
    assert len(path.points) == 2
