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

