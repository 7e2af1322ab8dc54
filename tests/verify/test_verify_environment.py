"""Tests of the environment checks of :func:`auvopt.verify.verify` (docs/environment.md §7,
:mod:`auvopt.verify.environment`).

Trajectories are built by hand; every expected number (water velocity, crab angle,
energy, clearance, implied acceleration) is a closed form written out here, never the
checker's own code. Tolerances: energies and closed-form values are compared with
``rel=1e-12`` (they are sums of a few exact products), angles with ``rel=1e-9``; every
violated-limit set is asserted exactly.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from auvopt.environment import (
    CurrentField,
    Cylinder,
    Environment,
    FlatSeabed,
    Seamount,
    ShearCurrent,
    Sphere,
    UniformCurrent,
)
from auvopt.errors import InvalidInput
from auvopt.trajectory import Status, Trajectory, make_attitude_knots
from auvopt.vehicle import HoverParams, Vehicle
from auvopt.verify import VerificationReport, verify
from auvopt.waypoint import Waypoint

from ..problems import REMUS, TYPHOON  # hand-built: the paper's Table 1 (docs/vehicles.md)

Row = tuple[float, float, float, float]  # t, x, y, z
Knot = tuple[float, float, float]  # t, psi, theta

REL = 1e-12  # closed-form energies and values
REL_ANGLE = 1e-9


def make_traj(rows: Sequence[Row], knots: Sequence[Knot], energy: float,
              vehicle: Vehicle) -> Trajectory:
    """A trajectory through ``rows`` with the given attitude knots and claimed energy."""
    wps = [Waypoint(*r) for r in rows]
    return Trajectory(waypoints=wps, actions=["go straight"] * (len(wps) - 1) + ["stop"],
                      energy=energy, status=Status.BASELINE, vehicle=vehicle.name,
                      planner="baseline", attitude_knots=make_attitude_knots(knots))


def check(rows: Sequence[Row], knots: Sequence[Knot], energy: float, vehicle: Vehicle,
          environment: Environment | None = None, **kw: Any) -> VerificationReport:
    """Verify against the mission of the first and last rows."""
    traj = make_traj(rows, knots, energy, vehicle)
    mission = [Waypoint(*rows[0]), Waypoint(*rows[-1])]
    return verify(vehicle, traj, mission, environment=environment, **kw)


def names(report: VerificationReport) -> set[str]:
    return {v.name for v in report.violations}


def only(report: VerificationReport, name: str) -> list[Any]:
    return [v for v in report.violations if v.name == name]


def hover_energy(rows: Sequence[Row], c: tuple[float, float, float] = (0.0, 0.0, 0.0),
                 veh: Vehicle = TYPHOON) -> float:
    """Reference: sum of (k_heave |w_w|^3 + k_surge |u_w,h|^3) dt in a uniform current."""
    assert isinstance(veh.model, HoverParams)
    total = veh.hotel_power * (rows[-1][0] - rows[0][0])
    for (t0, x0, y0, z0), (t1, x1, y1, z1) in itertools.pairwise(rows):
        dt = t1 - t0
        if dt > 0:
            u = math.hypot((x1 - x0) / dt - c[0], (y1 - y0) / dt - c[1])
            w = abs((z1 - z0) / dt - c[2])
            total += (veh.model.k_heave * w**3 + veh.model.k_surge * u**3) * dt
    return total


# ----------------------------------------------------------------------------------------
# currents: the limits, alignment and power use the water-relative velocity

CROSS = Environment(current=UniformCurrent(0.0, 0.5))
# a 2 s drift (ground velocity = current, so a hold) while the yaw turns to the crab
# heading, then a straight 50 s ground chord (0, 1) -> (100, 0): g = (2, -0.02),
# v_w = g - c = (2, -0.52)
CRAB_ROWS: list[Row] = [(0.0, 0.0, 0.0, 0.0), (2.0, 0.0, 1.0, 0.0), (52.0, 100.0, 0.0, 0.0)]
CRAB = math.atan2(-0.52, 2.0)  # -0.2546... rad
GROUND = math.atan2(-0.02, 2.0)  # -0.0099997 rad, the ground course
CRAB_ENERGY = 45.0 * (2.0**2 + 0.52**2) ** 1.5 * 50.0  # k_surge |v_w|^3 dt = 19855.6... J


def test_crab_heading_in_cross_current_passes() -> None:
    knots = [(0.0, 0.0, 0.0), (2.0, CRAB, 0.0), (52.0, CRAB, 0.0)]
    rep = check(CRAB_ROWS, knots, CRAB_ENERGY, REMUS, CROSS)
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(CRAB_ENERGY, rel=REL)
    # in still water the same path drifts sideways without pointing there, and costs less
    still = check(CRAB_ROWS, knots, CRAB_ENERGY, REMUS)
    assert names(still) == {"heading_align", "energy", "yaw_course"}


def test_ground_heading_in_cross_current_fails_heading_align() -> None:
    knots = [(0.0, 0.0, 0.0), (2.0, GROUND, 0.0), (52.0, GROUND, 0.0)]
    rep = check(CRAB_ROWS, knots, CRAB_ENERGY, REMUS, CROSS)
    assert names(rep) == {"heading_align", "yaw_course"}
    (v,) = [v for v in rep.violations if v.name == "heading_align"]
    assert v.value == pytest.approx(abs(GROUND - CRAB), rel=REL_ANGLE)  # 0.2447 rad
    assert v.bound == 1e-4
    assert v.time == pytest.approx(27.0, rel=REL)  # the transit's mid time
    assert "segment 1" in v.detail


def test_water_speed_over_max_speed_fails_although_ground_speed_is_below() -> None:
    # 2.0 m/s over the ground against a 0.5 m/s head current: 2.5 m/s through the water
    rows: list[Row] = [(0.0, 0.0, 0.0, 0.0), (50.0, 100.0, 0.0, 0.0)]
    knots = [(0.0, 0.0, 0.0), (50.0, 0.0, 0.0)]
    head = Environment(current=UniformCurrent(-0.5, 0.0))
    energy = 45.0 * 2.5**3 * 50.0  # 35156.25 J
    rep = check(rows, knots, energy, REMUS, head)
    assert names(rep) == {"max_speed"}
    (v,) = rep.violations
    assert v.value == pytest.approx(2.5, rel=REL) and v.bound == 2.3
    assert rep.energy == pytest.approx(energy, rel=REL)
    # the ground speed alone is fine (and costs 45 * 2^3 * 50 = 18000 J)
    assert check(rows, knots, 18000.0, REMUS).passed


def test_hover_holding_position_against_current_draws_surge_power() -> None:
    # ground still at (0, 0, 10) for 100 s in c = (0.4, 0.3, 0): u_w = -c, |u_w| = 0.5 m/s
    rows: list[Row] = [(0.0, 0.0, 0.0, 10.0), (100.0, 0.0, 0.0, 10.0)]
    into = math.atan2(-0.3, -0.4)  # the yaw points into the current
    knots = [(0.0, into, 0.0), (100.0, into, 0.0)]
    env = Environment(current=UniformCurrent(0.4, 0.3))
    energy = 110.0 * 0.5**3 * 100.0  # k_surge |c|^3 T = 1375 J
    rep = check(rows, knots, energy, TYPHOON, env)
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(energy, rel=REL)
    # claiming a still-water hold (0 J) is reported with the 1375 J difference
    zero = check(rows, knots, 0.0, TYPHOON, env)
    assert names(zero) == {"energy"}
    assert zero.violations[0].value == pytest.approx(energy, rel=REL)
    # a hover surges along its yaw: pointing anywhere else fails
    askew = check(rows, [(0.0, 0.0, 0.0), (100.0, 0.0, 0.0)], energy, TYPHOON, env)
    assert names(askew) == {"heading_align", "yaw_course"}
    assert askew.violations[0].value == pytest.approx(abs(into), rel=REL_ANGLE)


def test_drifting_segment_is_a_hold() -> None:
    # ground velocity (0.3, 0.4, 0) == the current: v_w = 0, a hold (hotel power only),
    # during which the yaw turns by 1 rad at 0.01 rad/s off the ground course
    veh = REMUS.with_options(min_speed=1.0, hotel_power=2.0)
    rows: list[Row] = [(0.0, 0.0, 0.0, 20.0), (100.0, 30.0, 40.0, 20.0)]
    psi0 = math.atan2(40.0, 30.0)  # the start points at the destination
    knots = [(0.0, psi0, 0.0), (100.0, psi0 + 1.0, 0.0)]
    env = Environment(current=UniformCurrent(0.3, 0.4))
    rep = check(rows, knots, 200.0, veh.with_options(min_speed=0.0), env)  # 2 W * 100 s
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(200.0, rel=REL)
    # a vehicle with a minimum speed cannot hold, not even drifting with the water
    held = check(rows, knots, 200.0, veh, env)
    assert names(held) == {"min_speed"} and held.violations[0].value == 0.0
    # over the ground the same path moves at 0.5 m/s: too slow, yaw off course, 562.5 J more
    still = check(rows, knots, 200.0, veh)
    assert names(still) == {"min_speed", "heading_align", "energy", "yaw_course"}
    assert still.energy == pytest.approx(200.0 + 45.0 * 0.5**3 * 100.0, rel=REL)
    # a torpedo with a turn radius cannot turn without moving through the water
    radius = check(rows, knots, 200.0, veh.with_options(min_speed=0.0, min_turn_radius=5.0),
                   env)
    assert names(radius) == {"min_turn_radius"}
    assert radius.violations[0].value == pytest.approx(0.01, rel=REL)
    assert radius.violations[0].bound == 0.0


def test_current_is_taken_at_the_chord_midpoint() -> None:
    # shear u = 0.01 z: a straight dive 0 -> 20 m in 100 s meets c = (0.1, 0, 0) at the
    # midpoint z = 10 (0 and 0.2 at the ends); the hover holds x, so u_w = -0.1 (yaw pi)
    rows: list[Row] = [(0.0, 0.0, 0.0, 0.0), (100.0, 0.0, 0.0, 20.0)]
    knots = [(0.0, math.pi, 0.0), (100.0, math.pi, 0.0)]
    env = Environment(current=ShearCurrent(0.0, 0.0, dudz=0.01))
    energy = (1200.0 * 0.2**3 + 110.0 * 0.1**3) * 100.0  # 960 + 11 = 971 J
    rep = check(rows, knots, energy, TYPHOON, env)
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(energy, rel=REL)


@dataclass(frozen=True, eq=False)
class _RampCurrent(CurrentField):
    """Test field ``c = (rate * t, 0, 0)`` [m/s] (``nan`` after ``t_bad``)."""

    rate: float
    t_bad: float = math.inf

    @property
    def key(self) -> tuple[Any, ...]:
        return ("_RampCurrent", self.rate, self.t_bad)

    @property
    def time_dependent(self) -> bool:
        return True

    def _velocity(self, p: Any, t: Any) -> Any:
        u = np.where(t > self.t_bad, np.nan, self.rate * t)
        return np.stack([u, 0.0 * u, 0.0 * u], axis=1)

    def _symbolic(self, p: Any, t: Any) -> Any:
        raise NotImplementedError


def test_current_is_taken_at_the_mid_time() -> None:
    # c = 0.01 t: the hold 0..100 s at one place meets c = 0.5 at t_mid = 50 s
    rows: list[Row] = [(0.0, 0.0, 0.0, 10.0), (100.0, 0.0, 0.0, 10.0)]
    knots = [(0.0, math.pi, 0.0), (100.0, math.pi, 0.0)]
    env = Environment(current=_RampCurrent(0.01))
    energy = 110.0 * 0.5**3 * 100.0  # 1375 J
    rep = check(rows, knots, energy, TYPHOON, env)
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(energy, rel=REL)


def test_non_finite_current_is_a_violation() -> None:
    rows: list[Row] = [(0.0, 0.0, 0.0, 10.0), (100.0, 0.0, 0.0, 10.0),
                       (200.0, 0.0, 0.0, 10.0)]
    knots = [(0.0, math.pi, 0.0), (200.0, math.pi, 0.0)]
    env = Environment(current=_RampCurrent(0.001, t_bad=100.0))  # nan at t_mid = 150 s
    rep = check(rows, knots, 0.0, TYPHOON, env)
    assert "finite" in names(rep)
    (bad,) = only(rep, "finite")
    assert bad.time == 100.0 and "segment 1" in bad.detail
    assert math.isnan(rep.energy)


def test_calm_environment_is_exactly_still_water() -> None:
    knots = [(0.0, 0.0, 0.0), (2.0, CRAB, 0.0), (52.0, CRAB, 0.0)]
    traj = make_traj(CRAB_ROWS, knots, CRAB_ENERGY, REMUS)
    mission = [Waypoint(*CRAB_ROWS[0]), Waypoint(*CRAB_ROWS[-1])]
    assert verify(REMUS, traj, mission, environment=Environment()) == \
        verify(REMUS, traj, mission)


def test_environment_argument_must_be_an_environment() -> None:
    traj = make_traj(CRAB_ROWS, [(0.0, 0.0, 0.0)], 0.0, REMUS)
    mission = [Waypoint(*CRAB_ROWS[0]), Waypoint(*CRAB_ROWS[-1])]
    with pytest.raises(InvalidInput, match="environment must be an Environment"):
        verify(REMUS, traj, mission, environment=UniformCurrent(0.1, 0.0))  # type: ignore[arg-type]


# ----------------------------------------------------------------------------------------
# seabed and no-go zones (hover at 1 m/s along x, yaw 0)

def line(z0: float, z1: float | None = None, n: int = 3, leg: float = 100.0) -> list[Row]:
    """``n`` legs of ``leg`` m along x at 1 m/s (so ``t = x``), depth linear z0 -> z1."""
    z1 = z0 if z1 is None else z1
    return [(leg * i, leg * i, 0.0, z0 + (z1 - z0) * i / n) for i in range(n + 1)]


LINE_KNOTS = [(0.0, 0.0, 0.0), (300.0, 0.0, 0.0)]
# summit at x = 150 m, 20 m deep; 40 m is below the floor only for |x - 150| < 16.09 m
MOUNT = Seamount(depth=100.0, height=80.0, x0=150.0, y0=0.0, radius=30.0)


def test_path_through_seamount_is_flagged_in_its_segment() -> None:
    rows = line(40.0)
    rep = check(rows, LINE_KNOTS, hover_energy(rows), TYPHOON, Environment(seabed=MOUNT))
    assert names(rep) == {"seabed"}
    (v,) = rep.violations  # the worst sample of segment 1 only
    # the samples nearest the summit are t0 + dt * {10, 11}/21: |x - 150| = 50/21 m
    assert v.time == pytest.approx(100.0 + 1000.0 / 21.0, rel=REL) or \
        v.time == pytest.approx(100.0 + 1100.0 / 21.0, rel=REL)
    assert v.value == 40.0
    assert v.bound == pytest.approx(100.0 - 80.0 * math.exp(-(50.0 / 21.0) ** 2 / 900.0),
                                    rel=REL)  # 20.50 m
    assert "segment 1" in v.detail


def test_seabed_min_altitude_and_clear_path() -> None:
    rows = line(15.0)  # 5 m above the summit
    e = hover_energy(rows)
    assert check(rows, LINE_KNOTS, e, TYPHOON, Environment(seabed=MOUNT)).passed
    high = check(rows, LINE_KNOTS, e, TYPHOON, Environment(seabed=MOUNT, min_altitude=10.0))
    (v,) = high.violations
    assert v.name == "seabed"
    assert v.bound == pytest.approx(90.0 - 80.0 * math.exp(-(50.0 / 21.0) ** 2 / 900.0),
                                    rel=REL)  # floor = seabed - 10 m = 10.50 m


def test_flat_seabed_worst_sample_per_segment_and_tolerance() -> None:
    rows = line(40.0, 10.0)  # rising from 40 m: below a 35 m floor in segment 0 only
    e = hover_energy(rows)
    rep = check(rows, LINE_KNOTS, e, TYPHOON, Environment(seabed=FlatSeabed(35.0)))
    (v,) = rep.violations
    assert (v.name, v.value, v.bound, v.time) == ("seabed", 40.0, 35.0, 0.0)  # waypoint 0
    # 1e-7 m below the floor at the start waypoint is within tol.depth = 1e-6 m
    on = check(rows, LINE_KNOTS, e, TYPHOON, Environment(seabed=FlatSeabed(40.0 - 1e-7)))
    assert on.passed


def test_path_through_cylinder_is_flagged_with_its_name() -> None:
    rows = line(40.0)
    pier = Cylinder(x=150.0, y=0.0, radius=10.0, name="pier")
    rep = check(rows, LINE_KNOTS, hover_energy(rows), TYPHOON, Environment(zones=(pier,)))
    assert names(rep) == {"no_go_zone"}
    (v,) = rep.violations
    assert v.value == pytest.approx(50.0 / 21.0 - 10.0, rel=REL)  # -7.619 m, the closest sample
    assert v.bound == 0.0
    assert "'pier'" in v.detail and "segment 1" in v.detail
    # 10 m beside it (the axis 20 m off the path): clear
    beside = Cylinder(x=150.0, y=20.0, radius=10.0, name="pier")
    assert check(rows, LINE_KNOTS, hover_energy(rows), TYPHOON,
                 Environment(zones=(beside,))).passed


def test_path_clipping_depth_limited_cylinder_cap() -> None:
    # one 100 s leg x 100 -> 200, z 40 -> 60; the wreck (r = 30 about x = 150) fills the
    # depths below 50 m. Inside where x > 150 and z > 50; clearance
    # max(|x - 150| - 30, 50 - z) is worst at the sample x = 100 + 1500/21:
    # 50 - z = 10 - 300/21 = -4.2857 m (beats |x - 150| - 30 = -8.57)
    rows: list[Row] = [(0.0, 100.0, 0.0, 40.0), (100.0, 200.0, 0.0, 60.0)]
    knots = [(0.0, 0.0, 0.0), (100.0, 0.0, 0.0)]
    e = hover_energy(rows)
    wreck = Cylinder(x=150.0, y=0.0, radius=30.0, z_min=50.0, name="wreck")
    rep = check(rows, knots, e, TYPHOON, Environment(zones=(wreck,)))
    assert names(rep) == {"no_go_zone"}
    (v,) = rep.violations
    assert v.value == pytest.approx(10.0 - 300.0 / 21.0, rel=1e-9)
    assert v.time == pytest.approx(1500.0 / 21.0, rel=REL)
    assert "'wreck'" in v.detail
    # the same wreck 15 m deeper is passed over
    deep = Cylinder(x=150.0, y=0.0, radius=30.0, z_min=65.0, name="wreck")
    assert check(rows, knots, e, TYPHOON, Environment(zones=(deep,))).passed
    # an 8 m margin grows it to z >= 57 m, |x - 150| < 38 m: the sample x = 100 + 1800/21
    # (z = 40 + 360/21) is 17 - 360/21 = -1/7 m inside the grown cap, radially -2.29 m
    margin = Cylinder(x=150.0, y=0.0, radius=30.0, z_min=65.0, margin=8.0, name="wreck")
    (m,) = check(rows, knots, e, TYPHOON, Environment(zones=(margin,))).violations
    assert m.name == "no_go_zone"
    assert m.value == pytest.approx(-1.0 / 7.0, rel=1e-9)
    assert m.time == pytest.approx(1800.0 / 21.0, rel=REL)


def test_each_zone_is_reported_once_per_segment() -> None:
    rows = line(40.0)
    a = Cylinder(x=150.0, y=0.0, radius=10.0, name="a")
    b = Sphere(x=250.0, y=0.0, z=40.0, radius=5.0, name="b")
    c = Sphere(x=120.0, y=0.0, z=40.0, radius=5.0, name="c")
    rep = check(rows, LINE_KNOTS, hover_energy(rows), TYPHOON, Environment(zones=(a, b, c)))
    found = sorted((v.detail.split(":")[0], v.detail.split("segment ")[1]) for v in rep.violations)
    assert found == [("zone 0 'a'", "1"), ("zone 1 'b'", "2"), ("zone 2 'c'", "1")]
    # b's centre is halfway between two samples of segment 2, each 50/21 m from it
    (vb,) = [v for v in rep.violations if "'b'" in v.detail]
    assert vb.value == pytest.approx(50.0 / 21.0 - 5.0, rel=REL)


# ----------------------------------------------------------------------------------------
# acceleration limits (mean-speed conditions, at rest at both ends)

ACC = REMUS.with_options(max_acceleration=0.1, max_deceleration=0.2)
# trapezoid: node speeds 0, 0.5, 1 (a = 0.1 over 10 s), cruise 1 m/s for 20 s, 1 -> 0
# (d = 0.2 over 5 s). Mean speeds 0.25, 0.75, 1, 0.5 m/s; every condition but the cruise
# ones is met with equality: s0 = a*5/2, s1 - s0 = a*(5+5)/2, s3 = d*5/2.
TRAPEZOID: list[Row] = [(0.0, 0.0, 0.0, 0.0), (5.0, 1.25, 0.0, 0.0), (10.0, 5.0, 0.0, 0.0),
                        (30.0, 25.0, 0.0, 0.0), (35.0, 27.5, 0.0, 0.0)]
TRAPEZOID_ENERGY = 45.0 * (0.25**3 * 5.0 + 0.75**3 * 5.0 + 1.0 * 20.0 + 0.5**3 * 5.0)
X_KNOTS = [(0.0, 0.0, 0.0), (35.0, 0.0, 0.0)]


def test_trapezoidal_speed_profile_passes() -> None:
    rep = check(TRAPEZOID, X_KNOTS, TRAPEZOID_ENERGY, ACC)
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(TRAPEZOID_ENERGY, rel=REL)
    # a zero-duration segment (a jump in nothing) between two timed ones is skipped
    rows = [*TRAPEZOID[:3], TRAPEZOID[2], *TRAPEZOID[3:]]
    assert check(rows, X_KNOTS, TRAPEZOID_ENERGY, ACC).passed


def test_too_fast_start_fails_max_acceleration() -> None:
    # 1 m/s at once for 10 s: s0 = 1 > a*10/2 = 0.5; implied 2*1/10 = 0.2 m/s^2
    rows: list[Row] = [(0.0, 0.0, 0.0, 0.0), (10.0, 10.0, 0.0, 0.0), (20.0, 15.0, 0.0, 0.0)]
    knots = [(0.0, 0.0, 0.0), (20.0, 0.0, 0.0)]
    energy = 45.0 * (1.0 * 10.0 + 0.5**3 * 10.0)
    rep = check(rows, knots, energy, ACC)
    assert names(rep) == {"max_acceleration"}
    (v,) = rep.violations
    assert (v.time, v.bound) == (0.0, 0.1)
    assert v.value == pytest.approx(0.2, rel=REL)
    assert "rest at the start" in v.detail
    # the same path without the limits passes
    assert check(rows, knots, energy, REMUS).passed


def test_abrupt_changes_fail_both_limits() -> None:
    # mean speeds 0.25 (5 s), 1.0 (5 s), 0.25 (5 s), 0.25 (10 s): the rise of 0.75 m/s
    # within (5 + 5)/2 s implies 0.15 m/s^2 > a = 0.1; the drop of 0.75 within 5 s also
    # implies 0.15 m/s^2, within d = 0.2 but not within d = 0.1. The start (0.25 within
    # 5/2 s: 0.1, equality) and the stop (0.25 within 10/2 s: 0.05) pass.
    rows: list[Row] = [(0.0, 0.0, 0.0, 0.0), (5.0, 1.25, 0.0, 0.0), (10.0, 6.25, 0.0, 0.0),
                       (15.0, 7.5, 0.0, 0.0), (25.0, 10.0, 0.0, 0.0)]
    knots = [(0.0, 0.0, 0.0), (25.0, 0.0, 0.0)]
    energy = 45.0 * (0.25**3 * 5.0 + 1.0 * 5.0 + 0.25**3 * 5.0 + 0.25**3 * 10.0)
    rep = check(rows, knots, energy, ACC)
    assert names(rep) == {"max_acceleration"}
    (v,) = rep.violations
    assert v.time == 5.0 and v.value == pytest.approx(0.15, rel=REL)
    both = check(rows, knots, energy, REMUS.with_options(max_acceleration=0.1,
                                                         max_deceleration=0.1))
    assert sorted((v.name, v.time) for v in both.violations) == [
        ("max_acceleration", 5.0), ("max_deceleration", 10.0)]
    (d,) = only(both, "max_deceleration")
    assert d.value == pytest.approx(0.15, rel=REL) and d.bound == 0.1


def test_abrupt_stop_fails_max_deceleration() -> None:
    # the trapezoid's last segment at 0.5 m/s for 2 s (1 m) instead of 5 s: stopping from
    # it within 2/2 s implies 0.5 m/s^2 > d = 0.2
    rows = [*TRAPEZOID[:4], (32.0, 26.0, 0.0, 0.0)]
    knots = [(0.0, 0.0, 0.0), (32.0, 0.0, 0.0)]
    energy = 45.0 * (0.25**3 * 5.0 + 0.75**3 * 5.0 + 1.0 * 20.0 + 0.5**3 * 2.0)
    rep = check(rows, knots, energy, ACC)
    assert names(rep) == {"max_deceleration"}
    (v,) = rep.violations
    assert v.time == 32.0 and v.value == pytest.approx(0.5, rel=REL) and v.bound == 0.2
    assert "rest at the end" in v.detail


def test_hover_surge_speed_is_horizontal() -> None:
    # the dive of docs/models.md §2's test vector: 40 m straight down in T = 40/0.26 s
    # (surge 0: the heave does not count), then 15 m in the remaining 200 - T s:
    # u = 0.325 m/s. The rise 0 -> u within 100 s implies 0.00325 m/s^2; the stop implies
    # 2u/(200 - T) = 0.01408 m/s^2.
    t_dive = 40.0 / 0.26
    rows: list[Row] = [(0.0, 0.0, 0.0, 0.0), (t_dive, 0.0, 0.0, 40.0), (200.0, 15.0, 0.0, 40.0)]
    knots = [(0.0, 0.0, 0.0), (200.0, 0.0, 0.0)]
    e = hover_energy(rows)
    u = 15.0 / (200.0 - t_dive)
    ok = TYPHOON.with_options(max_acceleration=0.01, max_deceleration=0.015)
    assert check(rows, knots, e, ok).passed  # 2u/(200 - T) = 0.0141 <= 0.015
    slow = TYPHOON.with_options(max_acceleration=0.01, max_deceleration=0.01)
    rep = check(rows, knots, e, slow)
    assert names(rep) == {"max_deceleration"}
    assert rep.violations[0].value == pytest.approx(2.0 * u / (200.0 - t_dive), rel=REL)


def test_acceleration_uses_the_water_speed() -> None:
    # holding position against 0.5 m/s from t = 0 means 0.5 m/s through the water at once:
    # s0 = 0.5 > a*100/2 = 0.05 (implied 0.01 m/s^2), and the same at the end
    rows: list[Row] = [(0.0, 0.0, 0.0, 10.0), (100.0, 0.0, 0.0, 10.0)]
    into = math.atan2(-0.3, -0.4)
    knots = [(0.0, into, 0.0), (100.0, into, 0.0)]
    env = Environment(current=UniformCurrent(0.4, 0.3))
    veh = TYPHOON.with_options(max_acceleration=0.001, max_deceleration=0.001)
    rep = check(rows, knots, 1375.0, veh, env)
    assert sorted((v.name, v.time) for v in rep.violations) == [
        ("max_acceleration", 0.0), ("max_deceleration", 100.0)]
    assert all(v.value == pytest.approx(0.01, rel=REL) for v in rep.violations)
    assert check(rows, knots, 0.0, veh).passed  # still water: a real hold


# ----------------------------------------------------------------------------------------
# yaw power

def test_yaw_energy_with_k_yaw() -> None:
    # a hover turning on the spot: 2 rad in 10 s (0.2 rad/s), back 0.5 rad in 5 s
    # (0.1 rad/s), then still: E = 50 * (0.2^3 * 10 + 0.1^3 * 5) = 4.0 + 0.25 = 4.25 J
    veh = TYPHOON.with_options(k_yaw=50.0)
    rows: list[Row] = [(0.0, 0.0, 0.0, 10.0), (20.0, 0.0, 0.0, 10.0)]
    knots = [(0.0, 0.0, 0.0), (10.0, 2.0, 0.0), (15.0, 1.5, 0.0), (20.0, 1.5, 0.0)]
    energy = 50.0 * (0.2**3 * 10.0 + 0.1**3 * 5.0)
    rep = check(rows, knots, energy, veh)
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(4.25, rel=REL)
    # without yaw power the turn is free
    free = check(rows, knots, 0.0, TYPHOON)
    assert free.passed and free.energy == 0.0
    # claiming it free with k_yaw > 0 is an energy violation of 4.25 J
    claimed = check(rows, knots, 0.0, veh)
    assert names(claimed) == {"energy"}
    assert claimed.violations[0].value == pytest.approx(4.25, rel=REL)


def test_yaw_energy_adds_to_torpedo_propulsion() -> None:
    # 20 m straight at 2 m/s in 10 s, then a 1 rad turn on the spot in 10 s (0.1 rad/s):
    # E = 45 * 2^3 * 10 + 20 * 0.1^3 * 10 = 3600 + 0.2 J
    veh = REMUS.with_options(k_yaw=20.0)
    rows: list[Row] = [(0.0, 0.0, 0.0, 0.0), (10.0, 20.0, 0.0, 0.0), (20.0, 20.0, 0.0, 0.0)]
    knots = [(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (20.0, 1.0, 0.0)]
    energy = 45.0 * 2.0**3 * 10.0 + 20.0 * 0.1**3 * 10.0
    rep = check(rows, knots, energy, veh)
    assert rep.passed, [str(v) for v in rep.violations]
    assert rep.energy == pytest.approx(3600.2, rel=REL)


def test_unusable_knots_leave_the_yaw_energy_undefined() -> None:
    veh = TYPHOON.with_options(k_yaw=50.0)
    rows: list[Row] = [(0.0, 0.0, 0.0, 10.0), (20.0, 0.0, 0.0, 10.0)]
    rep = check(rows, [(0.0, 0.0, 0.0), (10.0, math.nan, 0.0)], 0.0, veh)
    assert "finite" in names(rep) and math.isnan(rep.energy)
