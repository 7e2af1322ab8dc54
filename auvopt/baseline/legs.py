"""Shared geometry of a leg for the per-kind rules."""

from __future__ import annotations

import math
from dataclasses import dataclass

from auvopt.baseline.schedule import ANGLE_EPS, GEOM_EPS, Hold, Vec3
from auvopt.waypoint import wrap_angle

__all__ = ["Leg", "ahead", "rotation", "turn_first"]


@dataclass(frozen=True)
class Leg:
    """One leg ``p0 -> p1`` as seen by a rule; ``yaw`` is the heading carried in."""

    p0: Vec3
    p1: Vec3
    yaw: float
    first: bool

    @property
    def dz(self) -> float:
        """Depth change ``z1 - z0`` [m] (positive = descend)."""
        return self.p1[2] - self.p0[2]

    @property
    def h(self) -> float:
        """Horizontal distance [m]."""
        return math.hypot(self.p1[0] - self.p0[0], self.p1[1] - self.p0[1])

    @property
    def horizontal(self) -> bool:
        """Whether the leg moves horizontally (``h > GEOM_EPS``)."""
        return self.h > GEOM_EPS

    @property
    def vertical(self) -> bool:
        """Whether the leg changes depth (``|dz| > GEOM_EPS``)."""
        return abs(self.dz) > GEOM_EPS

    @property
    def path_angle(self) -> float:
        """``atan2(dz, h)`` [rad], positive descending."""
        return math.atan2(self.dz, self.h)


def rotation(
    yaw: float, x0: float, y0: float, x1: float, y1: float, max_yaw_rate: float,
    pitch: float, allowed: bool = True,
) -> tuple[float, list[Hold]]:
    """Turn in place toward ``(x1, y1)`` at ``max_yaw_rate``.

    Returns the new (unwrapped) yaw and the ``set yaw`` hold, lasting
    ``|wrap(psi1 - psi0)| / max_yaw_rate`` (empty when no turn is needed, the points
    coincide horizontally, or ``allowed`` is false: the first leg starts pointing at its
    destination, so its heading is simply taken).
    """
    if math.hypot(x1 - x0, y1 - y0) <= GEOM_EPS:
        return yaw, []
    delta = wrap_angle(math.atan2(y1 - y0, x1 - x0) - yaw)
    if abs(delta) <= ANGLE_EPS:
        return yaw, []
    if not allowed:
        return yaw + delta, []
    turn = abs(delta) / max_yaw_rate
    return yaw + delta, [Hold("set yaw", turn, yaw + delta, pitch, turn)]


def ahead(p: Vec3, yaw: float, dist: float, dz: float) -> Vec3:
    """The point ``dist`` m ahead along ``yaw`` and ``dz`` m deeper."""
    return (p[0] + dist * math.cos(yaw), p[1] + dist * math.sin(yaw), p[2] + dz)


def turn_first(leg: Leg, max_yaw_rate: float) -> tuple[float, list[Hold]]:
    """After the first leg, rotate in place toward the stop before anything else (torpedo
    and glider rules); returns the new yaw and the ``set yaw`` hold, if any."""
    x0, y0, _ = leg.p0
    return rotation(leg.yaw, x0, y0, leg.p1[0], leg.p1[1], max_yaw_rate, 0.0,
                    allowed=not leg.first)
