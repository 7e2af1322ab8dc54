r"""Dead reckoning of a plan from its own attitude: is the reported attitude the one flown?

A trajectory claims both a path (straight chords between waypoints) and an attitude
(yaw ``psi(t)``, pitch ``theta(t)``, piecewise linear through its knots). A helm that
flies the attitude at the plan's speed through the water moves at

.. math:: \dot p = s_i\,(\cos\theta\cos\psi,\ \cos\theta\sin\psi,\ \sin\theta) + c_i

on segment ``i`` (torpedo and glider: ``s_i = |v_{w,i}|``, the segment's speed through
the water), or, for a hover vehicle, whose surge follows the yaw and whose heave is
separate,

.. math:: \dot p = (s_{h,i}\cos\psi,\ s_{h,i}\sin\psi,\ v_{w,i,z}) + c_i,
    \qquad s_{h,i} = |v_{w,i,h}|,

with ``v_{w,i} = (p_{i+1} - p_i)/(t_{i+1} - t_i) - c_i`` and ``c_i`` the current the plan
assumed on the segment (the field's velocity at the chord midpoint, 0 in still water).
:func:`dead_reckon` integrates this from the first waypoint (the midpoint rule on
``steps`` sub-steps of every piece between consecutive waypoint and knot times, on which
the attitude is linear) and reports how far the reckoned position gets from the plan's
own path. An attitude that follows the motion keeps it within a small fraction of the
path length; one that swings past its course drifts away (``docs/models.md`` §4.1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from auvopt.environment import Environment
from auvopt.errors import InvalidInput
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle

__all__ = ["DeadReckoning", "dead_reckon"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class DeadReckoning:
    """A plan flown from its own attitude and speed (:func:`dead_reckon`).

    Attributes
    ----------
    times : ndarray, shape (m,)
        The waypoint and attitude-knot times of the plan [s].
    positions : ndarray, shape (m, 3)
        Reckoned positions at ``times`` [m].
    miss : ndarray, shape (m,)
        ``|p_reckoned - p_plan|`` at ``times`` [m].
    path_length : float
        Length of the plan's ground path [m].
    """

    times: FloatArray
    positions: FloatArray
    miss: FloatArray
    path_length: float

    @property
    def max_miss(self) -> float:
        """Largest distance from the plan's path [m]."""
        return float(np.max(self.miss))

    @property
    def relative_miss(self) -> float:
        """``max_miss / path_length`` (0 for a plan that does not move)."""
        return self.max_miss / self.path_length if self.path_length > 0.0 else 0.0


def _chord_current(environment: Environment | None, times: FloatArray, points: FloatArray
                   ) -> FloatArray:
    """The current at every chord's midpoint [m/s], 0 without one."""
    out = np.zeros((len(times) - 1, 3))
    if environment is None or environment.current is None:
        return out
    mid = 0.5 * (points[:-1] + points[1:])
    c = np.asarray(environment.current.velocity(mid, 0.5 * (times[:-1] + times[1:])),
                   dtype=float)
    out[:] = c.reshape(-1, 3)
    return out


def dead_reckon(trajectory: Trajectory, vehicle: Vehicle,
                environment: Environment | None = None, steps: int = 16) -> DeadReckoning:
    """Fly ``trajectory`` by dead reckoning from its own attitude (module docstring).

    Parameters
    ----------
    trajectory : Trajectory
        The plan.
    vehicle : Vehicle
        Its vehicle (a hover vehicle reckons its horizontal speed along the yaw).
    environment : Environment, optional
        The environment the plan was made in (its current is added at each chord's
        midpoint, as the plan assumed); None: still water.
    steps : int, optional
        Midpoint-rule sub-steps per piece; default 16.

    Returns
    -------
    DeadReckoning

    Raises
    ------
    InvalidInput
        ``steps`` not a positive integer.
    """
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise InvalidInput(f"steps must be an int >= 1, got {steps!r}")
    times, points = trajectory.times, trajectory.points
    dt = np.diff(times)
    timed = dt > 0.0
    c = _chord_current(environment, times, points)
    vel = np.where(timed[:, None], np.diff(points, axis=0)
                   / np.where(timed, dt, 1.0)[:, None] - c, 0.0)
    kt = np.asarray(trajectory.attitude_knots, dtype=float)[:, 0]
    inside = kt[(kt > times[0]) & (kt < times[-1])]
    breaks = np.unique(np.concatenate([times, inside]))
    frac = (np.arange(steps) + 0.5) / steps
    lengths = np.diff(breaks)
    tm = (breaks[:-1, None] + lengths[:, None] * frac[None, :]).ravel()
    seg = np.clip(np.searchsorted(times, tm, side="right") - 1, 0, len(dt) - 1)
    att = trajectory.attitude(tm)
    psi, theta = att[:, 0], att[:, 1]
    v = vel[seg]
    if vehicle.model.independent_heave:  # surge along the yaw, heave on its own
        s = np.hypot(v[:, 0], v[:, 1])
        rate = np.column_stack([s * np.cos(psi), s * np.sin(psi), v[:, 2]])
    else:
        s = np.linalg.norm(v, axis=1)
        rate = s[:, None] * np.column_stack([np.cos(theta) * np.cos(psi),
                                             np.cos(theta) * np.sin(psi), np.sin(theta)])
    rate = rate + c[seg]
    step = np.repeat(lengths / steps, steps)[:, None] * rate
    per_piece = step.reshape(len(lengths), steps, 3).sum(axis=1)
    reckoned = points[0] + np.vstack([np.zeros(3), np.cumsum(per_piece, axis=0)])
    miss = np.linalg.norm(reckoned - trajectory.positions(breaks), axis=1)
    length = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    return DeadReckoning(breaks, reckoned, miss, length)
