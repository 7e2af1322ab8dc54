"""Land in the plan view (docs/environment.md §4.1): filled where the floor is within
0.5 m of the surface, absent when there is none in view."""

from __future__ import annotations

import numpy as np
import pytest

import auvopt
from auvopt import Waypoint
from auvopt.environment import Environment, FlatSeabed, Seamount
from auvopt.output.views import plot_trajectory

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def leg() -> auvopt.Trajectory:
    remus = auvopt.load_vehicle("remus")
    return auvopt.plan(remus, [Waypoint(0.0, 0.0, 0.0, 5.0), Waypoint(300.0, 400.0, 60.0, 5.0)])


def _labels(fig: object) -> list[str]:
    ax = fig.axes[0]  # type: ignore[attr-defined]
    return [h.get_label() for h in ax.get_legend().legend_handles]


def test_land_is_filled_in_the_plan_view(leg: auvopt.Trajectory) -> None:
    env = Environment(seabed=Seamount(40.0, 60.0, 200.0, 60.0, 40.0), min_altitude=2.0)
    fig = plot_trajectory(leg, view="xy", environment=env)
    assert "land" in _labels(fig)
    filled = [c for c in fig.axes[0].collections if getattr(c, "get_paths", None)]
    assert filled
    verts = np.vstack([p.vertices for c in filled for p in c.get_paths() if len(p.vertices)])
    # the coast (floor 0.5 m) is 40 sqrt(ln(60/37.5)) = 27.4 m from the summit
    assert np.max(np.hypot(verts[:, 0] - 200.0, verts[:, 1] - 60.0)) < 27.4 + 5.0


def test_no_land_no_fill(leg: auvopt.Trajectory) -> None:
    fig = plot_trajectory(leg, view="xy", environment=Environment(seabed=FlatSeabed(30.0)))
    assert "land" not in _labels(fig)
