"""The seabed as a constraint (docs/constraints.md §7): ``SeabedClearance`` and
``Environment.clearances``, the one list of clearance rows the planner adds."""

from __future__ import annotations

import pickle

import casadi as ca
import numpy as np
import pytest

import auvopt
from auvopt import Environment, FlatSeabed, Seamount, Waypoint
from auvopt.environment import GriddedSeabed, SeabedClearance
from auvopt.errors import InvalidInput
from auvopt.nlp.extras import Extras, extra_path
from auvopt.nlp.models import model_for
from auvopt.verify import verify

MOUNT = Seamount(depth=60.0, height=40.0, x0=50.0, y0=-20.0, radius=30.0)


def _points(n: int = 200) -> np.ndarray:
    rng = np.random.default_rng(3)
    return rng.uniform([-50.0, -100.0, 0.0], [150.0, 60.0, 70.0], size=(n, 3))


def _symbolic_values(con: SeabedClearance, pts: np.ndarray) -> tuple[np.ndarray, ...]:
    p, t = ca.SX.sym("p", 3), ca.SX.sym("t")
    expr, lower, upper = con.rows(p, t)
    f = ca.Function("f", [p, t], [con.symbolic(p, t), expr])
    vals = np.array([[float(v) for v in f(q, 0.0)] for q in pts])
    return vals[:, 0], vals[:, 1], np.array([lower, upper])


@pytest.mark.parametrize("bed", [MOUNT, FlatSeabed(45.0), GriddedSeabed(
    np.linspace(-60, 160, 12), np.linspace(-110, 70, 10),
    30.0 + np.add.outer(np.linspace(0, 20, 12), np.linspace(0, 15, 10)))])
def test_symbolic_rows_and_clearance_agree(bed: auvopt.Seabed) -> None:
    """``symbolic`` and ``clearance`` are the same value ``h - min_altitude - z`` (to
    1e-9 m), and ``rows`` is the same inequality with the other sign."""
    con = SeabedClearance(bed, 4.0)
    pts = _points()
    exact = np.asarray(con.clearance(pts, np.zeros(len(pts))))
    assert exact == pytest.approx(bed.depth(pts[:, :2]) - 4.0 - pts[:, 2], abs=1e-12)
    sym, row, bounds = _symbolic_values(con, pts)
    assert sym == pytest.approx(exact, abs=1e-9)
    assert row == pytest.approx(-exact, abs=1e-9)
    assert bounds[0] == -np.inf and bounds[1] == 0.0


def test_environment_lists_its_clearances_in_row_order() -> None:
    zone = auvopt.Cylinder(10.0, 0.0, radius=3.0)
    lane = auvopt.OperatingArea([(-5, -5), (50, -5), (50, 5), (-5, 5)])
    env = Environment(seabed=MOUNT, min_altitude=2.0, zones=(zone,), constraints=(lane,))
    first, *rest = env.clearances
    assert first == SeabedClearance(MOUNT, 2.0)
    assert rest == [zone, lane]
    assert Environment(zones=(zone,)).clearances == (zone,)
    assert Environment(current=auvopt.UniformCurrent(0.1, 0.0)).clearances == ()
    assert Environment().is_calm and not Environment(seabed=MOUNT).is_calm


def test_the_nlp_has_one_row_per_clearance_and_sample() -> None:
    """The extras' rows at every chord sample: one per entry of ``clearances``."""
    remus = auvopt.load_vehicle("remus")
    model = model_for(remus)
    zone = auvopt.Cylinder(10.0, 0.0, radius=3.0)
    for env, per_sample in ((Environment(seabed=MOUNT), 1),
                            (Environment(seabed=MOUNT, zones=(zone,)), 2),
                            (Environment(zones=(zone,)), 1)):
        ex = Extras(env, samples=4)
        sym = ca.SX.sym
        g, lo, hi = extra_path(ex, model, sym("u", model.n_u), sym("ux", 0), sym("xs", 0),
                               sym("h"), sym("p", 3), sym("t"), sym("g", 3),
                               lambda q, t: ca.SX.zeros(3))
        assert len(lo) == len(hi) == per_sample * len(ex.fractions)
        assert sum(int(e.numel()) for e in g) == len(lo)


def test_a_seabed_clearance_given_as_a_constraint_is_checked_by_name() -> None:
    """Passed in ``constraints=[...]`` it is a constraint like any other: the verifier
    names a plan that dives through the floor ``seabed``."""
    remus = auvopt.load_vehicle("remus")
    mission = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(200.0, 200.0, 0.0, 10.0)]
    traj = auvopt.plan(remus, mission)
    shallow = SeabedClearance(FlatSeabed(12.0), min_altitude=5.0)  # floor 7 m, path 10 m
    report = verify(remus, traj, mission, constraints=[shallow])
    assert not report.passed
    assert {v.name for v in report.violations} == {"seabed"}
    deep = SeabedClearance(FlatSeabed(40.0), min_altitude=5.0)
    assert verify(remus, traj, mission, constraints=[deep]).passed


def test_bad_arguments_and_keys() -> None:
    with pytest.raises(InvalidInput, match=r"SeabedClearance\.seabed"):
        SeabedClearance("deep")  # type: ignore[arg-type]
    with pytest.raises(InvalidInput, match="min_altitude"):
        SeabedClearance(MOUNT, -1.0)
    a = SeabedClearance(MOUNT, 2.0)
    assert a == SeabedClearance(MOUNT, 2.0) and a != SeabedClearance(MOUNT, 3.0)
    assert hash(a) == hash(pickle.loads(pickle.dumps(a)))
