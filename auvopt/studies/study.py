"""Studies over several vehicles and missions (``auvopt.study``, in ``auvopt.studies``).

One sweep per (vehicle, mission); each sweep is cut into chunks of contiguous arrival
times (warm starts survive inside a chunk) and the chunks run on the chosen engine.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from auvopt.constraints import Constraint
from auvopt.environment import Environment, with_constraints
from auvopt.errors import InvalidInput
from auvopt.nlp.options import PlanOptions
from auvopt.nlp.sweep import SweepPoint
from auvopt.studies.engines import parse_engine, run_tasks
from auvopt.studies.front import (
    CSV_COLUMNS,
    SweepTask,
    TradeoffResult,
    anchors,
    arrival_grid,
    check_leg,
    check_times,
    check_workers,
    chunks,
    front_result,
    patience,
)
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["StudyResult", "study"]

Mission = tuple[Waypoint, Waypoint]


@dataclass(frozen=True)
class StudyResult:
    """Fronts of every (vehicle, mission) pair.

    Attributes
    ----------
    fronts : dict
        ``{(vehicle name, mission name): TradeoffResult}``.
    """

    fronts: dict[tuple[str, str], TradeoffResult]

    @property
    def missions(self) -> list[str]:
        """Mission names, in input order."""
        return list(dict.fromkeys(m for _, m in self.fronts))

    @property
    def vehicles(self) -> list[str]:
        """Vehicle names, in input order."""
        return list(dict.fromkeys(v for v, _ in self.fronts))

    def rows(self) -> list[dict[str, Any]]:
        """One dict per (vehicle, mission, time): the tradeoff CSV columns plus ``mission``."""
        return [{"mission": m, **row} for (_, m), fr in self.fronts.items() for row in fr.rows()]

    def to_csv(self, path: str | Path) -> Path:
        """The table of vehicles x missions x times as CSV; returns the path."""
        p = Path(path)
        with p.open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=("mission", *CSV_COLUMNS))
            w.writeheader()
            w.writerows(self.rows())
        return p

    def cheapest(self, mission: str, arrival_time: float) -> tuple[str, float] | None:
        """The vehicle with the least energy for ``mission`` among points at
        ``arrival_time`` (within 1e-9 relative), and that energy; None if none is feasible."""
        best: tuple[str, float] | None = None
        for (v, m), fr in self.fronts.items():
            if m != mission:
                continue
            hit = np.isclose(fr.arrival_times, arrival_time, rtol=1e-9) & fr.feasible
            if hit.any():
                e = float(fr.energies[hit][0])
                if best is None or e < best[1]:
                    best = (v, e)
        return best

    def plot(self, directory: str | Path, prefix: str = "study") -> list[Path]:
        """One figure per mission comparing the vehicles; returns the files written."""
        from auvopt.studies.plot import plot_fronts

        out = []
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        for m in self.missions:
            fronts = {v: fr for (v, mm), fr in self.fronts.items() if mm == m}
            path = d / f"{prefix}_{_slug(m)}.png"
            fig = plot_fronts(fronts, path=path, title=f"mission {m}")
            import matplotlib.pyplot as plt

            plt.close(fig)
            out.append(path)
        return out


def _slug(text: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in text).strip("_") or "mission"


def _named(missions: Mapping[str, Mission] | Sequence[Mission]) -> dict[str, Mission]:
    named = dict(missions) if isinstance(missions, Mapping) else {
        f"m{i}": m for i, m in enumerate(missions)}
    for name, m in named.items():
        if not (isinstance(m, (tuple, list)) and len(m) == 2):
            raise InvalidInput(f"mission {name} must be a (start, stop) pair of Waypoints, "
                               f"got {type(m).__name__}")
        check_leg(*m)
    return named


def study(vehicles: Sequence[Vehicle], missions: Mapping[str, Mission] | Sequence[Mission],
          arrival_times: Sequence[float] | None = None, *, n: int = 20,
          engine: str = "auto", workers: int | None = None, scheduler: object = None,
          chunk_size: int = 25, progress: bool | None = None, warm_solver: str = "ipopt",
          environment: Environment | None = None,
          constraints: Sequence[Constraint] | None = None, **options: Any) -> StudyResult:
    """Energy-vs-arrival-time fronts of every vehicle on every mission.

    Parameters
    ----------
    vehicles : sequence of Vehicle
    missions : mapping name -> (start, stop), or sequence of (start, stop)
        Legs; ``stop.t`` is ignored. Unnamed missions are called ``m0``, ``m1``, ...
    arrival_times : sequence of float, optional
        The same arrival times [s] for every pair; default: per pair, ``n`` times from its
        earliest feasible arrival (see :func:`auvopt.tradeoff`).
    engine, workers, scheduler, progress, warm_solver
        As in :func:`auvopt.tradeoff`; ``auto`` uses worker processes from 200 points up.
    chunk_size : int
        Arrival times per task (each task warm-starts along its chunk).
    environment : Environment, optional
        Currents, seabed and no-go zones, shared by every mission (see :func:`auvopt.plan`).
    constraints : sequence of Constraint, optional
        Conditions on position and time (:class:`~auvopt.constraints.Constraint`,
        ``docs/constraints.md``), added to the environment's own.
    **options
        :class:`~auvopt.nlp.options.PlanOptions`.

    Returns
    -------
    StudyResult
    """
    opts = PlanOptions.from_kwargs(options)
    env = with_constraints(environment, constraints)
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InvalidInput(f"chunk_size must be a positive integer, got {chunk_size!r}")
    named = _named(missions)
    parse_engine(engine, scheduler, 0)  # reject a bad engine before any solve
    check_workers(workers)
    if not vehicles or not named:
        raise InvalidInput("a study needs at least one vehicle and one mission")
    names = [v.name for v in vehicles]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InvalidInput(f"vehicles must have distinct names, {dup} appear more than once "
                           "(rename one: dataclasses.replace(vehicle, name=...))")
    plans: dict[tuple[str, str], tuple[SweepTask, float, float, float | None, float | None]] = {}
    for veh in vehicles:
        for name, (start, stop) in named.items():
            t0 = float(start.t) if start.t is not None else math.nan
            if math.isnan(t0):
                raise InvalidInput(f"mission {name}: the start waypoint needs a time")
            earliest, t_opt, e_opt = anchors(veh, start, stop, opts, env)
            times = (arrival_grid(earliest, t0, n, None, t_opt) if arrival_times is None
                     else check_times(arrival_times, t0))
            task = SweepTask(veh, start, stop.at(None), tuple(times - t0), opts, True, warm_solver,
                             env)
            plans[(veh.name, name)] = (task, t0, earliest, t_opt, e_opt)
    total = sum(p[0].size for p in plans.values())
    eng = parse_engine(engine, scheduler, total)
    tasks, owner = [], []
    for key, (task, *_rest) in plans.items():
        parts = chunks(task, math.ceil(task.size / chunk_size))
        tasks += parts
        owner += [key] * len(parts)
    results = run_tasks(tasks, eng, workers=workers, scheduler=scheduler, progress=progress,
                        desc="study", patience=patience(tasks))
    points: dict[tuple[str, str], list[SweepPoint]] = {k: [] for k in plans}
    for key, pts in zip(owner, results):
        points[key] += pts
    fronts = {}
    for key, (_, t0, earliest, t_opt, e_opt) in plans.items():
        veh = next(v for v in vehicles if v.name == key[0])
        start, stop = named[key[1]]
        fronts[key] = front_result(veh, start, stop, points[key], t0, earliest, t_opt, e_opt)
    return StudyResult(fronts)
