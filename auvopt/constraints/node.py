"""A constraint relative to a node: a fixed point, another plan, or a function of time.

:class:`NodeConstraint` holds what :class:`~auvopt.constraints.AcousticRange`,
:class:`~auvopt.constraints.AcousticLink` and :class:`~auvopt.constraints.Separation`
share: the node ``n(t)`` [m] (``docs/constraints.md`` §3), its position in numpy (for the
verifier) and CasADi (for the planner), an optional window of mission time, and the
distance ``|p - n(t)|``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.constraints.base import Constraint, circle
from auvopt.errors import InvalidInput
from auvopt.trajectory import Trajectory
from auvopt.waypoint import finite_number

__all__ = ["NodeConstraint"]

FloatArray = NDArray[np.float64]

#: ``node`` as a callable of the mission time: ``t -> (x, y, z)`` [m]
NodeFunction = Callable[[Any], Any]


def _window(during: object) -> tuple[float, float] | None:
    """``during`` as ``(t0, t1)`` [s] with ``t0 <= t1``, or None."""
    if during is None:
        return None
    if isinstance(during, np.ndarray):
        during = during.tolist()
    if not isinstance(during, Sequence) or isinstance(during, str) or len(during) != 2:
        raise InvalidInput(f"during must be None or a window (t0, t1) [s], got {during!r}")
    t0 = finite_number("during[0]", during[0])
    t1 = finite_number("during[1]", during[1])
    if t0 > t1:
        raise InvalidInput(f"during=({t0:g}, {t1:g}): t0 must be <= t1 [s]")
    return (t0, t1)


def _point(node: object) -> tuple[float, float, float]:
    """``node`` as a point ``(x, y, z)`` [m]; InvalidInput naming the accepted forms."""
    forms = "a point (x, y, z) [m], an auvopt.Trajectory or a callable t -> (x, y, z)"
    if isinstance(node, np.ndarray):
        node = node.tolist()
    if not isinstance(node, Sequence) or isinstance(node, str) or len(node) != 3:
        raise InvalidInput(f"node must be {forms}, got {node!r}")
    x, y, z = (finite_number(f"node[{i}]", v) for i, v in enumerate(node))
    return (x, y, z)


def _track(traj: Trajectory) -> tuple[FloatArray, FloatArray]:
    """The knot times (strictly increasing) and positions of a node trajectory.

    A zero-duration segment (an attitude change in place) is dropped; a position jump at
    one instant is refused, since a piecewise-linear track cannot hold it.
    """
    times, points = traj.times, traj.points
    keep = np.ones(len(times), dtype=bool)
    for i in range(1, len(times)):
        if times[i] == times[i - 1]:
            jump = float(np.max(np.abs(points[i] - points[i - 1])))
            if jump > 1e-9 * max(1.0, float(np.max(np.abs(points)))):
                raise InvalidInput(f"node trajectory jumps {jump:g} m at t={times[i]:g} s: "
                                   f"a node must move continuously")
            keep[i - 1] = False  # the later of two equal knots stays
    return times[keep], points[keep]


def _coordinates(value: Any, n: int) -> FloatArray:
    """A callable node's numpy result as points ``(n, 3)`` [m].

    A sequence of three (scalars or ``(n,)`` arrays) or an array ``(3, n)`` is read as
    ``(x, y, z)`` (coordinates first, as ``np.array([x, y, z])``), so is ``(3, 3)``; an
    array ``(n, 3)`` as one point per row; a ``(3,)`` array as one fixed point.
    """
    if isinstance(value, (tuple, list)) and len(value) == 3:
        cols = [np.broadcast_to(np.asarray(c, dtype=np.float64), (n,)) for c in value]
        return np.stack(cols, axis=1)
    a = np.asarray(value, dtype=np.float64)
    if a.shape == (3,):
        return np.broadcast_to(a, (n, 3)).copy()
    if a.shape == (3, n):
        return a.T.copy()
    if a.shape == (n, 3):
        return a.copy()
    raise InvalidInput(f"node(t) for {n} times must return (x, y, z) or an array of shape "
                       f"(3, {n}) or ({n}, 3), got shape {a.shape}")


def _symbolic_coordinates(value: Any) -> list[Any]:
    """A callable node's CasADi result as the three coordinates ``x, y, z``."""
    if isinstance(value, (ca.SX, ca.MX, ca.DM)):
        if value.numel() != 3:
            raise InvalidInput(f"node(t) must return 3 coordinates, got a CasADi value of "
                               f"shape {value.shape}")
        return [value[i] for i in range(3)]
    if isinstance(value, np.ndarray):
        value = value.ravel().tolist()
    if not isinstance(value, (tuple, list)) or len(value) != 3:
        raise InvalidInput(f"node(t) must return (x, y, z), got {value!r}")
    return list(value)


class NodeConstraint(Constraint):
    """Base of a constraint on the distance ``r = |p - n(t)|`` [m] to a node.

    Parameters
    ----------
    node : (x, y, z), Trajectory or callable
        Where the node is [m]: a fixed point; an :class:`~auvopt.Trajectory` (piecewise
        linear between its waypoints, at its first position before its start and at its
        last after its end); or a function ``t -> (x, y, z)`` of the mission time [s]
        that works on numpy arrays (for the verifier) and on a CasADi scalar (for the
        planner). With numpy it returns three scalars or arrays, or an array ``(3, n)``
        or ``(n, 3)``.
    during : (t0, t1) or None
        Only in this window of mission time [s], ends included (``t0 <= t1``); always
        when None (its ends are the ``breakpoints``).
    name : str
        Label in violations and plots.
    """

    def __init__(self, node: object, during: tuple[float, float] | None, name: str) -> None:
        if not isinstance(name, str):
            raise InvalidInput(f"{type(self).__name__}.name must be a str, got {name!r}")
        self.name = name
        self.during = _window(during)
        self.breakpoints = self.during if self.during is not None else ()
        self.node = node
        self._point: tuple[float, float, float] | None = None
        self._function: NodeFunction | None = None
        if isinstance(node, Trajectory):
            self._knots, self._knot_points = _track(node)
        elif callable(node):
            self._function = node
            self._knots, self._knot_points = np.zeros(0), np.zeros((0, 3))
        else:
            self._point = _point(node)
            self._knots, self._knot_points = np.zeros(1), np.array([self._point])

    def node_position(self, t: ArrayLike) -> FloatArray:
        """The node's position at mission times ``t`` [s] (scalar or ``(n,)``), numpy.

        Returns
        -------
        ndarray, shape (n, 3)
            ``x, y, z`` [m].
        """
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64)).ravel()
        if self._function is not None:
            return _coordinates(self._function(tt), tt.size)
        # np.interp holds the end values outside the knots (one knot: a fixed point)
        cols = [np.interp(tt, self._knots, self._knot_points[:, j]) for j in range(3)]
        return np.stack(cols, axis=1)

    def _symbolic_node(self, t: ca.SX) -> list[Any]:
        """The node's coordinates as CasADi expressions of the time ``t`` [s]."""
        if self._function is not None:
            return _symbolic_coordinates(self._function(t))
        knots, pts = self._knots, self._knot_points
        if len(knots) == 1:
            return [float(v) for v in pts[0]]
        # pw_lin extrapolates linearly: clamp to the span to hold the end positions
        tc = ca.fmin(ca.fmax(t, float(knots[0])), float(knots[-1]))
        tval = ca.DM(knots)
        return [ca.pw_lin(tc, tval, ca.DM(pts[:, j])) for j in range(3)]

    def _windowed(self, t: ca.SX, expr: ca.SX) -> ca.SX:
        """``expr`` inside the window, 1 outside it."""
        if self.during is None:
            return expr
        t0, t1 = self.during
        inside = ca.logic_and(t >= t0, t <= t1)
        out: ca.SX = ca.if_else(inside, expr, 1.0)
        return out

    def _distance(self, p: FloatArray, t: FloatArray) -> FloatArray:
        """``|p - n(t)|`` [m] at points ``(n, 3)`` and times ``(n,)``."""
        pts = np.asarray(p, dtype=np.float64).reshape(-1, 3)
        tt = np.broadcast_to(np.asarray(t, dtype=np.float64), (pts.shape[0],))
        out: FloatArray = np.linalg.norm(pts - self.node_position(tt), axis=1)
        return out

    def _outside(self, t: ArrayLike, n: int) -> NDArray[np.bool_]:
        """True at the times outside the window."""
        if self.during is None:
            return np.zeros(n, dtype=bool)
        tt = np.broadcast_to(np.asarray(t, dtype=np.float64), (n,))
        out: NDArray[np.bool_] = (tt < self.during[0]) | (tt > self.during[1])
        return out

    def _node_outline(self, radius: float) -> list[FloatArray]:
        """A fixed node: the circle of ``radius`` about its ``(x, y)``; a trajectory node:
        its x-y track; a callable node: none."""
        if self._point is not None:
            return [circle(self._point[0], self._point[1], radius)]
        if self._function is None:
            return [self._knot_points[:, :2].copy()]
        return []

    @property
    def key(self) -> tuple[Any, ...]:
        """A fixed node: its content key (``_content_key``); else the object itself."""
        if self._point is None:
            return super().key
        return self._content_key(self._point)

    def _content_key(self, point: tuple[float, float, float]) -> tuple[Any, ...]:
        """The content key of a fixed node at ``point`` (a subclass states its own)."""
        return (type(self).__name__, point, self.during)
