"""Plan first without the seabed, no-go zones and constraints (``docs/environment.md``,
``docs/constraints.md``): a relaxation.

The clearance rows of a seabed or a zone are evaluated at every interval's samples
whether or not they bind, and cost most of the solve time where they never do (5.6x the
wall time on the eddy missions of ``benchmarks/ocean_missions.py``). So when the
environment has any of them, :func:`plan_relaxed` first solves the same mission in the same
current without them and accepts that result only if it passes
:func:`auvopt.verify.verify` in the full environment (with the same clearance samples).
A local optimum of the relaxed problem that is feasible for the full one is a local
optimum of the full one (its neighbourhood has no better point even with fewer
constraints). Otherwise the full NLP is solved as before, its guesses timed to the
relaxed plan's arrival where the last arrival is free; a relaxed verdict of
infeasibility is not used (the full solve states its own proof).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import NamedTuple

from auvopt.environment import Environment
from auvopt.errors import InfeasibleMission, SolverError
from auvopt.mission import validate_mission
from auvopt.nlp.options import PlanOptions
from auvopt.nlp.proofs import check_land
from auvopt.trajectory import Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify import verify
from auvopt.waypoint import Waypoint

__all__ = ["RELAXED_NOTE", "RELAXED_SHARE", "Relaxation", "plan_relaxed"]

#: the share of ``max_wall_time`` the relaxed solve may use
RELAXED_SHARE = 1 / 3
#: what the message of a result planned this way says
RELAXED_NOTE = ("planned without the seabed, zone and user constraints, which do not bind: "
                "the result passes verify in the full environment")


#: the solve :func:`plan_relaxed` wraps: the mission planned in an environment, within a
#: wall time [s] (the caller's ``plan`` with its objective and options)
RelaxedSolve = Callable[[Environment | None, float], Trajectory]


class Relaxation(NamedTuple):
    """What :func:`plan_relaxed` found."""

    #: the relaxed plan, when it verifies in the full environment (else None)
    result: Trajectory | None
    #: the wall time spent [s]
    spent: float
    #: with a free last arrival, the relaxed plan's arrival time [s] when it solved but
    #: failed the full check: the full solve's guesses are timed to it
    #: (:func:`~auvopt.nlp.candidates.candidates`)
    arrival: float | None = None


def plan_relaxed(solve: RelaxedSolve, vehicle: Vehicle, waypoints: Sequence[Waypoint],
                 env: Environment | None, opts: PlanOptions, *, free_last: bool = False
                 ) -> Relaxation:
    """The relaxed plan if it verifies in ``env``, the wall time spent and, when it does
    not, its free last arrival.

    ``solve(environment, wall_time)`` is the caller's own solve of the mission (it is not
    called when ``env`` has none of the seabed, zones or constraints). ``free_last``: the
    objective leaves the last arrival free (time, weighted), so the result is checked
    against the mission with that time left out, as the full solve's is. A relaxed
    optimum that fails the check still says how long the mission takes at its best: a
    detour round a zone or over ground changes that little, and a guess timed to arrive
    at the fastest time (as the rules do) sets the solver far from a weighted optimum."""
    if env is None or not env.clearances:
        return Relaxation(None, 0.0)
    # the waypoints against the full environment first (a waypoint on land, or waypoints
    # that land separates, are refused before any solve); prepare() checks again
    mission = validate_mission(vehicle, waypoints, require_times=False)
    env.check_mission(mission)
    check_land(mission, env)  # a lake's proof before any solve
    start = time.monotonic()
    free = Environment(current=env.current) if env.current is not None else None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a relaxed fallback is not reported
            out = solve(free, opts.max_wall_time * RELAXED_SHARE)
    except (SolverError, InfeasibleMission):
        return Relaxation(None, time.monotonic() - start)
    spent = time.monotonic() - start
    if out.status not in (Status.OPTIMAL, Status.ACCEPTABLE):
        return Relaxation(None, spent)
    open_end = free_last or mission[-1].t is None
    if free_last:
        mission = [*mission[:-1], mission[-1].at(None)]
    report = verify(vehicle, out, mission, environment=env,
                    samples_per_segment=opts.clearance_samples)
    if not report.passed:
        return Relaxation(None, spent, out.end_time if open_end else None)
    message = "; ".join(m for m in (out.message, RELAXED_NOTE) if m)
    return Relaxation(replace(out, message=message), spent)
