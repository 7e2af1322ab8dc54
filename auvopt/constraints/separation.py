"""Keep clear of a node: a moving vehicle, a ship, a fixed structure.

The vehicle at ``p`` [m] and a node at ``n(t)`` [m] (a point, another plan, a function of
time: :class:`~auvopt.constraints.node.NodeConstraint`) keep ``|p - n(t)| >= D``. A
team's members keep this of each other (:func:`auvopt.plan_team`).
"""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.constraints.node import FloatArray, NodeConstraint
from auvopt.errors import InvalidInput
from auvopt.waypoint import finite_number

__all__ = ["REPAIR_FACTOR", "Separation"]

#: a guess node too close is pushed out to this multiple of the distance
#: (:meth:`Separation.repair`): outside, so that the repairs of several can meet
REPAIR_FACTOR = 1.1


class Separation(NodeConstraint):
    """Keep at least ``min_distance`` from a node: ``|p - n(t)| >= D`` [m].

    The planner enforces the dimensionless, smooth ::

        g(p, t) = |p - n(t)|^2 / D^2 - 1   (>= 0 iff clear)

    the verifier the exact clearance ``c(p, t) = |p - n(t)| - D`` [m]. Like a no-go zone
    it is non-convex: the planner finds a local optimum that passes the node on one side.

    Parameters
    ----------
    node : (x, y, z), Trajectory or callable
        Where the node is; as for :class:`~auvopt.constraints.AcousticRange` (a
        :class:`~auvopt.Trajectory` holds its first position before its start and its
        last after its end).
    min_distance : float
        ``D > 0`` [m].
    during : (t0, t1) or None
        Only in this window of mission time [s]; always when None.
    name : str
        Label in violations and plots.

    Attributes
    ----------
    tolerance : float
        ``1e-6 max(1, D)`` [m].
    """

    def __init__(self, node: object, min_distance: float,
                 during: tuple[float, float] | None = None, name: str = "separation") -> None:
        super().__init__(node, during, name)
        d = finite_number("min_distance", min_distance)
        if d <= 0.0:
            raise InvalidInput(f"min_distance must be > 0 m, got {d:g}")
        self._min_distance = d
        self.tolerance = 1e-6 * max(1.0, d)

    @property
    def min_distance(self) -> float:
        """``D`` [m]."""
        return self._min_distance

    def symbolic(self, p: ca.SX, t: ca.SX) -> ca.SX:
        """``|p - n(t)|^2 / D^2 - 1`` (dimensionless); 1 outside the window."""
        node = self._symbolic_node(t)
        d2: ca.SX = ca.sumsqr(ca.vertcat(*[p[i] - node[i] for i in range(3)]))
        return self._windowed(t, d2 / self._min_distance**2 - 1.0)

    def clearance(self, p: FloatArray, t: FloatArray) -> FloatArray:
        """``|p - n(t)| - D`` [m], shape ``(n,)``; ``+inf`` outside the window."""
        d = self._distance(p, t)
        out: FloatArray = np.where(self._outside(t, d.size), math.inf, d - self._min_distance)
        return out

    def repair(self, points: FloatArray, times: FloatArray
               ) -> tuple[FloatArray, NDArray[np.bool_]]:
        """The guess's nodes inside the window and closer than ``D`` pushed straight away
        from the node to ``REPAIR_FACTOR`` (1.1) ``D`` (sideways, horizontally, when they sit
        on it); active: the nodes inside the window."""
        pts = np.array(points, dtype=np.float64).reshape(-1, 3)
        active = ~self._outside(times, len(pts))
        node = self.node_position(times)
        away = pts - node
        d = np.linalg.norm(away, axis=1)
        on = d < 1e-9 * max(1.0, self._min_distance)
        away[on] = [0.0, 1.0, 0.0]
        d[on] = 1.0
        near = active & (d < self._min_distance)
        out = np.where(near[:, None], node + away * (REPAIR_FACTOR * self._min_distance
                                                     / d)[:, None], pts)
        return out, active

    def outline(self) -> list[FloatArray]:
        """A fixed node: the circle of radius ``D`` about its ``(x, y)``; a trajectory node:
        its x-y track; a callable node: none."""
        return self._node_outline(self._min_distance)

    def _content_key(self, point: tuple[float, float, float]) -> tuple[Any, ...]:
        """The class name, the point, ``D`` and the window."""
        return ("Separation", point, self._min_distance, self.during)
