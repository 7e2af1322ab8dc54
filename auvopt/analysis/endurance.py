"""Range and endurance of a vehicle on its battery (straight cruise at constant speed).

For cruise power ``P(v) = k v^3 + P_hotel`` (torpedo: ``k = k_surge``; hover, horizontal:
``k = k_surge``) the energy per metre ``k v^2 + P_hotel/v`` is least at

    ``v* = (P_hotel / (2 k))^(1/3)``,

clipped to ``[0, max_speed]`` (and to ``min_speed`` for a torpedo that has one). Range
``R = C v* / P(v*)`` and endurance ``C / P(v*)`` for battery capacity ``C``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from auvopt.errors import InvalidInput
from auvopt.vehicle import Vehicle

__all__ = ["Endurance", "endurance"]


@dataclass(frozen=True)
class Endurance:
    """Best-range cruise of a vehicle.

    Attributes
    ----------
    speed : float
        Range-optimal cruise speed ``v*`` [m/s].
    power : float
        Power at ``v*``, hotel included [W].
    range : float
        Distance on one battery at ``v*`` [m].
    endurance : float
        Time on one battery at ``v*`` [s].
    energy_per_metre : float
        ``P(v*)/v*`` [J/m].
    """

    speed: float
    power: float
    range: float
    endurance: float
    energy_per_metre: float


def endurance(vehicle: Vehicle) -> Endurance:
    """Range-optimal cruise speed, range and endurance (see module docstring).

    Raises
    ------
    InvalidInput
        For a glider (its cruise is a glide, not a ``k v^3`` law), an unlimited battery,
        or no hotel power (then ``v* = 0``: range grows without bound as speed falls).
    """
    cruise = vehicle.model.cubic_cruise()
    if cruise is None:
        raise InvalidInput(f"{vehicle.name}: range/endurance is defined for hover and torpedo "
                           f"vehicles (cubic cruise power), not for a {vehicle.kind.value}")
    if not math.isfinite(vehicle.battery_capacity):
        raise InvalidInput(f"{vehicle.name}: no battery capacity in the vehicle file "
                           "(battery_Wh): range and endurance are unlimited")
    if vehicle.hotel_power <= 0:
        raise InvalidInput(f"{vehicle.name}: hotel power is 0, so the range grows without "
                           "bound as the speed falls; set hotel_W in the vehicle file")
    k, v_lo = cruise
    v = (vehicle.hotel_power / (2.0 * k)) ** (1.0 / 3.0)
    v = min(max(v, v_lo), vehicle.max_speed)
    power = k * v**3 + vehicle.hotel_power
    t = vehicle.battery_capacity / power
    return Endurance(speed=v, power=power, range=v * t, endurance=t, energy_per_metre=power / v)
