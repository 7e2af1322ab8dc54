"""Re-planning the rest of a mission from the vehicle's actual state
(``docs/replanning.md``): :func:`replan_with` a given planner, below the planner that
offers it as :meth:`~auvopt.nlp.planner.Planner.replan` and :func:`auvopt.replan`.

The remaining mission is the state's position at ``t`` followed by the original
mission's waypoints the old plan reaches after ``t`` (their times kept). It is solved
first from the old plan's remainder (its path from ``t`` on, the state's displacement
from it faded out over the first remaining leg) with IPOPT's warm-start options, then
from the same guess cold (other back ends: once), then from the planner's own guesses
of the remaining mission (:meth:`~auvopt.nlp.planner.Planner.prepare`); the first
verified result is returned.

At the start the NLP pins its position to the state, its yaw and (torpedo) pitch
states to the state's and, when the vehicle has acceleration limits (the surge speed is
then a state), its surge speed to the state's. Without acceleration limits the speed is
a piecewise-constant control that may jump at any node, so there is nothing to pin; a
glider's pitch is its glide-angle control, likewise free. Every result passes
:func:`~auvopt.verify.verify` against the remaining mission with that start attitude
and speed.
"""

from __future__ import annotations

import math
import numbers
import time
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from auvopt.constraints import Constraint
from auvopt.environment import Environment, with_constraints
from auvopt.errors import InvalidInput, SolverError
from auvopt.mission import validate_mission
from auvopt.nlp.acceptance import accept, checked_mission
from auvopt.nlp.clock import remaining
from auvopt.nlp.guess import BaselinePlan, phases_of, split_intervals
from auvopt.nlp.instance import Instance, make_instance
from auvopt.nlp.options import Objective, PlanOptions, parse_objective
from auvopt.nlp.prepared import Prepared
from auvopt.nlp.solvers import Bounds, SolveResult, solve
from auvopt.nlp.state import VehicleState
from auvopt.nlp.transcription import Structure, Transcription
from auvopt.trajectory import Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint, wrap_angle

if TYPE_CHECKING:
    from auvopt.nlp.planner import Planner

__all__ = ["OLD_PLAN", "remaining_mission", "replan_with"]

#: the label of the guess made of the old plan's remainder
OLD_PLAN = "the old plan's remainder"
_TIME_TOL = 1e-9  #: relative slack on time comparisons (rounding only)


def _check_time(t: object, trajectory: Trajectory, wps: Sequence[Waypoint]) -> float:
    """``t`` as a float inside the old plan's and the mission's spans."""
    if isinstance(t, (bool, np.bool_)) or not isinstance(t, numbers.Real) \
            or not math.isfinite(float(t)):
        raise InvalidInput(f"re-plan time t must be a finite number of seconds, got {t!r}")
    tt = float(t)
    lo, hi = max(trajectory.start_time, float(wps[0].t)), trajectory.end_time  # type: ignore[arg-type]
    if wps[-1].t is not None:
        hi = min(hi, float(wps[-1].t))
    slack = _TIME_TOL * max(1.0, abs(hi))
    if not lo - slack <= tt <= hi + slack:
        raise InvalidInput(f"re-plan time t={tt:g} s is outside the mission "
                           f"[{lo:g}, {hi:g}] s")
    return min(max(tt, lo), hi)


def _arrivals(wps: Sequence[Waypoint], trajectory: Trajectory) -> list[float]:
    """When the old plan reaches each mission waypoint [s]: its time, or for a free one
    the first plan node at its position (within 1e-6 of its scale) after the previous
    arrival; ``-inf`` for a free one the plan never visits (passed before the plan
    started: the plan is itself a re-plan)."""
    times, points = trajectory.times, trajectory.points
    out: list[float] = []
    lo = 0
    for w in wps:
        if w.t is not None:
            out.append(float(w.t))
            lo = int(np.searchsorted(times, float(w.t), side="left"))
            continue
        errs = np.max(np.abs(points[lo:] - np.array(w.position)), axis=1)
        allow = 1e-6 * max(1.0, float(np.max(np.abs(w.position))))
        hits = np.flatnonzero(errs <= allow)
        if hits.size == 0:
            out.append(-math.inf)
            continue
        lo += int(hits[0])
        out.append(float(times[lo]))
    return out


def remaining_mission(mission: Sequence[Waypoint], trajectory: Trajectory, t: float,
                      state: VehicleState) -> tuple[list[Waypoint], list[float]]:
    """The mission left at ``t``: the state's position at ``t``, then every mission
    waypoint the old plan reaches after ``t`` (times as given, free ones free).

    Returns
    -------
    (list of Waypoint, list of float)
        The waypoints and when the old plan reaches each [s] (``t`` first).

    Raises
    ------
    InvalidInput
        No mission waypoint is reached after ``t``.
    """
    arrivals = _arrivals(mission, trajectory)
    slack = _TIME_TOL * max(1.0, abs(t))
    after = [(w, a) for w, a in zip(mission, arrivals) if a > t + slack]
    if not after:
        raise InvalidInput(f"no mission waypoint is left after t={t:g} s (the last is "
                           f"reached at t={arrivals[-1]:g} s): nothing to re-plan")
    return ([state.waypoint(t), *(w for w, _ in after)], [t, *(a for _, a in after)])


def _old_plan_guess(trajectory: Trajectory, t: float, state: VehicleState,
                    arrivals: list[float], like: BaselinePlan) -> BaselinePlan:
    """The old plan from ``t`` on as a guess: it starts at the state (the displacement
    fades out linearly until the first remaining waypoint) with the state's attitude;
    ``like`` (the planner's own first guess) gives the fixed times and the energy scale."""
    times, points = trajectory.times, trajectory.points
    keep = times > t + _TIME_TOL * max(1.0, abs(t))
    offset = np.array(state.position) - trajectory.positions(t)[0]
    fade = np.clip((arrivals[1] - times[keep]) / (arrivals[1] - t), 0.0, 1.0)
    pts = points[keep] + fade[:, None] * offset
    wps = [state.waypoint(t), *(Waypoint(float(s), *map(float, p))
                                for s, p in zip(times[keep], pts))]
    knots = trajectory.attitude_knots
    yaw_old = float(trajectory.attitude(t, wrap=False)[0, 0])
    first = [t, yaw_old + wrap_angle(state.yaw - yaw_old), state.pitch]
    rows = np.vstack([first, knots[knots[:, 0] > t + _TIME_TOL * max(1.0, abs(t))]])
    guess = Trajectory(waypoints=wps, actions=["straight"] * (len(wps) - 1) + ["stop"],
                       energy=like.trajectory.energy, status=Status.OPTIMAL,
                       vehicle=trajectory.vehicle, planner="nlp", attitude_knots=rows)
    targets = [a if not f else float(like.targets[i]) for i, (a, f)
               in enumerate(zip(arrivals, like.fixed))]
    return BaselinePlan(guess, list(arrivals), list(like.fixed), targets, False,
                        "a guess only", "old plan", like.yoyos)


def _pin_start(tr: Transcription, inst: Instance, state: VehicleState) -> Instance:
    """The instance with the start yaw, pitch (torpedo) and surge speed (acceleration
    limits) pinned to the state's (the yaw unwrapped next to the guess's)."""
    m, lay, ni = tr.structure.model, tr.layout, tr.node_index
    lbx, ubx, w0 = inst.bounds.lbx.copy(), inst.bounds.ubx.copy(), inst.w0.copy()

    def pin(name: str, value: float) -> None:
        i = ni[0, lay.state(name)]
        lbx[i] = ubx[i] = w0[i] = value

    iy = ni[0, lay.state(m.attitude_names[0])]
    pin(m.attitude_names[0], float(w0[iy]) + wrap_angle(state.yaw - float(w0[iy])))
    if "theta" in m.attitude_names:
        pin("theta", state.pitch)
    if tr.structure.extras.accel:
        pin("surge", state.speed)
    return replace(inst, bounds=Bounds(lbx, ubx, inst.bounds.lbg, inst.bounds.ubg), w0=w0)


def _attempt(planner: Planner, vehicle: Vehicle, prep: Prepared, obj: Objective,
             opts: PlanOptions, state: VehicleState, warm: bool, limit: float
             ) -> Trajectory | str:
    """One solve from one guess with the start pinned: the verified result or why not.

    ``warm``: IPOPT's warm-start options (a barrier parameter near 0 from the start), for
    a guess that is close to the optimum already; the multipliers start at 0, as the old
    plan's are not kept."""
    tr = planner.built(prep.structure).transcription
    inst = make_instance(tr, vehicle, prep.waypoints, prep.baseline, prep.phases, obj,
                         opts.time_price)
    inst = _pin_start(tr, inst, state)
    equality = list(np.asarray(inst.bounds.lbg == inst.bounds.ubg))
    tr, fn = planner.solver(prep.structure, opts, warm, equality)
    try:
        res = solve(fn, opts.solver, inst.w0, inst.p, inst.bounds, limit=limit)
    except RuntimeError as err:  # a back end that raises is a failed solve, not a crash
        res = SolveResult.from_error(inst.w0, len(inst.bounds.lbg), err, opts.solver)
    mission = checked_mission(prep.waypoints, prep.baseline)
    return accept(vehicle, mission, tr, inst, res, initial_attitude=(state.yaw, state.pitch),
                  initial_speed=state.speed)


def _old_plan_prepared(trajectory: Trajectory, t: float, state: VehicleState,
                       arrivals: list[float], first: Prepared, opts: PlanOptions
                       ) -> Prepared:
    """The old plan's remainder as a prepared guess, on its own phase grid."""
    plan_b = _old_plan_guess(trajectory, t, state, arrivals, first.baseline)
    model = first.structure.model
    phases = phases_of(model, plan_b)
    structure = Structure(model, tuple(split_intervals(phases, opts.grid)),
                          first.structure.extras)
    return Prepared(first.waypoints, plan_b, structure, phases)


def replan_with(planner: Planner, trajectory: Trajectory, t: float, state: VehicleState, *,
                vehicle: Vehicle, mission: Sequence[Waypoint],
                objective: str | Objective = "energy", environment: Environment | None = None,
                constraints: Sequence[Constraint] | None = None, **options: Any
                ) -> Trajectory:
    """:func:`~auvopt.replan` with a given planner (and its cache of built NLPs)."""
    obj, opts = parse_objective(objective), PlanOptions.from_kwargs(options)
    env = with_constraints(environment, constraints)
    if not isinstance(trajectory, Trajectory):
        raise InvalidInput(f"trajectory must be a Trajectory, got {type(trajectory).__name__}")
    if not isinstance(state, VehicleState):
        raise InvalidInput(f"state must be a VehicleState, got {type(state).__name__}")
    wps = validate_mission(vehicle, mission, require_times=False)
    if obj is not Objective.ENERGY:  # these objectives ignore the last time, as plan does
        wps[-1] = wps[-1].at(None)
    tt = _check_time(t, trajectory, wps)
    state.check(vehicle)
    rest, arrivals = remaining_mission(wps, trajectory, tt, state)
    deadline = time.monotonic() + opts.max_wall_time
    prepared = planner.prepare(vehicle, rest, obj, opts, env)
    old = _old_plan_prepared(trajectory, tt, state, arrivals, prepared[0], opts)
    # only IPOPT has warm-start options: the other back ends solve the old plan once
    tries = ([(OLD_PLAN, old, True), (f"{OLD_PLAN} (cold)", old, False)]
             if opts.solver == "ipopt" else [(OLD_PLAN, old, False)])
    tries += [(p.baseline.label, p, False) for p in prepared]
    failures: list[str] = []
    for label, prep, warm in tries:
        if remaining(deadline) <= 0:
            failures.append(f"the wall-time limit of {opts.max_wall_time:g} s "
                            "(max_wall_time) was reached")
            break
        out = _attempt(planner, vehicle, prep, obj, opts, state, warm, remaining(deadline))
        if isinstance(out, Trajectory):
            note = f"re-planned at t={tt:g} s from {label}"
            return replace(out, message="; ".join([note, *failures, out.message]))
        failures.append(f"{label} failed: {out}")
    raise SolverError(f"{vehicle.name}: re-plan at t={tt:g} s failed: " + "; ".join(failures))
