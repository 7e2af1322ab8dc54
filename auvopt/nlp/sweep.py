"""Continuation along arrival times: one built NLP, each point warm-started from the last.

For a leg ``start -> stop`` and arrival times ``T_1 < T_2 < ...`` every point is an
energy-objective NLP of the same structure. The neighbour's solution is an excellent
guess once its time axis is stretched: the NLP's time variables are scaled by the
instance's own duration, so the same vector describes the same path flown in ``T_new``
once the speed-like controls are multiplied by ``(T_old/T_new)**e`` (see
:attr:`~auvopt.nlp.models.KindModel.time_exponents`). Multipliers are carried over,
rescaled with the objective scale. A warm solve that fails is retried cold before the
point falls back to the baseline.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from auvopt.environment import Environment
from auvopt.errors import AuvoptError, InfeasibleMission
from auvopt.nlp.acceptance import PlanWarning, status_of
from auvopt.nlp.clock import remaining
from auvopt.nlp.instance import Instance, make_instance
from auvopt.nlp.options import Objective, PlanOptions
from auvopt.nlp.outcome import finish
from auvopt.nlp.planner import Planner
from auvopt.nlp.solvers import SolveResult, solve
from auvopt.nlp.transcription import Structure, Transcription
from auvopt.nlp.tries import NEAR_SIDE
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["SweepPoint", "sweep"]

INFEASIBLE = "infeasible"


@dataclass(frozen=True)
class SweepPoint:
    """One arrival time of a sweep.

    Attributes
    ----------
    arrival_time : float
        Arrival time at the stop [s] (measured from the start's time).
    status : str
        A :class:`~auvopt.Status` value, or ``"infeasible"``.
    energy : float
        Energy of the returned trajectory [J] (``nan`` when infeasible).
    baseline_energy : float
        The rule-based plan's energy at this arrival time (``nan`` when it is infeasible).
    trajectory : Trajectory or None
    iterations : int
        Solver iterations spent on this point (warm try plus any cold retry).
    solve_seconds : float
        Solver wall time spent on this point [s].
    warm : bool
        Whether the returned solution came from a warm start.
    message : str
    """

    arrival_time: float
    status: str
    energy: float
    baseline_energy: float
    trajectory: Trajectory | None
    iterations: int
    solve_seconds: float
    warm: bool
    message: str


@dataclass
class _Previous:
    structure: Structure
    inst: Instance
    res: SolveResult


def _stretched(prev: _Previous, tr: Transcription, inst: Instance
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The neighbour's solution and multipliers, re-timed for ``inst``."""
    w = prev.res.w.copy()
    ratio = prev.inst.time_scale / inst.time_scale
    for j, e in enumerate(prev.structure.model.time_exponents):
        if e:
            w[tr.control_index[:, j]] *= ratio**e
    ex, lay = prev.structure.extras, tr.layout
    if ex.accel:  # node speeds ~ 1/T, accelerations ~ 1/T^2
        w[tr.node_index[:, lay.state("surge")]] *= ratio
        w[tr.control_index[:, lay.control("accel")]] *= ratio**2
    if ex.smooth_yaw:  # the previous interval's yaw rate ~ 1/T
        w[tr.node_index[:, lay.state("r_prev")]] *= ratio
    w = np.clip(w, inst.bounds.lbx, inst.bounds.ubx)
    obj_ratio = prev.inst.objective_scale / inst.objective_scale
    return w, prev.res.lam_x * obj_ratio, prev.res.lam_g * obj_ratio


def _point(planner: Planner, vehicle: Vehicle, start: Waypoint, stop: Waypoint, T: float,
           opts: PlanOptions, warm: bool, warm_solver: str, prev: _Previous | None,
           environment: Environment | None = None) -> tuple[SweepPoint, _Previous | None]:
    prep = planner.prepare(vehicle, [start, stop.at(float(start.t) + T)],  # type: ignore[arg-type]
                           Objective.ENERGY, opts, environment)[0]  # one structure per sweep
    wps, plan_b, structure, phases = prep.waypoints, prep.baseline, prep.structure, prep.phases
    if prev is not None and len(prev.structure.phase_intervals) == len(phases):
        structure = prev.structure  # keep one NLP along the sweep
    tr = planner.built(structure).transcription
    inst = make_instance(tr, vehicle, wps, plan_b, phases, Objective.ENERGY, 0.0)
    equality = list(np.asarray(inst.bounds.lbg == inst.bounds.ubg))
    base_e = plan_b.trajectory.energy if plan_b.as_given else math.nan
    iters, secs, used_warm = 0, 0.0, False
    deadline = time.monotonic() + opts.max_wall_time  # each point has its own budget
    res: SolveResult | None = None
    if warm and prev is not None and prev.structure == structure:
        w0, lam_x, lam_g = _stretched(prev, tr, inst)
        wopts = replace(opts, solver=warm_solver)
        _, wsolver = planner.solver(structure, wopts, True, equality)
        res = solve(wsolver, warm_solver, w0, inst.p, inst.bounds, lam_x, lam_g,
                    limit=remaining(deadline))
        iters, secs, used_warm = res.iterations, res.seconds, True
        if status_of(res) is None:
            res = None
    if res is None:
        _, csolver = planner.solver(structure, opts, False, equality)
        res = solve(csolver, opts.solver, inst.w0, inst.p, inst.bounds,
                    limit=remaining(deadline))
        iters, secs, used_warm = iters + res.iterations, secs + res.seconds, False
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlanWarning)  # the point's status says it
        traj = finish(planner, vehicle, wps, plan_b, tr, inst, res)
    nxt = _Previous(structure, inst, res) if status_of(res) is not None else prev
    if environment is not None and environment.zones and traj.planner == "nlp":
        traj = replace(traj, message=f"{traj.message}; {NEAR_SIDE}")
    point = SweepPoint(T, traj.status.value, traj.energy, base_e, traj, iters, secs, used_warm,
                       traj.message)
    return point, nxt


def sweep(planner: Planner, vehicle: Vehicle, start: Waypoint, stop: Waypoint,
          arrival_times: Sequence[float], opts: PlanOptions, *, warm: bool = True,
          warm_solver: str = "ipopt", environment: Environment | None = None,
          on_point: Callable[[], None] | None = None) -> list[SweepPoint]:
    """Energy-optimal trajectories for each arrival time, in ascending order of time.

    Parameters
    ----------
    arrival_times : sequence of float
        Durations ``T`` [s] from ``start.t`` to the arrival at ``stop`` (``stop.t`` is
        ignored), each > 0.
    warm : bool
        Warm-start each point from its predecessor (continuation); False solves every
        point cold from its own baseline (for comparisons).
    warm_solver : {"ipopt", "sqp-osqp"}
        Back end of the warm re-solves (cold solves use ``opts.solver``).
    environment : Environment, optional
        Currents, seabed and zones, as in :func:`auvopt.plan`.
    on_point : callable, optional
        Called with no argument after each point (a progress bar's tick).

    Returns
    -------
    list of SweepPoint
        One per arrival time, sorted by time; infeasible times have status
        ``"infeasible"`` and a message saying why.
    """
    out: list[SweepPoint] = []
    prev: _Previous | None = None
    for T in sorted(float(t) for t in arrival_times):
        try:
            point, prev = _point(planner, vehicle, start, stop, T, opts, warm, warm_solver, prev,
                                 environment)
        except InfeasibleMission as err:
            point = SweepPoint(T, INFEASIBLE, math.nan, math.nan, None, 0, 0.0, False, str(err))
        except AuvoptError as err:  # any other library error: reported per point
            point = SweepPoint(T, "error", math.nan, math.nan, None, 0, 0.0, False, str(err))
        out.append(point)
        if on_point is not None:
            on_point()
    return out
