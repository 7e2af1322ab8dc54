"""The baseline as the NLP's initial guess: arrival times, phases and resampling.

1. :func:`baseline_for` makes the rule-based plan feasible by moving free (and, when it
   must, fixed) arrival times later until ``check_path`` accepts them.
2. :func:`phases_of` cuts each leg into NLP phases, as the kind model says: one per leg
   for hover and torpedo; for a glider one per run of dives or climbs of the baseline
   (or ``yoyos`` pairs).
3. ``resample`` samples the baseline at the NLP's node times (time-warped onto the
   mission's own arrival times) and derives the interval controls from the chords.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from auvopt.baseline import check_path
from auvopt.environment import Environment
from auvopt.errors import InfeasibleMission
from auvopt.nlp.models import KindModel
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["GUESS_LABELS", "BaselinePlan", "Phase", "baseline_for", "broken_limits",
           "initial_times", "phases_of", "targets_of"]

#: how messages name each source of a guess
GUESS_LABELS = {"rules": "the rule-based baseline", "sawtooth": "the saw-tooth transit",
                "dubins": "the Dubins path"}

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class BaselinePlan:
    """A feasible baseline and how its times relate to the mission's.

    Attributes
    ----------
    trajectory : Trajectory
        ``check_path`` on ``times``.
    times : list of float
        Arrival time at each user waypoint in the baseline [s].
    fixed : list of bool
        Which arrival times the NLP must keep.
    targets : list of float
        The NLP's guess of each arrival time: the given one where fixed, else the
        baseline's (scaled between the fixed neighbours).
    as_given : bool
        The baseline meets every fixed time and every limit, so it is a valid fallback.
    unusable : str
        Why it is not (``""`` when it is): ``"late"``, ``"battery"`` or the names of the
        limits it breaks (torpedo ``min_speed``, ``min_turn_radius``).
    source : str
        Where the trajectory comes from: ``"rules"`` (:func:`auvopt.check_path`),
        ``"sawtooth"`` (:mod:`auvopt.geometric.sawtooth`), ``"dubins"``
        (:mod:`auvopt.geometric.dubins`).
    yoyos : int or None
        A glider's dive+climb pairs per leg for the NLP's phases (None: the phases follow
        the trajectory's own glides).
    """

    trajectory: Trajectory
    times: list[float]
    fixed: list[bool]
    targets: list[float]
    as_given: bool
    unusable: str = ""
    source: str = "rules"
    yoyos: int | None = None

    @property
    def label(self) -> str:
        """What the guess is, for messages."""
        return GUESS_LABELS.get(self.source, self.source)


def _anchors(fixed: Sequence[bool], i: int) -> tuple[int, list[int]]:
    """The fixed waypoint before free waypoint ``i`` and those after it."""
    anchors = [k for k, f in enumerate(fixed) if f]
    return max(a for a in anchors if a < i), [a for a in anchors if a > i]


def initial_times(wps: Sequence[Waypoint], fixed: Sequence[bool]) -> list[float]:
    """Fill free times by path length between fixed ones (a tiny step after the last).

    Each leg counts at least 1e-3 of the mean leg length (1 mm when every leg is empty),
    so that a leg of zero length next to a free time still gets a time of its own."""
    dist = np.array([math.dist(a.position, b.position) for a, b in itertools.pairwise(wps)])
    floor = 1e-3 * (float(dist.mean()) if dist.size and dist.mean() > 0 else 1.0)
    cum = np.cumsum([0.0, *np.maximum(dist, floor)])
    times: list[float] = [0.0] * len(wps)
    for i in range(len(wps)):
        if fixed[i]:
            times[i] = float(wps[i].t)  # type: ignore[arg-type]
            continue
        prev, nxt = _anchors(fixed, i)
        t_prev = float(wps[prev].t)  # type: ignore[arg-type]
        if nxt and cum[nxt[0]] > cum[prev]:
            t_next = float(wps[nxt[0]].t)  # type: ignore[arg-type]
            times[i] = t_prev + (t_next - t_prev) * (cum[i] - cum[prev]) / (cum[nxt[0]] - cum[prev])
        else:
            times[i] = times[i - 1] + 1e-6 * max(1.0, abs(times[i - 1]))
    return times


def baseline_for(vehicle: Vehicle, wps: Sequence[Waypoint], free_last: bool,
                 environment: Environment | None = None, yoyos: int | None = None
                 ) -> BaselinePlan:
    """A feasible baseline for the mission, moving arrival times later where needed.

    Raises
    ------
    InfeasibleMission
        When the paper's rules cannot fly the mission for a reason other than an early
        arrival (depth, glide angle, stall): no guess from the rules.
    """
    fixed = [w.t is not None for w in wps]
    if free_last:
        fixed[-1] = False
    times = initial_times(wps, fixed)
    # The battery, a minimum speed and a turn radius bound the NLP's result, not its guess:
    # the guess comes from the paper's vehicle, and is a fallback only if it meets them.
    unlimited = _paper_vehicle(vehicle)
    for _ in range(4 * len(wps)):
        try:
            traj = check_path(unlimited, [w.at(t) for w, t in zip(wps, times)])
            break
        except InfeasibleMission as err:
            if err.earliest_arrival is None or err.leg is None:
                raise
            i = err.leg + 1
            shift = err.earliest_arrival - times[i]
            shift += 1e-9 * max(1.0, abs(err.earliest_arrival))
            times[i:] = [t + shift for t in times[i:]]
    else:  # pragma: no cover - each pass fixes one leg, so this cannot run out
        raise InfeasibleMission("could not time a baseline for the mission", limit="arrival_time")
    on_time = all(not f or abs(t - float(w.t)) <= 1e-9 * max(1.0, abs(t))  # type: ignore[arg-type]
                  for w, t, f in zip(wps, times, fixed))
    unusable = "late" if not on_time else broken_limits(vehicle, unlimited, traj, environment)
    return BaselinePlan(traj, times, fixed, targets_of(wps, times, fixed), not unusable,
                        unusable, "rules", yoyos)


def _paper_vehicle(vehicle: Vehicle) -> Vehicle:
    """The vehicle without the limits the rule-based plan ignores (battery, acceleration
    limits, torpedo minimum speed and turn radius)."""
    return replace(vehicle, battery_capacity=math.inf, max_acceleration=math.inf,
                   max_deceleration=math.inf, model=vehicle.model.relaxed_for_rules())


def broken_limits(vehicle: Vehicle, relaxed: Vehicle, traj: Trajectory,
                   environment: Environment | None) -> str:
    """The limits of the real vehicle (in the environment: the rule-based plan assumes
    still water and no terrain) that a baseline of the relaxed one breaks."""
    if relaxed == vehicle and (environment is None or environment.is_calm):
        return ""
    from auvopt.verify import verify

    report = verify(vehicle, traj, [traj.waypoints[0], traj.waypoints[-1]],
                    allowed_pitch_jumps=traj.lumped_pitch_resets, environment=environment)
    names = set(report.names)
    if math.isfinite(vehicle.max_acceleration) or math.isfinite(vehicle.max_deceleration):
        # its segments start and stop at full speed: a long one passes the mean-speed
        # check, but its energy at the mean speed is not what a real start costs
        names.add("max_acceleration")
    return ", ".join(sorted(names))


def targets_of(wps: Sequence[Waypoint], times: list[float], fixed: list[bool]) -> list[float]:
    """Fixed times as given; free ones scaled between their fixed neighbours."""
    out = list(times)
    for i in range(len(wps)):
        if fixed[i]:
            out[i] = float(wps[i].t)  # type: ignore[arg-type]
            continue
        prev, nxt = _anchors(fixed, i)
        if not nxt:
            out[i] = out[prev] + (times[i] - times[prev])
            continue
        span_b = times[nxt[0]] - times[prev]
        span_t = float(wps[nxt[0]].t) - float(wps[prev].t)  # type: ignore[arg-type]
        out[i] = float(wps[prev].t) + (times[i] - times[prev]) * span_t / span_b  # type: ignore[arg-type]
    return out


@dataclass(frozen=True)
class Phase:
    """One NLP phase: part of leg ``leg``, ``sign`` +1 dive / -1 climb (glider; else 0),
    lasting ``[start, end]`` in baseline time."""

    leg: int
    sign: int
    start: float
    end: float


def phases_of(model: KindModel, plan: BaselinePlan) -> list[Phase]:
    """The NLP's phases, in baseline time (see module docstring): the kind model's
    phases of each leg (:meth:`~auvopt.nlp.models.KindModel.phases`), ``plan.yoyos``
    pairs per leg for a glider that asks for them."""
    return [Phase(leg, sign, a, b)
            for leg in range(len(plan.times) - 1)
            for sign, a, b in model.phases(plan.trajectory, plan.times[leg],
                                           plan.times[leg + 1], plan.yoyos)]


def split_intervals(phases: Sequence[Phase], grid: int, minimum: int = 3) -> list[int]:
    """Intervals per phase: ``grid`` per leg, shared in proportion to phase duration."""
    counts: list[int] = []
    legs = sorted({p.leg for p in phases})
    for leg in legs:
        ph = [p for p in phases if p.leg == leg]
        dur = np.array([max(p.end - p.start, 0.0) for p in ph])
        share = dur / dur.sum() if dur.sum() > 0 else np.full(len(ph), 1.0 / len(ph))
        n = np.maximum(minimum, np.round(share * grid)).astype(int)
        counts += [int(v) for v in n]
    return counts
