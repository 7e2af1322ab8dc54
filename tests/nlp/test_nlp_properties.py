"""Property tests: random missions of every bundled vehicle.

Times are generous: each leg lasts a random multiple (>= 1.5; the glider, which stalls
when too slow, 1.1-1.5) of the baseline's fastest flight of that leg. Then ``plan`` must
return a trajectory that passes the independent check and costs no more than the
baseline; a fallback is allowed (it is the verified baseline), an exception is not.
"""

from __future__ import annotations

import os
from functools import cache

from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import auvopt
from auvopt import Waypoint
from auvopt.nlp.planner import ENERGY_SLACK

from ..hypothesis_profile import DERANDOMIZE

VEHICLES = ["typhoon", "marta", "remus", "seaglider"]
#: leg-duration multiples of the baseline's fastest flight of the leg
SLACK = {"typhoon": (1.5, 3.0), "marta": (1.5, 3.0), "remus": (1.5, 3.0),
         "seaglider": (1.1, 1.5)}
SPAN = 120.0  # horizontal extent of the random waypoints [m]

#: ``AUVOPT_NLP_EXAMPLES=300 AUVOPT_NLP_RANDOM=1`` for a bug hunt. By default the examples
#: are derandomized (the same 25 every run; ``tests/hypothesis_profile.py``): about 1
#: random mission in 150 meets a known IPOPT local optimum above the baseline (see
#: test_nlp_objectives.py, xfail), which would make a randomised run flaky.
EXAMPLES = int(os.environ.get("AUVOPT_NLP_EXAMPLES", "25"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, database=None,
                    derandomize=DERANDOMIZE,
                    suppress_health_check=[HealthCheck.filter_too_much,
                                           HealthCheck.too_slow])


@cache
def load(name: str) -> auvopt.Vehicle:
    return auvopt.load_vehicle(name)


def coordinate(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in [lo, hi] on a 1 cm lattice (no sub-micron legs)."""
    return st.integers(round(lo * 100), round(hi * 100)).map(lambda v: v / 100.0)


@st.composite
def random_mission(draw) -> tuple[str, list[tuple[float, float, float]], list[float]]:
    name = draw(st.sampled_from(VEHICLES))
    depth = load(name).max_depth
    n = draw(st.integers(2, 4))
    pts = [(draw(coordinate(-SPAN, SPAN)), draw(coordinate(-SPAN, SPAN)),
            draw(coordinate(0.0, depth))) for _ in range(n)]
    lo, hi = SLACK[name]
    slack = [draw(st.floats(lo, hi)) for _ in range(n - 1)]
    return name, pts, slack


def timed(veh, pts, slack) -> list[Waypoint] | None:
    """The mission with every leg ``slack`` times its fastest; None if the baseline fails."""
    wps = [Waypoint(0.0, *pts[0])]
    for p, s in zip(pts[1:], slack):
        nxt = Waypoint(None, *p)
        probe = nxt.at(float(wps[-1].t) + 1e-6)
        try:
            auvopt.check_path(veh, [*wps, probe])
            t_min = float(probe.t)
        except auvopt.InfeasibleMission as err:
            if err.earliest_arrival is None:  # e.g. a glider V dip below max depth
                return None
            t_min = float(err.earliest_arrival)
        t_prev = float(wps[-1].t)
        wps.append(nxt.at(t_prev + s * max(t_min - t_prev, 1.0)))
    return wps


@SETTINGS
@given(case=random_mission())
def test_random_missions_verified_and_no_worse(planned, case):
    name, pts, slack = case
    veh = load(name)
    wps = timed(veh, pts, slack)
    assume(wps is not None)
    try:
        base = auvopt.check_path(veh, wps)
    except auvopt.InfeasibleMission:  # the glider stalls: too slow for its rules
        assume(False)
        raise
    traj, _ = planned(veh, wps)  # verified inside; a fallback carries a PlanWarning
    assert traj.energy <= base.energy * (1 + ENERGY_SLACK) + 1e-9, (traj.energy, base.energy)
    assert traj.waypoints[0].t == wps[0].t
    assert abs(traj.end_time - wps[-1].t) <= 1e-9 * max(1.0, wps[-1].t)
    if str(traj.status) == "baseline_fallback":
        assert traj.waypoints == base.waypoints


@st.composite
def bad_depth_mission(draw) -> tuple[str, list[Waypoint]]:
    name = draw(st.sampled_from(VEHICLES))
    depth = load(name).max_depth
    n = draw(st.integers(2, 4))
    bad = draw(st.integers(0, n - 1))
    wps = []
    for i in range(n):
        if i == bad:
            z = draw(st.one_of(st.floats(-1e3, -1e-6), st.floats(depth + 1e-6, depth + 1e3)))
        else:
            z = draw(coordinate(0.0, depth))
        wps.append(Waypoint(1000.0 * i, draw(coordinate(-SPAN, SPAN)),
                            draw(coordinate(-SPAN, SPAN)), z))
    return name, wps


@SETTINGS
@given(case=bad_depth_mission(), objective=st.sampled_from(["energy", "time"]))
def test_infeasible_depths_raise(case, objective):
    name, wps = case
    try:
        auvopt.plan(load(name), wps, objective)
    except auvopt.InfeasibleMission as err:
        assert err.limit in ("surface", "max_depth"), err
    else:
        raise AssertionError("a waypoint outside [0, max_depth] was accepted")
