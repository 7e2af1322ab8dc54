"""Teams of vehicles: each member's plan kept clear of, and in acoustic range of, the
others' (``docs/teams.md``).

:func:`plan_team` plans the members in the order given (*prioritised planning*): member
``k`` is planned by :func:`auvopt.plan` with, as constraints, a
:class:`~auvopt.constraints.Separation` of ``separation`` from every earlier member's
final plan and an :class:`~auvopt.constraints.AcousticRange` of ``max_range`` to every
earlier member it shares a link with. Earlier plans do not move, so every pairwise
condition is enforced on the later member of the pair against the earlier one's final
trajectory, and :func:`~auvopt.nlp.team.check_team` tests it again on the final set.
Each member's energy is then at least its own unconstrained optimum; the team's is not a joint
optimum (the earlier members do not yield).

Verdicts: a member's own :class:`~auvopt.errors.InfeasibleMission` (its mission alone)
is a proof for the team too and is raised as it is. When the team's conditions cannot be
met against the earlier plans, that is no proof (they could have gone elsewhere) and
:class:`~auvopt.errors.SolverError` says so. Two members timed at the same instant
closer than ``separation`` (or farther than a link's range) are a proof, checked before
any solve.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from auvopt.constraints import AcousticRange, Constraint
from auvopt.constraints.separation import Separation
from auvopt.environment import Environment
from auvopt.errors import InfeasibleMission, InvalidInput, SolverError, VerificationError
from auvopt.mission import validate_mission
from auvopt.nlp.planner import plan
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify import VerificationReport, verify
from auvopt.waypoint import Waypoint, finite_number

__all__ = ["TeamPlan", "check_team", "plan_team"]

Member = tuple[Vehicle, list[Waypoint]]
Link = tuple[int, int, float]


@dataclass(frozen=True)
class TeamPlan:
    """The plans of a team, in the members' order.

    Attributes
    ----------
    trajectories : tuple of Trajectory
        Member ``k``'s verified plan, its conditions against the others included.
    separation : float
        The least distance kept between any two members [m] (0: none).
    links : tuple of (int, int, float)
        ``(i, j, max_range)``: members ``i`` and ``j`` stay within ``max_range`` [m].
    """

    trajectories: tuple[Trajectory, ...]
    separation: float
    links: tuple[Link, ...]

    @property
    def energy(self) -> float:
        """The members' energies summed [J]."""
        return float(sum(t.energy for t in self.trajectories))

    def __len__(self) -> int:
        return len(self.trajectories)


def _members(members: object) -> list[Member]:
    """``members`` as ``(vehicle, validated waypoints)`` pairs."""
    if not isinstance(members, Sequence) or isinstance(members, str) or not members:
        raise InvalidInput(f"members must be a non-empty sequence of (vehicle, waypoints) "
                           f"pairs, got {members!r}")
    out: list[Member] = []
    for k, m in enumerate(members):
        if not isinstance(m, Sequence) or isinstance(m, str) or len(m) != 2:
            raise InvalidInput(f"members[{k}] must be a (vehicle, waypoints) pair, got {m!r}")
        vehicle, wps = m
        if not isinstance(vehicle, Vehicle):
            raise InvalidInput(f"members[{k}][0] must be an auvopt.Vehicle, got "
                               f"{type(vehicle).__name__}")
        out.append((vehicle, validate_mission(vehicle, wps, require_times=False)))
    return out


def _links(links: object, n: int) -> tuple[Link, ...]:
    """``links`` as ``(i, j, max_range)`` triples between distinct members."""
    if not isinstance(links, Sequence) or isinstance(links, str):
        raise InvalidInput(f"links must be a sequence of (i, j, max_range), got {links!r}")
    out = []
    for k, link in enumerate(links):
        if not isinstance(link, Sequence) or isinstance(link, str) or len(link) != 3:
            raise InvalidInput(f"links[{k}] must be (i, j, max_range), got {link!r}")
        i, j, r = link
        for name, v in (("i", i), ("j", j)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 0 <= v < n:
                raise InvalidInput(f"links[{k}]: {name} = {v!r} must be a member index in "
                                   f"0..{n - 1}")
        if i == j:
            raise InvalidInput(f"links[{k}]: a member cannot link to itself (i = j = {i})")
        rng = finite_number(f"links[{k}] max_range", r)
        if rng <= 0.0:
            raise InvalidInput(f"links[{k}]: max_range must be > 0 m, got {rng:g}")
        out.append((int(i), int(j), rng))
    return tuple(out)


def _separation(value: object) -> float:
    d = finite_number("separation", value)
    if d < 0.0:
        raise InvalidInput(f"separation must be >= 0 m, got {d:g}")
    return d


def _pinned_pairs(a: list[Waypoint], b: list[Waypoint]) -> list[tuple[Waypoint, Waypoint]]:
    """The waypoints of two missions timed at the same instant."""
    times = {w.t: w for w in b if w.t is not None}
    return [(w, times[w.t]) for w in a if w.t is not None and w.t in times]


def _check_pinned(members: list[Member], separation: float, links: tuple[Link, ...]) -> None:
    """InfeasibleMission when two members must be, at one instant, closer than
    ``separation`` or farther apart than a link's range: both are pinned there."""
    link_range = {(min(i, j), max(i, j)): r for i, j, r in links}
    for i in range(len(members)):
        for j in range(i + 1, len(members)):
            for wa, wb in _pinned_pairs(members[i][1], members[j][1]):
                d = math.dist(wa.position, wb.position)
                r = link_range.get((i, j), math.inf)
                if d < separation:
                    raise _pinned_error(i, j, wa, d, "separation", separation)
                if d > r:
                    raise _pinned_error(i, j, wa, d, "link", r)


def _pinned_error(i: int, j: int, w: Waypoint, d: float, limit: str, bound: float
                  ) -> InfeasibleMission:
    what = "under the separation" if limit == "separation" else "beyond the link range"
    return InfeasibleMission(
        f"members {i} and {j} must be {d:g} m apart at t={w.t:g} s (their waypoints "
        f"there), {what} of {bound:g} m (proof: both are pinned at that time)",
        limit=limit, value=d, bound=bound)


def team_constraints(k: int, done: Sequence[Trajectory], separation: float,
                     links: tuple[Link, ...]) -> list[Constraint]:
    """Member ``k``'s conditions against the final plans ``done`` of members ``0..k-1``
    (for :func:`~auvopt.nlp.team.check_team`, against every other member's plan: pass
    them all and the index of each)."""
    out: list[Constraint] = []
    for i, other in enumerate(done):
        if i == k:
            continue
        if separation > 0.0:
            out.append(Separation(other, separation, name=f"separation from member {i}"))
        for a, b, r in links:
            if {a, b} == {i, k}:
                out.append(AcousticRange(other, r, name=f"link to member {i}"))
    return out


def plan_team(members: Sequence[tuple[Vehicle, Sequence[Waypoint]]], *,
              separation: float = 0.0, links: Sequence[tuple[int, int, float]] = (),
              objective: str = "energy", environment: Environment | None = None,
              constraints: Sequence[Constraint] | None = None,
              **options: Any) -> TeamPlan:
    """Plan a team: every member's mission, its plans kept ``separation`` apart and
    linked members within range (prioritised, see the module docstring).

    Parameters
    ----------
    members : sequence of (Vehicle, waypoints)
        Each member's vehicle and mission, planned in this order.
    separation : float
        Least distance ``D >= 0`` [m] between any two members at every instant
        (``|p_i(t) - p_j(t)| >= D``; a plan before its start or after its end holds its
        first or last position). 0: none.
    links : sequence of (i, j, max_range)
        Members ``i`` and ``j`` keep ``|p_i(t) - p_j(t)| <= max_range`` [m] at every
        instant.
    objective, environment, constraints, **options
        As for :func:`auvopt.plan`, for every member.

    Returns
    -------
    TeamPlan
        The verified plans; :func:`~auvopt.nlp.team.check_team` passes them (it is run
        before they are returned).

    Raises
    ------
    InvalidInput
        For bad members, links or separation.
    InfeasibleMission
        A member's own mission cannot be flown, or two members are pinned at one instant
        too close or too far apart (each with its proof).
    SolverError
        A member found no plan against the earlier members' plans (no proof: they could
        have gone elsewhere).
    VerificationError
        The final check of :func:`~auvopt.nlp.team.check_team` fails (a bug: each plan
        was verified against the earlier ones).
    """
    team = _members(members)
    d, lk = _separation(separation), _links(links, len(team))
    _check_pinned(team, d, lk)
    done: list[Trajectory] = []
    for k, (vehicle, wps) in enumerate(team):
        own = team_constraints(k, done, d, lk)
        try:
            done.append(plan(vehicle, wps, objective, environment=environment,
                             constraints=[*(constraints or ()), *own], **options))
        except InfeasibleMission as err:
            if err.limit not in {c.label for c in own}:
                raise
            raise SolverError(f"member {k} ({vehicle.name}): no plan against the plans of "
                              f"members 0..{k - 1}: {err} (no proof for the team: prioritised "
                              "planning keeps the earlier plans fixed)") from err
        except SolverError as err:
            raise SolverError(f"member {k} ({vehicle.name}): {err}") from err
    out = TeamPlan(tuple(done), d, lk)
    # every member against all the others' final plans: the team's own check
    failed = [(k, r) for k, r in enumerate(_check_members(
        team, out, environment, objective, constraints)) if not r.passed]
    if failed:
        k, report = failed[0]
        raise VerificationError(f"member {k} of the team fails its check against the "
                                f"others' plans: {report.violations[0]}")
    return out


def check_team(members: Sequence[tuple[Vehicle, Sequence[Waypoint]]], result: TeamPlan, *,
               environment: Environment | None = None, objective: str = "energy",
               constraints: Sequence[Constraint] | None = None) -> list[VerificationReport]:
    """Every member's plan verified against its mission and the *final* plans of all the
    others (separation and links), with :func:`auvopt.verify.verify`.

    The time and weighted objectives leave the last arrival free, as :func:`auvopt.plan`
    does. Returns one report per member.
    """
    team = _members(members)
    if len(team) != len(result.trajectories):
        raise InvalidInput(f"{len(team)} members but {len(result.trajectories)} plans")
    return _check_members(team, result, environment, objective, constraints)


def _check_members(team: list[Member], result: TeamPlan, environment: Environment | None,
                   objective: str, constraints: Sequence[Constraint] | None
                   ) -> list[VerificationReport]:
    """:func:`check_team` on members already validated (``plan_team``'s own)."""
    reports = []
    for k, ((vehicle, wps), traj) in enumerate(zip(team, result.trajectories)):
        mission = wps if objective == "energy" else [*wps[:-1], wps[-1].at(None)]
        own = team_constraints(k, result.trajectories, result.separation, result.links)
        reports.append(verify(vehicle, traj, mission, environment=environment,
                              constraints=[*(constraints or ()), *own],
                              allowed_pitch_jumps=traj.lumped_pitch_resets))
    return reports
