"""Re-planning from the vehicle's state (:func:`auvopt.replan`, docs/replanning.md).

Reference values: the original plan's own energy (a re-plan at its start from its own
state is the same problem) and a cold plan of the same remaining mission (iterations).
Every re-plan is checked by the independent checker with the state's start attitude.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import pytest

import auvopt
from auvopt import InvalidInput, VehicleState, Waypoint
from auvopt.nlp.planner import Planner
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify import verify

from ..problems import paper_mission

KINDS = ("remus", "typhoon", "seaglider")


@pytest.fixture(scope="module")
def planned(vehicle: Callable[..., Vehicle]) -> dict[str, tuple[Vehicle, Trajectory]]:
    """The paper's mission planned for each kind (one planner per module)."""
    out = {}
    for name in KINDS:
        v = vehicle(name)
        out[name] = (v, auvopt.plan(v, paper_mission(name)))
    return out


def check_replan(v: Vehicle, traj: Trajectory, mission: list[Waypoint],
                 state: VehicleState) -> None:
    """``traj`` passes the checker against ``mission`` from the state's attitude."""
    report = verify(v, traj, mission, initial_attitude=(state.yaw, state.pitch),
                    initial_speed=state.speed)
    assert report.passed, "\n".join(str(x) for x in report.violations)


@pytest.mark.parametrize("name", KINDS)
def test_replan_at_the_start_from_its_own_state_reproduces_the_plan(
        planned: dict[str, tuple[Vehicle, Trajectory]], name: str) -> None:
    v, traj = planned[name]
    mission = paper_mission(name)
    state = VehicleState.from_trajectory(traj, 0.0, vehicle=v)
    again = auvopt.replan(traj, 0.0, state, vehicle=v, mission=mission)
    assert again.status.value in ("optimal", "acceptable")
    assert again.energy == pytest.approx(traj.energy, rel=1e-5)
    assert "old plan's remainder" in again.message
    check_replan(v, again, mission, state)


@pytest.mark.parametrize("name", KINDS)
def test_replan_after_a_displacement_starts_at_the_state_and_ends_on_time(
        planned: dict[str, tuple[Vehicle, Trajectory]], name: str) -> None:
    v, traj = planned[name]
    mission = paper_mission(name)
    t = 0.4 * float(mission[-1].t)  # type: ignore[arg-type]
    on_plan = VehicleState.from_trajectory(traj, t, vehicle=v)
    state = dataclasses.replace(on_plan, x=on_plan.x + 1.0, y=on_plan.y + 0.5)
    out = auvopt.replan(traj, t, state, vehicle=v, mission=mission)
    assert isinstance(out, Trajectory)
    assert out.waypoints[0] == Waypoint(t, *state.position)
    assert out.waypoints[-1] == mission[-1]
    assert out.end_time == mission[-1].t
    yaw0, pitch0 = out.attitude(t)[0]
    assert math.remainder(yaw0 - state.yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    if v.kind.value == "torpedo":
        assert pitch0 == pytest.approx(state.pitch, abs=1e-9)
    check_replan(v, out, [state.waypoint(t), mission[-1]], state)


@pytest.mark.parametrize("name", KINDS)
def test_the_warm_start_takes_no_more_iterations_than_a_cold_plan(
        planned: dict[str, tuple[Vehicle, Trajectory]], name: str) -> None:
    v, traj = planned[name]
    mission = paper_mission(name)
    t = 0.4 * float(mission[-1].t)  # type: ignore[arg-type]
    state = VehicleState.from_trajectory(traj, t, vehicle=v)
    warm = auvopt.replan(traj, t, state, vehicle=v, mission=mission)
    cold = auvopt.plan(v, [state.waypoint(t), mission[-1]])
    assert warm.solver is not None and cold.solver is not None
    assert warm.solver.iterations <= cold.solver.iterations


def test_the_planner_method_is_the_function(
        planned: dict[str, tuple[Vehicle, Trajectory]]) -> None:
    v, traj = planned["typhoon"]
    state = VehicleState.from_trajectory(traj, 50.0, vehicle=v)
    a = Planner().replan(traj, 50.0, state, vehicle=v, mission=paper_mission("typhoon"))
    b = auvopt.replan(traj, 50.0, state, vehicle=v, mission=paper_mission("typhoon"))
    assert a.energy == pytest.approx(b.energy, rel=1e-9)


def test_a_free_intermediate_waypoint_is_kept_free(vehicle: Callable[..., Vehicle]) -> None:
    v = vehicle("typhoon")
    mission = [Waypoint(0.0, 0, 0, 0), Waypoint(None, 10, 0, 5), Waypoint(300.0, 10, 10, 5)]
    traj = auvopt.plan(v, mission)
    state = VehicleState.from_trajectory(traj, 20.0, vehicle=v)
    out = auvopt.replan(traj, 20.0, state, vehicle=v, mission=mission)
    check_replan(v, out, [state.waypoint(20.0), *mission[1:]], state)


@pytest.mark.parametrize(("change", "needle"), [
    ({"speed": 9.0}, "state speed 9 m/s exceeds Remus's max_speed 2.3 m/s"),
    ({"z": 150.0}, "state depth z=150 m exceeds Remus's max_depth 100 m"),
    ({"z": -1.0}, "state depth z=-1 m is above the sea surface"),
    ({"pitch": 1.5}, "state pitch 1.5 rad exceeds Remus's max_pitch 1.05 rad"),
])
def test_a_state_outside_the_envelope_is_refused(
        planned: dict[str, tuple[Vehicle, Trajectory]], change: dict[str, float],
        needle: str) -> None:
    v, traj = planned["remus"]
    state = dataclasses.replace(VehicleState.from_trajectory(traj, 50.0), **change)
    with pytest.raises(InvalidInput, match=needle):
        auvopt.replan(traj, 50.0, state, vehicle=v, mission=paper_mission("remus"))


def test_the_envelope_of_a_state_has_the_verifiers_tolerances(
        planned: dict[str, tuple[Vehicle, Trajectory]]) -> None:
    """A state on a verified plan may sit a verifier's tolerance past a bound (a
    time-optimal plan at max_speed): it is accepted; past the tolerance it is not."""
    v = planned["remus"][0]
    tol = auvopt.verify.DEFAULT_TOLERANCES
    edge = VehicleState(0.0, 0.0, -0.5 * tol.depth, 0.0, 0.0,
                        v.max_speed * (1 + 0.5 * tol.speed_rtol))
    edge.check(v)
    with pytest.raises(InvalidInput, match=r"exceeds Remus's max_speed 2\.3 m/s"):
        dataclasses.replace(edge, speed=v.max_speed * (1 + 2 * tol.speed_rtol)).check(v)
    with pytest.raises(InvalidInput, match="above the sea surface"):
        dataclasses.replace(edge, z=-2 * tol.depth).check(v)


@pytest.mark.parametrize(("t", "needle"), [
    (-5.0, r"re-plan time t=-5 s is outside the mission \[0, 200\] s"),
    (250.0, r"re-plan time t=250 s is outside the mission \[0, 200\] s"),
    (200.0, "no mission waypoint is left after t=200 s"),
    (math.nan, "re-plan time t must be a finite number"),
])
def test_a_time_outside_the_mission_is_refused(
        planned: dict[str, tuple[Vehicle, Trajectory]], t: float, needle: str) -> None:
    v, traj = planned["remus"]
    state = VehicleState.from_trajectory(traj, 50.0)
    with pytest.raises(InvalidInput, match=needle):
        auvopt.replan(traj, t, state, vehicle=v, mission=paper_mission("remus"))


def test_bad_state_values_are_refused(
        planned: dict[str, tuple[Vehicle, Trajectory]]) -> None:
    v, traj = planned["remus"]
    with pytest.raises(InvalidInput, match=r"VehicleState\.yaw must be finite, got nan"):
        VehicleState(0.0, 0.0, 0.0, yaw=math.nan)
    with pytest.raises(InvalidInput, match=r"VehicleState\.speed must be >= 0 m/s, got -1"):
        VehicleState(0.0, 0.0, 0.0, speed=-1.0)
    with pytest.raises(InvalidInput, match="state must be a VehicleState, got tuple"):
        auvopt.replan(traj, 0.0, (0, 0, 0), vehicle=v,  # type: ignore[arg-type]
                      mission=paper_mission("remus"))


def test_with_acceleration_limits_the_start_speed_is_pinned(
        vehicle: Callable[..., Vehicle]) -> None:
    v = vehicle("remus", max_acceleration=0.05)
    mission = [Waypoint(0.0, 0, 0, 5), Waypoint(200.0, 200, 0, 5)]
    traj = auvopt.plan(v, mission)
    state = VehicleState.from_trajectory(traj, 60.0, vehicle=v)
    assert state.speed > 0.5
    out = auvopt.replan(traj, 60.0, state, vehicle=v, mission=mission)
    first = float(out.segment_velocities()[0, 0])
    assert first == pytest.approx(state.speed, abs=0.05 * 0.5 * (out.times[1] - 60.0) + 1e-6)
    check_replan(v, out, [state.waypoint(60.0), mission[-1]], state)
    assert not verify(v, out, [state.waypoint(60.0), mission[-1]]).passed  # not from rest


def test_the_time_objective_re_plans_the_earliest_arrival(
        planned: dict[str, tuple[Vehicle, Trajectory]]) -> None:
    v = planned["remus"][0]
    mission = paper_mission("remus")
    fast = auvopt.plan(v, mission, objective="time")
    t = 0.5 * fast.end_time
    state = VehicleState.from_trajectory(fast, t, vehicle=v)
    out = auvopt.replan(fast, t, state, vehicle=v, mission=mission, objective="time")
    assert out.end_time == pytest.approx(fast.end_time, rel=1e-6)
    check_replan(v, out, [state.waypoint(t), mission[-1].at(None)], state)


def test_the_state_speed_is_through_the_water(vehicle: Callable[..., Vehicle]) -> None:
    v = vehicle("remus")
    env = auvopt.Environment(current=auvopt.UniformCurrent(0.3, 0.0))
    mission = [Waypoint(0.0, 0, 0, 5), Waypoint(100.0, 100, 0, 5)]
    traj = auvopt.plan(v, mission, environment=env)
    ground = VehicleState.from_trajectory(traj, 50.0, vehicle=v)
    water = VehicleState.from_trajectory(traj, 50.0, vehicle=v, environment=env)
    assert ground.speed == pytest.approx(1.0, rel=1e-3)  # 100 m in 100 s, at constant speed
    assert water.speed == pytest.approx(0.7, rel=1e-3)   # with 0.3 m/s of current behind
