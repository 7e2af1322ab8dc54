"""Per-kind optimal-control models in CasADi: states, controls, motion, power, bounds.

Every kind shares the position state ``p = (x, y, z)`` and a yaw ``psi``; the torpedo adds
its pitch ``theta`` as a state. Controls are piecewise constant on each grid interval.
On an interval of length ``h`` the attitude changes linearly, ``att' = att + h*rates(u)``,
and the vehicle moves **in a straight line** along the direction of the attitude at the
interval's midpoint, ``att_mid = att + (h/2)*rates(u)``::

    p' = p + h * velocity(att_mid, u)

so the piecewise-linear path through the grid nodes is exactly the model's path (what
ns-3's ``WaypointMobilityModel`` flies): every bound on the nodes and intervals holds on
the whole path, not only at the nodes. The chord direction is exact for a constant-rate
turn; only its length is the arc's times ``1/sinc(h*r/2)``.

Kinds (SPEC section 6):

hover
    controls ``u >= 0`` (surge along the heading), ``w_dn, w_up >= 0`` (heave split in
    positive parts, ``w = w_dn - w_up``), yaw rate ``r``;
    velocity ``(u cos psi, u sin psi, w)``; power ``k_surge u^3 + k_heave (w_dn^3 + w_up^3)``.
torpedo
    controls speed ``v``, yaw rate ``r``, pitch rate ``q``; velocity
    ``v (cos theta cos psi, cos theta sin psi, sin theta)``; power ``k_surge v^3``;
    ``|theta| <= max_pitch``; optional ``|r| R <= v`` (minimum turn radius ``R``).
glider
    controls ``s = q_dyn^(1/4)`` (so ``V = s^2 sqrt(2/rho)``, smooth at ``V = 0``), path
    angle ``theta`` (its sign fixed per phase by the bounds), angle of attack ``alpha``,
    yaw rate ``r``. Steady glide ``(c alpha^2 - a tan|theta| alpha) s + b = 0`` with the
    efficient root ``alpha <= a tan|theta| / (2c)``; buoyancy
    ``B = s^4 l^2 a alpha / cos theta <= max_buoyancy``; power ``P = B V sin|theta|``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca

from auvopt.vehicle import GliderParams, HoverParams, Kind, TorpedoParams, Vehicle

__all__ = ["MODELS", "KindModel", "model_for"]

INF = math.inf


@dataclass(frozen=True)
class KindModel:
    """A vehicle kind's model, shared by every vehicle of that kind.

    ``params(vehicle)`` gives the numeric parameter vector the CasADi expressions use;
    ``rates``, ``velocity``, ``power`` and ``path`` build SX expressions from the
    attitude ``att`` (shape ``(n_att,)``), controls ``u`` and parameters ``prm``.
    """

    kind: Kind
    attitude_names: tuple[str, ...]
    control_names: tuple[str, ...]
    param_names: tuple[str, ...]
    params: Callable[[Vehicle], list[float]]
    rates: Callable[[ca.SX, ca.SX], ca.SX]
    velocity: Callable[[ca.SX, ca.SX, ca.SX], ca.SX]
    power: Callable[[ca.SX, ca.SX, ca.SX], ca.SX]
    path: Callable[[ca.SX, ca.SX], ca.SX]
    path_bounds: Callable[[Vehicle], tuple[list[float], list[float]]]
    control_bounds: Callable[[Vehicle, int], tuple[list[float], list[float]]]
    attitude_bounds: Callable[[Vehicle], tuple[list[float], list[float]]]
    #: ``u_new = u_old * (T_old/T_new)**e``: how each control scales when the same path is
    #: flown in another time (warm starts along a sweep of arrival times)
    time_exponents: tuple[float, ...] = ()

    @property
    def n_att(self) -> int:
        """Number of attitude states."""
        return len(self.attitude_names)

    @property
    def n_u(self) -> int:
        """Number of controls."""
        return len(self.control_names)


def _no_path(u: ca.SX, prm: ca.SX) -> ca.SX:
    return ca.SX(0, 1)


def _direction(psi: ca.SX, theta: ca.SX | float) -> ca.SX:
    return ca.vertcat(ca.cos(theta) * ca.cos(psi), ca.cos(theta) * ca.sin(psi), ca.sin(theta))


# ---------------------------------------------------------------- hover
def _hover_params(v: Vehicle) -> list[float]:
    m = v.model
    assert isinstance(m, HoverParams)  # guaranteed by the KindModel lookup
    return [m.k_heave, m.k_surge]


def _hover_bounds(v: Vehicle, sign: int) -> tuple[list[float], list[float]]:
    m = v.model
    assert isinstance(m, HoverParams)
    w = m.max_heave_speed
    return [0.0, 0.0, 0.0, -v.max_yaw_rate], [v.max_speed, w, w, v.max_yaw_rate]


HOVER = KindModel(
    kind=Kind.HOVER,
    attitude_names=("psi",),
    control_names=("u", "w_dn", "w_up", "r"),
    param_names=("k_heave", "k_surge"),
    params=_hover_params,
    rates=lambda u, prm: u[3],
    velocity=lambda att, u, prm: ca.vertcat(u[0] * ca.cos(att[0]), u[0] * ca.sin(att[0]),
                                            u[1] - u[2]),
    power=lambda att, u, prm: prm[1] * u[0] ** 3 + prm[0] * (u[1] ** 3 + u[2] ** 3),
    path=_no_path,
    path_bounds=lambda v: ([], []),
    control_bounds=_hover_bounds,
    attitude_bounds=lambda v: ([-INF], [INF]),
    time_exponents=(1.0, 1.0, 1.0, 1.0),
)


# ---------------------------------------------------------------- torpedo
def _torpedo_params(v: Vehicle) -> list[float]:
    m = v.model
    assert isinstance(m, TorpedoParams)
    return [m.k_surge, m.min_turn_radius]


def _torpedo_bounds(v: Vehicle, sign: int) -> tuple[list[float], list[float]]:
    m = v.model
    assert isinstance(m, TorpedoParams)
    r, q = v.max_yaw_rate, m.max_pitch_rate
    return [m.min_speed, -r, -q], [v.max_speed, r, q]


def _torpedo_att_bounds(v: Vehicle) -> tuple[list[float], list[float]]:
    m = v.model
    assert isinstance(m, TorpedoParams)
    return [-INF, -m.max_pitch], [INF, m.max_pitch]


TORPEDO = KindModel(
    kind=Kind.TORPEDO,
    attitude_names=("psi", "theta"),
    control_names=("v", "r", "q"),
    param_names=("k_surge", "min_turn_radius"),
    params=_torpedo_params,
    rates=lambda u, prm: ca.vertcat(u[1], u[2]),
    velocity=lambda att, u, prm: u[0] * _direction(att[0], att[1]),
    power=lambda att, u, prm: prm[0] * u[0] ** 3,
    path=_no_path,
    path_bounds=lambda v: ([], []),
    control_bounds=_torpedo_bounds,
    attitude_bounds=_torpedo_att_bounds,
    time_exponents=(1.0, 1.0, 1.0),
)

#: the torpedo with a minimum turn radius ``R``: ``|r| R <= v``, written as two smooth
#: inequalities (a separate model so that vehicles without one carry no such constraints)
TORPEDO_TURN_RADIUS = dataclasses.replace(
    TORPEDO,
    path=lambda u, prm: ca.vertcat(u[1] * prm[1] - u[0], -u[1] * prm[1] - u[0]),
    path_bounds=lambda v: ([-INF, -INF], [0.0, 0.0]),
)


# ---------------------------------------------------------------- glider
def _glider_params(v: Vehicle) -> list[float]:
    g = v.model
    assert isinstance(g, GliderParams)
    return [g.polar_a, g.polar_b, g.polar_c, g.water_density, g.hull_length]


def _glider_speed(u: ca.SX, prm: ca.SX) -> ca.SX:
    return u[0] ** 2 * ca.sqrt(2.0 / prm[3])


def _glider_buoyancy(u: ca.SX, prm: ca.SX) -> ca.SX:
    return u[0] ** 4 * prm[4] ** 2 * prm[0] * u[2] / ca.cos(u[1])


def _glider_path(u: ca.SX, prm: ca.SX) -> ca.SX:
    a, b, c = prm[0], prm[1], prm[2]
    tan_abs = ca.tan(ca.fabs(u[1]))
    balance = (c * u[2] ** 2 - a * tan_abs * u[2]) * u[0] + b
    efficient = u[2] - a * tan_abs / (2.0 * c)
    return ca.vertcat(balance, efficient, _glider_buoyancy(u, prm))


def _glider_path_bounds(v: Vehicle) -> tuple[list[float], list[float]]:
    g = v.model
    assert isinstance(g, GliderParams)
    return [0.0, -INF, 0.0], [0.0, 0.0, g.max_buoyancy]


def _glider_bounds(v: Vehicle, sign: int) -> tuple[list[float], list[float]]:
    g = v.model
    assert isinstance(g, GliderParams)
    s_max = (0.5 * g.water_density * v.max_speed**2) ** 0.25
    lo, hi = (g.min_pitch, g.max_pitch) if sign > 0 else (-g.max_pitch, -g.min_pitch)
    alpha_max = g.polar_a * math.tan(g.max_pitch) / (2.0 * g.polar_c)
    r = v.max_yaw_rate
    return [0.0, lo, 0.0, -r], [s_max, hi, alpha_max, r]


GLIDER = KindModel(
    kind=Kind.GLIDER,
    attitude_names=("psi",),
    control_names=("s", "theta", "alpha", "r"),
    param_names=("polar_a", "polar_b", "polar_c", "water_density", "hull_length"),
    params=_glider_params,
    rates=lambda u, prm: u[3],
    velocity=lambda att, u, prm: _glider_speed(u, prm) * _direction(att[0], u[1]),
    power=lambda att, u, prm: _glider_buoyancy(u, prm) * _glider_speed(u, prm)
    * ca.sin(ca.fabs(u[1])),
    path=_glider_path,
    path_bounds=_glider_path_bounds,
    control_bounds=_glider_bounds,
    attitude_bounds=lambda v: ([-INF], [INF]),
    time_exponents=(0.5, 0.0, 0.0, 1.0),  # V = s^2 sqrt(2/rho)
)

MODELS: dict[Kind, KindModel] = {Kind.HOVER: HOVER, Kind.TORPEDO: TORPEDO, Kind.GLIDER: GLIDER}


def model_for(vehicle: Vehicle) -> KindModel:
    """The model of a vehicle: its kind's, with the turn-radius constraints if it has one."""
    m = vehicle.model
    if isinstance(m, TorpedoParams) and m.min_turn_radius > 0:
        return TORPEDO_TURN_RADIUS
    return MODELS[vehicle.kind]
