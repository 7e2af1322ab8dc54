"""Analytic current fields: closed-form values, numeric == symbolic, differentiability."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auvopt.environment import (
    CurrentField,
    DepthProfileCurrent,
    DoubleGyre,
    GriddedCurrent,
    RankineVortex,
    ShearCurrent,
    UniformCurrent,
)

from .helpers import jacobian, symbolic_velocity

RNG = np.random.default_rng(20240607)


def _grid_field() -> GriddedCurrent:
    x, y, z, t = (np.linspace(0, 100, 6), np.linspace(-50, 50, 5), np.linspace(0, 40, 4),
                  np.linspace(0, 600, 3))
    shape = (6, 5, 4, 3)
    return GriddedCurrent(x, y, z, RNG.normal(size=shape), RNG.normal(size=shape),
                          0.01 * RNG.normal(size=shape), t)


FIELDS: list[CurrentField] = [
    UniformCurrent(0.3, -0.2, 0.01),
    ShearCurrent(0.1, -0.2, dudz=0.004, dvdz=-0.003, dudy=1e-3, dvdx=-2e-3),
    RankineVortex(20.0, -10.0, radius=15.0, max_speed=0.8),
    RankineVortex(0.0, 0.0, radius=5.0, max_speed=0.4, clockwise=True),
    DoubleGyre(),
    DoubleGyre(A=0.05, eps=0.1, omega=0.01, Lx=200.0, Ly=80.0),
    DepthProfileCurrent([0, 10, 30, 60, 100], [0.5, 0.4, 0.1, 0.0, -0.1], [0, 0.1, 0.2, 0, 0]),
    DepthProfileCurrent([0, 50, 100], [0.5, 0.4, 0.1], [0, 0.1, 0.2], [0.0, 0.001, 0.0]),
    GriddedCurrent(np.linspace(0, 100, 3), np.linspace(0, 10, 2), np.linspace(0, 5, 4),
                   RNG.normal(size=(3, 2, 4)), RNG.normal(size=(3, 2, 4))),
    _grid_field(),
]


@pytest.mark.parametrize("field", FIELDS, ids=lambda f: type(f).__name__)
def test_numeric_equals_symbolic(field: CurrentField) -> None:
    """``velocity`` and the casadi Function of ``symbolic`` agree to 1e-12 (also outside grids)."""
    pts = RNG.uniform([-150, -120, -20], [250, 120, 150], size=(300, 3))
    t = RNG.uniform(-100, 800, 300)
    np.testing.assert_allclose(field.velocity(pts, t), symbolic_velocity(field, pts, t),
                               rtol=0, atol=1e-12)


@pytest.mark.parametrize("field", FIELDS[:6], ids=lambda f: type(f).__name__)
def test_symbolic_jacobian_matches_finite_differences(field: CurrentField) -> None:
    """The casadi derivative of the analytic fields equals central differences to 1e-6."""
    jac = jacobian(field)
    for p in RNG.uniform([-30, -30, 0], [30, 30, 50], size=(20, 3)):
        if isinstance(field, RankineVortex) and abs(
                math.hypot(p[0] - field.x0, p[1] - field.y0) - field.radius) < 1e-3:
            continue  # the kink at r = R
        h = 1e-6
        fd = np.column_stack([(field.velocity([p + h * e], 1.0)
                               - field.velocity([p - h * e], 1.0))[0] / (2 * h)
                              for e in np.eye(3)])
        np.testing.assert_allclose(np.array(jac(p, 1.0)), fd, rtol=0, atol=1e-6)


def test_uniform_current_everywhere() -> None:
    c = UniformCurrent(0.3, -0.2)
    out = c.velocity(RNG.normal(size=(7, 3)) * 100, RNG.normal(size=7))
    np.testing.assert_array_equal(out, np.tile([0.3, -0.2, 0.0], (7, 1)))
    assert c.is_uniform and not c.time_dependent


def test_velocity_accepts_scalar_or_per_point_time() -> None:
    g = DoubleGyre()
    pts = RNG.uniform(0, 1, size=(5, 3))
    np.testing.assert_array_equal(g.velocity(pts, 2.0), g.velocity(pts, np.full(5, 2.0)))
    assert g.velocity(np.zeros((0, 3))).shape == (0, 3)


def test_linear_shear_values() -> None:
    s = ShearCurrent(0.1, -0.2, dudz=0.004, dvdz=-0.003, dudy=1e-3, dvdx=-2e-3)
    pts = np.array([[0.0, 0.0, 0.0], [10.0, 20.0, 50.0], [-30.0, 5.0, 7.5]])
    expected = np.array([
        [0.1, -0.2, 0.0],
        [0.1 + 0.004 * 50 + 1e-3 * 20, -0.2 - 0.003 * 50 - 2e-3 * 10, 0.0],
        [0.1 + 0.004 * 7.5 + 1e-3 * 5, -0.2 - 0.003 * 7.5 + 2e-3 * 30, 0.0],
    ])
    np.testing.assert_allclose(s.velocity(pts), expected, rtol=0, atol=1e-15)
    assert not s.is_uniform and not s.time_dependent


class TestRankineVortex:
    U, R, X0, Y0 = 0.8, 15.0, 20.0, -10.0

    def _polar(self, clockwise: bool, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Radial and tangential (counter-clockwise positive) components at radii ``r``."""
        v = RankineVortex(self.X0, self.Y0, self.R, self.U, clockwise=clockwise)
        phi = RNG.uniform(-math.pi, math.pi, r.size)
        er = np.column_stack([np.cos(phi), np.sin(phi)])
        pts = np.column_stack([self.X0 + r * er[:, 0], self.Y0 + r * er[:, 1],
                               RNG.uniform(0, 100, r.size)])
        c = v.velocity(pts, 0.0)
        np.testing.assert_array_equal(c[:, 2], 0.0)
        et = np.column_stack([-er[:, 1], er[:, 0]])
        return np.sum(c[:, :2] * er, axis=1), np.sum(c[:, :2] * et, axis=1)

    @pytest.mark.parametrize("clockwise", [False, True])
    def test_speed_profile_and_direction(self, clockwise: bool) -> None:
        sign = -1.0 if clockwise else 1.0
        r_in, r_out = RNG.uniform(0.01, self.R, 200), RNG.uniform(self.R, 20 * self.R, 200)
        radial, tangential = self._polar(clockwise, r_in)
        np.testing.assert_allclose(radial, 0.0, rtol=0, atol=1e-15)
        np.testing.assert_allclose(tangential, sign * self.U * r_in / self.R, rtol=1e-12)
        radial, tangential = self._polar(clockwise, r_out)
        np.testing.assert_allclose(radial, 0.0, rtol=0, atol=1e-15)
        np.testing.assert_allclose(tangential, sign * self.U * self.R / r_out, rtol=1e-12)

    def test_centre_and_core_edge(self) -> None:
        v = RankineVortex(self.X0, self.Y0, self.R, self.U)
        np.testing.assert_array_equal(v.velocity([[self.X0, self.Y0, 3.0]]), [[0.0, 0.0, 0.0]])
        np.testing.assert_allclose(v.velocity([[self.X0 + self.R, self.Y0, 0.0]]),
                                   [[0.0, self.U, 0.0]], rtol=0, atol=1e-15)
        # counter-clockwise: north of the centre the water flows west (-x)
        assert v.velocity([[self.X0, self.Y0 + 1.0, 0.0]])[0, 0] < 0


def _shadden(x: np.ndarray, y: np.ndarray, t: np.ndarray, A: float, eps: float,
             omega: float) -> np.ndarray:
    """Shadden, Lekien & Marsden (2005), eqs. on [0, 2] x [0, 1]: u = -pi A sin(pi f) cos(pi y),
    v = pi A cos(pi f) sin(pi y) df/dx, f = a x^2 + b x, a = eps sin(wt), b = 1 - 2 eps sin(wt)."""
    a = eps * np.sin(omega * t)
    b = 1 - 2 * a
    f = a * x**2 + b * x
    u = -math.pi * A * np.sin(math.pi * f) * np.cos(math.pi * y)
    v = math.pi * A * np.cos(math.pi * f) * np.sin(math.pi * y) * (2 * a * x + b)
    return np.column_stack([u, v, np.zeros_like(u)])


class TestDoubleGyre:
    def test_hand_values(self) -> None:
        g = DoubleGyre()  # A = 0.1, eps = 0.25, omega = 2 pi/10 on [0, 2] x [0, 1]
        # t = 0: f = x; at (0.5, 0.25): u = -0.1 pi sin(pi/2) cos(pi/4), v = 0
        np.testing.assert_allclose(g.velocity([[0.5, 0.25, 0.0]], 0.0),
                                   [[-0.1 * math.pi * math.sqrt(0.5), 0.0, 0.0]], atol=1e-15)
        # t = 2.5: a = 0.25, b = 0.5; at (1, 0.25): f = 0.75, df/dx = 1 -> u = v = -0.05 pi
        np.testing.assert_allclose(g.velocity([[1.0, 0.25, 7.0]], 2.5),
                                   [[-0.05 * math.pi, -0.05 * math.pi, 0.0]], atol=1e-15)

    def test_matches_shadden_formula(self) -> None:
        g = DoubleGyre(A=0.1, eps=0.25, omega=2 * math.pi / 10)
        pts = np.column_stack([RNG.uniform(0, 2, 500), RNG.uniform(0, 1, 500), np.zeros(500)])
        t = RNG.uniform(0, 20, 500)
        np.testing.assert_allclose(g.velocity(pts, t), _shadden(pts[:, 0], pts[:, 1], t, 0.1,
                                                                0.25, 2 * math.pi / 10),
                                   rtol=0, atol=1e-15)

    def test_domain_scaling(self) -> None:
        """On [0, Lx] x [0, Ly]: u(x, y) = u_S(2x/Lx, y/Ly), v = (2 Ly/Lx) v_S(2x/Lx, y/Ly)."""
        Lx, Ly = 3000.0, 1200.0
        g = DoubleGyre(A=0.2, eps=0.1, omega=1e-3, Lx=Lx, Ly=Ly)
        pts = np.column_stack([RNG.uniform(0, Lx, 300), RNG.uniform(0, Ly, 300), np.zeros(300)])
        t = RNG.uniform(0, 1e4, 300)
        ref = _shadden(2 * pts[:, 0] / Lx, pts[:, 1] / Ly, t, 0.2, 0.1, 1e-3)
        ref[:, 1] *= 2 * Ly / Lx
        np.testing.assert_allclose(g.velocity(pts, t), ref, rtol=0, atol=1e-15)

    @pytest.mark.parametrize("g", [DoubleGyre(), DoubleGyre(A=0.2, eps=0.1, omega=1e-3,
                                                            Lx=3000.0, Ly=1200.0)])
    def test_divergence_free(self, g: DoubleGyre) -> None:
        """``du/dx + dv/dy = 0`` by central differences (step 1e-5 Lx) to 1e-8 of the gradient
        scale ``pi A / Lx`` (truncation ~1e-10, rounding ~1e-11 of it)."""
        h = 1e-5 * g.Lx
        pts = np.column_stack([RNG.uniform(0, g.Lx, 200), RNG.uniform(0, g.Ly, 200),
                               np.zeros(200)])
        t = RNG.uniform(0, 30, 200)
        ex, ey = np.array([h, 0, 0]), np.array([0, h, 0])
        div = ((g.velocity(pts + ex, t)[:, 0] - g.velocity(pts - ex, t)[:, 0])
               + (g.velocity(pts + ey, t)[:, 1] - g.velocity(pts - ey, t)[:, 1])) / (2 * h)
        np.testing.assert_allclose(div, 0.0, rtol=0, atol=1e-8 * math.pi * g.A / g.Lx)

    def test_no_flow_through_boundary(self) -> None:
        g = DoubleGyre()
        s = RNG.uniform(0, 1, 50)
        t = RNG.uniform(0, 20, 50)
        walls_x = np.column_stack([np.where(s < 0.5, 0.0, 2.0), s, np.zeros(50)])
        walls_y = np.column_stack([2 * s, np.where(s < 0.5, 0.0, 1.0), np.zeros(50)])
        np.testing.assert_allclose(g.velocity(walls_x, t)[:, 0], 0.0, atol=1e-15)
        np.testing.assert_allclose(g.velocity(walls_y, t)[:, 1], 0.0, atol=1e-15)

    def test_time_dependence_flag(self) -> None:
        assert DoubleGyre().time_dependent
        assert not DoubleGyre(eps=0.0).time_dependent
