"""Torpedo vehicles (Remus): speed along the body axis, pitch and yaw rates.

Controls speed ``v``, yaw rate ``r``, pitch rate ``q``; the pitch ``theta`` is a state
with ``|theta| <= max_pitch``. Velocity through the water
``v (cos theta cos psi, cos theta sin psi, sin theta)``; power ``k_surge v^3`` [W]
(``docs/models.md`` §1, §3). Bounds ``min_speed <= v <= max_speed``,
``|r| <= max_yaw_rate``, ``|q| <= max_pitch_rate``; with a minimum turn radius ``R > 0``
also ``|r| R <= v``, written as the two smooth inequalities ``r R - v <= 0`` and
``-r R - v <= 0`` (only in the model of a vehicle that has one:
``TorpedoModel(turn_radius=True)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import casadi as ca
import numpy as np

from auvopt.nlp.attitude import flown_knots
from auvopt.nlp.models.base import INF, Bounds2, FloatArray, KindModel, direction, kind_params
from auvopt.vehicle import Kind, TorpedoParams, Vehicle

__all__ = ["TorpedoModel"]


@dataclass(frozen=True)
class TorpedoModel(KindModel):
    """The torpedo kind's model (see the module docstring).

    Attributes
    ----------
    turn_radius : bool
        Whether the model carries the minimum-turn-radius constraints.
    """

    turn_radius: bool = False

    kind: ClassVar[Kind] = Kind.TORPEDO
    attitude_names: ClassVar[tuple[str, ...]] = ("psi", "theta")
    control_names: ClassVar[tuple[str, ...]] = ("v", "r", "q")
    param_names: ClassVar[tuple[str, ...]] = ("k_surge", "min_turn_radius")
    surge_control: ClassVar[str | None] = "v"
    time_exponents: ClassVar[tuple[float, ...]] = (1.0, 1.0, 1.0)

    def for_vehicle(self, vehicle: Vehicle) -> KindModel:
        """With the turn-radius constraints if the vehicle has a turn radius."""
        if kind_params(vehicle, TorpedoParams).min_turn_radius > 0:
            return TorpedoModel(turn_radius=True)
        return self

    def params(self, vehicle: Vehicle) -> list[float]:
        m = kind_params(vehicle, TorpedoParams)
        return [m.k_surge, m.min_turn_radius]

    def rates(self, u: ca.SX, prm: ca.SX) -> ca.SX:
        return ca.vertcat(u[1], u[2])

    def velocity(self, att: ca.SX, u: ca.SX, prm: ca.SX) -> ca.SX:
        return u[0] * direction(att[0], att[1])

    def power(self, att: ca.SX, u: ca.SX, prm: ca.SX) -> ca.SX:
        return prm[0] * u[0] ** 3

    def path(self, u: ca.SX, prm: ca.SX) -> ca.SX:
        if not self.turn_radius:
            return super().path(u, prm)
        return ca.vertcat(u[1] * prm[1] - u[0], -u[1] * prm[1] - u[0])

    def path_bounds(self, vehicle: Vehicle) -> Bounds2:
        if not self.turn_radius:
            return super().path_bounds(vehicle)
        return [-INF, -INF], [0.0, 0.0]

    def control_bounds(self, vehicle: Vehicle, sign: int) -> Bounds2:
        m = kind_params(vehicle, TorpedoParams)
        r, q = vehicle.max_yaw_rate, m.max_pitch_rate
        return [m.min_speed, -r, -q], [vehicle.max_speed, r, q]

    def attitude_bounds(self, vehicle: Vehicle) -> Bounds2:
        mp = kind_params(vehicle, TorpedoParams).max_pitch
        return [-INF, -mp], [INF, mp]

    def guess_controls(self, vehicle: Vehicle, vel: FloatArray, rates: FloatArray,
                       sign: FloatArray) -> FloatArray:
        return np.column_stack([np.linalg.norm(vel, axis=1), rates[:, 0], rates[:, 1]])

    def chord_power(self, vehicle: Vehicle, vel: FloatArray) -> FloatArray:
        k = kind_params(vehicle, TorpedoParams).k_surge
        out: FloatArray = k * np.linalg.norm(vel, axis=1) ** 3
        return out

    def attitude_knots(self, times: FloatArray, att: FloatArray, controls: FloatArray
                       ) -> FloatArray:
        """The flown yaw and pitch (the pitch is a state), each through the chords'
        mid-time directions (:func:`auvopt.nlp.attitude.flown_knots`)."""
        return flown_knots(times, att[:, 0], pitch=att[:, 1])

    def speed_limits(self, vehicle: Vehicle, w: FloatArray
                     ) -> list[tuple[str, str, float, float]]:
        """The speed, and the vertical speed ``|v_z| <= max_speed sin(max_pitch)``."""
        mp = kind_params(vehicle, TorpedoParams).max_pitch
        return [*super().speed_limits(vehicle, w),
                ("max_pitch", "vertical speed", abs(float(w[2])),
                 vehicle.max_speed * math.sin(mp))]

    def least_power(self, vehicle: Vehicle, w: FloatArray) -> float:
        """``k_surge max(|w|, min_speed)^3``: convex in the velocity, and never below the
        power at the minimum speed."""
        m = kind_params(vehicle, TorpedoParams)
        return m.k_surge * max(float(np.linalg.norm(w)), m.min_speed) ** 3
