"""The initial guesses the optimiser starts from: timed trajectories of the user's mission.

Each is a :class:`~auvopt.nlp.guess.BaselinePlan`: a trajectory, the arrival times it
keeps, and whether it satisfies every limit of the user's vehicle (then it is a verified
fallback). In the order tried (``docs/models.md`` §5):

- every kind: the paper's rules (:func:`~auvopt.nlp.guess.baseline_for`), flown by the
  paper's vehicle (no battery, acceleration, minimum speed or turn radius);
- a glider: the saw-tooth transit with the fewest glides that fit each leg, and the one
  with a dive and a climb more per leg (:mod:`auvopt.geometric.sawtooth`); with
  ``yoyos=k``, the saw-tooth of ``2k`` glides per leg first, then the rules with ``k``
  pairs of phases per leg;
- a torpedo with a minimum speed or turn radius: the Dubins-style path
  (:mod:`auvopt.geometric.dubins`) first, which keeps both (the rules stop and turn on
  the spot).

A guess that cannot be built is skipped; the reason is kept for the error message when
none can.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from itertools import pairwise

from auvopt.baseline import initial_heading
from auvopt.environment import Environment
from auvopt.errors import InfeasibleMission
from auvopt.geometric.torpedo import dubins_trajectory, fastest_leg_duration
from auvopt.geometric.transit import sawtooth_trajectory, transit_durations
from auvopt.nlp.guess import BaselinePlan, baseline_for
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Kind, TorpedoParams, Vehicle
from auvopt.verify import verify
from auvopt.waypoint import Waypoint

__all__ = ["KIND_GUESSES", "Candidates", "candidates"]

#: a free final leg of a saw-tooth guess lasts this many times its shortest
FREE_LEG_SLACK = 1.2


@dataclass(frozen=True)
class Candidates:
    """The guesses that could be built, in order, and why the others could not."""

    plans: list[BaselinePlan]
    refusals: list[str]


def _share_times(wps: Sequence[Waypoint], fixed: Sequence[bool],
                 shortest: Sequence[float]) -> list[float] | None:
    """Arrival times: fixed ones as given; free ones sharing the time between their fixed
    neighbours in proportion to each leg's shortest time (after the last fixed one,
    ``FREE_LEG_SLACK`` times it); None when fixed times leave a run of legs less than its
    shortest time."""
    times: list[float] = [float(wps[0].t)]  # type: ignore[arg-type]
    start = 0
    for k in range(1, len(wps)):
        if not fixed[k] and k < len(wps) - 1:
            continue
        need = shortest[start:k]
        if fixed[k]:
            span = float(wps[k].t) - times[start]  # type: ignore[arg-type]
            if span < sum(need):
                return None
            scale = span / sum(need)
        else:
            scale = FREE_LEG_SLACK
        times += [times[start] + scale * sum(need[:j + 1]) for j in range(len(need))]
        start = k
    return times


def _timed_plan(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: Sequence[bool],
                shortest: Sequence[float] | None,
                build: Callable[[list[Waypoint]], Trajectory | None],
                environment: Environment | None, source: str) -> BaselinePlan | None:
    """A geometric guess timed on the mission (:func:`_share_times`), built by ``build``
    and checked against the real vehicle (it is a fallback when it passes)."""
    times = None if shortest is None else _share_times(wps, fixed, shortest)
    traj = None if times is None else build([w.at(t) for w, t in zip(wps, times)])
    if traj is None or times is None:
        return None
    mission = [w.at(t if f else None) for w, t, f in zip(wps, times, fixed)]
    report = verify(vehicle, traj, mission, environment=environment)
    return BaselinePlan(traj, times, list(fixed), times, report.passed,
                        ", ".join(sorted(report.names)), source)


def sawtooth_for(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: Sequence[bool],
                 environment: Environment | None, counts: Sequence[int | None] | None
                 ) -> BaselinePlan | None:
    """The saw-tooth guess of a glider's mission (see the module docstring), or None.

    Its turning depths keep above the floor under each straight leg. Where that leaves
    no depth band (land or high ground across a leg), the guess is the still-water
    saw-tooth, checked against the real environment (so no fallback) and then routed and
    lifted like any other guess (:mod:`auvopt.nlp.guess_env`).
    """
    shortest = transit_durations(vehicle, wps, environment)
    terrain = environment
    if shortest is None and environment is not None and environment.seabed is not None:
        shortest, terrain = transit_durations(vehicle, wps, None), None
    return _timed_plan(vehicle, wps, fixed, shortest,
                       lambda timed: sawtooth_trajectory(vehicle, timed, counts, terrain),
                       environment, "sawtooth")


def dubins_for(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: Sequence[bool],
               environment: Environment | None) -> BaselinePlan | None:
    """The Dubins-style guess of a torpedo's mission (see the module docstring), or None;
    free times from each leg's :func:`~auvopt.geometric.torpedo.fastest_leg_duration`
    (from the heading toward it)."""
    heading, shortest = initial_heading(wps), []
    for a, b in zip(wps, wps[1:]):
        shortest.append(fastest_leg_duration(vehicle, a, b, heading))
        if (b.x, b.y) != (a.x, a.y):
            heading = math.atan2(b.y - a.y, b.x - a.x)
    return _timed_plan(vehicle, wps, fixed, shortest,
                       lambda timed: dubins_trajectory(vehicle, timed), environment, "dubins")


def _glide_counts(plan: BaselinePlan) -> list[int]:
    """Glides per leg of a saw-tooth plan."""
    starts = [(t, a) for t, a in zip(plan.trajectory.times, plan.trajectory.actions)
              if a in ("dive", "rise")]
    return [sum(1 for t, _ in starts if a <= t < b) for a, b in pairwise(plan.times)]


def _rules(vehicle: Vehicle, wps: Sequence[Waypoint], free_last: bool,
           environment: Environment | None, yoyos: int | None, refusals: list[str]
           ) -> BaselinePlan | None:
    try:
        return baseline_for(vehicle, wps, free_last, environment, yoyos)
    except InfeasibleMission as err:
        refusals.append(f"the rule-based baseline: {err}")
        return None


def _glider_plans(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: list[bool],
                  environment: Environment | None, yoyos: int | None,
                  refusals: list[str]) -> list[BaselinePlan | None]:
    legs = len(wps) - 1
    if yoyos is not None:
        first = sawtooth_for(vehicle, wps, fixed, environment, [2 * yoyos] * legs)
        if first is None:
            refusals.append(f"the saw-tooth transit: no {2 * yoyos} glides per leg fit")
        return [first]
    fewest = sawtooth_for(vehicle, wps, fixed, environment, None)
    if fewest is None:
        refusals.append("the saw-tooth transit: a leg has no horizontal extent or no "
                        "straight glides that fit its time within the limits")
        return []
    more = sawtooth_for(vehicle, wps, fixed, environment, [n + 2 for n in _glide_counts(fewest)])
    return [fewest, more]


def _rule_guesses(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: list[bool],
                  free_last: bool, environment: Environment | None, yoyos: int | None,
                  refusals: list[str]) -> list[BaselinePlan | None]:
    """A hover vehicle's guess: the rules."""
    return [_rules(vehicle, wps, free_last, environment, yoyos, refusals)]


def _torpedo_guesses(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: list[bool],
                     free_last: bool, environment: Environment | None, yoyos: int | None,
                     refusals: list[str]) -> list[BaselinePlan | None]:
    """A torpedo's: the Dubins-style path first when it can neither stop nor turn on the
    spot (a minimum speed or turn radius), then the rules."""
    m = vehicle.model
    if not (isinstance(m, TorpedoParams) and (m.min_speed > 0 or m.min_turn_radius > 0)):
        return _rule_guesses(vehicle, wps, fixed, free_last, environment, yoyos, refusals)
    dubins = dubins_for(vehicle, wps, fixed, environment)
    if dubins is None:
        refusals.append("the Dubins path: no speed within the bounds fits a leg's time")
    return [dubins, _rules(vehicle, wps, free_last, environment, yoyos, refusals)]


def _glider_guesses(vehicle: Vehicle, wps: Sequence[Waypoint], fixed: list[bool],
                    free_last: bool, environment: Environment | None, yoyos: int | None,
                    refusals: list[str]) -> list[BaselinePlan | None]:
    """A glider's: the rules and the saw-tooth transits (these first with ``yoyos``)."""
    others = _glider_plans(vehicle, wps, fixed, environment, yoyos, refusals)
    rules = _rules(vehicle, wps, free_last, environment, yoyos, refusals)
    return [*others, rules] if yoyos is not None else [rules, *others]


#: each kind's guesses in the order tried (a new kind: one line)
KIND_GUESSES = {Kind.HOVER: _rule_guesses, Kind.TORPEDO: _torpedo_guesses,
                Kind.GLIDER: _glider_guesses}


def candidates(vehicle: Vehicle, wps: Sequence[Waypoint], free_last: bool,
               environment: Environment | None, yoyos: int | None,
               arrival: float | None = None) -> Candidates:
    """The guesses of a mission, in the order tried (see the module docstring).

    ``arrival`` [s]: with a free last arrival (``free_last``), first the
    guesses built as if the mission ended then (the relaxed plan's arrival,
    :mod:`auvopt.nlp.relaxed`), the arrival left free in each, then the others. Without
    it a free last leg is guessed at about its fastest, and the weighted optimum can be
    several times slower.
    """
    # a relaxed arrival at or before the last given time (a collapsed last leg) times
    # nothing: the usual guesses only
    if arrival is None or not free_last or arrival <= _last_fixed(wps):
        return _candidates(vehicle, wps, free_last, environment, yoyos)
    timed = _candidates(vehicle, [*wps[:-1], wps[-1].at(arrival)], False, environment, yoyos)
    rest = _candidates(vehicle, wps, free_last, environment, yoyos)
    freed = [replace(p, fixed=[*p.fixed[:-1], False]) for p in timed.plans]
    return Candidates(freed + rest.plans, rest.refusals)


def _last_fixed(wps: Sequence[Waypoint]) -> float:
    """The latest time given before the last waypoint [s]."""
    return max(float(w.t) for w in wps[:-1] if w.t is not None)


def _candidates(vehicle: Vehicle, wps: Sequence[Waypoint], free_last: bool,
                environment: Environment | None, yoyos: int | None) -> Candidates:
    """:func:`candidates` without an arrival hint."""
    refusals: list[str] = []
    fixed = [w.t is not None for w in wps]
    if free_last:
        fixed[-1] = False
    plans = KIND_GUESSES[vehicle.kind](vehicle, wps, fixed, free_last, environment, yoyos,
                                       refusals)
    return Candidates([p for p in plans if p is not None], refusals)
