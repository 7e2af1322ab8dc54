"""What a mission adds to a kind's model: currents, acceleration limits, yaw power,
the seabed and no-go zones (``docs/environment.md``). Each is off unless the vehicle or
the :class:`~auvopt.environment.Environment` asks for it, so the paper's NLPs are
unchanged.

On the interval from node ``k`` (position ``p``, time ``t``, length ``h``) the vehicle's
velocity **through the water** is the kind's ``v_w(att_mid, u)``; over the ground it is
``g = v_w + c`` with ``c`` the current at the chord's midpoint. For a uniform current
``c`` is a constant. Otherwise ``c`` is three extra controls tied to the field by the
stage-local equality ::

    c = current(p + (h/2) g, t + h/2)

which is the field at the exact midpoint of the chord ``p -> p + h g`` (no estimate), and
keeps the dynamics explicit ``x_{k+1} = F(x_k, u_k)`` as structure-exploiting solvers need.

Acceleration limits make the surge speed a state ``v_k`` with control ``a_k`` in
``[-max_deceleration, max_acceleration]``: ``v_{k+1} = v_k + h a_k``, and the interval's
(mean) surge speed equals ``v_k + h a_k / 2``. The mission starts and ends at rest.

Seabed, zones and constraints are enforced at the chord's points ``p + f h g`` for
``f = j/(n+1)``, ``j = 0..n`` (``n`` = ``clearance_samples``; ``j = 0`` is the node) and
``f = 1/2`` (the flown attitude's knot at the chord's mid time, a verifier sample): the
rows of every :class:`~auvopt.constraints.Constraint` of
:attr:`~auvopt.Environment.clearances` at the sample's time (its ``rows``, by default
``symbolic(q, t) >= 0``): the seabed's ``z <= h(x, y) - min_altitude``, every zone's smooth
clearance ``>= 0`` (which implies the exact clearance ``>= 0``), then the user's and the
library's constraints; a constraint's ``breakpoints`` ``t_b`` are also enforced at
``clamp(t_b, t, t + h)`` on every interval. Acceleration limits are not among them: they
bound the rate of the surge speed, a state of the model, not a function of ``(p, t)``.
The verifier samples the same fractions, so what is enforced is what is checked.

In a current the objective also carries ``w_S sum_k h (r_k - r_{k-1})^2`` (the previous
interval's yaw rate is an extra state, 0 before the start): the crab angle differs from
the start heading, and the chord model would otherwise fly a zigzag of the node yaws at
no cost (see :data:`YAW_SMOOTHING`).

Yaw power ``k_yaw |r|^3`` [W] is added to the kind's power where ``k_yaw > 0``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca

from auvopt.environment import Environment
from auvopt.nlp.models import KindModel
from auvopt.vehicle import Vehicle

__all__ = ["YAW_SMOOTHING", "Extras", "current_at", "extra_path", "extras_for", "yaw_power"]

#: in a current, ``w_S = YAW_SMOOTHING * E_ref / (T r_max^2)`` weighs
#: ``sum_k h (r_k - r_{k-1})^2``: it removes a zigzag of the node yaws that the chord
#: model (straight chords along the mid-interval yaw) would otherwise fly at no cost.
#: Measured on a 200 m Remus transit in a 0.3 m/s cross current: the zigzag is gone after
#: 3 intervals and the energy is 5e-4 above the closed form (1e-3 for the time objective:
#: the earliest arrival 1.4e-5 late)
YAW_SMOOTHING = {"energy": 0.1, "weighted": 0.1, "time": 1e-3}



@dataclass(frozen=True)
class Extras:
    """The additions to a kind's NLP (part of the NLP's structure, so hashable).

    Attributes
    ----------
    environment : Environment or None
    accel : bool
        The surge speed is a state with bounded rate of change.
    yaw_power : bool
        ``P += k_yaw |r|^3`` [W].
    samples : int
        Interior clearance samples per interval (seabed, zones).
    battery : bool
        The vehicle has a finite battery: the energy used so far is a state ``e`` with
        ``e_{k+1} = e_k + h_k (P_k + P_hotel)`` (scaled by ``energy_scale``), ``e_0 = 0``
        and ``e_N <= battery_capacity``, for every objective.
    """

    environment: Environment | None = None
    accel: bool = False
    yaw_power: bool = False
    samples: int = 20
    battery: bool = False

    @property
    def smooth_yaw(self) -> bool:
        """Regularise the yaw rate (in a current: the crab angle differs from the start
        heading, which would otherwise leave the node yaws zigzagging at no cost)."""
        env = self.environment
        return env is not None and env.current is not None

    @property
    def current_controls(self) -> bool:
        """The current at the chord midpoint is a control (a non-uniform field)."""
        env = self.environment
        return env is not None and env.current is not None and not env.current.is_uniform

    @property
    def state_names(self) -> tuple[str, ...]:
        """Extra node states: the surge speed, the previous interval's yaw rate, the
        energy used so far (a finite battery)."""
        return (("surge",) * self.accel + ("r_prev",) * self.smooth_yaw
                + ("energy",) * self.battery)

    @property
    def control_names(self) -> tuple[str, ...]:
        """Extra interval controls: the acceleration, then the midpoint current."""
        return ("accel",) * self.accel + ("c_x", "c_y", "c_z") * self.current_controls

    @property
    def clearance(self) -> bool:
        """Seabed, zones or constraints to keep clear of
        (:attr:`~auvopt.Environment.clearances`)."""
        env = self.environment
        return env is not None and bool(env.clearances)

    @property
    def fractions(self) -> list[float]:
        """Chord fractions at which the clearance is enforced: ``j/(n+1)``, ``j = 0..n``,
        and the mid-chord ``1/2``, where the flown attitude has a knot
        (``docs/models.md`` §4.1) and so the verifier samples too."""
        n = self.samples
        return sorted({j / (n + 1.0) for j in range(n + 1)} | {0.5})


def extras_for(vehicle: Vehicle, model: KindModel, environment: Environment | None,
               samples: int = 20) -> Extras:
    """The :class:`Extras` a vehicle and environment need (all off for the paper's)."""
    env = None if environment is None or environment.is_calm else environment
    accel = (math.isfinite(vehicle.max_acceleration) or math.isfinite(vehicle.max_deceleration))
    if accel and model.surge_control is None:
        accel = False  # rejected by Vehicle.check_limits; kept safe here
    return Extras(env, accel, vehicle.k_yaw > 0, samples if env is not None else 20,
                  math.isfinite(vehicle.battery_capacity))


def current_at(extras: Extras, cur_u: ca.SX) -> ca.SX:
    """The midpoint current of an interval [m/s]: constant, the controls ``cur_u``
    (``c_x, c_y, c_z``), or zero."""
    env = extras.environment
    if env is None or env.current is None:
        return ca.SX.zeros(3)
    if env.current.is_uniform:
        const: ca.SX = env.current.symbolic(ca.SX.zeros(3), ca.SX(0.0))
        return const
    return cur_u


def extra_path(extras: Extras, model: KindModel, uc: ca.SX, ux: ca.SX, xs: ca.SX,
               h: ca.SX, p_abs: ca.SX, t_abs: ca.SX, ground: ca.SX,
               field: Callable[[ca.SX, ca.SX], ca.SX]
               ) -> tuple[list[ca.SX], list[float], list[float]]:
    """Stage-local constraints ``lo <= g <= hi`` of the extras (see module docstring).

    ``p_abs``/``t_abs``: the node's absolute position [m] and time [s]; ``ground``: the
    interval's ground velocity [m/s]; ``uc``: the model's controls; ``ux``: the extra
    controls (:attr:`Extras.control_names`); ``xs``: the extra states
    (:attr:`Extras.state_names`); ``field(q, t)``: the current at a point (the field, or
    its linearisation).
    """
    g: list[ca.SX] = []
    lo: list[float] = []
    hi: list[float] = []
    states, controls = extras.state_names, extras.control_names
    if extras.accel and model.surge_control is not None:
        surge, accel = xs[states.index("surge")], ux[controls.index("accel")]
        g.append(uc[model.control(model.surge_control)] - (surge + 0.5 * h * accel))
        lo.append(0.0)
        hi.append(0.0)
    env = extras.environment
    if env is None:
        return g, lo, hi
    if extras.current_controls and env.current is not None:
        c = ux[controls.index("c_x"):controls.index("c_z") + 1]
        mid = field(p_abs + 0.5 * h * ground, t_abs + 0.5 * h)
        g.append(c - mid)
        lo += [0.0] * 3
        hi += [0.0] * 3
    clearances = env.clearances  # the seabed, the zones, the constraints
    for f in extras.fractions if clearances else ():
        q = p_abs + f * h * ground
        for con in clearances:
            _append_rows(g, lo, hi, *con.rows(q, t_abs + f * h))
    for con in clearances:
        for tb in con.breakpoints:  # also where it changes (a window's end)
            tc = ca.fmax(t_abs, ca.fmin(float(tb), t_abs + h))
            _append_rows(g, lo, hi, *con.rows(p_abs + (tc - t_abs) * ground, tc))
    return g, lo, hi


def _append_rows(g: list[ca.SX], lo: list[float], hi: list[float], expr: Any,
                 lower: float, upper: float) -> None:
    """Add the rows ``lower <= expr <= upper`` of a constraint
    (:meth:`~auvopt.constraints.Constraint.rows`)."""
    e = ca.vec(expr if isinstance(expr, ca.SX) else ca.SX(expr))
    g.append(e)
    lo.extend([float(lower)] * e.numel())
    hi.extend([float(upper)] * e.numel())


def yaw_power(extras: Extras, uc: ca.SX, k_yaw: ca.SX, model: KindModel) -> ca.SX:
    """``k_yaw |r|^3`` [W] when the vehicle has a yaw power constant, else 0."""
    if not extras.yaw_power:
        return ca.SX(0.0)
    return k_yaw * ca.fabs(uc[model.control(model.yaw_control)]) ** 3
