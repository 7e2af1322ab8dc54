"""``auvopt plan``: a trajectory through timed waypoints, printed and written to files.

The waypoints come from ``-w`` options or a mission file (``--mission``,
:mod:`auvopt.cli.mission_file`), whose settings apply where no flag is given
(:mod:`auvopt.cli.plan_settings`).

With an environment (:mod:`auvopt.cli.environment`), its description and (with a
current) the baseline's drift follow the table.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from typing import IO, TYPE_CHECKING

from auvopt.analysis.drift import drift
from auvopt.baseline import check_path
from auvopt.cli.common import EXIT_OK, PROG, parse_waypoint, say, vehicle_command
from auvopt.cli.environment import (
    add_environment_arguments,
    environment_from_args,
    geo_frame,
    geo_waypoints,
)
from auvopt.cli.outputs import check_outputs, parse_export, to_stdout, write_output
from auvopt.cli.plan_settings import (
    apply_mission_file,
    non_negative,
    positive_int,
    positive_or_inf,
    source_of,
    with_overrides,
)
from auvopt.environment import CurrentField, Environment
from auvopt.environment.describe import describe_environment
from auvopt.environment.geo import GeoFrame
from auvopt.errors import AuvoptError, InvalidInput, one_line
from auvopt.nlp.options import SOLVERS, Objective
from auvopt.nlp.planner import plan
from auvopt.output.files import to_csv, to_json
from auvopt.output.formats import FORMATS, MAP_FORMATS, check_format, export
from auvopt.output.geo import geo_track
from auvopt.output.ns3 import format_waypoints
from auvopt.output.plot import figure_path, require_matplotlib
from auvopt.output.tables import format_rows, trajectory_rows
from auvopt.output.thinning import thin
from auvopt.output.views import VIEWS, plot_trajectory
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.vehicle.files import load_vehicle
from auvopt.verify import verify
from auvopt.waypoint import Waypoint

if TYPE_CHECKING:
    from auvopt.cli.common import Subparsers

__all__ = ["add_plan"]

_NLP_ONLY = ("objective", "time_price", "solver", "grid", "max_iter")
_FILES = ("--csv", "--json", "--plot", "--ns3")
_STREAMS = ("--csv", "--json", "--ns3")  # may be '-' (stdout)


def _make_plan(vehicle: Vehicle, args: argparse.Namespace, env: Environment | None
               ) -> Trajectory:
    """Run the planner the options ask for (the baseline ignores ``env``)."""
    waypoints: list[Waypoint] = args.waypoint
    if args.planner == "baseline":
        given = [source_of(args, n) for n in _NLP_ONLY if getattr(args, n) is not None]
        if given:
            raise InvalidInput(f"{', '.join(given)}: only for --planner nlp")
        if any(w.t is None for w in waypoints):
            raise InvalidInput("free times ('-' or 'free') need --planner nlp")
        if env is not None:
            env.check_mission(waypoints)
        return check_path(vehicle, waypoints)
    options = {n: getattr(args, n) for n in _NLP_ONLY[1:] if getattr(args, n) is not None}
    return plan(vehicle, waypoints, objective=args.objective or "energy", environment=env,
                **options)


def _baseline_drift(vehicle: Vehicle, waypoints: Sequence[Waypoint], current: CurrentField,
                    baseline: Trajectory | None) -> str:
    """The line on how far the rule-based plan (made when None) drifts in ``current``."""
    if baseline is None:
        if any(w.t is None for w in waypoints):
            return "baseline drift: not computed (free times; the baseline needs every time)"
        try:
            baseline = check_path(vehicle, waypoints)
        except AuvoptError as exc:
            return f"baseline drift: no rule-based plan ({one_line(str(exc))})"
    report = drift(baseline, current, waypoints)
    return (f"baseline drift in the current (rule-based plan made for still water, flown "
            f"blind): final miss {report.final_miss:.3g} m, max miss {report.max_miss:.3g} m")


def _environment_notes(vehicle: Vehicle, args: argparse.Namespace, env: Environment,
                       traj: Trajectory) -> list[str]:
    """What the output says about the environment: what it holds, the baseline's drift.

    With ``--planner baseline`` also whether the baseline passes
    :func:`auvopt.verify.verify` in the environment (it is planned without it).
    """
    waypoints: list[Waypoint] = args.waypoint
    notes = [f"environment: {describe_environment(env)}"]
    baseline = traj if args.planner == "baseline" else None
    if baseline is not None:
        report = verify(vehicle, baseline, waypoints, environment=env)
        verdict = ("passes verify in it" if report.passed
                   else f"fails verify in it ({', '.join(sorted(report.names))})")
        notes.append(f"the rule-based baseline ignores the environment and {verdict}")
    if env.current is not None:
        notes.append(_baseline_drift(vehicle, waypoints, env.current, baseline))
    return notes


def _as_table(traj: Trajectory, vehicle: Vehicle, env: Environment | None) -> str:
    """Rows with speed and power, the summary, the solver line or else the message."""
    lines = [format_rows(trajectory_rows(traj, vehicle, env)), traj.summary()]
    s = traj.solver
    if s is not None:
        lines.append(f"solver {s.solver}: {s.return_status}, {s.iterations} iterations, "
                     f"{s.solve_seconds:.3f} s")
    if traj.message and (s is None or not traj.success):
        lines.append(traj.message)
    return "\n".join(lines)


def _render(traj: Trajectory, vehicle: Vehicle, args: argparse.Namespace,
            env: Environment | None) -> str:
    """The trajectory in the ``--format`` asked for (newline-terminated)."""
    given = {"mission": args.waypoint, "vehicle": vehicle, "environment": env,
             "origin": args.frame}
    if args.format == "json":
        return to_json(traj, **given)
    if args.format == "csv":
        return to_csv(traj, **given)
    return _as_table(traj, vehicle, env) + "\n"


def _write_files(traj: Trajectory, vehicle: Vehicle, args: argparse.Namespace,
                 env: Environment | None) -> None:
    """The ``--csv``, ``--json``, ``--plot`` and ``--ns3`` outputs; each file noted on
    stderr (``-`` writes to stdout)."""
    given = {"mission": args.waypoint, "vehicle": vehicle, "environment": env,
             "origin": args.frame}
    write_output("--csv", args.csv, lambda stream: to_csv(traj, stream, **given))
    write_output("--json", args.json, lambda stream: to_json(traj, stream, **given))
    if args.plot:
        plot_trajectory(traj, args.plot, view=args.view, environment=env,
                        title=f"{vehicle.name}: {traj.energy:.5g} J in {traj.duration:.5g} s")
        print(f"{PROG}: wrote {args.plot}", file=sys.stderr)
    write_output("--ns3", args.ns3,
                 lambda stream: stream.write(format_waypoints(traj, origin=args.frame)))
    for label, fmt, path in _exports(args):
        write_output(label, path, _exporter(traj, fmt, args, env))


def _exporter(traj: Trajectory, fmt: str, args: argparse.Namespace, env: Environment | None
              ) -> Callable[[IO[str]], object]:
    """What writes ``traj`` in ``fmt`` to a stream (origin, start and dt of the flags;
    the map formats draw the environment's land)."""
    def write(stream: IO[str]) -> str:
        return export(traj, stream, fmt, origin=args.frame, start=args.start,
                      dt=args.export_dt, environment=env)
    return write


def _exports(args: argparse.Namespace) -> list[tuple[str, str, str]]:
    """``(flag, format, path)`` of every ``--export FORMAT:PATH``."""
    pairs = [parse_export(text, list(FORMATS)) for text in args.export or ()]
    return [(f"--export {fmt}", fmt, path) for fmt, path in pairs]


def _check_exports(args: argparse.Namespace) -> list[tuple[str, str]]:
    """The ``--export`` outputs as ``(flag, path)``, checked before planning: the format,
    the origin a map format needs and ``--export-dt``."""
    out = []
    for label, fmt, path in _exports(args):
        try:
            check_format(fmt, args.frame)
        except InvalidInput:
            raise InvalidInput(f"{label}: a map format needs the origin of the local frame; "
                               "give --origin LAT,LON (or --geo waypoints)") from None
        out.append((label, path))
    if args.export_dt is not None and not (math.isfinite(args.export_dt) and args.export_dt > 0):
        raise InvalidInput(f"--export-dt {args.export_dt:g}: must be a finite time > 0 [s]")
    return out


def _geo_note(frame: GeoFrame, traj: Trajectory) -> str:
    """The plan's waypoints in latitude and longitude."""
    rows = [f"  t={t:.6g} s  lat={lat:.6f}  lon={lon:.6f}  depth={z:.6g} m"
            for t, lat, lon, z in geo_track(frame, traj)]
    return (f"geographic waypoints (x east, y north of {frame.lat0:g}, {frame.lon0:g}):\n"
            + "\n".join(rows))


def _run_plan(args: argparse.Namespace) -> int:
    """``auvopt plan``.

    With an environment, its description and (with a current) the baseline's drift follow
    the table on stdout, or go to stderr as ``auvopt: note:`` lines for JSON and CSV. An
    output flag given ``-`` writes to stdout instead of the ``--format`` output.
    """
    apply_mission_file(args)
    args.planner = args.planner or "baseline"
    env = environment_from_args(args)
    frame = args.frame = geo_frame(args)  # before --geo waypoints become plane ones
    if args.geo and frame is not None:
        args.waypoint = geo_waypoints(args.waypoint, frame)
    vehicle = with_overrides(load_vehicle(args.vehicle), args)
    exports = _check_exports(args)
    check_outputs(args, _FILES, _STREAMS, exports)
    if args.plot:
        figure_path(args.plot)
        require_matplotlib()
    traj = _make_plan(vehicle, args, env)
    notes = [] if env is None else _environment_notes(vehicle, args, env, traj)
    if args.thin is not None:
        # the baseline records no user waypoints: keep them by time (the NLP's grid does)
        keep = [w.t for w in args.waypoint] if args.planner == "baseline" else []
        traj = thin(traj, args.thin, keep_times=[t for t in keep if t is not None])
    _write_files(traj, vehicle, args, env)
    stdout_taken = to_stdout(args, _STREAMS, exports)
    if not stdout_taken:
        print(_render(traj, vehicle, args, env), end="")
    if frame is not None:
        notes.append(_geo_note(frame, traj))
    for note in notes:
        if args.format == "table" and not stdout_taken:
            print(note)
        else:
            say("note", note)
    return EXIT_OK


def add_plan(subparsers: Subparsers) -> None:
    """Register ``auvopt plan``."""
    p = vehicle_command(
        subparsers, "plan", "plan a trajectory through timed waypoints",
        "Plan a trajectory through timed waypoints with the rule-based baseline (default) or "
        "the optimisation planner.")
    mission = p.add_mutually_exclusive_group(required=True)
    mission.add_argument("-w", "--waypoint", action="append", type=parse_waypoint,
                         metavar="T,X,Y,Z", help="time [s] and position [m] (z depth, "
                         "positive down); T may be '-' or 'free' for a free time (nlp only); "
                         "repeat, in order")
    mission.add_argument("--mission", metavar="FILE",
                         help="the waypoints (and settings) from a .toml or .csv mission file "
                              "instead; the flags given override its settings")
    p.add_argument("--geo", action="store_true",
                   help="waypoints are T,LAT,LON,DEPTH [s, deg, deg, m] on the plane about "
                        "--origin (default: the first waypoint); the plan is also printed "
                        "in latitude and longitude")
    p.add_argument("--planner", choices=("baseline", "nlp"),
                   help="rule-based baseline (default) or optimisation planner")
    p.add_argument("--objective", choices=[o.value for o in Objective],
                   help="nlp objective (default energy)")
    p.add_argument("--time-price", type=float, metavar="J_PER_S",
                   help="price of time [J/s] for --objective weighted")
    p.add_argument("--solver", choices=SOLVERS, help="nlp back end (default ipopt)")
    p.add_argument("--grid", type=int, metavar="N", help="nlp intervals per leg (default 40)")
    p.add_argument("--max-iter", type=positive_int, metavar="N",
                   help="nlp solver iterations per solve (default 500)")
    p.add_argument("--hotel-power", type=non_negative, metavar="W",
                   help="the vehicle's hotel (electronics) power [W], in place of its file's")
    p.add_argument("--battery-wh", type=positive_or_inf, metavar="WH",
                   help="the vehicle's usable battery energy [Wh] (inf: unlimited)")
    p.add_argument("--format", choices=("table", "json", "csv"), default="table",
                   help="what to print on stdout (default table)")
    p.add_argument("--csv", metavar="FILE",
                   help="also write the rows as CSV ('-': to stdout, instead of --format)")
    p.add_argument("--json", metavar="FILE",
                   help="also write the result as JSON ('-': to stdout, instead of --format)")
    p.add_argument("--plot", metavar="FILE",
                   help="also draw the path (.png/.pdf/.svg), with the environment")
    p.add_argument("--view", choices=VIEWS, default="auto",
                   help="the --plot views: plan view xy, depth profile xz, 3d, all, or auto "
                        "(the ones that show something; default)")
    p.add_argument("--thin", type=float, metavar="TOL",
                   help="keep the fewest waypoints within TOL metres of the plan at every "
                        "time (for everything printed and written)")
    p.add_argument("--ns3", metavar="FILE",
                   help="also write an ns-3 waypoint file ('time x y z' per line, z depth; "
                        "'-': to stdout, instead of --format)")
    p.add_argument("--export", action="append", metavar="FORMAT:PATH",
                   help=f"also write a mission format, repeatable: FORMAT one of "
                        f"{', '.join(FORMATS)}; {', '.join(sorted(MAP_FORMATS))} need "
                        "--origin or --geo "
                        "('-' as PATH: to stdout, instead of --format; docs/exports.md)")
    p.add_argument("--export-dt", type=float, metavar="S",
                   help="sample the --export formats every S seconds (default: at the "
                        "waypoints)")
    add_environment_arguments(p)
    p.set_defaults(handler=_run_plan)
