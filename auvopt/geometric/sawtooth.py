"""Saw-tooth transits of a glider: straight glides at one angle and speed, down and up.

A leg from depth ``z0`` to ``z1`` over the horizontal distance ``h`` in the time ``T`` is
flown as ``m`` straight glides of alternating sign (dive, climb, ...) at one path angle
``theta`` and one speed ``V``, along the leg's heading (``docs/models.md`` §5.2):

- the horizontal speed is ``V cos(theta) = h / T``, so ``V = h / (T cos(theta))``;
- the glides' vertical travel adds up to ``Z = h tan(theta)``;
- their turning points lie in the depth band ``[a, b]`` (the envelope less a margin,
  widened to hold the leg's own ends); dives turn at one depth ``D``, climbs at one
  depth ``U``, so the travel ``2 n_D D - 2 n_U U - z0 +- z1`` is linear in them, and the
  pair is chosen on the segment from the least excursion to the band's edges that makes
  it ``Z``;
- ``V`` must lie in the glide-speed range at ``theta`` (no stall, ``V <= max_speed``,
  ``|B| <= max_buoyancy``: :func:`auvopt.vehicle.power.glide_speed_range`).

Among the angles of a grid over ``[min_pitch, max_pitch]`` where such glides exist, the
least energy ``|B(V, theta)| Z`` wins; the number of glides is the fewest that reach the
travel (or the number asked for). Every bound then holds by construction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from auvopt.vehicle.params import GliderParams
from auvopt.vehicle.power import glide_buoyancy, glide_speed_range

__all__ = ["ANGLES", "Glides", "band_of", "earliest_duration", "leg_glides"]

ANGLES = 48        #: glide angles tried, evenly over [min_pitch, max_pitch]
MAX_GLIDES = 400   #: most glides in one leg
_SPEED_SLACK = 1e-6  # keep V this far (relative) inside its feasible range


@dataclass(frozen=True)
class Glides:
    """A leg flown as straight glides at one angle and speed.

    Attributes
    ----------
    angle : float
        Glide angle ``|theta|`` [rad].
    speed : float
        Speed through the water ``V`` [m/s].
    depths : tuple of float
        ``z`` at the leg's start, at every turning point and at its end [m].
    """

    angle: float
    speed: float
    depths: tuple[float, ...]

    @property
    def count(self) -> int:
        """Number of glides."""
        return len(self.depths) - 1

    @property
    def travel(self) -> float:
        """Vertical travel ``Z`` [m]."""
        return float(np.sum(np.abs(np.diff(self.depths))))


def _angles(g: GliderParams) -> np.ndarray:
    return np.linspace(g.min_pitch, g.max_pitch, ANGLES)


def band_of(max_depth: float, z0: float, z1: float, floor: float | None = None,
            top: float = 0.0) -> tuple[float, float]:
    """The depth band of the turning points [m]: ``[top + margin, max_depth - margin]``
    (the margin 0.5 % of ``max_depth``), not below ``floor`` less the margin, widened to
    hold ``z0`` and ``z1``."""
    margin = 0.005 * max_depth
    bottom = max_depth - margin if floor is None else min(max_depth, floor) - margin
    return min(top + margin, z0, z1), max(bottom, z0, z1)


def _turns(m: int, sign: int, z0: float, z1: float, band: tuple[float, float],
           travel: float) -> tuple[float, ...] | None:
    """Depths of the ``m - 1`` turning points of ``m`` alternating glides, the first of
    sign ``sign``, with vertical travel ``travel`` inside ``band``; None if none."""
    a, b = band
    if sign < 0:  # a climb first is a dive first of the mirrored depths
        out = _turns(m, 1, -z0, -z1, (-b, -a), travel)
        return None if out is None else tuple(-d for d in out)
    if m == 1:
        return () if z1 > z0 and math.isclose(z1 - z0, travel, rel_tol=1e-9) else None
    # turning points D (after a dive) and U (after a climb) alternate, D first
    n_d, n_u = m // 2, (m - 1) // 2
    last_dive = m % 2 == 1
    # the least excursion: D just below the start (and the end, if a climb ends the leg),
    # U just above D (and the end, if a dive ends it)
    d_min = z0 if last_dive else max(z0, z1)
    u_max = min(z1, d_min) if last_dive else d_min
    if not d_min < b or (n_u > 0 and not a < u_max):
        return None

    def total(d: float, u: float) -> float:
        return 2 * n_d * d - 2 * n_u * u - z0 + (z1 if last_dive else -z1)

    lo, hi = total(d_min, u_max), total(b, a)
    if not lo < travel <= hi:
        return None
    lam = (travel - lo) / (hi - lo)
    d, u = d_min + lam * (b - d_min), u_max - lam * (u_max - a)
    return tuple(d if k % 2 == 0 else u for k in range(m - 1))


def _glides_at(g: GliderParams, max_speed: float, angle: float, h: float, z0: float,
               z1: float, duration: float, band: tuple[float, float],
               count: int | None) -> Glides | None:
    """The glides of one angle, or None when the speed or the band rules it out."""
    speed = h / (duration * math.cos(angle))
    v_lo, v_hi = glide_speed_range(g, max_speed, angle)
    if not v_lo * (1 + _SPEED_SLACK) <= speed <= v_hi * (1 - _SPEED_SLACK):
        return None
    travel = h * math.tan(angle)
    counts = range(1, MAX_GLIDES + 1) if count is None else (count,)
    for m in counts:
        for sign in (1, -1):
            turns = _turns(m, sign, z0, z1, band, travel)
            if turns is not None:
                return Glides(angle, speed, (z0, *turns, z1))
    return None


def leg_glides(g: GliderParams, max_speed: float, h: float, z0: float, z1: float,
               duration: float, band: tuple[float, float], count: int | None = None
               ) -> Glides | None:
    """The least-energy saw-tooth of one leg (see the module docstring).

    Parameters
    ----------
    g : GliderParams
    max_speed : float
        Bound on ``V`` [m/s].
    h : float
        Horizontal distance [m], > 0.
    z0, z1 : float
        Depths at the leg's ends [m].
    duration : float
        Time of the leg's glides [s], > 0.
    band : tuple of float
        ``(a, b)``: the shallowest and deepest turning point allowed [m]
        (:func:`band_of`).
    count : int, optional
        Number of glides; default the fewest that reach the travel.

    Returns
    -------
    Glides or None
        None when no angle of the grid gives feasible glides.
    """
    if not (h > 0 and duration > 0):
        return None
    best: tuple[float, Glides] | None = None
    for angle in _angles(g):
        glides = _glides_at(g, max_speed, float(angle), h, z0, z1, duration, band, count)
        if glides is None:
            continue
        energy = abs(glide_buoyancy(g, glides.speed, glides.angle)) * glides.travel
        if best is None or energy < best[0]:
            best = (energy, glides)
    return None if best is None else best[1]


def earliest_duration(g: GliderParams, max_speed: float, h: float, z0: float, z1: float,
                      band: tuple[float, float]) -> float:
    """The shortest leg time [s] of a saw-tooth on the angle grid (``inf`` if none): at
    each angle steep enough for the depth change, ``V = v_hi(theta)``, so
    ``T = h / (v_hi(theta) cos(theta))``."""
    best = math.inf
    for angle in _angles(g):
        a = float(angle)
        if h * math.tan(a) < abs(z1 - z0):
            continue
        v_hi = glide_speed_range(g, max_speed, a)[1]
        if not v_hi > 0:
            continue
        t = h / (v_hi * (1 - 2 * _SPEED_SLACK) * math.cos(a))
        if _glides_at(g, max_speed, a, h, z0, z1, t, band, None) is not None:
            best = min(best, t)
    return best
