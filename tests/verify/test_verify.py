"""Tests of the independent dense checker :mod:`auvopt.verify`.

Trajectories and vehicles are built by hand (the paper's Table 1, docs/vehicles.md); every reference
energy is a closed form written out here, never the checker's own code. Each mutation
test changes one thing in a feasible trajectory and asserts the exact set of violated
limits.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from auvopt.errors import InvalidInput, VerificationError
from auvopt.trajectory import Status, Trajectory, make_attitude_knots
from auvopt.vehicle import GliderParams, HoverParams, Vehicle
from auvopt.verify import (
    DEFAULT_TOLERANCES,
    Tolerances,
    VerificationReport,
    steady_glide_buoyancy,
    verify,
)
from auvopt.waypoint import Waypoint

from ..problems import GLIDER_PARAMS, REMUS, SEAGLIDER, TYPHOON

# ----------------------------------------------------------------------------------------
# shared problems (the hand-built vehicles TYPHOON, REMUS, SEAGLIDER are in problems.py)

Row = tuple[float, float, float, float]
Knot = tuple[float, float, float]


def make_traj(rows: Sequence[Row], knots: Sequence[Knot], energy: float,
              vehicle: Vehicle = TYPHOON) -> Trajectory:
    """A trajectory through ``rows`` of (t, x, y, z), "go straight" everywhere."""
    wps = [Waypoint(*r) for r in rows]
    actions = ["go straight"] * (len(wps) - 1) + ["stop"]
    return Trajectory(waypoints=wps, actions=actions, energy=energy, status=Status.BASELINE,
                      vehicle=vehicle.name, planner="baseline",
                      attitude_knots=make_attitude_knots(knots))


def ends(rows: Sequence[Row]) -> list[Waypoint]:
    """The mission of a trajectory: its first and last rows."""
    return [Waypoint(*rows[0]), Waypoint(*rows[-1])]


def hover_energy(rows: Sequence[Row], veh: Vehicle = TYPHOON) -> float:
    """Reference: sum of (k_heave |w|^3 + k_surge |u_h|^3 + P_hotel) dt."""
    assert isinstance(veh.model, HoverParams)
    total = veh.hotel_power * (rows[-1][0] - rows[0][0])
    for (t0, x0, y0, z0), (t1, x1, y1, z1) in itertools.pairwise(rows):
        if t1 > t0:
            u, w = math.hypot(x1 - x0, y1 - y0) / (t1 - t0), abs(z1 - z0) / (t1 - t0)
            total += (veh.model.k_heave * w**3 + veh.model.k_surge * u**3) * (t1 - t0)
    return total


def torpedo_energy(rows: Sequence[Row], k: float = 45.0) -> float:
    """Reference: a straight leg of length d in time T costs k d^3 / T^2."""
    total = 0.0
    for (t0, *p0), (t1, *p1) in itertools.pairwise(rows):
        if t1 > t0:
            total += k * math.dist(p0, p1) ** 3 / (t1 - t0) ** 2
    return total


def glide_buoyancy_closed_form(theta: float, speed: float, m: GliderParams = GLIDER_PARAMS
                               ) -> float:
    """docs/models.md §1: B = K (1 - sqrt(1 - 4/(lam tan^2 theta)))."""
    q = 0.5 * m.water_density * speed**2
    lam = m.polar_a**2 * q**0.25 / (m.polar_b * m.polar_c)
    K = q * m.hull_length**2 * m.polar_a**2 * math.sin(abs(theta)) / (
        2.0 * m.polar_c * math.cos(theta) ** 2)
    return K * (1.0 - math.sqrt(1.0 - 4.0 / (lam * math.tan(theta) ** 2)))


def names(report: VerificationReport) -> set[str]:
    return {v.name for v in report.violations}


# The test vector of docs/models.md §2: dive at the max heave speed, then go straight.
T_DIVE = 40.0 / 0.26
TYPHOON_ROWS: list[Row] = [(0.0, 0.0, 0.0, 0.0), (T_DIVE, 0.0, 0.0, 40.0),
                           (200.0, 15.0, 0.0, 40.0)]
TYPHOON_KNOTS: list[Knot] = [(0.0, 0.0, 0.0), (200.0, 0.0, 0.0)]
TYPHOON_ENERGY = 1200.0 * 0.26**3 * T_DIVE + 110.0 * 15.0**3 / (200.0 - T_DIVE) ** 2


def typhoon(rows: Sequence[Row] = TYPHOON_ROWS, knots: Sequence[Knot] = TYPHOON_KNOTS,
            energy: float | None = None, veh: Vehicle = TYPHOON,
            mission: Sequence[Waypoint] | None = None, tol: Tolerances = DEFAULT_TOLERANCES,
            samples_per_segment: int = 20) -> VerificationReport:
    """Verify a hand-built Typhoon trajectory (energy from the reference by default)."""
    e = hover_energy(rows, veh) if energy is None else energy
    traj = make_traj(rows, knots, e, veh)
    return verify(veh, traj, ends(rows) if mission is None else mission, tol,
                  samples_per_segment=samples_per_segment)


# ----------------------------------------------------------------------------------------
# the feasible reference and the report


def test_typhoon_test_vector_passes() -> None:
    report = typhoon()
    assert report.passed, report.violations
    assert report.violations == ()
    assert math.isclose(TYPHOON_ENERGY, 3419.08, abs_tol=5e-3)
    assert report.energy == pytest.approx(TYPHOON_ENERGY, rel=1e-12)
    assert report.max_boundary_error == 0.0
    assert report.samples == 3 + 2 * 20  # waypoint times (knots coincide) + interior
    report.raise_if_failed()  # no-op


def test_samples_per_segment_is_honoured() -> None:
    assert typhoon(samples_per_segment=50).samples == 3 + 2 * 50


def test_raise_if_failed_lists_violation() -> None:
    report = typhoon(energy=3500.0)
    with pytest.raises(VerificationError, match=r"1 violation\(s\): energy"):
        report.raise_if_failed()


def test_violation_fields_name_value_bound_time() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (T_DIVE, 0.0, 0.0, 40.0), (200.0, 150.0, 0.0, 40.0)]
    (v,) = typhoon(rows).violations
    assert v.name == "max_speed"
    assert v.value == pytest.approx(150.0 / (200.0 - T_DIVE), rel=1e-12)
    assert v.bound == 2.5
    assert v.time == pytest.approx(T_DIVE)
    assert "segment 1" in v.detail and "max_speed" in str(v)


def test_violations_sorted_by_time() -> None:
    knots = [(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (10.0, 0.5, 0.0), (20.0, 0.5, 0.0),
             (21.0, 0.0, 0.0), (200.0, 0.0, 0.0)]
    report = typhoon(knots=knots, energy=1.0)
    times = [v.time for v in report.violations]
    assert times == sorted(times)
    assert names(report) == {"yaw_jump", "max_yaw_rate", "energy"}


# ----------------------------------------------------------------------------------------
# boundary conditions


def test_timed_intermediate_waypoint() -> None:
    start, stop = ends(TYPHOON_ROWS)
    on_path = Waypoint(100.0, 0.0, 0.0, 26.0)  # 100 s of diving at 0.26 m/s
    assert typhoon(mission=[start, on_path, stop]).passed
    off_path = Waypoint(100.0, 0.0, 0.0, 30.0)
    report = typhoon(mission=[start, off_path, stop])
    assert names(report) == {"waypoint"}
    assert report.max_boundary_error == pytest.approx(4.0)


def test_free_time_waypoint_found_and_missed() -> None:
    start, stop = ends(TYPHOON_ROWS)
    assert typhoon(mission=[start, Waypoint(None, 0.0, 0.0, 40.0), stop]).passed
    # on the path, but at no trajectory waypoint
    assert names(typhoon(mission=[start, Waypoint(None, 5.0, 0.0, 40.0), stop])) == {
        "waypoint_missed"}


def test_free_time_waypoints_must_be_in_order() -> None:
    start, stop = ends(TYPHOON_ROWS)
    back_to_start = [start, Waypoint(None, 0.0, 0.0, 40.0), Waypoint(None, 0.0, 0.0, 0.0),
                     stop]
    assert names(typhoon(mission=back_to_start)) == {"waypoint_missed"}


def test_wrong_start_and_end_times() -> None:
    mission = [Waypoint(1.0, 0.0, 0.0, 0.0), Waypoint(199.0, 15.0, 0.0, 40.0)]
    assert names(typhoon(mission=mission)) == {"start_time", "end_time"}


def test_wrong_stop_position() -> None:
    mission = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(200.0, 15.0, 1e-3, 40.0)]
    report = typhoon(mission=mission)
    assert names(report) == {"waypoint"}
    assert report.max_boundary_error == pytest.approx(1e-3)


def test_position_tolerance_scales_with_coordinates() -> None:
    # 2e-5 m error at |coordinate| 40 is within 1e-6 * 40 = 4e-5 m
    mission = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(200.0, 15.0, 0.0, 40.0 + 2e-5)]
    assert typhoon(mission=mission).passed


def test_initial_yaw_must_point_at_first_destination() -> None:
    knots = [(0.0, 0.5, 0.0), (10.0, 0.0, 0.0), (200.0, 0.0, 0.0)]
    assert names(typhoon(knots=knots)) == {"initial_yaw"}


# ----------------------------------------------------------------------------------------
# hover mutations


def test_hover_too_fast() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (T_DIVE, 0.0, 0.0, 40.0), (200.0, 150.0, 0.0, 40.0)]
    assert names(typhoon(rows)) == {"max_speed"}


def test_hover_heave_too_fast() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (100.0, 0.0, 0.0, 40.0), (200.0, 15.0, 0.0, 40.0)]
    assert names(typhoon(rows)) == {"max_heave_speed"}


def test_hover_too_deep() -> None:
    assert names(typhoon(veh=TYPHOON.with_options(max_depth=30.0))) == {"max_depth"}


def test_hover_negative_depth() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (T_DIVE / 40.0, 0.0, 0.0, -1.0), (200.0, 15.0, 0.0, -1.0)]
    report = typhoon(rows)
    assert names(report) == {"min_depth"}
    assert min(v.value for v in report.violations) == -1.0
    assert all(v.bound == 0.0 for v in report.violations)


def test_hover_moving_sideways() -> None:
    # rotates to +90 deg during the dive (within the yaw rate), then surges east
    knots = [(0.0, 0.0, 0.0), (10.0, math.pi / 2, 0.0), (200.0, math.pi / 2, 0.0)]
    assert names(typhoon(knots=knots)) == {"heading_align", "yaw_course"}


def test_hover_may_turn_on_the_spot_at_max_rate() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (100.0, 10.0, 0.0, 0.0), (100.0 + (math.pi / 2) / 0.3,
            10.0, 0.0, 0.0), (200.0, 10.0, 10.0, 0.0)]
    t_turn = rows[2][0]
    knots = [(0.0, 0.0, 0.0), (100.0, 0.0, 0.0), (t_turn, math.pi / 2, 0.0),
             (200.0, math.pi / 2, 0.0)]
    assert typhoon(rows, knots, mission=[Waypoint(*r) for r in rows]).passed


def test_turning_while_moving_as_chords_passes() -> None:
    """A constant-rate turn at 1 m/s stored as chords: each chord points at the mid yaw."""
    n, radius = 40, 20.0
    t = np.linspace(0.0, math.pi * radius, n + 1)  # half a circle, r = 0.05 rad/s
    psi = t / radius
    # 20 s straight east to the mission's first destination (0, 0), then the turn
    rows = [(-20.0, -20.0, 0.0, 5.0)] + [
        (float(a), radius * math.sin(p), radius * (1 - math.cos(p)), 5.0)
        for a, p in zip(t, psi, strict=True)]
    knots = [(-20.0, 0.0, 0.0)] + [(float(a), float(p), 0.0) for a, p in zip(t, psi, strict=True)]
    mission = [Waypoint(*rows[0]), Waypoint(*rows[1]), Waypoint(*rows[-1])]
    report = typhoon(rows, knots, mission=mission)
    assert report.passed, report.violations
    chord = 2 * radius * math.sin(psi[1] / 2)  # every chord, in t[1] seconds
    ref = 110.0 * 20.0 + n * 110.0 * chord**3 / t[1] ** 2
    assert report.energy == pytest.approx(ref, rel=1e-12)


def test_position_jump() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (T_DIVE, 0.0, 0.0, 40.0), (T_DIVE, 1.0, 0.0, 40.0),
            (200.0, 15.0, 0.0, 40.0)]
    assert names(typhoon(rows)) == {"position_jump"}


# ----------------------------------------------------------------------------------------
# attitude signal


def test_yaw_jump() -> None:
    knots = [(0.0, 0.0, 0.0), (50.0, 0.0, 0.0), (50.0, 0.5, 0.0), (100.0, 0.0, 0.0),
             (200.0, 0.0, 0.0)]
    assert names(typhoon(knots=knots)) == {"yaw_jump"}


def test_yaw_step_of_two_pi_is_no_jump() -> None:
    knots = [(0.0, 0.0, 0.0), (50.0, 0.0, 0.0), (50.0, 2 * math.pi, 0.0),
             (200.0, 2 * math.pi, 0.0)]
    assert typhoon(knots=knots).passed


def test_yaw_rate_too_high() -> None:
    knots = [(0.0, 0.0, 0.0), (50.0, 0.0, 0.0), (51.0, 1.0, 0.0), (100.0, 0.0, 0.0),
             (200.0, 0.0, 0.0)]
    assert names(typhoon(knots=knots)) == {"max_yaw_rate"}


def test_yaw_rate_exactly_at_limit_passes() -> None:
    knots = [(0.0, 0.0, 0.0), (50.0, 0.0, 0.0), (50.0 + 1.0 / 0.3, 1.0, 0.0),
             (50.0 + 2.0 / 0.3, 0.0, 0.0), (200.0, 0.0, 0.0)]
    assert typhoon(knots=knots).passed


def test_hover_pitch_may_jump() -> None:
    knots = [(0.0, 0.0, 0.0), (50.0, 0.0, 0.0), (50.0, 0.0, 0.7), (200.0, 0.0, 0.7)]
    assert typhoon(knots=knots).passed


def test_non_finite_knot_and_energy() -> None:
    knots = [(0.0, 0.0, 0.0), (100.0, math.nan, 0.0), (200.0, 0.0, 0.0)]
    assert names(typhoon(knots=knots)) == {"finite"}
    assert names(typhoon(energy=math.inf)) == {"finite"}


def test_bad_knot_shape() -> None:
    traj = make_traj(TYPHOON_ROWS, TYPHOON_KNOTS, TYPHOON_ENERGY)
    object.__setattr__(traj, "attitude_knots", np.zeros((0, 3)))
    assert names(verify(TYPHOON, traj, ends(TYPHOON_ROWS))) == {"attitude_knots"}


def test_knot_time_order() -> None:
    knots = [(0.0, 0.0, 0.0), (100.0, 0.0, 0.0), (90.0, 0.0, 0.0), (200.0, 0.0, 0.0)]
    assert names(typhoon(knots=knots)) == {"time_order"}


def test_free_time_in_trajectory_is_not_finite() -> None:
    traj = make_traj(TYPHOON_ROWS, TYPHOON_KNOTS, TYPHOON_ENERGY)
    wps = list(traj.waypoints)
    wps[1] = Waypoint(None, 0.0, 0.0, 40.0)
    bad = Trajectory(waypoints=wps, actions=traj.actions, energy=TYPHOON_ENERGY,
                     status=Status.BASELINE, vehicle="x", planner="baseline",
                     attitude_knots=traj.attitude_knots)
    report = verify(TYPHOON, bad, ends(TYPHOON_ROWS))
    assert names(report) == {"finite"} and math.isnan(report.energy)


# ----------------------------------------------------------------------------------------
# energy


def test_wrong_energy() -> None:
    report = typhoon(energy=3500.0)
    assert names(report) == {"energy"}
    assert report.violations[0].value == pytest.approx(3500.0 - TYPHOON_ENERGY)


def test_energy_within_tolerance_passes() -> None:
    assert typhoon(energy=TYPHOON_ENERGY * (1 + 5e-7)).passed
    assert not typhoon(energy=TYPHOON_ENERGY * (1 + 5e-6)).passed


def test_hotel_power_is_drawn_always() -> None:
    veh = TYPHOON.with_options(hotel_power=10.0)
    assert names(typhoon(veh=veh, energy=TYPHOON_ENERGY)) == {"energy"}
    report = typhoon(veh=veh, energy=TYPHOON_ENERGY + 10.0 * 200.0)
    assert report.passed and report.energy == pytest.approx(TYPHOON_ENERGY + 2000.0)


def test_battery_exceeded() -> None:
    report = typhoon(veh=TYPHOON.with_options(battery_capacity=3000.0))
    assert names(report) == {"battery"}
    assert report.violations[0].bound == 3000.0


@settings(max_examples=40, deadline=None)
@given(d=st.floats(0.1, 500.0), T=st.floats(1.0, 1000.0), frac=st.floats(0.01, 1.0))
def test_property_straight_transit(d: float, T: float, frac: float) -> None:
    """Any horizontal transit at speed <= max passes with energy k d^3/T^2."""
    T = max(T, d / (2.5 * frac))  # speed = d/T <= 2.5 * frac
    rows = [(0.0, 0.0, 0.0, 10.0), (T, d, 0.0, 10.0)]
    report = typhoon(rows, [(0.0, 0.0, 0.0), (T, 0.0, 0.0)], energy=110.0 * d**3 / T**2)
    assert report.passed, report.violations
    too_fast = [(0.0, 0.0, 0.0, 10.0), (d / 2.6, d, 0.0, 10.0)]
    assert "max_speed" in names(typhoon(too_fast, [(0.0, 0.0, 0.0), (d / 2.6, 0.0, 0.0)]))


# ----------------------------------------------------------------------------------------
# torpedo (Remus): set pitch (lumped set+reset hold), go straight, pitch reset at the stop


P_REMUS = math.atan2(20.0, 100.0)
T_HOLD = 2 * P_REMUS / 0.3
REMUS_ROWS: list[Row] = [(0.0, 0.0, 0.0, 0.0), (T_HOLD, 0.0, 0.0, 0.0),
                         (200.0, 100.0, 0.0, 20.0)]
REMUS_KNOTS: list[Knot] = [(0.0, 0.0, 0.0), (T_HOLD, 0.0, P_REMUS), (200.0, 0.0, P_REMUS),
                           (200.0, 0.0, 0.0)]


def remus(rows: Sequence[Row] = REMUS_ROWS, knots: Sequence[Knot] = REMUS_KNOTS,
          veh: Vehicle = REMUS, jumps: Sequence[float] = (200.0,),
          mission: Sequence[Waypoint] | None = None) -> VerificationReport:
    traj = make_traj(rows, knots, torpedo_energy(rows), veh)
    return verify(veh, traj, ends(rows) if mission is None else mission,
                  allowed_pitch_jumps=jumps)


def test_torpedo_passes_with_lumped_pitch_reset() -> None:
    report = remus()
    assert report.passed, report.violations
    assert report.energy == pytest.approx(45.0 * math.hypot(100, 20) ** 3 / (200 - T_HOLD) ** 2)


def test_torpedo_pitch_jump_not_allowed() -> None:
    assert names(remus(jumps=())) == {"pitch_jump"}
    assert names(remus(jumps=(150.0,))) == {"pitch_jump"}


def test_torpedo_too_steep() -> None:
    p = math.atan2(40.0, 10.0)  # 1.33 rad > 1.05
    hold = 2 * p / 0.3
    rows = [(0.0, 0.0, 0.0, 0.0), (hold, 0.0, 0.0, 0.0), (200.0, 10.0, 0.0, 40.0)]
    knots = [(0.0, 0.0, 0.0), (hold, 0.0, p), (200.0, 0.0, p), (200.0, 0.0, 0.0)]
    report = remus(rows, knots)
    assert names(report) == {"max_pitch"}
    times = sorted(v.time for v in report.violations)  # the path angle, then the knots
    assert times == pytest.approx([hold, hold, 200.0])


def test_torpedo_pitch_not_along_velocity() -> None:
    knots = [(0.0, 0.0, 0.0), (T_HOLD, 0.0, P_REMUS + 0.01), (200.0, 0.0, P_REMUS + 0.01),
             (200.0, 0.0, 0.0)]
    assert names(remus(knots=knots)) == {"pitch_align", "pitch_course"}


def test_torpedo_pitch_rate_too_high() -> None:
    knots = [(0.0, 0.0, 0.0), (0.1, 0.0, P_REMUS), (200.0, 0.0, P_REMUS), (200.0, 0.0, 0.0)]
    assert names(remus(knots=knots)) == {"max_pitch_rate"}


def test_torpedo_too_fast() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (T_HOLD, 0.0, 0.0, 0.0), (T_HOLD + 40.0, 100.0, 0.0, 20.0)]
    knots = [(0.0, 0.0, 0.0), (T_HOLD, 0.0, P_REMUS), (rows[-1][0], 0.0, P_REMUS),
             (rows[-1][0], 0.0, 0.0)]
    assert names(remus(rows, knots, jumps=(rows[-1][0],))) == {"max_speed"}


def test_torpedo_min_speed() -> None:
    assert names(remus(veh=REMUS.with_options(min_speed=1.0))) == {"min_speed"}
    level = [(0.0, 0.0, 0.0, 10.0), (196.0, 100.0, 0.0, 10.0)]  # 0.51 m/s, no stop
    assert remus(level, [(0.0, 0.0, 0.0), (196.0, 0.0, 0.0)], jumps=(),
                 veh=REMUS.with_options(min_speed=0.5)).passed


def test_torpedo_with_a_min_speed_cannot_stop() -> None:
    """The set-pitch hold at speed 0 (0.51 m/s after it) breaks a minimum speed of 0.5."""
    report = remus(veh=REMUS.with_options(min_speed=0.5))
    assert names(report) == {"min_speed"}
    (stop,) = report.violations
    assert stop.value == 0.0 and stop.time == 0.0 and stop.bound == 0.5


def test_torpedo_initial_pitch_is_zero() -> None:
    knots = [(0.0, 0.0, 0.1), (T_HOLD, 0.0, P_REMUS), (200.0, 0.0, P_REMUS), (200.0, 0.0, 0.0)]
    assert names(remus(knots=knots)) == {"initial_pitch"}


# a moving turn: east at 1 m/s, a 90 deg turn over 10 s (r = 0.157 rad/s), north
TURN_ROWS: list[Row] = [(0.0, 0.0, 0.0, 5.0), (50.0, 50.0, 0.0, 5.0), (100.0, 50.0, 50.0, 5.0)]
TURN_KNOTS: list[Knot] = [(0.0, 0.0, 0.0), (45.0, 0.0, 0.0), (55.0, math.pi / 2, 0.0),
                          (100.0, math.pi / 2, 0.0)]
TURN_MISSION = [Waypoint(*r) for r in TURN_ROWS]


def test_torpedo_min_turn_radius() -> None:
    # radius v / r = 1 / (pi/20) = 6.37 m
    assert remus(TURN_ROWS, TURN_KNOTS, mission=TURN_MISSION).passed
    wide = REMUS.with_options(min_turn_radius=5.0)
    assert remus(TURN_ROWS, TURN_KNOTS, veh=wide, mission=TURN_MISSION).passed
    wider = REMUS.with_options(min_turn_radius=10.0)
    report = remus(TURN_ROWS, TURN_KNOTS, veh=wider, mission=TURN_MISSION)
    assert names(report) == {"min_turn_radius"}
    assert all(v.bound == pytest.approx(0.1) for v in report.violations)
    assert all(v.value == pytest.approx(math.pi / 20) for v in report.violations)


# ----------------------------------------------------------------------------------------
# glider (SeaGlider)


def test_glide_buoyancy_closed_form() -> None:
    ref = glide_buoyancy_closed_form(1.045, 0.042)
    assert ref == pytest.approx(0.0437, abs=1e-4)
    buoy, stalled = steady_glide_buoyancy(GLIDER_PARAMS, [0.042, 0.042], [1.045, -1.045])
    assert not stalled.any()
    np.testing.assert_allclose(buoy, [ref, ref], rtol=1e-9, atol=0.0)


@pytest.mark.parametrize(("theta", "speed"), [(0.24, 0.5), (0.5, 0.3), (0.8, 0.1), (1.2, 0.3)])
def test_glide_buoyancy_matches_the_closed_form(theta: float, speed: float) -> None:
    buoy, stalled = steady_glide_buoyancy(GLIDER_PARAMS, speed, theta)
    assert not stalled[0]
    assert buoy[0] == pytest.approx(glide_buoyancy_closed_form(theta, speed), rel=1e-9)


def test_glide_buoyancy_stall_and_vertical() -> None:
    buoy, stalled = steady_glide_buoyancy(GLIDER_PARAMS, [0.03, 0.0, 0.3, 0.3],
                                          [0.3, 0.5, 0.0, math.pi / 2])
    assert stalled.tolist() == [True, True, True, False]
    assert np.isnan(buoy[:3]).all()
    # vertical: buoyancy balances the drag q l^2 b q^(-1/4)
    q = 0.5 * 1023.0 * 0.3**2
    assert buoy[3] == pytest.approx(q * 1.8**2 * 0.01249 * q**-0.25, rel=1e-12)


def glide_rows(theta: float, speed: float, T: float = 1000.0) -> list[Row]:
    return [(0.0, 0.0, 0.0, 0.0),
            (T, speed * math.cos(theta) * T, 0.0, speed * math.sin(theta) * T)]


def glider(theta: float, speed: float, veh: Vehicle = SEAGLIDER, T: float = 1000.0,
           pitch: float | None = None) -> VerificationReport:
    rows = glide_rows(theta, speed, T)
    buoy = glide_buoyancy_closed_form(theta, speed) if speed > 0.0 else 0.0
    energy = 0.0 if math.isnan(buoy) else buoy * speed * abs(math.sin(theta)) * T
    p = theta if pitch is None else pitch
    traj = make_traj(rows, [(0.0, 0.0, p), (T, 0.0, p)], energy, veh)
    return verify(veh, traj, ends(rows))


def test_glider_steep_glide_passes_with_closed_form_energy() -> None:
    report = glider(1.045, 0.042)
    assert report.passed, report.violations
    ref = glide_buoyancy_closed_form(1.045, 0.042) * 0.042 * math.sin(1.045) * 1000.0
    assert report.energy == pytest.approx(ref, rel=1e-9)


def test_glider_too_shallow() -> None:
    assert names(glider(0.2, 0.5, veh=SEAGLIDER.with_options(max_buoyancy=50.0))) == {
        "min_pitch"}


def test_glider_too_steep() -> None:
    assert names(glider(1.2, 0.3)) == {"max_pitch"}


def test_glider_stall() -> None:
    rows = glide_rows(0.3, 0.03)
    traj = make_traj(rows, [(0.0, 0.0, 0.3), (1000.0, 0.0, 0.3)], 1.0, SEAGLIDER)
    report = verify(SEAGLIDER, traj, ends(rows))
    assert names(report) == {"stall"}
    assert math.isnan(report.energy)


def test_glider_too_much_buoyancy() -> None:
    report = glider(1.045, 0.042, veh=SEAGLIDER.with_options(max_buoyancy=0.01))
    assert names(report) == {"max_buoyancy"}
    assert report.violations[0].value == pytest.approx(0.0437, abs=1e-4)


def test_glider_pitch_not_along_glide() -> None:
    assert names(glider(1.0, 0.2, pitch=0.9)) == {"pitch_align", "pitch_course"}


def test_glider_hold_with_pitch_jump_and_turn_passes() -> None:
    theta, speed, T = 0.6, 0.3, 1000.0
    turn = math.pi / 0.3
    rows: list[Row] = [(0.0, 0.0, 0.0, 0.0), (turn, 0.0, 0.0, 0.0),
                       (turn + T, -speed * math.cos(theta) * T, 0.0,
                        speed * math.sin(theta) * T)]
    knots = [(0.0, 0.0, 0.0), (turn, math.pi, 0.0), (turn, math.pi, theta),
             (turn + T, math.pi, theta)]
    energy = glide_buoyancy_closed_form(theta, speed) * speed * math.sin(theta) * T
    mission = ends(rows)
    # the stop is due west: starting east and turning in place breaks the start convention
    report = verify(SEAGLIDER, make_traj(rows, knots, energy, SEAGLIDER), mission)
    assert names(report) == {"initial_yaw"}
    # pointing west from the start, holding (pitch jump, yaw still) then gliding passes
    knots_ok = [(0.0, math.pi, 0.0), (turn, math.pi, 0.0), (turn, math.pi, theta),
                (turn + T, math.pi, theta)]
    assert verify(SEAGLIDER, make_traj(rows, knots_ok, energy, SEAGLIDER), mission).passed


# ----------------------------------------------------------------------------------------
# arguments


def test_bad_arguments_rejected() -> None:
    traj = make_traj(TYPHOON_ROWS, TYPHOON_KNOTS, TYPHOON_ENERGY)
    mission = ends(TYPHOON_ROWS)
    with pytest.raises(InvalidInput):
        verify(TYPHOON, traj, mission[:1])
    with pytest.raises(InvalidInput):
        verify(TYPHOON, traj, mission, samples_per_segment=0)
    with pytest.raises(InvalidInput):
        verify(TYPHOON, traj, mission, allowed_pitch_jumps=[math.nan])
    with pytest.raises(InvalidInput, match="heading_align"):
        Tolerances(heading_align=-1.0)
    with pytest.raises(InvalidInput, match="position"):
        Tolerances(position=math.nan)


def test_default_tolerances_are_stated() -> None:
    assert Tolerances() == DEFAULT_TOLERANCES
    assert DEFAULT_TOLERANCES.position == 1e-6 and DEFAULT_TOLERANCES.heading_align == 1e-4
    assert DEFAULT_TOLERANCES.energy_rtol == 1e-6 and DEFAULT_TOLERANCES.still_speed == 1e-9


def test_looser_tolerance_accepts_small_heading_error() -> None:
    knots = [(0.0, 0.0, 0.0), (200.0, 0.0, 0.0)]
    rows = [(0.0, 0.0, 0.0, 0.0), (T_DIVE, 0.0, 0.0, 40.0), (200.0, 15.0, 0.01, 40.0)]
    # course and first destination at atan(0.01/15) = 6.7e-4 rad, yaw 0
    strict = typhoon(rows, knots)
    assert names(strict) == {"heading_align", "initial_yaw", "yaw_course"}
    loose = typhoon(rows, knots, tol=Tolerances(heading_align=1e-3))
    assert loose.passed


# ----------------------------------------------------------------------------------------
# a given start attitude and speed (a re-plan from the vehicle's state, docs/replanning.md)


def test_a_given_start_attitude_replaces_pointing_at_the_first_destination() -> None:
    rows = [(0.0, 0.0, 0.0, 5.0), (10.0, 0.0, 0.0, 5.0), (20.0, 10.0, 0.0, 5.0)]
    knots = [(0.0, math.pi / 2, 0.0), (10.0, 0.0, 0.0), (20.0, 0.0, 0.0)]  # turn, then go
    traj = make_traj(rows, knots, hover_energy(rows))
    assert [v.name for v in verify(TYPHOON, traj, ends(rows)).violations] == ["initial_yaw"]
    assert verify(TYPHOON, traj, ends(rows), initial_attitude=(math.pi / 2, 0.0)).passed
    wrong = verify(TYPHOON, traj, ends(rows), initial_attitude=(0.0, 0.0))
    assert [v.name for v in wrong.violations] == ["initial_yaw"]


def test_a_given_start_pitch_is_checked_for_a_torpedo() -> None:
    rows = [(0.0, 0.0, 0.0, 0.0), (10.0, 5.0, 0.0, 5.0)]  # 45 degrees down at 0.707 m/s
    pitch = math.atan2(5.0, 5.0)
    traj = make_traj(rows, [(0.0, 0.0, pitch), (10.0, 0.0, pitch)],
                     45.0 * math.hypot(0.5, 0.5) ** 3 * 10.0, REMUS)
    assert [v.name for v in verify(REMUS, traj, ends(rows)).violations] == ["initial_pitch"]
    assert verify(REMUS, traj, ends(rows), initial_attitude=(0.0, pitch)).passed


def test_a_given_start_speed_for_the_acceleration_limits() -> None:
    remus = REMUS.with_options(max_acceleration=0.1)  # no deceleration limit
    rows = [(0.0, 0.0, 0.0, 5.0), (10.0, 10.0, 0.0, 5.0), (20.0, 20.0, 0.0, 5.0)]
    knots = [(0.0, 0.0, 0.0), (20.0, 0.0, 0.0)]
    traj = make_traj(rows, knots, 45.0 * 20.0, remus)  # 1 m/s for 20 s
    names = [v.name for v in verify(remus, traj, ends(rows)).violations]
    assert names == ["max_acceleration"]  # from rest to 1 m/s within 5 s
    assert verify(remus, traj, ends(rows), initial_speed=1.0).passed
    with pytest.raises(InvalidInput, match="initial_speed must be finite and >= 0 m/s"):
        verify(remus, traj, ends(rows), initial_speed=-1.0)
    with pytest.raises(InvalidInput, match="initial_attitude must be two finite angles"):
        verify(remus, traj, ends(rows), initial_attitude=(math.nan, 0.0))
