"""The ``auvopt`` command line (console script and ``python -m auvopt``).

Sub-commands, each registered by one small ``_add_<name>(subparsers)`` function listed in
:data:`_COMMANDS` that sets its handler with ``set_defaults(handler=...)``:

``vehicles``
    Table of the bundled vehicles and their key limits.
``plan``
    Baseline or optimised trajectory through ``--waypoint T,X,Y,Z`` options, as a table,
    JSON or CSV, optionally also written to files and plotted; ``--current``,
    ``--seabed``, ``--min-altitude`` and ``--avoid`` set the environment
    (:mod:`auvopt.cli_environment`).
``paper``
    The scenario of Franchi et al. (WNS3 2018): baseline vs optimised for every vehicle;
    with ``--current`` also the drift table of :mod:`auvopt.paper_current`.
``tradeoff``
    Energy vs arrival time of one leg (:mod:`auvopt.cli_tradeoff`), same environment flags.

Exit status: 0 on success, 2 on a user error (any :class:`~auvopt.AuvoptError`, a bad
command line, an unwritable file, matplotlib missing for a plot), which is reported as
one line ``auvopt: error: <message>`` on stderr. Planner warnings
(:class:`~auvopt.PlanWarning`) become one line ``auvopt: warning: <message>``.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import warnings
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, NoReturn, TextIO

from auvopt import __version__
from auvopt.baseline import check_path
from auvopt.cli_environment import (
    CURRENT_FORMS,
    add_environment_arguments,
    describe_environment,
    environment_from_args,
    parse_current,
)
from auvopt.cli_tradeoff import add_tradeoff
from auvopt.drift import drift
from auvopt.environment import CurrentField, Environment
from auvopt.errors import AuvoptError, InvalidInput
from auvopt.export import format_rows, to_csv, to_json, trajectory_rows
from auvopt.nlp.planner import PlanWarning, plan
from auvopt.nlp.problem import SOLVERS, Objective
from auvopt.ns3 import write_waypoints
from auvopt.paper import run_paper
from auvopt.paper_current import run_paper_current
from auvopt.plotting import MISSING_MATPLOTLIB, figure_path, plot_xz, require_matplotlib
from auvopt.thinning import thin
from auvopt.trajectory import Trajectory
from auvopt.vehicle import GliderParams, HoverParams, TorpedoParams, Vehicle
from auvopt.vehicle_file import bundled_vehicles, load_bundled, load_vehicle
from auvopt.verify import verify
from auvopt.waypoint import Waypoint

__all__ = ["DEFAULT_PAPER_FIGURE", "build_parser", "main", "parse_waypoint"]

PROG = "auvopt"
EXIT_OK, EXIT_USAGE = 0, 2
DEFAULT_PAPER_FIGURE = "paper_xz.png"
"""Where ``auvopt paper`` draws its figure unless told otherwise (current directory)."""

_FREE_TIMES = ("-", "free")
_NLP_ONLY = ("objective", "time_price", "solver", "grid")
_WAYPOINT_FLAGS = ("--waypoint", "-w")

Handler = Callable[[argparse.Namespace], int]


class _UsageError(Exception):
    """A command-line mistake found by argparse (reported like an AuvoptError)."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser that raises instead of printing usage and exiting."""

    def error(self, message: str) -> NoReturn:
        """Raise :class:`_UsageError` with a hint at this (sub-)command's help."""
        raise _UsageError(f"{message} (see '{self.prog} --help')")


if TYPE_CHECKING:
    Subparsers = argparse._SubParsersAction[_Parser]


def _one_line(text: str) -> str:
    """``text`` with its line breaks folded into spaces."""
    return " ".join(part.strip() for part in str(text).splitlines() if part.strip())


def _say(kind: str, message: object) -> None:
    """Print ``auvopt: <kind>: <message>`` as one line on stderr."""
    print(f"{PROG}: {kind}: {_one_line(str(message))}", file=sys.stderr)


@contextlib.contextmanager
def _planner_warnings() -> Iterator[None]:
    """Report every :class:`PlanWarning` raised inside as one stderr line, at once.

    Other warnings are shown as Python would have shown them.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("always", PlanWarning)
        original = warnings.showwarning

        def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                 file: TextIO | None = None, line: str | None = None) -> None:
            if issubclass(category, PlanWarning):
                _say("warning", message)
            else:
                original(message, category, filename, lineno, file, line)

        warnings.showwarning = show
        yield


# ----------------------------------------------------------------------------------------
# argument types


def _number(text: str, what: str, spec: str) -> float:
    """A float from one field of a waypoint option."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"bad waypoint {spec!r}: {what} {text.strip()!r} is not a number"
        ) from None


def parse_waypoint(spec: str) -> Waypoint:
    """A :class:`Waypoint` from ``"T,X,Y,Z"`` (``T`` may be ``-`` or ``free``).

    Parameters
    ----------
    spec : str
        Time [s] and position x, y, z [m] (z depth, positive down), comma-separated.

    Returns
    -------
    Waypoint
        ``t`` is None for a free time.

    Raises
    ------
    argparse.ArgumentTypeError
        If there are not four fields or a field is not a finite number.
    """
    fields = spec.split(",")
    if len(fields) != 4:
        raise argparse.ArgumentTypeError(
            f"bad waypoint {spec!r}: expected T,X,Y,Z (T may be '-' or 'free'), "
            f"got {len(fields)} field(s)")
    t_text = fields[0].strip().lower()
    t = None if t_text in _FREE_TIMES else _number(fields[0], "time", spec)
    x, y, z = (_number(f, name, spec) for f, name in zip(fields[1:], "xyz", strict=True))
    try:
        return Waypoint(t, x, y, z)
    except InvalidInput as exc:
        raise argparse.ArgumentTypeError(f"bad waypoint {spec!r}: {exc}") from None


def _join_waypoint_values(argv: Sequence[str]) -> list[str]:
    """Glue ``--waypoint VALUE`` into ``--waypoint=VALUE``.

    argparse takes a value such as ``-,15,0,40`` (a free time) for an option flag; glued,
    it is read as the option's value.
    """
    out: list[str] = []
    args = list(argv)
    i = 0
    while i < len(args):
        if args[i] in _WAYPOINT_FLAGS and i + 1 < len(args):
            out.append(f"--waypoint={args[i + 1]}")
            i += 2
        else:
            out.append(args[i])
            i += 1
    return out


# ----------------------------------------------------------------------------------------
# vehicles


def _kind_limits(vehicle: Vehicle) -> str:
    """The kind-specific limits of a vehicle as short text."""
    m = vehicle.model
    if isinstance(m, HoverParams):
        return f"heave <= {m.max_heave_speed:g} m/s"
    if isinstance(m, TorpedoParams):
        return f"pitch <= {m.max_pitch:g} rad, pitch rate <= {m.max_pitch_rate:g} rad/s"
    if isinstance(m, GliderParams):
        return (f"pitch {m.min_pitch:g}..{m.max_pitch:g} rad, "
                f"buoyancy <= {m.max_buoyancy:.4g} N")
    raise InvalidInput(f"unknown vehicle model {type(m).__name__}")  # pragma: no cover


def _vehicle_cells(name: str, v: Vehicle) -> list[str]:
    """One line of the vehicles table, as cells."""
    return [name, v.kind.value, f"{v.max_depth:g}", f"{v.max_speed:g}", f"{v.cruise_speed:g}",
            f"{v.max_yaw_rate:g}", _kind_limits(v), v.source]


def format_vehicles(names: Sequence[str], vehicles: Sequence[Vehicle]) -> str:
    """The table printed by ``auvopt vehicles`` (columns padded, the source last)."""
    head = ["name", "kind", "max depth [m]", "max speed [m/s]", "cruise [m/s]",
            "yaw rate [rad/s]", "kind-specific limits", "source"]
    rows = [head, *(_vehicle_cells(n, v) for n, v in zip(names, vehicles, strict=True))]
    widths = [max(len(r[c]) for r in rows) for c in range(len(head) - 1)]
    return "\n".join(
        "  ".join([*(cell.ljust(w) for cell, w in zip(r, widths, strict=False)), r[-1]]).rstrip()
        for r in rows)


def _run_vehicles(args: argparse.Namespace) -> int:
    """``auvopt vehicles``."""
    print(format_vehicles(bundled_vehicles(), load_bundled()))
    return EXIT_OK


def _add_vehicles(subparsers: Subparsers) -> None:
    """Register ``auvopt vehicles``."""
    p = subparsers.add_parser("vehicles", help="list the bundled vehicles and their limits",
                              description="List the bundled vehicles and their key limits.")
    p.set_defaults(handler=_run_vehicles)


# ----------------------------------------------------------------------------------------
# plan


def _make_plan(vehicle: Vehicle, args: argparse.Namespace, env: Environment | None
               ) -> Trajectory:
    """Run the planner the options ask for (the baseline ignores ``env``)."""
    waypoints: list[Waypoint] = args.waypoint
    if args.planner == "baseline":
        given = [f"--{n.replace('_', '-')}" for n in _NLP_ONLY if getattr(args, n) is not None]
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
            return f"baseline drift: no rule-based plan ({_one_line(str(exc))})"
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


def _render(traj: Trajectory, vehicle: Vehicle, fmt: str, env: Environment | None) -> str:
    """The trajectory in the ``--format`` asked for (newline-terminated)."""
    if fmt == "json":
        return to_json(traj, vehicle, env) + "\n"
    if fmt == "csv":
        buffer = io.StringIO()
        to_csv(traj, buffer, vehicle, env)
        return buffer.getvalue()
    return _as_table(traj, vehicle, env) + "\n"


def _write_files(traj: Trajectory, vehicle: Vehicle, args: argparse.Namespace,
                 env: Environment | None) -> None:
    """The ``--csv``, ``--json``, ``--plot`` and ``--ns3`` files; each noted on stderr."""
    if args.csv:
        to_csv(traj, args.csv, vehicle, env)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as stream:
            stream.write(to_json(traj, vehicle, env) + "\n")
    if args.plot:
        plot_xz({vehicle.name: [traj]}, args.plot)
    if args.ns3:
        write_waypoints(traj, args.ns3)
    for path in (args.csv, args.json, args.plot, args.ns3):
        if path:
            print(f"{PROG}: wrote {path}", file=sys.stderr)


def _run_plan(args: argparse.Namespace) -> int:
    """``auvopt plan``.

    With an environment, its description and (with a current) the baseline's drift follow
    the table on stdout, or go to stderr as ``auvopt: note:`` lines for JSON and CSV.
    """
    env = environment_from_args(args)
    vehicle = load_vehicle(args.vehicle)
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
    print(_render(traj, vehicle, args.format, env), end="")
    for note in notes:
        if args.format == "table":
            print(note)
        else:
            _say("note", note)
    return EXIT_OK


def _add_plan(subparsers: Subparsers) -> None:
    """Register ``auvopt plan``."""
    p = subparsers.add_parser(
        "plan", help="plan a trajectory through timed waypoints",
        description="Plan a trajectory through timed waypoints with the rule-based baseline "
                    "(default) or the optimisation planner.")
    p.add_argument("vehicle", metavar="VEHICLE",
                   help=f"bundled vehicle ({', '.join(bundled_vehicles())}) or a .toml file")
    p.add_argument("-w", "--waypoint", action="append", required=True, type=parse_waypoint,
                   metavar="T,X,Y,Z", help="time [s] and position [m] (z depth, positive down); "
                   "T may be '-' or 'free' for a free time (nlp only); repeat, in order")
    p.add_argument("--planner", choices=("baseline", "nlp"), default="baseline",
                   help="rule-based baseline (default) or optimisation planner")
    p.add_argument("--objective", choices=[o.value for o in Objective],
                   help="nlp objective (default energy)")
    p.add_argument("--time-price", type=float, metavar="J_PER_S",
                   help="price of time [J/s] for --objective weighted")
    p.add_argument("--solver", choices=SOLVERS, help="nlp back end (default ipopt)")
    p.add_argument("--grid", type=int, metavar="N", help="nlp intervals per leg (default 40)")
    p.add_argument("--format", choices=("table", "json", "csv"), default="table",
                   help="what to print on stdout (default table)")
    p.add_argument("--csv", metavar="FILE", help="also write the rows as CSV")
    p.add_argument("--json", metavar="FILE", help="also write the result as JSON")
    p.add_argument("--plot", metavar="FILE", help="also draw the x-z path (.png/.pdf/.svg)")
    p.add_argument("--thin", type=float, metavar="TOL",
                   help="keep the fewest waypoints within TOL metres of the plan at every "
                        "time (for everything printed and written)")
    p.add_argument("--ns3", metavar="FILE",
                   help="also write an ns-3 waypoint file ('time x y z' per line, z depth)")
    add_environment_arguments(p)
    p.set_defaults(handler=_run_plan)


# ----------------------------------------------------------------------------------------
# paper


def _paper_figure(args: argparse.Namespace) -> str | None:
    """The figure to draw: the one asked for, else the default when matplotlib exists."""
    if args.no_figure:
        return None
    if args.figure is not None:
        return str(args.figure)
    try:
        require_matplotlib()
    except ImportError as exc:
        _say("warning", f"{exc}; no figure drawn")
        return None
    return DEFAULT_PAPER_FIGURE


def _run_paper(args: argparse.Namespace) -> int:
    """``auvopt paper`` (with ``--current``, the drift table after the normal output)."""
    current = None if args.current is None else parse_current(args.current)
    result = run_paper(figure=_paper_figure(args), solver=args.solver, grid=args.grid)
    print(result.format())
    if result.figure is not None:
        print(f"\nFigure (x-z paths, baseline vs optimised): {result.figure}")
    if current is not None:
        print()
        print(run_paper_current(current, solver=args.solver, grid=args.grid).format())
    return EXIT_OK


def _add_paper(subparsers: Subparsers) -> None:
    """Register ``auvopt paper``."""
    p = subparsers.add_parser(
        "paper", help="the paper's scenario, baseline vs optimised, for every vehicle",
        description="Reproduce the scenario of Franchi et al. (WNS3 2018): (0,0,0) at t=0 to "
                    "(15,0,40) at t=200 s (2000 s for the glider) for Typhoon, Remus and "
                    "SeaGlider, with the rule-based baseline and the energy-optimal NLP.")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--figure", metavar="FILE",
                       help=f"x-z figure (.png/.pdf/.svg; default {DEFAULT_PAPER_FIGURE})")
    where.add_argument("--no-figure", action="store_true", help="draw no figure")
    p.add_argument("--solver", choices=SOLVERS, default="ipopt", help="nlp back end")
    p.add_argument("--grid", type=int, default=40, metavar="N", help="nlp intervals per leg")
    p.add_argument("--current", metavar="U,V[,W]",
                   help="also fly the scenario in this current and print the drift table "
                        f"(baseline drift, NLP planned in the current); {CURRENT_FORMS}")
    p.set_defaults(handler=_run_paper)


# ----------------------------------------------------------------------------------------
# entry point

_COMMANDS: tuple[Callable[[Subparsers], None], ...] = (_add_vehicles, _add_plan, _add_paper,
                                                      add_tradeoff)
"""Sub-command registrars, in help order. A new sub-command is one more
``_add_<name>(subparsers)`` function (parser plus ``set_defaults(handler=...)``) here."""


def build_parser() -> argparse.ArgumentParser:
    """The ``auvopt`` argument parser with every sub-command of :data:`_COMMANDS`."""
    parser = _Parser(prog=PROG, description="Feasible, energy-aware AUV trajectories: the "
                     "rule-based baseline of Franchi et al. (WNS3 2018) and a CasADi NLP.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for add in _COMMANDS:
        add(subparsers)
    return parser


def _parse(argv: Sequence[str] | None) -> argparse.Namespace | int:
    """Parsed arguments, or the exit status of ``--help`` / ``--version``."""
    args = sys.argv[1:] if argv is None else argv
    try:
        return build_parser().parse_args(_join_waypoint_values(args))
    except SystemExit as done:  # --help, --version
        return done.code if isinstance(done.code, int) else EXIT_OK


def _dispatch(argv: Sequence[str] | None) -> int:
    """Parse and run one command; user errors propagate."""
    args = _parse(argv)
    if isinstance(args, int):
        return args
    handler: Handler = args.handler
    with _planner_warnings():
        return handler(args)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``auvopt`` with the arguments ``argv`` (default ``sys.argv[1:]``).

    Parameters
    ----------
    argv : sequence of str or None
        Command-line arguments without the program name.

    Returns
    -------
    int
        0 on success; 2 on a user error, reported as one ``auvopt: error: ...`` line on
        stderr (no traceback).
    """
    try:
        return _dispatch(argv)
    except (_UsageError, AuvoptError, OSError) as exc:
        _say("error", exc)
    except ImportError as exc:
        if str(exc) != MISSING_MATPLOTLIB:
            raise
        _say("error", exc)
    except KeyboardInterrupt:
        _say("error", "interrupted")
        return 130
    return EXIT_USAGE
