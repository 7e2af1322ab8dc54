"""The public entry points refuse arguments of the wrong type, or in the wrong order,
with one library error naming the argument and what it got."""

from __future__ import annotations

import pytest

import auvopt
from auvopt import InvalidInput, Waypoint
from auvopt.verify import verify
from tests.problems import bundled

MISSION = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(200.0, 15.0, 0.0, 40.0)]


@pytest.fixture(scope="module")
def plan() -> auvopt.Trajectory:
    return auvopt.check_path(bundled("remus"), MISSION)


def test_verify_with_its_arguments_swapped(plan: auvopt.Trajectory) -> None:
    with pytest.raises(InvalidInput, match=r"trajectory must be a Trajectory .* got list; "
                                           r"the order is verify\(vehicle, trajectory, "
                                           r"mission\)"):
        verify(bundled("remus"), MISSION, plan)  # type: ignore[arg-type]


def test_verify_with_a_vehicle_name(plan: auvopt.Trajectory) -> None:
    with pytest.raises(InvalidInput, match=r"vehicle must be a Vehicle "
                                           r"\(auvopt.load_vehicle\), got str"):
        verify("remus", plan, MISSION)  # type: ignore[arg-type]


def test_verify_with_a_trajectory_for_the_mission(plan: auvopt.Trajectory) -> None:
    with pytest.raises(InvalidInput, match=r"mission must be a sequence of >= 2 Waypoint"):
        verify(bundled("remus"), plan, plan)  # type: ignore[arg-type]


@pytest.mark.parametrize("call", [
    lambda: auvopt.plan("remus", MISSION),  # type: ignore[arg-type]
    lambda: auvopt.check_path("remus", MISSION),  # type: ignore[arg-type]
    lambda: auvopt.tradeoff("remus", MISSION[0], MISSION[1], [300.0]),  # type: ignore[arg-type]
])
def test_planners_with_a_vehicle_name(call) -> None:
    with pytest.raises(InvalidInput, match=r"vehicle must be a Vehicle "
                                           r"\(auvopt.load_vehicle\), got str"):
        call()
