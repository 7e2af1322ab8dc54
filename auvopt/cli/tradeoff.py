"""``auvopt tradeoff``: the energy-vs-arrival-time front of one leg from the shell.

The environment flags ``--current``, ``--seabed``, ``--min-altitude`` and ``--avoid``
(:mod:`auvopt.cli.specs`) plan every point of the front in that environment.
"""

from __future__ import annotations

import argparse
import io
import sys
from typing import TYPE_CHECKING, Any

import numpy as np

from auvopt.cli.common import EXIT_OK, PROG, say, vehicle_command
from auvopt.cli.environment import add_environment_arguments, environment_from_args
from auvopt.cli.outputs import check_outputs, to_stdout, write_output
from auvopt.environment.describe import describe_environment
from auvopt.errors import InvalidInput
from auvopt.nlp.options import SOLVERS
from auvopt.vehicle.files import load_vehicle
from auvopt.waypoint import Waypoint

if TYPE_CHECKING:
    from auvopt.cli.common import Subparsers
    from auvopt.environment import Environment
    from auvopt.studies.front import TradeoffResult

__all__ = ["add_tradeoff", "parse_point", "parse_times"]


def parse_point(spec: str) -> tuple[float, float, float]:
    """``(x, y, z)`` [m] from ``"X,Y,Z"``."""
    parts = spec.split(",")
    try:
        if len(parts) != 3:
            raise ValueError
        x, y, z = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"bad position {spec!r}: expected X,Y,Z in metres"
                                         ) from None
    return (x, y, z)


def parse_times(spec: str) -> list[float]:
    """Arrival times [s]: ``A:B:N`` (N evenly spaced from A to B) or ``T1,T2,...``."""
    try:
        if ":" in spec:
            a, b, n = spec.split(":")
            count = int(n)
            if count < 2 or not float(b) > float(a):
                raise ValueError
            return [float(t) for t in np.linspace(float(a), float(b), count)]
        return [float(t) for t in spec.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"bad times {spec!r}: expected A:B:N (N >= 2 times from A to B > A) or T1,T2,..."
        ) from None


def _render(front: TradeoffResult, fmt: str) -> str:
    """The front in the ``--format`` asked for (newline-terminated)."""
    if fmt == "json":
        return front.to_json()
    if fmt == "csv":
        stream = io.StringIO()
        front.to_csv(stream)
        return stream.getvalue()
    return front.format() + "\n"


def _print_front(front: TradeoffResult, env: Environment | None,
                 args: argparse.Namespace) -> None:
    """The front in ``--format`` on stdout, after the environment line for a table;
    ``--csv -`` puts the CSV there instead. The environment goes to stderr as a note when
    stdout holds CSV or JSON."""
    as_table = args.format == "table" and not to_stdout(args, ("--csv",))
    if env is not None:
        line = f"environment: {describe_environment(env)}"
        if as_table:
            print(line)
        else:
            say("note", line)
    if not to_stdout(args, ("--csv",)):
        print(_render(front, args.format), end="")
    write_output("--csv", args.csv, front.to_csv)


def _run(args: argparse.Namespace) -> int:
    from auvopt.studies.front import tradeoff

    env = environment_from_args(args)
    vehicle = load_vehicle(args.vehicle)
    check_outputs(args, ("--csv", "--plot"), ("--csv",))
    if args.plot:
        from auvopt.output.plot import figure_path, require_matplotlib

        figure_path(args.plot)
        require_matplotlib()
    options: dict[str, Any] = {"grid": args.grid, "solver": args.solver}
    if args.workers is not None and args.workers < 1:
        raise InvalidInput(f"--workers must be >= 1, got {args.workers}")
    front = tradeoff(vehicle, Waypoint(0.0, *args.start), Waypoint(None, *args.stop),
                     arrival_times=args.times, n=args.n, engine=args.engine,
                     workers=args.workers, scheduler=args.scheduler,
                     progress=False if args.no_progress else None, environment=env,
                     **options)
    _print_front(front, env, args)
    if args.plot:
        front.plot(args.plot)
        print(f"{PROG}: wrote {args.plot}", file=sys.stderr)
    return EXIT_OK


def add_tradeoff(subparsers: Subparsers) -> None:
    """Register ``auvopt tradeoff``."""
    p = vehicle_command(
        subparsers, "tradeoff", "energy vs arrival time of one leg (warm-started sweep)",
        "Energy-optimal trajectories of one leg for a range of arrival times, from the "
        "earliest feasible arrival on (start at t=0).")
    p.add_argument("--from", dest="start", required=True, type=parse_point, metavar="X,Y,Z",
                   help="start position [m] (z depth, positive down)")
    p.add_argument("--to", dest="stop", required=True, type=parse_point, metavar="X,Y,Z",
                   help="stop position [m]")
    p.add_argument("--times", type=parse_times, metavar="A:B:N",
                   help="arrival times [s]: A:B:N or T1,T2,... (default: from the earliest "
                        "feasible arrival to 10x it)")
    p.add_argument("--n", type=int, default=25, metavar="N",
                   help="number of default arrival times (default 25)")
    p.add_argument("--format", choices=("table", "csv", "json"), default="table",
                   help="what to print on stdout (default table)")
    p.add_argument("--csv", metavar="FILE",
                   help="also write the front as CSV ('-': to stdout, instead of --format)")
    p.add_argument("--plot", metavar="FILE", help="draw the front (.png/.pdf/.svg)")
    p.add_argument("--engine", choices=("auto", "serial", "processes", "dask"), default="auto",
                   help="where the sweep runs (default: in-process for small sweeps)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="Dask scheduler address: run the sweep on that cluster")
    p.add_argument("--workers", type=int, metavar="N", help="worker processes / chunks")
    p.add_argument("--grid", type=int, default=40, metavar="N", help="nlp intervals per leg")
    p.add_argument("--solver", choices=SOLVERS, default="ipopt", help="nlp back end")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_environment_arguments(p)
    p.set_defaults(handler=_run)
