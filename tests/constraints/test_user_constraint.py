"""A constraint defined here, with the public API only, is planned, verified, caught by
``verify`` by its name when broken, proven infeasible at a waypoint, plotted and
exported (docs/constraints.md)."""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pytest

import auvopt
from auvopt import Waypoint
from auvopt.output.formats import export
from auvopt.output.views import plot_trajectory
from auvopt.verify import verify
from tests.problems import bundled


class Corridor(auvopt.Constraint):
    """Keep |y| <= half_width (a user's own lane), drawn as its two edges."""

    name = "corridor"

    def __init__(self, half_width: float) -> None:
        self.w = half_width

    def symbolic(self, p: ca.SX, t: ca.SX) -> ca.SX:
        return self.w**2 - p[1] ** 2

    def clearance(self, p: np.ndarray, t: np.ndarray) -> np.ndarray:
        return self.w - np.abs(p[:, 1])

    def outline(self) -> list[np.ndarray]:
        return [np.array([[-500.0, s * self.w], [500.0, s * self.w]]) for s in (-1, 1)]


class Late(auvopt.Constraint):
    """Stay west of x = 60 m until t = 150 s: a window, enforced at its end too."""

    name = "late"
    breakpoints = (150.0,)

    def symbolic(self, p: ca.SX, t: ca.SX) -> ca.SX:
        return ca.if_else(t <= 150.0, 60.0 - p[0], 1.0)

    def clearance(self, p: np.ndarray, t: np.ndarray) -> np.ndarray:
        return np.where(t <= 150.0, 60.0 - p[:, 0], np.inf)


# east 100 m, but with a dog-leg north that the corridor forbids
DOGLEG = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(100.0, 50.0, 1.5, 10.0),
          Waypoint(200.0, 100.0, 0.0, 10.0)]


def test_a_users_constraint_is_planned_and_verified() -> None:
    remus = bundled("remus")
    lane = Corridor(2.0)
    traj = auvopt.plan(remus, DOGLEG, constraints=[lane])
    assert str(traj.status) in ("optimal", "acceptable")
    assert verify(remus, traj, DOGLEG, constraints=[lane]).passed
    assert np.max(np.abs(traj.positions(np.linspace(0, 200, 801))[:, 1])) <= 2.0 + 1e-6


def test_a_broken_users_constraint_is_named_by_verify() -> None:
    remus = bundled("remus")
    traj = auvopt.plan(remus, DOGLEG)  # planned without it: the dog-leg is allowed
    report = verify(remus, traj, DOGLEG, constraints=[Corridor(1.0)])
    assert not report.passed
    assert {v.name for v in report.violations} == {"corridor"}
    assert "constraint 'corridor'" in str(report.violations[0])


def test_a_window_is_enforced_at_its_end() -> None:
    remus = bundled("remus")
    mission = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(200.0, 100.0, 0.0, 10.0)]
    traj = auvopt.plan(remus, mission, constraints=[Late()])
    assert verify(remus, traj, mission, constraints=[Late()]).passed
    assert traj.positions([150.0])[0, 0] <= 60.0 + 1e-6
    # the energy optimum of a late start: 60 m in 150 s, then 40 m in 50 s, at most
    assert traj.energy >= 45 * (60.0**3 / 150.0**2 + 40.0**3 / 50.0**2) * (1 - 1e-6)


def test_a_waypoint_that_breaks_a_constraint_is_a_proof() -> None:
    remus = bundled("remus")
    with pytest.raises(auvopt.InfeasibleMission, match=r"waypoint 1 .* breaks constraint "
                       r"'corridor': clearance -3.5 < 0 \(proof") as err:
        auvopt.plan(remus, [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(100.0, 50.0, 5.5, 10.0)],
                    constraints=[Corridor(2.0)])
    assert err.value.limit == "corridor"


def test_bad_constraints_are_refused() -> None:
    remus = bundled("remus")
    with pytest.raises(auvopt.InvalidInput, match=r"constraints\[0\] must be an "
                                                  r"auvopt.Constraint, got str"):
        auvopt.plan(remus, DOGLEG, constraints=["corridor"])  # type: ignore[list-item]


def test_plotted_and_exported(tmp_path) -> None:
    pytest.importorskip("matplotlib")
    remus = bundled("remus")
    lane = Corridor(2.0)
    traj = auvopt.plan(remus, DOGLEG, constraints=[lane])
    env = auvopt.Environment(constraints=(lane,))
    fig = plot_trajectory(traj, tmp_path / "lane.png", view="xy", environment=env)
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    assert "corridor" in labels
    assert (tmp_path / "lane.png").stat().st_size > 0
    text = export(traj, None, "geojson", origin=(43.4, 7.3), constraints=[lane])
    drawn = [f for f in json.loads(text)["features"]
             if f["properties"].get("kind") == "constraint"]
    assert len(drawn) == 2 and drawn[0]["properties"]["name"] == "corridor"
    kml = export(traj, None, "kml", origin=(43.4, 7.3), constraints=[lane])
    assert "<name>constraints</name>" in kml and kml.count("<name>corridor</name>") == 2


def test_a_zone_is_a_constraint_like_any_other() -> None:
    remus = bundled("remus")
    mission = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(200.0, 100.0, 0.0, 10.0)]
    rock = auvopt.Cylinder(50.0, 2.0, radius=5.0, name="rock")
    assert isinstance(rock, auvopt.Constraint)
    traj = auvopt.plan(remus, mission, constraints=[rock])
    assert verify(remus, traj, mission, constraints=[rock]).passed
    # between the chord samples a straight chord may cut the circle by the sagitta of
    # the sample spacing (docs/constraints.md §7): 22 samples on a 5.6 m chord (223.6 m
    # in 40 intervals), spacing 0.254 m, sagitta 0.254^2 / (8 * 5 m) = 1.6 mm at most
    p = traj.positions(np.linspace(0.0, 200.0, 20001))
    assert float(np.min(rock.clearance(p))) >= -(223.6 / 40 / 22) ** 2 / (8 * 5.0)
    straight = auvopt.plan(remus, mission)
    assert {v.name for v in verify(remus, straight, mission, constraints=[rock]).violations} \
        == {"rock"}
    circle = rock.outline()[0]
    assert np.hypot(circle[:, 0] - 50.0, circle[:, 1] - 2.0) == pytest.approx(5.0)


class Box(auvopt.environment.Zone):
    """A user's own zone: a vertical square prism of half-side ``radius`` (no dataclass)."""

    def __init__(self, x: float, y: float, radius: float) -> None:
        self.x, self.y, self.radius, self.margin, self.name = x, y, radius, 0.0, "box"

    @property
    def key(self) -> tuple[object, ...]:
        return ("Box", self.x, self.y, self.radius)

    def _clearance(self, p: np.ndarray) -> np.ndarray:
        return np.maximum(np.abs(p[:, 0] - self.x), np.abs(p[:, 1] - self.y)) - self.radius

    def _symbolic(self, p: ca.SX) -> ca.SX:
        # outside the disc round the box's corners: conservative and smooth
        return (p[0] - self.x) ** 2 + (p[1] - self.y) ** 2 - 2.0 * self.radius**2


def test_an_environment_takes_a_users_own_zone() -> None:
    remus = bundled("remus")
    mission = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(200.0, 100.0, 0.0, 10.0)]
    env = auvopt.Environment(zones=(Box(50.0, 1.0, 4.0),))
    traj = auvopt.plan(remus, mission, environment=env)
    assert verify(remus, traj, mission, environment=env).passed
    with pytest.raises(auvopt.InvalidInput, match=r"zones\[0\] must be a Zone"):
        auvopt.Environment(zones=("box",))  # type: ignore[arg-type]
