"""From the NLP's solution to a trajectory (:mod:`auvopt.nlp.result`): phases the solver
shrank to nothing are merged away instead of failing the solve."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import auvopt
from auvopt import Waypoint
from auvopt.nlp.result import COLLAPSED, kept_nodes
from auvopt.verify import verify

TINY = 0.1 * COLLAPSED  # a collapsed interval of a mission of time scale 1 s
#: a seeded random SeaGlider mission (``benchmarks/sqp_osqp.py``, seed 0)
TRANSIT = [Waypoint(0.0, 0.0, 0.0, 679.5026482671765),
           Waypoint(18688.709459305228, 1368.3949185700696, -808.1730068503398,
                    187.6063162035155),
           Waypoint(21495.81985308906, 1163.140346775388, -1101.0005188294554,
                    748.994830918356)]


def test_an_inner_collapsed_run_merges_into_the_next_interval() -> None:
    h = np.array([1.0, TINY, -TINY, 2.0])
    fixed = np.array([True, False, False, False, True])
    kept = kept_nodes(h, 1.0, fixed)
    assert kept is not None
    nodes, intervals = kept
    assert nodes.tolist() == [0, 1, 4]
    assert intervals.tolist() == [0, 3]  # the merged interval flies interval 3's controls


def test_a_collapsed_run_before_a_fixed_node_merges_into_the_previous_interval() -> None:
    h = np.array([1.0, 2.0, TINY, -TINY])
    fixed = np.array([True, False, False, False, True])
    kept = kept_nodes(h, 1.0, fixed)
    assert kept is not None
    nodes, intervals = kept
    assert nodes.tolist() == [0, 1, 4]  # the waypoint's node stays
    assert intervals.tolist() == [0, 1]


def test_increasing_times_keep_every_node_and_a_real_step_back_is_refused() -> None:
    fixed = np.array([True, False, False, True])
    for h in (np.array([1.0, 2.0, 3.0]), np.array([1.0, TINY, 3.0])):  # tiny but positive
        kept = kept_nodes(h, 1.0, fixed)
        assert kept is not None
        assert kept[0].tolist() == [0, 1, 2, 3] and kept[1].tolist() == [0, 1, 2]
    assert kept_nodes(np.array([1.0, -10 * COLLAPSED, 1.0]), 1.0, fixed) is None


@pytest.mark.timeout(120)
def test_a_glider_transit_whose_last_phase_collapses_is_planned() -> None:
    """:data:`TRANSIT`: the saw-tooth NLP shrinks the last phase of the second leg to
    nothing. It used to fail with 'non-increasing node times' and fall back to the
    rule-based plan (587.784 J); now it is the verified optimum, 570.576 J."""
    glider = auvopt.load_vehicle("seaglider")
    mission = TRANSIT
    with warnings.catch_warnings():
        warnings.simplefilter("error", auvopt.PlanWarning)  # no fallback
        traj = auvopt.plan(glider, mission)
    assert str(traj.status) == "optimal"
    assert verify(glider, traj, mission).passed
    assert traj.energy == pytest.approx(570.576, rel=1e-4)
    assert traj.energy < 587.784



def test_a_collapsed_phase_never_runs_backwards_in_time() -> None:
    """A SeaGlider's three legs in a gridded double gyre, weighted objective: the solver
    shrinks a dive to nothing at the buoyancy limit. With interval lengths allowed down to
    1e-9 time scales, IPOPT's bound relaxation let that phase last -7e-6 s; merged into
    its neighbour, the chord broke ``max_buoyancy`` by 2.4e-6 (relative), every try was
    refused and ``plan`` raised ``SolverError``. From ``H_MIN`` it is planned."""
    gyre = auvopt.DoubleGyre(A=0.02, eps=0.0, omega=0.0, Lx=400.0, Ly=200.0)
    x, y, z = np.linspace(-250, 250, 21), np.linspace(-250, 250, 21), np.array([0.0, 100.0])
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    uv = gyre.velocity(np.column_stack([X.ravel(), Y.ravel(), Z.ravel()]), np.zeros(X.size))
    env = auvopt.Environment(current=auvopt.GriddedCurrent(
        x, y, z, uv[:, 0].reshape(X.shape), uv[:, 1].reshape(X.shape)))
    wps = [Waypoint(0.0, -142.84, 6.8, 57.89), Waypoint(1017.23, 39.97, -109.18, 27.33),
           Waypoint(1283.84, -19.71, -85.26, 46.01), Waypoint(1424.3, -43.54, -76.17, 29.44)]
    glider = auvopt.load_vehicle("seaglider")
    traj = auvopt.plan(glider, wps, "weighted", environment=env, time_price=1.0,
                       max_wall_time=60.0)
    assert str(traj.status) in ("optimal", "acceptable")
    asked = [*wps[:-1], wps[-1].at(None)]
    assert verify(glider, traj, asked, environment=env,
                  allowed_pitch_jumps=traj.lumped_pitch_resets).passed
    assert np.all(np.diff(traj.times) > 0.0)


def test_the_least_interval_outlasts_the_solvers_bound_relaxation() -> None:
    """IPOPT's default ``bound_relax_factor`` is 1e-8 of ``max(1, |bound|)``."""
    from auvopt.nlp.instance import H_MIN

    assert H_MIN - 1e-8 * max(1.0, H_MIN) > 0.0
