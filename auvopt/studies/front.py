"""Energy-vs-arrival-time trade-off of one vehicle on one leg: ``auvopt.tradeoff``."""

from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.typing import NDArray

from auvopt.constraints import Constraint
from auvopt.environment import Environment, with_constraints
from auvopt.errors import InvalidInput, import_optional
from auvopt.mission import check_vehicle
from auvopt.nlp.options import PlanOptions
from auvopt.nlp.planner import default_planner, plan
from auvopt.nlp.sweep import SweepPoint, sweep
from auvopt.output.document import number
from auvopt.studies.engines import parse_engine, run_tasks
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["SweepTask", "TradeoffResult", "anchors", "arrival_grid", "check_times", "front_result",
           "patience", "tradeoff"]

FloatArray = NDArray[np.float64]
CSV_COLUMNS = ("vehicle", "arrival_time_s", "energy_J", "baseline_energy_J", "status",
               "iterations", "solve_seconds", "message")


@dataclass(frozen=True)
class SweepTask:
    """A chunk of one sweep: contiguous arrival times, solved in order with warm starts."""

    vehicle: Vehicle
    start: Waypoint
    stop: Waypoint
    durations: tuple[float, ...]
    options: PlanOptions
    warm: bool = True
    warm_solver: str = "ipopt"
    environment: Environment | None = None

    @property
    def size(self) -> int:
        """Points in the chunk."""
        return len(self.durations)

    def run(self, tick: Callable[[], None] | None = None) -> list[SweepPoint]:
        """Solve the chunk in this process (its planner cache builds the NLP once),
        calling ``tick()`` after each point."""
        return sweep(default_planner(), self.vehicle, self.start, self.stop, self.durations,
                     self.options, warm=self.warm, warm_solver=self.warm_solver,
                     environment=self.environment, on_point=tick)

    def failed(self, message: str) -> list[SweepPoint]:
        """Every point of the chunk reported as an error."""
        return [SweepPoint(T, "error", math.nan, math.nan, None, 0, 0.0, False, message)
                for T in self.durations]


#: besides its solves, a sweep point may take this long (guess, build, verification) [s]
POINT_OVERHEAD = 60.0


def patience(parts: Sequence[SweepTask]) -> float:
    """How long an engine may wait for the next chunk to finish [s]: the largest chunk's
    points, each within its solves' ``max_wall_time`` plus ``POINT_OVERHEAD`` (60 s)."""
    return max((p.size * (p.options.max_wall_time + POINT_OVERHEAD) for p in parts),
               default=math.inf)


def chunks(task: SweepTask, n: int) -> list[SweepTask]:
    """Split a sweep into ``n`` contiguous chunks (warm starts survive inside each)."""
    parts = [p for p in np.array_split(np.asarray(task.durations), max(1, n)) if len(p)]
    return [replace(task, durations=tuple(map(float, p))) for p in parts]


@dataclass(frozen=True)
class TradeoffResult:
    """The energy-vs-arrival-time front of one vehicle on one leg.

    Attributes
    ----------
    vehicle : str
    start, stop : Waypoint
    arrival_times : ndarray, shape (n,)
        Arrival times at the stop [s], ascending.
    energies : ndarray, shape (n,)
        Optimised energy [J] at each time (``nan`` where infeasible).
    baseline_energies : ndarray, shape (n,)
        The rule-based plan's energy [J] (``nan`` where it cannot make the time).
    status : ndarray of str, shape (n,)
        ``"optimal"``, ``"acceptable"``, ``"baseline_fallback"``, ``"infeasible"`` or
        ``"error"`` per point.
    trajectories : list of Trajectory or None
    earliest_arrival : float
        Earliest feasible arrival [s] (from the time objective); ``nan`` if unknown.
    energy_optimal_arrival : float or None
        With hotel power: the arrival time of least energy [s] (energy objective with a
        free arrival); None without hotel power (energy falls as ``1/T^2`` forever).
    energy_optimal_energy : float or None
        Its energy [J].
    iterations, solve_seconds : ndarray, shape (n,)
        Solver iterations and seconds per point.
    messages : list of str
    """

    vehicle: str
    start: Waypoint
    stop: Waypoint
    arrival_times: FloatArray
    energies: FloatArray
    baseline_energies: FloatArray
    status: NDArray[np.str_]
    trajectories: list[Trajectory | None]
    earliest_arrival: float
    energy_optimal_arrival: float | None = None
    energy_optimal_energy: float | None = None
    iterations: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    solve_seconds: FloatArray = field(default_factory=lambda: np.zeros(0))
    messages: list[str] = field(default_factory=list)

    @property
    def feasible(self) -> NDArray[np.bool_]:
        """Points with a verified trajectory."""
        return np.isfinite(self.energies)

    def knee(self) -> float | None:
        """Arrival time at the knee of the front [s] (where waiting longer stops paying):
        the feasible point farthest from the chord between the first and last points, with
        T and E each scaled to [0, 1] (Kneedle); None with fewer than 3 points."""
        ok = self.feasible
        if ok.sum() < 3:
            return None
        x, y = self.arrival_times[ok], self.energies[ok]
        x = (x - x[0]) / max(x[-1] - x[0], 1e-300)
        y = (y - y.min()) / max(y.max() - y.min(), 1e-300)
        dist = np.abs((y[-1] - y[0]) * x - (x[-1] - x[0]) * y + x[-1] * y[0] - y[-1] * x[0])
        return float(self.arrival_times[ok][int(np.argmax(dist))])

    def rows(self) -> list[dict[str, Any]]:
        """One dict per point, with the ``CSV_COLUMNS`` keys."""
        return [dict(zip(CSV_COLUMNS, (self.vehicle, float(t), float(e), float(b), str(s),
                                       int(i), float(sec), m)))
                for t, e, b, s, i, sec, m in zip(self.arrival_times, self.energies,
                                                  self.baseline_energies, self.status,
                                                  self.iterations, self.solve_seconds,
                                                  self.messages)]

    def to_csv(self, path: str | Path | IO[str]) -> Path | None:
        """Write the front as CSV (columns ``CSV_COLUMNS``) to a file path (returned) or
        an open text stream (left open; returns None)."""
        if not isinstance(path, (str, os.PathLike)):
            self._write_csv(path)
            return None
        p = Path(path)
        with p.open("w", newline="") as fh:
            self._write_csv(fh)
        return p

    def _write_csv(self, stream: IO[str]) -> None:
        w = csv.DictWriter(stream, fieldnames=CSV_COLUMNS)
        w.writeheader()
        w.writerows(self.rows())

    def to_json(self) -> str:
        """The front as a JSON document (newline-terminated).

        Keys ``vehicle``, ``start`` and ``stop`` (``t`` [s], ``x``, ``y``, ``z`` [m]),
        ``earliest_arrival``, ``energy_optimal_arrival``, ``knee`` [s] (null when
        unknown), ``energy_optimal_energy`` [J] and ``points``: one object per point with
        the ``CSV_COLUMNS`` keys. A number that is not finite (the energy of an
        infeasible point) is the string ``"nan"`` or ``"inf"``, as in trajectory files.
        """
        def opt(value: float | None) -> float | str | None:
            return None if value is None else number(value)

        def point(w: Waypoint) -> dict[str, float | None]:
            return {"t": w.t, "x": w.x, "y": w.y, "z": w.z}

        points = [{k: number(v) if isinstance(v, float) else v for k, v in row.items()}
                  for row in self.rows()]
        doc = {"vehicle": self.vehicle, "start": point(self.start), "stop": point(self.stop),
               "earliest_arrival": opt(self.earliest_arrival),
               "energy_optimal_arrival": opt(self.energy_optimal_arrival),
               "energy_optimal_energy": opt(self.energy_optimal_energy),
               "knee": opt(self.knee()), "points": points}
        return json.dumps(doc, indent=2) + "\n"

    def to_dataframe(self) -> Any:
        """The front as a ``pandas.DataFrame``, one row per point.

        Raises
        ------
        MissingDependency
            If pandas is not installed (``pip install 'auvopt[pandas]'``).
        """
        pd = import_optional("pandas", "TradeoffResult.to_dataframe", "pandas")
        return pd.DataFrame(self.rows())

    def plot(self, path: str | Path | None = None, ax: Any = None) -> Any:
        """Energy vs arrival time, with the baseline on the same axes.

        Saves to ``path`` when given; returns the matplotlib Figure.

        Raises
        ------
        MissingDependency
            If matplotlib is not installed (``pip install 'auvopt[plot]'``).
        """
        from auvopt.studies.plot import plot_fronts

        return plot_fronts({self.vehicle: self}, path=path, ax=ax,
                           title=f"{self.vehicle}: {_leg_text(self.start, self.stop)}")

    def format(self) -> str:
        """The front as an aligned text table, with the earliest and optimal arrivals."""
        lines = [f"{self.vehicle}: {_leg_text(self.start, self.stop)}",
                 f"earliest feasible arrival: {self.earliest_arrival:.3f} s"]
        if self.energy_optimal_arrival is not None:
            lines.append(f"energy-optimal arrival: {self.energy_optimal_arrival:.3f} s "
                         f"({self.energy_optimal_energy:.6g} J)")
        knee = self.knee()
        if knee is not None:
            lines.append(f"knee of the front: {knee:.3f} s")
        lines.append(f"{'arrival [s]':>12} {'energy [J]':>14} {'baseline [J]':>14}  status")
        for t, e, b, s in zip(self.arrival_times, self.energies, self.baseline_energies,
                              self.status):
            lines.append(f"{t:12.3f} {e:14.6g} {b:14.6g}  {s}")
        return "\n".join(lines)


def check_leg(start: object, stop: object) -> None:
    """``start`` and ``stop`` are Waypoints and the start has a time."""
    for name, w in (("start", start), ("stop", stop)):
        if not isinstance(w, Waypoint):
            raise InvalidInput(f"{name} must be a Waypoint, got {type(w).__name__}")
    if getattr(start, "t", None) is None:
        raise InvalidInput("the start waypoint needs a time")


def check_workers(workers: object) -> None:
    """``workers`` is None or a positive integer."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise InvalidInput(f"workers must be a positive integer, got {workers!r}")


def _leg_text(a: Waypoint, b: Waypoint) -> str:
    return f"({a.x:g}, {a.y:g}, {a.z:g}) -> ({b.x:g}, {b.y:g}, {b.z:g})"


def arrival_grid(earliest: float, t0: float, n: int, horizon: float | None,
                 optimal: float | None) -> FloatArray:
    """Default sweep: ``n`` geometric steps from just after the earliest arrival to the
    horizon (default: 10x the earliest duration, or 3x the energy-optimal one if later)."""
    d_min = earliest - t0
    if horizon is None:
        d_max = 10.0 * d_min
        if optimal is not None:
            d_max = max(d_max, 3.0 * (optimal - t0))
    else:
        d_max = horizon - t0
        if not d_max > d_min:
            raise InvalidInput(f"horizon {horizon:g} s is not after the earliest arrival "
                               f"{earliest:g} s")
    return t0 + np.geomspace(d_min * 1.001, d_max, n)


def check_times(times: Sequence[float], t0: float) -> FloatArray:
    try:
        arr = np.asarray(times, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InvalidInput(f"arrival_times must be numbers [s], got {times!r}") from None
    if arr.size == 0:
        raise InvalidInput("arrival_times must not be empty")
    if not np.all(np.isfinite(arr)):
        raise InvalidInput(f"arrival_times: arrival time {arr[~np.isfinite(arr)][0]} is not "
                           "finite [s]")
    if np.any(arr <= t0):
        raise InvalidInput(f"arrival time {arr[arr <= t0][0]:g} s is not after the start "
                           f"t={t0:g} s")
    return np.sort(arr)


def anchors(vehicle: Vehicle, start: Waypoint, stop: Waypoint, opts: PlanOptions,
             environment: Environment | None) -> tuple[float, float | None, float | None]:
    """Earliest arrival, and the energy-optimal arrival and energy (hotel power only).

    The battery does not bound the anchors: flat out may exceed it where slower points
    fit; each point of the sweep is checked against it.
    """
    vehicle = replace(vehicle, battery_capacity=math.inf)
    fast = plan(vehicle, [start, stop.at(None)], objective="time", grid=opts.grid,
                solver=opts.solver, environment=environment)
    earliest = float(start.t) + fast.duration  # type: ignore[arg-type]
    if vehicle.hotel_power <= 0:
        return earliest, None, None
    best = plan(vehicle, [start, stop.at(None)], objective="energy", grid=opts.grid,
                solver=opts.solver, environment=environment)
    return earliest, float(start.t) + best.duration, best.energy  # type: ignore[arg-type]


def tradeoff(vehicle: Vehicle, start: Waypoint, stop: Waypoint,
             arrival_times: Sequence[float] | None = None, *, n: int = 25,
             horizon: float | None = None, engine: str = "auto", workers: int | None = None,
             scheduler: object = None, progress: bool | None = None,
             warm_solver: str = "ipopt", warm: bool = True, chunk_size: int = 25,
             environment: Environment | None = None,
             constraints: Sequence[Constraint] | None = None, **options: Any
             ) -> TradeoffResult:
    """Energy-optimal trajectories of one leg for a range of arrival times.

    Each point minimises ``E = integral (P + P_hotel) dt`` [J] with the arrival fixed at
    ``T``; points are solved in ascending ``T``, each warm-started from its neighbour on
    the one NLP built for the leg (see :mod:`auvopt.nlp.sweep`).

    Parameters
    ----------
    vehicle : Vehicle
    start, stop : Waypoint
        The leg; ``stop.t`` is ignored.
    arrival_times : sequence of float, optional
        Arrival times [s] (absolute, > ``start.t``). Default: ``n`` times from just after
        the earliest feasible arrival (time objective) to ``horizon``.
    n : int
        Number of default times (>= 2).
    horizon : float, optional
        Latest default arrival [s]; default 10x the earliest duration (or 3x the
        energy-optimal one with hotel power).
    engine : {"auto", "serial", "processes", "dask"}
        Where chunks run; ``auto`` runs small sweeps in-process.
    workers : int, optional
        Worker processes (``processes``) or chunks (``dask``).
    scheduler : str or distributed.Client, optional
        Dask scheduler address ``tcp://HOST:PORT``: runs chunks on that cluster.
    progress : bool, optional
        Progress bar (default: on a terminal only).
    warm_solver : {"ipopt", "sqp-osqp"}
        Back end of the warm re-solves.
    warm : bool
        False solves every point cold (for comparisons).
    chunk_size : int
        Arrival times per task; each task warm-starts along its chunk. The chunks are the
        same on every engine, so every engine gives the same results.
    environment : Environment, optional
        Currents, seabed and no-go zones (see :func:`auvopt.plan`); the earliest arrival
        and every point are planned in it.
    constraints : sequence of Constraint, optional
        Conditions on position and time (:class:`~auvopt.constraints.Constraint`,
        ``docs/constraints.md``), added to the environment's own.
    **options
        :class:`~auvopt.nlp.options.PlanOptions` (``grid``, ``solver``, ...).

    Returns
    -------
    TradeoffResult
        Infeasible times are kept, with status ``"infeasible"``.

    Examples
    --------
    The paper's Remus leg at three arrival times: the later, the cheaper.

    >>> import auvopt
    >>> remus = auvopt.load_vehicle("remus")
    >>> start = auvopt.Waypoint(t=0.0, x=0.0, y=0.0, z=0.0)
    >>> stop = auvopt.Waypoint(t=None, x=15.0, y=0.0, z=40.0)
    >>> front = auvopt.tradeoff(remus, start, stop, arrival_times=[30.0, 60.0, 120.0])
    >>> print(f"earliest feasible arrival {front.earliest_arrival:.1f} s")
    earliest feasible arrival 21.6 s
    >>> [f"{e:.1f}" for e in front.energies]
    ['5597.9', '1311.2', '317.7']
    """
    check_vehicle(vehicle)
    opts = PlanOptions.from_kwargs(options)
    env = with_constraints(environment, constraints)
    parse_engine(engine, scheduler, 0)  # reject bad arguments before any solve
    check_leg(start, stop)
    check_workers(workers)
    if arrival_times is not None:
        check_times(arrival_times, float(start.t))  # type: ignore[arg-type]
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InvalidInput(f"chunk_size must be a positive integer, got {chunk_size!r}")
    if warm_solver not in ("ipopt", "sqp-osqp"):
        raise InvalidInput(f"unknown warm_solver {warm_solver!r}; known: ['ipopt', 'sqp-osqp']")
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise InvalidInput(f"n must be an integer >= 2, got {n!r}")
    t0 = float(start.t) if start.t is not None else math.nan
    if math.isnan(t0):
        raise InvalidInput("the start waypoint needs a time")
    earliest, t_opt, e_opt = anchors(vehicle, start, stop, opts, env)
    times = (arrival_grid(earliest, t0, n, horizon, t_opt) if arrival_times is None
             else check_times(arrival_times, t0))
    task = SweepTask(vehicle, start, stop.at(None), tuple(times - t0), opts, warm, warm_solver,
                     env)
    eng = parse_engine(engine, scheduler, len(times))
    parts = chunks(task, math.ceil(len(times) / chunk_size))
    points = [p for chunk in run_tasks(parts, eng, workers=workers, scheduler=scheduler,
                                       progress=progress, desc=vehicle.name,
                                       patience=patience(parts)) for p in chunk]
    return front_result(vehicle, start, stop, points, t0, earliest, t_opt, e_opt)


def front_result(vehicle: Vehicle, start: Waypoint, stop: Waypoint, points: Sequence[SweepPoint],
            t0: float, earliest: float, t_opt: float | None, e_opt: float | None
            ) -> TradeoffResult:
    return TradeoffResult(
        vehicle=vehicle.name, start=start, stop=stop.at(None),
        arrival_times=np.array([t0 + p.arrival_time for p in points]),
        energies=np.array([p.energy if p.trajectory is not None and p.status != "error"
                           else math.nan for p in points]),
        baseline_energies=np.array([p.baseline_energy for p in points]),
        status=np.array([p.status for p in points], dtype=str),
        trajectories=[p.trajectory for p in points],
        earliest_arrival=earliest, energy_optimal_arrival=t_opt, energy_optimal_energy=e_opt,
        iterations=np.array([p.iterations for p in points], dtype=np.int64),
        solve_seconds=np.array([p.solve_seconds for p in points]),
        messages=[p.message for p in points],
    )
