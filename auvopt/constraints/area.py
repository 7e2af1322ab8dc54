"""The operating area: a convex polygon in the horizontal plane and a depth band.

The vehicle must stay inside the polygon with vertices ``a_1 .. a_m`` [m] and between
the depths ``z_min <= z <= z_max`` [m] (positive down). For a convex polygon "inside" is
the intersection of the half-planes of its edges, each linear in ``p``::

    d_i(p) = n_i . (p_xy - a_i) >= 0,   i = 1 .. m

with ``n_i`` the unit inward normal of the edge ``a_i -> a_{i+1}``; ``d_i`` is the signed
distance [m] of ``p`` to the edge's line. The planner enforces these (and the depth
rows); the verifier the exact signed distance to the polygon's boundary.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.constraints.base import Constraint
from auvopt.errors import InvalidInput
from auvopt.waypoint import finite_number

if TYPE_CHECKING:
    from auvopt.environment.geo import GeoFrame

__all__ = ["OperatingArea"]

FloatArray = NDArray[np.float64]

#: a turn whose sine is below this (relative) counts as straight, not reflex
STRAIGHT = 1e-9


def _vertex_array(polygon: object, frame: GeoFrame | None) -> FloatArray:
    """The polygon's vertices ``(m, 2)`` [m] (projected with ``frame`` from ``(lat, lon)``
    [deg]), a repeated last vertex dropped; at least 3, all finite."""
    what = "(lat, lon) pairs [deg]" if frame is not None else "(x, y) vertices [m]"
    try:
        raw = np.asarray(polygon, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidInput(f"polygon must be a sequence of {what}, got {polygon!r}") from None
    if raw.ndim != 2 or raw.shape[1] != 2:
        raise InvalidInput(f"polygon must be a sequence of {what}, got shape {raw.shape}")
    bad = ~np.isfinite(raw)
    if bad.any():
        i = int(np.argwhere(bad)[0][0])
        raise InvalidInput(f"polygon[{i}] must be finite, got {tuple(raw[i].tolist())}")
    if len(raw) > 1 and np.array_equal(raw[0], raw[-1]):
        raw = raw[:-1]  # a closed ring
    if len(raw) < 3:
        raise InvalidInput(f"polygon needs >= 3 distinct vertices, got {len(raw)}")
    if frame is None:
        return raw
    if not callable(getattr(frame, "to_local", None)):
        raise InvalidInput(f"frame must be an auvopt.GeoFrame, got {type(frame).__name__}")
    x, y = frame.to_local(raw[:, 0], raw[:, 1])
    return np.column_stack([x, y]).astype(np.float64)


def _check_distinct(v: FloatArray) -> None:
    """InvalidInput naming the first two vertices that coincide."""
    for i in range(len(v)):
        same = np.all(v[i + 1:] == v[i], axis=1)
        if same.any():
            j = i + 1 + int(np.argmax(same))
            raise InvalidInput(f"polygon vertices {i} and {j} coincide at "
                               f"({v[i, 0]:g}, {v[i, 1]:g}): the polygon is degenerate")


def signed_area(v: FloatArray) -> float:
    """The shoelace area ``(1/2) sum_i (x_i y_{i+1} - x_{i+1} y_i)`` [m^2] of the ring
    ``v`` ``(m, 2)``: positive counter-clockwise."""
    w = np.roll(v, -1, axis=0)
    return 0.5 * float(np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]))


def _check_convex(v: FloatArray, orientation: float) -> None:
    """InvalidInput naming the first reflex vertex of the ring ``v`` (orientation
    ``+1`` counter-clockwise, ``-1`` clockwise), or a ring that winds more than once.

    At vertex ``i`` the turn from ``e_in = a_i - a_{i-1}`` to ``e_out = a_{i+1} - a_i``
    has ``sin = (e_in x e_out) / (|e_in| |e_out|)``; a convex ring turns the polygon's
    way at every vertex (``orientation * sin >= 0``; a straight vertex is allowed, a
    turn back is not) and its turns add up to one full turn.
    """
    e_out = np.roll(v, -1, axis=0) - v
    e_in = np.roll(e_out, 1, axis=0)
    cross = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
    dot = np.sum(e_in * e_out, axis=1)
    scale = np.linalg.norm(e_in, axis=1) * np.linalg.norm(e_out, axis=1)
    sine = orientation * cross / scale
    reflex = (sine < -STRAIGHT) | ((sine <= STRAIGHT) & (dot < 0.0))
    if reflex.any():
        i = int(np.argmax(reflex))
        raise InvalidInput(f"polygon must be convex: vertex {i} at ({v[i, 0]:g}, {v[i, 1]:g}) "
                           f"is reflex")
    turns = float(np.sum(np.arctan2(orientation * cross, dot))) / (2.0 * math.pi)
    if turns > 1.0 + 1e-6:
        raise InvalidInput(f"polygon must be convex: it winds {turns:.0f} times round "
                           f"(a self-intersecting star)")


def _depths(min_depth: object, max_depth: object) -> tuple[float, float]:
    """``(z_min, z_max)`` [m] with ``0 <= z_min < z_max <= inf``."""
    lo = finite_number("min_depth", min_depth)
    if lo < 0.0:
        raise InvalidInput(f"min_depth must be >= 0 m (depth, positive down), got {lo:g}")
    if isinstance(max_depth, (bool, np.bool_)) or not isinstance(max_depth, (int, float)):
        raise InvalidInput(f"max_depth must be a real number or inf, got {max_depth!r}")
    hi = float(max_depth)
    if math.isnan(hi) or hi <= lo:
        raise InvalidInput(f"max_depth must be > min_depth = {lo:g} m, got {hi:g}")
    return lo, hi


def _segment_distance(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Euclidean distance [m] of points ``p`` ``(n, 2)`` to every segment ``a_j b_j``
    (``(m, 2)`` each): ``|p - a - s (b - a)|`` with
    ``s = clip((p - a).(b - a) / |b - a|^2, 0, 1)``; shape ``(n, m)``."""
    ab = b - a
    ap = p[:, None, :] - a[None, :, :]
    s = np.clip(np.sum(ap * ab[None], axis=2) / np.sum(ab * ab, axis=1)[None], 0.0, 1.0)
    out: FloatArray = np.linalg.norm(ap - s[:, :, None] * ab[None], axis=2)
    return out


def _inside(p: FloatArray, v: FloatArray) -> NDArray[np.bool_]:
    """The even-odd (ray crossing) test of points ``p`` ``(n, 2)`` against the ring ``v``:
    a horizontal ray to ``+x`` crosses the boundary an odd number of times."""
    a, b = v, np.roll(v, -1, axis=0)
    x, y = p[:, 0:1], p[:, 1:2]
    straddles = (a[None, :, 1] > y) != (b[None, :, 1] > y)
    dy = np.where(b[:, 1] == a[:, 1], 1.0, b[:, 1] - a[:, 1])[None]
    x_cross = a[None, :, 0] + (y - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) / dy
    crossings = np.sum(straddles & (x < x_cross), axis=1)
    out: NDArray[np.bool_] = crossings % 2 == 1
    return out


class OperatingArea(Constraint):
    """Stay inside a convex polygon and a depth band.

    Symbolic rows (linear in ``p``) [m]: the signed distance to every edge's line ::

        d_i = n_i . (p_xy - a_i),   i = 0 .. m-1   (n_i the unit inward normal)

    then ``z - z_min`` and, when ``z_max`` is finite, ``z_max - z``. For a convex polygon
    ``min_i d_i >= 0`` iff the point is inside, and inside ``min_i d_i`` is the distance
    to the boundary.

    Clearance columns [m]: 0, the exact signed distance to the polygon's boundary
    (the distance to the nearest edge segment, positive inside, negative outside);
    1, ``z - z_min``; 2, ``z_max - z`` (only when ``z_max`` is finite).

    Parameters
    ----------
    polygon : sequence of (x, y)
        At least 3 vertices [m] in either orientation, open or closed (a repeated last
        vertex is dropped); with ``frame``, ``(lat, lon)`` pairs [deg] projected by it.
        The polygon must be convex and not degenerate.
    min_depth : float
        ``z_min >= 0`` [m]; 0 (the surface) by default.
    max_depth : float
        ``z_max > z_min`` [m]; ``inf`` (no floor) by default.
    frame : GeoFrame or None
        Projects a ``(lat, lon)`` polygon onto the plane (:class:`~auvopt.GeoFrame`).
    name : str
        Label in violations and plots.

    Attributes
    ----------
    tolerance : float
        ``1e-6 max(1, max |vertex coordinate|)`` [m].

    Raises
    ------
    InvalidInput
        For fewer than 3 vertices, coinciding vertices, zero area, a reflex vertex (named),
        or a bad depth band.
    """

    def __init__(self, polygon: Sequence[Sequence[float]] | ArrayLike, min_depth: float = 0.0,
                 max_depth: float = math.inf, frame: GeoFrame | None = None,
                 name: str = "operating_area") -> None:
        if not isinstance(name, str):
            raise InvalidInput(f"OperatingArea.name must be a str, got {name!r}")
        self.name = name
        v = _vertex_array(polygon, frame)
        _check_distinct(v)
        area = signed_area(v)
        extent = float(np.max(np.abs(v - v.mean(axis=0))))
        if abs(area) <= 1e-12 * extent**2:
            raise InvalidInput(f"polygon has zero area ({area:g} m^2): its vertices are "
                               f"collinear")
        orientation = 1.0 if area > 0.0 else -1.0
        _check_convex(v, orientation)
        self.min_depth, self.max_depth = _depths(min_depth, max_depth)
        v.setflags(write=False)
        self._vertices = v
        self.area = abs(area)
        edges = np.roll(v, -1, axis=0) - v
        normals = orientation * np.column_stack([-edges[:, 1], edges[:, 0]])
        self._normals = normals / np.linalg.norm(edges, axis=1)[:, None]
        self.tolerance = 1e-6 * max(1.0, float(np.max(np.abs(v))))

    @property
    def vertices(self) -> FloatArray:
        """The polygon's vertices ``(m, 2)`` [m] in the given order, not closed."""
        return self._vertices.copy()

    def symbolic(self, p: ca.SX, t: ca.SX) -> ca.SX:
        """Column of ``m`` edge distances [m], then ``z - z_min`` and ``z_max - z`` (when
        finite) [m]; ``t`` is unused."""
        rows = [float(n[0]) * (p[0] - float(a[0])) + float(n[1]) * (p[1] - float(a[1]))
                for n, a in zip(self._normals, self._vertices)]
        rows.append(p[2] - self.min_depth)
        if math.isfinite(self.max_depth):
            rows.append(self.max_depth - p[2])
        out: ca.SX = ca.vertcat(*rows)
        return out

    def horizontal_clearance(self, xy: ArrayLike) -> FloatArray:
        """The exact signed distance [m] of points ``(n, 2)`` to the boundary: positive
        inside, negative outside, 0 on it."""
        q = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        v = self._vertices
        d = np.min(_segment_distance(q, v, np.roll(v, -1, axis=0)), axis=1)
        out: FloatArray = np.where(_inside(q, v), d, -d)
        return out

    def clearance(self, p: FloatArray, t: FloatArray) -> FloatArray:
        """Shape ``(n, 2)``, or ``(n, 3)`` with a finite ``z_max``: the signed boundary
        distance, ``z - z_min`` and ``z_max - z`` [m]."""
        q = np.asarray(p, dtype=np.float64).reshape(-1, 3)
        cols = [self.horizontal_clearance(q[:, :2]), q[:, 2] - self.min_depth]
        if math.isfinite(self.max_depth):
            cols.append(self.max_depth - q[:, 2])
        return np.column_stack(cols)

    def contains(self, p: ArrayLike) -> NDArray[np.bool_]:
        """True for points inside: ``(n, 2)`` the polygon (boundary included), ``(n, 3)``
        also the depth band."""
        q = np.asarray(p, dtype=np.float64)
        if q.ndim != 2 or q.shape[1] not in (2, 3):
            raise InvalidInput(f"points must have shape (n, 2) or (n, 3), got {q.shape}")
        if q.shape[1] == 2:
            inside: NDArray[np.bool_] = self.horizontal_clearance(q) >= 0.0
            return inside
        out: NDArray[np.bool_] = np.all(self.clearance(q, np.zeros(len(q))) >= 0.0, axis=1)
        return out

    def repair(self, points: FloatArray, times: FloatArray
               ) -> tuple[FloatArray, NDArray[np.bool_]]:
        """The guess's nodes outside the polygon moved towards its centroid until they are
        inside (by bisection on the straight line), and into the depth band; active: all."""
        pts = np.array(points, dtype=np.float64).reshape(-1, 3)
        centre = self._vertices.mean(axis=0)  # inside: the polygon is convex
        out = self.horizontal_clearance(pts[:, :2]) < 0.0
        lo, hi = np.zeros(int(out.sum())), np.ones(int(out.sum()))
        for _ in range(50):  # the largest share of the way to the centre still outside
            mid = 0.5 * (lo + hi)
            q = pts[out, :2] + (centre - pts[out, :2]) * mid[:, None]
            inside = self.horizontal_clearance(q) > 0.0
            hi, lo = np.where(inside, mid, hi), np.where(inside, lo, mid)
        pts[out, :2] += (centre - pts[out, :2]) * np.minimum(1.0, 1.1 * hi)[:, None]
        top = self.min_depth
        bottom = self.max_depth if math.isfinite(self.max_depth) else math.inf
        pts[:, 2] = np.clip(pts[:, 2], top, bottom)
        return pts, np.ones(len(pts), dtype=bool)

    def depth_band(self) -> tuple[float, float]:
        """``(min_depth, max_depth)`` [m]."""
        return self.min_depth, self.max_depth

    def outline(self) -> list[FloatArray]:
        """The closed polygon ``(m + 1, 2)`` [m]."""
        return [np.vstack([self._vertices, self._vertices[:1]])]

    @property
    def key(self) -> tuple[Any, ...]:
        """``("OperatingArea", vertices, z_min, z_max)``."""
        return ("OperatingArea", tuple(map(tuple, self._vertices.tolist())), self.min_depth,
                self.max_depth)
