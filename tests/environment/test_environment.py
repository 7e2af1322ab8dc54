"""Environment: floor, calm flag, mission checks against the seabed and the no-go zones."""

from __future__ import annotations

import math

import numpy as np
import pytest

from auvopt import InfeasibleMission, InvalidInput, Waypoint
from auvopt.environment import (
    Cylinder,
    Environment,
    FlatSeabed,
    Seamount,
    Sphere,
    UniformCurrent,
)


def test_seamount_depth_formula() -> None:
    s = Seamount(depth=100.0, height=60.0, x0=50.0, y0=-20.0, radius=30.0)
    xy = np.array([[50.0, -20.0], [80.0, -20.0], [50.0, 40.0], [1e5, 0.0], [68.0, 4.0]])
    r2 = (xy[:, 0] - 50.0) ** 2 + (xy[:, 1] + 20.0) ** 2
    np.testing.assert_allclose(s.depth(xy), 100.0 - 60.0 * np.exp(-r2 / 900.0), rtol=0,
                               atol=1e-12)
    np.testing.assert_allclose(s.depth(xy[:3]), [40.0, 100.0 - 60.0 / math.e,
                                                 100.0 - 60.0 * math.exp(-4.0)], atol=1e-12)


def test_flat_seabed() -> None:
    np.testing.assert_array_equal(FlatSeabed(75.0).depth([[0, 0], [1e6, -3]]), [75.0, 75.0])
    assert FlatSeabed(depth=75.0).water_depth == 75.0


def test_floor_and_calm() -> None:
    calm = Environment()
    assert calm.is_calm
    np.testing.assert_array_equal(calm.floor([[0, 0], [5, 5]]), [math.inf, math.inf])
    env = Environment(seabed=Seamount(100.0, 60.0, 0.0, 0.0, 30.0), min_altitude=5.0)
    assert not env.is_calm
    np.testing.assert_allclose(env.floor([[0.0, 0.0], [1e4, 0.0]]), [35.0, 95.0], atol=1e-12)
    assert not Environment(current=UniformCurrent(0.1, 0.0)).is_calm
    assert not Environment(zones=(Sphere(0, 0, 10, 1),)).is_calm


def test_zones_sequence_becomes_tuple() -> None:
    zones = [Sphere(0, 0, 10, 1), Cylinder(5, 5, 2)]
    env = Environment(zones=zones)  # type: ignore[arg-type]
    assert env.zones == tuple(zones)


def _mission(*points: tuple[float, float, float]) -> list[Waypoint]:
    return [Waypoint(100.0 * i, *p) for i, p in enumerate(points)]


class TestCheckMission:
    ENV = Environment(seabed=Seamount(100.0, 60.0, 0.0, 0.0, 30.0), min_altitude=5.0,
                      zones=(Cylinder(500.0, 0.0, 20.0, z_max=50.0, margin=5.0, name="pier"),
                             Sphere(-300.0, 0.0, 20.0, 10.0)))

    def test_feasible_mission_passes(self) -> None:
        self.ENV.check_mission(_mission((-500, 0, 10), (0, 0, 35.0), (500, 0, 60), (800, 0, 90)))
        self.ENV.check_mission([])

    def test_waypoint_below_the_floor(self) -> None:
        with pytest.raises(InfeasibleMission, match=r"waypoint 2 .*below the floor 35") as exc:
            self.ENV.check_mission(_mission((-500, 0, 10), (-200, 0, 10), (0, 0, 36.0)))
        err = exc.value
        assert err.limit == "seabed"
        assert err.value == 36.0 and err.bound == pytest.approx(35.0, abs=1e-12)
        assert err.leg == 1

    def test_first_waypoint_below_the_floor(self) -> None:
        with pytest.raises(InfeasibleMission, match="waypoint 0") as exc:
            self.ENV.check_mission(_mission((1e3, 0, 96.0), (0, 0, 10)))
        assert exc.value.limit == "seabed" and exc.value.leg == 0

    def test_waypoint_inside_a_zone(self) -> None:
        with pytest.raises(InfeasibleMission, match=r"waypoint 1 .*'pier'.*clearance -5") as exc:
            self.ENV.check_mission(_mission((800, 0, 10), (520, 0, 40.0), (900, 0, 10)))
        err = exc.value
        assert err.limit == "no_go_zone" and err.leg == 0
        assert err.value == pytest.approx(-5.0, abs=1e-12) and err.bound == 0.0

    def test_zone_without_name_is_described(self) -> None:
        with pytest.raises(InfeasibleMission, match=r"waypoint 1 .*Sphere at \(-300, 0\)"):
            self.ENV.check_mission(_mission((-500, 0, 10), (-300, 5, 22)))

    def test_below_a_capped_cylinder_is_allowed(self) -> None:
        self.ENV.check_mission(_mission((500, 0, 56.0), (520, 0, 90.0)))


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"current": "fast"}, "Environment.current must be a CurrentField"),
    ({"seabed": 40.0}, "Environment.seabed must be a Seabed"),
    ({"min_altitude": -1.0}, r"min_altitude must be >= 0, got -1"),
    ({"min_altitude": math.nan}, "min_altitude must be finite"),
    ({"zones": Sphere(0, 0, 0, 1)}, "zones must be a sequence"),
    ({"zones": (Sphere(0, 0, 0, 1), "rock")},
     r"zones\[1\] must be a Zone \(a Cylinder, a Sphere or a subclass\)"),
])
def test_environment_validation(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(InvalidInput, match=match):
        Environment(**kwargs)  # type: ignore[arg-type]
