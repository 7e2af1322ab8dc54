"""``verify`` holds the attitude to the courses at every sample (docs/models.md §6):
``yaw_course`` and ``pitch_course``, on hand-built trajectories whose answer is known."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvopt
from auvopt import Waypoint
from auvopt.trajectory import Status, Trajectory
from auvopt.verify import verify
from tests.problems import REMUS, SEAGLIDER, TYPHOON

NORTH = math.pi / 2


def _traj(vehicle: auvopt.Vehicle, points: list[tuple[float, float, float, float]],
          knots: list[tuple[float, float, float]]) -> Trajectory:
    """A trajectory priced as the verifier prices it (so only the attitude can fail)."""
    wps = [Waypoint(*p) for p in points]
    draft = Trajectory(waypoints=wps, actions=["go straight"] * (len(wps) - 1) + ["stop"],
                       energy=0.0, status=Status.OPTIMAL, vehicle=vehicle.name,
                       planner="nlp", attitude_knots=np.array(knots, dtype=float))
    energy = verify(vehicle, draft, [wps[0], wps[-1]]).energy
    return Trajectory(waypoints=wps, actions=draft.actions, energy=energy,
                      status=Status.OPTIMAL, vehicle=vehicle.name, planner="nlp",
                      attitude_knots=np.array(knots, dtype=float))


def _names(vehicle: auvopt.Vehicle, traj: Trajectory) -> set[str]:
    wps = traj.waypoints
    return {v.name for v in verify(vehicle, traj, [wps[0], wps[-1]]).violations}


NORTH_LEG = [(0.0, 0.0, 0.0, 5.0), (10.0, 0.0, 5.0, 5.0), (20.0, 0.0, 10.0, 5.0)]


def test_a_heading_on_its_course_passes() -> None:
    traj = _traj(TYPHOON, NORTH_LEG, [(0.0, NORTH, 0.0), (20.0, NORTH, 0.0)])
    assert verify(TYPHOON, traj, [traj.waypoints[0], traj.waypoints[-1]]).passed


def test_a_zigzag_that_is_right_only_at_mid_times_fails_by_name() -> None:
    # yaw 0.2 off, then 0.2 off the other way: on course at each mid time (5 s, 15 s)
    knots = [(0.0, NORTH - 0.2, 0.0), (10.0, NORTH + 0.2, 0.0), (20.0, NORTH - 0.2, 0.0)]
    traj = _traj(TYPHOON, NORTH_LEG, knots)
    report = verify(TYPHOON, traj, [traj.waypoints[0], traj.waypoints[-1]])
    names = [v.name for v in report.violations]
    assert "yaw_course" in names and "heading_align" not in names
    worst = max(v.value - v.bound for v in report.violations if v.name == "yaw_course")
    assert worst == pytest.approx(0.2, abs=1e-6)
    assert "the courses of segment" in str(report.violations[names.index("yaw_course")])


def test_a_turn_between_two_courses_passes_and_one_past_them_fails() -> None:
    pts = [(0.0, 0.0, 0.0, 5.0), (10.0, 10.0, 0.0, 5.0), (20.0, 10.0, 10.0, 5.0)]
    between = [(0.0, 0.0, 0.0), (5.0, 0.0, 0.0), (15.0, NORTH, 0.0), (20.0, NORTH, 0.0)]
    assert "yaw_course" not in _names(TYPHOON, _traj(TYPHOON, pts, between))
    past = [(0.0, 0.0, 0.0), (5.0, 0.0, 0.0), (10.0, NORTH + 0.3, 0.0), (15.0, NORTH, 0.0),
            (20.0, NORTH, 0.0)]
    assert "yaw_course" in _names(TYPHOON, _traj(TYPHOON, pts, past))


def test_a_hold_is_where_the_vehicle_turns() -> None:
    # east, hold while turning north, north: the baseline's rotate-in-place
    pts = [(0.0, 0.0, 0.0, 5.0), (10.0, 10.0, 0.0, 5.0), (20.0, 10.0, 0.0, 5.0),
           (30.0, 10.0, 10.0, 5.0)]
    knots = [(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (15.0, NORTH, 0.0), (30.0, NORTH, 0.0)]
    assert "yaw_course" not in _names(TYPHOON, _traj(TYPHOON, pts, knots))


def test_a_torpedo_pitch_swing_fails_by_name() -> None:
    # a level run with the pitch 0.1 down, then 0.1 up: level at the mid times only
    pts = [(0.0, 0.0, 0.0, 5.0), (10.0, 10.0, 0.0, 5.0), (20.0, 20.0, 0.0, 5.0)]
    knots = [(0.0, 0.0, 0.0), (5.0, 0.0, 0.0), (10.0, 0.0, 0.1), (20.0, 0.0, -0.1)]
    assert "pitch_course" in _names(REMUS, _traj(REMUS, pts, knots))


def test_a_glider_pitch_jumps_at_nodes_only() -> None:
    v = 0.3
    dz = v * math.sin(0.4) * 100.0
    dx = v * math.cos(0.4) * 100.0
    pts = [(0.0, 0.0, 0.0, 0.0), (100.0, dx, 0.0, dz), (200.0, 2 * dx, 0.0, 0.0)]
    jumps = [(0.0, 0.0, 0.4), (100.0, 0.0, 0.4), (100.0, 0.0, -0.4), (200.0, 0.0, -0.4)]
    assert "pitch_course" not in _names(SEAGLIDER, _traj(SEAGLIDER, pts, jumps))
    # on the climb's first half the pitch may still be the dive's; past its mid time not
    late = [(0.0, 0.0, 0.4), (180.0, 0.0, 0.4), (180.0, 0.0, -0.4), (200.0, 0.0, -0.4)]
    assert "pitch_course" in _names(SEAGLIDER, _traj(SEAGLIDER, pts, late))


@pytest.mark.parametrize("vehicle", [TYPHOON, REMUS])
def test_the_rule_based_baseline_passes(vehicle: auvopt.Vehicle) -> None:
    mission = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(400.0, 200.0, 0.0, 10.0),
               Waypoint(800.0, 200.0, 200.0, 0.0), Waypoint(1200.0, 0.0, 0.0, 20.0)]
    base = auvopt.check_path(vehicle, mission)
    report = verify(vehicle, base, mission, allowed_pitch_jumps=base.lumped_pitch_resets)
    assert report.passed, [str(v) for v in report.violations]
