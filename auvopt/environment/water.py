"""Routing round land: the shortest horizontal path through water deep enough for a leg,
and the proof that none exists (``docs/environment.md`` §4.1).

- :func:`water_path`: a grid search (8-connected Dijkstra, ``scipy.sparse.csgraph``) on
  an occupancy grid over the leg's bounding box and a margin, then a line-of-sight
  shortcut (string pulling) checked against the seabed itself: a short polyline of water
  waypoints. At most :data:`MAX_NODES` grid nodes per search.
- :func:`crosses_land`: whether a straight leg crosses ground too shallow to fly over at
  the surface (what lifting a guess cannot clear).
- :func:`land_proof`: for a :class:`~auvopt.environment.GriddedSeabed`, a rigorous
  statement that two waypoints are separated by ground where the floor is above the
  surface everywhere (the B-spline's convex-hull bound on each knot cell).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage, sparse
from scipy.sparse import csgraph

from auvopt.environment._bspline import _coefficients, not_a_knot
from auvopt.environment._checks import FloatArray
from auvopt.environment.environment import LAND_CLEARANCE, Environment
from auvopt.environment.seabed import GriddedSeabed

__all__ = ["LAND_CLEARANCE", "MAX_NODES", "LandProof", "WaterPath", "crosses_land",
           "land_proof", "water_path"]

#: most nodes of one grid search (about 500 x 500): the bound on a search's work
MAX_NODES = 250_000
#: grid nodes per box side for an analytic seabed (before the cap)
ANALYTIC_NODES = 400
#: how often a search's box is doubled when no path is found
GROW = 3
#: cells of clearance the search keeps from shallow water where it can
BUFFER_CELLS = 2
#: most seabed grid cells the proof examines (the coefficient solve is per axis)
PROOF_CELLS = 4_000_000
#: slack of the proof [m]: the verifier's own (``docs/environment.md`` §7)
PROOF_TOL = 1e-6

BoolArray = NDArray[np.bool_]

#: each gridded seabed's cell bounds, computed once: ``plan`` proves a mission before its
#: relaxed solve and again before the full one, and sweeps and re-plans prove each call
_BOUNDS: weakref.WeakKeyDictionary[GriddedSeabed, tuple[FloatArray, list[FloatArray]]] = (
    weakref.WeakKeyDictionary())


@dataclass(frozen=True)
class WaterPath:
    """A horizontal route through water.

    Attributes
    ----------
    points : ndarray, shape (k, 2)
        Polyline ``(x, y)`` [m] from the leg's start to its end (both included).
    length : float
        Its length [m].
    depth : float
        The depth [m] the water along it is deep enough for: ``floor - margin >= depth``
        at every checked point away from the two ends.
    spacing : float
        The search grid's spacing [m].
    """

    points: FloatArray
    length: float
    depth: float
    spacing: float

    def at_fraction(self, f: ArrayLike) -> FloatArray:
        """Points ``(n, 2)`` [m] at arc-length fractions ``f`` in ``[0, 1]`` of the path."""
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(self.points, axis=0).T))])
        target = np.clip(np.asarray(f, dtype=float), 0.0, 1.0) * s[-1]
        return np.column_stack([np.interp(target, s, self.points[:, j]) for j in range(2)])


@dataclass(frozen=True)
class LandProof:
    """Why no path through water joins two waypoints (see :func:`land_proof`).

    Attributes
    ----------
    leg : int
        The leg (waypoint ``leg`` to ``leg + 1``).
    deepest : float
        The bound [m] on the seabed depth of the separating cells that border the
        enclosed water: nowhere deeper than this (negative: above the surface).
    message : str
        The proof in words, with its numbers.
    """

    leg: int
    deepest: float
    message: str


def _floor(env: Environment, xy: FloatArray) -> FloatArray:
    return np.asarray(env.floor(xy), dtype=float)


def _spacing(env: Environment) -> float | None:
    """The finest node spacing [m] of a gridded seabed, None for an analytic one."""
    bed = env.seabed
    if not isinstance(bed, GriddedSeabed):
        return None
    return float(min(np.min(np.diff(bed.x)), np.min(np.diff(bed.y))))


def crosses_land(env: Environment, a: ArrayLike, b: ArrayLike,
                 clearance: float = LAND_CLEARANCE) -> bool:
    """Whether the straight leg ``a -> b`` (horizontal parts used) crosses land.

    Land here is where ``floor(x, y) = h - min_altitude < clearance`` [m]: even at the
    surface the vehicle would keep less than ``clearance`` of water under it, so lifting
    the path cannot clear it. Sampled every quarter of a gridded seabed's spacing (1/500
    of the leg for an analytic one), between 50 and 20 000 samples.

    Parameters
    ----------
    env : Environment
    a, b : array_like, shape (2,) or (3,)
        The leg's ends [m].
    clearance : float
        Water to keep at the surface [m].
    """
    p, q = np.asarray(a, dtype=float)[:2], np.asarray(b, dtype=float)[:2]
    if env.seabed is None:
        return False
    d = float(np.hypot(*(q - p)))
    step = _spacing(env)
    step = d / 500 if step is None else step / 4
    n = int(np.clip(math.ceil(d / max(step, 1e-9)), 50, 20_000))
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    return bool(np.min(_floor(env, p + s * (q - p))) < clearance)


@dataclass(frozen=True)
class _Grid:
    """A regular lattice of nodes ``(x0 + i d, y0 + j d)`` with the water it holds."""

    x0: float
    y0: float
    d: float
    shape: tuple[int, int]
    floor: FloatArray        # (nx, ny) floor at the nodes [m]

    def nodes(self) -> FloatArray:
        i, j = np.indices(self.shape)
        return np.column_stack([self.x0 + i.ravel() * self.d, self.y0 + j.ravel() * self.d])

    def index(self, xy: FloatArray) -> NDArray[np.intp]:
        """Flat index of the nearest node to each point ``(n, 2)``."""
        i = np.clip(np.rint((xy[:, 0] - self.x0) / self.d), 0, self.shape[0] - 1)
        j = np.clip(np.rint((xy[:, 1] - self.y0) / self.d), 0, self.shape[1] - 1)
        out: NDArray[np.intp] = (i * self.shape[1] + j).astype(np.intp)
        return out


def _box(env: Environment, p: FloatArray, q: FloatArray, pad: float
         ) -> tuple[FloatArray, FloatArray]:
    """The leg's bounding box grown by ``pad`` [m], inside a gridded seabed's extent
    (beyond it the data only repeats its edge)."""
    lo, hi = np.minimum(p, q) - pad, np.maximum(p, q) + pad
    bed = env.seabed
    if isinstance(bed, GriddedSeabed):
        lo = np.maximum(lo, [bed.x[0], bed.y[0]])
        hi = np.minimum(hi, [bed.x[-1], bed.y[-1]])
    return lo, hi


def _grid(env: Environment, lo: FloatArray, hi: FloatArray, max_nodes: int) -> _Grid:
    """The lattice over the box: a gridded seabed's finest spacing halved (an analytic
    one: :data:`ANALYTIC_NODES` per longest side), coarsened to at most ``max_nodes``."""
    size = np.maximum(hi - lo, 1e-9)
    own = _spacing(env)
    d = own / 2 if own is not None else float(np.max(size)) / ANALYTIC_NODES
    d = max(d, math.sqrt(float(np.prod(size)) / max_nodes), float(np.max(size)) / 4000)
    nx, ny = (math.floor(float(s) / d) + 1 for s in size)
    while nx * ny > max_nodes:  # rounding of the counts
        d *= 1.01
        nx, ny = (math.floor(float(s) / d) + 1 for s in size)
    g = _Grid(float(lo[0]), float(lo[1]), d, (nx, ny), np.zeros(0))
    floor = _floor(env, g.nodes()).reshape(nx, ny)
    return _Grid(g.x0, g.y0, d, (nx, ny), floor)


def _graph(free: BoolArray, d: float) -> sparse.csr_matrix:
    """The 8-connected graph of the free nodes (edge weights their distances [m])."""
    nx, ny = free.shape
    idx = np.arange(nx * ny).reshape(nx, ny)
    rows, cols, weights = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        a = idx[max(0, -di):nx - max(0, di), max(0, -dj):ny - max(0, dj)]
        b = idx[max(0, di):nx - max(0, -di), max(0, dj):ny - max(0, -dj)]
        ok = free.ravel()[a] & free.ravel()[b]
        rows.append(a[ok])
        cols.append(b[ok])
        weights.append(np.full(int(ok.sum()), d * math.hypot(di, dj)))
    return sparse.csr_matrix((np.concatenate(weights),
                              (np.concatenate(rows), np.concatenate(cols))),
                             shape=(nx * ny, nx * ny))


def _grid_route(free: BoolArray, grid: _Grid, s: int, t: int) -> NDArray[np.intp] | None:
    """Node indices of the shortest 8-connected route ``s -> t``, None if there is none."""
    dist, pred = csgraph.dijkstra(_graph(free, grid.d), directed=False, indices=s,
                                  return_predecessors=True)
    if not math.isfinite(float(dist[t])):
        return None
    route = [t]
    while route[-1] != s:
        route.append(int(pred[route[-1]]))
    return np.array(route[::-1], dtype=np.intp)


def _sight(free: BoolArray, grid: _Grid, a: FloatArray, b: FloatArray) -> bool:
    """Whether every point of ``a -> b`` (sampled at a third of the spacing) is nearest a
    free node."""
    n = max(2, math.ceil(float(np.hypot(*(b - a))) / (grid.d / 3)) + 1)
    s = np.linspace(0.0, 1.0, n)[:, None]
    return bool(np.all(free.ravel()[grid.index(a + s * (b - a))]))


def _in_water(env: Environment, a: FloatArray, b: FloatArray, need: float, spacing: float,
              ends: tuple[FloatArray, FloatArray]) -> bool:
    """Whether ``floor >= need`` along ``a -> b`` sampled at a quarter of ``spacing``,
    except within two spacings of the leg's ends (a waypoint may sit in shallower water
    than the path needs)."""
    n = max(2, math.ceil(float(np.hypot(*(b - a))) / (spacing / 4)) + 1)
    pts = a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)
    near = np.zeros(n, dtype=bool)
    for e in ends:
        near |= np.hypot(*(pts - e).T) < 2 * spacing
    return bool(np.all((_floor(env, pts) >= need) | near))


def _pulled(env: Environment, free: BoolArray, grid: _Grid, route: FloatArray, need: float,
            ends: tuple[FloatArray, FloatArray] | None = None) -> FloatArray:
    """The route shortened by line of sight: from each kept point, the farthest point of
    the route that every point before it is visible from; a shortcut the seabed itself
    refuses (sampled finely) keeps the grid route there instead."""
    ends = (route[0], route[-1]) if ends is None else ends
    keep, i = [0], 0
    while i < len(route) - 1:
        j = i + 1
        while j + 1 < len(route) and _sight(free, grid, route[i], route[j + 1]):
            j += 1
        keep.append(j)
        i = j
    out = [route[0]]
    for a, b in zip(keep, keep[1:]):
        if b > a + 1 and not _in_water(env, route[a], route[b], need, grid.d, ends):
            out.extend(route[a + 1:b])
        out.append(route[b])
    return np.array(out)


def _densified(points: FloatArray, step: float) -> FloatArray:
    """The polyline with points at most ``step`` apart (its corners kept)."""
    out = [points[:1]]
    for a, b in zip(points, points[1:]):
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / step))
        out.append(a + np.linspace(0.0, 1.0, n + 1)[1:, None] * (b - a))
    return np.vstack(out)


def _search(env: Environment, p: FloatArray, q: FloatArray, need: float, pad: float,
            max_nodes: int) -> WaterPath | None:
    """One grid search over the box padded by ``pad`` (see :func:`water_path`)."""
    lo, hi = _box(env, p, q, pad)
    grid = _grid(env, lo, hi, max_nodes)
    nodes = grid.nodes()
    water = grid.floor.ravel() >= need
    # the ends may sit in shallower water than the path needs: free their neighbourhood
    near = np.zeros(water.shape, dtype=bool)
    for e in (p, q):
        near |= np.hypot(*(nodes - e).T) <= 1.5 * grid.d
    s, t = (int(grid.index(e[None])[0]) for e in (p, q))
    for buffer in (BUFFER_CELLS, 0):
        wet = water.reshape(grid.shape)
        if buffer:
            wet = ndimage.distance_transform_edt(wet) > buffer
        free = wet.ravel() | near
        free = free.reshape(grid.shape)
        found = _grid_route(free, grid, s, t)
        if found is None:
            continue
        route = np.vstack([p, nodes[found[1:-1]], q]) if len(found) > 1 else np.vstack([p, q])
        pts = _pulled(env, free, grid, route, need)
        # pulled again from the end: the greedy pull from one end leaves corners the
        # other end's pull removes
        pts = _pulled(env, free, grid, _densified(pts, grid.d)[::-1], need)[::-1]
        length = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
        return WaterPath(pts, length, need, grid.d)
    return None


def water_path(env: Environment, start: ArrayLike, end: ArrayLike, *,
               margin: float = LAND_CLEARANCE, max_nodes: int = MAX_NODES
               ) -> WaterPath | None:
    """The shortest horizontal path from ``start`` to ``end`` through water deep enough
    for the leg, or None when the search finds none.

    The rule: a point is water for the leg when ``floor(x, y) - margin >= z_leg``, with
    ``z_leg`` the *shallower* of the two ends' depths: the ends are at least that deep in
    water (:meth:`~auvopt.Environment.check_mission`), and a guess along the path is
    lifted to ``floor - margin`` where it is deeper, so it stays at least as deep as
    ``z_leg``. If no such path exists, the search is repeated with ``z_leg = 0`` (any water
    the vehicle can cross at the surface).

    The search: nodes on a regular grid over the leg's bounding box padded by half the
    leg's length (inside a gridded seabed's extent), spaced half the finest spacing of a
    :class:`~auvopt.environment.GriddedSeabed` (1/400 of the box's longest side for an
    analytic seabed), coarsened so that there are at most ``max_nodes``. Water nodes
    farther than two spacings from shallow water are joined 8-connected and searched by
    Dijkstra (then, if that finds nothing, every water node); a box without a path is
    doubled, up to three times. The route is shortened by line of sight on the grid and
    each shortcut is checked against ``env.floor`` every quarter spacing (refused ones
    keep the grid route). Work: at most ``8 * max_nodes`` seabed evaluations per search.

    Parameters
    ----------
    env : Environment
        With a seabed (None: the straight leg is returned).
    start, end : array_like, shape (3,)
        The leg's ends ``(x, y, z)`` [m].
    margin : float
        Water to keep under the path [m], ``>= 0``.
    max_nodes : int
        Most grid nodes of one search.

    Returns
    -------
    WaterPath or None
        The polyline from ``start`` to ``end`` and its length [m].
    """
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    p, q = a[:2], b[:2]
    d = float(np.hypot(*(q - p)))
    if env.seabed is None or d == 0.0:
        return WaterPath(np.vstack([p, q]), d, float(min(a[2], b[2])), 0.0)
    for z_leg in dict.fromkeys((float(max(min(a[2], b[2]), 0.0)), 0.0)):
        pad = 0.5 * d
        for _ in range(GROW + 1):
            found = _search(env, p, q, z_leg + margin, pad, max_nodes)
            if found is not None:
                return found
            pad *= 2
    return None


def _cell_bounds(bed: GriddedSeabed) -> tuple[FloatArray, list[FloatArray]]:
    """The largest depth of the seabed's spline on each knot cell, shape (cx, cy), and
    each axis's cell edges (cached per seabed: a seabed is immutable)."""
    if bed not in _BOUNDS:
        _BOUNDS[bed] = _compute_cell_bounds(bed)
    return _BOUNDS[bed]


def _compute_cell_bounds(bed: GriddedSeabed) -> tuple[FloatArray, list[FloatArray]]:
    """:func:`_cell_bounds`, computed.

    On a knot cell the tensor-product B-spline is a convex combination of the
    ``(p + 1)^2`` coefficients whose basis functions do not vanish there (they are
    non-negative and sum to one), so the largest of them bounds the depth on the closed
    cell.
    """
    coef = _coefficients((bed.x, bed.y), (bed.depths,))[..., 0]
    picks, edges = [], []
    for axis in (bed.x, bed.y):
        knots, p = not_a_knot(axis)
        u = np.asarray(knots)
        spans = np.arange(p, u.size - p - 1)
        spans = spans[u[spans + 1] > u[spans]]
        picks.append((spans - p, p))
        edges.append(np.append(u[spans], u[spans[-1] + 1]))
    (fx, px), (fy, py) = picks
    # window [a, b]: the largest of coef[a:a + px + 1, b:b + py + 1]
    window = sliding_window_view(coef, (px + 1, py + 1)).max(axis=(-2, -1))
    out: FloatArray = window[np.ix_(fx, fy)]
    return out, edges


def land_proof(env: Environment, xy: ArrayLike) -> LandProof | None:
    """A proof that consecutive points ``xy`` (waypoints, ``(n, 2)`` [m]) are separated by
    land, or None (no proof: a path may exist, or the seabed is not gridded).

    Only for a :class:`~auvopt.environment.GriddedSeabed` of at most
    ``PROOF_CELLS`` cells. The vehicle flies at depths ``z >= 0``, so it needs
    ``h(x, y) - min_altitude >= 0`` wherever it goes (to the verifier's ``1e-6`` m). On
    each knot cell of the B-spline the depth is at most the cell's largest coefficient
    (``_cell_bounds``); a cell whose bound is below ``min_altitude`` is blocked on
    the whole closed cell. Outside the grid box the seabed repeats its edge values, so
    the box is ringed by cells as blocked as the edge cells they extend. A continuous path
    passes from cell to cell through shared points, so it stays in one 8-connected
    component of the unblocked cells: two waypoints in different components are joined
    by no path through water.
    """
    bed = env.seabed
    if not isinstance(bed, GriddedSeabed) or bed.depths.size > PROOF_CELLS:
        return None
    pts = np.asarray(xy, dtype=float).reshape(-1, 2)
    bound, edges = _cell_bounds(bed)
    blocked = np.pad(bound - env.min_altitude < -PROOF_TOL, 1, mode="edge")
    labels, _ = ndimage.label(~blocked, structure=np.ones((3, 3), dtype=int))
    cells = [np.clip(np.searchsorted(e, pts[:, k], side="right") - 1, 0, e.size - 2) + 1
             for k, e in enumerate(edges)]
    comp = labels[cells[0], cells[1]]
    for i in range(len(pts) - 1):
        if comp[i] == comp[i + 1] or comp[i] == 0 or comp[i + 1] == 0:
            continue
        return _proof(i, pts, comp, labels, blocked, np.pad(bound, 1, mode="edge"), env)
    return None


def _proof(i: int, pts: FloatArray, comp: NDArray[np.intp], labels: NDArray[np.intp],
           blocked: BoolArray, bound: FloatArray, env: Environment) -> LandProof:
    """The proof's message for leg ``i``: the smaller of its ends' components is the
    enclosed water; its bordering blocked cells are the coast."""
    k = i if np.sum(labels == comp[i]) <= np.sum(labels == comp[i + 1]) else i + 1
    inside = labels == comp[k]
    coast = ndimage.binary_dilation(inside, structure=np.ones((3, 3), dtype=bool)) & blocked
    deepest = float(np.max(bound[coast]))
    m = env.min_altitude
    message = (
        f"no path through water joins waypoint {i} at ({pts[i, 0]:g}, {pts[i, 1]:g}) m and "
        f"waypoint {i + 1} at ({pts[i + 1, 0]:g}, {pts[i + 1, 1]:g}) m: waypoint {k} lies "
        f"in water enclosed by ground {int(coast.sum())} seabed cells round, where the "
        f"seabed is nowhere deeper than {deepest:.6g} m (negative: above the surface), "
        f"shallower than the {m:g} m the vehicle needs under it even at the surface "
        f"(min_altitude). Proof: on each cell of the seabed's B-spline the depth is at "
        f"most the largest of its coefficients there (a convex combination), and these "
        f"cells separate the two waypoints")
    return LandProof(i, deepest, message)
