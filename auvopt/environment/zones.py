"""No-go zones: vertical cylinders and spheres the vehicle must stay out of.

Each zone has an exact signed clearance ``c(p)`` [m] (``c >= 0`` allowed, ``c < 0``
inside the zone grown by its safety margin) for checking, and a smooth constraint
``g(p)`` for the NLP with ``g(p) >= 0  =>  c(p) >= 0`` (conservative, never optimistic).
Coordinates ``(x, y, z)`` [m] with ``z`` depth, positive down.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.constraints.base import Constraint, circle
from auvopt.environment._base import Keyed, check_symbol
from auvopt.environment._checks import (
    FloatArray,
    as_points,
    finite,
    nonnegative,
    optional_finite,
    positive,
)
from auvopt.errors import InvalidInput

__all__ = ["Cylinder", "Sphere", "Zone"]


def _name(cls: str, value: object) -> str:
    if not isinstance(value, str):
        raise InvalidInput(f"{cls}.name must be a str, got {value!r}")
    return value


class Zone(Keyed, Constraint):
    """A no-go zone: a solid of outer radius ``radius + margin`` about a centre.

    A zone is a :class:`~auvopt.constraints.Constraint` like any other (its
    :meth:`symbolic` is the smooth ``g``, its :meth:`clearance` the exact ``c``, its
    :meth:`outline` the horizontal circle of the outer radius): in
    ``Environment.zones`` it also gets the detour guesses of ``docs/environment.md`` and
    its violations are named ``no_go_zone``; in ``constraints=[...]`` it is checked by its
    :attr:`label`. A subclass gives ``x``, ``y``, ``radius``, ``margin``, ``name``,
    ``key``, ``_clearance`` and ``_symbolic``.
    """

    x: float
    y: float
    radius: float
    margin: float
    name: str

    @property
    def center_xy(self) -> tuple[float, float]:
        """Horizontal centre ``(x, y)`` [m]."""
        return (self.x, self.y)

    @property
    def outer_radius(self) -> float:
        """``R + m``: radius grown by the safety margin [m]."""
        return self.radius + self.margin

    @property
    def label(self) -> str:
        """The zone's name, or a description when it has none (for messages)."""
        return self.name or f"{type(self).__name__} at ({self.x:g}, {self.y:g})"

    def clearance(self, points: ArrayLike, t: ArrayLike | None = None) -> FloatArray:
        """Exact signed clearance beyond the margin [m] at ``points`` of shape ``(n, 3)``
        (any times ``t``: a zone does not move).

        Returns an ``(n,)`` array: 0 on the grown boundary, negative inside, positive
        outside (see the subclass for the formula).
        """
        return self._clearance(as_points(points, 3))

    def symbolic(self, p: Any, t: Any) -> Any:
        """:meth:`symbolic_clearance` of the point ``p`` (the time ``t`` is unused)."""
        return self.symbolic_clearance(p)

    def outline(self) -> list[FloatArray]:
        """The horizontal circle of radius ``radius + margin`` about ``(x, y)``
        (``auvopt.constraints.base.circle``)."""
        return [circle(self.x, self.y, self.outer_radius)]

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """``clearance(points) < 0``: points inside the zone grown by its margin."""
        out: NDArray[np.bool_] = self.clearance(points) < 0.0
        return out

    def symbolic_clearance(self, p: Any) -> Any:
        """Smooth CasADi constraint ``g(p)`` of a ``(3, 1)`` position [m].

        ``g >= 0`` implies ``clearance >= 0`` (see the subclass for the formula).
        """
        check_symbol("p", p, 3)
        return self._symbolic(p)

    @abstractmethod
    def _clearance(self, p: FloatArray) -> FloatArray:
        """Clearance at validated points ``(n, 3)``."""

    @abstractmethod
    def _symbolic(self, p: Any) -> Any:
        """Smooth constraint at a validated ``(3, 1)`` symbol."""


@dataclass(frozen=True, eq=False)
class Sphere(Zone):
    """Sphere of radius ``R`` about ``(x, y, z)`` grown by the margin ``m``.

    Clearance ``c(p) = |p - centre| - (R + m)`` [m]; smooth constraint
    ``g(p) = |p - centre|^2 - (R + m)^2`` [m^2], which has the sign of ``c``.

    Parameters
    ----------
    x, y, z : float
        Centre [m] (``z`` depth, positive down).
    radius : float
        ``R > 0`` [m].
    margin : float
        Safety margin ``m >= 0`` [m]; 0 by default.
    name : str
        Label used in messages.
    """

    x: float
    y: float
    z: float
    radius: float
    margin: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        for f in ("x", "y", "z"):
            object.__setattr__(self, f, finite(f"Sphere.{f}", getattr(self, f)))
        object.__setattr__(self, "radius", positive("Sphere.radius", self.radius))
        object.__setattr__(self, "margin", nonnegative("Sphere.margin", self.margin))
        object.__setattr__(self, "name", _name("Sphere", self.name))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("Sphere", self.x, self.y, self.z, self.radius, self.margin, self.name)

    def _clearance(self, p: FloatArray) -> FloatArray:
        d = p - np.array([self.x, self.y, self.z])
        out: FloatArray = np.sqrt(np.sum(d * d, axis=1)) - self.outer_radius
        return out

    def _symbolic(self, p: Any) -> Any:
        d2 = (p[0] - self.x) ** 2 + (p[1] - self.y) ** 2 + (p[2] - self.z) ** 2
        return d2 - self.outer_radius**2


@dataclass(frozen=True, eq=False)
class Cylinder(Zone):
    """Vertical cylinder of radius ``R`` about ``(x, y)``, optionally depth-limited.

    With ``r_h`` the horizontal distance to the axis, ``R' = R + m`` and ``m`` the margin,
    the exact clearance [m] is

    * unbounded in depth: ``c = r_h - R'``;
    * with caps: ``c = max(r_h - R', (z_min - m) - z, z - (z_max + m))``, only the
      bounded sides entering (negative of the distance to the nearest face inside,
      the largest per-axis gap outside).

    The smooth constraint is ``g = r_h^2 - R'^2`` [m^2] when unbounded, else the
    conservative log-sum-exp of the dimensionless terms
    ``a_1 = (r_h^2 - R'^2)/R'^2``, ``a_2 = ((z_min - m) - z)/R'``, ``a_3 = (z - (z_max + m))/R'``::

        g = LSE_k(a) - log(n)/k,   LSE_k(a) = max(a) + log(sum_i exp(k (a_i - max(a))))/k

    for the ``n`` terms present. Since ``max(a) <= LSE_k(a) <= max(a) + log(n)/k``,
    ``g <= max(a)``, so ``g >= 0`` implies some ``a_i >= 0``, i.e. ``c >= 0``; ``g``
    gives up at most ``log(n)/k`` (dimensionless) of clearance, e.g. ``0.055 R'`` above a
    cap or ``0.027 R'`` radially for ``n = 3, k = 20``.

    Parameters
    ----------
    x, y : float
        Axis position [m].
    radius : float
        ``R > 0`` [m].
    z_min, z_max : float or None
        Top and bottom depths [m] (positive down, ``z_min <= z_max``); None: unbounded.
    margin : float
        Safety margin ``m >= 0`` [m] around every side; 0 by default.
    name : str
        Label used in messages.
    sharpness : float
        ``k > 0`` of the log-sum-exp; 20 by default.
    """

    x: float
    y: float
    radius: float
    z_min: float | None = None
    z_max: float | None = None
    margin: float = 0.0
    name: str = ""
    sharpness: float = 20.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", finite("Cylinder.x", self.x))
        object.__setattr__(self, "y", finite("Cylinder.y", self.y))
        object.__setattr__(self, "radius", positive("Cylinder.radius", self.radius))
        object.__setattr__(self, "z_min", optional_finite("Cylinder.z_min", self.z_min))
        object.__setattr__(self, "z_max", optional_finite("Cylinder.z_max", self.z_max))
        if self.z_min is not None and self.z_max is not None and self.z_min > self.z_max:
            raise InvalidInput(f"Cylinder.z_min={self.z_min:g} must be <= "
                               f"z_max={self.z_max:g} (depths, positive down)")
        object.__setattr__(self, "margin", nonnegative("Cylinder.margin", self.margin))
        object.__setattr__(self, "name", _name("Cylinder", self.name))
        object.__setattr__(self, "sharpness", positive("Cylinder.sharpness", self.sharpness))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("Cylinder", self.x, self.y, self.radius, self.z_min, self.z_max, self.margin,
                self.name, self.sharpness)

    @property
    def bounded(self) -> bool:
        """True when a cap limits the cylinder in depth."""
        return self.z_min is not None or self.z_max is not None

    def _clearance(self, p: FloatArray) -> FloatArray:
        c: FloatArray = np.hypot(p[:, 0] - self.x, p[:, 1] - self.y) - self.outer_radius
        if self.z_min is not None:
            c = np.maximum(c, (self.z_min - self.margin) - p[:, 2])
        if self.z_max is not None:
            c = np.maximum(c, p[:, 2] - (self.z_max + self.margin))
        return c

    def _symbolic(self, p: Any) -> Any:
        r2 = (p[0] - self.x) ** 2 + (p[1] - self.y) ** 2
        big_r = self.outer_radius
        if not self.bounded:
            return r2 - big_r**2
        terms = [(r2 - big_r**2) / big_r**2]
        if self.z_min is not None:
            terms.append(((self.z_min - self.margin) - p[2]) / big_r)
        if self.z_max is not None:
            terms.append((p[2] - (self.z_max + self.margin)) / big_r)
        return _soft_max(terms, self.sharpness) - math.log(len(terms)) / self.sharpness


def _soft_max(terms: list[Any], k: float) -> Any:
    """Overflow-free ``LSE_k(a) = max(a) + log(sum exp(k (a_i - max(a))))/k``."""
    top = terms[0]
    for a in terms[1:]:
        top = ca.fmax(top, a)
    total = sum((ca.exp(k * (a - top)) for a in terms[1:]), ca.exp(k * (terms[0] - top)))
    return top + ca.log(total) / k
