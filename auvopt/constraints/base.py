"""The public constraint type: what a user (or the library) states about where and when
the vehicle may be (``docs/constraints.md``).

A :class:`Constraint` is two functions of a point ``p = (x, y, z)`` [m] (``z`` depth,
positive down) and a mission time ``t`` [s] that must both be ``>= 0`` wherever the
vehicle is:

- :meth:`Constraint.symbolic` builds the CasADi expression(s) the planner enforces at
  the chord samples of every grid interval (the fractions ``j/(n+1)``, ``j = 0..n``, of
  each chord, and at every one of its ``breakpoints`` inside an interval);
- :meth:`Constraint.clearance` computes the exact value(s) with numpy; the verifier
  evaluates it at its dense samples, so it is the claim the plan is held to. Write it
  independently of ``symbolic``: if the two disagree, the verifier catches it.

A negative clearance at a timed waypoint is a proof that no trajectory exists:
``plan`` raises :class:`~auvopt.errors.InfeasibleMission` naming the constraint, the
waypoint and the value. Optional hooks: :meth:`Constraint.repair` (moves the initial
guess to where the constraint holds) and :meth:`Constraint.outline` (x-y polylines that
the plots and the map exports draw).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.errors import InvalidInput

__all__ = ["CIRCLE_POINTS", "Constraint", "check_constraints", "circle", "clearance_matrix"]

#: points of an outline circle (:func:`circle`; the first repeated last)
CIRCLE_POINTS = 64


def circle(x: float, y: float, radius: float) -> FloatArray:
    """The closed x-y polyline of a circle [m]: :data:`CIRCLE_POINTS` points, the first
    repeated last (an :meth:`Constraint.outline` of a range or a zone)."""
    a = np.linspace(0.0, 2.0 * math.pi, CIRCLE_POINTS)
    out: FloatArray = np.column_stack([x + radius * np.cos(a), y + radius * np.sin(a)])
    out[-1] = out[0]
    return out

FloatArray = NDArray[np.float64]


class _Identity:
    """A hashable stand-in for an object, equal only to itself (for cache keys)."""

    __slots__ = ("obj",)

    def __init__(self, obj: object) -> None:
        self.obj = obj

    def __hash__(self) -> int:
        return id(self.obj)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Identity) and other.obj is self.obj


class Constraint:
    """A condition ``g(p, t) >= 0`` on the vehicle's position ``p`` [m] at time ``t`` [s].

    Subclass it and give ``name``, :meth:`symbolic` and :meth:`clearance`; everything
    else has a default. The library's own :class:`~auvopt.constraints.OperatingArea`,
    :class:`~auvopt.constraints.AcousticRange` and
    :class:`~auvopt.constraints.AcousticLink` are subclasses like any other.

    Attributes
    ----------
    name : str
        Names the constraint in violations, proofs and plots; a class attribute or set in
        ``__init__``. Default: the class name.
    tolerance : float
        The verifier accepts ``clearance >= -tolerance`` (in the clearance's own unit);
        default ``1e-6``. The planner's solution meets ``symbolic >= 0`` to its
        constraint tolerance (about ``1e-8`` of the expression's scale).
    breakpoints : tuple of float
        Mission times [s] where the constraint changes (a window's ends): the planner
        also enforces it there and the verifier samples there. Default none.

    Examples
    --------
    Stay at least 5 m below the surface (a user's own constraint)::

        class Deep(auvopt.Constraint):
            name = "deep"

            def symbolic(self, p, t):
                return p[2] - 5.0

            def clearance(self, p, t):
                return p[:, 2] - 5.0
    """

    name: str = ""
    tolerance: float = 1e-6
    breakpoints: tuple[float, ...] = ()

    def symbolic(self, p: ca.SX, t: ca.SX) -> ca.SX:
        """CasADi expression(s) ``>= 0`` at point ``p`` (3-vector SX [m]) and time ``t``
        (scalar SX [s]); a scalar or a column. Must be smooth where it matters to the
        optimiser (a distance squared, not a distance)."""
        raise NotImplementedError(f"{type(self).__name__} must define symbolic(p, t)")

    def clearance(self, p: FloatArray, t: FloatArray) -> ArrayLike:
        """The exact value(s) ``>= 0`` at points ``p`` (n, 3) [m] and times ``t`` (n,)
        [s]: shape ``(n,)`` or ``(n, m)``. ``inf`` where the constraint does not apply."""
        raise NotImplementedError(f"{type(self).__name__} must define clearance(p, t)")

    def rows(self, p: ca.SX, t: ca.SX) -> tuple[ca.SX, float, float]:
        """The rows the planner adds: ``lower <= expr <= upper`` for every entry of
        ``expr``; by default ``(symbolic(p, t), 0, inf)``.

        Override it only to hand the solver an equivalent form of ``symbolic >= 0``: a
        band ``a <= e <= b`` in one row instead of two, or the sign a solver setting was
        tuned with (:class:`~auvopt.environment.SeabedClearance` keeps
        ``z - (h - min_altitude) <= 0``). The verifier reads only :meth:`clearance`.
        """
        return self.symbolic(p, t), 0.0, math.inf

    def repair(self, points: FloatArray, times: FloatArray
               ) -> tuple[FloatArray, NDArray[np.bool_]] | None:
        """Optional hook: the initial guess's nodes moved to where the constraint holds.

        Parameters
        ----------
        points : ndarray, shape (n, 3)
            Guess positions [m] of the nodes inside a leg (the waypoints are not passed).
        times : ndarray, shape (n,)
            Their times [s].

        Returns
        -------
        (points, active) or None
            The moved positions and which nodes the constraint applies to (the planner
            moves the other nodes of the leg by the displacement interpolated in time
            between the active ones and the waypoints, so the guess stays a smooth
            path); None (the default): no repair.
        """
        return None

    def outline(self) -> list[FloatArray]:
        """x-y polylines (each ``(m, 2)`` [m]) that plots and map exports draw; none by
        default."""
        return []

    def depth_band(self) -> tuple[float, float]:
        """Optional hook: depths ``(top, bottom)`` [m, positive down] that the constraint
        keeps the vehicle between, everywhere and always; ``(0, inf)`` (no bound) by
        default. Guesses that choose depths of their own (a glider's saw-tooth turning
        points) keep inside it, so that :meth:`repair` need not flatten them."""
        return 0.0, math.inf

    @property
    def label(self) -> str:
        """``name``, or the class name when it is empty."""
        return self.name or type(self).__name__

    @property
    def key(self) -> tuple[Any, ...]:
        """Part of a built NLP's cache key: the object itself (a built-in with a
        content key overrides this)."""
        return ("Constraint", _Identity(self))

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.label!r}>"


def clearance_matrix(constraint: Constraint, p: FloatArray, t: FloatArray) -> FloatArray:
    """:meth:`Constraint.clearance` as an ``(n, m)`` float array, checked.

    Raises
    ------
    InvalidInput
        When the constraint returns something of the wrong shape.
    """
    raw = np.asarray(constraint.clearance(p, t), dtype=float)
    n = p.shape[0]
    if raw.ndim == 0:
        raw = np.full(n, float(raw))
    if raw.ndim == 1:
        raw = raw[:, None]
    if raw.ndim != 2 or raw.shape[0] != n:
        raise InvalidInput(f"constraint {constraint.label!r}: clearance(p, t) for {n} points "
                           f"must have shape ({n},) or ({n}, m), got {raw.shape}")
    out: FloatArray = np.where(np.isnan(raw), -math.inf, raw)
    return out


def check_constraints(value: object) -> tuple[Constraint, ...]:
    """``value`` (None or a sequence of :class:`Constraint`) as a tuple.

    Raises
    ------
    InvalidInput
        For anything else, naming the offending item.
    """
    if value is None:
        return ()
    if isinstance(value, Constraint):
        return (value,)
    if not isinstance(value, Sequence) or isinstance(value, str):
        raise InvalidInput(f"constraints must be a sequence of auvopt.Constraint, got "
                           f"{type(value).__name__}")
    for i, c in enumerate(value):
        if not isinstance(c, Constraint):
            raise InvalidInput(f"constraints[{i}] must be an auvopt.Constraint, got "
                               f"{type(c).__name__}")
        tol = c.tolerance
        if isinstance(tol, bool) or not isinstance(tol, (int, float)) \
                or not (math.isfinite(tol) and tol >= 0):
            raise InvalidInput(f"constraint {c.label!r}: tolerance must be finite and >= 0, "
                               f"got {tol!r}")
    return tuple(value)
