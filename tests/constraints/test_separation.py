"""Separation (docs/constraints.md §3.4): keep at least D from a node."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import auvopt
from auvopt import Separation, Waypoint
from auvopt.errors import InvalidInput
from auvopt.verify import verify


def _values(con: Separation, pts: np.ndarray, t: np.ndarray) -> np.ndarray:
    p, s = ca.SX.sym("p", 3), ca.SX.sym("t")
    f = ca.Function("g", [p, s], [con.symbolic(p, s)])
    return np.array([float(f(q, ti)) for q, ti in zip(pts, t)])


@pytest.mark.parametrize("node", [(10.0, -5.0, 8.0), lambda t: (0.1 * t, 0.0 * t, 5.0 + 0.0 * t)])
def test_symbolic_and_clearance_agree_in_sign(node: object) -> None:
    """``g = r^2/D^2 - 1`` and ``c = r - D`` have the same sign (and the exact value
    ``c``), for a fixed and a moving node, with a window."""
    con = Separation(node, 12.0, during=(20.0, 80.0))
    rng = np.random.default_rng(1)
    pts = rng.uniform([-30, -30, 0], [50, 30, 20], size=(300, 3))
    t = rng.uniform(0.0, 100.0, 300)
    c = np.asarray(con.clearance(pts, t))
    g = _values(con, pts, t)
    inside = (t >= 20.0) & (t <= 80.0)
    assert np.all(np.isinf(c[~inside])) and np.all(g[~inside] == 1.0)
    r = np.linalg.norm(pts - con.node_position(t), axis=1)
    assert c[inside] == pytest.approx(r[inside] - 12.0, abs=1e-12)
    assert np.all(np.sign(g[inside]) == np.sign(c[inside]))


def test_repair_pushes_nodes_out() -> None:
    con = Separation((0.0, 0.0, 10.0), 5.0)
    pts = np.array([[1.0, 0.0, 10.0], [0.0, 0.0, 10.0], [20.0, 0.0, 10.0]])
    out, active = con.repair(pts, np.zeros(3))
    assert active.all()
    d = np.linalg.norm(out - [0.0, 0.0, 10.0], axis=1)
    assert d[:2] == pytest.approx([5.5, 5.5]) and out[2] == pytest.approx(pts[2])


def test_a_plan_keeps_clear_of_a_moving_vehicle() -> None:
    """A Remus crosses the track of another one's plan at the instant it passes; with
    a 15 m separation from that plan it goes round, verified; the verifier names a plan
    without it."""
    remus = auvopt.load_vehicle("remus")
    other = auvopt.plan(remus, [Waypoint(0.0, 100, -100, 10), Waypoint(300.0, 100, 100, 10)])
    mission = [Waypoint(0.0, 0, 0, 10), Waypoint(300.0, 200, 0, 10)]
    keep = Separation(other, 15.0, name="other remus")
    traj = auvopt.plan(remus, mission, constraints=[keep])
    t = np.linspace(0.0, 300.0, 3001)
    assert np.linalg.norm(traj.positions(t) - other.positions(t), axis=1).min() >= 15.0 - 1e-4
    report = verify(remus, auvopt.plan(remus, mission), mission, constraints=[keep])
    assert {v.name for v in report.violations} == {"other remus"}


def test_bad_arguments() -> None:
    with pytest.raises(InvalidInput, match="min_distance must be > 0"):
        Separation((0, 0, 0), 0.0)
    with pytest.raises(InvalidInput, match="node must be"):
        Separation((0, 0), 1.0)
    # a fixed node keys the built NLP by content; another distance is another NLP
    assert Separation((0, 0, 1), 2.0).key == Separation((0, 0, 1), 2.0).key
    assert Separation((0, 0, 1), 2.0).key != Separation((0, 0, 1), 3.0).key
