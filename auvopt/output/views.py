"""Plan view, depth profile and 3-D view of trajectories, with the environment drawn in.

:func:`plot_trajectory` draws one or more trajectories in the views that show something:
the plan view (x east, y north) when a path leaves its start-to-stop line sideways or an
environment has zones or a current; the x-z depth profile when the depth changes or a
seabed is given; both side by side when both hold. No axis spans less than
:data:`MIN_SPAN` metres and tick labels are plain numbers without an offset, so the
rounding of a straight path (micrometres) is not drawn as a dip. Depth (``z``, positive
down) points down in every view. matplotlib is imported only when drawing (Agg canvas,
no pyplot state); without it :class:`~auvopt.MissingDependency` with the install hint.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from auvopt.environment import Cylinder, Environment, Sphere
from auvopt.environment.environment import LAND_CLEARANCE
from auvopt.errors import InvalidInput
from auvopt.output.plot import figure_path, legend_label, new_figure, sample_path
from auvopt.trajectory import Trajectory

__all__ = ["MIN_SPAN", "VIEWS", "choose_views", "plot_trajectory"]

VIEWS = ("auto", "xy", "xz", "3d", "all")
"""Views of :func:`plot_trajectory`: ``all`` is plan view, depth profile and 3-D."""

MIN_SPAN = 1.0
"""Smallest axis span drawn [m]: flatter data is centred in it, not magnified."""

#: a path counts as leaving its chord (or changing depth) past this share of its length
_SHARE = 0.01
#: the flattest plan view box drawn (longer side to shorter side)
_FLATTEST = 3.0
#: current arrows per side of the plan view
_ARROWS = 11


def _lateral_offset(xyz: np.ndarray) -> float:
    """Largest horizontal distance [m] of a sampled path from its start-to-stop chord."""
    xy = xyz[:, :2] - xyz[0, :2]
    chord = xy[-1]
    length = float(np.hypot(*chord))
    if length == 0.0:
        return float(np.max(np.hypot(xy[:, 0], xy[:, 1])))
    return float(np.max(np.abs(xy[:, 0] * chord[1] - xy[:, 1] * chord[0]) / length))


def choose_views(trajectories: Sequence[Trajectory], environment: Environment | None = None
                 ) -> tuple[str, ...]:
    """The informative 2-D views: ``("xy",)``, ``("xz",)`` or ``("xy", "xz")``.

    Plan view when some path's horizontal distance from its start-to-stop chord exceeds
    ``max(MIN_SPAN, 1 % of the path's extent)`` or the environment has zones, a
    current or a constraint with an outline; depth profile when some path's depth span
    exceeds the same threshold or a seabed is given. Neither: the profile for a path
    deeper than it is long, else the plan view.
    """
    xyz = [sample_path(t) for t in trajectories]
    extent = max(float(np.ptp(p, axis=0).max()) for p in xyz)
    threshold = max(MIN_SPAN, _SHARE * extent)
    env = environment or Environment()
    plan = any(_lateral_offset(p) > threshold for p in xyz) or bool(env.zones) or (
        env.current is not None) or any(c.outline() for c in env.constraints)
    profile = any(float(np.ptp(p[:, 2])) > threshold for p in xyz) or env.seabed is not None
    if plan and profile:
        return ("xy", "xz")
    if plan or profile:
        return ("xy",) if plan else ("xz",)
    horizontal = max(float(np.ptp(p[:, :2], axis=0).max()) for p in xyz)
    return ("xz",) if max(float(np.ptp(p[:, 2])) for p in xyz) > horizontal else ("xy",)


def _limits(values: np.ndarray, pad: float = 0.05) -> tuple[float, float]:
    """Axis limits around ``values`` spanning at least :data:`MIN_SPAN`."""
    lo, hi = float(np.min(values)), float(np.max(values))
    half = max((hi - lo) * (0.5 + pad), MIN_SPAN / 2)
    mid = (lo + hi) / 2
    return mid - half, mid + half


def _widened(a: tuple[float, float], b: tuple[float, float]
             ) -> tuple[tuple[float, float], tuple[float, float]]:
    """Limits of an equal-aspect view no flatter than :data:`_FLATTEST` to 1: the smaller
    span widened about its centre."""
    def widen(lim: tuple[float, float], span: float) -> tuple[float, float]:
        mid, half = (lim[0] + lim[1]) / 2, max(lim[1] - lim[0], span) / 2
        return mid - half, mid + half

    least = max(a[1] - a[0], b[1] - b[0]) / _FLATTEST
    return widen(a, least), widen(b, least)


def _plain(ax: Any) -> None:
    """Plain tick labels: no offset, no scientific notation."""
    ax.ticklabel_format(useOffset=False, style="plain")
    ax.grid(True, alpha=0.3)


def _draw_zones_xy(ax: Any, env: Environment) -> None:
    from matplotlib.patches import Circle

    for z in env.zones:
        r = z.radius + z.margin
        ax.add_patch(Circle((z.x, z.y), r, color="C3", alpha=0.25, lw=0, label=None))
        ax.annotate(z.label, (z.x, z.y), ha="center", va="center", fontsize=7, color="C3")


def _draw_constraints_xy(ax: Any, env: Environment) -> None:
    """Every constraint's :meth:`~auvopt.constraints.Constraint.outline`, one colour and
    legend entry each."""
    for k, c in enumerate(env.constraints):
        for j, line in enumerate(c.outline()):
            xy = np.asarray(line, dtype=float).reshape(-1, 2)
            ax.plot(xy[:, 0], xy[:, 1], ls="--", lw=1.0, color=f"C{(k + 4) % 10}",
                    label=c.label if j == 0 else None)


def _draw_zones_xz(ax: Any, env: Environment, zlim: tuple[float, float]) -> None:
    from matplotlib.patches import Circle, Rectangle

    for z in env.zones:
        r = z.radius + z.margin
        if isinstance(z, Sphere):
            ax.add_patch(Circle((z.x, z.z), r, color="C3", alpha=0.25, lw=0))
        elif isinstance(z, Cylinder):
            top = zlim[0] if z.z_min is None else z.z_min - z.margin
            bottom = zlim[1] if z.z_max is None else z.z_max + z.margin
            ax.add_patch(Rectangle((z.x - r, top), 2 * r, bottom - top, color="C3",
                                   alpha=0.25, lw=0))


def _draw_current(ax: Any, env: Environment, trajectories: Sequence[Trajectory],
                  xlim: tuple[float, float], ylim: tuple[float, float]) -> None:
    """Current arrows on a grid at the first path's mean depth and start time."""
    if env.current is None:
        return
    gx, gy = np.meshgrid(np.linspace(*xlim, _ARROWS), np.linspace(*ylim, _ARROWS))
    depth = float(np.mean(sample_path(trajectories[0])[:, 2]))
    pts = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, depth)])
    try:
        vel = env.current.velocity(pts, trajectories[0].start_time)
    except InvalidInput:  # a gridded field that does not cover the plot box: no arrows
        return
    ax.quiver(gx.ravel(), gy.ravel(), vel[:, 0], vel[:, 1], color="0.45", alpha=0.7,
              angles="xy", width=0.003, label=f"current at z={depth:.3g} m")


def _seabed_profile(ax: Any, env: Environment, trajectories: Sequence[Trajectory],
                    zlim: tuple[float, float]) -> None:
    """The seabed under the first path, filled below, in the x-z view."""
    if env.seabed is None:
        return
    xyz = sample_path(trajectories[0])
    order = np.argsort(xyz[:, 0], kind="stable")
    floor = env.seabed.depth(xyz[order, :2])
    ax.fill_between(xyz[order, 0], floor, zlim[1], color="tan",
                    alpha=0.6, lw=0, label="seabed under the path")
    ax.plot(xyz[order, 0], floor, color="saddlebrown", lw=1)


#: nodes per side of the plan view's land sampling
LAND_SAMPLES = 200


def _land(env: Environment, xlim: tuple[float, float], ylim: tuple[float, float]
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The floor ``h - min_altitude`` [m] on a grid over the view, None when it is nowhere
    within :data:`~auvopt.environment.environment.LAND_CLEARANCE` of the surface there
    (or there is no seabed)."""
    if env.seabed is None:
        return None
    gx, gy = np.meshgrid(np.linspace(*xlim, LAND_SAMPLES), np.linspace(*ylim, LAND_SAMPLES))
    floor = np.asarray(env.floor(np.column_stack([gx.ravel(), gy.ravel()])),
                       dtype=float).reshape(gx.shape)
    return (gx, gy, floor) if np.any(floor < LAND_CLEARANCE) else None


def _draw_land_xy(ax: Any, env: Environment, xlim: tuple[float, float],
                  ylim: tuple[float, float]) -> None:
    """Land, where the floor ``h - min_altitude`` is shallower than ``LAND_CLEARANCE``
    (0.5 m: what the planner routes round, and the map exports draw), filled (a contour
    of the seabed sampled on the view)."""
    land = _land(env, xlim, ylim)
    if land is None:
        return
    gx, gy, floor = land
    ax.contourf(gx, gy, floor, levels=[float(np.min(floor)) - 1.0, LAND_CLEARANCE],
                colors=["tan"], alpha=0.8)
    ax.contour(gx, gy, floor, levels=[LAND_CLEARANCE], colors=["saddlebrown"], linewidths=0.8)
    ax.fill([], [], color="tan", alpha=0.8, label="land")


def _paths(ax: Any, trajectories: Sequence[Trajectory], i: int, j: int) -> None:
    for traj in trajectories:
        xyz = sample_path(traj)
        style = "--" if traj.planner == "baseline" else "-"
        ax.plot(xyz[:, i], xyz[:, j], style, lw=1.6, label=legend_label(traj))
    wp = np.array([[w.x, w.y, w.z] for w in trajectories[0].waypoints])
    ax.plot(wp[:, i], wp[:, j], "ko", ms=3.5, label="waypoints")


def _draw_xy(ax: Any, trajectories: Sequence[Trajectory], env: Environment) -> None:
    pts = np.vstack([sample_path(t)[:, :2] for t in trajectories]
                    + [np.asarray(o, dtype=float).reshape(-1, 2)
                       for c in env.constraints for o in c.outline()])
    xlim, ylim = _widened(_limits(pts[:, 0]), _limits(pts[:, 1]))
    _draw_land_xy(ax, env, xlim, ylim)
    _draw_zones_xy(ax, env)
    _draw_constraints_xy(ax, env)
    _draw_current(ax, env, trajectories, xlim, ylim)
    _paths(ax, trajectories, 0, 1)
    ax.set(xlim=xlim, ylim=ylim, xlabel="x (east) [m]", ylabel="y (north) [m]",
           title="plan view")
    ax.set_aspect("equal", adjustable="box")  # discs stay round
    _plain(ax)
    ax.legend(fontsize="small")


def _draw_xz(ax: Any, trajectories: Sequence[Trajectory], env: Environment) -> None:
    pts = np.vstack([sample_path(t) for t in trajectories])
    depths = pts[:, 2] if env.seabed is None else np.append(  # the seabed stays in view
        pts[:, 2], env.seabed.depth(sample_path(trajectories[0])[:, :2]))
    xlim, zlim = _limits(pts[:, 0]), _limits(depths)
    _seabed_profile(ax, env, trajectories, zlim)
    _draw_zones_xz(ax, env, zlim)
    _paths(ax, trajectories, 0, 2)
    ax.set(xlim=xlim, ylim=(max(zlim), min(zlim)), xlabel="x (east) [m]",
           ylabel="depth z [m]", title="depth profile")
    _plain(ax)
    ax.legend(fontsize="small")


def _draw_3d(ax: Any, trajectories: Sequence[Trajectory]) -> None:
    for traj in trajectories:
        xyz = sample_path(traj)
        ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], "--" if traj.planner == "baseline" else "-",
                label=legend_label(traj))
    pts = np.vstack([sample_path(t) for t in trajectories])
    zlim = _limits(pts[:, 2])
    ax.set(xlim=_limits(pts[:, 0]), ylim=_limits(pts[:, 1]), zlim=(max(zlim), min(zlim)),
           xlabel="x (east) [m]", ylabel="y (north) [m]", zlabel="depth z [m]",
           title="3-D view")
    ax.legend(fontsize="small")


def plot_trajectory(trajectories: Trajectory | Sequence[Trajectory],
                    path: str | os.PathLike[str] | None = None, *, view: str = "auto",
                    environment: Environment | None = None, title: str = "") -> Any:
    """Draw trajectories in plan view, depth profile and/or 3-D, with the environment.

    Paths are sampled densely with :meth:`~auvopt.Trajectory.positions` (plus the waypoint times);
    baselines are dashed; the first trajectory's waypoints are marked. With an
    ``environment``: zones (grown by their margins) as discs in the plan view and as
    their x-z sections in the profile; every constraint's outline (an operating area, an
    acoustic node's range) dashed in the plan view; land (where the floor ``h -
    min_altitude`` is within 0.5 m of the surface) filled in the plan view; the seabed depth under
    the first path,
    filled, in the profile; current arrows at the first path's mean depth and start time in the plan
    view.

    Parameters
    ----------
    trajectories : Trajectory or sequence of Trajectory
    path : str or os.PathLike, optional
        Output file (``.png``, ``.pdf``, ``.svg``); None: only return the figure.
    view : {"auto", "xy", "xz", "3d", "all"}
        ``auto``: :func:`choose_views`; ``all``: plan view, profile and 3-D.
    environment : Environment, optional
        What to draw around the paths.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MissingDependency
        If matplotlib is not installed.
    InvalidInput
        If there is no trajectory, ``view`` is unknown or the suffix is not a format.
    """
    trajs = [trajectories] if isinstance(trajectories, Trajectory) else list(trajectories)
    if not trajs:
        raise InvalidInput("plot_trajectory needs at least one trajectory")
    if view not in VIEWS:
        raise InvalidInput(f"unknown view {view!r}; known: {list(VIEWS)}")
    out = None if path is None else figure_path(path)
    env = environment or Environment()
    views = {"auto": choose_views(trajs, environment), "all": ("xy", "xz", "3d")}.get(
        view, (view,))
    fig = new_figure(len(views))
    for k, name in enumerate(views):
        if name == "3d":
            _draw_3d(fig.add_subplot(1, len(views), k + 1, projection="3d"), trajs)
        else:
            draw = _draw_xy if name == "xy" else _draw_xz
            draw(fig.add_subplot(1, len(views), k + 1), trajs, env)
    if title:
        fig.suptitle(title)
    if out is not None:
        fig.savefig(Path(out), dpi=150)
    return fig
