"""Helpers shared by the benchmark scripts: a text table, the source revision and JSON
conversion (benchmarks run as scripts from a checkout, so this is imported by path)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np


def table(headers: list[str], rows: list[list[Any]]) -> str:
    """Left-aligned columns under a header line and a dashed separator."""
    cells = [[str(c) for c in row] for row in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) if cells else len(h)
              for i, h in enumerate(headers)]
    line = "  ".join(h.ljust(w) for h, w in zip(headers, widths))
    sep = "  ".join("-" * w for w in widths)
    body = ["  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in cells]
    return "\n".join([line, sep, *body])


def git_revision() -> str:
    """``git describe``-like revision of the source tree ('' outside a checkout)."""
    import subprocess

    root = Path(__file__).resolve().parent.parent
    try:
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "auvopt"],
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""
    return rev + ("+uncommitted changes in auvopt/" if dirty else "")


def jsonable(o: Any) -> Any:
    """Plain JSON: NaN/inf become null, tuples lists, unknown objects strings."""
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {str(k): jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [jsonable(v) for v in o]
    if isinstance(o, (str, int, bool)) or o is None:
        return o
    if isinstance(o, np.generic):
        return jsonable(o.item())
    return str(o)
