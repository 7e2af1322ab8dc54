"""Acoustic constraints: Thorp's loss in closed form, the link budget's range, and the
symbolic form against the exact clearance (fixed, trajectory and callable nodes)."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np
import pytest

from auvopt import InvalidInput, Waypoint
from auvopt.constraints import (
    AcousticLink,
    AcousticRange,
    Constraint,
    clearance_matrix,
    thorp_absorption,
    transmission_loss,
)
from auvopt.trajectory import Status, Trajectory

RNG = np.random.default_rng(7)


def symbolic_values(c: Constraint, p: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``c.symbolic`` evaluated by a CasADi Function at points ``(n, 3)``, times ``(n,)``."""
    ps, ts = ca.SX.sym("p", 3), ca.SX.sym("t")
    with warnings.catch_warnings():  # casadi's notice on numpy functions of SX values
        warnings.simplefilter("ignore", FutureWarning)
        expr = ca.vec(ca.SX(c.symbolic(ps, ts)))
    f = ca.Function("g", [ps, ts], [expr])
    return np.array([np.asarray(f(pi, ti)).ravel() for pi, ti in zip(p, t)])


def straight_track() -> Trajectory:
    """A node going from (0, 0, 0) at t = 0 to (100, 0, 0) at t = 100 s, 1 m/s."""
    return Trajectory(waypoints=[Waypoint(0, 0, 0, 0), Waypoint(100, 100, 0, 0)],
                      actions=["go straight", "stop"], energy=0.0, status=Status.BASELINE,
                      vehicle="ship", planner="baseline",
                      attitude_knots=np.array([[0.0, 0.0, 0.0]]))


def circling(t: Any) -> tuple[Any, Any, float]:
    """A node on a 10 m circle at 5 m depth, one turn per 200 pi s."""
    return (10 * np.cos(t / 100), 10 * np.sin(t / 100), 5.0)


# ----------------------------------------------------------------------------------------
# Thorp


def thorp_reference(f_khz: float) -> float:
    """ns-3's UanPropModelThorp::GetAttenDbKm (ns-3.44), transcribed."""
    fsq = f_khz * f_khz
    if f_khz >= 0.4:
        return 0.11 * fsq / (1 + fsq) + 44 * fsq / (4100 + fsq) + 2.75e-4 * fsq + 0.003
    return 0.002 + 0.11 * (fsq / (1 + fsq)) + 0.011 * fsq


@pytest.mark.parametrize("f_hz", [50.0, 399.0, 400.0, 1e3, 12e3, 25e3, 100e3])
def test_thorp_absorption_matches_ns3_formula(f_hz: float) -> None:
    assert thorp_absorption(f_hz) == pytest.approx(thorp_reference(f_hz / 1e3), rel=1e-15)


def test_thorp_absorption_arrays() -> None:
    f = np.array([[100.0, 25e3], [1e3, 50e3]])
    out = thorp_absorption(f)
    assert isinstance(out, np.ndarray) and out.shape == (2, 2)
    np.testing.assert_allclose(out, [[thorp_reference(x / 1e3) for x in row] for row in f],
                               rtol=1e-15)
    assert isinstance(thorp_absorption(25e3), float)


def test_transmission_loss_at_1km_25khz() -> None:
    tl = transmission_loss(1000.0, 25e3)
    assert isinstance(tl, float)
    assert tl == pytest.approx(51.1048, abs=1e-4)
    # 1.5 * 30 dB of spreading plus one kilometre of absorption
    assert tl == pytest.approx(45.0 + thorp_absorption(25e3), rel=1e-15)


def test_transmission_loss_shape_and_zero_range() -> None:
    r = np.array([0.0, 1.0, 10.0, 1000.0])
    tl = transmission_loss(r, 25e3, spreading=2.0)
    alpha = thorp_absorption(25e3)
    np.testing.assert_allclose(tl, [0.0, alpha / 1000, 20 + alpha / 100, 60 + alpha],
                               rtol=1e-14)
    both = transmission_loss(np.array([[1000.0], [2000.0]]), np.array([10e3, 20e3]))
    assert both.shape == (2, 2)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"r": -1.0, "frequency_hz": 25e3}, r"r must be >= 0 m, got -1"),
    ({"r": math.nan, "frequency_hz": 25e3}, r"r must be finite"),
    ({"r": 10.0, "frequency_hz": 0.0}, r"frequency_hz must be > 0 Hz, got 0"),
    ({"r": 10.0, "frequency_hz": "x"}, r"frequency_hz must be a real number"),
    ({"r": 10.0, "frequency_hz": 25e3, "spreading": -1.0}, r"spreading must be >= 0"),
])
def test_transmission_loss_bad_input(kwargs: dict[str, Any], match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        transmission_loss(**kwargs)


# ----------------------------------------------------------------------------------------
# the link budget's range


def test_link_range_closes_at_1km() -> None:
    budget = transmission_loss(1000.0, 25e3)
    link = AcousticLink((0, 0, 0), 25e3, source_level=170.0, noise_level=170.0 - 10.0 - budget,
                        min_snr=10.0)
    assert link.max_range == pytest.approx(1000.0, rel=1e-9)
    assert link.tolerance == 1e-6


@pytest.mark.parametrize(("f_hz", "k", "budget"), [
    (25e3, 1.5, 80.0), (10e3, 2.0, 110.0), (1e3, 1.0, 60.0), (60e3, 1.5, 95.0),
])
def test_link_range_is_the_lambert_w_root(f_hz: float, k: float, budget: float) -> None:
    """``k 10 log10 r + a r = B`` has the root ``r = c/a W(a/c 10^(B/(10 k)))``,
    ``c = 10 k / ln 10``, ``a = alpha / 1000`` [dB/m]."""
    special = pytest.importorskip("scipy.special")
    a = thorp_absorption(f_hz) / 1000.0
    c = 10.0 * k / math.log(10.0)
    expected = c / a * float(special.lambertw(a / c * 10.0 ** (budget / (10.0 * k))).real)
    link = AcousticLink((0, 0, 0), f_hz, 150.0, 150.0 - budget - 12.0, 12.0, spreading=k)
    assert link.max_range == pytest.approx(expected, rel=1e-9)
    assert transmission_loss(link.max_range, f_hz, k) == pytest.approx(budget, abs=1e-9)


def test_link_clearance_is_the_margin_in_db() -> None:
    link = AcousticLink((0, 0, 10), 25e3, source_level=180.0, noise_level=70.0, min_snr=10.0)
    r = np.array([0.0, 1.0, 500.0, link.max_range, 2 * link.max_range])
    p = np.column_stack([r, np.zeros(5), np.full(5, 10.0)])
    margin = link.clearance(p, np.zeros(5))
    assert margin[0] == math.inf
    np.testing.assert_allclose(margin[1:4], 100.0 - transmission_loss(r[1:4], 25e3),
                               rtol=1e-13)
    assert abs(margin[3]) < 1e-9
    assert margin[4] < 0
    assert np.all(np.diff(margin[1:]) < 0)


def test_link_budget_that_does_not_close() -> None:
    with pytest.raises(InvalidInput, match=r"link budget .* does not close at 1 m"):
        AcousticLink((0, 0, 0), 25e3, source_level=100.0, noise_level=95.0, min_snr=5.0)
    with pytest.raises(InvalidInput, match=r"frequency must be > 0 Hz, got -5"):
        AcousticLink((0, 0, 0), -5.0, 180.0, 60.0, 10.0)
    with pytest.raises(InvalidInput, match=r"source_level must be finite"):
        AcousticLink((0, 0, 0), 25e3, math.inf, 60.0, 10.0)


def test_link_symbolic_is_the_range_constraint() -> None:
    link = AcousticLink((5, -3, 20), 12e3, 175.0, 65.0, 15.0)
    p = RNG.uniform(-2 * link.max_range, 2 * link.max_range, (300, 3))
    t = np.zeros(300)
    g = symbolic_values(link, p, t)[:, 0]
    d = np.linalg.norm(p - [5, -3, 20], axis=1)
    np.testing.assert_allclose(g, 1 - d**2 / link.max_range**2, rtol=1e-12, atol=1e-12)
    assert np.array_equal(g >= 0, link.clearance(p, t) >= 0)


def test_link_key_is_content() -> None:
    a = AcousticLink((0, 0, 0), 25e3, 180.0, 60.0, 10.0)
    b = AcousticLink((0, 0, 0), 25e3, 180.0, 60.0, 10.0)
    c = AcousticLink((0, 0, 0), 25e3, 180.0, 60.0, 11.0)
    assert a.key == b.key != c.key
    assert a.key != AcousticRange((0, 0, 0), a.max_range).key


# ----------------------------------------------------------------------------------------
# the range constraint


def test_range_symbolic_and_clearance_agree_for_a_fixed_node() -> None:
    c = AcousticRange((100.0, -50.0, 30.0), 400.0)
    p = np.array([100.0, -50.0, 30.0]) + RNG.uniform(-800, 800, (500, 3))
    t = RNG.uniform(0, 1000, 500)
    g = symbolic_values(c, p, t)[:, 0]
    clear = c.clearance(p, t)
    assert clear.shape == (500,)
    d = np.linalg.norm(p - [100, -50, 30], axis=1)
    np.testing.assert_allclose(clear, 400 - d, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(g, 1 - (d / 400) ** 2, rtol=1e-12, atol=1e-12)
    assert np.array_equal(g >= 0, clear >= 0)
    assert c.tolerance == pytest.approx(4e-4)
    assert clearance_matrix(c, p, t).shape == (500, 1)


def test_range_window() -> None:
    c = AcousticRange((0, 0, 0), 10.0, during=(100.0, 200.0))
    assert c.breakpoints == (100.0, 200.0)
    assert AcousticRange((0, 0, 0), 10.0).breakpoints == ()
    p = np.tile([50.0, 0.0, 0.0], (5, 1))
    t = np.array([99.0, 100.0, 150.0, 200.0, 201.0])
    clear = c.clearance(p, t)
    assert clear[0] == clear[-1] == math.inf
    np.testing.assert_allclose(clear[1:4], -40.0)
    g = symbolic_values(c, p, t)[:, 0]
    np.testing.assert_allclose(g, [1.0, -24.0, -24.0, -24.0, 1.0])


def test_window_of_one_instant() -> None:
    c = AcousticRange((0, 0, 0), 10.0, during=(5.0, 5.0))
    p = np.tile([50.0, 0.0, 0.0], (3, 1))
    np.testing.assert_array_equal(c.clearance(p, np.array([4.9, 5.0, 5.1])),
                                  [math.inf, -40.0, math.inf])


def test_trajectory_node_holds_its_end_positions() -> None:
    c = AcousticRange(straight_track(), 20.0)
    t = np.array([-50.0, 0.0, 40.0, 100.0, 150.0, 1e4])
    np.testing.assert_allclose(c.node_position(t)[:, 0], [0, 0, 40, 100, 100, 100])
    np.testing.assert_allclose(c.node_position(t)[:, 1:], 0.0)
    p = np.tile([100.0, 0.0, 0.0], (6, 1))  # where the node stops
    np.testing.assert_allclose(c.clearance(p, t), [-80, -80, -40, 20, 20, 20])
    g = symbolic_values(c, p, t)[:, 0]
    np.testing.assert_allclose(g, [-24, -24, -8, 1, 1, 1], atol=1e-12)


def test_trajectory_node_symbolic_agrees_with_clearance() -> None:
    c = AcousticRange(straight_track(), 30.0)
    t = RNG.uniform(-50, 150, 400)
    p = np.column_stack([RNG.uniform(-40, 140, 400), RNG.uniform(-40, 40, 400),
                         RNG.uniform(-20, 20, 400)])
    g = symbolic_values(c, p, t)[:, 0]
    clear = c.clearance(p, t)
    np.testing.assert_allclose(g, 1 - ((30 - clear) / 30) ** 2, atol=1e-12)
    assert np.array_equal(g >= 0, clear >= 0)
    np.testing.assert_allclose(c.outline()[0], [[0, 0], [100, 0]])


def test_trajectory_node_with_a_zero_duration_segment() -> None:
    traj = Trajectory(waypoints=[Waypoint(0, 0, 0, 0), Waypoint(10, 10, 0, 0),
                                 Waypoint(10, 10, 0, 0), Waypoint(20, 10, 10, 0)],
                      actions=["go straight", "set yaw", "go straight", "stop"], energy=0.0,
                      status=Status.BASELINE, vehicle="ship", planner="baseline",
                      attitude_knots=np.array([[0.0, 0.0, 0.0]]))
    c = AcousticRange(traj, 5.0)
    t = np.array([5.0, 10.0, 15.0, 25.0])
    expected = np.array([[5, 0, 0], [10, 0, 0], [10, 5, 0], [10, 10, 0]], dtype=float)
    np.testing.assert_allclose(c.node_position(t), expected)
    g = symbolic_values(c, expected, t)[:, 0]
    np.testing.assert_allclose(g, 1.0)


def test_callable_node() -> None:
    c = AcousticRange(circling, 15.0)
    t = RNG.uniform(0, 2000, 300)
    p = RNG.uniform(-30, 30, (300, 3))
    node = np.column_stack([10 * np.cos(t / 100), 10 * np.sin(t / 100), np.full(300, 5.0)])
    np.testing.assert_allclose(c.node_position(t), node)
    clear = c.clearance(p, t)
    np.testing.assert_allclose(clear, 15 - np.linalg.norm(p - node, axis=1), rtol=1e-13)
    g = symbolic_values(c, p, t)[:, 0]
    assert np.array_equal(g >= 0, clear >= 0)
    assert c.outline() == []
    assert c.key == c.key and c.key != AcousticRange(circling, 15.0).key


@pytest.mark.parametrize("layout", [
    lambda t: np.array([t, 2 * t, 3 * t]),  # (3, n)
    lambda t: np.column_stack([t, 2 * t, 3 * t]),  # (n, 3)
    lambda t: [t, 2 * t, 3 * t],
])
def test_callable_node_layouts(layout: Callable[[Any], Any]) -> None:
    c = AcousticRange(layout, 1.0)
    for n in (1, 2, 4, 7):
        t = np.arange(n, dtype=float)
        np.testing.assert_allclose(c.node_position(t), np.column_stack([t, 2 * t, 3 * t]))


def test_callable_node_of_three_times_is_read_coordinates_first() -> None:
    """A (3, 3) result is ambiguous: it is read as (x, y, z) rows, like np.array([x, y, z])."""
    t = np.arange(3, dtype=float)
    rows = AcousticRange(lambda t: np.array([t, 2 * t, 3 * t]), 1.0)
    np.testing.assert_allclose(rows.node_position(t), np.column_stack([t, 2 * t, 3 * t]))
    fixed = AcousticRange(lambda t: np.array([1.0, 2.0, 3.0]), 1.0)
    np.testing.assert_allclose(fixed.node_position(t), np.tile([1.0, 2.0, 3.0], (3, 1)))


def test_callable_node_of_the_wrong_shape() -> None:
    c = AcousticRange(lambda t: np.zeros((2, 5)), 1.0)
    with pytest.raises(InvalidInput, match=r"node\(t\) for 4 times must return"):
        c.clearance(np.zeros((4, 3)), np.zeros(4))
    with pytest.raises(InvalidInput, match=r"node\(t\) must return \(x, y, z\)"):
        AcousticRange(lambda t: (t, t), 1.0).symbolic(ca.SX.sym("p", 3), ca.SX.sym("t"))


def test_fixed_node_outline_and_key() -> None:
    c = AcousticRange((3.0, 4.0, 50.0), 10.0, during=(0.0, 60.0))
    (circle,) = c.outline()
    assert circle.shape == (64, 2)
    np.testing.assert_array_equal(circle[0], circle[-1])
    np.testing.assert_allclose(np.hypot(circle[:, 0] - 3, circle[:, 1] - 4), 10.0)
    assert c.key == ("AcousticRange", (3.0, 4.0, 50.0), 10.0, (0.0, 60.0))
    assert c.key == AcousticRange(np.array([3, 4, 50]), 10.0, during=(0, 60)).key
    assert AcousticRange(straight_track(), 10.0).key[0] == "Constraint"


@pytest.mark.parametrize(("args", "kwargs", "match"), [
    (((0, 0, 0), 0.0), {}, r"max_range must be > 0 m, got 0"),
    (((0, 0, 0), -3.0), {}, r"max_range must be > 0 m, got -3"),
    (((0, 0, 0), math.inf), {}, r"max_range must be finite, got inf"),
    (((0, 0), 10.0), {}, r"node must be a point \(x, y, z\) \[m\], an auvopt.Trajectory"),
    (("abc", 10.0), {}, r"node must be a point"),
    (((0, math.nan, 0), 10.0), {}, r"node\[1\] must be finite"),
    (((0, 0, 0), 10.0), {"during": (5.0, 1.0)}, r"during=\(5, 1\): t0 must be <= t1"),
    (((0, 0, 0), 10.0), {"during": (1.0,)}, r"during must be None or a window"),
    (((0, 0, 0), 10.0), {"during": (0.0, math.inf)}, r"during\[1\] must be finite"),
    (((0, 0, 0), 10.0), {"name": 3}, r"AcousticRange.name must be a str"),
])
def test_range_bad_input(args: tuple[Any, ...], kwargs: dict[str, Any], match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        AcousticRange(*args, **kwargs)


def test_trajectory_node_that_jumps_is_refused() -> None:
    traj = Trajectory(waypoints=[Waypoint(0, 0, 0, 0), Waypoint(10, 10, 0, 0),
                                 Waypoint(10, 50, 0, 0)],
                      actions=["go straight", "go straight", "stop"], energy=0.0,
                      status=Status.BASELINE, vehicle="ship", planner="baseline",
                      attitude_knots=np.array([[0.0, 0.0, 0.0]]))
    with pytest.raises(InvalidInput, match=r"node trajectory jumps 40 m at t=10 s"):
        AcousticRange(traj, 10.0)
