"""The attitude an NLP plan reports is the one it flies (docs/models.md §4.1).

The cases a user met: a Remus and a Typhoon flying east then north, the pitch of a
Remus mission-file plan in a current, the documented CMEMS plan. Each plan's attitude
must stay between the courses of neighbouring chords (``max_off_course``, measured
independently of ``auvopt.verify``), and flown by dead reckoning from that attitude it
must stay within 1 % of its path length of its own path; the node-valued attitude the
NLP's states give fails ``verify`` by name and drifts off.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import auvopt
from auvopt import Environment, UniformCurrent, Waypoint
from auvopt.analysis.reckoning import dead_reckon
from auvopt.nlp.attitude import flown_knots, flown_nodes
from auvopt.verify import verify
from tests.attitude_checks import max_off_course, node_valued
from tests.problems import bundled

ALIGN = 1e-4  # Tolerances.heading_align [rad]
EAST_NORTH = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(400.0, 200.0, 0.0, 0.0),
              Waypoint(800.0, 200.0, 200.0, 0.0)]


def test_flown_nodes_of_an_alternating_chain_are_the_course() -> None:
    # start at 0 on a chord heading north: the node chain alternates 0, pi, 0, ...
    course = np.pi / 2
    chain = np.array([0.0, np.pi, 0.0, np.pi, 0.0])
    mids, nodes = flown_nodes(chain)
    assert mids == pytest.approx([course] * 4, abs=1e-15)
    assert nodes == pytest.approx([0.0, course, course, course, course], abs=1e-15)


def test_flown_knots_interleave_nodes_and_mid_times() -> None:
    t = np.array([0.0, 10.0, 20.0])
    k = flown_knots(t, np.array([0.0, 0.2, 1.0]), pitch=np.array([0.0, 0.1, 0.1]))
    assert k[:, 0] == pytest.approx([0.0, 5.0, 10.0, 15.0, 20.0])
    # mids 0.1, 0.6; the inner node 0.2 lies between them; the last node holds 0.6
    assert k[:, 1] == pytest.approx([0.0, 0.1, 0.2, 0.6, 0.6])
    assert k[:, 2] == pytest.approx([0.0, 0.05, 0.1, 0.1, 0.1])


def test_flown_knots_of_a_glider_jump_the_pitch_at_nodes_only() -> None:
    t = np.array([0.0, 10.0, 20.0])
    k = flown_knots(t, np.array([0.0, 0.0, 0.0]), pitch_per_interval=np.array([0.3, -0.3]))
    assert k[:, 0] == pytest.approx([0.0, 5.0, 10.0, 10.0, 15.0, 20.0])
    assert k[:, 2] == pytest.approx([0.3, 0.3, 0.3, -0.3, -0.3, -0.3])


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=12),
       st.lists(st.floats(0.5, 20.0), min_size=11, max_size=11))
def test_flown_nodes_turn_no_faster_than_the_chain_and_stay_between(values: list[float],
                                                                    steps: list[float]
                                                                    ) -> None:
    a = np.array(values)
    h = np.array(steps[:len(a) - 1])
    mids, nodes = flown_nodes(a)
    # every half-interval turns by at most what the node chain turned it (rates)
    assert np.all(np.abs(mids - nodes[:-1]) <= np.abs(mids - a[:-1]) + 1e-12)
    assert np.all(np.abs(nodes[1:] - mids) <= np.abs(a[1:] - mids) + 1e-12)
    inner = nodes[1:-1]
    assert np.all(inner >= np.minimum(mids[:-1], mids[1:]) - 1e-12)
    assert np.all(inner <= np.maximum(mids[:-1], mids[1:]) + 1e-12)
    assert h.shape == (len(a) - 1,)


@pytest.mark.parametrize("name", ["remus", "typhoon"])
def test_east_then_north_flies_its_course(name: str) -> None:
    vehicle = bundled(name)
    traj = auvopt.plan(vehicle, EAST_NORTH)
    assert str(traj.status) == "optimal"
    assert verify(vehicle, traj, EAST_NORTH).passed
    assert max_off_course(traj, vehicle) <= ALIGN
    # the north leg reports the course (1.571 rad) at every sample, not 0.07 / 3.07
    t = np.linspace(420.0, 780.0, 361)
    assert traj.attitude(t)[:, 0] == pytest.approx(np.pi / 2, abs=2e-3)
    dr = dead_reckon(traj, vehicle)
    assert dr.path_length == pytest.approx(400.0, rel=1e-5)
    assert dr.relative_miss <= 0.01


@pytest.mark.parametrize("name", ["remus", "typhoon"])
def test_the_node_valued_attitude_fails_verify_and_drifts(name: str) -> None:
    vehicle = bundled(name)
    traj = node_valued(auvopt.plan(vehicle, EAST_NORTH))
    names = {v.name for v in verify(vehicle, traj, EAST_NORTH).violations}
    assert "yaw_course" in names
    assert max_off_course(traj, vehicle) > 1.0  # about 86 degrees off on the north leg
    assert dead_reckon(traj, vehicle).max_miss > 10.0


def test_remus_mission_file_plan_in_a_current_pitches_along_its_path(tmp_path) -> None:
    from auvopt.cli.mission_file import read_mission

    path = tmp_path / "leg.toml"
    path.write_text('current = "0,0.2,0"\n[options]\nplanner = "nlp"\n'
                    "[[waypoint]]\nt = 0\nx = 0\ny = 0\nz = 0\n"
                    "[[waypoint]]\nt = 200\nx = 15\ny = 0\nz = 40\n")
    mission = read_mission(path)
    env = Environment(current=UniformCurrent(0.0, 0.2, 0.0))
    remus = bundled("remus")
    traj = auvopt.plan(remus, list(mission.waypoints), environment=env)
    assert verify(remus, traj, list(mission.waypoints), environment=env).passed
    assert max_off_course(traj, remus, env) <= ALIGN
    assert dead_reckon(traj, remus, env).relative_miss <= 0.01


@pytest.mark.timeout(300)
def test_documented_cmems_plan_descends_with_a_steady_pitch(tmp_path) -> None:
    from auvopt.scenarios import ocean

    ocean.write_cmems(tmp_path / "cmems.nc", hours=12)
    ocean.write_gebco(tmp_path / "gebco.nc")
    frame = auvopt.GeoFrame(43.40, 7.30)
    env = auvopt.load_ocean(tmp_path / "cmems.nc", tmp_path / "gebco.nc", origin=frame,
                            start="2026-03-01T06:00Z", min_altitude=10.0)
    remus = bundled("remus")
    wps = frame.waypoints([(0.0, 43.40, 7.30, 5.0), (1800.0, 43.41, 7.315, 5.0)])
    traj = auvopt.plan(remus, wps, environment=env)
    assert verify(remus, traj, wps, environment=env).passed
    assert max_off_course(traj, remus, env) <= ALIGN
    assert dead_reckon(traj, remus, env).relative_miss <= 0.01


def test_yaw_energy_is_that_of_the_flown_knots() -> None:
    typhoon = bundled("typhoon").with_options(k_yaw=2.0)
    traj = auvopt.plan(typhoon, EAST_NORTH)
    report = verify(typhoon, traj, EAST_NORTH)
    assert report.passed
    assert traj.energy == pytest.approx(report.energy, rel=1e-9)
    assert traj.solver is not None


@pytest.mark.parametrize("solver", ["fatrop", "sqp-osqp"])
def test_other_back_ends_fly_their_course(solver: str) -> None:
    remus = bundled("remus")
    traj = auvopt.plan(remus, EAST_NORTH, solver=solver)
    assert verify(remus, traj, EAST_NORTH).passed
    assert max_off_course(traj, remus) <= ALIGN
    assert dead_reckon(traj, remus).relative_miss <= 0.01


def test_a_replan_from_a_state_off_course_turns_onto_it() -> None:
    from auvopt import VehicleState, replan

    remus = bundled("remus")
    traj = auvopt.plan(remus, EAST_NORTH)
    p = traj.positions([500.0])[0]
    # the vehicle is on the north leg but pointing 0.5 rad off it: the pinned start yaw
    state = VehicleState(*p, yaw=np.pi / 2 + 0.5, pitch=0.0, speed=0.5)
    new = replan(traj, 500.0, state, vehicle=remus, mission=EAST_NORTH)
    assert new.attitude([500.0])[0, 0] == pytest.approx(np.pi / 2 + 0.5, abs=1e-9)
    assert max_off_course(new, remus) <= ALIGN
    assert dead_reckon(new, remus).relative_miss <= 0.01


def test_sweep_points_fly_their_course() -> None:
    typhoon = bundled("typhoon")
    start, stop = Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(None, 30.0, 40.0, 20.0)
    result = auvopt.tradeoff(typhoon, start, stop, [150.0, 200.0, 300.0], engine="serial")
    trajs = [t for t in result.trajectories if t is not None]
    assert len(trajs) == 3
    for traj in trajs:
        assert max_off_course(traj, typhoon) <= ALIGN
