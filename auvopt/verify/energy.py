"""The energy recomputed from the waypoints, and its checks against the claimed energy
and the battery (notation of :mod:`auvopt.verify.checks`)."""

from __future__ import annotations

import math

import numpy as np

from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify.core import Segments, Tolerances, Violation
from auvopt.verify.kinds import checks_of

__all__ = ["check_energy", "recompute_energy"]


def recompute_energy(vehicle: Vehicle, traj: Trajectory, seg: Segments, tol: Tolerances
                      ) -> float:
    """``E = sum_i P_i dt_i + P_hotel (t_end - t_start)`` [J], exact for constant velocity.

    ``P_i`` is the kind's propulsion power of segment ``i`` (its record's ``power``;
    ``nan`` for a stalled glide), of the velocity in ``seg``: through the water when a
    current is given.
    """
    power = checks_of(vehicle).power(vehicle.model, seg, tol)
    timed = seg.timed
    return float(np.sum(power[timed] * seg.dt[timed])) + vehicle.hotel_power * traj.duration


def check_energy(vehicle: Vehicle, traj: Trajectory, energy: float, tol: Tolerances
                  ) -> list[Violation]:
    """Claimed against recomputed energy, and the battery capacity."""
    out = []
    t_end = traj.end_time
    claimed = float(traj.energy)
    if not math.isfinite(claimed):
        out.append(Violation("finite", claimed, math.nan, t_end, "trajectory.energy"))
    elif math.isfinite(energy):
        diff, allow = abs(claimed - energy), tol.energy_rtol * max(1.0, abs(energy))
        if diff > allow:
            out.append(Violation("energy", diff, allow, t_end,
                                 f"trajectory.energy = {claimed:.9g} J, recomputed "
                                 f"{energy:.9g} J"))
    cap = vehicle.battery_capacity
    if math.isfinite(energy) and math.isfinite(cap) and \
            energy > cap + tol.energy_rtol * max(1.0, cap):
        out.append(Violation("battery", energy, cap, t_end,
                             f"recomputed energy {energy:.9g} J exceeds the battery"))
    return out
