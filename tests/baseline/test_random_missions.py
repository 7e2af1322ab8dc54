"""Seeded random missions: check_path either raises InfeasibleMission (or InvalidInput)
or returns a trajectory that passes the independent check -- never a VerificationError
or another exception."""

from __future__ import annotations

import random

import pytest

from auvopt import InfeasibleMission, Waypoint
from auvopt.baseline import check_path
from auvopt.verify import verify

W = Waypoint  # short alias for the many waypoint literals

def _missions(seed: int, n: int, time_scale: float):
    rng = random.Random(seed)
    for _ in range(n):
        t, p, wps = 0.0, [0.0, 0.0, rng.uniform(0, 50)], []
        for _ in range(rng.randint(2, 5)):
            wps.append(W(t, *p))
            t += rng.uniform(1, 3) * time_scale * rng.choice([0.2, 1.0, 3.0])
            r = rng.random()
            if r < 0.15:
                p = [p[0], p[1], rng.uniform(0, 80)]                       # vertical
            elif r < 0.25:
                pass                                                      # zero-length
            elif r < 0.4:
                p = [p[0] + rng.uniform(-50, 50), p[1] + rng.uniform(-50, 50), p[2]]
            else:
                p = [p[0] + rng.uniform(-100, 100), p[1] + rng.uniform(-100, 100),
                     rng.uniform(0, 80)]
        yield wps


@pytest.mark.parametrize(("name", "scale"), [
    ("typhoon", 100.0), ("marta", 100.0),
    ("remus", 100.0), ("seaglider", 2000.0),
])
def test_random_missions_feasible_or_infeasible_never_broken(vehicle, name, scale):
    veh = vehicle(name)
    ok = 0
    for wps in _missions(seed=7, n=150, time_scale=scale):
        try:
            traj = check_path(veh, wps)
        except InfeasibleMission as err:
            assert err.limit and str(err)
            continue
        rep = verify(veh, traj, wps, allowed_pitch_jumps=traj.lumped_pitch_resets)
        assert rep.passed, rep.violations
        ok += 1
    assert ok > 10
