"""Seabed depth ``h(x, y)`` [m, positive down]: numpy (``depth``) and CasADi (``symbolic``).

A vehicle at depth ``z`` is above the seabed when ``z <= h(x, y)``. Both evaluations
implement the same formula.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from auvopt.constraints.base import Constraint
from auvopt.environment._base import Keyed, check_symbol
from auvopt.environment._bspline import GridSpline
from auvopt.environment._checks import (
    FloatArray,
    as_axis,
    as_grid,
    as_points,
    digest,
    finite,
    nonnegative,
    positive,
)
from auvopt.errors import InvalidInput

__all__ = ["FlatSeabed", "GriddedSeabed", "Seabed", "SeabedClearance", "Seamount"]


class Seabed(Keyed):
    """Seabed depth ``h(x, y)`` [m], positive down."""

    def depth(self, xy: ArrayLike) -> FloatArray:
        """Seabed depth below horizontal positions.

        Parameters
        ----------
        xy : array_like, shape (n, 2)
            Horizontal positions ``(x, y)`` [m].

        Returns
        -------
        ndarray, shape (n,)
            ``h(x, y)`` [m], positive down.
        """
        return self._depth(as_points(xy, 2, "xy"))

    def symbolic(self, x: Any, y: Any) -> Any:
        """``h(x, y)`` as a CasADi expression of scalar symbols ``x, y`` [m]."""
        check_symbol("x", x, 1)
        check_symbol("y", y, 1)
        return self._symbolic(x, y)

    @property
    def shallowest(self) -> float | None:
        """The least depth [m] of the seabed anywhere (negative: land above the surface),
        or None when the class cannot say (a user's seabed; the default)."""
        return None

    @abstractmethod
    def _depth(self, xy: FloatArray) -> FloatArray:
        """Depth at validated positions ``(n, 2)``."""

    @abstractmethod
    def _symbolic(self, x: Any, y: Any) -> Any:
        """Depth at validated scalar symbols."""


@dataclass(frozen=True, eq=False, init=False)
class FlatSeabed(Seabed):
    """Flat seabed at constant depth ``h(x, y) = depth`` [m].

    Parameters
    ----------
    depth : float
        Water depth ``> 0`` [m]; stored as ``water_depth`` (``depth`` is the method
        :meth:`~auvopt.environment.Seabed.depth`).
    """

    water_depth: float

    def __init__(self, depth: float) -> None:
        object.__setattr__(self, "water_depth", positive("FlatSeabed.depth", depth))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("FlatSeabed", self.water_depth)

    @property
    def shallowest(self) -> float:
        return self.water_depth

    def _depth(self, xy: FloatArray) -> FloatArray:
        return np.full(xy.shape[0], self.water_depth)

    def _symbolic(self, x: Any, y: Any) -> Any:
        return 0 * x + self.water_depth


@dataclass(frozen=True, eq=False, init=False)
class Seamount(Seabed):
    """Gaussian seamount on a flat seabed.

    ``h(x, y) = depth - height * exp(-((x - x0)^2 + (y - y0)^2) / radius^2)`` [m]: the
    summit at ``(x0, y0)`` has depth ``depth - height`` (negative: an island breaking the
    surface); at distance ``radius`` the seamount is ``1/e`` of its height.

    Parameters
    ----------
    depth : float
        Far-field water depth ``> 0`` [m]; stored as ``water_depth``.
    height : float
        Height of the summit above the far-field seabed ``>= 0`` [m].
    x0, y0 : float
        Summit position [m].
    radius : float
        e-folding radius ``> 0`` [m].
    """

    water_depth: float
    height: float
    x0: float
    y0: float
    radius: float

    def __init__(self, depth: float, height: float, x0: float, y0: float,
                 radius: float) -> None:
        object.__setattr__(self, "water_depth", positive("Seamount.depth", depth))
        object.__setattr__(self, "height", nonnegative("Seamount.height", height))
        object.__setattr__(self, "x0", finite("Seamount.x0", x0))
        object.__setattr__(self, "y0", finite("Seamount.y0", y0))
        object.__setattr__(self, "radius", positive("Seamount.radius", radius))

    @property
    def shallowest(self) -> float:
        """The summit's depth ``depth - height`` [m] (or the far field, for a negative
        height: a basin)."""
        return min(self.water_depth, self.water_depth - self.height)

    @property
    def key(self) -> tuple[Any, ...]:
        return ("Seamount", self.water_depth, self.height, self.x0, self.y0, self.radius)

    def _depth(self, xy: FloatArray) -> FloatArray:
        r2 = (xy[:, 0] - self.x0) ** 2 + (xy[:, 1] - self.y0) ** 2
        out: FloatArray = self.water_depth - self.height * np.exp(-r2 / self.radius**2)
        return out

    def _symbolic(self, x: Any, y: Any) -> Any:
        r2 = (x - self.x0) ** 2 + (y - self.y0) ** 2
        return self.water_depth - self.height * ca.exp(-r2 / self.radius**2)


@dataclass(frozen=True, eq=False, init=False)
class GriddedSeabed(Seabed):
    """Seabed depth sampled on a rectilinear grid, interpolated by a tensor-product B-spline.

    Each axis uses degree ``min(3, n - 1)``; the spline interpolates the samples at the
    nodes. Outside the grid box ``(x, y)`` is clamped to the box (the boundary depths are
    extended). Numeric and symbolic values come from the same CasADi interpolant.

    Parameters
    ----------
    x, y : array_like, shapes (nx,), (ny,)
        Strictly increasing axes [m], each ``>= 2`` points.
    depth : array_like, shape (nx, ny)
        Seabed depth [m], positive down; stored as ``depths``.
    """

    x: FloatArray
    y: FloatArray
    depths: FloatArray
    _spline: GridSpline = field(init=False, repr=False, compare=False)

    def __init__(self, x: ArrayLike, y: ArrayLike, depth: ArrayLike) -> None:
        xs, ys = as_axis("GriddedSeabed.x", x), as_axis("GriddedSeabed.y", y)
        h = as_grid("GriddedSeabed.depth", depth, (xs.size, ys.size))
        object.__setattr__(self, "x", xs)
        object.__setattr__(self, "y", ys)
        object.__setattr__(self, "depths", h)
        object.__setattr__(self, "_spline", GridSpline("gridded_seabed", (xs, ys), (h,)))

    @property
    def shallowest(self) -> float:
        """The least depth of the grid's nodes [m] (the spline between them may dip a
        little further)."""
        return float(np.min(self.depths))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("GriddedSeabed", digest(self.x, self.y, self.depths))

    def _depth(self, xy: FloatArray) -> FloatArray:
        out: FloatArray = self._spline.numeric(xy)[:, 0].copy()
        return out

    def _symbolic(self, x: Any, y: Any) -> Any:
        return self._spline.symbolic([x, y])


@dataclass(frozen=True, eq=False)
class SeabedClearance(Keyed, Constraint):
    """Keep ``min_altitude`` above the seabed: ``g(p) = h(x, y) - min_altitude - z >= 0``
    [m] (``z`` depth, positive down), a :class:`~auvopt.constraints.Constraint`.

    An :class:`~auvopt.Environment` with a seabed holds one (its
    :attr:`~auvopt.Environment.clearances`): the planner enforces it at the chord samples
    like any constraint; the verifier's own ``seabed`` check tests the same inequality at
    its dense samples (``docs/environment.md``). It does not depend on the time.

    Parameters
    ----------
    seabed : Seabed
        The depth ``h(x, y)`` [m].
    min_altitude : float
        Height to keep above it, ``>= 0`` [m].
    """

    seabed: Seabed
    min_altitude: float = 0.0
    name: str = "seabed"

    def __post_init__(self) -> None:
        if not isinstance(self.seabed, Seabed):
            raise InvalidInput(f"SeabedClearance.seabed must be a Seabed, got {self.seabed!r}")
        object.__setattr__(self, "min_altitude",
                           nonnegative("SeabedClearance.min_altitude", self.min_altitude))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("SeabedClearance", self.seabed.key, self.min_altitude)

    def symbolic(self, p: Any, t: Any) -> Any:
        """``(h(x, y) - min_altitude) - z`` of a ``(3, 1)`` position [m]."""
        check_symbol("p", p, 3)
        return (self.seabed.symbolic(p[0], p[1]) - self.min_altitude) - p[2]

    def rows(self, p: Any, t: Any) -> tuple[Any, float, float]:
        """``z - (h(x, y) - min_altitude) <= 0``: the same row with the sign the planner's
        seabed benchmarks were measured with (a flipped sign changes IPOPT's rounding,
        and on a hard seamount mission its iteration count)."""
        check_symbol("p", p, 3)
        return p[2] - (self.seabed.symbolic(p[0], p[1]) - self.min_altitude), -math.inf, 0.0

    def clearance(self, p: ArrayLike, t: ArrayLike | None = None) -> FloatArray:
        """``h(x, y) - min_altitude - z`` [m] at points ``(n, 3)`` (any times)."""
        q = as_points(p, 3)
        out: FloatArray = self.seabed.depth(q[:, :2]) - self.min_altitude - q[:, 2]
        return out
