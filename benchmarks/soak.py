"""A soak: many random missions of every kind, each result checked again.

Seeded random missions (``--n``, default 10,000): every bundled vehicle (Typhoon,
MARTA, Remus, SeaGlider; a Remus also with a minimum speed and a turn radius), every
objective (energy, time, weighted), in still water, a uniform current, a gridded
current (a double gyre sampled on a grid), over a flat seabed or a seamount with a
minimum altitude, across an island (a seamount that breaks the surface on the first
leg), around a no-go cylinder, and with the constraints of
``docs/constraints.md`` (an operating area that holds the mission, an acoustic range
to a buoy during a window). Legs get 1.3-4x their fastest time by the rule-based
plan's bound (the glider 1.1-1.5x), so most missions can be flown and some cannot.

Every call runs ``auvopt.plan`` with ``max_wall_time`` (default 30 s) on a Dask cluster
(a ``LocalCluster`` of ``--workers`` processes by default; ``--scheduler tcp://...``
for an existing one) or, with ``--engine processes``, a local process pool. Each result
is checked again with ``auvopt.verify.verify`` in its environment and constraints, and
counted as: verified (optimal or acceptable), fallback (a verified guess), proven
infeasible (``InfeasibleMission`` whose message states a proof), ``SolverError``, over
the wall-time budget (the call took longer than ``max_wall_time`` plus 30 s), crash
(any other exception), unverified (a returned trajectory that fails the check) and
proofless (an ``InfeasibleMission`` without "proof" or a limit in its message). The
promise is 0 crashes, 0 unverified and 0 proofless verdicts.

A watchdog bounds every mission: a worker whose mission is still running
``HANG_GRACE`` seconds after its ``max_wall_time`` writes the stacks of its threads
(``faulthandler``, which needs no GIL, so a solver stuck in C is caught too) to
``watch/<k>.stack`` in ``--out`` and exits. The mission is counted as hung, with the
innermost frames as its detail, and the run goes on with a new worker (Dask's nanny
restarts it; a process pool is rebuilt). A worker that dies in any other way leaves a
crash row with its fatal-error dump. Missions that were only waiting on the dead worker
are run again. With ``--scheduler`` the workers must see ``--out`` (a shared file
system) for this; without it, a death counts as a crash after three tries.

Usage: ``python benchmarks/soak.py [--n 10000] [--seed 0] [--workers 2]
[--engine dask|processes] [--scheduler ADDRESS] [--max-wall-time 30] [--out DIR]
[--resume] [--report]``. Each mission's row is appended to ``soak.csv`` in ``--out`` as
it finishes (with the revision it ran at), so a run that is stopped keeps what it did;
``--resume`` runs only the missions of the seed that file does not hold yet, and
``--report`` runs none (the table of what the file holds). At the end it prints the
counts per vehicle and in all (over every row of the seed in the file) and writes
``soak.json`` and ``soak.txt``.
"""

from __future__ import annotations

import argparse
import csv
import faulthandler
import math
import time
import traceback
import warnings
from collections import Counter
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any, TextIO

import numpy as np
from _common import (
    RESULTS,
    Text,
    dict_table,
    git_revision,
    loadavg,
    machine,
    machine_line,
    write_json,
)

VEHICLES = ("typhoon", "marta", "remus", "remus-turning", "seaglider")
OBJECTIVES = ("energy", "energy", "time", "weighted")
ENVIRONMENTS = ("still", "uniform", "gridded", "seabed", "seamount", "island", "zone", "area",
                "range")
OUTCOMES = ("verified", "fallback", "infeasible", "solver_error", "over_time", "hung",
            "crash", "unverified", "proofless")
#: seconds past ``max_wall_time`` after which a mission counts as hung (its worker exits)
HANG_GRACE = 120.0
#: runs of a mission whose worker died before it could say why, before it is a crash
TRIES = 3
#: the columns of ``soak.csv``
FIELDS = ("seed", "k", "vehicle", "objective", "environment", "legs", "outcome", "status",
          "seconds", "energy", "revision", "detail")


def mission_spec(k: int, seed: int) -> dict[str, Any]:
    """Mission ``k`` of the soak as plain data (picklable, rebuilt in the worker)."""
    rng = np.random.default_rng([seed, k])
    vehicle = VEHICLES[k % len(VEHICLES)]
    legs = int(rng.integers(1, 4))
    points = rng.uniform([-150.0, -150.0, 2.0], [150.0, 150.0, 60.0], size=(legs + 1, 3))
    glider = vehicle == "seaglider"
    slack = rng.uniform(1.1, 1.5, legs) if glider else rng.uniform(1.3, 4.0, legs)
    return {"k": k, "vehicle": vehicle, "points": points.tolist(), "slack": slack.tolist(),
            "objective": str(rng.choice(OBJECTIVES)),
            "environment": ENVIRONMENTS[int(rng.integers(0, len(ENVIRONMENTS)))],
            "current": rng.uniform(-0.1, 0.1, 2).tolist()}


def _vehicle(name: str) -> Any:
    import auvopt

    if name == "remus-turning":
        return auvopt.load_vehicle("remus").with_options(min_speed=0.5, min_turn_radius=8.0)
    return auvopt.load_vehicle(name)


def _timed(vehicle: Any, points: list[list[float]], slack: list[float]) -> list[Any]:
    """Waypoints with each leg ``slack`` times its fastest flight by the mean-speed bound
    (horizontal at max_speed, vertical at the kind's vertical bound, a turn in place)."""
    from auvopt import Waypoint
    from auvopt.vehicle import GliderParams, HoverParams

    model = vehicle.model
    if isinstance(model, HoverParams):
        vertical = model.max_heave_speed
    elif isinstance(model, GliderParams):
        vertical = 0.5 * vehicle.max_speed * math.sin(model.max_pitch)
    else:
        vertical = vehicle.max_speed * math.sin(model.max_pitch)
    horizontal = vehicle.max_speed * (0.6 if isinstance(model, GliderParams) else 1.0)
    wps, t = [Waypoint(0.0, *points[0])], 0.0
    for p, s in zip(points[1:], slack):
        q = wps[-1].position
        fastest = max(math.dist(p[:2], q[:2]) / horizontal, abs(p[2] - q[2]) / vertical, 1.0)
        fastest += math.pi / vehicle.max_yaw_rate
        t += s * fastest
        wps.append(Waypoint(t, *p))
    return wps


def _environment(spec: dict[str, Any], wps: list[Any]) -> tuple[Any, list[Any]]:
    """The environment and constraints of a spec."""
    import auvopt

    kind, c = spec["environment"], spec["current"]
    pts = np.array([w.position for w in wps])
    if kind == "uniform":
        return auvopt.Environment(current=auvopt.UniformCurrent(c[0], c[1], 0.0)), []
    if kind == "gridded":
        gyre = auvopt.DoubleGyre(A=0.02, eps=0.0, omega=0.0, Lx=400.0, Ly=200.0)
        x, y, z = np.linspace(-250, 250, 21), np.linspace(-250, 250, 21), np.array([0., 100.])
        X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
        uv = gyre.velocity(np.column_stack([X.ravel(), Y.ravel(), Z.ravel()]),
                           np.zeros(X.size))
        grid = auvopt.GriddedCurrent(x, y, z, uv[:, 0].reshape(X.shape),
                                     uv[:, 1].reshape(X.shape))
        return auvopt.Environment(current=grid), []
    if kind == "seabed":
        return auvopt.Environment(seabed=auvopt.FlatSeabed(float(pts[:, 2].max()) + 20.0),
                                  min_altitude=5.0), []
    if kind == "seamount":
        mid = pts[:, :2].mean(axis=0)
        deep = float(pts[:, 2].max()) + 40.0
        mount = auvopt.Seamount(depth=deep, height=0.5 * deep, x0=float(mid[0]),
                                y0=float(mid[1]), radius=40.0)
        return auvopt.Environment(seabed=mount, min_altitude=2.0), []
    if kind == "island":  # land across the first leg: routed round, or proven in the way
        mid = pts[:2, :2].mean(axis=0)
        deep = float(pts[:, 2].max()) + 30.0
        isle = auvopt.Seamount(depth=deep, height=deep + 10.0, x0=float(mid[0]),
                               y0=float(mid[1]) + 2.0, radius=15.0)
        return auvopt.Environment(seabed=isle, min_altitude=2.0), []
    if kind == "zone":
        mid = pts[:2, :2].mean(axis=0)
        return auvopt.Environment(zones=(auvopt.Cylinder(float(mid[0]) + 3.0,
                                                         float(mid[1]), radius=6.0),)), []
    if kind == "area":
        lo, hi = pts[:, :2].min(axis=0) - 30.0, pts[:, :2].max(axis=0) + 30.0
        area = auvopt.OperatingArea([(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]),
                                     (lo[0], hi[1])], max_depth=80.0)
        return None, [area]
    if kind == "range":
        t0, t1 = float(wps[0].t), float(wps[-1].t)
        mid = pts.mean(axis=0)
        reach = float(np.max(np.linalg.norm(pts - mid, axis=1))) + 20.0
        return None, [auvopt.AcousticRange(tuple(map(float, mid)), reach,
                                           during=(t0 + 0.3 * (t1 - t0), t0 + 0.7 * (t1 - t0)))]
    return None, []


def _row(spec: dict[str, Any]) -> dict[str, Any]:
    """A mission's row before its outcome is known."""
    return {"k": spec["k"], "vehicle": spec["vehicle"], "objective": spec["objective"],
            "environment": spec["environment"], "legs": len(spec["slack"]), "outcome": "",
            "status": "", "seconds": math.nan, "energy": math.nan, "detail": ""}


def run_mission(spec: dict[str, Any], max_wall_time: float) -> dict[str, Any]:
    """Plan one mission and check the result again (the worker's task)."""
    import auvopt
    from auvopt.verify import verify

    row = _row(spec)
    start = time.perf_counter()
    try:
        vehicle = _vehicle(spec["vehicle"])
        wps = _timed(vehicle, spec["points"], spec["slack"])
        env, cons = _environment(spec, wps)
        kw: dict[str, Any] = {"time_price": 1.0} if spec["objective"] == "weighted" else {}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            traj = auvopt.plan(vehicle, wps, spec["objective"], environment=env,
                               constraints=cons, max_wall_time=max_wall_time, **kw)
        row["seconds"] = time.perf_counter() - start
        row["status"], row["energy"] = str(traj.status), traj.energy
        # the time and weighted objectives leave the last arrival free
        asked = wps if spec["objective"] == "energy" else [*wps[:-1], wps[-1].at(None)]
        check = verify(vehicle, traj, asked, environment=env, constraints=cons,
                       allowed_pitch_jumps=traj.lumped_pitch_resets)
        if not check.passed:
            row["outcome"] = "unverified"
            row["detail"] = "; ".join(str(v) for v in check.violations[:3])
        else:
            row["outcome"] = "fallback" if not traj.success else "verified"
    except auvopt.InfeasibleMission as err:
        text = str(err)
        row["outcome"] = "infeasible" if ("proof" in text or err.limit) else "proofless"
        row["detail"] = text[:300]
    except auvopt.SolverError as err:
        row["outcome"], row["detail"] = "solver_error", str(err)[:300]
    except Exception as err:  # the soak counts every other failure as a crash
        row["outcome"] = "crash"
        row["detail"] = f"{type(err).__name__}: {err} | {traceback.format_exc(limit=3)[-300:]}"
    if math.isnan(row["seconds"]):
        row["seconds"] = time.perf_counter() - start
    if row["seconds"] > max_wall_time + 30.0 and row["outcome"] not in ("crash", "unverified"):
        row["outcome"] = "over_time"
    return row


def watched_mission(spec: dict[str, Any], max_wall_time: float, watch: str
                    ) -> dict[str, Any]:
    """:func:`run_mission` under the watchdog (the worker's task): the stacks go to
    ``watch/<k>.stack`` and the process exits if the mission outlives its wall time by
    ``HANG_GRACE``; a fatal error (a segfault in a solver) is dumped there too."""
    path = Path(watch) / f"{spec['k']}.stack"
    with open(path, "w") as fh:
        faulthandler.enable(file=fh, all_threads=True)
        faulthandler.dump_traceback_later(max_wall_time + HANG_GRACE, exit=True, file=fh)
        try:
            row = run_mission(spec, max_wall_time)
        finally:
            faulthandler.cancel_dump_traceback_later()
            faulthandler.disable()
    path.unlink()
    return row


def _died(spec: dict[str, Any], watch: Path, tries: Counter[int]) -> dict[str, Any] | None:
    """The row of a mission whose worker died: hung or crash from its stack file, or
    ``None`` (run it again) when it had not started or left no dump."""
    path = watch / f"{spec['k']}.stack"
    dump = path.read_text(errors="replace") if path.exists() else ""
    tries[spec["k"]] += 1
    if not dump and tries[spec["k"]] < TRIES:
        return None
    frames = [ln.strip() for ln in dump.splitlines() if ln.strip().startswith("File ")]
    detail = (dump.splitlines()[0] if dump else "worker died, no dump") + (
        " | " + " < ".join(frames[:3]) if frames else "")
    return _row(spec) | {"outcome": "hung" if dump.startswith("Timeout") else "crash",
                         "detail": detail}


def _on_pool(specs: list[dict[str, Any]], args: argparse.Namespace, watch: Path
             ) -> Iterator[dict[str, Any]]:
    """The rows on a local process pool, rebuilt after a worker dies."""
    pending, tries = {s["k"]: s for s in specs}, Counter[int]()
    while pending:
        with ProcessPoolExecutor(args.workers) as pool:
            jobs: dict[Future[dict[str, Any]], dict[str, Any]] = {
                pool.submit(watched_mission, s, args.max_wall_time, str(watch)): s
                for s in pending.values()}
            try:
                for job in as_completed(jobs):
                    row = job.result()
                    del pending[row["k"]]
                    yield row
            except BrokenProcessPool:  # a worker died: the pool stops every job
                for job in jobs:  # keep the rows that finished but were not yet taken
                    if job.done() and job.exception() is None:
                        row = job.result()
                        if pending.pop(row["k"], None) is not None:
                            yield row
        for k, spec in list(pending.items()):
            if (dead := _died(spec, watch, tries)) is not None:
                del pending[k]
                yield dead


def _on_dask(specs: list[dict[str, Any]], args: argparse.Namespace, watch: Path
             ) -> Iterator[dict[str, Any]]:
    """The rows on a Dask cluster; a task whose worker died fails at once (no automatic
    retry), and is run again unless its stack file says why."""
    import dask
    import distributed

    cluster = None
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        if args.scheduler:
            client = distributed.Client(args.scheduler)  # type: ignore[no-untyped-call]
        else:
            cluster = distributed.LocalCluster(  # type: ignore[no-untyped-call]
                n_workers=args.workers, threads_per_worker=1, processes=True,
                dashboard_address=None)
            client = distributed.Client(cluster)  # type: ignore[no-untyped-call]
    tries = Counter[int]()

    def submit(spec: dict[str, Any]) -> Any:
        return client.submit(watched_mission, spec, args.max_wall_time, str(watch),
                             pure=False)
    try:
        futures = {submit(s): s for s in specs}
        ac = distributed.as_completed(list(futures))  # type: ignore[no-untyped-call]
        for future in ac:
            spec = futures.pop(future)
            try:
                yield future.result()
            except distributed.KilledWorker:
                if (dead := _died(spec, watch, tries)) is not None:
                    yield dead
                else:
                    again = submit(spec)
                    futures[again] = spec
                    ac.add(again)  # type: ignore[no-untyped-call]
    finally:
        client.close()  # type: ignore[no-untyped-call]
        if cluster is not None:
            cluster.close()


def _finished(specs: list[dict[str, Any]], args: argparse.Namespace
              ) -> Iterator[dict[str, Any]]:
    """The missions' rows as they finish, on the engine of ``args``, under the watchdog."""
    watch = args.out / "watch"
    watch.mkdir(parents=True, exist_ok=True)
    if args.engine == "processes":
        yield from _on_pool(specs, args, watch)
    else:
        yield from _on_dask(specs, args, watch)


def _done(path: Path, seed: int) -> list[dict[str, Any]]:
    """The rows of ``seed`` already in ``path`` (none when it does not exist)."""
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["seed"] == str(seed)]
    for r in rows:
        r["k"], r["seconds"] = int(r["k"]), float(r["seconds"])
    return rows


def _appender(fh: TextIO, fresh: bool) -> Callable[[dict[str, Any]], None]:
    """A function that appends one row to the open ``soak.csv`` and flushes it (the
    header first when ``fresh``), so that a stopped run keeps its rows."""
    wr = csv.DictWriter(fh, fieldnames=list(FIELDS))
    if fresh:
        wr.writeheader()

    def append(row: dict[str, Any]) -> None:
        wr.writerow(row)
        fh.flush()
    return append


def _counts(rows: list[dict[str, Any]], label: str) -> dict[str, Any]:
    c = Counter(r["outcome"] for r in rows)
    secs = sorted(r["seconds"] for r in rows)
    return {"set": label, "calls": len(rows), **{o: c.get(o, 0) for o in OUTCOMES},
            "median s": secs[len(secs) // 2] if secs else math.nan,
            "longest s": secs[-1] if secs else math.nan}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--engine", choices=("dask", "processes"), default="dask")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler")
    ap.add_argument("--max-wall-time", type=float, default=30.0)
    ap.add_argument("--out", type=Path, default=RESULTS)
    ap.add_argument("--resume", action="store_true",
                    help="run only the missions of --seed that soak.csv in --out lacks")
    ap.add_argument("--report", action="store_true",
                    help="run nothing: the table of the rows soak.csv in --out has")
    args = ap.parse_args()
    args.resume |= args.report
    say, start, t0 = Text(), loadavg(), time.perf_counter()
    path, revision = args.out / "soak.csv", git_revision()
    rows = _done(path, args.seed) if args.resume else []
    have = {r["k"] for r in rows}
    specs = [] if args.report else [mission_spec(k, args.seed) for k in range(args.n)
                                    if k not in have]
    fresh = not (args.resume and path.exists())
    args.out.mkdir(parents=True, exist_ok=True)
    if specs or fresh:
        with open(path, "w" if fresh else "a", newline="") as fh:
            append = _appender(fh, fresh)
            for row in _finished(specs, args):
                row |= {"seed": args.seed, "revision": revision}
                append(row)
                rows.append(row)
    rows = sorted((r for r in rows if r["k"] < args.n), key=lambda r: r["k"])
    meta = machine(start, revision)
    summary = [_counts([r for r in rows if r["vehicle"] == v], v) for v in VEHICLES]
    summary.append(_counts(rows, "all"))
    say(machine_line(meta))
    revisions = sorted({str(r["revision"]) for r in rows})
    ran = ("none run now (--report)" if args.report else
           f"{len(specs)} run now on {args.engine}, {args.workers} workers, max_wall_time "
           f"{args.max_wall_time:g} s, {time.perf_counter() - t0:.0f} s")
    say(f"soak: {len(rows)} missions (seed {args.seed}; {ran}); revisions "
        f"{', '.join(revisions)}")
    say(dict_table(summary, list(summary[0])))
    for r in rows:
        if r["outcome"] in ("crash", "unverified", "proofless", "over_time", "hung"):
            say(f"  {r['outcome']}: mission {r['k']} ({r['vehicle']}, {r['objective']}, "
                f"{r['environment']}): {r['detail'][:200]}")
    print(str(say), end="")
    write_json(args.out / "soak.json", {"machine": meta, "args": vars(args) | {
        "out": str(args.out)}, "summary": summary})
    (args.out / "soak.txt").write_text(str(say))


if __name__ == "__main__":
    main()
