"""Closed-loop study: fly a plan in the true current, re-plan from the simulated state
with the forecast (``docs/replanning.md``).

The plan (open loop) is made once with the *forecast* environment. The vehicle flies
its velocity commands *through the water*: on each plan segment the ground chord minus
the forecast current at the chord's midpoint (the planner's model). The simulator
integrates :math:`\\dot p = v_w(t) + c_{true}(p, t)` with the RK4 of
:func:`auvopt.analysis.drift.fly`. Every ``replan_every`` seconds it takes the simulated
state (the position, the plan's attitude and commanded water speed), re-plans the rest
of the mission with the forecast (:func:`auvopt.replan`, warm-started from the plan
being flown) and flies on with the new plan.

Re-plan rule (``T`` the end of the plan being flown, ``h`` = ``min_horizon``): a re-plan
is made at ``t0 + k * replan_every`` (k = 1, 2, ...) while that is at most ``T - h``, and
a closing one at ``T - h`` when that is more than ``h / 2`` after the previous re-plan
(the drift of a wrong forecast grows with the time flown blind, so the last stretch
flown without a re-plan is at most ``h`` long, not up to ``replan_every + h``); then the
last plan is flown out. A re-plan that fails (:class:`~auvopt.InfeasibleMission`,
:class:`~auvopt.SolverError`, a state outside the envelope) is recorded and the plan
being flown is kept.

Energy is that of the commands flown: ``sum (P(v_w) + P_hotel) dt`` over the segments
(:func:`auvopt.vehicle.power.motion_power`) plus the yaw power of the attitude flown, each
plan counted over the time it was flown.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from auvopt.analysis.drift import fly
from auvopt.constraints import Constraint
from auvopt.environment import Environment, check_environment, with_constraints
from auvopt.errors import InfeasibleMission, InvalidInput, SolverError
from auvopt.nlp.guess_env import midpoint_current
from auvopt.nlp.planner import Planner, default_planner
from auvopt.nlp.state import VehicleState
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.vehicle.power import motion_power, yaw_power
from auvopt.waypoint import Waypoint

__all__ = ["ClosedLoopResult", "ReplanRecord", "closed_loop", "flown_energy",
           "next_replan", "water_commands"]

FloatArray = NDArray[np.float64]
FAILED = "failed"


@dataclass(frozen=True)
class ReplanRecord:
    """One re-plan of a closed loop.

    Attributes
    ----------
    time : float
        When it was made [s] (mission time).
    wall_seconds : float
        Its wall time [s].
    status : str
        The new plan's :class:`~auvopt.Status` value, or ``"failed"`` (the old plan kept).
    iterations : int
        Solver iterations (0 when failed).
    message : str
        The new plan's message, or the error's.
    """

    time: float
    wall_seconds: float
    status: str
    iterations: int
    message: str

    @property
    def failed(self) -> bool:
        """Whether the re-plan failed and the previous plan was kept."""
        return self.status == FAILED


@dataclass(frozen=True, eq=False)
class ClosedLoopResult:
    """Open loop against closed loop in the true current (:func:`closed_loop`).

    Attributes
    ----------
    vehicle : str
    goal : tuple of float
        The mission's last waypoint ``(x, y, z)`` [m].
    open_loop_error, closed_loop_error : float
        Distance [m] from the goal at the end of the (last) plan, flown in the true current.
    open_loop_energy, closed_loop_energy : float
        Energy of the commands flown [J].
    replans : tuple of ReplanRecord
        Every re-plan tried, in time order.
    times : ndarray, shape (m,)
        Times of the closed loop's flown track [s] (plan nodes and re-plan times).
    positions : ndarray, shape (m, 3)
        Its ground positions [m].
    open_times, open_positions : ndarray
        The open loop's flown track, likewise.
    replan_every, min_horizon : float
        The re-plan period and the rule's horizon [s].
    """

    vehicle: str
    goal: tuple[float, float, float]
    open_loop_error: float
    open_loop_energy: float
    closed_loop_error: float
    closed_loop_energy: float
    replans: tuple[ReplanRecord, ...]
    times: FloatArray
    positions: FloatArray
    open_times: FloatArray
    open_positions: FloatArray
    replan_every: float
    min_horizon: float

    @property
    def n_replans(self) -> int:
        """Re-plans that replaced the plan (failed ones excluded)."""
        return sum(not r.failed for r in self.replans)

    @property
    def n_failed(self) -> int:
        """Re-plans that failed (the previous plan was kept)."""
        return sum(r.failed for r in self.replans)

    @property
    def replan_seconds(self) -> FloatArray:
        """Wall time of every re-plan tried [s]."""
        return np.array([r.wall_seconds for r in self.replans], dtype=float)

    def table(self) -> str:
        """Open and closed loop side by side, and the re-plans' wall times, as text."""
        w = self.replan_seconds
        wall = (f"median {np.median(w):.3f} s, max {np.max(w):.3f} s" if w.size else "none")
        return "\n".join([
            f"{'':14} {'arrival error [m]':>18} {'energy [J]':>14}",
            f"{'open loop':14} {self.open_loop_error:18.3f} {self.open_loop_energy:14.3f}",
            f"{'closed loop':14} {self.closed_loop_error:18.3f} "
            f"{self.closed_loop_energy:14.3f}",
            f"re-plans: {self.n_replans} made, {self.n_failed} failed "
            f"(every {self.replan_every:g} s, the last {self.min_horizon:g} s before the "
            f"end); wall time {wall}"])

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready built-in types (units in the key names)."""
        return {
            "vehicle": self.vehicle, "goal_m": list(self.goal),
            "open_loop_error_m": self.open_loop_error,
            "open_loop_energy_J": self.open_loop_energy,
            "closed_loop_error_m": self.closed_loop_error,
            "closed_loop_energy_J": self.closed_loop_energy,
            "replan_every_s": self.replan_every, "min_horizon_s": self.min_horizon,
            "replans": [{"time_s": r.time, "wall_s": r.wall_seconds, "status": r.status,
                         "iterations": r.iterations, "message": r.message}
                        for r in self.replans],
            "track": {"time_s": self.times.tolist(), "position_m": self.positions.tolist()},
            "open_track": {"time_s": self.open_times.tolist(),
                           "position_m": self.open_positions.tolist()},
        }


def water_commands(plan: Trajectory, forecast: Environment | None) -> FloatArray:
    """The plan's velocity through the water on each segment [m/s], shape (n-1, 3): the
    ground chord's velocity minus the forecast current at its midpoint (0 on segments of
    zero duration)."""
    times, points = plan.times, plan.points
    v = plan.segment_velocities() - midpoint_current(forecast, points, times)
    out: FloatArray = np.where((np.diff(times) > 0)[:, None], v, 0.0)
    return out


def flown_energy(vehicle: Vehicle, plan: Trajectory, commands: FloatArray, t_a: float,
                 t_b: float) -> float:
    """Energy [J] of flying ``plan``'s water ``commands`` from ``t_a`` to ``t_b``: motion,
    hotel and yaw power over the parts of the segments and attitude intervals inside."""
    times = plan.times
    lo, hi = np.clip(times[:-1], t_a, t_b), np.clip(times[1:], t_a, t_b)
    power = np.array([motion_power(vehicle, *v) for v in commands])
    energy = float(np.dot(power, hi - lo)) + vehicle.hotel_power * (t_b - t_a)
    if vehicle.k_yaw > 0:
        k = plan.attitude_knots
        dt = np.diff(k[:, 0])
        rate = np.divide(np.diff(k[:, 1]), dt, out=np.zeros_like(dt), where=dt > 0)
        span = np.clip(k[1:, 0], t_a, t_b) - np.clip(k[:-1, 0], t_a, t_b)
        energy += float(sum(yaw_power(vehicle, r) * s for r, s in zip(rate, span)))
    return energy


@dataclass
class _Leg:
    """What one stretch of flight adds to the track."""

    times: FloatArray
    positions: FloatArray
    energy: float


def _fly(vehicle: Vehicle, plan: Trajectory, forecast: Environment | None,
         truth: Environment | None, start: FloatArray, t_a: float, t_b: float,
         max_step: float) -> _Leg:
    cmd = water_commands(plan, forecast)
    current = None if truth is None else truth.current
    ts, ps = fly(plan.times, cmd, start, current, t_a, t_b, max_step=max_step)
    return _Leg(ts, ps, flown_energy(vehicle, plan, cmd, t_a, t_b))


def _check_period(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not (math.isfinite(value) and value > 0):
        raise InvalidInput(f"{name} must be a finite number of seconds > 0, got {value!r}")
    return float(value)


def _replan(planner: Planner, vehicle: Vehicle, plan: Trajectory, t: float, p: FloatArray,
            mission: Sequence[Waypoint], forecast: Environment | None, wall: float,
            options: dict[str, Any]) -> tuple[Trajectory | None, ReplanRecord]:
    """One re-plan from the simulated position ``p`` at ``t`` (the plan's attitude and
    commanded water speed): the new plan (None when it failed) and its record."""
    commanded = VehicleState.from_trajectory(plan, t, vehicle=vehicle, environment=forecast)
    state = replace(commanded, x=float(p[0]), y=float(p[1]), z=float(p[2]))
    t0 = time.perf_counter()
    try:
        new = planner.replan(plan, t, state, vehicle=vehicle, mission=mission,
                             environment=forecast, **{**options, "max_wall_time": wall})
    except (InfeasibleMission, SolverError, InvalidInput) as err:
        return None, ReplanRecord(t, time.perf_counter() - t0, FAILED, 0, str(err))
    iters = new.solver.iterations if new.solver is not None else 0
    return new, ReplanRecord(t, time.perf_counter() - t0, new.status.value, iters,
                             new.message)


def next_replan(t0: float, t: float, end: float, period: float, horizon: float
                ) -> float | None:
    """The first re-plan time after ``t`` by the rule of the module docstring [s], None
    when no re-plan is left (``t0`` the first plan's start, ``end`` the end of the plan
    being flown)."""
    last = end - horizon
    periodic = t0 + (math.floor((t - t0) / period + 1e-9) + 1) * period
    if periodic <= last:
        return periodic
    return last if last - t > 0.5 * horizon else None


def closed_loop(vehicle: Vehicle, mission: Sequence[Waypoint],
                truth_env: Environment | None, forecast_env: Environment | None,
                replan_every: float = 20.0, *, min_horizon: float = 10.0,
                replan_wall_time: float = 10.0, max_step: float = 1.0,
                planner: Planner | None = None,
                constraints: Sequence[Constraint] | None = None, **options: Any
                ) -> ClosedLoopResult:
    """Open loop against closed loop: plan with the forecast, fly in the truth.

    Parameters
    ----------
    vehicle : Vehicle
    mission : sequence of Waypoint
        As in :func:`auvopt.plan` (energy objective).
    truth_env : Environment or None
        The true environment: its current moves the simulated vehicle.
    forecast_env : Environment or None
        What every plan is made with (current, seabed, zones).
    constraints : sequence of Constraint, optional
        Conditions on position and time (:class:`~auvopt.constraints.Constraint`,
        ``docs/constraints.md``), added to the environment's own.
    replan_every : float
        Re-plan period [s], > 0.
    min_horizon : float
        ``h`` [s], > 0: no re-plan is started with less than this left until the end of
        the plan being flown, and the last one is made this long before it (the rule of
        the module docstring); the last plan is then flown out.
    replan_wall_time : float
        ``max_wall_time`` [s] of each re-plan, > 0.
    max_step : float
        Bound on the RK4 step of the simulation [s].
    planner : Planner, optional
        Whose cache of built NLPs to use; the calling thread's default planner if None.
    **options
        :class:`~auvopt.nlp.options.PlanOptions` fields for the plan and every re-plan
        (``max_wall_time`` bounds the first plan).

    Returns
    -------
    ClosedLoopResult
        Arrival errors and energies of both loops, every re-plan with its wall time, and
        the flown tracks.

    Raises
    ------
    InvalidInput, InfeasibleMission, SolverError
        From the first (open-loop) plan, or bad periods; failed re-plans are recorded in
        the result instead.
    """
    period = _check_period("replan_every", replan_every)
    horizon = _check_period("min_horizon", min_horizon)
    wall = _check_period("replan_wall_time", replan_wall_time)
    truth = check_environment(truth_env)
    forecast = with_constraints(forecast_env, constraints)
    pl = default_planner() if planner is None else planner
    plan = pl.plan(vehicle, mission, environment=forecast, **options)
    goal = np.array(mission[-1].position, dtype=float)
    start = plan.points[0]
    open_leg = _fly(vehicle, plan, forecast, truth, start, plan.start_time, plan.end_time,
                    max_step)
    legs, records = [], []
    t0 = t = plan.start_time
    p = start
    while True:
        t_next = next_replan(t0, t, plan.end_time, period, horizon)
        leg = _fly(vehicle, plan, forecast, truth, p, t,
                   plan.end_time if t_next is None else t_next, max_step)
        legs.append(leg)
        t, p = float(leg.times[-1]), leg.positions[-1]
        if t_next is None:
            break
        new, record = _replan(pl, vehicle, plan, t, p, mission, forecast, wall, options)
        records.append(record)
        plan = new if new is not None else plan
    times = np.concatenate([legs[0].times[:1], *(g.times[1:] for g in legs)])
    positions = np.vstack([legs[0].positions[:1], *(g.positions[1:] for g in legs)])
    return ClosedLoopResult(
        vehicle=vehicle.name, goal=(float(goal[0]), float(goal[1]), float(goal[2])),
        open_loop_error=float(np.linalg.norm(open_leg.positions[-1] - goal)),
        open_loop_energy=open_leg.energy,
        closed_loop_error=float(np.linalg.norm(p - goal)),
        closed_loop_energy=float(sum(g.energy for g in legs)),
        replans=tuple(records), times=times, positions=positions,
        open_times=open_leg.times, open_positions=open_leg.positions,
        replan_every=period, min_horizon=horizon)
