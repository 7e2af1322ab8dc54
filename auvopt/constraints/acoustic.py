"""Acoustic contact: stay within range of a node, or keep a link budget to it.

The vehicle at ``p`` [m] and a node (a modem, a buoy, a ship, another vehicle) at
``n(t)`` [m] are ``r = |p - n(t)|`` apart. :class:`AcousticRange` asks ``r <= R``;
:class:`AcousticLink` asks the passive-sonar budget

    SL - TL(r) - NL >= SNR_min   [dB]

with Thorp's transmission loss (the model of ns-3's ``UanPropModelThorp``)

    TL(r) = k 10 log10(r / 1 m) + (r / 1000 m) alpha(f)   [dB],

``k`` the spreading coefficient (1 cylindrical, 1.5 "practical", 2 spherical) and
``alpha(f)`` Thorp's absorption [dB/km] (:func:`thorp_absorption`). ``TL`` is strictly
increasing in ``r``, so the budget is the range constraint at the range ``R`` where
it closes, ``TL(R) = SL - NL - SNR_min``: the planner enforces that range, the
verifier checks the budget itself in dB.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, overload

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.constraints.node import NodeConstraint
from auvopt.errors import InvalidInput
from auvopt.waypoint import finite_number

__all__ = ["AcousticLink", "AcousticRange", "thorp_absorption", "transmission_loss"]

FloatArray = NDArray[np.float64]

#: ``node`` as a callable of the mission time: ``t -> (x, y, z)`` [m]
NodeFunction = Callable[[Any], Any]

#: a guess node out of range is moved to this share of the range (:meth:`AcousticRange.
#: repair`): inside, so the alternating repairs of several ranges can meet
REPAIR_SHARE = 0.9

#: relative width to which :attr:`AcousticLink.max_range` is bisected
RANGE_RTOL = 1e-12

#: the largest range [m] :class:`AcousticLink` looks for the budget's root (25 times
#: round the Earth: any larger is a misstated budget)
RANGE_LIMIT = 1e9


# ----------------------------------------------------------------------------------------
# Thorp's model


def _real_array(name: str, value: ArrayLike) -> FloatArray:
    """``value`` as a float64 array; InvalidInput if it is not numeric or not finite."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidInput(f"{name} must be a real number or an array of them, "
                           f"got {value!r}") from None
    if not np.all(np.isfinite(a)):
        raise InvalidInput(f"{name} must be finite, got {a[~np.isfinite(a)].ravel()[0]}")
    return a


def _result(a: FloatArray, scalar: bool) -> float | FloatArray:
    """``a`` as a float when every input was a scalar, else as the array."""
    return float(a) if scalar else a


@overload
def thorp_absorption(frequency_hz: float) -> float: ...
@overload
def thorp_absorption(frequency_hz: ArrayLike) -> FloatArray: ...


def thorp_absorption(frequency_hz: ArrayLike) -> float | FloatArray:
    """Thorp's absorption coefficient of sea water [dB/km].

    With ``f`` the frequency in kHz, exactly as ns-3's ``UanPropModelThorp::GetAttenDbKm``
    (ns-3.44, ``src/uan/model/uan-prop-model-thorp.cc``)::

        alpha(f) = 0.11 f^2/(1 + f^2) + 44 f^2/(4100 + f^2) + 2.75e-4 f^2 + 0.003
                                                                       (f >= 0.4 kHz)
        alpha(f) = 0.002 + 0.11 f^2/(1 + f^2) + 0.011 f^2              (f < 0.4 kHz)

    (the low-frequency branch is in ``f^2``, as in ns-3's source and Thorp's
    low-frequency form; ``tests/constraints/test_acoustic_ns3.py`` checks both branches
    against the bindings).

    Parameters
    ----------
    frequency_hz : float or array_like
        Frequency [Hz], ``> 0``.

    Returns
    -------
    float or ndarray
        ``alpha`` [dB/km]; a float for a scalar input, else an array of its shape.

    Raises
    ------
    InvalidInput
        For a frequency that is not finite or not ``> 0``.
    """
    f_hz = _real_array("frequency_hz", frequency_hz)
    if np.any(f_hz <= 0.0):
        raise InvalidInput(f"frequency_hz must be > 0 Hz, got {f_hz[f_hz <= 0.0].ravel()[0]:g}")
    f = f_hz / 1000.0
    fsq = f * f
    high = 0.11 * fsq / (1.0 + fsq) + 44.0 * fsq / (4100.0 + fsq) + 2.75e-4 * fsq + 0.003
    low = 0.002 + 0.11 * (fsq / (1.0 + fsq)) + 0.011 * fsq
    out: FloatArray = np.where(f >= 0.4, high, low)
    return _result(out, f_hz.ndim == 0)


@overload
def transmission_loss(r: float, frequency_hz: float, spreading: float = 1.5) -> float: ...
@overload
def transmission_loss(r: ArrayLike, frequency_hz: ArrayLike,
                      spreading: float = 1.5) -> FloatArray: ...


def transmission_loss(r: ArrayLike, frequency_hz: ArrayLike,
                      spreading: float = 1.5) -> float | FloatArray:
    """Thorp's transmission loss [dB] over a range ``r`` [m], as ns-3's
    ``UanPropModelThorp::GetPathLossDb``::

        TL(r) = k 10 log10(r / 1 m) + (r / 1000 m) alpha(f)

    with ``k`` the spreading coefficient and ``alpha`` :func:`thorp_absorption` [dB/km].
    ``TL(0) = 0`` here (ns-3 returns ``-inf`` there: ``log10(0)``); for ``0 < r < 1 m``
    the loss is negative (the reference distance is 1 m). E.g. 51.1048 dB at 1 km and
    25 kHz with ``k = 1.5``.

    Parameters
    ----------
    r : float or array_like
        Range [m], ``>= 0``.
    frequency_hz : float or array_like
        Frequency [Hz], ``> 0``; broadcast against ``r``.
    spreading : float
        ``k >= 0``; 1.5 by default (ns-3's ``SpreadCoef``).

    Returns
    -------
    float or ndarray
        ``TL`` [dB]; a float when ``r`` and ``frequency_hz`` are scalars.

    Raises
    ------
    InvalidInput
        For a negative or non-finite range, a bad frequency or spreading coefficient.
    """
    k = _spreading(spreading)
    rr = _real_array("r", r)
    if np.any(rr < 0.0):
        raise InvalidInput(f"r must be >= 0 m, got {rr[rr < 0.0].ravel()[0]:g}")
    alpha = np.asarray(thorp_absorption(frequency_hz), dtype=np.float64)
    rr, alpha = np.broadcast_arrays(rr, alpha)
    positive = rr > 0.0
    spread = k * 10.0 * np.log10(np.where(positive, rr, 1.0))
    out: FloatArray = np.where(positive, spread + rr / 1000.0 * alpha, 0.0)
    return _result(out, out.ndim == 0)


def _spreading(value: object) -> float:
    """The spreading coefficient: finite, ``>= 0``."""
    k = finite_number("spreading", value)
    if k < 0.0:
        raise InvalidInput(f"spreading must be >= 0 (1 cylindrical, 2 spherical), got {k:g}")
    return k


class AcousticRange(NodeConstraint):
    """Stay within acoustic range of a node: ``|p - n(t)| <= R`` [m].

    The planner enforces the dimensionless, smooth ::

        g(p, t) = 1 - |p - n(t)|^2 / R^2   (>= 0 iff in range)

    the verifier the exact clearance ``c(p, t) = R - |p - n(t)|`` [m].

    Parameters
    ----------
    node : (x, y, z), Trajectory or callable
        Where the node is [m]: a fixed point; an :class:`~auvopt.Trajectory` (piecewise
        linear between its waypoints, at its first position before its start and at its
        last after its end); or a function ``t -> (x, y, z)`` of the mission time [s]
        that works on numpy arrays (for the verifier) and on a CasADi scalar (for the
        planner), e.g. ``lambda t: (10 * np.cos(t / 100), 10 * np.sin(t / 100), 5.0)``.
        With numpy it returns three scalars or arrays, or an array ``(3, n)`` or ``(n, 3)``.
    max_range : float
        ``R > 0`` [m].
    during : (t0, t1) or None
        Only in this window of mission time [s], ends included (``t0 <= t1``); always
        when None. Outside it ``clearance`` is ``+inf`` and ``symbolic`` is 1.
    name : str
        Label in violations and plots.

    Attributes
    ----------
    tolerance : float
        ``1e-6 max(1, R)`` [m].
    breakpoints : tuple of float
        ``(t0, t1)`` with a window, else empty.
    """

    def __init__(self, node: object, max_range: float, during: tuple[float, float] | None = None,
                 name: str = "acoustic_range") -> None:
        super().__init__(node, during, name)
        r = finite_number("max_range", max_range)
        if r <= 0.0:
            raise InvalidInput(f"max_range must be > 0 m, got {r:g}")
        self._max_range = r
        self.tolerance = 1e-6 * max(1.0, r)

    @property
    def max_range(self) -> float:
        """``R`` [m]."""
        return self._max_range

    def symbolic(self, p: ca.SX, t: ca.SX) -> ca.SX:
        """``1 - |p - n(t)|^2 / R^2`` (dimensionless); 1 outside the window."""
        node = self._symbolic_node(t)
        d2: ca.SX = ca.sumsqr(ca.vertcat(*[p[i] - node[i] for i in range(3)]))
        return self._windowed(t, 1.0 - d2 / self._max_range**2)

    def clearance(self, p: FloatArray, t: FloatArray) -> FloatArray:
        """``R - |p - n(t)|`` [m], shape ``(n,)``; ``+inf`` outside the window."""
        d = self._distance(p, t)
        out: FloatArray = np.where(self._outside(t, d.size), math.inf, self._max_range - d)
        return out

    def repair(self, points: FloatArray, times: FloatArray
               ) -> tuple[FloatArray, NDArray[np.bool_]]:
        """The guess's nodes inside the window moved straight towards the node to
        ``REPAIR_SHARE`` (0.9) of the range (where they are farther); active: those nodes."""
        pts = np.array(points, dtype=np.float64).reshape(-1, 3)
        active = ~self._outside(times, len(pts))
        node = self.node_position(times)
        d = np.linalg.norm(pts - node, axis=1)
        far = active & (d > REPAIR_SHARE * self._max_range)
        scale = np.where(far, REPAIR_SHARE * self._max_range / np.maximum(d, 1e-300), 1.0)
        return node + (pts - node) * scale[:, None], active

    def outline(self) -> list[FloatArray]:
        """A fixed node: the circle of radius ``R`` about its ``(x, y)`` (the footprint at
        its depth); a trajectory node: its x-y track; a callable node: none."""
        return self._node_outline(self._max_range)

    def _content_key(self, point: tuple[float, float, float]) -> tuple[Any, ...]:
        """The content key of a fixed node at ``point``."""
        return ("AcousticRange", point, self._max_range, self.during)


class AcousticLink(AcousticRange):
    """Keep a passive-sonar link budget to a node [dB]::

        SL - TL(r) - NL >= SNR_min,   TL(r) = k 10 log10(r) + (r / 1000) alpha(f)

    ``r = |p - n(t)|`` [m], ``TL`` Thorp's loss
    (:func:`~auvopt.constraints.transmission_loss`). ``TL`` is strictly increasing, so the
    budget holds iff ``r <= R`` with ``R`` the root of ``TL(R) = SL - NL - SNR_min``
    (:attr:`~auvopt.AcousticRange.max_range`): the planner enforces that range
    (:meth:`AcousticRange.symbolic`), the verifier the margin in dB (:meth:`clearance`).

    Parameters
    ----------
    node : (x, y, z), Trajectory or callable
        Where the node is; as for :class:`AcousticRange`.
    frequency : float
        Carrier frequency [Hz], ``> 0``.
    source_level : float
        ``SL`` [dB re 1 uPa at 1 m].
    noise_level : float
        ``NL`` [dB re 1 uPa] in the receiver's band.
    min_snr : float
        ``SNR_min`` [dB] the receiver needs.
    spreading : float
        ``k >= 0``; 1.5 by default.
    during : (t0, t1) or None
        Only in this window of mission time [s]; as for :class:`AcousticRange`.
    name : str
        Label in violations and plots.

    Attributes
    ----------
    tolerance : float
        ``1e-6`` dB.

    Raises
    ------
    InvalidInput
        For a bad argument, or when the budget does not close even at 1 m
        (``SL - NL - SNR_min <= TL(1 m) = alpha(f) / 1000``).
    """

    def __init__(self, node: object, frequency: float, source_level: float,
                 noise_level: float, min_snr: float, spreading: float = 1.5,
                 during: tuple[float, float] | None = None,
                 name: str = "acoustic_link") -> None:
        self.frequency = finite_number("frequency", frequency)
        if self.frequency <= 0.0:
            raise InvalidInput(f"frequency must be > 0 Hz, got {self.frequency:g}")
        self.source_level = finite_number("source_level", source_level)
        self.noise_level = finite_number("noise_level", noise_level)
        self.min_snr = finite_number("min_snr", min_snr)
        self.spreading = _spreading(spreading)
        self.alpha = thorp_absorption(self.frequency)
        super().__init__(node, self._budget_range(), during=during, name=name)
        self.tolerance = 1e-6

    @property
    def budget(self) -> float:
        """``SL - NL - SNR_min`` [dB]: the loss the link can afford."""
        return self.source_level - self.noise_level - self.min_snr

    def _loss(self, r: float) -> float:
        """``TL(r)`` [dB] for ``r > 0`` [m]."""
        return self.spreading * 10.0 * math.log10(r) + r / 1000.0 * self.alpha

    def _budget_range(self) -> float:
        """The root ``R`` of ``TL(R) = budget`` [m], bisected to :data:`RANGE_RTOL`."""
        b = self.budget
        if b <= self._loss(1.0):
            raise InvalidInput(
                f"the link budget SL - NL - min_snr = {b:g} dB does not close at 1 m "
                f"(TL(1 m) = {self._loss(1.0):.6g} dB at {self.frequency:g} Hz)")
        lo, hi = 1.0, 2.0
        while self._loss(hi) <= b:
            lo, hi = hi, 2.0 * hi
            if hi > RANGE_LIMIT:
                raise InvalidInput(f"the link budget SL - NL - min_snr = {b:g} dB closes "
                                   f"beyond {RANGE_LIMIT:g} m")
        while hi - lo > RANGE_RTOL * lo:
            mid = 0.5 * (lo + hi)
            if mid in (lo, hi):  # no float between them
                break
            if self._loss(mid) <= b:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def clearance(self, p: FloatArray, t: FloatArray) -> FloatArray:
        """The budget's margin ``SL - TL(r) - NL - SNR_min`` [dB], shape ``(n,)``.

        ``+inf`` outside the window and at ``r = 0`` (the limit of ``TL -> -inf``).
        """
        d = self._distance(p, t)
        at_node = d == 0.0
        tl = transmission_loss(np.where(at_node, 1.0, d), self.frequency, self.spreading)
        margin = self.source_level - tl - self.noise_level - self.min_snr
        out: FloatArray = np.where(self._outside(t, d.size) | at_node, math.inf, margin)
        return out

    def _content_key(self, point: tuple[float, float, float]) -> tuple[Any, ...]:
        """The class name, the point, the link's parameters and the window."""
        return ("AcousticLink", point, self.frequency, self.source_level, self.noise_level,
                self.min_snr, self.spreading, self.during)
