"""Whether a solve becomes the result: a verdict on one solve, nothing more.

A solve's result is accepted when the solver converged, its node times increase, and it
passes the independent check :func:`~auvopt.verify.verify` against the mission (limits,
environment and battery included); with the energy objective it must also cost no more
than a guess that is itself a verified trajectory of the mission (``E <= E_guess (1 +
ENERGY_SLACK)``), else it is a local optimum above that guess.

What stands in when no solve is accepted is decided above this module, by the planner
(:mod:`auvopt.nlp.outcome`): a guess that satisfies every limit of the user's vehicle
stands in, as ``baseline_fallback`` with a :class:`PlanWarning`: the rule-based baseline
if it does, else the least-energy one; in a current, where the still-water guesses do
not hold their track, the cheapest guess flown on its track with crab angles and priced
in the current (:mod:`auvopt.nlp.crabbed`), if it passes the check;
otherwise :class:`~auvopt.SolverError` says what was tried and what each guess breaks.
An infeasibility verdict is not made here: :func:`~auvopt.plan` says
:class:`~auvopt.InfeasibleMission` only with a proof (:mod:`auvopt.nlp.proofs`;
``docs/models.md`` §6).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from auvopt.nlp.guess import BaselinePlan
from auvopt.nlp.instance import Instance
from auvopt.nlp.options import Objective
from auvopt.nlp.result import to_trajectory
from auvopt.nlp.solvers import SolveResult
from auvopt.nlp.transcription import Transcription
from auvopt.trajectory import Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify import VerificationReport, verify
from auvopt.waypoint import Waypoint

__all__ = ["ENERGY_SLACK", "PlanWarning", "above_guess", "accept", "checked_mission",
           "plan_name", "status_of"]

#: a verified NLP result may exceed a verified guess by this much (solver tolerance)
ENERGY_SLACK = 1e-7


class PlanWarning(UserWarning):
    """The NLP did not deliver a verified optimum; a verified guess was returned instead."""


def status_of(res: SolveResult) -> Status | None:
    """The :class:`~auvopt.Status` a converged solve earns (``acceptable`` at IPOPT's
    acceptable level), None for a solve that did not converge."""
    if res.return_status == "Solved_To_Acceptable_Level":
        return Status.ACCEPTABLE
    return Status.OPTIMAL if res.success else None


def checked_mission(wps: Sequence[Waypoint], plan_b: BaselinePlan) -> list[Waypoint]:
    """The mission as the result is checked against: the free arrival times left free."""
    return [w if fixed else w.at(None) for w, fixed in zip(wps, plan_b.fixed)]


def _violations_text(report: VerificationReport) -> str:
    """The first three violations of a failed check, in words."""
    return "; ".join(f"{v.name} {v.value:.6g} vs {v.bound:.6g} at t={v.time:.6g}"
                     for v in report.violations[:3])


def accept(vehicle: Vehicle, mission: Sequence[Waypoint], tr: Transcription,
           inst: Instance, res: SolveResult, *,
           initial_attitude: tuple[float, float] | None = None,
           initial_speed: float = 0.0) -> Trajectory | str:
    """The solve as a verified trajectory, or the reason it is not one (the start
    attitude and speed as in :func:`~auvopt.verify.verify`)."""
    status = status_of(res)
    reason = f"{res.solver} returned '{res.return_status}'"
    if status is None or not np.all(np.isfinite(res.w)):
        return reason
    traj = to_trajectory(tr, inst, vehicle, res, status)
    if traj is None:
        return f"{reason} with non-increasing node times"
    report = verify(vehicle, traj, mission, environment=tr.structure.extras.environment,
                    samples_per_segment=tr.structure.extras.samples,
                    initial_attitude=initial_attitude, initial_speed=initial_speed)
    if not report.passed:
        return f"{reason} but the result failed verification: {_violations_text(report)}"
    return traj


def above_guess(traj: Trajectory, plans: Sequence[BaselinePlan], objective: Objective
                ) -> str | None:
    """Why an accepted energy-objective result is a local optimum above a valid guess
    (None when it is not, or for the other objectives)."""
    valid = [p for p in plans if p.as_given]
    if objective is not Objective.ENERGY or not valid:
        return None
    best = min(valid, key=lambda p: p.trajectory.energy)
    if traj.energy <= best.trajectory.energy * (1 + ENERGY_SLACK):
        return None
    solver = traj.solver.solver if traj.solver is not None else "the solver"
    return (f"{solver} stopped at a local optimum of {traj.energy:.6g} J, above "
            f"{plan_name(best)}'s {best.trajectory.energy:.6g} J")


def plan_name(plan: BaselinePlan) -> str:
    """``"the rule-based plan"`` or the guess's label."""
    return "the rule-based plan" if plan.source == "rules" else plan.label
