"""No-go zones: exact clearance geometry; the smooth constraint g >= 0 implies c >= 0."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auvopt.environment import Cylinder, Sphere, Zone

from .helpers import symbolic_clearance

RNG = np.random.default_rng(11)


def _directions(n: int) -> np.ndarray:
    d = RNG.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def _ring(zone: Zone, r: float, z: np.ndarray) -> np.ndarray:
    """Points at horizontal distance ``r`` from the zone's axis, depths ``z``."""
    phi = RNG.uniform(-math.pi, math.pi, z.size)
    return np.column_stack([zone.x + r * np.cos(phi), zone.y + r * np.sin(phi), z])


class TestSphere:
    S = Sphere(10.0, -20.0, 30.0, radius=8.0, margin=2.0, name="wreck")

    def test_clearance_geometry(self) -> None:
        c, big_r = np.array([10.0, -20.0, 30.0]), 10.0
        d = _directions(500)
        for scale, expected in ((1.0, 0.0), (0.5, -5.0), (0.0, -10.0), (1.5, 5.0), (4.0, 30.0)):
            np.testing.assert_allclose(self.S.clearance(c + scale * big_r * d), expected,
                                       rtol=0, atol=1e-12)
        assert self.S.contains(c + 0.99 * big_r * d).all()
        assert not self.S.contains(c + 1.01 * big_r * d).any()

    def test_symbolic_has_the_sign_of_the_clearance(self) -> None:
        pts = np.array([10.0, -20.0, 30.0]) + RNG.uniform(-30, 30, size=(2000, 3))
        c, g = self.S.clearance(pts), symbolic_clearance(self.S, pts)
        np.testing.assert_allclose(g, (c + 10.0) ** 2 - 100.0, rtol=1e-12, atol=1e-10)
        assert (np.sign(g) == np.sign(c)).all()

    def test_helpers(self) -> None:
        assert self.S.center_xy == (10.0, -20.0)
        assert self.S.outer_radius == 10.0
        assert self.S.label == "wreck"


class TestCylinder:
    def test_unbounded_clearance_is_horizontal_distance(self) -> None:
        cyl = Cylinder(5.0, 5.0, radius=3.0, margin=1.0)
        z = RNG.uniform(-100, 1000, 300)
        for r, expected in ((4.0, 0.0), (2.0, -2.0), (0.0, -4.0), (9.0, 5.0)):
            np.testing.assert_allclose(cyl.clearance(_ring(cyl, r, z)), expected,
                                       rtol=0, atol=1e-12)
        assert not cyl.bounded
        assert cyl.label == "Cylinder at (5, 5)"

    def test_depth_limited_caps(self) -> None:
        """R' = 4, top face at z_min - m = 9, bottom at z_max + m = 31."""
        cyl = Cylinder(0.0, 0.0, radius=3.0, z_min=10.0, z_max=30.0, margin=1.0, name="rig")
        n = 200
        r_in = RNG.uniform(0, 4, n)
        on_top = _ring(cyl, 0.0, np.full(n, 9.0)) + np.column_stack([r_in, 0 * r_in, 0 * r_in])
        np.testing.assert_allclose(cyl.clearance(on_top), 0.0, rtol=0, atol=1e-12)
        on_side = _ring(cyl, 4.0, RNG.uniform(9.0, 31.0, n))
        np.testing.assert_allclose(cyl.clearance(on_side), 0.0, rtol=0, atol=1e-12)
        above = _ring(cyl, 1.0, np.full(n, 5.0))   # 4 m above the top face, inside the radius
        np.testing.assert_allclose(cyl.clearance(above), 4.0, rtol=0, atol=1e-12)
        below = _ring(cyl, 1.0, np.full(n, 40.0))  # 9 m below the bottom face
        np.testing.assert_allclose(cyl.clearance(below), 9.0, rtol=0, atol=1e-12)
        beside = _ring(cyl, 6.0, np.full(n, 20.0))  # level with the cylinder, 2 m out
        np.testing.assert_allclose(cyl.clearance(beside), 2.0, rtol=0, atol=1e-12)
        corner = _ring(cyl, 7.0, np.full(n, 5.0))   # out 3 m and above 4 m: the larger gap
        np.testing.assert_allclose(cyl.clearance(corner), 4.0, rtol=0, atol=1e-12)
        inside = _ring(cyl, 2.0, np.full(n, 12.0))  # 2 m from the side, 3 m below the top
        np.testing.assert_allclose(cyl.clearance(inside), -2.0, rtol=0, atol=1e-12)
        assert cyl.contains(inside).all() and not cyl.contains(above).any()

    @pytest.mark.parametrize(("z_min", "z_max"), [(10.0, None), (None, 30.0)])
    def test_single_cap(self, z_min: float | None, z_max: float | None) -> None:
        cyl = Cylinder(0.0, 0.0, radius=4.0, z_min=z_min, z_max=z_max)
        far_side = 0.0 if z_min is None else 1000.0   # unbounded towards this depth
        np.testing.assert_allclose(cyl.clearance(_ring(cyl, 1.0, np.array([far_side]))), -3.0,
                                   atol=1e-12)
        open_side = 5.0 if z_min is not None else 35.0
        np.testing.assert_allclose(cyl.clearance(_ring(cyl, 1.0, np.array([open_side]))), 5.0,
                                   atol=1e-12)

    def test_conservatism_bound(self) -> None:
        """clearance >= R' log(n)/k implies g >= 0 (the log-sum-exp gives up at most that)."""
        cyl = Cylinder(0.0, 0.0, radius=3.0, z_min=10.0, z_max=30.0, margin=1.0)
        pts = RNG.uniform([-20, -20, -10], [20, 20, 50], size=(20000, 3))
        c, g = cyl.clearance(pts), symbolic_clearance(cyl, pts)
        assert (g[c >= 4.0 * math.log(3) / 20.0] >= 0).all()
        assert (c[g >= 0] >= 0).all()
        assert (g[c < 0] < 0).all()


ZONES = st.one_of(
    st.builds(Sphere, st.floats(-50, 50), st.floats(-50, 50), st.floats(0, 100),
              st.floats(0.1, 30), st.floats(0, 5)),
    st.builds(Cylinder, st.floats(-50, 50), st.floats(-50, 50), st.floats(0.1, 30),
              margin=st.floats(0, 5)),
    st.builds(lambda x, y, r, top, h, m, k: Cylinder(x, y, r, top, top + h, m, sharpness=k),
              st.floats(-50, 50), st.floats(-50, 50), st.floats(0.1, 30), st.floats(0, 100),
              st.floats(0, 50), st.floats(0, 5), st.floats(1, 200)),
    st.builds(lambda x, y, r, zc, top: Cylinder(x, y, r, z_min=zc if top else None,
                                                z_max=None if top else zc),
              st.floats(-50, 50), st.floats(-50, 50), st.floats(0.1, 30), st.floats(0, 100),
              st.booleans()),
)


@settings(max_examples=150, deadline=None)
@given(zone=ZONES, seed=st.integers(0, 2**32 - 1))
def test_smooth_constraint_implies_exact_clearance(zone: Zone, seed: int) -> None:
    """On random points around any zone: g(p) >= 0 => clearance(p) >= 0 (to 1e-12 rounding)."""
    rng = np.random.default_rng(seed)
    centre = np.array([zone.x, zone.y, getattr(zone, "z", 50.0)])
    pts = centre + rng.uniform(-2.5, 2.5, size=(400, 3)) * max(zone.outer_radius, 10.0)
    g, c = symbolic_clearance(zone, pts), zone.clearance(pts)
    assert (c[g >= 0] >= -1e-12).all()
