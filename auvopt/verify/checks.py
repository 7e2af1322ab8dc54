"""Independent dense verification of a planned trajectory (``docs/models.md`` §6).

Every trajectory a planner returns must pass :func:`verify`. The checker reads only the
:class:`~auvopt.trajectory.Trajectory` (waypoints, attitude knots, claimed energy), the
:class:`~auvopt.vehicle.Vehicle` and the user's mission; it shares no code with the
planners, so a modelling bug in a planner cannot hide itself.

Model of the motion being checked (ns-3 ``WaypointMobilityModel`` semantics):

- position: straight constant-velocity segments between consecutive waypoints; the
  segment ``i`` runs from ``t0 = t_i`` to ``t1 = t_{i+1}`` with ``dt = t1 - t0``,
  displacement ``dp = p_{i+1} - p_i`` and velocity ``v = dp / dt`` (``dt > 0``);
- attitude: yaw and pitch piecewise linear through ``attitude_knots`` (columns ``t``,
  unwrapped ``psi``, ``theta``); two knots with the same time are a jump.

Because the position is piecewise linear, bounds on ``z`` hold on the whole path when
they hold at the nodes; the checker nevertheless samples densely (every waypoint time,
every attitude knot time inside the span and ``samples_per_segment`` interior points of
every segment) and re-simulates :meth:`~auvopt.Trajectory.positions` against the
waypoints.

Tolerances are stated in :class:`~auvopt.verify.Tolerances`. Two derived quantities are
used throughout:

- the *displacement tolerance* of a segment, ``eps = tol.position * max(1, |c|)`` with
  ``|c|`` the largest absolute coordinate of its two end points [m];
- a segment *moves* when ``|v| > tol.still_speed`` and ``|dp| > eps`` (3-D), and *moves
  horizontally* when the same holds for the horizontal parts. A segment that does not
  move is a hold (an in-place manoeuvre): it draws hotel power only.

With an :class:`~auvopt.environment.Environment` (``docs/environment.md``; the maths in detail in
:mod:`auvopt.verify.environment`):

- current: segment ``i`` is a straight ground chord flown at ``g = dp / dt`` while the
  water moves at ``c = c(p_mid, t_mid)``, the field's numpy ``velocity`` at the chord's
  midpoint ``p_mid = (p_i + p_{i+1}) / 2``, ``t_mid = (t0 + t1) / 2``. Every vehicle
  limit, the heading and pitch alignment, the glider's stall and buoyancy, the turn
  radius, the acceleration limits and the power use the *water-relative* velocity
  ``v_w = g - c`` and displacement ``dp_w = dp - c dt`` in place of ``v`` and ``dp``
  (so *moves* and *hold* refer to ``v_w``: a hold drifts with the water). The mission
  waypoints, position jumps and the re-simulation stay on the ground path;
- seabed and zones are checked at the samples (every waypoint, every knot time inside a
  timed segment, the interior points ``t0 + dt*k/(n+1)``, positions on the ground
  chords): ``z <= floor(x, y) + tol.depth`` with ``floor = seabed depth - min_altitude``,
  and every zone's exact clearance ``>= -tol.position * max(1, max |coordinate|)``.

Vehicle options (off by default): acceleration limits ``a_max``, ``d_max`` on the surge
speed (torpedo ``s = |v_w|``, hover ``s = |v_w,h|``, the mean speed of each timed
segment) require, for consecutive timed segments ``j``, ``k`` and with the vehicle at
rest before the first and after the last, ``s_k - s_j <= a_max (dt_j + dt_k) / 2`` and
``s_j - s_k <= d_max (dt_j + dt_k) / 2``; the yaw power ``k_yaw |r|^3`` adds
``k_yaw * sum |dpsi/dt|^3 dt`` over the attitude-knot intervals to the energy.

Without an environment (or with a calm one) and without the options every result is
exactly that of the checks above.

Every failed check becomes a :class:`~auvopt.verify.Violation` that names the limit, the
offending value, the bound and the time; :func:`verify` returns them all in a
:class:`~auvopt.verify.VerificationReport`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from auvopt.constraints import Constraint
from auvopt.environment import Environment, with_constraints
from auvopt.errors import InvalidInput
from auvopt.mission import check_vehicle
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify import environment as venv
from auvopt.verify.constraints import check_constraints
from auvopt.verify.core import (
    DEFAULT_TOLERANCES,
    FloatArray,
    Tolerances,
    make_segments,
)
from auvopt.verify.course import check_course
from auvopt.verify.energy import check_energy, recompute_energy
from auvopt.verify.kinds import checks_of
from auvopt.verify.mission import (
    check_depth,
    check_initial_attitude,
    check_mission,
    check_position_jumps,
    check_resimulation,
    check_waypoints_finite,
    knots_usable,
    sample_times,
)
from auvopt.verify.motion import attitude_mid, check_attitude
from auvopt.verify.report import VerificationReport, make_report
from auvopt.waypoint import Waypoint

__all__ = ["verify"]



def _validate_args(mission: Sequence[Waypoint], tol: Tolerances, allowed: Sequence[float],
                   samples_per_segment: int) -> FloatArray:
    """Reject malformed arguments (not a verification failure); return the jump times."""
    if isinstance(mission, (str, bytes)) or not isinstance(mission, Sequence) \
            or len(mission) < 2 or not all(isinstance(w, Waypoint) for w in mission):
        raise InvalidInput("mission must be a sequence of >= 2 Waypoint objects")
    if not isinstance(tol, Tolerances):
        raise InvalidInput(f"tol must be a Tolerances, got {type(tol).__name__}")
    if isinstance(samples_per_segment, bool) or not isinstance(samples_per_segment, int) \
            or samples_per_segment < 1:
        raise InvalidInput(f"samples_per_segment must be an int >= 1, got "
                           f"{samples_per_segment!r}")
    jumps = np.asarray(allowed, dtype=float).ravel()
    if not np.all(np.isfinite(jumps)):
        raise InvalidInput("allowed_pitch_jumps must be finite times [s]")
    return jumps


def _validate_initial(attitude: tuple[float, float] | None, speed: float) -> None:
    """Reject a start attitude or speed that is not finite (or a negative speed)."""
    if attitude is not None:
        values = np.asarray(attitude, dtype=float).ravel()
        if values.shape != (2,) or not np.all(np.isfinite(values)):
            raise InvalidInput(f"initial_attitude must be two finite angles (yaw, pitch) "
                               f"[rad], got {attitude!r}")
    if isinstance(speed, bool) or not isinstance(speed, (int, float)) \
            or not (math.isfinite(speed) and speed >= 0.0):
        raise InvalidInput(f"initial_speed must be finite and >= 0 m/s, got {speed!r}")


def verify(
    vehicle: Vehicle,
    trajectory: Trajectory,
    mission: Sequence[Waypoint],
    tol: Tolerances = DEFAULT_TOLERANCES,
    allowed_pitch_jumps: Sequence[float] = (),
    *,
    samples_per_segment: int = 20,
    environment: Environment | None = None,
    initial_attitude: tuple[float, float] | None = None,
    initial_speed: float = 0.0,
    constraints: Sequence[Constraint] | None = None,
) -> VerificationReport:
    """Check a trajectory densely against the vehicle's limits and the mission.

    Notation as in the module docstring (segment ``dt``, ``dp``, ``v``, ``eps``; *moving*).
    With a current, ``v``, ``dp``, *moving* and every speed below are water-relative
    (``v_w = dp/dt - c(p_mid, t_mid)``) except in ``waypoint``, ``positions``,
    ``velocities`` and ``position_jump``, which are on the ground path.
    Violation names and the checks behind them:

    - ``finite``: every waypoint time and coordinate, attitude knot and the claimed
      energy is finite (non-finite waypoint times stop the other checks);
      ``time_order``: waypoint and knot times non-decreasing; ``attitude_knots``: shape
      (K >= 1, 3).
    - ``start_time`` / ``end_time``: ``|t - t_mission| <= time * max(1, |t_mission|)``
      for ``mission[0].t`` / ``mission[-1].t`` when given.
    - ``waypoint``: ``mission[0]`` is the first trajectory waypoint, ``mission[-1]`` the
      last, a timed intermediate one is at ``positions(t)``; error (infinity norm)
      ``<= position * max(1, max |coordinate|)``. ``waypoint_missed``: a free-time
      (``t=None``) waypoint is at no trajectory waypoint after the previous match and by
      the next timed one. ``waypoint_time``: a timed one lies outside the span.
    - ``initial_yaw``: ``|wrap(psi(t0) - atan2 to the first horizontally distinct mission
      waypoint)| <= heading_align``; ``initial_pitch`` (torpedo): ``|theta(t0)| <= angle``.
      With ``initial_attitude = (psi_0, theta_0)``: ``|wrap(psi(t0) - psi_0)| <=
      heading_align`` and (torpedo) ``|theta(t0) - theta_0| <= angle`` instead.
    - ``min_depth`` / ``max_depth``: ``-depth <= z <= max_depth + depth`` at every sample.
    - ``positions`` / ``velocities``: the Trajectory's interpolation re-simulated from the
      waypoints; ``position_jump``: equal times, ``|dp| > eps``.
    - hover: ``max_speed`` on ``|u_h|``, ``max_heave_speed`` on ``|w|`` (speed rule of
      :class:`~auvopt.verify.Tolerances`); ``heading_align`` on horizontally moving segments:
      ``|wrap(psi(t_mid) - atan2(vy, vx))| <= heading_align``.
    - torpedo: ``max_speed`` on ``|v|``; ``min_speed`` (if > 0) on every timed segment,
      holds included;
      ``max_pitch``: ``|atan2(vz, v_h)| <= max_pitch + angle`` (moving) and
      ``|theta| <= max_pitch + angle`` at every knot; ``pitch_align``:
      ``|theta(t_mid) - atan2(vz, v_h)| <= heading_align``; ``heading_align``.
    - glider: ``max_speed`` on ``V``; moving: ``min_pitch``/``max_pitch`` on the glide
      angle (``angle`` slack), ``stall`` (see :func:`steady_glide_buoyancy`),
      ``max_buoyancy``: ``|B| <= max_buoyancy (1 + buoyancy_rtol)``, ``pitch_align``,
      ``heading_align``. Holds are in-place manoeuvres and pass.
    - attitude: ``max_yaw_rate`` (all kinds), ``max_pitch_rate`` (torpedo):
      ``|d angle| <= rate * dt (1 + rate_rtol) + angle`` between knots with ``dt > 0``;
      ``yaw_jump`` (all kinds), ``pitch_jump`` (torpedo, except at
      ``allowed_pitch_jumps``): a jump larger than ``angle``; ``min_turn_radius``
      (torpedo, R > 0): ``|r| <= |v| / R`` on moving intervals; ``yaw_course`` (all kinds,
      horizontally moving segments) and ``pitch_course`` (torpedo, glider; moving
      segments): at every sample of the segment (ends, mid, interior points, knots inside)
      the angle lies between the segment's course and that of the segment it meets on
      that half, ``heading_align`` slack (:mod:`auvopt.verify.course`).
    - ``max_acceleration`` / ``max_deceleration`` (hover, torpedo; when
      ``vehicle.max_acceleration`` / ``max_deceleration`` is finite): on the surge speeds
      ``s`` (mean speed through the water of each timed segment; torpedo ``|v_w|``,
      hover ``|v_w,h|``) of consecutive timed segments ``j``, ``k``,
      ``s_k - s_j <= a_max (dt_j + dt_k)/2 (1 + speed_rtol) + eps_j/dt_j + eps_k/dt_k``
      and ``s_j - s_k <=`` the same with ``d_max``; at rest at both ends:
      ``s_first <= a_max dt_first/2 (...)``, ``s_last <= d_max dt_last/2 (...)``. The
      value is the implied acceleration ``|s_k - s_j| / ((dt_j + dt_k)/2)`` [m/s^2].
    - ``seabed`` (environment with a seabed): ``z <= floor(x, y) + depth`` at every
      clearance sample (waypoints, knot times, interior points), ``floor`` = seabed depth
      minus ``min_altitude``; ``no_go_zone`` (per zone): exact clearance
      ``>= -position * max(1, max |coordinate|)`` at the same samples. The worst sample
      per segment is reported; the zone is named in the detail.
    - a constraint (environment's or ``constraints``; named by its ``label``): every
      column of its numeric ``clearance(p, t) >= -tolerance`` at the same samples and at
      its ``breakpoints``; the worst sample per segment is reported.
    - ``finite`` also flags a segment whose midpoint current is not finite.
    - ``energy``: ``|E_claimed - E| <= energy_rtol * max(1, |E|)`` with ``E`` recomputed
      as ``sum P dt + P_hotel * duration + E_yaw`` (hover ``k_heave|w|^3 +
      k_surge|u_h|^3``, torpedo ``k_surge|v|^3``, glider ``|B||w|``, on the
      water-relative velocity; ``E_yaw = k_yaw sum |dpsi/dt|^3 dt`` over the attitude
      knot intervals with ``dt > 0`` inside the span, 0 when ``k_yaw = 0``); ``battery``:
      ``E <= battery_capacity + energy_rtol * max(1, battery_capacity)``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle the trajectory was planned for.
    trajectory : Trajectory
        The trajectory to check.
    mission : sequence of Waypoint, length >= 2
        The user's waypoints; ``t`` may be None (free time).
    tol : Tolerances, optional
        Tolerances; ``DEFAULT_TOLERANCES`` (``Tolerances()``) by default.
    allowed_pitch_jumps : sequence of float, optional
        Times [s] at which a torpedo's pitch may jump (the baseline's pitch reset, whose
        time is lumped into its ``set pitch`` hold).
    samples_per_segment : int, optional
        Interior samples per segment with ``dt > 0``; default 20.
    environment : Environment or None, optional
        Current, seabed (with ``min_altitude``) and no-go zones the trajectory was
        planned in; None (the default) or a calm one: still water, no seabed, no zones.
    initial_attitude : (float, float), optional
        The yaw and pitch [rad] the trajectory must start with (a re-plan from the
        vehicle's actual state, ``docs/replanning.md``); None (default): the start points
        at the first destination, pitch 0.
    initial_speed : float, optional
        Surge speed [m/s] before the first segment for the acceleration limits; 0 (at
        rest) by default.
    constraints : sequence of Constraint, optional
        Conditions on position and time (:class:`~auvopt.constraints.Constraint`,
        ``docs/constraints.md``), added to the environment's own: each one's numeric
        ``clearance >= -tolerance`` at every clearance sample and at its breakpoints; a
        violation is named after the constraint.

    Returns
    -------
    VerificationReport
        ``passed``, every violation, the recomputed energy, the largest boundary error
        and the number of sample times.

    Raises
    ------
    InvalidInput
        For malformed arguments (a short mission, bad tolerances or jump times, an
        ``environment`` that is not an :class:`~auvopt.environment.Environment`).

    Examples
    --------
    Every plan passes; the paper's baseline for the Remus does not, checked against a
    vehicle slower than the one it was planned for:

    >>> import auvopt
    >>> from auvopt.verify import verify
    >>> remus = auvopt.load_vehicle("remus")
    >>> mission = [auvopt.Waypoint(t=0.0, x=0.0, y=0.0, z=0.0),
    ...            auvopt.Waypoint(t=200.0, x=15.0, y=0.0, z=40.0)]
    >>> verify(remus, auvopt.plan(remus, mission), mission).passed
    True
    >>> slow = remus.with_options(max_speed=1.0, cruise_speed=1.0)
    >>> report = verify(slow, auvopt.check_path(remus, mission), mission)
    >>> report.passed, [v.name for v in report.violations]
    (False, ['max_speed'])
    >>> print(report.violations[0])  # doctest: +ELLIPSIS
    max_speed: value 2.3 vs bound 1 at t = 3.5 s (...)
    """
    check_vehicle(vehicle)
    if not isinstance(trajectory, Trajectory):
        raise InvalidInput(f"trajectory must be a Trajectory (as plan or check_path return), "
                           f"got {type(trajectory).__name__}; the order is verify(vehicle, "
                           "trajectory, mission)")
    jumps = _validate_args(mission, tol, allowed_pitch_jumps, samples_per_segment)
    _validate_initial(initial_attitude, initial_speed)
    env = venv.active_environment(with_constraints(
        venv.active_environment(environment), constraints))
    out = check_waypoints_finite(trajectory)
    if out:
        return make_report(out, math.nan, math.nan, 0)
    knot_problems = knots_usable(trajectory)
    out += knot_problems
    knots_ok = not knot_problems
    times, points = trajectory.times, trajectory.points
    seg = make_segments(times, points, tol)
    current, current_problems = venv.chord_current(env, times, points)
    out += current_problems
    water = seg if current is None else make_segments(times, points, tol, current)
    knots = np.asarray(trajectory.attitude_knots, dtype=float) if knots_ok else np.zeros((0, 3))
    samples, interior, seg_of = sample_times(times, knots[:, 0], samples_per_segment)
    mission_violations, boundary = check_mission(trajectory, mission, tol)
    out += mission_violations
    out += check_depth(vehicle, trajectory, samples, tol)
    if env is not None:
        clear = venv.clearance_samples(times, points, knots[:, 0], samples_per_segment)
        out += venv.check_clearance(env, *clear, tol)
        out += check_constraints(env.constraints, trajectory, *clear)
    out += check_resimulation(trajectory, seg, interior, seg_of, tol)
    out += check_position_jumps(seg)
    att = attitude_mid(trajectory, water) if knots_ok else None
    kind, model = checks_of(vehicle), vehicle.model
    out += kind.motion(vehicle, model, water, att, tol)
    out += venv.check_acceleration(vehicle, water, tol, float(initial_speed))
    if knots_ok:
        out += check_initial_attitude(vehicle, trajectory, mission, tol, initial_attitude)
        out += check_attitude(vehicle, trajectory, tol)
        if kind.attitude is not None:
            out += kind.attitude(model, trajectory, tol, jumps)
        out += check_course(vehicle, trajectory, water, tol, samples_per_segment)
        if kind.turn is not None:
            out += kind.turn(model, trajectory, water, tol)
    energy = recompute_energy(vehicle, trajectory, water, tol)
    if vehicle.k_yaw > 0.0:
        energy += venv.yaw_energy(vehicle.k_yaw, knots, trajectory.start_time,
                                  trajectory.end_time) if knots_ok else math.nan
    out += check_energy(vehicle, trajectory, energy, tol)
    return make_report(out, energy, boundary, len(samples))
