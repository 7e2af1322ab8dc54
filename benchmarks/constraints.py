"""What constraints cost (``docs/constraints.md``), measured side by side in one run.

For seeded random one-leg missions of the Typhoon, the Remus and the SeaGlider (the
missions of the property tests: 1.5-3x the rule-based plan's fastest time, 1.1-1.5x for
the glider), ``plan`` runs in turn

1. with no constraints (``constraints=None``),
2. with an empty list (``constraints=[]``): the same NLP, so the same iterations and the
   energy to 1e-9;
3. with an ``OperatingArea`` that holds the whole mission with 1 km to spare, which never
   binds: the relaxation is solved and kept (same iterations), plus one ``verify`` with
   the constraint;
4. with an ``AcousticRange`` that binds: within 0.15 d of a buoy 0.3 d to the side of
   the leg's middle (``d`` the leg's length) during the middle tenth of its time.

Prints per case the outcome counts, the median IPOPT iterations, the median wall time and
the median ratio of each case's wall time to case 1's on the same mission (interleaved
calls, so the machine's load hits every case alike), the largest relative energy
difference of cases 2 and 3 to case 1, and writes CSV and JSON to ``--out``.

Usage: ``python benchmarks/constraints.py [--n 20] [--seed 0] [--out DIR]``.
"""

from __future__ import annotations

import argparse
import statistics
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
from _common import (
    RESULTS,
    Text,
    dict_table,
    git_revision,
    loadavg,
    machine,
    machine_line,
    write_csv,
    write_json,
)

import auvopt
from auvopt import AcousticRange, OperatingArea, Waypoint

VEHICLES = ("typhoon", "remus", "seaglider")
CASES = ("none", "empty list", "area, not binding", "range, binding")


def _missions(n: int, seed: int) -> list[tuple[str, list[Waypoint]]]:
    """Up to ``n`` seeded one-leg missions, each vehicle in turn, 30-150 m long (a glider
    leg the rules give no earliest arrival for is skipped)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        name = VEHICLES[k % len(VEHICLES)]
        veh = auvopt.load_vehicle(name)
        d = rng.uniform(30.0, 150.0)
        a = rng.uniform(0.0, 2 * np.pi)
        z0, z1 = rng.uniform(5.0, 40.0, 2)
        stop = Waypoint(None, d * np.cos(a), d * np.sin(a), z1)
        start = Waypoint(0.0, 0.0, 0.0, z0)
        try:
            auvopt.check_path(veh, [start, stop.at(1e-6)])
            fastest = 1e-6
        except auvopt.InfeasibleMission as err:
            if err.earliest_arrival is None:
                continue
            fastest = float(err.earliest_arrival)
        slack = rng.uniform(1.1, 1.5) if name == "seaglider" else rng.uniform(1.5, 3.0)
        out.append((name, [start, stop.at(slack * fastest)]))
    return out


def _constraints(case: str, mission: list[Waypoint]) -> list[auvopt.Constraint] | None:
    a, b = mission[0], mission[-1]
    if case == "none":
        return None
    if case == "empty list":
        return []
    if case == "area, not binding":
        lo = np.minimum(a.position, b.position)[:2] - 1000.0
        hi = np.maximum(a.position, b.position)[:2] + 1000.0
        return [OperatingArea([(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]),
                               (lo[0], hi[1])])]
    # a convex set that holds both ends holds the straight leg: to bind, the range is to a
    # buoy 0.3 d to the side of the leg's middle, for the middle tenth of its time
    d_xy = np.subtract(b.position, a.position)[:2]
    d = float(np.linalg.norm(np.subtract(b.position, a.position)))
    side = np.array([-d_xy[1], d_xy[0]]) / max(float(np.linalg.norm(d_xy)), 1e-9)
    mid = 0.5 * np.add(a.position, b.position)
    node = (float(mid[0] + 0.3 * d * side[0]), float(mid[1] + 0.3 * d * side[1]),
            float(mid[2]))
    t0, t1 = float(a.t), float(b.t)  # type: ignore[arg-type]
    window = (t0 + 0.45 * (t1 - t0), t0 + 0.55 * (t1 - t0))
    return [AcousticRange(node, 0.15 * d, during=window)]


def _run(name: str, mission: list[Waypoint], case: str) -> dict[str, Any]:
    veh = auvopt.load_vehicle(name)
    cons = _constraints(case, mission)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            traj = auvopt.plan(veh, mission, constraints=cons)
        except auvopt.AuvoptError as err:
            return {"vehicle": name, "case": case, "outcome": type(err).__name__,
                    "iterations": None, "energy": None,
                    "wall_s": time.perf_counter() - t0, "verified": False}
    wall = time.perf_counter() - t0
    ok = auvopt.verify.verify(veh, traj, mission, constraints=cons).passed
    return {"vehicle": name, "case": case, "outcome": str(traj.status),
            "iterations": None if traj.solver is None else traj.solver.iterations,
            "energy": traj.energy, "wall_s": wall, "verified": ok}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=RESULTS)
    args = ap.parse_args()
    say, start = Text(), loadavg()
    missions = _missions(args.n, args.seed)
    rows: list[dict[str, Any]] = []
    for k, (name, mission) in enumerate(missions):
        runs = {case: _run(name, mission, case) for case in CASES}
        base = runs["none"]
        for r in runs.values():
            r["mission"] = k
            r["wall_ratio"] = r["wall_s"] / base["wall_s"]
            e0 = base["energy"]
            r["energy_rel_diff"] = (None if r["energy"] is None or e0 is None
                                    else abs(r["energy"] - e0) / max(abs(e0), 1e-300))
            rows.append(r)
    summary = []
    for case in CASES:
        rs = [r for r in rows if r["case"] == case]
        its = [r["iterations"] for r in rs if r["iterations"] is not None]
        diffs = [r["energy_rel_diff"] for r in rs if r["energy_rel_diff"] is not None]
        summary.append({
            "case": case, "calls": len(rs),
            "optimal": sum(r["outcome"] in ("optimal", "acceptable") for r in rs),
            "verified": sum(bool(r["verified"]) for r in rs),
            "median iterations": statistics.median(its) if its else None,
            "median wall s": statistics.median(r["wall_s"] for r in rs),
            "median wall / none": statistics.median(r["wall_ratio"] for r in rs),
            "largest energy diff": max(diffs) if diffs else None,
            "same iterations as none": sum(
                r["iterations"] == b["iterations"] for r, b in zip(
                    rs, [x for x in rows if x["case"] == "none"])),
        })
    meta = machine(start, git_revision())
    say(machine_line(meta))
    say(f"{len(missions)} one-leg missions (seed {args.seed}): Typhoon, Remus, SeaGlider")
    say(dict_table(summary, list(summary[0])))
    print(str(say), end="")
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(args.out / "constraints.csv", rows)
    write_json(args.out / "constraints.json", {"machine": meta, "summary": summary,
                                                "rows": rows})
    (args.out / "constraints.txt").write_text(str(say))


if __name__ == "__main__":
    main()
