"""What every vehicle kind's NLP model provides, and the chord motion they share.

Every kind shares the position state ``p = (x, y, z)`` and a yaw ``psi``; a kind may add
attitude states (the torpedo's pitch ``theta``). Controls are piecewise constant on each
grid interval. On an interval of length ``h`` the attitude changes linearly,
``att' = att + h*rates(u)``, and the vehicle moves **in a straight line** along the
direction of the attitude at the interval's midpoint, ``att_mid = att + (h/2)*rates(u)``::

    p' = p + h * velocity(att_mid, u)

so the piecewise-linear path through the grid nodes is exactly the model's path (what
ns-3's ``WaypointMobilityModel`` flies): every bound on the nodes and intervals holds on
the whole path, not only at the nodes (``docs/models.md`` §3–§4). The chord direction is
exact for a constant-rate turn; only its length is the arc's times ``1/sinc(h*r/2)``.

A kind is one subclass of :class:`KindModel` in its own module
(:mod:`auvopt.nlp.models.hover`, :mod:`auvopt.nlp.models.torpedo`,
:mod:`auvopt.nlp.models.glider`): its symbolic model (CasADi SX) for the transcription
and the numeric pieces the initial guess and the result need.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, TypeVar

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.nlp.attitude import flown_knots
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Kind, Vehicle

__all__ = ["DEPTH_RATE", "HOLD_SPEED", "INF", "YAW_RATE", "Bounds2", "FloatArray", "KindModel",
           "PhaseSpan", "direction", "kind_params", "moving_labels"]

INF = math.inf
FloatArray = NDArray[np.float64]
Bounds2 = tuple[list[float], list[float]]
#: a phase of a leg in baseline time: ``(sign, start, end)``, sign +1 dive / -1 climb / 0
PhaseSpan = tuple[int, float, float]

HOLD_SPEED = 1e-3
"""Ground speeds below this [m/s] label an interval ``hold`` (or ``turn`` in place)."""
DEPTH_RATE = 1e-2
"""Depth rates beyond this [m/s] label a moving interval ``dive`` or ``climb``."""
YAW_RATE = 1e-3
"""Yaw rates beyond this [rad/s] label an interval ``turn`` (below: ``straight``)."""


P = TypeVar("P")


def kind_params(vehicle: Vehicle, cls: type[P]) -> P:
    """The kind-specific parameter block of ``vehicle``, which must be a ``cls``."""
    m = vehicle.model
    if not isinstance(m, cls):
        raise TypeError(f"{vehicle.name} has {type(m).__name__}, not {cls.__name__}")
    return m


def direction(psi: ca.SX, theta: ca.SX | float) -> ca.SX:
    """Unit vector at yaw ``psi`` and path angle ``theta`` (positive descending)."""
    return ca.vertcat(ca.cos(theta) * ca.cos(psi), ca.cos(theta) * ca.sin(psi), ca.sin(theta))


def _label(v: FloatArray, r: float) -> str:
    """The action of one interval at ground velocity ``v`` [m/s] and yaw rate ``r``
    [rad/s] (:func:`~auvopt.nlp.models.base.moving_labels`)."""
    if float(np.linalg.norm(v)) < HOLD_SPEED:
        return "turn" if abs(r) > YAW_RATE else "hold"
    if abs(float(v[2])) > DEPTH_RATE:
        return "dive" if v[2] > 0 else "climb"
    return "turn" if abs(r) > YAW_RATE else "straight"


def moving_labels(vel: FloatArray, yaw_rate: FloatArray) -> list[str]:
    """The action of each interval, from its ground velocity ``vel`` (n, 3) [m/s] and
    yaw rate ``yaw_rate`` (n,) [rad/s].

    ``hold`` (speed below :data:`HOLD_SPEED`; ``turn`` when turning in place), ``dive`` /
    ``climb`` (depth rate beyond :data:`DEPTH_RATE`, z positive down), ``turn`` (yaw rate
    beyond :data:`YAW_RATE`) or ``straight``.
    """
    return [_label(v, float(r)) for v, r in zip(vel, yaw_rate, strict=True)]


@dataclass(frozen=True)
class KindModel:
    """A vehicle kind's optimal-control model, shared by every vehicle of that kind.

    Instances are hashable (they are part of the cache key of a built NLP). The class
    attributes name the model's parts; the methods build CasADi SX expressions from the
    attitude ``att`` (shape ``(n_att,)``), the controls ``u`` (``(n_u,)``) and the
    parameters ``prm`` (``(len(param_names),)``, values from :meth:`params`), or compute
    the numeric pieces of the initial guess and of the result.
    """

    kind: ClassVar[Kind]
    attitude_names: ClassVar[tuple[str, ...]]
    control_names: ClassVar[tuple[str, ...]]
    param_names: ClassVar[tuple[str, ...]]
    #: the control that is the surge speed (None: the kind has no acceleration model)
    surge_control: ClassVar[str | None] = None
    #: the control that is the yaw rate [rad/s]
    yaw_control: ClassVar[str] = "r"
    #: in a current, also try one dive and climb per leg (``yoyos=1``): a vehicle that
    #: must keep gliding holds a course against the water deeper than its rules' single
    #: glide (``auvopt/nlp/tries.py``)
    current_yoyos: ClassVar[bool] = False
    #: ``max_speed`` bounds the horizontal speed only (the vertical has its own bound)
    horizontal_max_speed: ClassVar[bool] = False
    #: ``u_new = u_old * (T_old/T_new)**e``: how each control scales when the same path is
    #: flown in another time (warm starts along a sweep of arrival times)
    time_exponents: ClassVar[tuple[float, ...]] = ()

    @property
    def n_att(self) -> int:
        """Number of attitude states."""
        return len(self.attitude_names)

    @property
    def n_u(self) -> int:
        """Number of controls."""
        return len(self.control_names)

    def control(self, name: str) -> int:
        """Index of control ``name`` in ``control_names``."""
        return self.control_names.index(name)

    def for_vehicle(self, vehicle: Vehicle) -> KindModel:
        """The model of ``vehicle``: this one, or a variant for the limits it has (a
        torpedo's turn radius)."""
        return self

    # -------------------------------------------------------------- symbolic model
    def params(self, vehicle: Vehicle) -> list[float]:
        """The numeric values of ``param_names`` for ``vehicle``."""
        raise NotImplementedError

    def rates(self, u: ca.SX, prm: ca.SX) -> ca.SX:
        """Attitude rates ``d att / dt``, shape ``(n_att,)`` [rad/s]."""
        raise NotImplementedError

    def velocity(self, att: ca.SX, u: ca.SX, prm: ca.SX) -> ca.SX:
        """Velocity through the water, shape (3,) [m/s]."""
        raise NotImplementedError

    def power(self, att: ca.SX, u: ca.SX, prm: ca.SX) -> ca.SX:
        """Propulsion power [W] (hotel and yaw power are added by the transcription)."""
        raise NotImplementedError

    def path(self, u: ca.SX, prm: ca.SX) -> ca.SX:
        """Stage-local constraints ``lo <= path(u) <= hi`` (:meth:`path_bounds`)."""
        return ca.SX(0, 1)

    def path_bounds(self, vehicle: Vehicle) -> Bounds2:
        """``(lo, hi)`` of :meth:`path`."""
        return [], []

    def control_bounds(self, vehicle: Vehicle, sign: int) -> Bounds2:
        """``(lo, hi)`` of the controls on an interval of a phase of ``sign``."""
        raise NotImplementedError

    def attitude_bounds(self, vehicle: Vehicle) -> Bounds2:
        """``(lo, hi)`` of the attitude states (the yaw is free: unwrapped)."""
        return [-INF] * self.n_att, [INF] * self.n_att

    # -------------------------------------------------------------- numeric pieces
    def phases(self, baseline: Trajectory, t0: float, t1: float,
               yoyos: int | None) -> list[PhaseSpan]:
        """The NLP phases of the leg flown in ``[t0, t1]`` by the ``baseline`` (its
        time): one per leg, unless the kind fixes a sequence of manoeuvres per phase."""
        return [(0, t0, t1)]

    def guess_controls(self, vehicle: Vehicle, vel: FloatArray, rates: FloatArray,
                       sign: FloatArray) -> FloatArray:
        """Interval controls, shape (N, n_u), of chords flown at the water-relative
        velocities ``vel`` (N, 3) with attitude rates ``rates`` (N, n_att); ``sign`` (N,)
        is each interval's phase sign."""
        raise NotImplementedError

    def chord_power(self, vehicle: Vehicle, vel: FloatArray) -> FloatArray:
        """Propulsion power [W] of chords at the water-relative velocities ``vel`` (N, 3),
        with the numpy power law of :mod:`auvopt.vehicle.power`."""
        raise NotImplementedError

    def attitude_knots(self, times: FloatArray, att: FloatArray, controls: FloatArray
                       ) -> FloatArray:
        """``Trajectory.attitude_knots`` (rows ``t, yaw, pitch``) of a solution with node
        times (N+1,), node attitudes (N+1, n_att) and interval controls (N, n_u): the
        flown yaw through the chords' mid-time directions
        (:func:`auvopt.nlp.attitude.flown_knots`, ``docs/models.md`` §4.1), the pitch 0."""
        return flown_knots(times, att[:, 0])

    def labels(self, vel: FloatArray, yaw_rate: FloatArray) -> list[str]:
        """The action that starts each interval, from its ground velocity ``vel`` (N, 3)
        [m/s] and yaw rate ``yaw_rate`` (N,) [rad/s]
        (:func:`~auvopt.nlp.models.base.moving_labels`)."""
        return moving_labels(vel, yaw_rate)

    def speed_limits(self, vehicle: Vehicle, w: FloatArray
                     ) -> list[tuple[str, str, float, float]]:
        """``(limit, what, value, bound)`` of each convex bound on the velocity through
        the water, at the mean water velocity ``w`` (3,) of a leg [m/s]: a leg whose mean
        breaks one is infeasible (the mean of velocities inside a convex set lies inside
        it; ``docs/models.md`` §6). ``what`` names the part bounded."""
        return [("max_speed", "speed", float(np.linalg.norm(w)), vehicle.max_speed)]

    def no_motion_reason(self, vehicle: Vehicle) -> str:
        """Why a bound of :meth:`speed_limits` is 0 m/s: the proof, in words, that no
        steady motion of ``vehicle`` makes the progress it bounds."""
        return "no steady motion of this vehicle makes that progress"

    def least_power(self, vehicle: Vehicle, w: FloatArray) -> float:
        """A lower bound on the mean propulsion power [W] of any motion whose mean water
        velocity is ``w`` (3,): for a convex power law, the power at the mean; 0 unless a
        kind states one."""
        return 0.0
