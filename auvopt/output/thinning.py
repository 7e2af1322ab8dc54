"""Fewer waypoints for the same motion: :func:`thin`.

An NLP trajectory has a waypoint at every grid node (41 for one leg at ``grid=40``), most
of them on straight, constant-velocity stretches. :func:`thin` keeps the fewest of them
such that the piecewise-linear-in-time path through the kept ones stays within a
tolerance of the original, in space *and* time:

.. math::

    \\max_{t \\in [t_0, t_{n-1}]} \\lVert p_{thin}(t) - p_{orig}(t) \\rVert_2 \\le tol.

Both paths are piecewise linear in ``t`` and every breakpoint of the thinned path is one
of the original's, so their difference is linear between consecutive original waypoint
times: checking at the original waypoint times is exact. This is the error an ns-3
``WaypointMobilityModel`` fed with the thinned waypoints makes at any simulation time.

Algorithm (Imai-Iri shortest path, in time). A *chord* ``i -> j`` (``i < j``) is
admissible when, for every original waypoint ``k`` with ``i < k < j``,

.. math::

    \\lVert p_i + \\frac{t_k - t_i}{t_j - t_i} (p_j - p_i) - p_k \\rVert_2 \\le tol;

a chord ``i -> i+1`` is an original segment and always admissible. The fewest waypoints
are a shortest path from the first waypoint to the last in the graph of admissible
chords, found by breadth-first search. Waypoints that must stay (the first, the last,
the NLP's phase boundaries, ``keep_times``) split the search into independent pieces.

Scanning the chords from ``i`` stops early and exactly: a chord ``i -> j`` has the
velocity ``v = (p_j - p_i)/(t_j - t_i)``, and waypoint ``k`` admits it only when ``v``
lies in the ball of centre ``(p_k - p_i)/(t_k - t_i)`` and radius ``tol/(t_k - t_i)``.
Once two of these balls are disjoint, no longer chord from ``i`` can be admissible.
The cost is ``O(n^2)`` vectorised checks of length ``O(n)`` in the worst case (a straight
line), far less on curved paths.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from auvopt.errors import InvalidInput
from auvopt.trajectory import Trajectory

__all__ = ["DEFAULT_TOLERANCE", "max_deviation", "thin", "thin_indices"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

DEFAULT_TOLERANCE = 0.01
"""Default tolerance of :func:`thin` [m]."""

_TIME_MATCH = 1e-9  # relative tolerance for matching keep_times to waypoint times
_PRUNE_SLACK = 1e-9  # relative slack of the ball-disjointness test


def _check_tolerance(tolerance: float) -> float:
    """A finite, non-negative tolerance [m] as float."""
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)):
        raise InvalidInput(f"tolerance must be a real number [m], got {tolerance!r}")
    tol = float(tolerance)
    if not math.isfinite(tol) or tol < 0.0:
        raise InvalidInput(f"tolerance must be finite and >= 0 [m], got {tol}")
    return tol


def _chord_errors(times: FloatArray, points: FloatArray, i: int, j: int) -> FloatArray:
    """Distances [m] of the waypoints strictly between ``i`` and ``j`` from the chord.

    The chord point at ``t_k`` is ``p_i + (p_j - p_i) (t_k - t_i)/(t_j - t_i)``, the
    interpolation of :meth:`~auvopt.Trajectory.positions` (fraction 1 for a zero-length span).
    Returns an array of shape ``(j - i - 1,)``.
    """
    span = times[j] - times[i]
    tk = times[i + 1:j]
    frac = np.divide(tk - times[i], span, out=np.ones_like(tk), where=span > 0)
    chord = points[i] + (points[j] - points[i]) * frac[:, None]
    out: FloatArray = np.linalg.norm(chord - points[i + 1:j], axis=1)
    return out


def _reachable(times: FloatArray, points: FloatArray, i: int, tol: float) -> list[int]:
    """Every ``j > i`` such that the chord ``i -> j`` is admissible (ascending).

    Stops at the first ``j`` after which the velocity balls of the waypoints passed
    over have no common point (see the module docstring), which is exact.
    """
    n = len(times)
    out = [i + 1] if i + 1 < n else []
    dt = times[i + 1:] - times[i]
    # velocity balls of waypoints k > i (only where t_k > t_i)
    with np.errstate(divide="ignore", invalid="ignore"):
        centre = (points[i + 1:] - points[i]) / dt[:, None]
        radius = tol / dt
    for j in range(i + 2, n):
        k = j - 1 - (i + 1)  # index (into centre/radius) of the ball just passed over
        if dt[k] > 0:
            prev = slice(0, k)
            ok = dt[prev] > 0
            gap = np.linalg.norm(centre[prev][ok] - centre[k], axis=1)
            # a relative slack keeps rounding from pruning a chord that passes the check
            if np.any(gap > (radius[prev][ok] + radius[k]) * (1.0 + _PRUNE_SLACK)):
                break
        if np.all(_chord_errors(times, points, i, j) <= tol):
            out.append(j)
    return out


def _fewest(times: FloatArray, points: FloatArray, tol: float) -> list[int]:
    """Indices of the fewest waypoints from the first to the last (both kept), by BFS."""
    n = len(times)
    parent = np.full(n, -1, dtype=np.int64)
    parent[0] = 0
    frontier = [0]
    while parent[n - 1] < 0:
        nxt: list[int] = []
        for i in frontier:
            for j in _reachable(times, points, i, tol):
                if parent[j] < 0:
                    parent[j] = i
                    nxt.append(j)
        frontier = sorted(nxt)
    path = [n - 1]
    while path[-1] != 0:
        path.append(int(parent[path[-1]]))
    return path[::-1]


def thin_indices(
    times: FloatArray,
    points: FloatArray,
    tolerance: float = DEFAULT_TOLERANCE,
    *,
    keep: Iterable[int] = (),
) -> IntArray:
    """Indices of the fewest waypoints that reproduce a path within ``tolerance``.

    Parameters
    ----------
    times : ndarray, shape (n,)
        Waypoint times [s], non-decreasing, ``n >= 2``.
    points : ndarray, shape (n, 3)
        Waypoint positions x, y, z [m].
    tolerance : float
        Largest allowed distance [m] between the thinned and the original path at any
        time (module docstring).
    keep : iterable of int
        Indices that must be kept in addition to the first and the last.

    Returns
    -------
    ndarray of int, shape (m,)
        Ascending indices into ``times``, ``0`` and ``n - 1`` included, ``2 <= m <= n``.
        Among all subsets that contain the ``keep`` indices and meet the tolerance, no
        subset is smaller.

    Raises
    ------
    InvalidInput
        If the arrays have the wrong shape, are not finite, the times decrease, the
        tolerance is negative or not finite, or a ``keep`` index is out of range.
    """
    tol = _check_tolerance(tolerance)
    t = np.asarray(times, dtype=float)
    p = np.asarray(points, dtype=float)
    if t.ndim != 1 or t.size < 2 or p.shape != (t.size, 3):
        raise InvalidInput(
            f"need times of shape (n,), n >= 2, and points of shape (n, 3); got "
            f"{t.shape} and {p.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(p))):
        raise InvalidInput("times and points must be finite")
    if np.any(np.diff(t) < 0):
        raise InvalidInput("times must be non-decreasing")
    n = t.size
    must = {0, n - 1}
    for k in keep:
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < n:
            raise InvalidInput(f"keep index {k!r} is not a waypoint index in [0, {n - 1}]")
        must.add(int(k))
    anchors = sorted(must)
    kept = [0]
    for a, b in itertools.pairwise(anchors):
        kept += [a + k for k in _fewest(t[a:b + 1], p[a:b + 1], tol)[1:]]
    return np.asarray(kept, dtype=np.int64)


def _phase_boundaries(traj: Trajectory) -> list[int]:
    """Waypoint indices where the NLP's phase (leg or glider sub-leg) changes.

    The boundaries are the grid's node times where ``phase_of_interval`` changes, matched
    to the waypoint times (so they survive a previous thinning, which keeps the grid).
    Empty for a trajectory without a grid.
    """
    g = traj.grid
    if g is None or len(g.phase_of_interval) != len(g.times) - 1:
        return []
    phase = np.asarray(g.phase_of_interval)
    bound_times = np.asarray(g.times)[np.flatnonzero(phase[1:] != phase[:-1]) + 1]
    times = traj.times
    out = []
    for t in bound_times:
        near = np.flatnonzero(np.abs(times - t) <= _TIME_MATCH * max(1.0, abs(float(t))))
        out += [int(near[0])] if near.size else []
    return out


def _indices_of_times(traj: Trajectory, keep_times: Iterable[float]) -> list[int]:
    """The waypoint index of each time in ``keep_times`` (matched to 1e-9 relative)."""
    times = traj.times
    out = []
    for value in keep_times:
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)):
            raise InvalidInput(f"keep_times: {value!r} is not a time [s]")
        t = float(value)
        near = np.flatnonzero(np.abs(times - t) <= _TIME_MATCH * max(1.0, abs(t)))
        if near.size == 0:
            raise InvalidInput(
                f"keep_times: {t} s is not the time of a waypoint of the trajectory")
        out.append(int(near[0]))
    return out


def max_deviation(original: Trajectory, approx: Trajectory) -> float:
    """Largest distance [m] between two trajectories over the original's waypoint times.

    Exact over the whole span when the breakpoints of ``approx`` are a subset of those
    of ``original`` (as for :func:`thin`): the difference is linear in between.

    Parameters
    ----------
    original, approx : Trajectory
        Two trajectories over the same time span.

    Returns
    -------
    float
        ``max_k |approx.positions(t_k) - original.positions(t_k)|`` [m].
    """
    times = original.times
    gap = approx.positions(times) - original.positions(times)
    return float(np.max(np.linalg.norm(gap, axis=1)))


def thin(
    trajectory: Trajectory,
    tolerance: float = DEFAULT_TOLERANCE,
    *,
    keep_times: Iterable[float] = (),
) -> Trajectory:
    """The trajectory through the fewest of its waypoints, within ``tolerance``.

    Guarantee: the result's waypoints are a subset of the original's; its position
    (straight constant-velocity segments, ns-3 ``WaypointMobilityModel`` semantics) is
    within ``tolerance`` metres of the original's *at every time* of the span (the
    error is measured in space-time, not as a distance between the curves); and no
    smaller subset containing the same mandatory waypoints meets the tolerance (exact
    shortest path, see the module docstring).

    Mandatory waypoints: the first and the last; for an NLP trajectory, every phase
    boundary of its grid (the user's waypoints, and a glider's dive/climb switches);
    and the waypoints at ``keep_times`` (pass the mission's times to keep the user's
    waypoints of a baseline trajectory, which carries no record of them).

    Parameters
    ----------
    trajectory : Trajectory
        A planned trajectory (baseline or NLP).
    tolerance : float
        Largest allowed position error [m] at any time; default 0.01 m. 0 keeps every
        waypoint that is not exactly (to rounding) on a chord.
    keep_times : iterable of float
        Times [s] of waypoints that must be kept; each must be a waypoint time.

    Returns
    -------
    Trajectory
        The kept waypoints with their actions. Everything else is the original's: the
        attitude knots (a separate signal), ``energy`` (the original's value [J], not
        recomputed on the chords), ``status``, ``planner``, ``vehicle``, ``grid``,
        ``solver``; ``message`` gets a note of the thinning and the largest deviation.

    Raises
    ------
    InvalidInput
        If ``tolerance`` is negative or not finite, or a ``keep_times`` entry is not a
        waypoint time.

    Notes
    -----
    Speeds on the merged segments can differ from the original's by up to about
    ``2 tolerance / segment duration``, so a thinned trajectory may exceed a speed
    bound by that much; the original is the verified one.
    """
    tol = _check_tolerance(tolerance)
    keep = _phase_boundaries(trajectory) + _indices_of_times(trajectory, keep_times)
    idx = thin_indices(trajectory.times, trajectory.points, tol, keep=keep)
    n = len(trajectory.waypoints)
    thinned = dataclasses.replace(
        trajectory,
        waypoints=[trajectory.waypoints[k] for k in idx],
        actions=[trajectory.actions[k] for k in idx],
    )
    note = (f"thinned to {len(idx)} of {n} waypoints (tolerance {tol:g} m, largest "
            f"deviation {max_deviation(trajectory, thinned):.3g} m)")
    message = f"{trajectory.message}; {note}" if trajectory.message else note
    return dataclasses.replace(thinned, message=message)
