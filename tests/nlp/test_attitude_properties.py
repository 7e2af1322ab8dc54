"""Property tests: on random missions of every bundled vehicle, in still water and in a
uniform current, whatever ``plan`` returns flies its own attitude (docs/models.md §4.1):
no attitude on a moving segment lies more than ``heading_align`` outside the courses of
that segment and of the segments it meets, and flown by dead reckoning from that
attitude and its speed through the water the plan stays within 1 % of its path length
of its own path. The missions are those of ``test_nlp_properties.py``."""

from __future__ import annotations

import warnings

from hypothesis import assume, given
from hypothesis import strategies as st

import auvopt
from auvopt import Environment, UniformCurrent
from auvopt.analysis.reckoning import dead_reckon
from tests.attitude_checks import max_off_course
from tests.nlp.test_nlp_properties import SETTINGS, load, random_mission, timed

ALIGN = 1e-4  # Tolerances.heading_align [rad]


def _check(name: str, wps: list[auvopt.Waypoint], env: Environment | None) -> None:
    veh = load(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", auvopt.PlanWarning)
        try:
            traj = auvopt.plan(veh, wps, environment=env, max_wall_time=30.0)
        except (auvopt.InfeasibleMission, auvopt.SolverError):
            assume(False)
            return
    assert auvopt.verify.verify(veh, traj, wps, environment=env,
                                allowed_pitch_jumps=traj.lumped_pitch_resets).passed
    assert max_off_course(traj, veh, env) <= ALIGN
    dr = dead_reckon(traj, veh, env)
    assert dr.max_miss <= 0.01 * dr.path_length + 1e-6, (dr.max_miss, dr.path_length)


@SETTINGS
@given(case=random_mission())
def test_random_plans_fly_their_attitude_in_still_water(case) -> None:
    name, pts, slack = case
    wps = timed(load(name), pts, slack)
    assume(wps is not None)
    _check(name, wps, None)


@SETTINGS
@given(case=random_mission(), cx=st.floats(-0.1, 0.1), cy=st.floats(-0.1, 0.1))
def test_random_plans_fly_their_attitude_in_a_current(case, cx: float, cy: float) -> None:
    name, pts, slack = case
    wps = timed(load(name), pts, slack)
    assume(wps is not None)
    _check(name, wps, Environment(current=UniformCurrent(cx, cy, 0.0)))
