"""The ``auvopt`` command line (console script and ``python -m auvopt``).

Sub-commands, each in its own module with one ``add_<name>(subparsers)`` function listed
in :data:`_COMMANDS` that registers its flags and sets its handler with
``set_defaults(handler=...)``:

``vehicles``
    Table of the bundled vehicles and their key limits; ``--show NAME`` prints one's file.
``plan``
    Baseline or optimised trajectory through ``--waypoint T,X,Y,Z`` options or the
    waypoints of a ``--mission`` file (:mod:`auvopt.cli.mission_file`), as a table,
    JSON or CSV, optionally also written to files and plotted; ``--current``,
    ``--seabed``, ``--min-altitude`` and ``--avoid`` set the environment
    (:mod:`auvopt.cli.specs`).
``paper``
    The scenario of Franchi et al. (WNS3 2018): baseline vs optimised for every vehicle;
    with ``--current`` also the drift table of :mod:`auvopt.scenarios.paper_current`.
``tradeoff``
    Energy vs arrival time of one leg (:mod:`auvopt.cli.tradeoff`), same environment flags;
    ``--format table|csv|json``.
``closed-loop``
    A plan flown in a true ``--current`` and re-planned with a ``--forecast-current``
    every ``--replan-every`` seconds (:mod:`auvopt.cli.closed_loop`); ``--json``.

An argument no flag takes is reported with the sub-command's closest flag and its
``--help`` (:func:`~auvopt.cli.common.unknown_arguments`).

Exit status: 0 on success, 2 on a user error (any :class:`~auvopt.AuvoptError`, a bad
command line, an unwritable file, matplotlib missing for a plot), which is reported as
one line ``auvopt: error: <message>`` on stderr. Planner warnings
(:class:`~auvopt.PlanWarning`) become one line ``auvopt: warning: <message>``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from auvopt import __version__
from auvopt.cli.closed_loop import add_closed_loop
from auvopt.cli.common import (
    EXIT_OK,
    EXIT_USAGE,
    PROG,
    Handler,
    Parser,
    UsageError,
    join_waypoint_values,
    planner_warnings,
    say,
    unknown_arguments,
)
from auvopt.cli.paper import DEFAULT_PAPER_FIGURE, add_paper
from auvopt.cli.plan import add_plan
from auvopt.cli.tradeoff import add_tradeoff
from auvopt.cli.vehicles import add_vehicles
from auvopt.errors import AuvoptError
from auvopt.output.plot import MISSING_MATPLOTLIB

if TYPE_CHECKING:
    from auvopt.cli.common import Subparsers

__all__ = ["DEFAULT_PAPER_FIGURE", "build_parser", "main"]

_COMMANDS: tuple[Callable[[Subparsers], None], ...] = (add_vehicles, add_plan, add_paper,
                                                      add_tradeoff, add_closed_loop)
"""Sub-command registrars, in help order. A new sub-command is one more module with an
``add_<name>(subparsers)`` function (parser plus ``set_defaults(handler=...)``) here."""


def build_parser() -> argparse.ArgumentParser:
    """The ``auvopt`` argument parser with every sub-command of :data:`_COMMANDS`."""
    parser = Parser(prog=PROG, description="Feasible, energy-aware AUV trajectories: the "
                     "rule-based baseline of Franchi et al. (WNS3 2018) and a CasADi NLP.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for add in _COMMANDS:
        add(subparsers)
    return parser


def _command_parser(parser: argparse.ArgumentParser, command: str) -> argparse.ArgumentParser:
    """The parser of one sub-command of ``parser``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            sub: argparse.ArgumentParser = action.choices[command]
            return sub
    return parser


def _parse(argv: Sequence[str] | None) -> argparse.Namespace | int:
    """Parsed arguments, or the exit status of ``--help`` / ``--version``.

    Arguments no flag takes are reported by the sub-command's parser, with the closest
    flag of that sub-command (:func:`~auvopt.cli.common.unknown_arguments`).
    """
    args = sys.argv[1:] if argv is None else argv
    parser = build_parser()
    try:
        parsed, extras = parser.parse_known_args(join_waypoint_values(args))
    except SystemExit as done:  # --help, --version
        return done.code if isinstance(done.code, int) else EXIT_OK
    if extras:
        unknown_arguments(_command_parser(parser, parsed.command), extras)
    return parsed


def _dispatch(argv: Sequence[str] | None) -> int:
    """Parse and run one command; user errors propagate."""
    args = _parse(argv)
    if isinstance(args, int):
        return args
    handler: Handler = args.handler
    with planner_warnings():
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
    except (UsageError, AuvoptError, OSError) as exc:
        say("error", exc)
    except ImportError as exc:
        if str(exc) != MISSING_MATPLOTLIB:
            raise
        say("error", exc)
    except KeyboardInterrupt:
        say("error", "interrupted")
        return 130
    return EXIT_USAGE
