"""Which initial guesses :func:`~auvopt.plan` tries, in turn, and what the result says of
them.

After the baseline's own guess (over high ground, each no-go zone on the nearer side, a
leg that crosses land routed along the shortest path through water:
:mod:`auvopt.nlp.guess_env`, ``docs/environment.md`` §4.1):
the far side of every zone; around high ground, when the baseline's path meets the
seabed; for a glider in a current one dive and climb per leg (``yoyos=1``: holding a
course against a current needs a glider to keep gliding, deeper than the baseline's
single dive). The first verified result is returned, its ``message`` naming the tries
that failed before it (``docs/environment.md``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from auvopt.environment import Environment
from auvopt.nlp.clock import CAN_FORK
from auvopt.nlp.guess import BaselinePlan
from auvopt.nlp.guess_env import Guess
from auvopt.nlp.models import MODELS
from auvopt.nlp.options import PlanOptions
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle

if TYPE_CHECKING:
    from auvopt.nlp.prepared import Prepared

__all__ = ["FIRST", "ITERATION_LIMITS", "LOCAL_VERDICTS", "NEAR_SIDE", "Try", "alternatives",
           "hits_floor", "noted", "other_back_end", "try_label", "unique_plans"]

#: the note a result planned around no-go zones carries: avoidance is non-convex
NEAR_SIDE = ("no-go zones: a local optimum passing each zone on the side the straight "
             "path passes it (the far side was not tried)")
#: the label of the first try
FIRST = "the baseline guess"


@dataclass(frozen=True)
class Try:
    """One attempt: a label for messages, the options and the guess it solves with."""

    label: str
    options: PlanOptions
    guess: Guess


def hits_floor(env: Environment | None, plan_b: BaselinePlan) -> bool:
    """Whether the baseline's path (the first guess) goes below the seabed's floor."""
    if env is None or env.seabed is None:
        return False
    base = plan_b.trajectory
    t = np.linspace(base.start_time, base.end_time, 50 * len(base.times))
    p = base.positions(np.union1d(t, base.times))
    return bool(np.any(p[:, 2] > np.asarray(env.floor(p[:, :2]), dtype=float)))


def alternatives(vehicle: Vehicle, env: Environment | None, opts: PlanOptions,
                 floor_hit: Callable[[], bool]) -> list[Try]:
    """The tries in turn (see the module docstring); ``floor_hit()`` says whether the
    baseline's path meets the seabed (else going around it is the same guess)."""
    tries = [Try(FIRST, opts, Guess())]
    if env is not None and env.zones:
        tries.append(Try("the far-side detour around every no-go zone", opts, Guess(1)))
    if env is not None and env.seabed is not None and floor_hit():
        tries.append(Try("a detour around the high ground", opts, Guess(seabed_around=True)))
    if (env is not None and env.current is not None and MODELS[vehicle.kind].current_yoyos
            and opts.yoyos is None):
        tries.append(Try("a dive and climb per leg (yoyos=1) in the current",
                         replace(opts, yoyos=1), Guess()))
    return tries


def noted(out: Trajectory, env: Environment | None, guess: Guess, failures: list[str],
          label: str) -> Trajectory:
    """The result with what was tried before it, and the zones' local-optimum note."""
    notes = [*failures, label] if failures else []
    if env is not None and env.zones and guess.zone_side == 0:
        notes.append(NEAR_SIDE)
    return replace(out, message="; ".join([out.message, *notes])) if notes else out


#: what a back end reports when it finds the problem locally infeasible: a verdict the
#: other interior-point solver need not share (fatrop has found optima where IPOPT
#: reported infeasibility)
LOCAL_VERDICTS = ("Infeasible_Problem_Detected", "Restoration_Failed", "SOLVER_RET_UNKNOWN",
                  "Infeasible")


#: what IPOPT reports when it ran out of iterations
ITERATION_LIMITS = ("Maximum_Iterations_Exceeded",)


def other_back_end(primary: str, failures: list[str]) -> str | None:
    """The back end to try when every try failed with ``primary``: the other
    interior-point solver, when a failure was a local verdict of infeasibility; else the
    SQP (``sqp-osqp``), when one ran out of iterations.

    An interior-point solver that crawls to its iteration limit on a non-convex NLP (the
    glider's steady glide in a double gyre: full steps of size 1e-2 under a Hessian
    regularisation of order 1, 500 times) meets an NLP whose Hessian is indefinite in
    many directions; the SQP convexifies it block by block (``docs/models.md`` §8.1)
    and converges there.

    fatrop calls no callback, so only a forked child bounds its wall time
    (:func:`~auvopt.nlp.clock.call_with_limit`): on a platform without fork it is not
    tried, since it could run without end (a Remus mission at a no-go zone ran for
    1.8 h, until stopped, in a soak's Dask worker, when a daemonic process forked none)."""
    other = {"ipopt": "fatrop", "fatrop": "ipopt"}.get(primary)
    if other is None:
        return None
    bounded = other != "fatrop" or CAN_FORK
    if bounded and any(v in f for f in failures for v in LOCAL_VERDICTS):
        return other
    if any(v in f for f in failures for v in ITERATION_LIMITS):
        return "sqp-osqp"
    return None


def try_label(attempt: Try, prepared: Prepared) -> str:
    """The guess and the variant of a try, for messages."""
    plan = prepared.baseline
    name = FIRST if plan.source == "rules" else plan.label
    return name if attempt.label == FIRST else f"{name}, {attempt.label}"


def unique_plans(plans: list[BaselinePlan]) -> list[BaselinePlan]:
    """The plans without repeats (one per guess), in order."""
    out: list[BaselinePlan] = []
    for p in plans:
        if not any(p is q for q in out):
            out.append(p)
    return out
