"""Shared helpers of the environment tests: evaluate the CasADi forms on many points."""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.environment import CurrentField, Seabed, Zone

FloatArray = NDArray[np.float64]


def symbolic_velocity(field: CurrentField, points: FloatArray, t: FloatArray) -> FloatArray:
    """``field.symbolic`` compiled to a casadi Function and evaluated at each point, (n, 3)."""
    p, ts = ca.SX.sym("p", 3), ca.SX.sym("t")
    f = ca.Function("c", [p, ts], [field.symbolic(p, ts)])
    out = f.map(len(points))(points.T, t.reshape(1, -1))
    return np.array(out, dtype=float).T


def symbolic_depth(seabed: Seabed, xy: FloatArray) -> FloatArray:
    """``seabed.symbolic`` evaluated through a casadi Function at each point, (n,)."""
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    f = ca.Function("h", [x, y], [seabed.symbolic(x, y)])
    return np.array(f.map(len(xy))(xy[:, 0], xy[:, 1]), dtype=float).ravel()


def symbolic_clearance(zone: Zone, points: FloatArray) -> FloatArray:
    """``zone.symbolic_clearance`` evaluated through a casadi Function at each point, (n,)."""
    p = ca.SX.sym("p", 3)
    f = ca.Function("g", [p], [zone.symbolic_clearance(p)])
    return np.array(f.map(len(points))(points.T), dtype=float).ravel()


def jacobian(field: CurrentField) -> Any:
    """casadi Function ``(p, t) -> d c / d p`` (3 x 3)."""
    p, ts = ca.SX.sym("p", 3), ca.SX.sym("t")
    return ca.Function("J", [p, ts], [ca.jacobian(field.symbolic(p, ts), p)])


def hall_meyer(h: float, fourth_derivative: float) -> float:
    """Cubic-spline interpolation error bound ``5/384 h^4 max|f''''|`` along one axis."""
    return 5.0 / 384.0 * h**4 * fourth_derivative
