"""Independent checks of the environment and the dynamics options: currents, acceleration
limits, yaw power, seabed and no-go zones (``docs/environment.md``).

:func:`auvopt.verify.verify` calls these; like it, they read only the trajectory, the
:class:`~auvopt.vehicle.Vehicle` and the :class:`~auvopt.environment.Environment` (the
fields are input data) and share no code with the planners. Notation as in
:mod:`auvopt.verify`: segment ``i`` from ``t0 = t_i`` to ``t1 = t_{i+1}``, ``dt = t1 - t0``,
``dp = p_{i+1} - p_i``, displacement tolerance ``eps``.

Current (chord model). Segment ``i`` is a straight ground chord flown at the constant
ground velocity ``g = dp / dt``; the water moves at ``c = c(p_mid, t_mid)``, the field at
the chord's midpoint ``p_mid = (p_i + p_{i+1}) / 2``, ``t_mid = (t0 + t1) / 2``
(:func:`chord_current`, the field's numpy ``velocity``). The vehicle's velocity through
the water is ``v_w = g - c`` and its displacement through the water ``dp_w = dp - c dt``;
every vehicle limit, the heading and pitch alignment, the glider's stall and buoyancy, the
turn radius, the acceleration limits and the propulsion power are evaluated on
``(v_w, dp_w)`` (:func:`auvopt.verify.core.make_segments` with ``current``). A segment
with ``|v_w| <= still_speed`` (or ``|dp_w| <= eps``) is a hold: it drifts with the water.
Waypoints and the re-simulation of :meth:`~auvopt.Trajectory.positions` stay on the ground path.

Acceleration limits (:func:`check_acceleration`, hover and torpedo). The surge speed of a
timed segment is its mean speed through the water, ``s = |v_w|`` (torpedo) or the
horizontal ``s = |v_w,h|`` (hover). The vehicle starts and ends at rest and its node
speeds change by at most ``a dt``, which for the mean speeds of consecutive timed segments
``j``, ``k`` means ::

    s_k - s_j <= a_max * (dt_j + dt_k) / 2        (max_acceleration)
    s_j - s_k <= d_max * (dt_j + dt_k) / 2        (max_deceleration)
    s_first <= a_max * dt_first / 2,   s_last <= d_max * dt_last / 2

Segments with ``dt = 0`` (jumps) are skipped, so the two segments around one are
consecutive. Each bound is relaxed as the speed rule is: ``(1 + speed_rtol)`` on the
right-hand side plus the speed resolution ``eps/dt`` of each of the two speeds.

Yaw power (:func:`yaw_energy`). ``E_yaw = k_yaw * sum |dpsi/dt|^3 * dt`` over the attitude
knot intervals with ``dt > 0`` (the part inside the trajectory's span), the yaw rate being
constant between knots; it is added to the recomputed energy.

Seabed and zones (:func:`check_clearance`). The samples are every waypoint, every attitude
knot time strictly inside a timed segment and the interior points ``t0 + dt*k/(n+1)``,
``k = 1..n`` (``n = samples_per_segment``, the fractions the planner enforces), positions
on the ground chord ``p_i + f dp``. ``seabed``: ``z <= floor(x, y) + depth`` with
``floor = seabed depth - min_altitude`` (:meth:`~auvopt.Environment.floor`). ``no_go_zone``: the
zone's exact clearance ``>= -position * max(1, max |coordinate|)``. The worst sample per
segment (and per zone) is reported. A non-finite value fails its check.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from auvopt.environment import Environment
from auvopt.errors import InvalidInput
from auvopt.vehicle import Vehicle
from auvopt.verify.core import (
    FloatArray,
    IntArray,
    Segments,
    Tolerances,
    Violation,
    flag,
    worst_per_segment,
)

__all__ = [
    "active_environment",
    "check_acceleration",
    "check_clearance",
    "chord_current",
    "clearance_samples",
    "yaw_energy",
]


def active_environment(environment: object) -> Environment | None:
    """The environment to check against: None when there is none or it is calm.

    Parameters
    ----------
    environment : Environment or None
        The ``environment`` argument of :func:`auvopt.verify.verify`.

    Returns
    -------
    Environment or None
        ``environment`` unless it is None or :attr:`~auvopt.Environment.is_calm` (then None, and
        the checks are exactly those without an environment).

    Raises
    ------
    InvalidInput
        When ``environment`` is neither None nor an :class:`~auvopt.Environment`.
    """
    if environment is None:
        return None
    if not isinstance(environment, Environment):
        raise InvalidInput(f"environment must be an Environment or None, got "
                           f"{type(environment).__name__}")
    return None if environment.is_calm else environment


def chord_current(environment: Environment | None, times: FloatArray, points: FloatArray
                  ) -> tuple[FloatArray | None, list[Violation]]:
    """The current at every segment's chord midpoint, ``c(p_mid, t_mid)`` [m/s].

    Parameters
    ----------
    environment : Environment or None
        Its ``current`` (a field with a numpy ``velocity(points, t)``) is evaluated.
    times : ndarray, shape (n,)
        Waypoint times [s], finite and non-decreasing.
    points : ndarray, shape (n, 3)
        Waypoint positions [m].

    Returns
    -------
    current : ndarray, shape (n-1, 3), or None
        ``c`` on timed segments, 0 on segments with ``dt = 0``; None without a current
        (the caller then works over the ground, unchanged).
    violations : list of Violation
        ``finite`` for a segment whose current is not finite (its water velocity is then
        ``nan``, so no limit can pass silently on a guess).
    """
    if environment is None or environment.current is None:
        return None, []
    dt = np.diff(times)
    timed = np.flatnonzero(dt > 0.0)
    out = np.zeros((len(dt), 3))
    if timed.size:
        mid = 0.5 * (points[timed] + points[timed + 1])
        t_mid = 0.5 * (times[timed] + times[timed + 1])
        c = np.asarray(environment.current.velocity(mid, t_mid), dtype=float)
        out[timed] = c.reshape(timed.size, 3)
    bad = ~np.all(np.isfinite(out), axis=1)
    t0 = times[:-1]
    violations = flag("finite", bad, math.nan, math.nan, t0,
                      lambda i: f"the current at the midpoint of segment {i} is not finite")
    out[bad] = np.nan
    return out, violations


def check_acceleration(vehicle: Vehicle, seg: Segments, tol: Tolerances,
                       initial_speed: float = 0.0) -> list[Violation]:
    """Mean-speed conditions of the acceleration limits (module docstring).

    Parameters
    ----------
    vehicle : Vehicle
        ``max_acceleration`` and ``max_deceleration`` [m/s^2] (``inf``: no limit).
    seg : Segments
        The water-relative segments (over the ground without a current).
    tol : Tolerances
        ``speed_rtol``; the speed resolution is ``eps/dt``.
    initial_speed : float
        The surge speed before the first segment [m/s]: 0 (at rest) unless the trajectory
        continues a motion (a re-plan from the vehicle's state, ``docs/replanning.md``).

    Returns
    -------
    list of Violation
        ``max_acceleration`` / ``max_deceleration`` at the node between two timed
        segments (or the start / end); the value is the implied mean acceleration
        ``|s_k - s_j| / ((dt_j + dt_k)/2)`` [m/s^2], the bound the limit. A glider (which
        cannot carry the limits) and a vehicle without them yield nothing.
    """
    a_max, d_max = vehicle.max_acceleration, vehicle.max_deceleration
    if not (math.isfinite(a_max) or math.isfinite(d_max)):
        return []
    model = vehicle.model
    if not model.surge_acceleration:  # a glider's speed follows its buoyancy
        return []
    surge = seg.speed_h if model.independent_heave else seg.speed
    idx = np.flatnonzero(seg.timed)
    if idx.size == 0:
        return []
    s, dt = surge[idx], seg.dt[idx]
    res = seg.eps[idx] / dt
    zero = np.zeros(1)
    # node k sits between timed segments k-1 and k; the virtual ones at the ends are at rest
    before = np.concatenate([np.array([initial_speed]), s])
    after = np.concatenate([s, zero])
    half = 0.5 * (np.concatenate([zero, dt]) + np.concatenate([dt, zero]))
    slack = np.concatenate([zero, res]) + np.concatenate([res, zero])
    t_node = np.concatenate([seg.t0[idx], seg.t1[idx[-1:]]])
    rise = after - before
    m = idx.size

    def where(k: int) -> str:
        a = ("rest at the start" if initial_speed == 0.0 else "the start") if k == 0 \
            else f"segment {idx[k - 1]}"
        b = "rest at the end" if k == m else f"segment {idx[k]}"
        return (f"surge speed {before[k]:.9g} m/s ({a}) to {after[k]:.9g} m/s ({b}) "
                f"within {2.0 * half[k]:.9g} s")

    rtol = 1.0 + tol.speed_rtol
    out = flag("max_acceleration", rise > a_max * half * rtol + slack, rise / half, a_max,
               t_node, where)
    out += flag("max_deceleration", -rise > d_max * half * rtol + slack, -rise / half, d_max,
                t_node, where)
    return out


def yaw_energy(k_yaw: float, knots: FloatArray, t_start: float, t_end: float) -> float:
    """Energy of the yaw power ``k_yaw |r|^3`` [J] along the attitude knots.

    Parameters
    ----------
    k_yaw : float
        Yaw power constant [W s^3/rad^3].
    knots : ndarray, shape (K, 3)
        Attitude knots ``(t, psi, theta)``, ``psi`` unwrapped, times non-decreasing.
    t_start, t_end : float
        The trajectory's span [s]; only the part of a knot interval inside it counts.

    Returns
    -------
    float
        ``k_yaw * sum |dpsi/dt|^3 * L`` over knot intervals with ``dt > 0``, ``L`` the
        interval's length inside ``[t_start, t_end]``; 0 when ``k_yaw = 0``.
    """
    if k_yaw == 0.0 or knots.shape[0] < 2:
        return 0.0
    kt, psi = knots[:, 0], knots[:, 1]
    dt, dpsi = np.diff(kt), np.abs(np.diff(psi))
    timed = dt > 0.0
    rate = np.divide(dpsi, dt, out=np.zeros_like(dpsi), where=timed)
    inside = np.clip(np.minimum(kt[1:], t_end) - np.maximum(kt[:-1], t_start), 0.0, None)
    return float(k_yaw * np.sum(np.where(timed, rate**3 * inside, 0.0)))


def clearance_samples(times: FloatArray, points: FloatArray, knot_times: FloatArray, n: int
                      ) -> tuple[FloatArray, FloatArray, IntArray]:
    """Sample times, positions and segments of the seabed and zone checks.

    Parameters
    ----------
    times : ndarray, shape (m,)
        Waypoint times [s], finite and non-decreasing, ``m >= 2``.
    points : ndarray, shape (m, 3)
        Waypoint positions [m].
    knot_times : ndarray
        Attitude knot times [s] (empty when the knots are unusable).
    n : int
        Interior samples per timed segment.

    Returns
    -------
    t : ndarray, shape (s,)
        Sample times [s].
    p : ndarray, shape (s, 3)
        Positions on the ground chords [m]: waypoint ``i`` itself, ``p_i + f dp_i``
        with ``f = k/(n+1)`` (``k = 1..n``) or ``f = (t - t_i)/dt_i`` for a knot time.
    seg : ndarray of int, shape (s,)
        The segment of each sample (waypoint ``i``: segment ``min(i, m-2)``).
    """
    nseg = len(times) - 1
    dt, dp = np.diff(times), np.diff(points, axis=0)
    timed = np.flatnonzero(dt > 0.0)
    j = np.repeat(timed, n)
    f = np.tile(np.arange(1, n + 1) / (n + 1.0), timed.size)
    kt = knot_times[(knot_times > times[0]) & (knot_times < times[-1])]
    jk = np.clip(np.searchsorted(times, kt, side="right") - 1, 0, nseg - 1)
    kt, jk = kt[kt > times[jk]], jk[kt > times[jk]]
    fk = (kt - times[jk]) / dt[jk]
    t = np.concatenate([times, times[j] + dt[j] * f, kt])
    p = np.concatenate([points, points[j] + f[:, None] * dp[j], points[jk] + fk[:, None] * dp[jk]])
    seg = np.concatenate([np.minimum(np.arange(len(times)), nseg - 1), j, jk])
    return t, p, seg


def check_clearance(environment: Environment, t: FloatArray, p: FloatArray, seg: IntArray,
                    tol: Tolerances) -> list[Violation]:
    """``seabed`` and ``no_go_zone`` at the samples of :func:`clearance_samples`.

    Parameters
    ----------
    environment : Environment
        ``floor(xy)`` (seabed depth minus ``min_altitude``) and ``zones``.
    t, p, seg : ndarray
        Sample times [s], positions [m] and segments.
    tol : Tolerances
        ``depth`` for the seabed, ``position`` (scaled by ``max(1, max |coordinate|)``)
        for the zones.

    Returns
    -------
    list of Violation
        The worst sample per segment: ``seabed`` (value ``z``, bound the floor) and, per
        zone, ``no_go_zone`` (value the clearance, bound 0; the zone named in the detail).
    """
    out: list[Violation] = []
    if environment.seabed is not None:
        z = p[:, 2]
        floor = np.asarray(environment.floor(p[:, :2]), dtype=float).reshape(-1)
        excess = z - floor
        keep = worst_per_segment(np.nan_to_num(excess, nan=math.inf),
                                 ~(excess <= tol.depth), seg)
        out += flag("seabed", keep, z, floor, t,
                    lambda i: f"depth z = {z[i]:.9g} m below the floor {floor[i]:.9g} m "
                              f"(seabed depth - min_altitude) at x = {p[i, 0]:.9g} m, "
                              f"y = {p[i, 1]:.9g} m in segment {seg[i]}")
    allow = tol.position * np.maximum(1.0, np.abs(p).max(axis=1))
    for k, zone in enumerate(environment.zones):
        clear = np.asarray(zone.clearance(p), dtype=float).reshape(-1)
        keep = worst_per_segment(np.nan_to_num(-clear, nan=math.inf), ~(clear >= -allow), seg)
        out += flag("no_go_zone", keep, clear, 0.0, t,
                    _zone_detail(f"zone {k} {zone.label!r}", clear, p, seg))
    return out


def _zone_detail(label: str, clear: FloatArray, p: FloatArray, seg: IntArray
                 ) -> Callable[[int], str]:
    """The detail text of a ``no_go_zone`` violation at sample ``i``."""

    def where(i: int) -> str:
        return (f"{label}: clearance {clear[i]:.9g} m at ({p[i, 0]:.9g}, {p[i, 1]:.9g}, "
                f"{p[i, 2]:.9g}) m in segment {seg[i]}")

    return where
