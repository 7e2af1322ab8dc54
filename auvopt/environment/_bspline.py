"""Clamped tensor-product B-splines through gridded data (one CasADi B-spline Function).

Numeric and symbolic evaluation go through the SAME ``casadi.Function.bspline`` object,
so a planner (symbolic) and a verifier (numeric) see identical values.

The spline is the one ``casadi.interpolant(..., "bspline", ...)`` builds (not-a-knot
knots, interpolating the samples), but its coefficients are computed here by one small
collocation solve per axis (the tensor-product system separates): CasADi solves the
full Kronecker system, which takes minutes for a 4-D ``(x, y, z, t)`` grid of 2e4 nodes.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from auvopt.environment._checks import FloatArray

__all__ = ["GridSpline", "not_a_knot"]


def not_a_knot(axis: FloatArray) -> tuple[list[float], int]:
    """Knot vector and degree ``p = min(3, n - 1)`` of the not-a-knot spline on ``axis``.

    ``p + 1`` knots at each end; for ``p = 3`` the interior knots are
    ``axis[2], ..., axis[n - 3]`` (the second and second-last nodes are not knots), so the
    ``n + p + 1`` knots carry ``n`` coefficients, one per node.
    """
    p = min(3, axis.size - 1)
    inner = axis[2:-2].tolist() if p == 3 else []
    return [float(axis[0])] * (p + 1) + inner + [float(axis[-1])] * (p + 1), p


def _collocation(axis: FloatArray) -> FloatArray:
    """``A[i, k] = B_k(axis[i])``: the 1-D B-spline basis at the nodes, ``(n, n)``."""
    knots, p = not_a_knot(axis)
    n = axis.size
    basis = ca.Function.bspline("basis", [knots], np.eye(n).ravel().tolist(), [p], n)
    out: FloatArray = np.array(basis(ca.DM(axis).T), dtype=np.float64).reshape(n, n).T
    return out


def _coefficients(axes: tuple[FloatArray, ...], values: tuple[FloatArray, ...]) -> FloatArray:
    """Coefficients ``C`` with ``sum_k C[k] prod_i B_ki(a_i) = values`` at every node.

    Solved axis by axis: ``C = V x_1 A_1^-1 x_2 ... x_d A_d^-1`` (mode products).
    Returns shape ``(n_1, ..., n_d, m)``.
    """
    c: FloatArray = np.stack(values, axis=-1)
    for i, axis in enumerate(axes):
        front = np.moveaxis(c, i, 0)
        solved = np.asarray(np.linalg.solve(_collocation(axis), front.reshape(axis.size, -1)),
                            dtype=np.float64)
        c = np.moveaxis(solved.reshape(front.shape), 0, i)
    return c


class GridSpline:
    """Tensor-product B-spline interpolant with coordinates clamped to the grid box.

    Each axis uses degree ``min(3, n - 1)`` for its ``n >= 2`` points (cubic once the axis
    has 4 points, not-a-knot ends); the spline interpolates the data at the grid nodes
    and reproduces polynomials of degree ``<= 3`` per axis exactly. A query coordinate
    ``q_i`` is first clamped to ``[axis_i[0], axis_i[-1]]``, so outside the box the field
    takes the value at the nearest point of the box.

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
        coeffs = np.moveaxis(_coefficients(axes, values), -1, 0).ravel(order="F")
        knots, degrees = zip(*(not_a_knot(a) for a in axes))
        # never_inline: SX graphs (the NLP) call it through a call node
        self._f = ca.Function.bspline(name, list(knots), coeffs.tolist(), list(degrees),
                                      len(values), {"never_inline": True})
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
