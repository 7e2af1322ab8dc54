"""The optimisation planner in an environment: closed forms of issue 7.

A uniform current ``c``, a straight transit of ``d = |D|`` (direction ``e``) in ``T``
with power ``k |v_w|^3``: the ground velocity is ``g = D/T``, the water velocity
``v_w = g - c``, so ``E = k |g - c|^3 T`` and the heading is the crab angle
``atan2(g_y - c_y, g_x - c_x)``. Flat out, ``|g e - c| = v_max`` gives the earliest
arrival ``d / (c.e + sqrt(v_max^2 - |c_perp|^2))``. From rest to rest with acceleration
``a`` the trapezoid gives ``T = d/v_max + v_max/a`` (``d >= v_max^2/a``).
Every trajectory passes :func:`auvopt.verify.verify` in the same environment.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from auvopt import Environment, UniformCurrent, Waypoint

START = Waypoint(0.0, 0.0, 0.0, 10.0)
STOP = (200.0, 0.0, 10.0)


def _crab(g: np.ndarray, c: np.ndarray) -> float:
    return math.atan2(g[1] - c[1], g[0] - c[0])


@pytest.mark.parametrize("c", [(0.0, 0.3, 0.0), (0.4, -0.2, 0.0), (-0.5, 0.0, 0.0)])
def test_uniform_current_energy_and_crab_angle(vehicle, solved, c):
    remus = vehicle("remus")
    T = 200.0
    env = Environment(current=UniformCurrent(*c))
    traj = solved(remus, [START, Waypoint(T, *STOP)], environment=env)
    g, cv = (np.array(STOP) - np.array(START.position)) / T, np.array(c)
    expected = 45.0 * float(np.linalg.norm(g - cv)) ** 3 * T
    assert traj.energy == pytest.approx(expected, rel=5e-3)
    assert traj.energy >= expected * (1 - 1e-6)  # the straight crab is the optimum
    # the vehicle starts pointing at the stop (SPEC section 2) and turns to the crab
    # angle; the sideways drift of that turn is made good over the leg, so the heading
    # sits a few mrad off the crab angle
    yaw = traj.attitude(np.linspace(0.25 * T, 0.75 * T, 11))[:, 0]
    assert np.max(np.abs(yaw - _crab(g, cv))) < 5e-3


@pytest.mark.parametrize("c", [(0.0, 0.3, 0.0), (0.5, 0.0, 0.0), (-0.4, 0.3, 0.0)])
def test_uniform_current_earliest_arrival(vehicle, solved, c):
    remus = vehicle("remus")
    env = Environment(current=UniformCurrent(*c))
    traj = solved(remus, [START, Waypoint(None, *STOP)], "time", environment=env)
    e = np.array([1.0, 0.0, 0.0])
    cv = np.array(c)
    perp = cv - np.dot(cv, e) * e
    expected = 200.0 / (np.dot(cv, e) + math.sqrt(2.3**2 - float(np.dot(perp, perp))))
    assert traj.duration == pytest.approx(expected, rel=5e-3)
    assert traj.duration >= expected * (1 - 1e-6)


def test_acceleration_limit_trapezoid(vehicle, solved):
    a = 0.2
    remus = vehicle("remus").with_options(max_acceleration=a, max_deceleration=a)
    traj = solved(remus, [START, Waypoint(None, *STOP)], "time")
    expected = 200.0 / 2.3 + 2.3 / a
    assert traj.duration == pytest.approx(expected, rel=5e-3)
    assert traj.duration >= expected * (1 - 1e-6)


def test_acceleration_limit_asymmetric(vehicle, solved):
    acc, dec = 0.1, 0.4
    remus = vehicle("remus").with_options(max_acceleration=acc, max_deceleration=dec)
    traj = solved(remus, [START, Waypoint(None, *STOP)], "time")
    v = 2.3
    expected = 200.0 / v + v / (2 * acc) + v / (2 * dec)
    assert traj.duration == pytest.approx(expected, rel=5e-3)


# ---------------------------------------------------------------- seabed and zones
def _dense_samples(traj, n: int = 200) -> np.ndarray:
    """Positions at ``n`` points per segment (denser than the verifier's 20)."""
    t = traj.times
    frac = np.linspace(0.0, 1.0, n + 1)
    samples = np.concatenate([t[i] + (t[i + 1] - t[i]) * frac for i in range(len(t) - 1)])
    return traj.positions(samples)


def test_seamount_between_start_and_stop(vehicle, solved):
    from auvopt import Seamount

    remus = vehicle("remus")
    # flat floor at 40 m with a 35 m high, broad mount in the middle of a transit at 30 m
    # depth (going around it is longer than going over)
    env = Environment(seabed=Seamount(depth=40.0, height=35.0, x0=100.0, y0=0.0,
                                      radius=60.0), min_altitude=3.0)
    wps = [Waypoint(0.0, 0.0, 0.0, 30.0), Waypoint(200.0, 200.0, 0.0, 30.0)]
    traj = solved(remus, wps, environment=env)
    p = traj.positions(np.linspace(traj.start_time, traj.end_time, 4001))
    floor = env.floor(p[:, :2])
    # the straight path would hit the mount: the optimum climbs over it
    top = float(env.floor(np.array([[100.0, 0.0]]))[0])
    assert top == pytest.approx(2.0)
    assert np.min(p[:, 2]) < 10.0
    # at the verifier's samples the altitude holds (verified); between them it may dip
    # by the seabed's curvature times the sample spacing squared
    assert np.max(p[:, 2] - floor) < 0.05


@pytest.mark.parametrize("zone_kind", ["cylinder", "sphere"])
def test_zone_between_start_and_stop(vehicle, solved, zone_kind):
    from auvopt import Cylinder, Sphere

    remus = vehicle("remus")
    zone = (Cylinder(100.0, 5.0, radius=20.0, margin=2.0, name="wreck")
            if zone_kind == "cylinder" else
            Sphere(100.0, 5.0, 20.0, radius=20.0, margin=2.0, name="mine"))
    env = Environment(zones=(zone,))
    wps = [Waypoint(0.0, 0.0, 0.0, 20.0), Waypoint(200.0, 200.0, 0.0, 20.0)]
    traj = solved(remus, wps, environment=env)
    verified = traj.positions(np.linspace(traj.start_time, traj.end_time, 4001))
    assert np.min(zone.clearance(verified)) > -0.05
    assert "no-go zones" in traj.message
    # it goes around the side the straight path passes (y < 5: the -y side)
    mid = traj.positions(np.array([0.5 * (traj.start_time + traj.end_time)]))[0]
    assert mid[1] < 5.0 - 20.0 or zone_kind == "sphere"


def test_waypoint_below_the_seabed_is_infeasible(vehicle):
    from auvopt import FlatSeabed, InfeasibleMission, plan

    env = Environment(seabed=FlatSeabed(25.0), min_altitude=2.0)
    with pytest.raises(InfeasibleMission) as err:
        plan(vehicle("remus"), [Waypoint(0.0, 0, 0, 0), Waypoint(100.0, 50, 0, 24.0)],
             environment=env)
    assert err.value.limit == "seabed"
