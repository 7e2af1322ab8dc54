"""Teams (docs/teams.md): members planned in turn, each kept clear of and in range of the
earlier members' final plans; every condition checked again on the final set."""

from __future__ import annotations

import numpy as np
import pytest

import auvopt
from auvopt import Waypoint
from auvopt.errors import InfeasibleMission, InvalidInput, SolverError
from auvopt.nlp.team import check_team

T = np.linspace(0.0, 300.0, 3001)
EAST = [Waypoint(0.0, 0, 0, 10), Waypoint(300.0, 200, 0, 10)]
NORTH = [Waypoint(0.0, 100, -100, 10), Waypoint(300.0, 100, 100, 10)]
#: a detour to the north-west: 293 m from EAST's straight plan at t = 150 s
DETOUR = [Waypoint(0.0, 0, 0, 10), Waypoint(150.0, -150, 150, 10), Waypoint(300.0, 0, 100, 10)]


@pytest.fixture(scope="module")
def remus() -> auvopt.Vehicle:
    return auvopt.load_vehicle("remus")


def _gap(a: auvopt.Trajectory, b: auvopt.Trajectory) -> np.ndarray:
    return np.linalg.norm(a.positions(T) - b.positions(T), axis=1)


def test_crossing_members_keep_their_separation(remus: auvopt.Vehicle) -> None:
    """Two legs that cross at the same instant: alone they meet (0 m apart at t = 150 s);
    as a team the second passes the first 20 m clear at every dense sample."""
    alone = [auvopt.plan(remus, EAST), auvopt.plan(remus, NORTH)]
    assert _gap(*alone).min() < 1e-6
    members = [(remus, EAST), (remus, NORTH)]
    team = auvopt.plan_team(members, separation=20.0)
    assert _gap(*team.trajectories).min() >= 20.0 - 1e-4
    assert all(r.passed for r in check_team(members, team))
    assert team.energy == pytest.approx(sum(t.energy for t in team.trajectories), rel=1e-15)
    # the first member is planned as if alone; the second pays for the detour
    assert team.trajectories[0].energy == pytest.approx(alone[0].energy, rel=1e-12)
    assert team.trajectories[1].energy >= alone[1].energy * (1.0 - 1e-9)
    assert team.energy > sum(t.energy for t in alone) * 1.001


def test_a_link_bends_the_later_member(remus: auvopt.Vehicle) -> None:
    """A 250 m link: the member planned second stays within range of the first's final
    plan; in the other order the detour's pinned waypoint is out of the first plan's
    range, and that is no proof for the team (a SolverError, not InfeasibleMission)."""
    alone = [auvopt.plan(remus, DETOUR), auvopt.plan(remus, EAST)]
    assert _gap(*alone).max() > 290.0
    members = [(remus, DETOUR), (remus, EAST)]
    team = auvopt.plan_team(members, links=[(0, 1, 250.0)])
    assert _gap(*team.trajectories).max() <= 250.0 + 1e-4
    assert all(r.passed for r in check_team(members, team))
    with pytest.raises(SolverError, match="no proof for the team"):
        auvopt.plan_team(members[::-1], links=[(0, 1, 250.0)])


def test_check_team_catches_a_broken_condition(remus: auvopt.Vehicle) -> None:
    members = [(remus, EAST), (remus, NORTH)]
    alone = auvopt.TeamPlan((auvopt.plan(remus, EAST), auvopt.plan(remus, NORTH)), 20.0, ())
    reports = check_team(members, alone)
    assert not reports[0].passed and not reports[1].passed
    assert {v.name for v in reports[1].violations} == {"separation from member 0"}


def test_members_pinned_too_close_or_too_far_is_a_proof(remus: auvopt.Vehicle) -> None:
    near = [Waypoint(0.0, 3, 0, 10), Waypoint(300.0, 200, 50, 10)]
    with pytest.raises(InfeasibleMission, match="proof: both are pinned") as err:
        auvopt.plan_team([(remus, EAST), (remus, near)], separation=5.0)
    assert err.value.limit == "separation" and err.value.value == pytest.approx(3.0)
    with pytest.raises(InfeasibleMission, match="beyond the link range") as err:
        auvopt.plan_team([(remus, EAST), (remus, NORTH)], links=[(1, 0, 100.0)])
    assert err.value.limit == "link"


def test_a_team_without_conditions_is_its_members_plans(remus: auvopt.Vehicle) -> None:
    team = auvopt.plan_team([(remus, EAST), (remus, NORTH)])
    assert len(team) == 2
    for traj, mission in zip(team.trajectories, (EAST, NORTH)):
        assert traj.energy == pytest.approx(auvopt.plan(remus, mission).energy, rel=1e-12)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"members": []}, "non-empty sequence"),
    ({"members": [("remus", EAST)]}, r"members\[0\]\[0\] must be an auvopt.Vehicle"),
    ({"separation": -1.0}, "separation must be >= 0"),
    ({"links": [(0, 0, 10.0)]}, "cannot link to itself"),
    ({"links": [(0, 2, 10.0)]}, r"j = 2 must be a member index in 0..1"),
    ({"links": [(0, 1, 0.0)]}, "max_range must be > 0"),
    ({"links": [(0, 1)]}, r"links\[0\] must be \(i, j, max_range\)"),
])
def test_bad_input_is_named(remus: auvopt.Vehicle, kwargs: dict, match: str) -> None:
    args = {"members": [(remus, EAST), (remus, NORTH)], **kwargs}
    with pytest.raises(InvalidInput, match=match):
        auvopt.plan_team(args.pop("members"), **args)
