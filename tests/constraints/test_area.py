"""The operating area: exact signed distance to a convex polygon, the symbolic edge rows,
the depth band, refused polygons and a lat/lon polygon through a GeoFrame."""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np
import pytest

from auvopt import InvalidInput
from auvopt.constraints import Constraint, OperatingArea, clearance_matrix

RNG = np.random.default_rng(3)

SQUARE = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)]
#: a convex pentagon, clockwise
PENTAGON = [(0.0, 0.0), (-20.0, 60.0), (40.0, 110.0), (110.0, 70.0), (90.0, -10.0)]


def symbolic_values(c: Constraint, p: np.ndarray) -> np.ndarray:
    """``c.symbolic`` evaluated by a CasADi Function at points ``(n, 3)`` (time 0)."""
    ps, ts = ca.SX.sym("p", 3), ca.SX.sym("t")
    f = ca.Function("g", [ps, ts], [ca.vec(c.symbolic(ps, ts))])
    return np.array([np.asarray(f(pi, 0.0)).ravel() for pi in p])


def test_square_clearance_in_closed_form() -> None:
    area = OperatingArea(SQUARE, min_depth=5.0, max_depth=50.0)
    p = np.array([[50, 50, 10], [10, 30, 10], [150, 50, 4], [130, 140, 60], [100, 20, 5]],
                 dtype=float)
    clear = area.clearance(p, np.zeros(5))
    assert clear.shape == (5, 3)
    np.testing.assert_allclose(clear[:, 0], [50, 10, -50, -50, 0], atol=1e-12)
    np.testing.assert_allclose(clear[:, 1], [5, 5, -1, 55, 0])
    np.testing.assert_allclose(clear[:, 2], [40, 40, 46, -10, 45])
    assert area.tolerance == pytest.approx(1e-4)
    assert clearance_matrix(area, p, np.zeros(5)).shape == (5, 3)


def test_no_floor_gives_two_columns_and_rows() -> None:
    area = OperatingArea(SQUARE)
    p = np.array([[50.0, 50.0, 1e4]])
    assert area.clearance(p, np.zeros(1)).shape == (1, 2)
    assert symbolic_values(area, p).shape == (1, 5)  # 4 edges, z - z_min


@pytest.mark.parametrize("polygon", [SQUARE, SQUARE[::-1], PENTAGON, PENTAGON[::-1],
                                     [*PENTAGON, PENTAGON[0]]])
def test_symbolic_agrees_with_clearance(polygon: list[tuple[float, float]]) -> None:
    area = OperatingArea(polygon, min_depth=2.0, max_depth=80.0)
    m = len(area.vertices)
    p = np.column_stack([RNG.uniform(-60, 160, 2000), RNG.uniform(-60, 160, 2000),
                         RNG.uniform(-10, 100, 2000)])
    g = symbolic_values(area, p)
    clear = area.clearance(p, np.zeros(len(p)))
    assert g.shape == (len(p), m + 2)
    edges = g[:, :m].min(axis=1)
    inside = clear[:, 0] > 0
    assert 200 < inside.sum() < 1900
    # the sign of the horizontal part agrees everywhere
    assert np.array_equal(edges > 0, inside)
    # inside, the nearest edge line is the nearest boundary point
    np.testing.assert_allclose(edges[inside], clear[inside, 0], rtol=1e-12, atol=1e-9)
    # outside, the edge lines are never farther than the boundary
    assert np.all(-edges[~inside] <= -clear[~inside, 0] + 1e-9)
    np.testing.assert_allclose(g[:, m:], clear[:, 1:], atol=1e-12)
    assert np.array_equal(area.contains(p), np.all(clear >= 0, axis=1))


def test_exact_distance_outside_a_corner() -> None:
    area = OperatingArea(PENTAGON)
    corner = np.array(PENTAGON[2])
    # beyond the vertex, within the cone of its two outward normals: the distance is to it
    away = np.array([0.3, 1.0]) / np.hypot(0.3, 1.0)
    q = corner + 7.0 * away
    assert area.horizontal_clearance(q[None])[0] == pytest.approx(-7.0, rel=1e-12)


def test_vertices_outline_and_key() -> None:
    area = OperatingArea([*SQUARE, SQUARE[0]], max_depth=30.0)
    np.testing.assert_array_equal(area.vertices, SQUARE)
    (ring,) = area.outline()
    assert ring.shape == (5, 2)
    np.testing.assert_array_equal(ring[0], ring[-1])
    assert area.key == OperatingArea(SQUARE, max_depth=30.0).key
    assert area.key != OperatingArea(SQUARE, max_depth=31.0).key
    assert area.area == pytest.approx(1e4)


def test_contains_two_and_three_columns() -> None:
    area = OperatingArea(SQUARE, min_depth=0.0, max_depth=10.0)
    np.testing.assert_array_equal(area.contains(np.array([[50, 50], [100, 50], [101, 50]])),
                                  [True, True, False])
    np.testing.assert_array_equal(area.contains(np.array([[50, 50, 5], [50, 50, 11]])),
                                  [True, False])
    with pytest.raises(InvalidInput, match=r"points must have shape \(n, 2\) or \(n, 3\)"):
        area.contains(np.zeros(3))


def test_straight_vertex_is_accepted() -> None:
    area = OperatingArea([(0, 0), (50, 0), (100, 0), (100, 100), (0, 100)])
    assert area.contains(np.array([[50.0, 1.0]]))[0]


@pytest.mark.parametrize(("polygon", "match"), [
    ([(0, 0), (100, 0), (50, 20), (100, 100), (0, 100)],
     r"polygon must be convex: vertex 2 at \(50, 20\) is reflex"),
    ([(0, 0), (100, 0), (100, 100), (0, 100), (50, 50)],
     r"polygon must be convex: vertex 4 at \(50, 50\) is reflex"),
    ([(0, 0), (100, 0), (100, 100), (100, 0), (0, 100)], r"vertices 1 and 3 coincide"),
    ([(0, 0), (100, 0), (100, 0), (0, 100)], r"vertices 1 and 2 coincide at \(100, 0\)"),
    ([(0, 0), (50, 0), (100, 0)], r"polygon has zero area"),
    ([(0, 0), (100, 0)], r"polygon needs >= 3 distinct vertices, got 2"),
    ([(0, 0), (100, 0), (0, 0)], r"polygon needs >= 3 distinct vertices, got 2"),
    ([(0, 0), (100, 0), (math.nan, 5)], r"polygon\[2\] must be finite"),
    ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], r"sequence of \(x, y\) vertices \[m\], got shape"),
    ("square", r"polygon must be a sequence of \(x, y\) vertices"),
])
def test_bad_polygons(polygon: Any, match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        OperatingArea(polygon)


def test_star_is_refused() -> None:
    star = [(math.cos(a), math.sin(a)) for a in np.arange(5) * 4 * math.pi / 5]
    with pytest.raises(InvalidInput, match=r"must be convex: it winds 2 times"):
        OperatingArea(star)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"min_depth": -1.0}, r"min_depth must be >= 0 m \(depth, positive down\), got -1"),
    ({"min_depth": 10.0, "max_depth": 10.0}, r"max_depth must be > min_depth = 10 m, got 10"),
    ({"max_depth": math.nan}, r"max_depth must be > min_depth = 0 m, got nan"),
    ({"max_depth": "deep"}, r"max_depth must be a real number or inf"),
    ({"min_depth": math.inf}, r"min_depth must be finite"),
    ({"name": None}, r"OperatingArea.name must be a str"),
])
def test_bad_depths(kwargs: dict[str, Any], match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        OperatingArea(SQUARE, **kwargs)


def test_lat_lon_polygon_through_a_geoframe() -> None:
    pytest.importorskip("pyproj")
    from auvopt import GeoFrame

    frame = GeoFrame(43.4, 7.3)
    corners = [(43.39, 7.29), (43.39, 7.31), (43.41, 7.31), (43.41, 7.29)]
    area = OperatingArea(corners, max_depth=200.0, frame=frame)
    x, y = frame.to_local([c[0] for c in corners], [c[1] for c in corners])
    np.testing.assert_allclose(area.vertices, np.column_stack([x, y]))
    # about 1.6 km east-west by 2.2 km north-south, the origin inside
    assert 1500 < x[1] - x[0] < 1700 and 2200 < y[2] - y[1] < 2300
    assert area.contains(np.array([[0.0, 0.0, 50.0]]))[0]
    ox, oy = frame.to_local(43.42, 7.30)
    assert not area.contains(np.array([[float(ox), float(oy)]]))[0]
    with pytest.raises(InvalidInput, match=r"latitudes must be finite and within"):
        OperatingArea([(95.0, 7.29), (43.39, 7.31), (43.41, 7.31)], frame=frame)
