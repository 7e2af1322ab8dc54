"""Torpedo kind (Remus): every branch of the torpedo rule of docs/models.md §2, by hand."""

from __future__ import annotations

import math

import pytest

from auvopt import Waypoint

from ..problems import paper_mission
from .baseline_handcalc import REMUS

W = Waypoint  # short alias for the many waypoint literals

MP, Q, VC, VMAX, K, R = (REMUS["max_pitch"], REMUS["pitch_rate"], REMUS["cruise"],
                         REMUS["v_max"], REMUS["k_surge"], REMUS["yaw_rate"])
HOLD = MP / Q                      # set pitch to +-max pitch (and the reset): 3.5 s
TURN_PI = math.pi / R              # an overshoot's turn of pi


def test_vehicle_file_matches_table_1(vehicle):
    v = vehicle("remus")
    assert v.kind == "torpedo"
    assert (v.max_depth, v.cruise_speed, v.max_speed, v.max_yaw_rate) == (100, VC, VMAX, R)
    assert (v.model.max_pitch, v.model.max_pitch_rate, v.model.k_surge) == (MP, Q, K)


@pytest.mark.parametrize(("p0", "p1", "T"), [
    ((0.0, 0.0, 0.0), (100.0, 0.0, 10.0), 100.0),      # shallow dive along +x
    ((0.0, 0.0, 50.0), (30.0, 40.0, 20.0), 100.0),     # climb, heading atan2(4, 3)
    ((10.0, 10.0, 0.0), (0.0, 10.0, 15.0), 50.0),      # steep dive (p = 0.983 < 1.05), -x
])
def test_inside_cone_set_pitch_hold_then_straight(vehicle, plan, assert_rows, p0, p1, T):
    """|p| <= max_pitch: hold 2|p|/q (set + reset lumped), then the 3-D line."""
    dz = p1[2] - p0[2]
    h = math.hypot(p1[0] - p0[0], p1[1] - p0[1])
    p = math.atan2(dz, h)
    assert 0 < abs(p) <= MP
    hold = 2 * abs(p) / Q
    L = math.hypot(h, dz)
    traj = plan(vehicle("remus"), [W(0, *p0), W(T, *p1)])
    assert_rows(traj, [(0, *p0, "set pitch"), (hold, *p0, "go straight"), (T, *p1, "stop")])
    assert traj.energy == pytest.approx(K * L**3 / (T - hold) ** 2, rel=1e-12)
    # pitch ramps at the max pitch rate to p within |p|/q, then holds
    psi = math.atan2(p1[1] - p0[1], p1[0] - p0[0])
    att = traj.attitude([0, hold / 4, hold / 2, hold, (hold + T) / 2, T])
    assert att[:, 1] == pytest.approx([0, p / 2, p, p, p, p], abs=1e-12)
    assert att[:, 0] == pytest.approx([psi] * 6, abs=1e-12)
    assert traj.lumped_pitch_resets == ()


def test_inside_cone_zero_pitch_has_no_hold(vehicle, plan, assert_rows):
    traj = plan(vehicle("remus"), [W(0, 0, 0, 10), W(100, 60, 80, 10)])
    assert_rows(traj, [(0, 0, 0, 10, "go straight"), (100, 60, 80, 10, "stop")])
    assert traj.energy == pytest.approx(45 * 100**3 / 100**2, rel=1e-12)
    assert traj.attitude([0, 50, 100])[:, 1] == pytest.approx(0.0, abs=1e-15)


def test_remus_paper_scenario_overshoot(vehicle, plan, assert_rows):
    """(0,0,0)@0 -> (15,0,40)@200: p = atan2(40,15) = 1.212 > 1.05. Set pitch 3.5 s, dive
    at max pitch and cruise speed to z=40 (40/tan(1.05) = 22.945 m ahead), reset pitch
    3.5 s, turn by pi, come back 7.945 m: 6 waypoints, about 10978.2 J."""
    run = 40 / math.sin(MP)
    xb = 40 / math.tan(MP)
    tb = HOLD + run / VC
    tc = tb + HOLD
    td = tc + TURN_PI
    traj = plan(vehicle("remus"), paper_mission("remus"))
    assert len(traj.waypoints) == 6
    assert_rows(traj, [(0, 0, 0, 0, "set pitch"), (HOLD, 0, 0, 0, "go straight"),
                       (tb, xb, 0, 40, "set pitch"), (tc, xb, 0, 40, "set yaw"),
                       (td, xb, 0, 40, "go straight"), (200, 15, 0, 40, "stop")])
    e = K * VC**3 * (run / VC) + K * (xb - 15) ** 3 / (200 - td) ** 2
    assert traj.energy == pytest.approx(e, rel=1e-12)
    assert traj.energy == pytest.approx(10978.2, abs=0.05)
    att = traj.attitude([0, HOLD / 2, HOLD, tb, tb + HOLD / 2, tc, tc + TURN_PI / 2, td, 200])
    assert att[:, 1] == pytest.approx([0, MP / 2, MP, MP, MP / 2, 0, 0, 0, 0], abs=1e-12)
    assert att[:-2, 0] == pytest.approx([0, 0, 0, 0, 0, 0, math.pi / 2], abs=1e-12)
    assert abs(att[-2, 0]) == pytest.approx(math.pi, abs=1e-12)  # +-pi: same heading


@pytest.mark.parametrize(("p0", "p1", "T"), [
    ((0.0, 0.0, 40.0), (15.0, 0.0, 0.0), 200.0),     # rise outside the cone: pitch -1.05
    ((2.0, 1.0, 10.0), (8.0, 9.0, 60.0), 150.0),     # h = 10 along atan2(4, 3), dz = 50
])
def test_outside_cone_overshoot_general(vehicle, plan, assert_rows, p0, p1, T):
    dz = p1[2] - p0[2]
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    h = math.hypot(dx, dy)
    assert abs(math.atan2(dz, h)) > MP
    run_h = abs(dz) / math.tan(MP)
    bx, by = p0[0] + run_h * dx / h, p0[1] + run_h * dy / h
    tb = HOLD + abs(dz) / math.sin(MP) / VC
    tc, td = tb + HOLD, tb + HOLD + TURN_PI
    traj = plan(vehicle("remus"), [W(0, *p0), W(T, *p1)])
    assert_rows(traj, [(0, *p0, "set pitch"), (HOLD, *p0, "go straight"),
                       (tb, bx, by, p1[2], "set pitch"), (tc, bx, by, p1[2], "set yaw"),
                       (td, bx, by, p1[2], "go straight"), (T, *p1, "stop")])
    e = K * VC**2 * abs(dz) / math.sin(MP) + K * (run_h - h) ** 3 / (T - td) ** 2
    assert traj.energy == pytest.approx(e, rel=1e-12)
    assert traj.attitude(HOLD)[0, 1] == pytest.approx(math.copysign(MP, dz), abs=1e-12)


@pytest.mark.parametrize("ratio", [1.0001, 1.01, 1.2, 2.0, 10.0, 1e3])
def test_outside_cone_always_overshoots(vehicle, plan, ratio):
    """Outside the cone, |dz|/h > tan(max_pitch), so the horizontal run at max pitch,
    |dz|/tan(max_pitch), is always longer than h: the stop is always behind the vehicle
    at the bottom and it turns by pi (docs/models.md §2, the torpedo rule outside the cone:
    "an overshoot is a turn of pi"). An undershoot -- run < h, continue without turning --
    cannot happen for a single leg."""
    dz = 40.0
    h = dz / (math.tan(MP) * ratio)
    T = 1000.0
    traj = plan(vehicle("remus"), [W(0, 0, 0, 0), W(T, h, 0, dz)])
    assert traj.actions == ["set pitch", "go straight", "set pitch", "set yaw",
                            "go straight", "stop"]
    assert traj.waypoints[2].x == pytest.approx(dz / math.tan(MP), rel=1e-12)
    assert traj.waypoints[2].x > h
    assert traj.waypoints[4].t - traj.waypoints[3].t == pytest.approx(TURN_PI, rel=1e-12)


def test_outside_cone_landing_on_the_stop_holds_without_turning(vehicle, plan, assert_rows):
    """Right at the cone's edge (|p| above max_pitch by rounding) the dive lands on the
    stop (within 1e-9 m): no turn and no final run; the leg ends with a hold."""
    h = 15.0
    dz = h * math.tan(MP) * (1 + 1e-11)
    assert math.atan2(dz, h) > MP
    tb = HOLD + dz / math.sin(MP) / VC
    traj = plan(vehicle("remus"), [W(0, 0, 0, 0), W(100, h, 0, dz)])
    assert_rows(traj, [(0, 0, 0, 0, "set pitch"), (HOLD, 0, 0, 0, "go straight"),
                       (tb, h, 0, dz, "set pitch"), (tb + HOLD, h, 0, dz, "hold"),
                       (100, h, 0, dz, "stop")], t_abs=1e-9, p_abs=1e-8)
    assert traj.energy == pytest.approx(K * VC**2 * dz / math.sin(MP), rel=1e-9)


@pytest.mark.parametrize(("z0", "z1"), [(10.0, 50.0), (60.0, 5.0)])
def test_pure_vertical_leg(vehicle, plan, assert_rows, z0, z1):
    """h = 0: set max pitch, dive/climb along the current heading (0 here: every
    waypoint is on one vertical) to the stop depth, reset, turn by pi, come back."""
    dz = z1 - z0
    xb = abs(dz) / math.tan(MP)
    tb = HOLD + abs(dz) / math.sin(MP) / VC
    tc, td = tb + HOLD, tb + HOLD + TURN_PI
    traj = plan(vehicle("remus"), [W(0, 0, 0, z0), W(100, 0, 0, z1)])
    assert_rows(traj, [(0, 0, 0, z0, "set pitch"), (HOLD, 0, 0, z0, "go straight"),
                       (tb, xb, 0, z1, "set pitch"), (tc, xb, 0, z1, "set yaw"),
                       (td, xb, 0, z1, "go straight"), (100, 0, 0, z1, "stop")])
    e = K * VC**2 * abs(dz) / math.sin(MP) + K * xb**3 / (100 - td) ** 2
    assert traj.energy == pytest.approx(e, rel=1e-12)
    assert traj.attitude(HOLD)[0, 1] == pytest.approx(math.copysign(MP, dz), abs=1e-12)


def test_pure_vertical_leg_follows_the_carried_heading(vehicle, plan, assert_rows):
    """A vertical leg after a leg heading +y dives along +y and comes back along -y."""
    xb = 20 / math.tan(MP)
    t1 = 50.0
    tb = t1 + HOLD + 20 / math.sin(MP) / VC
    tc, td = tb + HOLD, tb + HOLD + TURN_PI
    traj = plan(vehicle("remus"), [W(0, 0, 0, 10), W(t1, 0, 50, 10), W(150, 0, 50, 30)])
    assert_rows(traj, [(0, 0, 0, 10, "go straight"), (t1, 0, 50, 10, "set pitch"),
                       (t1 + HOLD, 0, 50, 10, "go straight"),
                       (tb, 0, 50 + xb, 30, "set pitch"), (tc, 0, 50 + xb, 30, "set yaw"),
                       (td, 0, 50 + xb, 30, "go straight"), (150, 0, 50, 30, "stop")])
    assert traj.attitude(150)[0, 0] == pytest.approx(-math.pi / 2, abs=1e-12)


def test_set_pitch_hold_uses_the_max_pitch_rate(vehicle, plan):
    """Inside the cone the pitch ramps at exactly max_pitch_rate."""
    p = math.atan2(30, 40)
    traj = plan(vehicle("remus"), [W(0, 0, 0, 0), W(60, 40, 0, 30)])
    ts = [0.1, 0.5, 1.0, 2.0]
    assert traj.attitude(ts)[:, 1] == pytest.approx([Q * t for t in ts], abs=1e-12)
    assert p / Q > 2.0
