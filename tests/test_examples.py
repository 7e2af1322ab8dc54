"""Every script of the gallery (``examples/*.py``) runs, so CI exercises them even
without the documentation build (which runs them too, for their figures).

Each script runs with :mod:`runpy` as ``__main__`` in a fresh working directory, with
matplotlib's non-interactive Agg backend (``plt.show()`` then draws nothing), and must
leave a figure: a pyplot one or a matplotlib ``Figure`` in its globals (the gallery's
images).
"""

from __future__ import annotations

import importlib.util
import runpy
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "examples").glob("*.py"))

# the optional packages a script needs beyond matplotlib (the netcdf and geo extras)
NEEDS = {"plot_04_ocean_qgc.py": ("xarray", "netCDF4", "cf_xarray", "pyproj")}


def test_there_are_examples() -> None:
    assert len(SCRIPTS) >= 7, [s.name for s in SCRIPTS]
    assert (ROOT / "examples" / "README.txt").is_file()


@pytest.mark.timeout(120)
@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_example_runs(script: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("matplotlib")
    missing = [m for m in NEEDS.get(script.name, ()) if importlib.util.find_spec(m) is None]
    if missing:
        pytest.skip(f"needs {', '.join(missing)}")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    try:
        namespace = runpy.run_path(str(script), run_name="__main__")
        drawn = plt.get_fignums() or [v for v in namespace.values() if isinstance(v, Figure)]
    finally:
        plt.close("all")
    assert drawn, f"{script.name} draws no figure"
