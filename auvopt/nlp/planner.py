"""``plan``: the optimisation planner (``docs/models.md`` §3–§8).

Pipeline (``docs/architecture.md``): validate -> baseline (initial guess, fallback) ->
phases -> cached NLP for the structure -> bounds and guess for this mission -> solve ->
trajectory -> independent verification -> result, or what stands in for it
(:mod:`auvopt.nlp.acceptance`); the guesses tried in turn are :mod:`auvopt.nlp.tries`.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from collections.abc import Hashable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from auvopt.constraints import Constraint
from auvopt.environment import Environment, check_environment, with_constraints
from auvopt.errors import InfeasibleMission, InvalidInput, SolverError
from auvopt.mission import validate_mission
from auvopt.nlp.acceptance import (
    ENERGY_SLACK,
    PlanWarning,
    above_guess,
    accept,
    checked_mission,
    status_of,
)
from auvopt.nlp.candidates import candidates
from auvopt.nlp.clock import remaining
from auvopt.nlp.extras import extras_for
from auvopt.nlp.guess import phases_of, split_intervals
from auvopt.nlp.instance import make_instance
from auvopt.nlp.models import model_for
from auvopt.nlp.options import Objective, PlanOptions, parse_objective
from auvopt.nlp.outcome import fallback, with_earliest
from auvopt.nlp.prepared import Prepared
from auvopt.nlp.proofs import check_battery, check_reachable, clearly_optimal
from auvopt.nlp.relaxed import plan_relaxed
from auvopt.nlp.replan import replan_with
from auvopt.nlp.solvers import BuiltSolver, SolveResult, build_solver, solve, upgraded
from auvopt.nlp.state import VehicleState
from auvopt.nlp.transcription import Structure, Transcription
from auvopt.nlp.tries import (
    Try,
    alternatives,
    hits_floor,
    noted,
    other_back_end,
    try_label,
    unique_plans,
)
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["ENERGY_SLACK", "PlanWarning", "Planner", "Prepared", "default_planner", "plan",
           "replan", "status_of"]


@dataclass
class _Built:
    transcription: Transcription
    solvers: dict[Hashable, BuiltSolver]


class Planner:
    """A reusable optimisation planner holding a cache of built NLPs.

    NLPs are built once per (kind, phase grid, extras) and reused with the mission as
    parameters and bounds; solvers once per (back end, warm-start flag, limits, and for
    fatrop the equality flags of the constraints).

    Parameters
    ----------
    cache_size : int
        How many NLP structures to keep (least recently used are dropped).
    """

    def __init__(self, cache_size: int = 32) -> None:
        self._cache: OrderedDict[Structure, _Built] = OrderedDict()
        self._cache_size = cache_size

    def built(self, structure: Structure) -> _Built:
        """The (cached) transcription of a structure."""
        if structure in self._cache:
            self._cache.move_to_end(structure)
            return self._cache[structure]
        b = _Built(Transcription(structure), {})
        self._cache[structure] = b
        if len(self._cache) > self._cache_size:
            self._cache.popitem(last=False)
        return b

    def solver(self, structure: Structure, opts: PlanOptions, warm: bool,
               equality: list[bool]) -> tuple[Transcription, BuiltSolver]:
        """The (cached) solver of a structure and back end.

        fatrop is built with the constraints' equality flags, so they are part of its key;
        every ``sqp-osqp`` solver of a structure shares one set of derivative functions and
        one OSQP workspace (:mod:`auvopt.nlp.sqp`). An IPOPT solver whose functions compile
        in the background is handed out compiled once they are (:mod:`auvopt.nlp.compiled`).
        """
        b = self.built(structure)
        flags = tuple(equality) if opts.solver == "fatrop" else ()
        key = (opts.solver, opts.max_iter, opts.tol, warm, flags)
        if key not in b.solvers:
            b.solvers[key] = build_solver(b.transcription, opts.solver, max_iter=opts.max_iter,
                                          tol=opts.tol, warm=warm, equality=equality)
        b.solvers[key] = upgraded(b.solvers[key])
        return b.transcription, b.solvers[key]

    def prepare(self, vehicle: Vehicle, waypoints: Sequence[Waypoint],
                objective: Objective, opts: PlanOptions,
                environment: Environment | None = None, arrival: float | None = None
                ) -> list[Prepared]:
        """Validate, check the proofs of infeasibility, and make every initial guess of
        the mission ready for the NLP (:mod:`auvopt.nlp.candidates`), in the order tried
        (``arrival``: a free last arrival's guess time, there first).

        Raises
        ------
        InfeasibleMission
            A necessary condition fails (:mod:`auvopt.nlp.proofs`).
        SolverError
            No initial guess can be built (each refusal is named).
        """
        wps = validate_mission(vehicle, waypoints, require_times=False)
        env = check_environment(environment)
        if env is not None:
            env.check_mission(wps)
        free_last = objective is not Objective.ENERGY or wps[-1].t is None
        if objective is Objective.ENERGY and wps[-1].t is None and vehicle.hotel_power <= 0:
            raise InvalidInput(
                "objective 'energy' with a free final time needs hotel power > 0 (else the "
                "energy falls without bound as the arrival moves later); give the last "
                "waypoint a time or use objective='weighted' with a time_price")
        fixed = [w.t is not None for w in wps[:-1]] + [wps[-1].t is not None and not free_last]
        check_reachable(vehicle, wps, fixed, env)
        check_battery(vehicle, wps, fixed, env)
        found = candidates(vehicle, wps, free_last, env, opts.yoyos, arrival)
        if not found.plans:
            raise SolverError(f"{vehicle.name}: no initial guess for the optimiser: "
                              + "; ".join(found.refusals))
        model = model_for(vehicle)
        extras = extras_for(vehicle, model, env, opts.clearance_samples)
        out = []
        for plan_b in found.plans:
            phases = phases_of(model, plan_b)
            counts = tuple(split_intervals(phases, opts.grid))
            out.append(Prepared(wps, plan_b, Structure(model, counts, extras), phases))
        return out

    def plan(self, vehicle: Vehicle, waypoints: Sequence[Waypoint],
             objective: str | Objective = "energy", environment: Environment | None = None,
             *, constraints: Sequence[Constraint] | None = None, **options: Any) -> Trajectory:
        """See :func:`auvopt.plan`."""
        obj = parse_objective(objective)
        opts = PlanOptions.from_kwargs(options)
        if obj is Objective.WEIGHTED and opts.time_price <= 0:
            raise InvalidInput("objective 'weighted' needs time_price > 0 [J/s]")
        env = with_constraints(environment, constraints)
        relaxed = plan_relaxed(
            lambda free, wall: self.plan(vehicle, waypoints, obj, free,
                                         **{**options, "max_wall_time": wall}),
            vehicle, waypoints, env, opts, free_last=obj is not Objective.ENERGY)
        if relaxed.result is not None:
            return relaxed.result
        deadline = time.monotonic() + opts.max_wall_time - relaxed.spent
        prepared: dict[PlanOptions, list[Prepared]] = {}  # the guesses once per option set

        def prep(o: PlanOptions) -> list[Prepared]:
            if o not in prepared:
                prepared[o] = self.prepare(vehicle, waypoints, obj, o, env, relaxed.arrival)
            return prepared[o]

        try:
            first = prep(opts)
        except InfeasibleMission as err:
            raise with_earliest(self, vehicle, waypoints, err, env, deadline) from None
        alts = alternatives(vehicle, env, opts, lambda: hits_floor(env, first[0].baseline))
        tries = [(t, p) for t in alts for p in prep(t.options)]
        return self._search(vehicle, obj, tries, env, deadline, exhaustive=(
            obj is Objective.ENERGY and len(first) > 1))

    def replan(self, trajectory: Trajectory, t: float, state: VehicleState, *,
               vehicle: Vehicle, mission: Sequence[Waypoint],
               objective: str | Objective = "energy", environment: Environment | None = None,
               constraints: Sequence[Constraint] | None = None, **options: Any) -> Trajectory:
        """See :func:`auvopt.replan` (:mod:`auvopt.nlp.replan`)."""
        return replan_with(self, trajectory, t, state, vehicle=vehicle, mission=mission,
                           objective=objective, environment=environment,
                           constraints=constraints, **options)

    def _search(self, vehicle: Vehicle, obj: Objective, tries: list[tuple[Try, Prepared]],
                env: Environment | None, deadline: float, exhaustive: bool) -> Trajectory:
        """Solve the tries in turn until ``deadline``: every try with the back end asked
        for, then, if none was accepted, with the back end of
        :func:`~auvopt.nlp.tries.other_back_end` (the other interior-point solver after a
        local verdict of infeasibility, the SQP after an iteration limit); the first
        accepted result, or with ``exhaustive`` the
        least-energy one, else what stands in (``docs/models.md`` §6)."""
        failures: list[str] = []
        found: list[tuple[Try, Prepared, Trajectory]] = []
        primary = tries[0][0].options.solver
        res: SolveResult | None = None  # the last solve of the back end asked for
        solver: str | None = primary
        while solver is not None and not found:
            for k, (t, prep) in enumerate(tries):
                if remaining(deadline) <= 0:
                    failures.append(f"{len(tries) - k} tries not made: the wall-time limit "
                                    f"of {t.options.max_wall_time:g} s (max_wall_time) was "
                                    "reached")
                    break
                out, last = self._attempt(vehicle, prep, obj, t, solver, remaining(deadline))
                res = last if solver == primary else res
                if isinstance(out, str):
                    failures.append(f"{try_label(t, prep)} failed: {out}")
                    continue
                found.append((t, prep, out))
                if not exhaustive or clearly_optimal(vehicle, prep.waypoints, out.energy, env):
                    break
            solver = (other_back_end(primary, failures)
                      if solver == primary and remaining(deadline) > 0 else None)
        plans = unique_plans([prep.baseline for _, prep in tries])
        if found:
            t, prep, best = min(found, key=lambda f: f[2].energy)
            above = above_guess(best, plans, obj)
            if above is None:
                return noted(best, env, t.guess, failures, try_label(t, prep))
            failures.append(above)
        return fallback(self, vehicle, tries[0][1].waypoints, plans, "; ".join(failures), res,
                        env, remaining(deadline))

    def _attempt(self, vehicle: Vehicle, prepared: Prepared, obj: Objective, attempt: Try,
                 solver: str, limit: float) -> tuple[Trajectory | str, SolveResult]:
        """One solve from one initial guess with one back end: the verified result, or
        why there is none (:func:`~auvopt.nlp.acceptance.accept`)."""
        opts, structure = replace(attempt.options, solver=solver), prepared.structure
        tr = self.built(structure).transcription
        inst = make_instance(tr, vehicle, prepared.waypoints, prepared.baseline,
                             prepared.phases, obj, opts.time_price, attempt.guess)
        equality = list(np.asarray(inst.bounds.lbg == inst.bounds.ubg))
        tr, fn = self.solver(structure, opts, False, equality)
        try:
            res = solve(fn, opts.solver, inst.w0, inst.p, inst.bounds, limit=limit)
        except RuntimeError as err:  # a back end that raises is a failed solve, not a crash
            res = SolveResult.from_error(inst.w0, len(inst.bounds.lbg), err, opts.solver)
        mission = checked_mission(prepared.waypoints, prepared.baseline)
        return accept(vehicle, mission, tr, inst, res), res


class _PerThread(threading.local):
    """One planner (and so one set of built CasADi solvers) per thread: a CasADi Function
    must not be evaluated by two threads at once."""

    def __init__(self) -> None:
        self.planner = Planner()


_THREADS = _PerThread()


def default_planner() -> Planner:
    """The calling thread's planner (its cache serves :func:`plan` and the sweeps)."""
    return _THREADS.planner


def plan(vehicle: Vehicle, waypoints: Sequence[Waypoint], objective: str | Objective = "energy",
         *, environment: Environment | None = None,
         constraints: Sequence[Constraint] | None = None, **options: Any) -> Trajectory:
    """Optimal trajectory through waypoints: a CasADi NLP per vehicle kind.

    Parameters
    ----------
    vehicle : Vehicle
    waypoints : sequence of Waypoint
        At least two; the first needs a time. Later times may be ``None`` (free); with
        ``objective="time"`` or ``"weighted"`` the last time is ignored.
    objective : {"energy", "time", "weighted"}
        ``energy``: minimise ``E = integral (P + P_hotel) dt`` [J] with the given arrival
        times. ``time``: minimise the final arrival time. ``weighted``: minimise
        ``E + time_price * T``.
    environment : Environment, optional
        Currents, seabed and no-go zones (:mod:`auvopt.environment`). The vehicle's limits
        and power apply to its velocity through the water ``v_w = g - c``, ``g`` the
        ground velocity of a chord and ``c`` the current at its midpoint; the path keeps
        ``z <= seabed(x, y) - min_altitude`` and outside every zone (margin included) at
        every checked point. Around zones the result is a local optimum: its ``message``
        says which side of them it passes.
    constraints : sequence of Constraint, optional
        Conditions on position and time (:class:`~auvopt.constraints.Constraint`: the
        user's own, an operating area, an acoustic range or link; ``docs/constraints.md``),
        added to the environment's own; each one's clearance ``>= 0`` on the whole path.
    **options
        :class:`~auvopt.nlp.options.PlanOptions` fields: ``grid`` (intervals per leg,
        default 40), ``solver`` (``"ipopt"``, ``"fatrop"``, ``"sqp-osqp"``),
        ``time_price`` [J/s], ``yoyos`` (glider), ``max_iter``, ``tol``,
        ``max_wall_time`` [s] (default 60: the wall time of the call's solves).

    Returns
    -------
    Trajectory
        ``status`` ``"optimal"`` (or ``"acceptable"``): verified NLP result whose
        ``waypoints`` are the grid nodes; ``"baseline_fallback"``: no solve was accepted,
        this is a verified guess that keeps every limit of the vehicle, the rule-based
        baseline where it does (else ``planner`` names the saw-tooth or Dubins path; a
        :class:`PlanWarning` is issued). The initial guesses, the tries and the
        fallback are described in ``docs/models.md`` §5-§6.

    Raises
    ------
    InvalidInput
        Malformed waypoints, options (unknown names list the known ones) or environment.
    InfeasibleMission
        Only with a proof stated in the message (``docs/models.md`` §6): a waypoint
        outside the depth envelope, below the seabed's floor (``limit="seabed"``) or
        inside a no-go zone (``limit="no_go_zone"``), or where a constraint's clearance is
        negative at its time (``limit`` the constraint's name); a leg whose mean speed breaks a
        bound of the kind (reported for a fixed arrival as ``limit="arrival_time"`` with
        ``earliest_arrival``); a current that cannot be beaten; a battery below the
        least energy (``limit="battery"``).
    SolverError
        Every try failed and no guess can stand in; the message names what was tried
        and what each guess breaks.

    Examples
    --------
    The paper's Remus leg, 15 m across and 40 m down in 200 s, at least energy; and the
    same leg as fast as it can be flown (a free arrival, ``t=None``):

    >>> import auvopt
    >>> remus = auvopt.load_vehicle("remus")
    >>> mission = [auvopt.Waypoint(t=0.0, x=0.0, y=0.0, z=0.0),
    ...            auvopt.Waypoint(t=200.0, x=15.0, y=0.0, z=40.0)]
    >>> best = auvopt.plan(remus, mission, objective="energy")
    >>> print(best.status, f"{best.energy:.1f} J in {best.duration:.1f} s")
    optimal 113.5 J in 200.0 s
    >>> fastest = auvopt.plan(remus, [mission[0], auvopt.Waypoint(None, 15.0, 0.0, 40.0)],
    ...                       objective="time")
    >>> print(fastest.status, f"arrives at {fastest.end_time:.1f} s")
    optimal arrives at 21.6 s
    """
    return default_planner().plan(vehicle, waypoints, objective, environment,
                                  constraints=constraints, **options)


def replan(trajectory: Trajectory, t: float, state: VehicleState, *, vehicle: Vehicle,
           mission: Sequence[Waypoint], objective: str | Objective = "energy",
           environment: Environment | None = None,
           constraints: Sequence[Constraint] | None = None, **options: Any) -> Trajectory:
    """Re-plan the rest of a mission from the vehicle's actual state at time ``t``.

    Parameters
    ----------
    trajectory : Trajectory
        The plan being flown (the old plan): its remainder is the first initial guess.
    t : float
        When the state holds [s], inside the mission and the old plan, before the
        mission's last waypoint.
    state : VehicleState
        Position [m], yaw and pitch [rad] and surge speed through the water [m/s] at
        ``t`` (:meth:`VehicleState.from_trajectory` reads it from a plan).
    vehicle : Vehicle
    mission : sequence of Waypoint
        The original mission (the old plan's): the waypoints it reaches after ``t`` are
        the rest of the mission, their times kept (free ones stay free).
    objective : {"energy", "time", "weighted"}
        As in :func:`auvopt.plan`.
    environment : Environment, optional
        What to plan in (a forecast current, seabed, zones), as in :func:`auvopt.plan`.
    constraints : sequence of Constraint, optional
        Conditions on position and time (:class:`~auvopt.constraints.Constraint`,
        ``docs/constraints.md``), added to the environment's own.
    **options
        :class:`~auvopt.nlp.options.PlanOptions` fields; ``max_wall_time`` [s] bounds
        the solves of the call together.

    Returns
    -------
    Trajectory
        The verified plan from ``t``: its first waypoint is the state's position at ``t``,
        it starts with the state's yaw, (torpedo) pitch and, for a vehicle with
        acceleration limits, surge speed (``docs/replanning.md`` says what is pinned), and
        it passes :func:`~auvopt.verify.verify` against the remaining mission. ``message``
        says which guess it was solved from.

    Raises
    ------
    InvalidInput
        ``t`` outside the mission or the old plan, no mission waypoint left after ``t``,
        a state outside the vehicle's envelope (depth, ``max_speed``, torpedo
        ``max_pitch``), malformed arguments; the message names the value and the limit.
    InfeasibleMission
        A proof that the remaining mission cannot be flown (as :func:`auvopt.plan`).
    SolverError
        No solve was accepted (there is no fallback: no guess starts in the state).
    """
    return replan_with(default_planner(), trajectory, t, state, vehicle=vehicle,
                       mission=mission, objective=objective, environment=environment,
                       constraints=constraints, **options)
