"""Gridded fields (B-spline interpolants): reproduce smooth fields, exact on cubics, clamped."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auvopt.environment import DepthProfileCurrent, GriddedCurrent, GriddedSeabed

from .helpers import hall_meyer, symbolic_depth

RNG = np.random.default_rng(7)
L, D, P = 1000.0, 100.0, 3600.0   # box [0, L]^2 x [0, D] [m], time [0, P] [s]
K = 2 * math.pi / L               # wavenumber [1/m]
OM = 2 * math.pi / P              # angular frequency [rad/s]


def smooth(x: np.ndarray, y: np.ndarray, z: np.ndarray, t: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Analytic current [m/s]: u = 0.5 sin(kx) cos(ky) e^(-z/200), v = 0.3 cos(kx) + 1e-3 z,
    w = 1e-3 sin(k(x+y)) cos(wt)."""
    u = 0.5 * np.sin(K * x) * np.cos(K * y) * np.exp(-z / 200)
    v = 0.3 * np.cos(K * x) + 1e-3 * z
    w = 1e-3 * np.sin(K * (x + y)) * np.cos(OM * t)
    return u, v, w


AXES = (np.linspace(0, L, 21), np.linspace(0, L, 21), np.linspace(0, D, 6), np.linspace(0, P, 7))
H = (L / 20, L / 20, D / 5, P / 6)
# Hall & Meyer bound 5/384 h^4 max|f''''| summed over the axes, per component
TOL = np.array([
    hall_meyer(H[0], 0.5 * K**4) + hall_meyer(H[1], 0.5 * K**4) + hall_meyer(H[2], 0.5 / 200**4),
    hall_meyer(H[0], 0.3 * K**4),
    hall_meyer(H[0], 1e-3 * K**4) + hall_meyer(H[1], 1e-3 * K**4) + hall_meyer(H[3], 1e-3 * OM**4),
])


def _current(with_time: bool = True) -> GriddedCurrent:
    axes = AXES if with_time else AXES[:3]
    grids = np.meshgrid(*axes, indexing="ij")
    u, v, w = smooth(*grids[:3], grids[3] if with_time else np.zeros_like(grids[0]))
    return GriddedCurrent(*axes[:3], u, v, w, axes[3] if with_time else None)


def _interior(n: int, lo: float = 0.1, hi: float = 0.9) -> tuple[np.ndarray, np.ndarray]:
    pts = np.column_stack([RNG.uniform(lo * L, hi * L, n), RNG.uniform(lo * L, hi * L, n),
                           RNG.uniform(lo * D, hi * D, n)])
    return pts, RNG.uniform(lo * P, hi * P, n)


def test_reproduces_smooth_field_in_interior() -> None:
    """Interior error below the Hall-Meyer cubic-spline bound (about 1.3e-4, 6e-5, 1.6e-5 m/s)."""
    c = _current()
    pts, t = _interior(3000)
    err = np.abs(c.velocity(pts, t) - np.column_stack(smooth(*pts.T, t))).max(axis=0)
    assert (err <= TOL).all(), (err, TOL)
    assert c.time_dependent


def test_interpolates_the_samples_at_the_nodes() -> None:
    c = _current(with_time=False)
    idx = RNG.integers(0, [21, 21, 6], size=(100, 3))
    pts = np.column_stack([AXES[i][idx[:, i]] for i in range(3)])
    expected = np.column_stack([c.u[tuple(idx.T)], c.v[tuple(idx.T)], c.w[tuple(idx.T)]])
    np.testing.assert_allclose(c.velocity(pts), expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("degree", [1, 2, 3])
def test_exact_on_polynomials_up_to_cubic(degree: int) -> None:
    """Cubic B-spline interpolation reproduces polynomials of degree <= 3 to rounding."""
    x, y, z = AXES[:3]

    def f(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
        return (x / L) ** degree - 2 * (y / L) ** degree * (z / D) + 0.1

    grid = np.meshgrid(x, y, z, indexing="ij")
    c = GriddedCurrent(x, y, z, f(*grid), -f(*grid))
    pts, _ = _interior(500, 0.0, 1.0)
    out = c.velocity(pts)
    np.testing.assert_allclose(out[:, 0], f(*pts.T), rtol=0, atol=1e-10)
    np.testing.assert_allclose(out[:, 1], -f(*pts.T), rtol=0, atol=1e-10)
    np.testing.assert_array_equal(out[:, 2], 0.0)  # w omitted


def test_clamped_outside_the_box() -> None:
    """Outside the grid box (and time range) each coordinate is clamped to the box."""
    c = _current()
    pts, t = _interior(200, -1.0, 2.0)
    t = RNG.uniform(-P, 2 * P, 200)
    clamped = np.clip(pts, [0, 0, 0], [L, L, D])
    np.testing.assert_array_equal(c.velocity(pts, t), c.velocity(clamped, np.clip(t, 0, P)))
    corner = c.velocity([[L, L, D]], P)
    np.testing.assert_allclose(corner, np.column_stack(smooth(L, L, D, P)), atol=1e-12)


def test_coarse_axes_lower_the_degree() -> None:
    """Axes of 2 and 3 points use degree 1 and 2: linear data along them stays exact."""
    x, y, z = np.array([0.0, 10.0]), np.array([0.0, 5.0, 20.0]), np.linspace(0, 3, 4)
    grid = np.meshgrid(x, y, z, indexing="ij")
    c = GriddedCurrent(x, y, z, grid[0] + 2 * grid[1], grid[1] ** 2)
    pts = np.column_stack([RNG.uniform(0, 10, 50), RNG.uniform(0, 20, 50), RNG.uniform(0, 3, 50)])
    out = c.velocity(pts)
    np.testing.assert_allclose(out[:, 0], pts[:, 0] + 2 * pts[:, 1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out[:, 1], pts[:, 1] ** 2, rtol=0, atol=1e-10)


class TestDepthProfile:
    Z = np.linspace(0.0, 200.0, 11)

    @staticmethod
    def profile(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return 0.4 * np.cos(math.pi * z / 400), 0.1 * np.sin(math.pi * z / 400)

    def test_reproduces_profile_and_is_uniform_horizontally(self) -> None:
        """Error below the Hall-Meyer bound 5/384 h^4 0.4 (pi/400)^4 = 3.1e-6 m/s (h = 20 m)."""
        c = DepthProfileCurrent(self.Z, *self.profile(self.Z))
        z = RNG.uniform(20, 180, 500)
        pts = np.column_stack([RNG.uniform(-1e4, 1e4, 500), RNG.uniform(-1e4, 1e4, 500), z])
        out = c.velocity(pts, RNG.uniform(0, 1e5, 500))
        tol = hall_meyer(20.0, 0.4 * (math.pi / 400) ** 4)
        u, v = self.profile(z)
        assert np.abs(out[:, 0] - u).max() <= tol
        assert np.abs(out[:, 1] - v).max() <= tol
        np.testing.assert_array_equal(out[:, 2], 0.0)
        assert not c.time_dependent

    def test_constant_beyond_the_ends(self) -> None:
        c = DepthProfileCurrent(self.Z, *self.profile(self.Z), w=np.linspace(0, 1e-3, 11))
        above = c.velocity([[0, 0, -50.0], [3, 4, 0.0]])
        below = c.velocity([[0, 0, 1e4], [3, 4, 200.0]])
        np.testing.assert_array_equal(above[0], above[1])
        np.testing.assert_array_equal(below[0], below[1])
        np.testing.assert_allclose(above[0], [0.4, 0.0, 0.0], atol=1e-14)
        np.testing.assert_allclose(below[0], [0.0, 0.1, 1e-3],
                                   atol=1e-14)


class TestGriddedSeabed:
    X, Y = np.linspace(-500, 500, 26), np.linspace(0, 800, 17)

    @staticmethod
    def bathymetry(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """h = 80 + 20 sin(2 pi x/1000) cos(2 pi y/1600) [m]."""
        return 80 + 20 * np.sin(2 * math.pi * x / 1000) * np.cos(2 * math.pi * y / 1600)

    def seabed(self) -> GriddedSeabed:
        return GriddedSeabed(self.X, self.Y, self.bathymetry(*np.meshgrid(self.X, self.Y,
                                                                          indexing="ij")))

    def test_reproduces_bathymetry(self) -> None:
        """Interior error below 5/384 20 (h_x^4 k_x^4 + h_y^4 k_y^4) = 1.8e-3 m."""
        s = self.seabed()
        xy = np.column_stack([RNG.uniform(-400, 400, 2000), RNG.uniform(80, 720, 2000)])
        tol = (hall_meyer(40.0, 20 * (2 * math.pi / 1000) ** 4)
               + hall_meyer(50.0, 20 * (2 * math.pi / 1600) ** 4))
        assert np.abs(s.depth(xy) - self.bathymetry(*xy.T)).max() <= tol

    def test_numeric_equals_symbolic_and_clamps(self) -> None:
        s = self.seabed()
        xy = np.column_stack([RNG.uniform(-900, 900, 300), RNG.uniform(-300, 1200, 300)])
        np.testing.assert_allclose(s.depth(xy), symbolic_depth(s, xy), rtol=0, atol=1e-12)
        np.testing.assert_array_equal(s.depth(xy), s.depth(np.clip(xy, [-500, 0], [500, 800])))


def test_same_spline_as_casadi_interpolant() -> None:
    """The separable fit gives casadi.interpolant's not-a-knot B-spline (to its lsqr residual)."""
    import casadi as ca

    axes = (np.sort(RNG.uniform(0, 50, 6)), np.sort(RNG.uniform(0, 20, 5)), np.linspace(0, 9, 4))
    u, v = RNG.normal(size=(6, 5, 4)), RNG.normal(size=(6, 5, 4))
    ref = ca.interpolant("ref", "bspline", [a.tolist() for a in axes],
                         np.stack([u.ravel(order="F"), v.ravel(order="F")], 1).ravel().tolist())
    pts = np.column_stack([RNG.uniform(a[0], a[-1], 300) for a in axes])
    out = GriddedCurrent(*axes, u, v).velocity(pts)
    np.testing.assert_allclose(out[:, :2], np.array(ref(pts.T)).T, rtol=0, atol=1e-9)


def test_gridded_symbolic_is_differentiable() -> None:
    """d c / d p of the casadi call node matches central differences of velocity (1e-9)."""
    from .helpers import jacobian

    c = _current(with_time=False)
    jac = jacobian(c)
    h = 1e-3
    for p in _interior(20)[0]:
        fd = np.column_stack([(c.velocity([p + h * e]) - c.velocity([p - h * e]))[0] / (2 * h)
                              for e in np.eye(3)])
        np.testing.assert_allclose(np.array(jac(p, 0.0)), fd, rtol=0, atol=1e-9)


def test_non_uniform_4d_grid_interpolates_its_nodes() -> None:
    """Irregular axes in (x, y, z, t): the samples are reproduced to 1e-12 at every node.

    (``casadi.interpolant``'s iterative fit misses them by ~0.3 here, for N(0, 1) data.)
    """
    shape = (8, 7, 5, 4)
    axes = [np.sort(RNG.uniform(0, 10, n)) for n in shape]
    u, v, w = (RNG.normal(size=shape) for _ in range(3))
    c = GriddedCurrent(*axes[:3], u, v, w, axes[3])
    idx = RNG.integers(0, shape, size=(300, 4))
    q = np.column_stack([axes[i][idx[:, i]] for i in range(4)])
    expected = np.column_stack([a[tuple(idx.T)] for a in (u, v, w)])
    np.testing.assert_allclose(c.velocity(q[:, :3], q[:, 3]), expected, rtol=0, atol=1e-12)
