"""The hover kind's checks and power (notation of :mod:`auvopt.verify.checks`): surge
and heave speeds, the surge along the yaw; its record is in :mod:`auvopt.verify.kinds`."""

from __future__ import annotations

import numpy as np

from auvopt.vehicle import HoverParams, Vehicle
from auvopt.verify.core import FloatArray, Segments, Tolerances, Violation
from auvopt.verify.motion import check_heading, speed_max

__all__ = ["check_motion", "segment_power"]


def check_motion(vehicle: Vehicle, model: HoverParams, seg: Segments,
                 att: FloatArray | None, tol: Tolerances) -> list[Violation]:
    """Hover: ``|u_h| <= max_speed``, ``|w| <= max_heave_speed``, surge along the yaw."""
    out = speed_max("max_speed", seg, seg.dist_h, seg.speed_h, vehicle.max_speed, tol)
    out += speed_max("max_heave_speed", seg, np.abs(seg.dp[:, 2]), np.abs(seg.vel[:, 2]),
                      model.max_heave_speed, tol)
    if att is not None:
        out += check_heading(seg, att, tol)
    return out


def segment_power(model: HoverParams, seg: Segments, tol: Tolerances) -> FloatArray:
    """Propulsion power of every segment [W]: ``k_heave |w|^3 + k_surge |u_h|^3``."""
    w = np.abs(seg.vel[:, 2])
    out: FloatArray = model.k_heave * w**3 + model.k_surge * seg.speed_h**3
    return out
