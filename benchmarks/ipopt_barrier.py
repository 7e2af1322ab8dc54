"""IPOPT's barrier-parameter rule for cold solves: ``monotone`` against ``adaptive``.

The planner uses IPOPT's default ``monotone`` rule (``docs/models.md`` §8 says why). This
script measures the alternative side by side: on the paper missions and a fixed random
mission set (the one of ``sqp_osqp.py``: Typhoon, Remus and SeaGlider in turn, 2-4
waypoints, energy objective, grid 40), the NLP the planner builds is solved from the
planner's own initial guess with each rule, interleaved (the order alternates per
repetition). Per mission: success, iterations, median solve time and the objective
difference between the two rules; per kind: the counts of missions where one rule ends
at a lower objective (by more than 1e-6 relative) and the median iteration and time
ratios.

Prints the tables, the machine and the versions, and writes CSV/JSON/text to ``--out``.

Usage: ``python benchmarks/ipopt_barrier.py [--missions 36] [--seed 0] [--reps 5]
[--quick] [--out DIR]``.
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path
from typing import Any

import casadi as ca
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
from sqp_osqp import missions

import auvopt
from auvopt import Waypoint
from auvopt.nlp.instance import make_instance
from auvopt.nlp.options import Objective, PlanOptions
from auvopt.nlp.planner import Planner
from auvopt.nlp.solvers import BuiltSolver, _ipopt_options, solve
from auvopt.scenarios.paper import paper_scenario

RULES = ("monotone", "adaptive")
LIMIT = 30.0  # wall-time limit of one solve [s]
#: an objective lower by more than this (relative) counts as a better optimum
BETTER = 1e-6


def measure(name: str, wps: list[Waypoint], k: int, reps: int) -> dict[str, Any] | None:
    """Both rules on one mission's NLP (None: the planner builds no NLP for it)."""
    veh = auvopt.load_vehicle(name)
    planner = Planner()
    try:
        prep = planner.prepare(veh, wps, Objective.ENERGY, PlanOptions())[0]
    except auvopt.AuvoptError:
        return None
    tr = planner.built(prep.structure).transcription
    a = make_instance(tr, veh, prep.waypoints, prep.baseline, prep.phases, Objective.ENERGY,
                      0.0)
    opts = PlanOptions()
    solvers = {rule: BuiltSolver(ca.nlpsol(f"barrier_{rule}", "ipopt", tr.nlp, {
        **_ipopt_options(opts.max_iter, opts.tol, False, rule), **tr.derivatives}),
        "ipopt", None) for rule in RULES}
    times: dict[str, list[float]] = {rule: [] for rule in RULES}
    last: dict[str, Any] = {}
    for r in range(reps):
        for rule in (RULES if (k + r) % 2 == 0 else RULES[::-1]):  # interleaved
            res = solve(solvers[rule], "ipopt", a.w0, a.p, a.bounds, limit=LIMIT)
            times[rule].append(res.seconds)
            last[rule] = res
    m, ad = last["monotone"], last["adaptive"]
    row: dict[str, Any] = {"mission": k, "vehicle": name, "kind": veh.kind.value,
                           "waypoints": len(wps), "n_w": tr.n_w}
    for rule, res in last.items():
        row.update({f"{rule}_ok": res.success, f"{rule}_iter": res.iterations,
                    f"{rule}_ms": 1e3 * statistics.median(times[rule]),
                    f"{rule}_objective": res.objective})
    if m.success and ad.success:
        row["rel_diff_adaptive_minus_monotone"] = (ad.objective - m.objective) / abs(m.objective)
    return row


def per_kind(rows: list[dict[str, Any]]) -> list[list[Any]]:
    """One table row per vehicle kind."""
    out = []
    for kind in sorted({r["kind"] for r in rows}):
        rs = [r for r in rows if r["kind"] == kind]
        both = [r for r in rs if "rel_diff_adaptive_minus_monotone" in r]
        d = [r["rel_diff_adaptive_minus_monotone"] for r in both]
        out.append([
            kind, len(rs), sum(r["monotone_ok"] for r in rs), sum(r["adaptive_ok"] for r in rs),
            statistics.median(r["monotone_iter"] for r in rs),
            statistics.median(r["adaptive_iter"] for r in rs),
            statistics.median(r["adaptive_iter"] / max(1, r["monotone_iter"]) for r in both),
            statistics.median(r["adaptive_ms"] / r["monotone_ms"] for r in both),
            sum(x < -BETTER for x in d), sum(x > BETTER for x in d)])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--missions", type=int, default=36)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--reps", type=int, default=5, help="timed solves per rule and mission")
    ap.add_argument("--quick", action="store_true", help="6 random missions, 2 repetitions")
    ap.add_argument("--out", type=Path, default=RESULTS)
    args = ap.parse_args()
    if args.quick:
        args.missions, args.reps = 6, 2
    load, say = loadavg(), Text()
    cases = [(n, paper_scenario(n)) for n in ("typhoon", "remus", "seaglider")]
    cases += missions(args.missions, args.seed)
    rows = [r for k, (name, wps) in enumerate(cases)
            if (r := measure(name, wps, k, args.reps)) is not None]
    say("Cold IPOPT solves from the planner's guess, per vehicle kind (paper missions and "
        f"{args.missions} random ones; {args.reps} interleaved repetitions)")
    say(table(["kind", "missions", "monotone ok", "adaptive ok", "median it monotone",
               "median it adaptive", "median it ratio", "median time ratio",
               "adaptive lower", "adaptive higher"], per_kind(rows)))
    say(f"(lower/higher: objective differs by more than {BETTER:g} relative; time ratio "
        "adaptive / monotone per mission)")
    say()
    say(table(["mission", "vehicle", "it mono", "it adapt", "ms mono", "ms adapt",
               "rel diff"], [
        [r["mission"], r["vehicle"], r["monotone_iter"], r["adaptive_iter"], r["monotone_ms"],
         r["adaptive_ms"], f"{r.get('rel_diff_adaptive_minus_monotone', float('nan')):.1e}"]
        for r in rows]))
    meta = machine(load, git_revision())
    say()
    say(machine_line(meta))
    print(say, end="")
    stem = "ipopt_barrier_quick" if args.quick else "ipopt_barrier"
    write_csv(args.out / f"{stem}.csv", rows, list(rows[0]))
    write_json(args.out / f"{stem}.json", {"args": args_dict(args), "machine": meta,
                                           "per_kind": per_kind(rows), "missions": rows})
    (args.out / f"{stem}.txt").write_text(str(say))


if __name__ == "__main__":
    main()
