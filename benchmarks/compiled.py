"""IPOPT with its NLP functions compiled to C (``auvopt.nlp.compiled``) against CasADi's
virtual machine.

1. **flags**: on the Remus paper mission (default grid), the C compiled with ``-O0``,
   ``-O1`` and ``-Os``: compile time and median solve, interleaved with the VM's;
2. **missions**: the Remus, Typhoon and SeaGlider paper missions and seeded random
   missions (``sqp_osqp.py``'s): the C generation and compile time once (the library's
   own flags, into a fresh cache), the time to load it, then interleaved rounds of the VM
   solve against the compiled one (same instance, same guess) and of full
   ``Planner.plan`` calls of a planner with ``AUVOPT_COMPILE=off`` against one with the
   library cached; medians and the per-round ratio's median.

Prints the tables, the machine and the versions, and writes CSV/JSON/text to ``--out``.

Usage: ``python benchmarks/compiled.py [--rounds 15] [--random 3] [--seed 0] [--quick]
[--out DIR]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from _common import (
    RESULTS,
    Text,
    args_dict,
    git_revision,
    loadavg,
    machine,
    machine_line,
    plan_sample,
    rotated,
    table,
    write_csv,
    write_json,
)
from sqp_osqp import missions as random_missions

import auvopt
from auvopt import Waypoint
from auvopt.nlp import compiled
from auvopt.nlp.instance import Instance, make_instance
from auvopt.nlp.options import Objective, PlanOptions
from auvopt.nlp.planner import Planner
from auvopt.nlp.solvers import BuiltSolver, solve
from auvopt.scenarios.paper import paper_scenario

PAPER = ("remus", "typhoon", "seaglider")
FLAGS = ("-O0", "-O1", "-Os")


# ---------------------------------------------------------------- set-up
def _instance(planner: Planner, name: str, wps: list[Waypoint]
              ) -> tuple[Instance, BuiltSolver]:
    """The first guess's instance and its solver, built in the current AUVOPT_COMPILE."""
    veh = auvopt.load_vehicle(name)
    prep = planner.prepare(veh, wps, Objective.ENERGY, PlanOptions())[0]
    tr = planner.built(prep.structure).transcription
    inst = make_instance(tr, veh, prep.waypoints, prep.baseline, prep.phases,
                         Objective.ENERGY, 0.0)
    eq = list(np.asarray(inst.bounds.lbg == inst.bounds.ubg))
    return inst, planner.solver(prep.structure, PlanOptions(), False, eq)[1]


def _timed_solve(built: BuiltSolver, inst: Instance) -> tuple[float, int, float]:
    res = solve(built, "ipopt", inst.w0, inst.p, inst.bounds)
    return res.seconds, res.iterations, res.objective


def _median_ms(xs: list[float]) -> float:
    return 1e3 * statistics.median(xs)


def _with_mode(mode: str) -> None:
    os.environ["AUVOPT_COMPILE"] = mode


# ---------------------------------------------------------------- flags
def flags_study(rounds: int, say: Text) -> list[dict[str, Any]]:
    """Compile time and solve speed of each flag on the Remus paper mission."""
    _with_mode("off")
    inst, vm = _instance(Planner(), "remus", paper_scenario("remus"))
    src = compiled.source(vm.function)  # type: ignore[arg-type]
    if src is None:
        raise SystemExit("no C compiler")
    solvers: dict[str, BuiltSolver] = {"vm": vm}
    rows: list[dict[str, Any]] = [{"flags": "vm", "compile_s": 0.0}]
    for flag in FLAGS:
        cmd = (*src.command[:-1], flag)
        lib = src.library.with_name(f"flags{flag}.so")
        t0 = time.perf_counter()
        ok = compiled.build(replace(src, command=cmd, library=lib))
        rows.append({"flags": flag, "compile_s": time.perf_counter() - t0})
        fn = compiled.load(lib, compiled_opts(vm)) if ok else None
        if fn is None:
            raise SystemExit(f"{flag}: the compile failed")
        solvers[flag] = BuiltSolver(fn, "ipopt", vm.stop)
    times: dict[str, list[float]] = {k: [] for k in solvers}
    for r in range(rounds):
        for k in rotated(list(solvers), r):
            times[k].append(_timed_solve(solvers[k], inst)[0])
    for row in rows:
        row["solve_ms"] = _median_ms(times[row["flags"]])
        row["vs_vm"] = row["solve_ms"] / rows[0]["solve_ms"]
    say(f"flags (Remus paper mission, n_w={len(inst.w0)}, {rounds} interleaved rounds; "
        f"C source {len(src.text) / 1e3:.0f} kB)")
    say(table(["flags", "compile [s]", "solve [ms]", "/ vm"],
              [[r["flags"], r["compile_s"], r["solve_ms"], r["vs_vm"]] for r in rows],
              right=True))
    return rows


def compiled_opts(vm: BuiltSolver) -> dict[str, Any]:
    """The IPOPT options the planner builds the solver with, its StopAt included."""
    from auvopt.nlp.solvers import _ipopt_options

    opts = PlanOptions()
    return {**_ipopt_options(opts.max_iter, opts.tol, False), "iteration_callback": vm.stop}


# ---------------------------------------------------------------- missions
def measure(label: str, name: str, wps: list[Waypoint], rounds: int) -> dict[str, Any]:
    """Compile once, then interleaved VM/compiled solves and plan calls of one mission."""
    _with_mode("off")
    vm_planner = Planner()
    inst, vm = _instance(vm_planner, name, wps)
    t0 = time.perf_counter()
    src = compiled.source(vm.function)  # type: ignore[arg-type]
    gen_s = time.perf_counter() - t0
    if src is None:
        raise SystemExit("no C compiler")
    t0 = time.perf_counter()
    compiled.build(src)
    compile_s = time.perf_counter() - t0
    _with_mode("wait")
    c_planner = Planner()
    t0 = time.perf_counter()
    _, cc = _instance(c_planner, name, wps)  # from the disk cache
    load_s = time.perf_counter() - t0
    if not compiled.is_compiled(cc.function):
        raise SystemExit(f"{label}: the compiled solver did not load")
    veh = auvopt.load_vehicle(name)
    solves: dict[str, list[tuple[float, int, float]]] = {"vm": [], "c": []}
    plans: dict[str, list[float]] = {"vm": [], "c": []}
    pair = {"vm": (vm, vm_planner), "c": (cc, c_planner)}
    energy: dict[str, float] = {}
    for r in range(rounds):
        for k in rotated(["vm", "c"], r):
            solves[k].append(_timed_solve(pair[k][0], inst))
            sample, traj = plan_sample(pair[k][1], veh, wps)
            plans[k].append(sample.wall_s)
            energy[k] = traj.energy
    vm_s, c_s = ([s[0] for s in solves[k]] for k in ("vm", "c"))
    return {
        "mission": label, "n_w": len(inst.w0), "c_kB": len(src.text) / 1e3,
        "flags": src.command[-1],
        "generate_s": gen_s, "compile_s": compile_s, "load_s": load_s,
        "iterations_vm": solves["vm"][0][1], "iterations_c": solves["c"][0][1],
        "objective_diff": abs(solves["vm"][0][2] - solves["c"][0][2]),
        "vm_solve_ms": _median_ms(vm_s), "c_solve_ms": _median_ms(c_s),
        "solve_ratio": statistics.median(c / v for c, v in zip(c_s, vm_s)),
        "vm_plan_ms": _median_ms(plans["vm"]), "c_plan_ms": _median_ms(plans["c"]),
        "plan_ratio": statistics.median(c / v for c, v in zip(plans["c"], plans["vm"])),
        "energy_diff": abs(energy["vm"] - energy["c"]),
    }


COLUMNS = ("mission", "n_w", "c_kB", "flags", "compile_s", "vm_solve_ms", "c_solve_ms",
           "solve_ratio", "vm_plan_ms", "c_plan_ms", "plan_ratio", "iterations_vm", "iterations_c")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--random", type=int, default=3, help="seeded random missions")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--quick", action="store_true", help="5 rounds, one random mission")
    ap.add_argument("--out", type=Path, default=RESULTS)
    args = ap.parse_args()
    if args.quick:
        args.rounds, args.random = 5, 1
    load, say = loadavg(), Text()
    with tempfile.TemporaryDirectory() as cache:
        os.environ["AUVOPT_CACHE_DIR"] = cache  # every compile measured, none kept
        flags = flags_study(args.rounds, say)
        cases = [(f"{n}/paper", n, paper_scenario(n)) for n in PAPER]
        cases += [(f"{n}/random{k}", n, wps)
                  for k, (n, wps) in enumerate(random_missions(args.random, args.seed))]
        rows = [measure(label, n, wps, args.rounds) for label, n, wps in cases]
    say()
    say(f"missions ({args.rounds} interleaved rounds; -O1 up to "
        f"{compiled.O1_MAX_CHARS / 1e6:g} MB of C, else -O0; ratio: median per round of "
        "compiled / VM)")
    say(table(COLUMNS, [[r[c] for c in COLUMNS] for r in rows], right=True))
    meta = machine(load, git_revision())
    say()
    say(f"{machine_line(meta)}; {time.strftime('%Y-%m-%d')}")
    print(say, end="")
    stem = "compiled_quick" if args.quick else "compiled"
    write_csv(args.out / f"{stem}.csv", rows)
    write_json(args.out / f"{stem}.json", {"args": args_dict(args), "machine": meta,
                                           "flags": flags, "missions": rows})
    (args.out / f"{stem}.txt").write_text(str(say))


if __name__ == "__main__":
    main()
