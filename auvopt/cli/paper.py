"""``auvopt paper``: the paper's scenario for every vehicle, baseline vs optimised."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from auvopt.cli.common import EXIT_OK, say
from auvopt.cli.specs import CURRENT_FORMS, parse_current
from auvopt.nlp.options import SOLVERS
from auvopt.output.plot import require_matplotlib
from auvopt.scenarios.paper import run_paper
from auvopt.scenarios.paper_current import run_paper_current

if TYPE_CHECKING:
    from auvopt.cli.common import Subparsers

__all__ = ["DEFAULT_PAPER_FIGURE", "add_paper"]

DEFAULT_PAPER_FIGURE = "paper_xz.png"
"""Where ``auvopt paper`` draws its figure unless told otherwise (current directory)."""


def _paper_figure(args: argparse.Namespace) -> str | None:
    """The figure to draw: the one asked for, else the default when matplotlib exists."""
    if args.no_figure:
        return None
    if args.figure is not None:
        return str(args.figure)
    try:
        require_matplotlib()
    except ImportError as exc:
        say("warning", f"{exc}; no figure drawn")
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


def add_paper(subparsers: Subparsers) -> None:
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
