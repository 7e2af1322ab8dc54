"""Dead reckoning of a plan from its own attitude (``auvopt.analysis.reckoning``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvopt
from auvopt import Environment, InvalidInput, UniformCurrent, Waypoint
from auvopt.analysis.reckoning import dead_reckon
from auvopt.trajectory import Status, Trajectory
from tests.problems import REMUS, TYPHOON


def _traj(points: list[tuple[float, float, float, float]],
          knots: list[tuple[float, float, float]], vehicle: str = "Remus") -> Trajectory:
    wps = [Waypoint(*p) for p in points]
    return Trajectory(waypoints=wps, actions=["go straight"] * (len(wps) - 1) + ["stop"],
                      energy=0.0, status=Status.OPTIMAL, vehicle=vehicle, planner="nlp",
                      attitude_knots=np.array(knots, dtype=float))


def test_a_straight_transit_on_its_heading_is_reckoned_exactly() -> None:
    pitch = math.atan2(40.0, 30.0)
    traj = _traj([(0.0, 0.0, 0.0, 0.0), (100.0, 0.0, 30.0, 40.0)],
                 [(0.0, math.pi / 2, pitch), (100.0, math.pi / 2, pitch)])
    dr = dead_reckon(traj, REMUS)
    assert dr.path_length == pytest.approx(50.0, rel=1e-12)
    assert dr.max_miss == pytest.approx(0.0, abs=1e-9)
    assert dr.positions[-1] == pytest.approx([0.0, 30.0, 40.0], abs=1e-9)


def test_a_heading_off_by_a_constant_angle_misses_by_the_chord() -> None:
    # 100 m north flown at a yaw 0.1 rad off: the miss is 2 sin(0.05) * 100 m
    traj = _traj([(0.0, 0.0, 0.0, 5.0), (100.0, 0.0, 100.0, 5.0)],
                 [(0.0, math.pi / 2 + 0.1, 0.0), (100.0, math.pi / 2 + 0.1, 0.0)])
    assert dead_reckon(traj, REMUS).max_miss == pytest.approx(200 * math.sin(0.05), rel=1e-9)
    assert dead_reckon(traj, REMUS).relative_miss == pytest.approx(2 * math.sin(0.05))


def test_a_hover_vehicle_heaves_apart_from_its_heading() -> None:
    # a Typhoon rising 20 m while it surges 30 m east: pitch 0, the heave separate
    traj = _traj([(0.0, 0.0, 0.0, 40.0), (100.0, 30.0, 0.0, 20.0)],
                 [(0.0, 0.0, 0.0), (100.0, 0.0, 0.0)], vehicle="Typhoon")
    dr = dead_reckon(traj, TYPHOON)
    assert dr.max_miss == pytest.approx(0.0, abs=1e-9)


def test_a_uniform_current_is_added_to_the_water_velocity() -> None:
    # ground 100 m east in 100 s in a 0.5 m/s northward current: the hull crabs
    crab = math.atan2(-0.5, 1.0)
    traj = _traj([(0.0, 0.0, 0.0, 5.0), (100.0, 100.0, 0.0, 5.0)],
                 [(0.0, crab, 0.0), (100.0, crab, 0.0)])
    env = Environment(current=UniformCurrent(0.0, 0.5, 0.0))
    assert dead_reckon(traj, REMUS, env).max_miss == pytest.approx(0.0, abs=1e-9)
    assert dead_reckon(traj, REMUS).max_miss > 40.0  # without the current it goes astray


def test_the_baseline_is_reckoned_onto_its_path() -> None:
    mission = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(400.0, 200.0, 0.0, 10.0),
               Waypoint(800.0, 200.0, 200.0, 0.0)]
    for vehicle in (REMUS, TYPHOON):
        base = auvopt.check_path(vehicle, mission)
        assert dead_reckon(base, vehicle).max_miss == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("steps", [0, -1, 2.5, True])
def test_bad_steps_are_refused(steps: object) -> None:
    traj = _traj([(0.0, 0.0, 0.0, 5.0), (10.0, 1.0, 0.0, 5.0)], [(0.0, 0.0, 0.0)])
    with pytest.raises(InvalidInput, match="steps must be an int >= 1"):
        dead_reckon(traj, REMUS, steps=steps)  # type: ignore[arg-type]
