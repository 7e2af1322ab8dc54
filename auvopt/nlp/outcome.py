"""What stands in when no solve is accepted, and the earliest arrival an error states.

The planner's side of the pipeline ``prepare -> tries -> solve -> accept``
(``docs/architecture.md``): :mod:`auvopt.nlp.acceptance` gives a verdict on one solve;
when every try failed, this module picks the guess that stands in (``baseline_fallback``
with a :class:`~auvopt.nlp.acceptance.PlanWarning`: the rule-based baseline if it keeps
every limit, else the least-energy guess; in a current the cheapest guess flown on its
track, :mod:`auvopt.nlp.crabbed`), or builds the :class:`~auvopt.SolverError` that says
what was tried. To state an earliest arrival it plans the time-optimal trajectory with
the planner that called it (the only call back into the planner, and the reason the
planner is passed in).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from auvopt.environment import Environment
from auvopt.errors import AuvoptError, InfeasibleMission, SolverError
from auvopt.nlp.acceptance import PlanWarning, above_guess, accept, checked_mission, plan_name
from auvopt.nlp.clock import remaining
from auvopt.nlp.crabbed import CRAB_NOTE, crabbed_baseline
from auvopt.nlp.guess import BaselinePlan
from auvopt.nlp.instance import Instance
from auvopt.nlp.solvers import SolveResult
from auvopt.nlp.transcription import Transcription
from auvopt.trajectory import Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

if TYPE_CHECKING:
    from auvopt.nlp.planner import Planner

__all__ = ["fallback", "finish", "with_earliest"]


def finish(planner: Planner, vehicle: Vehicle, wps: list[Waypoint], plan_b: BaselinePlan,
           tr: Transcription, inst: Instance, res: SolveResult) -> Trajectory:
    """One solve from one guess (a sweep's point): the accepted result, else the guess
    as a fallback (see the module docstring)."""
    out = accept(vehicle, checked_mission(wps, plan_b), tr, inst, res)
    if isinstance(out, Trajectory):
        above = above_guess(out, [plan_b], inst.objective)
        if above is None:
            return out
        out = above
    return fallback(planner, vehicle, wps, [plan_b], out, res, tr.structure.extras.environment)


def _nlp_earliest(planner: Planner, vehicle: Vehicle, wps: Sequence[Waypoint], k: int,
                  environment: Environment | None, limit: float) -> float | None:
    """Earliest arrival at waypoint ``k`` by the time-optimal NLP within ``limit`` s of
    wall time (None if it fails or there is no time left)."""
    if not limit > 0:
        return None
    try:
        with warnings.catch_warnings():  # an inner fallback is not the caller's result
            warnings.simplefilter("ignore", PlanWarning)
            fast = planner.plan(vehicle, [*wps[:k], wps[k].at(None)], objective="time",
                                environment=environment, max_wall_time=limit)
    except AuvoptError:
        return None
    return fast.end_time if fast.status is not Status.BASELINE_FALLBACK else None


def _late(planner: Planner, vehicle: Vehicle, wps: Sequence[Waypoint], plan_b: BaselinePlan,
          reason: str, environment: Environment | None, limit: float) -> SolverError:
    """The error when the rule-based plan cannot make a fixed arrival time (no proof of
    infeasibility exists, or :func:`~auvopt.plan` would have raised it): what the
    time-optimal trajectory found makes of that time."""
    k = next(i for i, (t, g, f) in enumerate(zip(plan_b.times, plan_b.targets, plan_b.fixed))
             if f and t > g)
    nlp_earliest = _nlp_earliest(planner, vehicle, wps, k, environment, limit)
    if nlp_earliest is None:
        found = "the time-optimal trajectory failed too"
    elif nlp_earliest <= plan_b.targets[k] * (1 + 1e-9):
        found = (f"the time-optimal trajectory reaches waypoint {k} at t={nlp_earliest:.6g} "
                 f"s, before the asked t={plan_b.targets[k]:g} s")
    else:
        found = (f"the fastest trajectory found reaches waypoint {k} at "
                 f"t={nlp_earliest:.6g} s, after the asked t={plan_b.targets[k]:g} s (a local "
                 "optimum, so no proof that the time is infeasible)")
    return SolverError(
        f"{vehicle.name}: the optimisation failed ({reason}) and the rule-based plan "
        f"cannot stand in (it reaches waypoint {k} at t={plan_b.times[k]:.6g} s); "
        f"{found}; try more iterations (max_iter), another solver or grid, or a later "
        "arrival", baseline_breaks=("arrival_time",))


def _breaks(plan: BaselinePlan, vehicle: Vehicle, environment: Environment | None) -> str:
    """What a guess that cannot stand in breaks, in words."""
    breaks = plan.unusable.split(", ")
    detail = (f" (needs {plan.trajectory.energy:.6g} J of a {vehicle.battery_capacity:.6g} J "
              "battery)" if "battery" in breaks else "")
    if environment is not None and not environment.is_calm and plan.source == "rules":
        detail += (" (it plans for still water and no terrain: in this environment its "
                   "water-relative motion and energy differ)")
    return f"{plan_name(plan)} breaks {plan.unusable}{detail}"


def fallback(planner: Planner, vehicle: Vehicle, wps: Sequence[Waypoint],
             plans: Sequence[BaselinePlan], reason: str, res: SolveResult | None = None,
             environment: Environment | None = None, limit: float = math.inf) -> Trajectory:
    """A guess that satisfies every limit, as ``baseline_fallback``: the rule-based
    baseline if it does, else the least-energy one.

    Raises
    ------
    SolverError
        When no guess can stand in: naming what each breaks (``baseline_breaks``: the
        limits they break together) and, when a fixed time was too early for the rules,
        what the time-optimal trajectory found (with ``planner``).
    """
    valid = [p for p in plans if p.as_given]
    if valid:  # the paper's baseline where it keeps every limit, else the cheapest guess
        rules = [p for p in valid if p.source == "rules"]
        best = rules[0] if rules else min(valid, key=lambda p: p.trajectory.energy)
        what = "the baseline" if best.source == "rules" else best.label
        warnings.warn(f"{vehicle.name}: falling back to {what}: {reason}", PlanWarning,
                      stacklevel=3)
        prefix = "baseline fallback" if best.source == "rules" else f"fallback to {best.label}"
        return replace(best.trajectory, status=Status.BASELINE_FALLBACK,
                       message=f"{prefix}: {reason}",
                       solver=None if res is None else res.stats())
    crabbed = _crabbed(vehicle, wps, plans, environment)
    if crabbed is not None:
        warnings.warn(f"{vehicle.name}: falling back to the baseline held on its track in the "
                      f"current: {reason}", PlanWarning, stacklevel=3)
        return replace(crabbed, message=f"baseline fallback: {reason}; {CRAB_NOTE}",
                       solver=None if res is None else res.stats())
    late = [p for p in plans if p.unusable == "late"]
    if late and len(late) == len(plans):
        raise _late(planner, vehicle, wps, late[0], reason, environment, limit)
    usable = [p for p in plans if p.unusable != "late"]
    breaks = tuple(sorted({b for p in usable for b in p.unusable.split(", ") if b}))
    text = "; ".join(_breaks(p, vehicle, environment) for p in usable)
    raise SolverError(
        f"{vehicle.name}: no trajectory found: the optimisation failed ({reason}) and {text}",
        baseline_breaks=breaks)


def _crabbed(vehicle: Vehicle, wps: Sequence[Waypoint], plans: Sequence[BaselinePlan],
             environment: Environment | None) -> Trajectory | None:
    """The cheapest guess that, flown on its track in the current, passes the check
    (:func:`auvopt.nlp.crabbed.crabbed_baseline`); None without a current or when none
    does. Guesses whose times miss the mission's are not tried."""
    if environment is None or environment.current is None:
        return None
    found = [crabbed_baseline(vehicle, p.trajectory, checked_mission(wps, p), p.times,
                              environment) for p in plans if p.unusable != "late"]
    flown = [t for t in found if t is not None]
    return min(flown, key=lambda t: t.energy) if flown else None


def with_earliest(planner: Planner, vehicle: Vehicle, waypoints: Sequence[Waypoint],
                  err: InfeasibleMission, environment: Environment | None, deadline: float
                  ) -> InfeasibleMission:
    """A mean-speed proof on a fixed arrival, stated as an early arrival: waypoint ``k``
    is asked for too early, with the earliest arrival the time-optimal trajectory makes
    (its verified arrival; the proof's bound when it fails). Other proofs unchanged."""
    if err.earliest_arrival is None or err.leg is None:
        return err
    k = err.leg + 1
    target = float(waypoints[k].t)  # type: ignore[arg-type]
    found = _nlp_earliest(planner, vehicle, list(waypoints), k, environment,
                          remaining(deadline))
    if found is not None and found > target:
        earliest, how = found, "(time-optimal trajectory)"
    else:
        earliest, how = err.earliest_arrival, "(the mean-speed bound)"
    return InfeasibleMission(
        f"{vehicle.name}: no feasible trajectory: waypoint {k} is asked for at t={target:g} s, "
        f"the earliest feasible arrival {how} is t={earliest:.6g} s; proof: {err}",
        limit="arrival_time", value=target, bound=earliest, leg=err.leg,
        earliest_arrival=earliest)
