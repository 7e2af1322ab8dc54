"""The one result type of every planner: :class:`Trajectory`.

Between consecutive waypoints the vehicle moves in a straight line at constant velocity
(ns-3 ``WaypointMobilityModel`` semantics). The attitude (yaw, pitch) is a separate
piecewise-linear signal through *attitude knots*, so that in-place manoeuvres (rotate,
set pitch) show their rate-limited change while the position holds still.
"""

from __future__ import annotations

import numbers
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import IO, TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from auvopt.errors import InvalidInput
from auvopt.waypoint import Waypoint

if TYPE_CHECKING:
    from auvopt.environment import Environment
    from auvopt.environment.geo import GeoFrame
    from auvopt.vehicle import Vehicle

__all__ = ["GridData", "SolverStats", "Status", "TableRow", "Trajectory"]

FloatArray = NDArray[np.float64]
PathOrFile = str | os.PathLike[str] | IO[str]


class Status(str, Enum):
    """Outcome of a planner; compares equal to its string value."""

    BASELINE = "baseline"                    #: rule-based planner, feasible
    OPTIMAL = "optimal"                      #: NLP solved to tolerance and verified
    ACCEPTABLE = "acceptable"                #: NLP stopped at IPOPT's acceptable level, verified
    BASELINE_FALLBACK = "baseline_fallback"  #: NLP failed; this is the verified baseline

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class SolverStats:
    """What the NLP solver reported.

    Attributes
    ----------
    solver : str
        Back end name (``"ipopt"``, ``"fatrop"``, ``"sqp-osqp"``).
    return_status : str
        The solver's own status string.
    success : bool
        Whether the solver claimed success (before verification).
    iterations : int
        Iteration count.
    solve_seconds : float
        Wall time of the solve call [s] (excludes building the NLP).
    objective : float
        Final objective value.
    """

    solver: str
    return_status: str
    success: bool
    iterations: int
    solve_seconds: float
    objective: float


def _same_array(a: ArrayLike, b: ArrayLike) -> bool:
    """Equal shapes and values (NaN equal to NaN where both are NaN)."""
    x, y = np.asarray(a), np.asarray(b)
    if x.shape != y.shape:
        return False
    if x.dtype.kind in "fc" or y.dtype.kind in "fc":
        return bool(np.array_equal(x, y, equal_nan=True))
    return bool(np.array_equal(x, y))


def _close_array(a: ArrayLike, b: ArrayLike, rtol: float, atol: float) -> bool:
    """Equal shapes and ``|a - b| <= atol + rtol |b|`` everywhere (NaN close to NaN,
    an infinity only to the same infinity)."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return x.shape == y.shape and bool(np.allclose(x, y, rtol=rtol, atol=atol, equal_nan=True))


def _check_tolerance(name: str, value: object) -> float:
    """A tolerance: a real number, finite and >= 0."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise InvalidInput(f"{name} must be a finite number >= 0, got {value!r}")
    out = float(value)
    if not (np.isfinite(out) and out >= 0.0):
        raise InvalidInput(f"{name} must be a finite number >= 0, got {value!r}")
    return out


def _solvers_match(a: SolverStats | None, b: SolverStats | None, rtol: float | None,
                   atol: float = 0.0) -> bool:
    """Both None, or the same strings, flag and count and the numbers equal (``rtol``
    None, NaN equal to NaN) or close."""
    if a is None or b is None:
        return a is b
    if (a.solver, a.return_status, a.success, a.iterations) != (
            b.solver, b.return_status, b.success, b.iterations):
        return False
    numbers = ([a.solve_seconds, a.objective], [b.solve_seconds, b.objective])
    if rtol is None:
        return _same_array(*numbers)
    return _close_array(*numbers, rtol, atol)


@dataclass(frozen=True, eq=False)
class GridData:
    """The NLP's discrete solution: states at nodes, controls on intervals.

    Two are equal (``==``) when their names are and their arrays have the same shapes and
    values (numpy, NaN equal to NaN); not hashable, as its arrays are not.

    Attributes
    ----------
    times : ndarray, shape (N+1,)
        Node times [s].
    states : ndarray, shape (N+1, nx)
        State values at the nodes, columns named by ``state_names``.
    controls : ndarray, shape (N, nu)
        Piecewise-constant controls on the N intervals, columns named by ``control_names``.
    state_names, control_names : tuple of str
    phase_of_interval : ndarray of int, shape (N,)
        The phase (leg or glider sub-leg) each interval belongs to.
    """

    times: FloatArray
    states: FloatArray
    controls: FloatArray
    state_names: tuple[str, ...]
    control_names: tuple[str, ...]
    phase_of_interval: NDArray[np.int64]

    __hash__ = None  # type: ignore[assignment]  # arrays: equal by value, not hashable

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, GridData):
            return NotImplemented
        return (tuple(self.state_names) == tuple(other.state_names)
                and tuple(self.control_names) == tuple(other.control_names)
                and all(_same_array(getattr(self, n), getattr(other, n))
                        for n in ("times", "states", "controls", "phase_of_interval")))

    def _allclose(self, other: GridData, rtol: float, atol: float) -> bool:
        """The names and ``phase_of_interval`` equal, times, states and controls close."""
        return (tuple(self.state_names) == tuple(other.state_names)
                and tuple(self.control_names) == tuple(other.control_names)
                and _same_array(self.phase_of_interval, other.phase_of_interval)
                and all(_close_array(getattr(self, n), getattr(other, n), rtol, atol)
                        for n in ("times", "states", "controls")))


class TableRow(NamedTuple):
    """One row of :meth:`Trajectory.table`, like the paper's Table 2."""

    time: float
    x: float
    y: float
    z: float
    action: str


def _piecewise_linear(knots_t: FloatArray, values: FloatArray, t: FloatArray) -> FloatArray:
    """Evaluate a piecewise-linear signal; at a repeated knot time the later value wins."""
    idx = np.searchsorted(knots_t, t, side="right") - 1
    idx = np.clip(idx, 0, len(knots_t) - 2)
    t0, t1 = knots_t[idx], knots_t[idx + 1]
    span = t1 - t0
    frac = np.divide(t - t0, span, out=np.ones_like(t), where=span > 0)
    frac = np.clip(frac, 0.0, 1.0)
    v0, v1 = values[idx], values[idx + 1]
    out: FloatArray = v0 + (v1 - v0) * frac[:, None] if values.ndim == 2 else v0 + (v1 - v0) * frac
    return out


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A planned, verified trajectory.

    ``a == b`` compares every field by value (arrays with numpy, NaN equal to NaN; the
    ``grid`` and ``solver`` too), so a trajectory equals itself read back from
    :meth:`to_json` or :meth:`to_csv`; :meth:`allclose` compares the numbers within a
    tolerance. Not hashable (its lists and arrays are not).

    Attributes
    ----------
    waypoints : list of Waypoint
        Time-ordered, start and stop included. Straight constant-velocity motion between.
    actions : list of str
        The action that starts at each waypoint, ``"stop"`` last. The baseline's:
        ``"dive"``, ``"rise"``, ``"set pitch"``, ``"set yaw"``, ``"go straight"``,
        ``"hold"``; the NLP's, per interval: ``"dive"``, ``"climb"``, ``"turn"``,
        ``"straight"``, ``"hold"`` (:func:`auvopt.nlp.models.base.moving_labels`).
    energy : float
        ``integral of P dt`` over the trajectory [J], hotel power included.
    status : Status
        How it was obtained; ``str(status)`` is one of the :class:`Status` values.
    vehicle : str
        Name of the vehicle.
    planner : str
        ``"baseline"`` or ``"nlp"``.
    attitude_knots : ndarray, shape (K, 3)
        Columns time [s], yaw [rad] (unwrapped), pitch [rad]; piecewise linear between.
    message : str
        Human-readable note (e.g. why a fallback happened).
    grid : GridData or None
        The NLP's node states and interval controls (None for the baseline).
    solver : SolverStats or None
        NLP solver statistics (None for the baseline).
    lumped_pitch_resets : tuple of float
        Times [s] where the baseline torpedo's pitch returns to 0 at once: the paper lumps
        the reset's time into the leg's initial ``set pitch`` hold.
    """

    waypoints: list[Waypoint]
    actions: list[str]
    energy: float
    status: Status
    vehicle: str
    planner: str
    attitude_knots: FloatArray
    message: str = ""
    grid: GridData | None = None
    solver: SolverStats | None = None
    lumped_pitch_resets: tuple[float, ...] = ()
    _times: FloatArray = field(init=False, repr=False, compare=False)
    _points: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        times = np.array([w.t for w in self.waypoints], dtype=float)
        points = np.array([w.position for w in self.waypoints], dtype=float).reshape(-1, 3)
        if len(self.actions) != len(self.waypoints):
            raise InvalidInput(
                f"{len(self.actions)} actions for {len(self.waypoints)} waypoints"
            )
        if len(times) < 2 or np.any(np.diff(times) < 0):
            raise InvalidInput("a trajectory needs >= 2 waypoints in time order")
        object.__setattr__(self, "_times", times)
        object.__setattr__(self, "_points", points)

    __hash__ = None  # type: ignore[assignment]  # lists and arrays: equal by value

    def __eq__(self, other: object) -> bool:
        """Every field equal: waypoints, actions, energy, status, vehicle, planner,
        attitude knots, message, grid, solver and lumped pitch resets (arrays and floats
        by value with numpy, NaN equal to NaN); NotImplemented for another type."""
        if not isinstance(other, Trajectory):
            return NotImplemented
        return (self._labels() == other._labels()
                and list(self.waypoints) == list(other.waypoints)
                and _same_array(self.energy, other.energy)
                and _same_array(self.attitude_knots, other.attitude_knots)
                and self.grid == other.grid
                and _solvers_match(self.solver, other.solver, None)
                and _same_array(np.asarray(self.lumped_pitch_resets, dtype=float),
                                np.asarray(other.lumped_pitch_resets, dtype=float)))

    def _labels(self) -> tuple[object, ...]:
        """The fields that are not numbers: compared exactly by both comparisons."""
        return (list(self.actions), str(self.status), self.vehicle, self.planner,
                self.message)

    def allclose(self, other: Trajectory, *, rtol: float = 1e-9, atol: float = 1e-12
                 ) -> bool:
        """Whether ``other`` is this trajectory to within a tolerance.

        Every number must satisfy ``|a - b| <= atol + rtol * |b|`` (``b`` from ``other``;
        NaN matches NaN, an infinity only the same infinity): the waypoints' times
        [s] and positions [m], the attitude knots [s, rad], the energy [J], the lumped
        pitch resets [s], the grid's times, states and controls and the solver's time and
        objective. Everything else must be identical: the actions, status, vehicle,
        planner, message, the shapes of the arrays, the grid's names and phases, the
        solver's name, status, success flag and iteration count; ``grid`` and ``solver``
        both present or both None.

        Parameters
        ----------
        other : Trajectory
            The trajectory to compare with, such as one read back from a file.
        rtol : float
            Relative tolerance, finite and ``>= 0``.
        atol : float
            Absolute tolerance in each number's unit, finite and ``>= 0``.

        Returns
        -------
        bool
            True when every number is within the tolerance and the rest is identical.

        Raises
        ------
        InvalidInput
            If ``other`` is not a Trajectory, or a tolerance is negative or not finite.
        """
        if not isinstance(other, Trajectory):
            raise InvalidInput(f"allclose compares two trajectories, got "
                               f"{type(other).__name__}")
        rtol, atol = _check_tolerance("rtol", rtol), _check_tolerance("atol", atol)
        if (self.grid is None) != (other.grid is None):
            return False
        mine = np.column_stack([self._times, self._points])
        theirs = np.column_stack([other._times, other._points])
        return (self._labels() == other._labels()
                and _close_array(mine, theirs, rtol, atol)
                and _close_array(self.energy, other.energy, rtol, atol)
                and _close_array(self.attitude_knots, other.attitude_knots, rtol, atol)
                and _close_array(self.lumped_pitch_resets, other.lumped_pitch_resets,
                                 rtol, atol)
                and (self.grid is None or other.grid is None
                     or self.grid._allclose(other.grid, rtol, atol))
                and _solvers_match(self.solver, other.solver, rtol, atol))

    @property
    def success(self) -> bool:
        """True unless the result is a fallback."""
        return self.status is not Status.BASELINE_FALLBACK

    @property
    def start_time(self) -> float:
        """Time of the first waypoint [s]."""
        return float(self._times[0])

    @property
    def end_time(self) -> float:
        """Time of the last waypoint [s]."""
        return float(self._times[-1])

    @property
    def duration(self) -> float:
        """``end_time - start_time`` [s]."""
        return self.end_time - self.start_time

    @property
    def times(self) -> FloatArray:
        """Waypoint times, shape (n,) [s]."""
        out: FloatArray = self._times.copy()
        return out

    @property
    def points(self) -> FloatArray:
        """Waypoint positions, shape (n, 3) [m]."""
        out: FloatArray = self._points.copy()
        return out

    def _check_times(self, t: ArrayLike) -> FloatArray:
        arr = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        if not np.all(np.isfinite(arr)):
            raise InvalidInput("sample times must be finite")
        slack = 1e-9 * max(1.0, abs(self.end_time))
        bad = (arr < self.start_time - slack) | (arr > self.end_time + slack)
        if np.any(bad):
            raise InvalidInput(
                f"sample time {arr[bad][0]} outside the trajectory's span "
                f"[{self.start_time}, {self.end_time}] s"
            )
        out: FloatArray = np.clip(arr, self.start_time, self.end_time)
        return out

    def positions(self, t: ArrayLike) -> FloatArray:
        """Positions at the times ``t`` (scalar or array inside the span).

        Returns
        -------
        ndarray, shape (n, 3)
            x, y, z [m], straight-line constant-velocity interpolation between waypoints.
        """
        return _piecewise_linear(self._times, self._points, self._check_times(t))

    def segment_velocities(self) -> FloatArray:
        """Velocity of every segment, ``(p_{i+1} - p_i) / (t_{i+1} - t_i)``, shape (n-1, 3)
        [m/s]; 0 for a segment of zero duration (an instantaneous attitude change)."""
        dt = np.diff(self._times)
        dp = np.diff(self._points, axis=0)
        out: FloatArray = np.divide(dp, dt[:, None], out=np.zeros_like(dp),
                                    where=dt[:, None] > 0)
        return out

    def velocities(self, t: ArrayLike) -> FloatArray:
        """Velocities ``dp/dt`` at the times ``t``, shape (n, 3) [m/s].

        The velocity of the segment that starts at or before ``t`` (right-continuous).
        """
        tt = self._check_times(t)
        seg = np.clip(np.searchsorted(self._times, tt, side="right") - 1, 0, len(self._times) - 2)
        out: FloatArray = self.segment_velocities()[seg]
        return out

    def attitude(self, t: ArrayLike, *, wrap: bool = True) -> FloatArray:
        """Yaw and pitch at the times ``t``.

        Parameters
        ----------
        t : float or array_like
            Times inside the span [s].
        wrap : bool
            Wrap the yaw to (-pi, pi] (default); False gives the continuous yaw.

        Returns
        -------
        ndarray, shape (n, 2)
            Yaw ``psi`` and pitch ``theta`` (flight-path angle, positive descending) [rad].
        """
        tt = self._check_times(t)
        k = self.attitude_knots
        out = _piecewise_linear(k[:, 0], k[:, 1:], tt)
        if wrap:
            out[:, 0] = np.pi - np.mod(np.pi - out[:, 0], 2.0 * np.pi)
        return out

    def table(self) -> list[TableRow]:
        """Rows of time, x, y, z, action (one per waypoint)."""
        return [
            TableRow(float(w.t), w.x, w.y, w.z, a)  # type: ignore[arg-type]
            for w, a in zip(self.waypoints, self.actions)
        ]

    def format_table(self) -> str:
        """The :meth:`table` as aligned text."""
        lines = [f"{'time [s]':>12} {'x [m]':>12} {'y [m]':>12} {'z [m]':>12}  action"]
        lines += [
            f"{r.time:12.3f} {r.x:12.3f} {r.y:12.3f} {r.z:12.3f}  {r.action}"
            for r in self.table()
        ]
        return "\n".join(lines)

    def summary(self) -> str:
        """One line: vehicle, planner, status, duration and energy."""
        how = self.planner if self.planner == str(self.status) else f"{self.planner}, {self.status}"
        return (
            f"{self.vehicle} [{how}]: {len(self.waypoints)} waypoints, "
            f"duration {self.duration:.3f} s, energy {self.energy:.3f} J"
        )


    def to_json(self, path: PathOrFile | None = None, *,
                mission: Sequence[Waypoint] | None = None, vehicle: Vehicle | None = None,
                environment: Environment | None = None, origin: GeoFrame | None = None
                ) -> str:
        """The trajectory as JSON that :meth:`from_json` reads back exactly.

        Parameters
        ----------
        path : str, os.PathLike or text stream, optional
            Also write it there.
        mission : sequence of Waypoint, optional
            The waypoints asked for, kept in the file.
        vehicle : Vehicle, optional
            Its parameters are kept in the file, with the power [W] of every segment.
        environment : Environment, optional
            Its description is kept in the file (and the power is through the water).
        origin : GeoFrame, optional
            The plane's geographic origin: the file also holds every waypoint's latitude
            and longitude.

        Returns
        -------
        str
            The document (:func:`auvopt.output.files.to_json`, ``docs/output.md``).
        """
        from auvopt.output.files import to_json

        return to_json(self, path, mission=mission, vehicle=vehicle, environment=environment,
                       origin=origin)

    @classmethod
    def from_json(cls, path_or_text: str | os.PathLike[str]) -> Trajectory:
        """Read a trajectory written by :meth:`to_json`: the document itself (a string
        starting with ``{``) or its file's path (:func:`auvopt.output.files.from_json`)."""
        from auvopt.output.files import from_json

        return from_json(path_or_text)

    def to_csv(self, path: PathOrFile | None = None, *,
               mission: Sequence[Waypoint] | None = None, vehicle: Vehicle | None = None,
               environment: Environment | None = None, origin: GeoFrame | None = None
               ) -> str:
        """The trajectory as CSV that :meth:`from_csv` reads back exactly: ``# key: value``
        lines, then one row per waypoint with units in the column names (``time [s]``,
        ``x [m]``, ...). Parameters as for :meth:`to_json`; returns the text
        (:func:`auvopt.output.files.to_csv`, ``docs/output.md``)."""
        from auvopt.output.files import to_csv

        return to_csv(self, path, mission=mission, vehicle=vehicle, environment=environment,
                      origin=origin)

    @classmethod
    def from_csv(cls, path: PathOrFile) -> Trajectory:
        """Read a trajectory written by :meth:`to_csv` (a path or an open text stream)."""
        from auvopt.output.files import from_csv

        return from_csv(path)

    def to_dataframe(self, vehicle: Vehicle | None = None,
                     environment: Environment | None = None) -> Any:
        """One row per waypoint as a ``pandas.DataFrame`` indexed by time [s], units in
        ``df.attrs["units"]``; needs pandas (:func:`auvopt.output.frames.to_dataframe`)."""
        from auvopt.output.frames import to_dataframe

        return to_dataframe(self, vehicle, environment)

    def to_xarray(self, vehicle: Vehicle | None = None,
                  environment: Environment | None = None) -> Any:
        """One entry per waypoint as an ``xarray.Dataset`` along ``time`` [s], units in each
        variable's ``attrs``; needs xarray (:func:`auvopt.output.frames.to_xarray`)."""
        from auvopt.output.frames import to_xarray

        return to_xarray(self, vehicle, environment)

    def plot(self, path: str | os.PathLike[str] | None = None, *, view: str = "auto",
             environment: Environment | None = None, title: str = "") -> Any:
        """Draw the path in plan view, depth profile and/or 3-D, with the environment's
        zones, seabed and current; needs matplotlib
        (:func:`auvopt.output.views.plot_trajectory`). Returns the Figure."""
        from auvopt.output.views import plot_trajectory

        return plot_trajectory(self, path, view=view, environment=environment, title=title)


def make_attitude_knots(rows: Sequence[tuple[float, float, float]]) -> FloatArray:
    """Stack ``(t, yaw, pitch)`` rows into the ``attitude_knots`` array."""
    return np.asarray(rows, dtype=float).reshape(-1, 3)
