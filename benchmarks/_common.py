"""Shared by the benchmark scripts: the record of one timed ``plan()`` call and statistics
over such records, text tables, CSV/JSON writers and the machine's metadata.

The scripts run from a checkout (``python benchmarks/<script>.py``) and import this module
by path; importing it also makes a source checkout's ``auvopt`` importable when none is
installed.
"""

from __future__ import annotations

import csv
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
import warnings
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

# The scripts measure CasADi's virtual machine unless asked otherwise (compiled.py sets its
# own modes): a background compiler would share the cores with the timed solves
os.environ.setdefault("AUVOPT_COMPILE", "off")

try:
    import auvopt
except ImportError:  # running from a source checkout without installing
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    import auvopt

import casadi as ca

#: the planner statuses of a verified NLP result
VERIFIED = ("optimal", "acceptable")
RESULTS = Path(__file__).resolve().parent / "results"
CASADI_VERSION = str(getattr(ca, "__version__", "?"))
SHARED_NOTE = "shared machine; absolute times are noisy, ratios are side by side"

T = TypeVar("T")


# ---------------------------------------------------------------- records
@dataclass
class Sample:
    """One timed ``Planner.plan`` call."""

    solve_s: float       # Trajectory.solver.solve_seconds: the solver call alone
    iterations: int
    return_status: str   # the solver's own status, shortened
    status: str          # the planner's status (optimal, acceptable, baseline_fallback, ...)
    energy: float
    wall_s: float        # wall time of the whole plan() call
    cpu_s: float         # process CPU time of the same call: wall/cpu >> 1 means contention


class Samples:
    """Statistics over a record's ``samples`` (mixed into the scripts' record dataclasses)."""

    samples: list[Sample]

    def med(self, attr: str) -> float:
        """Median of a sample attribute (NaN without samples)."""
        vals = [getattr(s, attr) for s in self.samples]
        return statistics.median(vals) if vals else math.nan

    def least(self, attr: str) -> float:
        """Smallest value of a sample attribute (NaN without samples)."""
        return min((getattr(s, attr) for s in self.samples), default=math.nan)

    @property
    def verified(self) -> int:
        """How many samples the planner verified."""
        return sum(s.status in VERIFIED for s in self.samples)

    @property
    def all_verified(self) -> bool:
        return bool(self.samples) and self.verified == len(self.samples)

    def common(self, attr: str) -> str:
        """The most frequent value of a sample attribute ('' without samples)."""
        c = Counter(str(getattr(s, attr)) for s in self.samples)
        return c.most_common(1)[0][0] if c else ""

    def contention(self) -> float:
        """Median wall/CPU time of the calls (about 1 on an idle core)."""
        vals = [s.wall_s / s.cpu_s for s in self.samples if s.cpu_s > 0]
        return statistics.median(vals) if vals else math.nan


def first_line(status: str, width: int = 40) -> str:
    """The first line of a solver status, at most ``width`` characters."""
    return status.splitlines()[0][:width] if status else status


def plan_sample(planner: auvopt.Planner, vehicle: auvopt.Vehicle,
                waypoints: Sequence[auvopt.Waypoint],
                environment: auvopt.Environment | None = None, *, objective: str = "energy",
                short: Callable[[str], str] = first_line, **options: Any
                ) -> tuple[Sample, auvopt.Trajectory]:
    """One timed ``planner.plan(...)``: the solver's time and iterations from
    ``Trajectory.solver`` (a fallback's :class:`PlanWarning` is silenced: the status says
    it). ``short`` shortens the solver's status."""
    t, c = time.perf_counter(), time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", auvopt.PlanWarning)
        traj = planner.plan(vehicle, list(waypoints), objective, environment, **options)
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    st = traj.solver
    return Sample(st.solve_seconds if st else math.nan, st.iterations if st else 0,
                  short(st.return_status) if st else "none", traj.status.value, traj.energy,
                  wall, cpu), traj


def rotated(items: Sequence[T], r: int) -> list[T]:
    """``items`` rotated by ``r``: the order of the variants in round ``r`` (so that each
    goes first in turn and the machine's noise hits them alike)."""
    k = r % max(1, len(items))
    return [*items[k:], *items[:k]]


def per_round(num: Sequence[Sample], den: Sequence[Sample], attr: str = "solve_s",
              *, floor: float | None = None) -> list[float]:
    """Ratios ``num[i].attr / den[i].attr`` of the samples taken in the same round, the
    denominator at least ``floor`` if given (1 for iteration counts)."""
    out = []
    for a, b in zip(num, den):
        d = getattr(b, attr)
        out.append(getattr(a, attr) / (d if floor is None else max(floor, d)))
    return out


# ---------------------------------------------------------------- text
def fmt_ms(seconds: float) -> str:
    """Seconds as milliseconds with one decimal ('-' when not finite)."""
    return "-" if not math.isfinite(seconds) else f"{seconds * 1e3:.1f}"


def cell(v: Any) -> str:
    """A table cell: floats to 4 significant digits (no exponent from 1e4 on)."""
    if isinstance(v, float):
        return f"{v:.4g}" if abs(v) < 1e4 else f"{v:.0f}"
    return str(v)


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]], *, right: bool = False
          ) -> str:
    """Columns under a header line and a dashed separator, left- (or right-) aligned."""
    cells = [[cell(c) for c in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) if cells else len(h)
              for i, h in enumerate(headers)]

    def line(values: Sequence[str]) -> str:
        return "  ".join(v.rjust(w) if right else v.ljust(w) for v, w in zip(values, widths))

    return "\n".join([line(headers), "  ".join("-" * w for w in widths), *map(line, cells)])


def dict_table(rows: Sequence[Mapping[str, Any]], columns: Sequence[str], *,
               right: bool = True) -> str:
    """:func:`table` of the ``columns`` of dict rows (right-aligned by default)."""
    return table(columns, [[r[c] for c in columns] for r in rows], right=right)


class Text:
    """Lines of a report, printed and saved alike: ``say(line)``, then ``str(text)``."""

    def __init__(self) -> None:
        self.lines: list[str] = []

    def __call__(self, line: str = "") -> None:
        self.lines.append(line)

    def __str__(self) -> str:
        return "".join(f"{s}\n" for s in self.lines)


# ---------------------------------------------------------------- files
def jsonable(o: Any) -> Any:
    """Plain JSON: NaN/inf become null, tuples and arrays lists, unknown objects strings."""
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {str(k): jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [jsonable(v) for v in o]
    if isinstance(o, (str, int, bool)) or o is None:
        return o
    if isinstance(o, np.ndarray):
        return jsonable(o.tolist())
    if isinstance(o, np.generic):
        return jsonable(o.item())
    return str(o)


def write_json(path: Path, doc: Mapping[str, Any]) -> None:
    """``doc`` as plain JSON (see :func:`jsonable`), creating the folder."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        json.dump(jsonable(doc), fh, indent=1)


def write_csv(path: Path, rows: Sequence[Mapping[str, Any]],
              fields: Sequence[str] | None = None) -> None:
    """One CSV row per dict (columns ``fields``, default the first row's keys)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        wr = csv.DictWriter(fh, fieldnames=list(fields if fields is not None else
                                                rows[0] if rows else []))
        wr.writeheader()
        wr.writerows(rows)


# ---------------------------------------------------------------- the machine
def git_revision() -> str:
    """Short commit of the source tree, marked when ``auvopt/`` has uncommitted changes
    ('' outside a checkout)."""
    root = Path(__file__).resolve().parent.parent
    try:
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "auvopt"],
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""
    return rev + ("+uncommitted changes in auvopt/" if dirty else "")


def loadavg() -> list[float]:
    """The 1, 5 and 15-minute load averages (NaN where unavailable)."""
    try:
        return [float(x) for x in os.getloadavg()]
    except OSError:
        return [math.nan] * 3


def load1() -> float:
    """The 1-minute load average (the machine is shared: context for the timings)."""
    return loadavg()[0]


def machine(load_start: Sequence[float], revision: str) -> dict[str, Any]:
    """What the run ran on, with the load average at its start and now (its end)."""
    return {"cpus": os.cpu_count(), "platform": platform.platform(),
            "python": platform.python_version(), "casadi": CASADI_VERSION,
            "numpy": np.__version__, "auvopt_revision": revision,
            "loadavg_start": list(load_start), "loadavg_end": loadavg(), "note": SHARED_NOTE}


def machine_line(meta: Mapping[str, Any], extra: Sequence[str] = ()) -> str:
    """The ``machine: ...`` line of a report from :func:`machine`'s dict: platform, CPUs,
    load at start and end, Python, CasADi, ``extra`` versions (e.g. ``"osqp"``), NumPy and
    the revision."""
    versions = "".join(f"{name} {meta[name]}, " for name in extra)
    return (f"machine: {meta['platform']}, {meta['cpus']} CPUs, load {meta['loadavg_start']}"
            f" -> {meta['loadavg_end']}; python {meta['python']}, casadi {meta['casadi']}, "
            f"{versions}numpy {meta['numpy']}; revision {meta['auvopt_revision']}")


def args_dict(args: Any) -> dict[str, Any]:
    """An ``argparse.Namespace`` as JSON-ready values (paths as strings)."""
    return {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}
