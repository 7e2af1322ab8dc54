"""The ``Examples`` sections of the public API's docstrings run, and print what they say.

Each docstring below is run with :mod:`doctest` in a fresh working directory (the
examples that write files write them to temporary folders). The outputs they show are
stable: rounded numbers, or ``...`` where a message goes on.
"""

from __future__ import annotations

import doctest
import importlib.util
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

import auvopt
from auvopt.output import export
from auvopt.verify import verify

EXAMPLES: dict[str, Callable[..., Any]] = {
    "auvopt.plan": auvopt.plan,
    "auvopt.check_path": auvopt.check_path,
    "auvopt.tradeoff": auvopt.tradeoff,
    "auvopt.load_vehicle": auvopt.load_vehicle,
    "auvopt.load_ocean": auvopt.load_ocean,
    "auvopt.output.export": export,
    "auvopt.verify.verify": verify,
}

# the optional packages an example needs (the netcdf and geo extras)
NEEDS = {
    "auvopt.load_ocean": ("xarray", "netCDF4", "cf_xarray", "pyproj"),
    "auvopt.output.export": ("pyproj",),
}


@pytest.mark.timeout(60)
@pytest.mark.parametrize("name", list(EXAMPLES))
def test_docstring_examples(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                            ) -> None:
    missing = [m for m in NEEDS.get(name, ()) if importlib.util.find_spec(m) is None]
    if missing:
        pytest.skip(f"needs {', '.join(missing)}")
    monkeypatch.chdir(tmp_path)
    tests = doctest.DocTestFinder(recurse=False).find(EXAMPLES[name], name, globs={})
    assert tests and tests[0].examples, f"{name} has no Examples section"
    report: list[str] = []
    runner = doctest.DocTestRunner(verbose=False)
    for test in tests:
        runner.run(test, out=report.append)
    assert runner.failures == 0, "".join(report)
