"""Relaxation first (docs/environment.md): with a seabed or zones, ``plan`` keeps the
solve without their rows only when it passes verify in the full environment."""

from __future__ import annotations

import math

import pytest

import auvopt
from auvopt import Environment, FlatSeabed, Seamount, Waypoint
from auvopt.nlp.relaxed import RELAXED_NOTE
from auvopt.verify import verify

REMUS_LEG = [Waypoint(0.0, 0, 0, 30), Waypoint(200.0, 200, 0, 30)]


@pytest.fixture(scope="module")
def remus() -> auvopt.Vehicle:
    return auvopt.load_vehicle("remus")


def test_a_seabed_that_does_not_bind_keeps_the_relaxed_result(remus: auvopt.Vehicle) -> None:
    """A flat 100 m seabed under a 30 m transit: the still-water optimum (the straight
    constant-speed closed form k d^3 / T^2) verifies with it, so it is kept."""
    env = Environment(seabed=FlatSeabed(100.0), min_altitude=5.0)
    traj = auvopt.plan(remus, REMUS_LEG, environment=env)
    assert RELAXED_NOTE in traj.message
    assert traj.energy == pytest.approx(45.0 * 200.0**3 / 200.0**2, rel=1e-6)
    assert verify(remus, traj, REMUS_LEG, environment=env).passed


def test_a_seabed_that_binds_is_solved_with_its_rows(remus: auvopt.Vehicle) -> None:
    """A seamount reaching 5 m below the surface on the straight line: the relaxed
    optimum passes through it, fails verify, and the full NLP goes over or around."""
    env = Environment(seabed=Seamount(depth=40, height=35, x0=100, y0=0, radius=60),
                      min_altitude=3.0)
    traj = auvopt.plan(remus, REMUS_LEG, environment=env)
    assert RELAXED_NOTE not in traj.message
    assert str(traj.status) == "optimal"
    assert traj.energy > 45.0 * 200.0**3 / 200.0**2 * 1.001
    assert verify(remus, traj, REMUS_LEG, environment=env).passed


@pytest.mark.parametrize("objective", ["time", "weighted"])
def test_a_free_last_arrival_keeps_the_relaxed_result(remus: auvopt.Vehicle,
                                                      objective: str) -> None:
    """The time and weighted objectives leave the last arrival free: the relaxed plan
    arrives at another time than the given one and is checked as the full solve is (that time left
    out), so an area that does not bind keeps it."""
    area = auvopt.OperatingArea([(-50, -50), (250, -50), (250, 50), (-50, 50)],
                                max_depth=80.0)
    traj = auvopt.plan(remus, REMUS_LEG, objective, constraints=[area], time_price=50.0)
    assert RELAXED_NOTE in traj.message
    assert abs(traj.duration - float(REMUS_LEG[-1].t)) > 1.0
    free = [REMUS_LEG[0], REMUS_LEG[1].at(None)]
    assert verify(remus, traj, free, constraints=[area]).passed


def test_a_zone_in_the_way_of_a_free_arrival_is_planned_from_the_relaxed_timing(
        remus: auvopt.Vehicle) -> None:
    """A 6 m no-go cylinder 3 m off a 128.5 m Remus leg, objective weighted (1 J/s): the
    relaxed optimum flies through it. The full solve starts from guesses timed to the
    relaxed arrival; its objective ``E + p T`` is within 1 % of the still-water closed
    form ``min_T k d^3 / T^2 + p T = 1.5 (2 k d^3)^(1/3) p^(2/3)`` (k = 45 W s^3/m^3),
    which bounds it from below. Guessed at the fastest arrival instead, IPOPT ran out of
    iterations and the result, found later, was 3.8 % above the bound."""
    wps = [Waypoint(0.0, 116.67, -32.67, 17.21), Waypoint(180.14, -7.67, -18.88, 46.63)]
    zone = auvopt.Cylinder(57.5, -25.77, radius=6.0)
    env = Environment(zones=(zone,))
    traj = auvopt.plan(remus, wps, "weighted", environment=env, time_price=1.0)
    assert str(traj.status) == "optimal"
    assert RELAXED_NOTE not in traj.message
    free = [wps[0], wps[1].at(None)]
    assert verify(remus, traj, free, environment=env).passed
    d = math.dist(wps[0].position, wps[1].position)
    bound = 1.5 * (2 * 45.0 * d**3) ** (1 / 3)
    assert bound <= traj.energy + traj.duration <= 1.01 * bound
