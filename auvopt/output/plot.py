"""Figures of planned trajectories (optional dependency: matplotlib).

matplotlib is imported inside the functions, never when this module is imported, and
the figures are drawn on an Agg canvas without touching pyplot's global state. Without
matplotlib every function raises :class:`~auvopt.MissingDependency` (an
:class:`ImportError`) with the install hint :data:`MISSING_MATPLOTLIB`.
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from auvopt.errors import InvalidInput, MissingDependency
from auvopt.trajectory import Trajectory

__all__ = [
    "FORMATS", "MISSING_MATPLOTLIB", "figure_path", "legend_label", "new_figure", "plot_xz",
    "require_matplotlib", "sample_path",
]

MISSING_MATPLOTLIB = "matplotlib is needed for plots: pip install 'auvopt[plot]'"
"""Message of the :class:`~auvopt.MissingDependency` raised when matplotlib is missing."""

FORMATS = (".png", ".pdf", ".svg")
"""File suffixes :func:`plot_xz` writes."""

_SAMPLES = 400
"""Sample times per trajectory (the waypoint times are added to them)."""


def require_matplotlib() -> None:
    """Fail early, before any planning, when matplotlib is missing.

    Raises
    ------
    MissingDependency
        With :data:`MISSING_MATPLOTLIB` as message.
    """
    try:
        found = importlib.util.find_spec("matplotlib") is not None
    except (ImportError, ValueError):
        found = False
    if not found:
        raise MissingDependency(MISSING_MATPLOTLIB)


def new_figure(ncols: int) -> Any:
    """A matplotlib Figure of ``ncols`` panels on an Agg canvas."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:
        raise MissingDependency(MISSING_MATPLOTLIB) from exc
    fig = Figure(figsize=(4.2 * ncols, 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def figure_path(path: str | os.PathLike[str]) -> Path:
    """The figure path, its suffix checked against :data:`FORMATS`.

    Raises
    ------
    InvalidInput
        If the suffix is not one of :data:`FORMATS`.
    """
    out = Path(path)
    if out.suffix.lower() not in FORMATS:
        raise InvalidInput(
            f"cannot tell the figure format of {str(out)!r}: use one of the suffixes {FORMATS}"
        )
    return out


def sample_path(traj: Trajectory, samples: int = _SAMPLES) -> np.ndarray:
    """Positions along a trajectory, dense and through every waypoint.

    Parameters
    ----------
    traj : Trajectory
    samples : int
        Evenly spaced sample times, to which the waypoint times are added.

    Returns
    -------
    ndarray, shape (m, 3)
        x, y, z [m] at ``m >= samples`` increasing times.
    """
    t = np.union1d(np.linspace(traj.start_time, traj.end_time, samples), traj.times)
    return traj.positions(t)


def legend_label(traj: Trajectory) -> str:
    """Legend text: planner, status when it matters, and energy."""
    if traj.planner == "baseline":
        what = "baseline"
    else:
        what = "optimised" if traj.status in ("optimal", "acceptable") else str(traj.status)
    return f"{what}: {traj.energy:.5g} J"


def _draw_panel(ax: Any, name: str, trajectories: Sequence[Trajectory]) -> None:
    """One vehicle's x-z paths (baselines dashed) with start and stop marked, depth down."""
    for traj in trajectories:
        xyz = sample_path(traj)
        style = "--" if traj.planner == "baseline" else "-"
        ax.plot(xyz[:, 0], xyz[:, 2], style, lw=1.6, label=legend_label(traj))
    first = trajectories[0].points
    ax.plot(first[[0, -1], 0], first[[0, -1], 2], "ko", ms=4, label="start / stop")
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    ax.set_title(name)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("depth z [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")


def plot_xz(trajectories: Mapping[str, Sequence[Trajectory]],
            path: str | os.PathLike[str]) -> Path:
    """Draw x-z paths, one panel per vehicle (like Figure 7 of Franchi et al., 2018).

    Each path is sampled densely with :meth:`~auvopt.Trajectory.positions` (plus its waypoint
    times, so corners are exact); the depth axis points down (``z`` positive down).

    Parameters
    ----------
    trajectories : mapping of str to sequence of Trajectory
        Panel title (vehicle name) to the trajectories drawn in it, typically
        ``[baseline, optimised]``.
    path : str or os.PathLike
        Output file; the format follows the suffix (``.png``, ``.pdf``, ``.svg``).

    Returns
    -------
    pathlib.Path
        Where the figure was saved.

    Raises
    ------
    MissingDependency
        If matplotlib is not installed.
    InvalidInput
        If there is nothing to draw or the suffix is not a known format.
    OSError
        If the file cannot be written.
    """
    out = figure_path(path)
    panels = {name: list(trajs) for name, trajs in trajectories.items()}
    if not panels or any(not trajs for trajs in panels.values()):
        raise InvalidInput("plot_xz needs at least one vehicle with at least one trajectory")
    fig = new_figure(len(panels))
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    for ax, (name, trajs) in zip(axes, panels.items(), strict=True):
        _draw_panel(ax, name, trajs)
    fig.savefig(out, dpi=150)
    return out
