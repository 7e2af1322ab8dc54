"""Every format that writes a heading writes the one the plan flies (docs/models.md §4.1):
the ROS ``nav_msgs/Path`` orientations and the CSV/JSON yaw of a Remus plan that goes east
200 m, then north 200 m, lie between the courses of the chords that meet at each pose."""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pytest

import auvopt
from auvopt import Waypoint
from auvopt.output.formats import export
from auvopt.trajectory import Trajectory
from tests.problems import bundled

EAST_NORTH = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(400.0, 200.0, 0.0, 0.0),
              Waypoint(800.0, 200.0, 200.0, 0.0)]
ALIGN = 2e-3  # the plan's chords are straight to about 1e-3 rad (IPOPT's tolerance)


@pytest.fixture(scope="module")
def plan() -> Trajectory:
    return auvopt.plan(bundled("remus"), EAST_NORTH)


def _expected_range(t: float) -> tuple[float, float]:
    """The yaws a pose at time ``t`` may have: east before the corner, north after, and
    anything between them on the two chords that meet at the corner (400 s +- 10 s)."""
    if t < 390.0:
        return 0.0, 0.0
    if t > 410.0:
        return math.pi / 2, math.pi / 2
    return 0.0, math.pi / 2


def _yaw_of(q: dict[str, float]) -> float:
    return math.atan2(2 * (q["w"] * q["z"] + q["x"] * q["y"]),
                      1 - 2 * (q["y"] ** 2 + q["z"] ** 2))


@pytest.mark.parametrize("dt", [None, 5.0])
def test_ros_poses_point_along_the_path(plan: Trajectory, dt: float | None) -> None:
    doc = json.loads(export(plan, None, "ros-json", dt=dt))
    for pose in doc["poses"]:
        stamp = pose["header"]["stamp"]
        t = stamp["sec"] + stamp["nanosec"] * 1e-9
        lo, hi = _expected_range(t)
        yaw = _yaw_of(pose["pose"]["orientation"])
        assert lo - ALIGN <= yaw <= hi + ALIGN, (t, yaw)


def test_csv_and_json_yaw_point_along_the_path(plan: Trajectory) -> None:
    buf = io.StringIO()
    plan.to_csv(buf, vehicle=bundled("remus"))
    lines = [line for line in buf.getvalue().splitlines() if line and not line.startswith("#")]
    header = lines[0].split(",")
    col_t, col_yaw = header.index("time [s]"), header.index("yaw [rad]")
    for row in lines[1:]:
        cells = row.split(",")
        t, yaw = float(cells[col_t]), float(cells[col_yaw])
        lo, hi = _expected_range(t)
        assert lo - ALIGN <= yaw <= hi + ALIGN, (t, yaw)
    back = Trajectory.from_json(plan.to_json())
    assert np.array_equal(back.attitude_knots, plan.attitude_knots)
