"""The rule-based plan held on its track in a current: the current-aware fallback.

The paper's rules plan for still water: in a current their water-relative motion is not
what the vehicle can do (it points along its track while the water sets it sideways) and
their energy is priced without the current. Here the same ground track is flown in the
current (``docs/models.md`` §6):

1. **timing**, two candidates per mission: the rule-based plan's own times, and the
   same path re-timed at one even ground speed per leg (its holds and turns in place
   spread over the leg, which a current makes possible and often necessary);
2. **pieces**: every segment cut into pieces of at most ``leg duration /``
   :data:`PIECES_PER_LEG`, so that the current at each piece's chord midpoint (the
   verifier's model of the field along a chord) follows the field;
3. **attitude**: on each piece the velocity through the water is ``v_w = dp/dt - c`` and
   the vehicle points along it (the crab angle): yaw ``atan2(v_wy, v_wx)``, pitch
   ``atan2(v_wz, |v_wh|)`` (torpedo and glider; 0 for hover), as knots at the piece's mid
   time, after the start's attitude (pointing at the first destination, pitch 0);
4. **price**: the energy is the verifier's, in the current.

A candidate stands in only when :func:`auvopt.verify.verify` passes it against the
mission in the environment with the user's vehicle; of two that pass, the cheaper.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from auvopt.environment import Environment
from auvopt.nlp.models.base import moving_labels
from auvopt.trajectory import Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify import verify
from auvopt.verify.environment import chord_current
from auvopt.waypoint import Waypoint

__all__ = ["CRAB_NOTE", "PIECES_PER_LEG", "crabbed_baseline"]

FloatArray = NDArray[np.float64]

#: pieces per mission leg (the NLP's default grid): the current's resolution along it
PIECES_PER_LEG = 40

CRAB_NOTE = "held on its track in the current (crab angles, priced in the current)"
"""Added to the message of a rule-based plan flown by :func:`crabbed_baseline`."""


def _cut(times: FloatArray, step: float) -> FloatArray:
    """``times`` with every interval longer than ``step`` cut evenly; repeats dropped."""
    out = [times[0]]
    for a, b in zip(times[:-1], times[1:]):
        if b <= a:
            continue
        n = max(1, math.ceil((b - a) / step - 1e-9))
        out += list(a + (b - a) * np.arange(1, n + 1) / n)
    return np.array(out)


def _as_timed(traj: Trajectory, leg_times: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The rule-based plan's own timing, its segments cut into pieces."""
    step = float(np.min(np.diff(leg_times))) / PIECES_PER_LEG
    times = _cut(np.union1d(traj.times, leg_times), step)
    return times, traj.positions(times)


def _even_leg(traj: Trajectory, t0: float, t1: float) -> tuple[FloatArray, FloatArray]:
    """One leg at one ground speed along the plan's path, its corners kept as nodes."""
    inside = (traj.times > t0) & (traj.times < t1)
    pts = np.vstack([traj.positions(np.array([t0])), traj.points[inside],
                     traj.positions(np.array([t1]))])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    keep = np.concatenate([[True], np.diff(s) > 0.0])
    pts, s = pts[keep], s[keep]
    uniform = np.linspace(t0, t1, PIECES_PER_LEG + 1)
    if s[-1] == 0.0:  # a hold: the leg stays put
        return uniform, np.repeat(pts[:1], len(uniform), axis=0)
    times = np.union1d(uniform, t0 + (t1 - t0) * s / s[-1])
    along = (times - t0) / (t1 - t0) * s[-1]
    return times, np.column_stack([np.interp(along, s, pts[:, k]) for k in range(3)])


def _even(traj: Trajectory, leg_times: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Every leg at its own even ground speed."""
    parts = [_even_leg(traj, float(a), float(b)) for a, b in zip(leg_times[:-1], leg_times[1:])]
    times = np.concatenate([parts[0][0], *[t[1:] for t, _ in parts[1:]]])
    points = np.vstack([parts[0][1], *[p[1:] for _, p in parts[1:]]])
    return times, points


def _knots(vehicle: Vehicle, traj: Trajectory, times: FloatArray, water: FloatArray
           ) -> FloatArray:
    """Attitude knots: the start's, then the water velocity's direction at each piece's
    mid time (the last held where the water is still), then the end."""
    yaw0, pitch0 = traj.attitude(np.array([times[0]]))[0]
    rows = [(times[0], float(yaw0), float(pitch0))]
    yaw, pitch = float(yaw0), float(pitch0)
    no_pitch = vehicle.model.independent_heave
    for k, w in enumerate(water):
        horizontal = math.hypot(w[0], w[1])
        if horizontal > 1e-9:
            step = math.atan2(w[1], w[0]) - yaw
            yaw += (step + math.pi) % (2 * math.pi) - math.pi  # unwrapped: the short way
        if not no_pitch and np.linalg.norm(w) > 1e-9:
            pitch = math.atan2(w[2], horizontal)
        rows.append(((times[k] + times[k + 1]) / 2, yaw, pitch))
    rows.append((times[-1], yaw, pitch))
    return np.array(rows, dtype=float)


def _flown(vehicle: Vehicle, traj: Trajectory, times: FloatArray, points: FloatArray,
           environment: Environment) -> Trajectory | None:
    """The pieces as a trajectory in the current (energy still unpriced: 0, a finite
    claim that the verifier flags as its only ``energy`` violation)."""
    current, problems = chord_current(environment, times, points)
    if current is None or problems:
        return None
    dt = np.diff(times)
    ground = np.diff(points, axis=0) / dt[:, None]
    water = ground - current
    knots = _knots(vehicle, traj, times, water)
    rate = np.diff(np.interp(times, knots[:, 0], knots[:, 1])) / dt
    actions = [*moving_labels(ground, rate), "stop"]
    wps = [Waypoint(float(t), float(p[0]), float(p[1]), float(p[2]))
           for t, p in zip(times, points)]
    return replace(traj, waypoints=wps, actions=actions, attitude_knots=knots,
                   energy=0.0, lumped_pitch_resets=())


def _priced(vehicle: Vehicle, traj: Trajectory, mission: Sequence[Waypoint],
            environment: Environment) -> Trajectory | None:
    """The candidate with the verifier's energy, when it passes in the environment."""
    report = verify(vehicle, traj, mission, environment=environment)
    if not math.isfinite(report.energy) or any(v.name != "energy" for v in report.violations):
        return None  # it breaks more than the (unpriced) energy claim: pricing cannot help
    priced = replace(traj, energy=report.energy)
    if not verify(vehicle, priced, mission, environment=environment).passed:
        return None
    return priced


def crabbed_baseline(vehicle: Vehicle, traj: Trajectory, mission: Sequence[Waypoint],
                     leg_times: Sequence[float], environment: Environment | None
                     ) -> Trajectory | None:
    """The rule-based plan ``traj`` flown on its ground track in the current, verified.

    Parameters
    ----------
    vehicle : Vehicle
        The user's vehicle (every limit applies).
    traj : Trajectory
        The rule-based plan (still water).
    mission : sequence of Waypoint
        What the result is checked against (free arrival times as None).
    leg_times : sequence of float
        The plan's arrival time at each mission waypoint [s].
    environment : Environment or None
        With a current; None or no current: None (nothing to hold against).

    Returns
    -------
    Trajectory or None
        The cheaper of the two timings (see the module docstring) that passes
        :func:`auvopt.verify.verify`, status ``baseline_fallback``; None when neither
        does, or when the vehicle has acceleration limits (the pieces change speed at
        once).
    """
    if environment is None or environment.current is None:
        return None
    if math.isfinite(vehicle.max_acceleration) or math.isfinite(vehicle.max_deceleration):
        return None
    legs = np.asarray(leg_times, dtype=float)
    if len(legs) < 2 or np.any(np.diff(legs) <= 0.0):
        return None
    found = []
    for times, points in (_as_timed(traj, legs), _even(traj, legs)):
        flown = _flown(vehicle, traj, times, points, environment)
        priced = None if flown is None else _priced(vehicle, flown, mission, environment)
        if priced is not None:
            found.append(priced)
    if not found:
        return None
    best = min(found, key=lambda t: t.energy)
    return replace(best, status=Status.BASELINE_FALLBACK,
                   message=f"{best.message}; {CRAB_NOTE}".lstrip("; "))
