"""Our SQP (``solver="sqp-osqp"``, ``auvopt.nlp.sqp``) against IPOPT, side by side.

A fixed random mission set (Typhoon, Remus and SeaGlider, 2-4 waypoints, energy objective,
all times fixed). Per mission, interleaved (the order of the back ends alternates):

1. **convergence**: the SQP from IPOPT's solution perturbed (1 % relative noise, zero
   multipliers), and from the planner's own guess (the one IPOPT gets); the relative gap
   of its objective to IPOPT's optimum (IPOPT at ``tol=1e-10``; IPOPT's default
   ``tol=1e-8`` is also reported: it can stop 1e-5 above the optimum);
2. **warm re-solve**: the mission with its last arrival 2 % later, from IPOPT's solution
   re-timed as the sweeps do (primal and dual), warm IPOPT against the warm SQP (at most
   15 iterations); times and their per-mission ratio;
3. **sweep**: the Remus paper mission at 50 arrival times 60-600 s, ``warm_solver``
   sqp-osqp against ipopt (wall time, largest relative energy difference, and each one's
   largest relative error against every point solved cold by IPOPT at ``tol=1e-10``).

Prints the tables, the machine and the versions, and writes CSV/JSON/text to ``--out``.

Usage: ``python benchmarks/sqp_osqp.py [--missions 36] [--seed 0] [--quick] [--out DIR]``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import osqp
from _common import (
    RESULTS,
    Text,
    args_dict,
    git_revision,
    loadavg,
    machine,
    machine_line,
    table,
    write_csv,
    write_json,
)

import auvopt
from auvopt import Waypoint
from auvopt.nlp.instance import Instance, make_instance
from auvopt.nlp.options import Objective, PlanOptions
from auvopt.nlp.planner import Planner, Prepared
from auvopt.nlp.solvers import BuiltSolver, SolveResult, solve
from auvopt.nlp.sweep import _Previous, _stretched, sweep
from auvopt.scenarios.hard import glider_transits
from auvopt.vehicle import Vehicle

VEHICLES = ("typhoon", "remus", "seaglider")
LIMIT = 30.0  # wall-time limit of one solve [s]


# ---------------------------------------------------------------- missions
def random_mission(vehicle: Vehicle, rng: np.random.Generator) -> list[Waypoint]:
    """2-4 waypoints in a 200 m box, 0-60 m deep (the glider: legs of 0.5-2 km between
    depths of its envelope), each leg given 1.5-4x its fastest time."""
    n_legs = int(rng.integers(1, 4))
    if vehicle.kind.value == "glider":
        wps = glider_transits(1, int(rng.integers(1 << 30)), vehicle)[0][:1]
        for _ in range(n_legs):
            leg = glider_transits(1, int(rng.integers(1 << 30)), vehicle)[0]
            last = wps[-1]
            dx, dy = leg[1].x / 2.5, leg[1].y / 2.5  # 0.2-2 km
            wps.append(Waypoint(float(last.t) + float(leg[1].t) / 2.0,  # type: ignore[arg-type]
                                last.x + dx, last.y + dy, leg[1].z))
        return wps
    wps = [Waypoint(0.0, 0.0, 0.0, float(rng.uniform(0, 40)))]
    heave = getattr(vehicle.model, "max_heave_speed", vehicle.max_speed)
    for _ in range(n_legs):
        p = rng.uniform([-100, -100, 0], [100, 100, 60])
        d, dz = math.dist(p[:2], wps[-1].position[:2]), abs(p[2] - wps[-1].z)
        fastest = max(d / vehicle.max_speed, dz / heave, 1.0) + math.pi / vehicle.max_yaw_rate
        wps.append(Waypoint(float(wps[-1].t) + rng.uniform(1.5, 4.0) * fastest,  # type: ignore[arg-type]
                            *map(float, p)))
    return wps


def missions(n: int, seed: int) -> list[tuple[str, list[Waypoint]]]:
    """``n`` missions, the vehicles in turn."""
    rng = np.random.default_rng(seed)
    return [(name, random_mission(auvopt.load_vehicle(name), rng))
            for name in (VEHICLES[i % len(VEHICLES)] for i in range(n))]


# ---------------------------------------------------------------- one mission
def _solver(planner: Planner, prep: Prepared, name: str, warm: bool, equality: list[bool],
            **options: Any) -> BuiltSolver:
    opts = replace(PlanOptions(), solver=name, **options)
    return planner.solver(prep.structure, opts, warm, equality)[1]


def _instance(planner: Planner, prep: Prepared, vehicle: Vehicle) -> Instance:
    tr = planner.built(prep.structure).transcription
    return make_instance(tr, vehicle, prep.waypoints, prep.baseline, prep.phases,
                         Objective.ENERGY, 0.0)


def _gap(res: SolveResult, ref: SolveResult) -> float:
    if not (res.success and ref.success):
        return math.nan
    return abs(res.objective - ref.objective) / abs(ref.objective)


def measure(name: str, wps: list[Waypoint], k: int, rng: np.random.Generator
            ) -> dict[str, Any] | None:
    """The three measurements of one mission (None: no structure for it)."""
    veh = auvopt.load_vehicle(name)
    planner = Planner()
    try:
        prep = planner.prepare(veh, wps, Objective.ENERGY, PlanOptions())[0]
    except auvopt.AuvoptError:
        return None
    a = _instance(planner, prep, veh)
    eq = list(np.asarray(a.bounds.lbg == a.bounds.ubg))
    ipopt = _solver(planner, prep, "ipopt", False, eq)
    sqp = _solver(planner, prep, "sqp-osqp", False, eq)
    tight = _solver(planner, prep, "ipopt", False, eq, tol=1e-10, max_iter=3000)
    ref = solve(tight, "ipopt", a.w0, a.p, a.bounds, limit=LIMIT)
    first = solve(ipopt, "ipopt", a.w0, a.p, a.bounds, limit=LIMIT)
    row: dict[str, Any] = {"mission": k, "vehicle": name, "waypoints": len(wps),
                           "n_w": len(a.w0), "ipopt_ok": first.success,
                           "ipopt_gap": _gap(first, ref)}
    if not first.success:
        return row
    noise = 1.0 + 1e-2 * rng.standard_normal(len(first.w))
    w_pert = np.clip(first.w * noise, a.bounds.lbx, a.bounds.ubx)
    pert = solve(sqp, "sqp-osqp", w_pert, a.p, a.bounds, limit=LIMIT)
    cold = solve(sqp, "sqp-osqp", a.w0, a.p, a.bounds, limit=LIMIT)
    row.update(sqp_pert_ok=pert.success, sqp_pert_iter=pert.iterations,
               sqp_pert_gap=_gap(pert, ref), sqp_cold_ok=cold.success,
               sqp_cold_iter=cold.iterations, sqp_cold_gap=_gap(cold, ref),
               sqp_cold_s=cold.seconds, ipopt_cold_s=first.seconds,
               ipopt_cold_iter=first.iterations)
    row.update(warm_resolve(planner, veh, prep, a, first, k))
    return row


def warm_resolve(planner: Planner, veh: Vehicle, prep: Prepared, a: Instance,
                 first: SolveResult, k: int) -> dict[str, Any]:
    """The last arrival 2 % later, warm from ``first``: IPOPT warm against the SQP warm."""
    wps = [*prep.waypoints[:-1], prep.waypoints[-1].at(
        float(prep.waypoints[0].t) + 1.02 * (float(prep.waypoints[-1].t)  # type: ignore[arg-type]
                                             - float(prep.waypoints[0].t)))]  # type: ignore[arg-type]
    try:
        nxt = planner.prepare(veh, wps, Objective.ENERGY, PlanOptions())[0]
    except auvopt.AuvoptError:
        return {}
    if len(nxt.phases) != len(prep.phases):
        return {}
    tr = planner.built(prep.structure).transcription
    b = make_instance(tr, veh, nxt.waypoints, nxt.baseline, nxt.phases, Objective.ENERGY, 0.0)
    w0, lam_x, lam_g = _stretched(_Previous(prep.structure, a, first), tr, b)
    eq = list(np.asarray(b.bounds.lbg == b.bounds.ubg))
    solvers = {"ipopt": _solver(planner, prep, "ipopt", True, eq),
               "sqp-osqp": _solver(planner, prep, "sqp-osqp", True, eq)}
    ref = solve(_solver(planner, prep, "ipopt", False, eq, tol=1e-10, max_iter=3000), "ipopt",
                b.w0, b.p, b.bounds, limit=LIMIT)
    out: dict[str, SolveResult] = {}
    order = list(solvers) if k % 2 == 0 else list(solvers)[::-1]  # interleaved
    for name in order:
        out[name] = solve(solvers[name], name, w0, b.p, b.bounds, lam_x, lam_g, limit=LIMIT)
    i, s = out["ipopt"], out["sqp-osqp"]
    return {"warm_ipopt_s": i.seconds, "warm_ipopt_iter": i.iterations,
            "warm_ipopt_ok": i.success, "warm_ipopt_gap": _gap(i, ref),
            "warm_sqp_s": s.seconds, "warm_sqp_iter": s.iterations, "warm_sqp_ok": s.success,
            "warm_sqp_gap": _gap(s, ref),
            "warm_ratio": s.seconds / i.seconds if s.success and i.success else math.nan}


# ---------------------------------------------------------------- the sweep
def paper_sweep(points: int, order: tuple[str, ...]) -> dict[str, Any]:
    """The Remus paper mission at ``points`` arrival times 60-600 s, per warm solver."""
    start, stop = Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(None, 15.0, 0.0, 40.0)
    times = list(np.linspace(60.0, 600.0, points))
    remus = auvopt.load_vehicle("remus")
    runs: dict[str, Any] = {}
    for warm_solver in order:
        planner = Planner()
        t0 = time.perf_counter()
        pts = sweep(planner, remus, start, stop, times, PlanOptions(), warm_solver=warm_solver)
        runs[warm_solver] = (time.perf_counter() - t0, pts)
    (ti, pi), (ts, ps) = runs["ipopt"], runs["sqp-osqp"]
    e_i, e_s = np.array([p.energy for p in pi]), np.array([p.energy for p in ps])
    # the reference: every point cold, IPOPT at tol 1e-10 (its failures left out)
    ref = sweep(Planner(), remus, start, stop, times, PlanOptions(tol=1e-10), warm=False)
    e_r = np.array([p.energy if p.status in ("optimal", "acceptable") else np.nan
                    for p in ref])
    return {"max_rel_error_ipopt": float(np.nanmax(np.abs(e_i - e_r) / e_r)),
            "max_rel_error_sqp": float(np.nanmax(np.abs(e_s - e_r) / e_r)),
            "reference_points": int(np.sum(np.isfinite(e_r))),
            "points": points, "ipopt_wall_s": ti, "sqp_wall_s": ts,
            "ipopt_solve_s": sum(p.solve_seconds for p in pi),
            "sqp_solve_s": sum(p.solve_seconds for p in ps),
            "sqp_warm_points": sum(p.warm for p in ps[1:]),
            "ipopt_warm_points": sum(p.warm for p in pi[1:]),
            "all_verified": all(p.status in ("optimal", "acceptable") for p in pi + ps),
            "max_rel_energy_diff": float(np.nanmax(np.abs(e_s - e_i) / np.abs(e_i)))}


# ---------------------------------------------------------------- report
def _share(rows: list[dict[str, Any]], ok: str, gap: str, tol: float = 1e-6) -> str:
    have = [r for r in rows if ok in r]
    good = sum(bool(r[ok]) and r[gap] <= tol for r in have)
    return f"{good}/{len(have)} ({100.0 * good / max(1, len(have)):.0f} %)"


def _median(rows: list[dict[str, Any]], key: str) -> float:
    vals = [r[key] for r in rows if key in r and math.isfinite(r[key])]
    return statistics.median(vals) if vals else math.nan


def report(rows: list[dict[str, Any]], sw: dict[str, Any], say: Text) -> dict[str, Any]:
    """The summary tables; returns the summary figures."""
    solved = [r for r in rows if r.get("ipopt_ok")]
    summary = {
        "missions": len(rows), "ipopt_solved": len(solved),
        "sqp_from_perturbed_ipopt_within_1e-6": _share(solved, "sqp_pert_ok", "sqp_pert_gap"),
        "sqp_from_planner_guess_within_1e-6": _share(solved, "sqp_cold_ok", "sqp_cold_gap"),
        "ipopt_default_tol_within_1e-6": _share(solved, "ipopt_ok", "ipopt_gap"),
        "warm_sqp_within_1e-6": _share(solved, "warm_sqp_ok", "warm_sqp_gap"),
        "warm_ipopt_within_1e-6": _share(solved, "warm_ipopt_ok", "warm_ipopt_gap"),
        "median_warm_ratio_sqp_over_ipopt": _median(solved, "warm_ratio"),
        "median_warm_sqp_iter": _median(solved, "warm_sqp_iter"),
        "median_warm_ipopt_iter": _median(solved, "warm_ipopt_iter"),
        "median_warm_sqp_ms": 1e3 * _median(solved, "warm_sqp_s"),
        "median_warm_ipopt_ms": 1e3 * _median(solved, "warm_ipopt_s"),
        "median_cold_ratio_sqp_over_ipopt": statistics.median(
            [r["sqp_cold_s"] / r["ipopt_cold_s"] for r in solved if r.get("sqp_cold_ok")]
            or [math.nan]),
    }
    say("Convergence and warm re-solves (objective gap relative to IPOPT at tol 1e-10)")
    say(table(["measure", "value", "target"], [
        ["SQP from perturbed IPOPT solution, within 1e-6",
         summary["sqp_from_perturbed_ipopt_within_1e-6"], ">= 95 %"],
        ["SQP from the planner's guess, within 1e-6",
         summary["sqp_from_planner_guess_within_1e-6"], ""],
        ["IPOPT (default tol 1e-8), within 1e-6", summary["ipopt_default_tol_within_1e-6"], ""],
        ["warm SQP re-solve, within 1e-6", summary["warm_sqp_within_1e-6"], ""],
        ["warm IPOPT re-solve, within 1e-6", summary["warm_ipopt_within_1e-6"], ""],
        ["median warm time ratio SQP / IPOPT", summary["median_warm_ratio_sqp_over_ipopt"],
         "<= 0.3"],
        ["median warm ms: SQP | IPOPT",
         f"{summary['median_warm_sqp_ms']:.1f} | {summary['median_warm_ipopt_ms']:.1f}", ""],
        ["median warm iterations: SQP | IPOPT",
         f"{summary['median_warm_sqp_iter']:g} | {summary['median_warm_ipopt_iter']:g}", ""],
        ["median cold time ratio SQP / IPOPT (planner's guess)",
         summary["median_cold_ratio_sqp_over_ipopt"], ""],
    ]))
    say()
    say(f"Remus paper sweep, {sw['points']} arrival times 60-600 s")
    say(table(["warm_solver", "wall s", "solve s", "warm points", "max rel energy diff",
               "max rel error vs reference"], [
        ["ipopt", sw["ipopt_wall_s"], sw["ipopt_solve_s"], sw["ipopt_warm_points"], "",
         f"{sw['max_rel_error_ipopt']:.2e}"],
        ["sqp-osqp", sw["sqp_wall_s"], sw["sqp_solve_s"], sw["sqp_warm_points"],
         f"{sw['max_rel_energy_diff']:.2e}", f"{sw['max_rel_error_sqp']:.2e}"],
    ]))
    say(f"reference: every point cold with IPOPT at tol 1e-10 ({sw['reference_points']} of "
        f"{sw['points']} points solved)")
    say(f"targets: sqp-osqp sweep < 0.5 s, max rel energy diff < 1e-6; every point "
        f"verified: {sw['all_verified']}")
    return summary


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--missions", type=int, default=36)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sweep-points", type=int, default=50)
    ap.add_argument("--quick", action="store_true", help="6 missions, a 10-point sweep")
    ap.add_argument("--out", type=Path, default=RESULTS)
    args = ap.parse_args()
    if args.quick:
        args.missions, args.sweep_points = 6, 10
    load, say = loadavg(), Text()
    rng = np.random.default_rng(args.seed + 1)
    rows = []
    for k, (name, wps) in enumerate(missions(args.missions, args.seed)):
        row = measure(name, wps, k, rng)
        if row is not None:
            rows.append(row)
    order = ("ipopt", "sqp-osqp")
    sw = paper_sweep(args.sweep_points, order)
    summary = report(rows, sw, say)
    meta = {**machine(load, git_revision()), "osqp": osqp.__version__}
    say()
    say(machine_line(meta, ("osqp",)))
    print(say, end="")
    stem = "sqp_osqp_quick" if args.quick else "sqp_osqp"
    write_csv(args.out / f"{stem}.csv", rows, sorted({k for r in rows for k in r},
                                                     key=lambda c: list(rows[0]).index(c)
                                                     if c in rows[0] else 99))
    write_json(args.out / f"{stem}.json", {"args": args_dict(args), "machine": meta,
                                           "summary": summary, "sweep": sw, "missions": rows})
    (args.out / f"{stem}.txt").write_text(str(say))


if __name__ == "__main__":
    main()
