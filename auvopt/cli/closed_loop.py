"""``auvopt closed-loop``: a plan flown in the true current, re-planned from the
simulated state with the forecast (:func:`auvopt.closed_loop`, ``docs/replanning.md``).

``--current`` is the truth and ``--forecast-current`` what every plan is made with; both
take the specs of :func:`auvopt.cli.specs.parse_current`. The mission is given as
``auvopt plan`` takes it, with the same helpers: ``-w`` waypoints (``--geo``: as
``T,LAT,LON,DEPTH`` about ``--origin``, default the first waypoint) or ``--mission FILE``
(:func:`auvopt.cli.plan_settings.apply_mission_file`). A mission file's settings apply
where no flag is given, under the flags' names: its ``current`` is the truth (as
``--current``), its ``seabed``, ``min_altitude``, ``avoid`` and ``[[constraint]]`` tables
hold in both environments, its ``[options]`` ``grid``, ``solver``, ``objective``,
``time_price`` and ``max_iter`` go to every plan, ``hotel_power`` and ``battery_wh`` to
the vehicle; ``planner`` may only be ``nlp`` (every plan is the optimiser's).

``--plot FILE`` draws in plan view the open-loop plan (made with the forecast, dashed),
the open loop flown in the truth and the closed loop flown, with the true current.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from auvopt.cli.common import EXIT_OK, PROG, parse_waypoint, say, vehicle_command
from auvopt.cli.environment import (
    add_frame_arguments,
    environment_from_args,
    geo_frame,
    geo_waypoints,
)
from auvopt.cli.outputs import check_outputs, to_stdout, write_output
from auvopt.cli.plan_settings import apply_mission_file, source_of, with_overrides
from auvopt.cli.specs import CURRENT_FORMS
from auvopt.environment import Environment
from auvopt.environment.geo import GeoFrame
from auvopt.errors import InvalidInput
from auvopt.nlp.options import SOLVERS
from auvopt.trajectory import Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.vehicle.files import load_vehicle
from auvopt.waypoint import Waypoint

if TYPE_CHECKING:
    from auvopt.cli.common import Subparsers
    from auvopt.studies.closed_loop import ClosedLoopResult

__all__ = ["add_closed_loop"]

_FILES = ("--json", "--plot")
_STREAMS = ("--json",)  # may be '-' (stdout)
#: the plan options a mission file's ``[options]`` may give, passed to every plan
_PLAN_OPTIONS = ("objective", "time_price", "max_iter")
#: defaults of the flags whose value a mission file may give
_GRID, _SOLVER = 40, "ipopt"
#: what ``apply_mission_file`` fills from a mission file and no flag of this command sets
_FILE_ONLY = {"seabed": None, "min_altitude": None, "avoid": None, "constraints": (),
              "planner": None, "objective": None, "time_price": None, "max_iter": None,
              "hotel_power": None, "battery_wh": None}


def _write_json(result: ClosedLoopResult, stream: IO[str]) -> None:
    json.dump(result.to_dict(), stream, indent=2)
    stream.write("\n")


def _mission(args: argparse.Namespace) -> tuple[Environment | None, Environment | None,
                                                GeoFrame | None]:
    """The truth and forecast environments and the geographic frame of the arguments;
    ``args.waypoint`` becomes the mission in the plane (from ``--mission``, or ``--geo``
    waypoints projected)."""
    apply_mission_file(args)
    if not args.waypoint or len(args.waypoint) < 2:
        raise InvalidInput("closed-loop needs at least two -w T,X,Y,Z waypoints")
    if args.planner not in (None, "nlp"):
        raise InvalidInput(f"{source_of(args, 'planner')} {args.planner!r}: closed-loop plans "
                           "with the nlp planner only")
    truth = environment_from_args(args)  # before --geo waypoints become plane ones
    forecast = environment_from_args(
        argparse.Namespace(**{**vars(args), "current": args.forecast_current}))
    frame = geo_frame(args)
    if args.geo and frame is not None:
        args.waypoint = geo_waypoints(args.waypoint, frame)
    return truth, forecast, frame


def _options(args: argparse.Namespace) -> dict[str, Any]:
    """The plan options: ``--grid`` and ``--solver`` (or the mission file's, else 40 and
    ipopt) and the mission file's objective, time price and iteration limit."""
    options: dict[str, Any] = {n: getattr(args, n) for n in _PLAN_OPTIONS
                               if getattr(args, n) is not None}
    options["grid"] = _GRID if args.grid is None else args.grid
    options["solver"] = _SOLVER if args.solver is None else args.solver
    return options


def _track(times: np.ndarray, positions: np.ndarray, energy: float, vehicle: str
           ) -> Trajectory:
    """A flown track as a :class:`Trajectory` to draw: its positions [m] at its times [s],
    its energy [J], no attitude (level, heading 0)."""
    waypoints = [Waypoint(float(t), float(p[0]), float(p[1]), float(p[2]))
                 for t, p in zip(times, positions)]
    knots = np.array([[float(times[0]), 0.0, 0.0], [float(times[-1]), 0.0, 0.0]])
    return Trajectory(waypoints=waypoints, actions=["flown"] * (len(waypoints) - 1) + ["stop"],
                      energy=float(energy), status=Status.OPTIMAL, vehicle=vehicle,
                      planner="flown", attitude_knots=knots)


def _plot(path: str, vehicle: Vehicle, waypoints: list[Waypoint], result: ClosedLoopResult,
          truth: Environment | None, forecast: Environment | None,
          options: dict[str, Any]) -> None:
    """The open-loop plan (made again with the forecast: the planner is deterministic, it
    is the plan flown), the open and the closed loop flown, in plan view with the truth;
    each path labelled with its energy and arrival error."""
    from auvopt.nlp.planner import plan
    from auvopt.output.plot import legend_label
    from auvopt.output.views import plot_trajectory

    planned = plan(vehicle, waypoints, environment=forecast, **options)
    paths = [
        (planned, "--", f"plan with the forecast: {planned.energy:.5g} J"),
        (_track(result.open_times, result.open_positions, result.open_loop_energy,
                vehicle.name), "-",
         f"open loop flown: {result.open_loop_energy:.5g} J, "
         f"misses by {result.open_loop_error:.3g} m"),
        (_track(result.times, result.positions, result.closed_loop_energy, vehicle.name),
         "-", f"closed loop flown, {result.n_replans} re-plans: "
              f"{result.closed_loop_energy:.5g} J, misses by {result.closed_loop_error:.3g} m")]
    fig = plot_trajectory([p for p, _, _ in paths], view="xy", environment=truth,
                          title=f"{vehicle.name} in the true current")
    fig.set_size_inches(9.6, 3.8)  # room for the legend beside the plan view
    for ax in fig.axes:  # the paths are drawn in order, each with its legend_label
        k = 0
        for line in ax.get_lines():
            if k < len(paths) and line.get_label() == legend_label(paths[k][0]):
                line.set_linestyle(paths[k][1])
                line.set_label(paths[k][2])
                k += 1
        ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.savefig(path, dpi=150)
    print(f"{PROG}: wrote {path}", file=sys.stderr)


def _geo_note(frame: GeoFrame, result: ClosedLoopResult) -> str:
    """Where the positions are measured from, and where each loop ends, in degrees."""
    lat, lon = frame.to_geo([result.open_positions[-1, 0], result.positions[-1, 0]],
                            [result.open_positions[-1, 1], result.positions[-1, 1]])
    return (f"positions in metres east (x) and north (y) of {frame.lat0:g}, {frame.lon0:g}; "
            f"the open loop ends at lat={lat[0]:.6f} lon={lon[0]:.6f}, the closed loop at "
            f"lat={lat[1]:.6f} lon={lon[1]:.6f}")


def _run(args: argparse.Namespace) -> int:
    from auvopt.output.plot import figure_path, require_matplotlib
    from auvopt.studies.closed_loop import closed_loop

    check_outputs(args, _FILES, _STREAMS)
    if args.plot:
        figure_path(args.plot)
        require_matplotlib()
    truth, forecast, frame = _mission(args)
    vehicle = with_overrides(load_vehicle(args.vehicle), args)
    options = _options(args)
    result = closed_loop(vehicle, args.waypoint, truth, forecast,
                         replan_every=args.replan_every, min_horizon=args.min_horizon,
                         replan_wall_time=args.replan_wall_time, **options)
    stdout_taken = to_stdout(args, _STREAMS)
    if not stdout_taken:
        print(result.table())
    write_output("--json", args.json, lambda stream: _write_json(result, stream))
    if args.plot:
        _plot(args.plot, vehicle, args.waypoint, result, truth, forecast, options)
    if frame is not None and stdout_taken:
        say("note", _geo_note(frame, result))
    elif frame is not None:
        print(_geo_note(frame, result))
    return EXIT_OK


def add_closed_loop(subparsers: Subparsers) -> None:
    """Register ``auvopt closed-loop``."""
    p = vehicle_command(
        subparsers, "closed-loop", "fly a plan in the true current, re-planning on the way",
        "Plan once with the forecast current (open loop), fly the plan's commands through "
        "the water in the true current, and re-plan from the simulated state every "
        "--replan-every seconds (closed loop); prints the arrival errors and energies of "
        "both (docs/replanning.md).")
    mission = p.add_mutually_exclusive_group(required=True)
    mission.add_argument("-w", "--waypoint", action="append", type=parse_waypoint,
                         metavar="T,X,Y,Z", help="time [s] and position [m] (z depth, "
                         "positive down); repeat, in order")
    mission.add_argument("--mission", metavar="FILE",
                         help="the waypoints (and settings) from a .toml or .csv mission file "
                              "instead, as for auvopt plan (its current is the true one); the "
                              "flags given override its settings")
    p.add_argument("--geo", action="store_true",
                   help="waypoints are T,LAT,LON,DEPTH [s, deg, deg, m] on the plane about "
                        "--origin (default: the first waypoint)")
    p.add_argument("--current", metavar="SPEC",
                   help=f"the true current (default still water): {CURRENT_FORMS}")
    p.add_argument("--forecast-current", metavar="SPEC",
                   help="the forecast current every plan is made with (default still "
                        "water); same forms")
    add_frame_arguments(p)
    p.add_argument("--replan-every", type=float, default=20.0, metavar="S",
                   help="re-plan period [s] (default 20)")
    p.add_argument("--min-horizon", type=float, default=10.0, metavar="S",
                   help="no re-plan with less than this left [s] (default 10)")
    p.add_argument("--replan-wall-time", type=float, default=10.0, metavar="S",
                   help="wall-time limit of each re-plan [s] (default 10)")
    p.add_argument("--grid", type=int, metavar="N",
                   help=f"nlp intervals per leg (default {_GRID})")
    p.add_argument("--solver", choices=SOLVERS, help=f"nlp back end (default {_SOLVER})")
    p.add_argument("--json", metavar="FILE",
                   help="also write the result as JSON ('-': to stdout, instead of the table)")
    p.add_argument("--plot", metavar="FILE",
                   help="also draw the plan and both flown tracks in plan view "
                        "(.png/.pdf/.svg), with the true current")
    p.set_defaults(handler=_run, **_FILE_ONLY)
