"""Ocean current fields ``c(p, t)`` [m/s] in numpy (:meth:`velocity`) and CasADi (:meth:`symbolic`).

Coordinates: ``x, y`` horizontal [m], ``z`` depth [m] positive down (``z = 0`` is the
surface), ``t`` mission time [s]; a current is the water velocity ``(c_x, c_y, c_z)``
over the ground [m/s] (``c_z > 0`` is downwelling). Both evaluations implement the same
formula, so planner and verifier agree to rounding.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from auvopt.environment._base import Keyed, check_symbol
from auvopt.environment._bspline import GridSpline
from auvopt.environment._checks import (
    FloatArray,
    as_axis,
    as_grid,
    as_points,
    as_times,
    digest,
    finite,
    nonnegative,
    positive,
)
from auvopt.errors import InvalidInput

__all__ = [
    "CurrentField",
    "DepthProfileCurrent",
    "DoubleGyre",
    "GriddedCurrent",
    "RankineVortex",
    "ShearCurrent",
    "UniformCurrent",
]


class CurrentField(Keyed):
    """A water velocity field ``c(x, y, z, t)`` [m/s]."""

    @property
    def time_dependent(self) -> bool:
        """True when ``c`` depends on ``t``."""
        return False

    @property
    def is_uniform(self) -> bool:
        """True only for :class:`UniformCurrent` (same velocity everywhere, always)."""
        return False

    def velocity(self, points: ArrayLike, t: ArrayLike = 0.0) -> FloatArray:
        """Current at ``points`` and times ``t``.

        Parameters
        ----------
        points : array_like, shape (n, 3)
            Positions ``(x, y, z)`` [m], ``z`` depth positive down.
        t : float or array_like, shape (n,)
            Mission time(s) [s]; ignored unless :attr:`time_dependent`.

        Returns
        -------
        ndarray, shape (n, 3)
            ``(c_x, c_y, c_z)`` [m/s].
        """
        p = as_points(points, 3)
        return self._velocity(p, as_times(t, p.shape[0]))

    def symbolic(self, p: Any, t: Any) -> Any:
        """The same current as a CasADi expression, differentiable in ``p`` and ``t``.

        Parameters
        ----------
        p : casadi.SX or casadi.MX, shape (3, 1)
            Position ``(x, y, z)`` [m].
        t : casadi.SX or casadi.MX, scalar
            Mission time [s].

        Returns
        -------
        casadi.SX or casadi.MX, shape (3, 1)
            ``(c_x, c_y, c_z)`` [m/s].
        """
        check_symbol("p", p, 3)
        check_symbol("t", t, 1)
        return self._symbolic(p, t)

    @abstractmethod
    def _velocity(self, p: FloatArray, t: FloatArray) -> FloatArray:
        """Current at validated points ``(n, 3)`` and times ``(n,)``."""

    @abstractmethod
    def _symbolic(self, p: Any, t: Any) -> Any:
        """Current at a validated symbolic position ``(3, 1)`` and time."""


def _column(p: Any, cx: Any, cy: Any, cz: Any) -> Any:
    """``(cx, cy, cz)`` as a column of the symbol type of ``p`` (constants promoted)."""
    zero = 0 * p[0]
    return ca.vertcat(zero + cx, zero + cy, zero + cz)


@dataclass(frozen=True, eq=False)
class UniformCurrent(CurrentField):
    """Constant current ``c = (u, v, w)`` [m/s] everywhere and always.

    Parameters
    ----------
    u, v : float
        Horizontal components [m/s] along ``x`` and ``y``.
    w : float
        Vertical component [m/s], positive down; 0 by default.
    """

    u: float
    v: float
    w: float = 0.0

    def __post_init__(self) -> None:
        for name in ("u", "v", "w"):
            object.__setattr__(self, name, finite(f"UniformCurrent.{name}", getattr(self, name)))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("UniformCurrent", self.u, self.v, self.w)

    @property
    def is_uniform(self) -> bool:
        return True

    def _velocity(self, p: FloatArray, t: FloatArray) -> FloatArray:
        return np.tile([self.u, self.v, self.w], (p.shape[0], 1)).astype(np.float64)

    def _symbolic(self, p: Any, t: Any) -> Any:
        return _column(p, self.u, self.v, self.w)


@dataclass(frozen=True, eq=False)
class ShearCurrent(CurrentField):
    """Linear shear: ``u = u0 + dudz*z + dudy*y``, ``v = v0 + dvdz*z + dvdx*x``, ``w = 0``.

    Parameters
    ----------
    u0, v0 : float
        Velocity at the origin ``x = y = z = 0`` [m/s].
    dudz, dvdz : float
        Vertical shear [1/s] (per metre of depth).
    dudy, dvdx : float
        Horizontal shear [1/s].
    """

    u0: float
    v0: float
    dudz: float = 0.0
    dvdz: float = 0.0
    dudy: float = 0.0
    dvdx: float = 0.0

    def __post_init__(self) -> None:
        for f in ("u0", "v0", "dudz", "dvdz", "dudy", "dvdx"):
            object.__setattr__(self, f, finite(f"ShearCurrent.{f}", getattr(self, f)))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("ShearCurrent", self.u0, self.v0, self.dudz, self.dvdz, self.dudy, self.dvdx)

    def _velocity(self, p: FloatArray, t: FloatArray) -> FloatArray:
        x, y, z = p[:, 0], p[:, 1], p[:, 2]
        u = self.u0 + self.dudz * z + self.dudy * y
        v = self.v0 + self.dvdz * z + self.dvdx * x
        return np.column_stack([u, v, np.zeros_like(u)])

    def _symbolic(self, p: Any, t: Any) -> Any:
        u = self.u0 + self.dudz * p[2] + self.dudy * p[1]
        v = self.v0 + self.dvdz * p[2] + self.dvdx * p[0]
        return _column(p, u, v, 0.0)


@dataclass(frozen=True, eq=False)
class RankineVortex(CurrentField):
    """Rankine vortex about the vertical line through ``(x0, y0)``, depth independent.

    With ``d = (x - x0, y - y0)`` and ``r = |d|`` the tangential speed is ``U r/R`` inside
    (``r <= R``, solid-body rotation) and ``U R/r`` outside (irrotational), i.e.
    ``c = s U R / max(r^2, R^2) * (-d_y, d_x, 0)`` with ``s = +1`` counter-clockwise
    (seen from above with ``x`` east, ``y`` north) and ``s = -1`` clockwise. This form is
    exact, finite at the centre (``c = 0``) and continuous at ``r = R`` (no ``0/0``);
    the radial and vertical components are zero.

    Parameters
    ----------
    x0, y0 : float
        Centre [m].
    radius : float
        Core radius ``R > 0`` [m] at which the speed peaks.
    max_speed : float
        Peak tangential speed ``U >= 0`` [m/s] (at ``r = R``).
    clockwise : bool
        Sense of rotation; counter-clockwise by default.
    """

    x0: float
    y0: float
    radius: float
    max_speed: float
    clockwise: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "x0", finite("RankineVortex.x0", self.x0))
        object.__setattr__(self, "y0", finite("RankineVortex.y0", self.y0))
        object.__setattr__(self, "radius", positive("RankineVortex.radius", self.radius))
        speed = finite("RankineVortex.max_speed", self.max_speed)
        if speed < 0.0:
            raise InvalidInput(f"RankineVortex.max_speed must be >= 0 (use clockwise=True to "
                               f"reverse the rotation), got {speed:g}")
        object.__setattr__(self, "max_speed", speed)
        if not isinstance(self.clockwise, (bool, np.bool_)):
            raise InvalidInput(f"RankineVortex.clockwise must be a bool, got {self.clockwise!r}")
        object.__setattr__(self, "clockwise", bool(self.clockwise))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("RankineVortex", self.x0, self.y0, self.radius, self.max_speed, self.clockwise)

    @property
    def _gain(self) -> float:
        """``s U R`` [m^2/s]."""
        return (-1.0 if self.clockwise else 1.0) * self.max_speed * self.radius

    def _velocity(self, p: FloatArray, t: FloatArray) -> FloatArray:
        dx, dy = p[:, 0] - self.x0, p[:, 1] - self.y0
        k = self._gain / np.maximum(dx * dx + dy * dy, self.radius**2)
        return np.column_stack([-k * dy, k * dx, np.zeros_like(dx)])

    def _symbolic(self, p: Any, t: Any) -> Any:
        dx, dy = p[0] - self.x0, p[1] - self.y0
        k = self._gain / ca.fmax(dx * dx + dy * dy, self.radius**2)
        return _column(p, -k * dy, k * dx, 0.0)


@dataclass(frozen=True, eq=False)
class DoubleGyre(CurrentField):
    """Time-periodic double gyre of Shadden, Lekien & Marsden (Physica D 212, 2005).

    Scaled to the domain ``[0, Lx] x [0, Ly]`` [m] with ``x' = 2x/Lx``, ``y' = y/Ly``::

        psi(x, y, t) = A Ly sin(pi f(x', t)) sin(pi y')               [m^2/s]
        f(x', t)     = a(t) x'^2 + b(t) x',  a = eps sin(omega t),  b = 1 - 2 a
        u = -dpsi/dy = -pi A sin(pi f) cos(pi y')
        v =  dpsi/dx =  pi A (2 Ly/Lx) cos(pi f) sin(pi y') (2 a x' + b),   w = 0

    For ``Lx = 2, Ly = 1`` this is exactly Shadden et al.'s field (their ``A``, ``eps``,
    ``omega``). The flow is divergence-free, depth independent, has no flow through the
    domain boundary and a peak speed ``pi A`` [m/s]; outside the domain the same
    formula is continued.

    Parameters
    ----------
    A : float
        Amplitude ``>= 0`` [m/s].
    eps : float
        Oscillation amplitude of the gyre separatrix ``>= 0`` [-].
    omega : float
        Angular frequency [rad/s]; ``2 pi / 10`` by default (period 10 s).
    Lx, Ly : float
        Domain size ``> 0`` [m] (two gyres side by side along ``x``).
    """

    A: float = 0.1
    eps: float = 0.25
    omega: float = 2.0 * math.pi / 10.0
    Lx: float = 2.0
    Ly: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "A", nonnegative("DoubleGyre.A", self.A))
        object.__setattr__(self, "eps", nonnegative("DoubleGyre.eps", self.eps))
        object.__setattr__(self, "omega", finite("DoubleGyre.omega", self.omega))
        object.__setattr__(self, "Lx", positive("DoubleGyre.Lx", self.Lx))
        object.__setattr__(self, "Ly", positive("DoubleGyre.Ly", self.Ly))

    @property
    def key(self) -> tuple[Any, ...]:
        return ("DoubleGyre", self.A, self.eps, self.omega, self.Lx, self.Ly)

    @property
    def time_dependent(self) -> bool:
        return self.eps != 0.0 and self.omega != 0.0 and self.A != 0.0

    def _velocity(self, p: FloatArray, t: FloatArray) -> FloatArray:
        xs, ys = 2.0 * p[:, 0] / self.Lx, p[:, 1] / self.Ly
        a = self.eps * np.sin(self.omega * t)
        b = 1.0 - 2.0 * a
        f = a * xs * xs + b * xs
        u = -math.pi * self.A * np.sin(math.pi * f) * np.cos(math.pi * ys)
        v = (math.pi * self.A * (2.0 * self.Ly / self.Lx) * np.cos(math.pi * f)
             * np.sin(math.pi * ys) * (2.0 * a * xs + b))
        return np.column_stack([u, v, np.zeros_like(u)])

    def _symbolic(self, p: Any, t: Any) -> Any:
        xs, ys = 2.0 * p[0] / self.Lx, p[1] / self.Ly
        a = self.eps * ca.sin(self.omega * t)
        b = 1.0 - 2.0 * a
        f = a * xs * xs + b * xs
        u = -math.pi * self.A * ca.sin(math.pi * f) * ca.cos(math.pi * ys)
        v = (math.pi * self.A * (2.0 * self.Ly / self.Lx) * ca.cos(math.pi * f)
             * ca.sin(math.pi * ys) * (2.0 * a * xs + b))
        return _column(p, u, v, 0.0)


def _components(cls: str, u: Any, v: Any, w: Any,
                shape: tuple[int, ...]) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """Validated ``u, v`` and optional ``w`` arrays of ``shape``."""
    w_arr = None if w is None else as_grid(f"{cls}.w", w, shape)
    return as_grid(f"{cls}.u", u, shape), as_grid(f"{cls}.v", v, shape), w_arr


@dataclass(frozen=True, eq=False, init=False)
class DepthProfileCurrent(CurrentField):
    """Horizontally uniform current varying with depth: ``c = (u(z), v(z), w(z))``.

    ``u, v, w`` are B-splines through the samples (degree ``min(3, m - 1)``, interpolating
    at the samples) and constant beyond the ends: a depth outside ``[z[0], z[-1]]`` is
    clamped to the nearest end.

    Parameters
    ----------
    z : array_like, shape (m,)
        Strictly increasing sample depths [m], ``m >= 2``.
    u, v : array_like, shape (m,)
        Horizontal components at the sample depths [m/s].
    w : array_like, shape (m,), optional
        Vertical component [m/s], positive down; zero when omitted.
    """

    z: FloatArray
    u: FloatArray
    v: FloatArray
    w: FloatArray | None = None
    _spline: GridSpline = field(init=False, repr=False, compare=False)

    def __init__(self, z: ArrayLike, u: ArrayLike, v: ArrayLike,
                 w: ArrayLike | None = None) -> None:
        zs = as_axis("DepthProfileCurrent.z", z)
        us, vs, ws = _components("DepthProfileCurrent", u, v, w, zs.shape)
        for name, value in (("z", zs), ("u", us), ("v", vs), ("w", ws)):
            object.__setattr__(self, name, value)
        values = (us, vs) if ws is None else (us, vs, ws)
        object.__setattr__(self, "_spline", GridSpline("depth_profile", (zs,), values))

    @property
    def key(self) -> tuple[Any, ...]:
        arrays = (self.z, self.u, self.v) if self.w is None else (self.z, self.u, self.v, self.w)
        return ("DepthProfileCurrent", self.w is not None, digest(*arrays))

    def _velocity(self, p: FloatArray, t: FloatArray) -> FloatArray:
        out = self._spline.numeric(p[:, 2:3])
        return out if out.shape[1] == 3 else np.column_stack([out, np.zeros(p.shape[0])])

    def _symbolic(self, p: Any, t: Any) -> Any:
        c = self._spline.symbolic([p[2]])
        return _column(p, c[0], c[1], c[2] if self.w is not None else 0.0)

    def spline_jet(self, z: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The current, its Jacobian and Hessians at chord midpoints ``z`` ``(n, 3)``:
        shapes ``(n, 3)``, ``(n, 3, 3)``, ``(n, 3, 3, 3)`` (numpy, the same spline as
        :meth:`~auvopt.environment.CurrentField.symbolic`; only the depth derivatives are
        nonzero)."""
        val, grad, hess = self._spline.derivatives(np.ascontiguousarray(z[:, 2:3]))
        n, m = val.shape
        c, jac, hes = np.zeros((n, 3)), np.zeros((n, 3, 3)), np.zeros((n, 3, 3, 3))
        c[:, :m], jac[:, :m, 2], hes[:, :m, 2, 2] = val, grad[:, :, 0], hess[:, :, 0, 0]
        return c, jac, hes


@dataclass(frozen=True, eq=False, init=False)
class GriddedCurrent(CurrentField):
    """Current sampled on a rectilinear grid, interpolated by a tensor-product B-spline.

    Each axis uses degree ``min(3, n - 1)``; the spline interpolates the samples at the
    grid nodes. Outside the grid box (and outside ``[t[0], t[-1]]``) each coordinate is
    clamped to the box, i.e. the field is extended by its boundary values. Numeric and
    symbolic values come from the same CasADi interpolant.

    Parameters
    ----------
    x, y, z : array_like, shapes (nx,), (ny,), (nz,)
        Strictly increasing axes [m] (``z`` depth, positive down), each ``>= 2`` points.
    u, v : array_like, shape (nx, ny, nz) or (nx, ny, nz, nt)
        Horizontal components [m/s]; the 4-D form when ``t`` is given.
    w : array_like, same shape, optional
        Vertical component [m/s], positive down; zero when omitted.
    t : array_like, shape (nt,), optional
        Strictly increasing sample times [s]; the field is steady when omitted.
    """

    x: FloatArray
    y: FloatArray
    z: FloatArray
    u: FloatArray
    v: FloatArray
    w: FloatArray | None = None
    t: FloatArray | None = None
    _spline: GridSpline = field(init=False, repr=False, compare=False)

    def __init__(self, x: ArrayLike, y: ArrayLike, z: ArrayLike, u: ArrayLike, v: ArrayLike,
                 w: ArrayLike | None = None, t: ArrayLike | None = None) -> None:
        axes = tuple(as_axis(f"GriddedCurrent.{n}", a) for n, a in (("x", x), ("y", y), ("z", z)))
        if t is not None:
            axes = (*axes, as_axis("GriddedCurrent.t", t))
        shape = tuple(a.size for a in axes)
        us, vs, ws = _components("GriddedCurrent", u, v, w, shape)
        object.__setattr__(self, "t", None)
        for name, axis in zip(("x", "y", "z", "t"), axes):
            object.__setattr__(self, name, axis)
        for name, comp in (("u", us), ("v", vs), ("w", ws)):
            object.__setattr__(self, name, comp)
        values = (us, vs) if ws is None else (us, vs, ws)
        object.__setattr__(self, "_spline", GridSpline("gridded_current", axes, values))

    @property
    def key(self) -> tuple[Any, ...]:
        arrays = [a for a in (self.x, self.y, self.z, self.t, self.u, self.v, self.w)
                  if a is not None]
        return ("GriddedCurrent", self.w is not None, self.t is not None, digest(*arrays))

    @property
    def time_dependent(self) -> bool:
        return self.t is not None

    def _velocity(self, p: FloatArray, t: FloatArray) -> FloatArray:
        q = p if self.t is None else np.column_stack([p, t])
        out = self._spline.numeric(q)
        return out if out.shape[1] == 3 else np.column_stack([out, np.zeros(p.shape[0])])

    def _symbolic(self, p: Any, t: Any) -> Any:
        q = [p[0], p[1], p[2]] + ([] if self.t is None else [t])
        c = self._spline.symbolic(q)
        return _column(p, c[0], c[1], c[2] if self.w is not None else 0.0)

    def spline_jet(self, z: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The current, its Jacobian and Hessians in ``z = (x, y, z[, t])`` at chord
        midpoints ``z`` ``(n, nz)``: shapes ``(n, 3)``, ``(n, 3, nz)``, ``(n, 3, nz, nz)``
        (numpy, the same spline as :meth:`~auvopt.environment.CurrentField.symbolic`)."""
        val, grad, hess = self._spline.derivatives(np.ascontiguousarray(z))
        n, m = val.shape
        nz = z.shape[1]
        c, jac, hes = np.zeros((n, 3)), np.zeros((n, 3, nz)), np.zeros((n, 3, nz, nz))
        c[:, :m], jac[:, :m], hes[:, :m] = val, grad, hess
        return c, jac, hes
