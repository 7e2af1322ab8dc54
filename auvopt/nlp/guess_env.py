"""The initial guess in an environment: the baseline's path moved clear of the seabed and
around no-go zones, with the water-relative controls a current implies.

The baseline plans in still water over no terrain; its path is only a guess here:

- *seabed*: every node deeper than ``floor(x, y) - margin`` is lifted to it (not above the
  surface); the margin is 2 % of the mission's length scale, at least 0.5 m;
- *zones*: nodes within 1.2 outer radii of a zone's axis (at a depth the zone covers) are
  moved, at the same along-track position, onto that circle, on the side of the axis the
  leg passes (the nearer side; :class:`Guess` ``zone_side=1`` takes the far side);
- *around high ground* (:class:`Guess` ``seabed_around``, a later try): the nodes of a leg
  below the floor are first treated as one circular obstacle (their horizontal centroid,
  radius their largest distance from it) and detoured like a zone;
- *round land* (:class:`Guess` ``water``, on in every guess): a leg whose straight path
  crosses land (:func:`~auvopt.environment.water.crosses_land`: a floor shallower than
  0.5 m, which no lift clears) has its nodes moved onto the shortest path through water
  (:func:`~auvopt.environment.water.water_path`) at the same along-track fraction (arc
  length), before the zones and the lift; the times stay the baseline's (the NLP sets
  the speeds, so a path too long for the leg's time at ``max_speed`` is left to it);
- the yaw of moved nodes follows the new path (central differences), keeping the
  baseline's winding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from auvopt.environment import Environment
from auvopt.environment.water import LAND_CLEARANCE, crosses_land, water_path
from auvopt.environment.zones import Cylinder, Sphere, Zone

__all__ = ["STRAIGHT", "Guess", "clear_path", "crab_yaw", "follow_path_yaw", "midpoint_current"]

FloatArray = NDArray[np.float64]
DETOUR = 1.2    # detour radius / zone outer radius


@dataclass(frozen=True)
class Guess:
    """Which way the initial guess goes past obstacles.

    Attributes
    ----------
    zone_side : int
        0: each zone on the side the straight path passes it; 1: the far side.
    seabed_around : bool
        Go around high ground (horizontally) instead of over it.
    water : bool
        Route a leg whose straight path crosses land along the shortest path through
        water.
    """

    zone_side: int = 0
    seabed_around: bool = False
    water: bool = True


#: the first guess: zones on the nearer side, over high ground
STRAIGHT = Guess()


def midpoint_current(env: Environment | None, pos: FloatArray, times: FloatArray
                     ) -> FloatArray:
    """The current at each chord's midpoint (space and time), shape (N, 3) [m/s]."""
    n = len(pos) - 1
    if env is None or env.current is None:
        return np.zeros((n, 3))
    mid = 0.5 * (pos[1:] + pos[:-1])
    return np.asarray(env.current.velocity(mid, 0.5 * (times[1:] + times[:-1])), dtype=float)


def _lift(env: Environment, pos: FloatArray, margin: float) -> FloatArray:
    floor = np.asarray(env.floor(pos[:, :2]), dtype=float)
    target = np.maximum(floor - margin, 0.0)
    out: FloatArray = np.array(pos, dtype=float)
    out[:, 2] = np.where(pos[:, 2] > target, target, pos[:, 2])
    return out


def _covers_depth(zone: Zone, z: FloatArray) -> NDArray[np.bool_]:
    """The depths ``z`` at which a detour around ``zone`` is needed (every depth for a
    zone other than a sphere or a depth-limited cylinder)."""
    if isinstance(zone, Sphere):
        out: NDArray[np.bool_] = np.abs(z - zone.z) < DETOUR * zone.outer_radius
        return out
    if not isinstance(zone, Cylinder):
        return np.ones(z.shape, dtype=bool)
    lo = -math.inf if zone.z_min is None else zone.z_min - zone.margin
    hi = math.inf if zone.z_max is None else zone.z_max + zone.margin
    return (z >= lo) & (z <= hi)


def _detour(zone: Zone, pos: FloatArray, a: FloatArray, b: FloatArray,
            side: int) -> FloatArray:
    """Move the nodes of one leg (``a -> b``) that come near ``zone`` onto its detour arc."""
    c = np.asarray(zone.center_xy, dtype=float)
    chord = b[:2] - a[:2]
    length = float(np.hypot(*chord))
    direction = chord / length if length > 0 else np.array([1.0, 0.0])
    normal = np.array([-direction[1], direction[0]])
    offset = float(np.dot(a[:2] - c, normal))        # where the leg passes the axis
    n = normal * (1.0 if offset >= 0 else -1.0) * (1.0 if side == 0 else -1.0)
    radius = DETOUR * zone.outer_radius
    rel = pos[:, :2] - c
    along = rel @ direction
    near = (np.hypot(rel[:, 0], rel[:, 1]) < radius) & (np.abs(along) < radius)
    near &= _covers_depth(zone, pos[:, 2])
    out: FloatArray = np.array(pos, dtype=float)
    across = np.sqrt(np.maximum(radius**2 - along**2, 0.0))
    moved = c + along[:, None] * direction + across[:, None] * n
    out[near, :2] = moved[near]
    return out


def _high_ground(env: Environment, pos: FloatArray, margin: float) -> Cylinder | None:
    """The nodes below the floor as one circular obstacle (None when there are none)."""
    floor = np.asarray(env.floor(pos[:, :2]), dtype=float)
    blocked = pos[:, 2] > floor - margin
    if not np.any(blocked):
        return None
    c = pos[blocked, :2].mean(axis=0)
    radius = float(np.max(np.hypot(*(pos[blocked, :2] - c).T))) + margin
    return Cylinder(float(c[0]), float(c[1]), radius=max(radius, margin))


def _along_water(env: Environment, pos: FloatArray, first: int, last: int) -> bool:
    """Move the inner nodes of the leg ``first -> last`` onto the water path when its
    straight path crosses land, at the same along-track fraction; whether they moved."""
    a, b = pos[first], pos[last]
    if last <= first + 1 or not crosses_land(env, a, b):
        return False
    path = water_path(env, a, b)
    if path is None:  # no route found: the straight guess stays (the proofs come first)
        return False
    chord = b[:2] - a[:2]
    span = float(np.dot(chord, chord))
    inner = pos[first + 1:last]
    f = (inner[:, :2] - a[:2]) @ chord / span if span > 0 else np.linspace(
        0.0, 1.0, last - first + 1)[1:-1]
    pos[first + 1:last, :2] = path.at_fraction(f)
    return True


#: rounds of the constraints' repairs (alternating projections onto their sets)
REPAIR_ROUNDS = 20


def _repaired(env: Environment, pos: FloatArray, times: FloatArray) -> FloatArray:
    """A leg's nodes (its waypoints first and last, which stay) with the inner ones moved
    by the constraints' :meth:`~auvopt.constraints.Constraint.repair` hooks (in turn,
    :data:`REPAIR_ROUNDS` times: for convex sets the alternating projections approach
    their intersection); the nodes no constraint applies to move by the displacement
    interpolated in time between the active nodes and the waypoints."""
    inner = np.array(pos[1:-1], dtype=float)
    t_in = times[1:-1]
    active = np.zeros(len(inner), dtype=bool)
    for _ in range(REPAIR_ROUNDS):
        changed = False
        for c in env.constraints:
            fixed = c.repair(inner, t_in)
            if fixed is None:
                continue
            new, mask = np.asarray(fixed[0], dtype=float), np.asarray(fixed[1], dtype=bool)
            changed |= bool(np.any(np.abs(new - inner) > 1e-9))
            inner, active = new, active | mask
        if not changed:
            break
    out = np.array(pos, dtype=float)
    if not np.any(active):
        return out
    shift = inner - pos[1:-1]
    ts = np.concatenate([times[:1], t_in[active], times[-1:]])
    ds = np.vstack([np.zeros(3), shift[active], np.zeros(3)])
    moved = np.column_stack([np.interp(t_in, ts, ds[:, j]) for j in range(3)])
    out[1:-1] = np.where(active[:, None], inner, pos[1:-1] + moved)
    return out


def clear_path(env: Environment | None, pos: FloatArray, leg_ends: list[tuple[int, int]],
               length_scale: float, guess: Guess | None = None,
               times: FloatArray | None = None) -> FloatArray:
    """The guess path (absolute positions, shape (N+1, 3)) clear of the seabed and zones,
    and moved by the constraints' repairs (``_repaired``; needs the node ``times``).

    ``leg_ends``: node index ranges ``(first, last)`` of each leg; the nodes at the ends
    (mission waypoints) are never moved.
    """
    if env is None:
        return pos
    guess = guess or STRAIGHT
    out: FloatArray = np.array(pos, dtype=float)
    margin = max(0.5, 0.02 * length_scale)
    for first, last in leg_ends:
        inner = slice(first + 1, last)
        if env.constraints and times is not None and last > first + 1:
            leg = slice(first, last + 1)
            out[leg] = _repaired(env, out[leg], np.asarray(times, dtype=float)[leg])
        routed = env.seabed is not None and guess.water and _along_water(env, out, first, last)
        for zone in env.zones:
            out[inner] = _detour(zone, out[inner], out[first], out[last], guess.zone_side)
        if env.seabed is None:
            continue
        around = guess.seabed_around and not routed
        mount = _high_ground(env, out[inner], margin) if around else None
        if mount is not None:
            out[inner] = _detour(mount, out[inner], out[first], out[last], 0)
        # a routed leg runs in water deep enough for it: a lift by the mission-wide margin
        # would only take it to the surface
        out[inner] = _lift(env, out[inner], LAND_CLEARANCE if routed else margin)
    return out


def crab_yaw(pos: FloatArray, current: FloatArray, h: FloatArray, yaw: FloatArray
             ) -> FloatArray:
    """Node yaws along the guess's velocity through the water (chord ``k``'s for node
    ``k``, the last chord's for the last node), unwrapped near ``yaw``; the start yaw,
    and nodes of chords without horizontal water motion, keep ``yaw``."""
    water = np.diff(pos, axis=0) / h[:, None] - current
    heading = np.arctan2(water[:, 1], water[:, 0])
    moving = np.hypot(water[:, 0], water[:, 1]) > 1e-9
    node_heading = np.append(heading, heading[-1])
    node_moving = np.append(moving, moving[-1])
    node_moving[0] = False
    step = np.mod(node_heading - yaw + math.pi, 2 * math.pi) - math.pi
    out: FloatArray = np.where(node_moving, yaw + step, yaw)
    return out


def follow_path_yaw(pos: FloatArray, yaw: FloatArray, moved: NDArray[np.bool_]) -> FloatArray:
    """Yaw of moved nodes along the path's central difference, unwrapped near ``yaw``."""
    out: FloatArray = np.array(yaw, dtype=float)
    d = np.zeros_like(pos[:, :2])
    d[1:-1] = pos[2:, :2] - pos[:-2, :2]
    d[-1] = pos[-1, :2] - pos[-2, :2]
    heading = np.arctan2(d[:, 1], d[:, 0])
    step = np.mod(heading - yaw + math.pi, 2 * math.pi) - math.pi
    use = moved & (np.hypot(d[:, 0], d[:, 1]) > 1e-9)
    use[0] = False  # the start heading is fixed
    out[use] = yaw[use] + step[use]
    return out
