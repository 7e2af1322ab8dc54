"""Clamped tensor-product B-splines through gridded data (one CasADi interpolant).

Numeric and symbolic evaluation go through the SAME ``casadi.interpolant`` object, so a
planner (symbolic) and a verifier (numeric) see identical values.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from auvopt.environment._checks import FloatArray

__all__ = ["GridSpline"]


class GridSpline:
    """Tensor-product B-spline interpolant with coordinates clamped to the grid box.

    Each axis uses degree ``min(3, n - 1)`` for its ``n >= 2`` points (cubic once the axis
    has 4 points); the spline interpolates the data at the grid nodes. A query
    coordinate ``q_i`` is first clamped to ``[axis_i[0], axis_i[-1]]``, so outside the box
    the field takes the value at the nearest point of the box boundary.

    Parameters
    ----------
    name : str
        Name of the CasADi function.
    axes : tuple of ndarray
        Strictly increasing 1-D axes ``(a_1, ..., a_d)``.
    values : tuple of ndarray
        ``m`` output arrays, each shaped ``(len(a_1), ..., len(a_d))``.
    """

    def __init__(self, name: str, axes: tuple[FloatArray, ...],
                 values: tuple[FloatArray, ...]) -> None:
        degrees = [min(3, a.size - 1) for a in axes]
        data = np.stack([v.ravel(order="F") for v in values], axis=1).ravel()
        self._f = ca.interpolant(name, "bspline", [a.tolist() for a in axes], data.tolist(),
                                 {"degree": degrees})
        self._lo = np.array([a[0] for a in axes])
        self._hi = np.array([a[-1] for a in axes])
        self._m = len(values)

    def numeric(self, q: FloatArray) -> FloatArray:
        """Values at query points ``q`` shaped ``(n, d)``; returns ``(n, m)``."""
        if q.shape[0] == 0:
            return np.zeros((0, self._m))
        clamped = np.clip(q, self._lo, self._hi)
        out: FloatArray = np.array(self._f(clamped.T), dtype=np.float64)
        res: FloatArray = out.reshape(self._m, q.shape[0]).T.copy()
        return res

    def symbolic(self, q: list[Any]) -> Any:
        """Values at the symbolic coordinates ``q = [q_1, ..., q_d]``; returns ``(m, 1)``."""
        clamped = [ca.fmin(ca.fmax(qi, lo), hi)
                   for qi, lo, hi in zip(q, self._lo.tolist(), self._hi.tolist())]
        return self._f(ca.vertcat(*clamped))
