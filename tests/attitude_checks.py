"""Test helpers: how far a trajectory's attitude strays outside its courses, measured
as a user would (a loop over segments, written independently of ``auvopt.verify``).

For every moving segment, just inside each end, the yaw (and, for torpedo and glider,
the pitch) is compared with the courses of that segment and of the moving segment it
meets at that end (docs/models.md §4.1 and §6).
"""

from __future__ import annotations

import math

import numpy as np

from auvopt.environment import Environment
from auvopt.trajectory import Trajectory
from auvopt.vehicle import HoverParams, Vehicle

MOVING = 1e-6  # a segment moves when it covers more than this [m]


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _water_velocities(traj: Trajectory, env: Environment | None) -> np.ndarray:
    t, p = traj.times, traj.points
    v = np.diff(p, axis=0) / np.maximum(np.diff(t), 1e-300)[:, None]
    if env is not None and env.current is not None:
        mid = 0.5 * (p[:-1] + p[1:])
        v = v - np.asarray(env.current.velocity(mid, 0.5 * (t[:-1] + t[1:])))
    return v


def max_off_course(traj: Trajectory, vehicle: Vehicle, env: Environment | None = None
                   ) -> float:
    """Largest angle [rad] by which the attitude just inside an end of a moving segment
    lies outside the courses of that segment and of the moving segment it meets there
    (the start attitude stands in for the segment before the first)."""
    t = traj.times
    v = _water_velocities(traj, env)
    dt = np.diff(t)
    worst = 0.0
    pitch_too = not isinstance(vehicle.model, HoverParams)
    for i in range(len(dt)):
        if dt[i] <= 0:
            continue
        for end, j in ((0, i - 1), (1, i + 1)):
            tt = t[i] + dt[i] * (1e-7 if end == 0 else 1 - 1e-7)
            yaw, pitch = traj.attitude([tt])[0]
            for angle, course_of, moves in (
                    (yaw, lambda k: math.atan2(v[k, 1], v[k, 0]),
                     lambda k: dt[k] > 0 and math.hypot(*v[k, :2]) * dt[k] > MOVING),
                    (pitch, lambda k: math.atan2(v[k, 2], math.hypot(*v[k, :2])),
                     lambda k: dt[k] > 0 and np.linalg.norm(v[k]) * dt[k] > MOVING)):
                if angle is pitch and not pitch_too:
                    continue
                if not moves(i):
                    continue
                own = course_of(i)
                if 0 <= j < len(dt) and moves(j):
                    other = own + _wrap(course_of(j) - own)
                elif j < 0:
                    start = traj.attitude([t[0]])[0]
                    other = own + _wrap((start[0] if angle is yaw else start[1]) - own)
                else:
                    other = own  # no moving neighbour: the segment's own course
                    if 0 <= j < len(dt):
                        continue  # a hold next: the turn happens in it
                    if i > 0 and moves(i - 1):  # the last segment: the turn goes on
                        other = own - _wrap(course_of(i - 1) - own)
                a = own + _wrap(angle - own)
                lo, hi = min(own, other), max(own, other)
                worst = max(worst, a - hi, lo - a)
    return worst


def node_valued(traj: Trajectory) -> Trajectory:
    """``traj`` with the attitude of an NLP's node states: the chain
    ``a_{k+1} = 2 c_k - a_k`` through the mid-time knots ``c_k`` from the start, as plans
    reported it before the flown attitude (docs/models.md §4.1)."""
    from dataclasses import replace

    k = np.asarray(traj.attitude_knots)
    t = traj.times
    mids = traj.attitude(0.5 * (t[:-1] + t[1:]), wrap=False)
    nodes = [k[0, 1:]]
    for c in mids:
        nodes.append(2 * c - nodes[-1])
    return replace(traj, attitude_knots=np.column_stack([t, np.array(nodes)]))
