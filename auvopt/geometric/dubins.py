"""Dubins-style paths of a torpedo that cannot turn on the spot or slow down below a speed.

A leg from ``p0`` (heading ``psi0``) to ``p1`` in the time ``T`` is flown at one speed
``v`` (``docs/models.md`` §5.3):

- **horizontally** a Dubins path to a point: an optional straight lead-in, a turn arc of
  radius ``R`` (left or right, the shorter), then the straight tangent to ``p1``; with
  ``n`` extra full turns of the arc (loiter circles) to absorb spare time. The radius is
  ``R = max(min_turn_radius, v / max_yaw_rate) (1 + RADIUS_MARGIN)``, so the yaw rate
  ``v / R`` keeps both limits;
- **vertically** the pitch ramps from 0 at ``max_pitch_rate`` to the cruise angle
  ``gamma``, holds it, and ramps back to 0 by the leg's end, with ``gamma`` solved so
  that the depth change is met: ``dz = v S(gamma)``,
  ``S = 2 (1 - cos gamma)/q + (T - 2 gamma/q) sin gamma``; the horizontal length flown is
  ``v C(gamma)``, ``C = 2 sin gamma / q + (T - 2 gamma/q) cos gamma``;
- the speed solves ``v C(gamma(v)) = H(v, n)``, the horizontal path's length, by
  bisection on ``[max(min_speed, |dz|/S(gamma_max)), max_speed]``, with the fewest
  loiter turns ``n`` for which a root exists; when ``n`` turns are too short even at the
  least speed and ``n + 1`` too long even flat out, the least speed is flown on turns of
  a radius widened (by bisection) until the length fits.

The path is then sampled finely where it turns or pitches (steps of at most
:data:`STEP_ANGLE` rad), so that the straight chords between its waypoints keep every
limit: each chord's direction is the path's tangent at its middle to second order.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np
from numpy.typing import NDArray

__all__ = ["RADIUS_MARGIN", "STEP_ANGLE", "HorizontalPath", "LegProfile", "leg_profile",
           "point_path"]

FloatArray = NDArray[np.float64]
RADIUS_MARGIN = 0.02   #: the turn radius is this much above the least one
STEP_ANGLE = 0.05      #: most heading or pitch change between two waypoints [rad]
PITCH_SHARE = 0.9      #: the cruise pitch stays within this share of max_pitch
MAX_LOOPS = 400        #: most loiter turns in one leg
_SPEED_MARGIN = 1e-3   # the speed stays this much (relative) inside its bounds


@dataclass(frozen=True)
class HorizontalPath:
    """A Dubins path to a point: lead-in straight, turn arc, straight.

    Attributes
    ----------
    x0, y0, psi0 : float
        Start position [m] and heading [rad].
    lead : float
        Straight length before the turn [m].
    turn : int
        +1 left (counter-clockwise), -1 right.
    radius : float
        Turn radius [m].
    arc : float
        Turn angle, loiter turns included [rad], >= 0.
    straight : float
        Length of the final straight [m].
    """

    x0: float
    y0: float
    psi0: float
    lead: float
    turn: int
    radius: float
    arc: float
    straight: float

    @property
    def length(self) -> float:
        """Horizontal length [m]: ``lead + R arc + straight``."""
        return self.lead + self.radius * self.arc + self.straight

    def at(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``x, y`` [m] and heading [rad, unwrapped] at the horizontal path lengths ``s``."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        c, si = math.cos(self.psi0), math.sin(self.psi0)
        bx, by = self.x0 + self.lead * c, self.y0 + self.lead * si
        cx, cy = bx - self.turn * self.radius * si, by + self.turn * self.radius * c
        a = np.clip(s - self.lead, 0.0, self.radius * self.arc) / self.radius
        heading = self.psi0 + self.turn * a
        phi = heading - self.turn * math.pi / 2  # polar angle of the point on the circle
        ex, ey = cx + self.radius * np.cos(phi), cy + self.radius * np.sin(phi)
        tail = np.maximum(s - self.lead - self.radius * self.arc, 0.0)
        lead = np.minimum(s, self.lead)
        on_lead = s <= self.lead
        x = np.where(on_lead, self.x0 + lead * c, ex + tail * np.cos(heading))
        y = np.where(on_lead, self.y0 + lead * si, ey + tail * np.sin(heading))
        return x, y, heading


def _cs(x0: float, y0: float, psi0: float, x1: float, y1: float, radius: float, turn: int,
        lead: float) -> HorizontalPath | None:
    """The turn-then-straight path with one turn direction, None if ``p1`` lies inside
    the turning circle."""
    bx, by = x0 + lead * math.cos(psi0), y0 + lead * math.sin(psi0)
    cx = bx - turn * radius * math.sin(psi0)
    cy = by + turn * radius * math.cos(psi0)
    dx, dy = x1 - cx, y1 - cy
    dc = math.hypot(dx, dy)
    if dc <= radius * (1 + 1e-9):
        return None
    tangent = math.sqrt(dc * dc - radius * radius)
    leave = math.atan2(dy, dx) - turn * math.atan2(tangent, radius)  # polar angle
    start = psi0 - turn * math.pi / 2
    arc = (turn * (leave - start)) % (2 * math.pi)
    if arc > 2 * math.pi - 1e-9:  # rounding of a point straight ahead: no turn
        arc = 0.0
    return HorizontalPath(x0, y0, psi0, lead, turn, radius, arc, tangent)


def point_path(x0: float, y0: float, psi0: float, x1: float, y1: float, radius: float,
               loops: int = 0) -> HorizontalPath:
    """The shorter of the left and right turn-then-straight paths to ``(x1, y1)`` with
    ``loops`` extra full turns; a straight lead-in of ``2 R`` (then ``4 R``, ...) first
    when the point lies inside both turning circles."""
    for k in range(8):  # only the start itself lies inside both circles: one lead-in
        lead = 2 * radius * k
        paths = [p for p in (_cs(x0, y0, psi0, x1, y1, radius, t, lead) for t in (1, -1))
                 if p is not None]
        if paths:
            best = min(paths, key=lambda p: p.length)
            return HorizontalPath(best.x0, best.y0, best.psi0, best.lead, best.turn,
                                  best.radius, best.arc + 2 * math.pi * loops, best.straight)
    raise ValueError(f"no turn-then-straight path from ({x0}, {y0}) to ({x1}, {y1}) with "
                     f"radius {radius}")


@dataclass(frozen=True)
class LegProfile:
    """One leg flown at one speed: its horizontal path and its pitch profile.

    Attributes
    ----------
    path : HorizontalPath
    speed : float
        ``v`` [m/s].
    gamma : float
        Cruise pitch ``|theta|`` [rad]; the sign of the depth change is ``sign``.
    sign : int
        +1 descending, -1 climbing, 0 level.
    duration : float
        ``T`` [s].
    rate : float
        Pitch rate of the ramps ``q`` [rad/s].
    z0 : float
        Depth at the start [m].
    """

    path: HorizontalPath
    speed: float
    gamma: float
    sign: int
    duration: float
    rate: float
    z0: float

    @property
    def ramp(self) -> float:
        """Duration of each pitch ramp ``gamma / q`` [s]."""
        return self.gamma / self.rate if self.rate > 0 else 0.0

    def pitch(self, t: FloatArray) -> FloatArray:
        """Signed pitch [rad] at leg times ``t`` (0 at both ends)."""
        t = np.asarray(t, dtype=float)
        up = np.minimum(self.rate * t, self.gamma)
        down = np.minimum(self.rate * (self.duration - t), self.gamma)
        out: FloatArray = self.sign * np.maximum(np.minimum(up, down), 0.0)
        return out

    def travelled(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Horizontal length and depth change since the start at leg times ``t`` [m]."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        g, q, tau, T, v = self.gamma, self.rate, self.ramp, self.duration, self.speed
        if g == 0.0:
            return v * t, np.zeros_like(t)
        s1, z1 = np.sin(q * np.minimum(t, tau)) / q, (1 - np.cos(q * np.minimum(t, tau))) / q
        mid = np.clip(t - tau, 0.0, T - 2 * tau)
        s2, z2 = mid * math.cos(g), mid * math.sin(g)
        back = np.clip(t - (T - tau), 0.0, tau)  # into the final ramp
        s3 = (math.sin(g) - np.sin(g - q * back)) / q
        z3 = (np.cos(g - q * back) - math.cos(g)) / q
        return v * (s1 + s2 + s3), self.sign * v * (z1 + z2 + z3)


def _shape(gamma: float, q: float, T: float) -> tuple[float, float]:
    """``(C, S)``: horizontal and vertical length per unit speed of the pitch profile."""
    if gamma == 0.0:
        return T, 0.0
    mid = T - 2 * gamma / q
    return (2 * math.sin(gamma) / q + mid * math.cos(gamma),
            2 * (1 - math.cos(gamma)) / q + mid * math.sin(gamma))


def _gamma_for(dz: float, v: float, q: float, T: float, gamma_max: float) -> float | None:
    """The cruise pitch that descends ``|dz|`` at speed ``v`` in ``T`` (None: too steep)."""
    need = abs(dz) / v
    if need == 0.0:
        return 0.0
    top = min(gamma_max, 0.5 * q * T)
    if _shape(top, q, T)[1] < need:
        return None
    lo, hi = 0.0, top
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _shape(mid, q, T)[1] < need else (lo, mid)
    return hi


def leg_profile(x0: float, y0: float, z0: float, psi0: float, x1: float, y1: float,
                z1: float, duration: float, *, min_speed: float, max_speed: float,
                min_turn_radius: float, max_yaw_rate: float, max_pitch: float,
                max_pitch_rate: float) -> LegProfile | None:
    """The one-speed Dubins-style leg of the module docstring, or None when no speed in
    the bounds and no number of loiter turns up to ``MAX_LOOPS`` (400) fits."""
    q, dz = max_pitch_rate, z1 - z0
    gamma_max = PITCH_SHARE * max_pitch
    v_lo = max(min_speed * (1 + _SPEED_MARGIN), 1e-6)
    v_hi = max_speed * (1 - _SPEED_MARGIN)

    def radius(v: float) -> float:
        return max(min_turn_radius, v / max_yaw_rate) * (1 + RADIUS_MARGIN)

    def length(v: float) -> float | None:  # horizontal length flown in the leg's time
        gamma = _gamma_for(dz, v, q, duration, gamma_max)
        return None if gamma is None else v * _shape(gamma, q, duration)[0]

    def excess(v: float, loops: int) -> float | None:  # at the tightest radius
        flown = length(v)
        if flown is None:
            return None
        return flown - point_path(x0, y0, psi0, x1, y1, radius(v), loops).length

    v_depth = _least_speed(dz, q, duration, gamma_max, v_lo, v_hi)
    flown = None if v_depth is None else length(v_depth)
    if v_depth is None or flown is None:  # even flat out the leg cannot make its depth
        return None
    spare = flown - point_path(x0, y0, psi0, x1, y1, radius(v_depth)).length
    first = 0 if spare <= 0 else int(spare // (2 * math.pi * radius(v_depth)))
    for loops in range(max(0, first - 1), MAX_LOOPS + 1):
        if excess(v_depth, loops) > 0:  # type: ignore[operator]
            # too short even at the least speed: a wider radius, or one more loop
            wide = _widened(x0, y0, psi0, x1, y1, radius(v_depth), loops, flown)
            if wide is None:
                continue
            return _profile(wide, v_depth, dz, q, duration, gamma_max, z0)
        hi = excess(v_hi, loops)
        if hi is None or hi < 0:  # too far even flat out: more loops only make it worse
            return None
        v = _bisect(partial(excess, loops=loops), v_depth, v_hi)
        return _profile(point_path(x0, y0, psi0, x1, y1, radius(v), loops), v, dz, q,
                        duration, gamma_max, z0)
    return None


def _widened(x0: float, y0: float, psi0: float, x1: float, y1: float, radius: float,
             loops: int, target: float) -> HorizontalPath | None:
    """A path with ``loops`` turns of one direction and a radius at least ``radius`` whose
    length is ``target`` (None when none is): for each direction, the radius is scanned
    geometrically up to where ``loops`` turns alone are that long, and the first bracket
    of a root is bisected (the length is continuous in the radius for one direction while
    the point stays outside that circle)."""
    top = max(radius, target / (2 * math.pi * loops)) if loops else 1e3 * radius + target
    radii = radius * (top / radius) ** np.linspace(0.0, 1.0, 64)
    for turn in (1, -1):
        def long(r: float, turn: int = turn) -> float | None:
            path = _cs(x0, y0, psi0, x1, y1, r, turn, 0.0)
            return None if path is None else path.length + 2 * math.pi * r * loops - target
        values = [long(float(r)) for r in radii]
        for k in range(len(radii) - 1):
            a, b = values[k], values[k + 1]
            if a is None or b is None or not a < 0 <= b:
                continue
            lo, hi = float(radii[k]), float(radii[k + 1])
            for _ in range(100):
                mid = 0.5 * (lo + hi)
                value = long(mid)
                lo, hi = (mid, hi) if value is not None and value < 0 else (lo, mid)
                if hi - lo <= 1e-12 * hi:
                    break
            path = _cs(x0, y0, psi0, x1, y1, hi, turn, 0.0)
            if path is not None:
                return HorizontalPath(x0, y0, psi0, 0.0, turn, hi,
                                      path.arc + 2 * math.pi * loops, path.straight)
    return None


def _profile(path: HorizontalPath, v: float, dz: float, q: float, duration: float,
             gamma_max: float, z0: float) -> LegProfile | None:
    gamma = _gamma_for(dz, v, q, duration, gamma_max)
    if gamma is None:
        return None
    sign = 0 if dz == 0 else (1 if dz > 0 else -1)
    return LegProfile(path, v, gamma, sign, duration, q, z0)


def _least_speed(dz: float, q: float, T: float, gamma_max: float, v_lo: float, v_hi: float
                 ) -> float | None:
    """The least speed in ``[v_lo, v_hi]`` that can make the depth change ``dz`` in ``T``
    at a cruise pitch up to ``gamma_max`` (None if none): ``v S(gamma_top) >= |dz|``."""
    top = min(gamma_max, 0.5 * q * T)
    height = _shape(top, q, T)[1]
    if dz == 0.0:
        return v_lo
    if height <= 0.0:
        return None
    v = max(v_lo, abs(dz) / height * (1 + 1e-9))
    return v if v <= v_hi else None


def _bisect(f: Callable[[float], float | None], lo: float, hi: float) -> float:
    """A root of ``f`` between ``lo`` (``f <= 0`` or None) and ``hi`` (``f >= 0``) to
    1e-12 relative; None counts as negative (too slow for the depth change)."""
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        value = f(mid)
        if value is None or value < 0:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-12 * hi:
            break
    return hi
