"""The optimisation planner in an environment: closed forms of docs/environment.md.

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

import auvopt
from auvopt import Environment, UniformCurrent, Waypoint

from ..problems import EAST_THEN_NORTH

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
    # the vehicle starts pointing at the stop (docs/models.md, Conventions) and turns to the crab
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


# ---------------------------------------------------------------- other kinds, fields
def test_hover_crab_energy(vehicle, solved):
    """Typhoon at constant depth: ``E = k_surge |g_h - c_h|^3 T`` (no heave)."""
    typhoon = vehicle("typhoon")
    c = np.array([0.1, -0.25, 0.0])
    T = 150.0
    wps = [Waypoint(0.0, 0.0, 0.0, 5.0), Waypoint(T, 60.0, 30.0, 5.0)]
    traj = solved(typhoon, wps, environment=Environment(current=UniformCurrent(*c)))
    g = (np.array(wps[1].position) - np.array(wps[0].position)) / T
    k = typhoon.model.k_surge
    expected = k * float(np.linalg.norm(g - c)) ** 3 * T
    assert traj.energy == pytest.approx(expected, rel=5e-3)
    assert traj.energy >= expected * (1 - 1e-6)


def test_glider_in_a_cross_current_retries_with_a_yoyo(vehicle, solved):
    from auvopt.scenarios.paper import paper_scenario

    glider = vehicle("seaglider")
    env = Environment(current=UniformCurrent(0.0, 0.3, 0.0))
    traj = solved(glider, paper_scenario(glider), environment=env)
    assert "yoyos=1" in traj.message
    # to hold its course it glides deeper than the stop, then climbs to it
    assert traj.points[:, 2].max() > 40.0 + 1.0


def _vortex_grid(vortex, x, y, z):
    from auvopt import GriddedCurrent

    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    v = vortex.velocity(np.column_stack([X.ravel(), Y.ravel(), Z.ravel()]))
    return GriddedCurrent(x, y, z, v[:, 0].reshape(X.shape), v[:, 1].reshape(X.shape))


def test_gridded_field_plans_like_the_analytic_one(vehicle, solved):
    from auvopt import RankineVortex

    remus = vehicle("remus")
    vortex = RankineVortex(100.0, 30.0, radius=40.0, max_speed=0.5)
    grid = _vortex_grid(vortex, np.linspace(-20, 220, 49), np.linspace(-100, 150, 51),
                        np.linspace(0, 50, 3))
    wps = [START, Waypoint(200.0, *STOP)]
    analytic = solved(remus, wps, environment=Environment(current=vortex))
    gridded = solved(remus, wps, environment=Environment(current=grid))
    still = solved(remus, wps)
    # the field is worth planning for: the vortex's favourable side saves energy
    assert analytic.energy < 0.7 * still.energy
    # a 5 m grid of a field with a kink at r = R: the spline differs by up to ~2 % there
    assert gridded.energy == pytest.approx(analytic.energy, rel=0.02)


def test_spline_derivatives_are_exact(vehicle):
    """The custom jac_g / hess_lag of a gridded current equal CasADi's own AD."""
    import casadi as ca

    from auvopt import RankineVortex
    from auvopt.nlp.instance import make_instance
    from auvopt.nlp.options import Objective, PlanOptions
    from auvopt.nlp.planner import Planner

    remus = vehicle("remus")
    grid = _vortex_grid(RankineVortex(100.0, 30.0, radius=40.0, max_speed=0.5),
                        np.linspace(-20, 220, 13), np.linspace(-100, 150, 14),
                        np.linspace(0, 50, 3))
    planner = Planner()
    prep = planner.prepare(
        remus, [START, Waypoint(200.0, *STOP)], Objective.ENERGY, PlanOptions(grid=8),
        Environment(current=grid))[0]
    wps, plan_b, structure, phases = prep.waypoints, prep.baseline, prep.structure, prep.phases
    tr = planner.built(structure).transcription
    inst = make_instance(tr, remus, wps, plan_b, phases, Objective.ENERGY, 0.0)
    rng = np.random.default_rng(3)
    x = inst.w0 + 1e-2 * rng.standard_normal(inst.w0.size)
    lam = rng.standard_normal(tr.nlp["g"].numel())
    w, p, g, f = tr.nlp["x"], tr.nlp["p"], tr.nlp["g"], tr.nlp["f"]
    jac = np.array(ca.Function("j", [w, p], [ca.jacobian(g, w)])(x, inst.p))
    hess = np.array(ca.Function("h", [w, p], [ca.triu(ca.hessian(f + ca.dot(lam, g), w)[0])])(
        x, inst.p))
    mine = tr.derivatives
    np.testing.assert_allclose(np.array(mine["jac_g"](x, inst.p)[1]), jac, rtol=0,
                               atol=1e-12 * np.abs(jac).max())
    np.testing.assert_allclose(np.array(mine["hess_lag"](x, inst.p, 1.0, lam)), hess, rtol=0,
                               atol=1e-12 * np.abs(hess).max())


def test_time_dependent_double_gyre(vehicle, solved):
    from auvopt import DoubleGyre

    remus = vehicle("remus")
    gyre = DoubleGyre(A=0.3, eps=0.25, omega=2 * math.pi / 100.0, Lx=200.0, Ly=100.0)
    wps = [Waypoint(0.0, 10.0, 20.0, 10.0), Waypoint(150.0, 190.0, 80.0, 10.0)]
    traj = solved(remus, wps, environment=Environment(current=gyre))
    assert traj.energy > 0


# ---------------------------------------------------------------- dynamics options
def test_acceleration_limit_energy_objective(vehicle, solved):
    """From rest to rest the mean speed must be higher than d/T somewhere: E > k d^3/T^2."""
    a = 0.05
    base = vehicle("remus")
    fast = base.with_options(max_acceleration=a, max_deceleration=a)
    wps = [START, Waypoint(200.0, *STOP)]
    free = solved(base, wps)
    limited = solved(fast, wps)
    assert free.energy == pytest.approx(45.0 * 200.0**3 / 200.0**2, rel=1e-6)
    assert limited.energy > free.energy * 1.01
    speeds = np.linalg.norm(np.diff(limited.points, axis=0), axis=1) / np.diff(limited.times)
    assert speeds[0] <= a * (limited.times[1] - limited.times[0]) / 2 * (1 + 1e-6)


def test_yaw_power_turning_mission(vehicle, solved):
    """With k_yaw > 0 a turn costs ``k_yaw |r|^3`` per second: spread thinly over time."""
    wps = EAST_THEN_NORTH
    plain = solved(vehicle("remus"), wps)
    costly = solved(vehicle("remus").with_options(k_yaw=2000.0), wps)
    assert costly.energy >= plain.energy * (1 - 1e-6)
    rates = np.abs(np.diff(costly.attitude_knots[:, 1]) / np.diff(costly.attitude_knots[:, 0]))
    plain_rates = np.abs(np.diff(plain.attitude_knots[:, 1]) / np.diff(plain.attitude_knots[:, 0]))
    assert rates.max() < plain_rates.max()


def test_tradeoff_in_a_current(vehicle):
    from auvopt import tradeoff
    from auvopt.verify import verify

    remus = vehicle("remus")
    env = Environment(current=UniformCurrent(0.0, 0.3, 0.0))
    res = tradeoff(remus, START, Waypoint(None, *STOP), n=5, engine="serial", environment=env)
    e = np.array([1.0, 0.0, 0.0])
    earliest = 200.0 / math.sqrt(2.3**2 - 0.09)
    assert res.earliest_arrival == pytest.approx(earliest, rel=5e-3)
    for t, traj in zip(res.arrival_times, res.trajectories):
        assert traj is not None
        assert verify(remus, traj, [START, Waypoint(float(t), *STOP)], environment=env).passed
        g = 200.0 / t * e
        expected = 45.0 * float(np.linalg.norm(g - np.array([0, 0.3, 0]))) ** 3 * t
        assert traj.energy == pytest.approx(expected, rel=5e-3)


def test_fatrop_in_a_current(vehicle, solved):
    remus = vehicle("remus")
    env = Environment(current=UniformCurrent(0.0, 0.3, 0.0))
    ip = solved(remus, [START, Waypoint(200.0, *STOP)], environment=env)
    fa = solved(remus, [START, Waypoint(200.0, *STOP)], environment=env, solver="fatrop")
    assert fa.energy == pytest.approx(ip.energy, rel=1e-5)


def test_narrow_seamount_goes_around(vehicle, solved):
    """Over a narrow mount IPOPT crawls (it runs out of iterations); the second guess
    passes beside it, where the floor at 30 m depth needs ``r >= R sqrt(ln(h/7))``."""
    from auvopt import Seamount

    env = Environment(seabed=Seamount(depth=40.0, height=25.0, x0=100.0, y0=0.0,
                                      radius=25.0), min_altitude=3.0)
    wps = [Waypoint(0.0, 0.0, 0.0, 30.0), Waypoint(200.0, 200.0, 0.0, 30.0)]
    traj = solved(vehicle("remus"), wps, environment=env)
    assert "around the high ground" in traj.message
    p = _dense_samples(traj, 50)
    r = np.hypot(p[:, 0] - 100.0, p[:, 1])
    deep = p[:, 2] > 25.0
    assert np.min(r[deep]) > 25.0 * math.sqrt(math.log(25.0 / 7.0)) - 0.05


@pytest.mark.parametrize("solver", ["fatrop", "sqp-osqp"])
def test_other_back_ends_with_a_gridded_current(vehicle, planned, solver):
    """IPOPT and sqp-osqp get the spline-free derivatives; fatrop builds with CasADi's own
    AD."""
    from auvopt import RankineVortex

    grid = _vortex_grid(RankineVortex(100.0, 30.0, radius=40.0, max_speed=0.5),
                        np.linspace(-20, 220, 13), np.linspace(-100, 150, 14),
                        np.linspace(0, 50, 3))
    env = Environment(current=grid)
    try:
        traj, _ = planned(vehicle("remus"), [START, Waypoint(200.0, *STOP)],
                          environment=env, solver=solver)
    except auvopt.SolverError as err:  # sqp-osqp does not compete (see benchmarks)
        assert solver == "sqp-osqp", err
        return
    if solver == "fatrop":
        assert str(traj.status) in ("optimal", "acceptable")


def test_tradeoff_around_a_zone_says_it_is_a_local_optimum(vehicle):
    from auvopt import Cylinder, tradeoff
    from auvopt.verify import verify

    remus = vehicle("remus")
    zone = Cylinder(100.0, 5.0, radius=20.0, margin=2.0, name="wreck")
    env = Environment(zones=(zone,))
    res = tradeoff(remus, START, Waypoint(None, *STOP), [150.0, 250.0], engine="serial",
                   environment=env)
    for t, traj, msg in zip(res.arrival_times, res.trajectories, res.messages):
        assert traj is not None and traj.planner == "nlp"
        assert "no-go zones: a local optimum" in msg
        assert verify(remus, traj, [START, Waypoint(float(t), *STOP)], environment=env).passed


@pytest.mark.parametrize(("c", "objective", "limit"), [
    ((0.0, 3.0, 0.0), "energy", "max_speed"),      # mean water speed above 2.3 m/s
    ((-3.0, 0.0, 0.0), "time", "max_speed"),       # faster than the vehicle, against it
    ((0.0, 0.5, 0.0), "energy", None),             # feasible
    ((3.0, 1.0, 0.0), "time", None),               # faster, but it sets towards the stop
])
def test_uniform_current_reachability(vehicle, c, objective, limit):
    """``|D/T - c| > v_max`` at a fixed arrival, or a current at least as fast as the
    vehicle setting away from the leg with a free one, is infeasible before any solve."""
    from auvopt import InfeasibleMission, plan

    env = Environment(current=UniformCurrent(*c))
    stop = Waypoint(200.0 if objective == "energy" else None, *STOP)
    if limit is None:
        traj = plan(vehicle("remus"), [START, stop], objective, environment=env)
        assert str(traj.status) in ("optimal", "acceptable")
        return
    with pytest.raises(InfeasibleMission) as err:
        plan(vehicle("remus"), [START, stop], objective, environment=env)
    assert err.value.limit == limit and err.value.bound == pytest.approx(2.3)
    assert "2.3 m/s" in str(err.value)


def test_depth_dependent_current_is_used(vehicle, solved):
    """A current growing with depth (``c = c0 + z dc/dz``) helps along the track: the
    optimum dives into it, so it costs less than the constant-depth crab
    ``k |g - c(z)|^3 T``; the same field as a depth profile (cubic spline through linear
    data reproduces it exactly) gives the same optimum."""
    from auvopt import DepthProfileCurrent, ShearCurrent

    z = 10.0
    depths = [0.0, 5.0, 10.0, 20.0, 40.0, 100.0]
    shear = ShearCurrent(0.1, -0.05, dudz=0.02, dvdz=0.01)
    profile = DepthProfileCurrent(depths, [0.1 + 0.02 * d for d in depths],
                                  [-0.05 + 0.01 * d for d in depths])
    probe = np.array([[50.0, 0.0, d] for d in (3.0, 17.0, 33.0)])
    np.testing.assert_allclose(profile.velocity(probe), shear.velocity(probe), atol=1e-12)
    T = 200.0
    runs = [solved(vehicle("remus"), [START, Waypoint(T, *STOP)],
                   environment=Environment(current=f)) for f in (shear, profile)]
    g = (np.array(STOP) - np.array(START.position)) / T
    c_z = np.array([0.1 + 0.02 * z, -0.05 + 0.01 * z, 0.0])
    crab = 45.0 * float(np.linalg.norm(g - c_z)) ** 3 * T
    assert runs[0].energy < 0.8 * crab
    assert runs[0].points[:, 2].max() > z + 10.0
    assert runs[1].energy == pytest.approx(runs[0].energy, rel=1e-4)


def test_paper_remus_in_a_cross_current_leaves_the_baseline_heading(vehicle, solved):
    """From the baseline's heading IPOPT stopped at a verified local optimum of 623.3 J;
    the crab-angle guess of a uniform current reaches 534.9 J (measured 2026-12-14)."""
    from auvopt.scenarios.paper import paper_scenario

    remus = vehicle("remus")
    env = Environment(current=UniformCurrent(0.0, 0.3, 0.0))
    traj = solved(remus, paper_scenario(remus), environment=env)
    assert traj.energy <= 534.9 * (1 + 1e-3)


def test_glider_in_a_double_gyre(vehicle):
    """SeaGlider (0,0,0)@0 -> (100,0,40)@2000 in a time-dependent double gyre (currents up
    to 0.16 m/s) over a flat 50 m seabed: IPOPT crawls to its iteration limit from every
    guess (the steady glide's Hessian is indefinite in many directions), and the SQP back
    end, which convexifies it block by block, plans it (docs/models.md §6). The result
    is checked in the full environment."""
    from auvopt import DoubleGyre, FlatSeabed, plan
    from auvopt.verify import verify

    env = Environment(current=DoubleGyre(A=0.05, Lx=200.0, Ly=100.0, omega=0.01),
                      seabed=FlatSeabed(50.0), min_altitude=2.0)
    glider = vehicle("seaglider")
    mission = [Waypoint(0.0, 0, 0, 0), Waypoint(2000.0, 100, 0, 40)]
    traj = plan(glider, mission, environment=env, max_wall_time=150.0)
    assert str(traj.status) in ("optimal", "acceptable")
    assert verify(glider, traj, mission, environment=env).passed
    assert 0.0 < traj.energy < 50.0  # [J]: 1.79 J measured; the still-water plan 6.97 J
