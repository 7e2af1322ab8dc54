"""From an NLP solution vector to a :class:`~auvopt.Trajectory` (before verification)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from auvopt.nlp.guess_env import midpoint_current
from auvopt.nlp.instance import Instance
from auvopt.nlp.solvers import SolveResult
from auvopt.nlp.transcription import Transcription
from auvopt.trajectory import GridData, Status, Trajectory
from auvopt.vehicle import Vehicle
from auvopt.vehicle.power import yaw_energy
from auvopt.waypoint import Waypoint

__all__ = ["COLLAPSED", "kept_nodes", "to_trajectory"]

FloatArray = NDArray[np.float64]


#: an interval at most this long [s per s of the mission's time scale] belongs to a phase
#: the solver shrank to nothing: its duration sits at its lower bound (1e-9) and the node
#: times, within the constraint tolerance (1e-8), can even step back by about as much
COLLAPSED = 1e-7


def kept_nodes(h: FloatArray, scale: float, fixed: NDArray[np.bool_]
               ) -> tuple[NDArray[np.int64], NDArray[np.int64]] | None:
    """The nodes and intervals left when collapsed intervals are merged away.

    A run of intervals of duration ``h_j <= COLLAPSED * scale`` (nodes ``a..b``) is
    removed with its inner nodes and its end node ``b``, or its start node ``a`` where
    ``b`` is ``fixed`` (a waypoint's position), so that it merges into the neighbouring
    interval; the interval that then joins two kept nodes takes the controls of the
    longest one between them. Only a grid with a step that does not increase is changed
    (tiny positive intervals are chords like any other). Returns ``(nodes, intervals)``,
    or None when a step is more negative than a collapsed one.
    """
    if np.all(h > 0.0):
        return np.arange(len(h) + 1), np.arange(len(h))
    eps = COLLAPSED * scale
    if np.any(h < -eps):
        return None
    keep = np.ones(len(h) + 1, dtype=bool)
    edges = np.diff(np.concatenate([[0], (h <= eps).astype(np.int8), [0]]))
    for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        keep[a + 1:b] = False
        if not fixed[b]:
            keep[b] = False
        elif not fixed[a]:
            keep[a] = False
    nodes = np.flatnonzero(keep)
    intervals = np.array([a + int(np.argmax(h[a:b])) for a, b in zip(nodes[:-1], nodes[1:])],
                         dtype=np.int64)
    return nodes, intervals


def to_trajectory(tr: Transcription, inst: Instance, vehicle: Vehicle, res: SolveResult,
                  status: Status) -> Trajectory | None:
    """Unscale the solution, clip rounding-level bound violations, merge away the
    intervals of phases shrunk to nothing (:func:`kept_nodes`) and build the result; None
    when the node times still do not increase.

    Energy is recomputed from the chords, ``sum_k h_k P(v_k) + E_yaw + P_hotel T``
    with the kind's numpy power law (:meth:`~auvopt.nlp.models.KindModel.chord_power`),
    ``v_k`` the chord's velocity through the water (ground velocity minus the current at
    its midpoint) and ``E_yaw`` the yaw power of the flown attitude knots
    (:func:`~auvopt.vehicle.power.yaw_energy`; at most the NLP's own
    ``sum_k h_k k_yaw |r_k|^3``, ``docs/models.md`` §4.1). The grid's node attitudes are
    the flown ones (the knots at the node times), not the NLP's auxiliary node values.
    Each interval is labelled by its ground velocity and yaw rate
    (:meth:`~auvopt.nlp.models.KindModel.labels`).
    """
    s, m, lay = tr.structure, tr.structure.model, tr.layout
    w = np.clip(res.w, inst.bounds.lbx, inst.bounds.ubx)
    X, U = w[tr.node_index], w[tr.control_index]
    L, T = inst.length_scale, inst.time_scale
    times = inst.t0 + X[:, lay.state("t")] * T
    ix = tr.node_index[:, 0]
    kept = kept_nodes(np.diff(times), T, inst.bounds.lbx[ix] == inst.bounds.ubx[ix])
    if kept is None:
        return None
    nodes, intervals = kept
    X, U, times = X[nodes], U[intervals], times[nodes]
    pos = X[:, :3] * L + inst.origin
    att = X[:, lay.attitude]
    h = np.diff(times)
    if not np.all(h > 0):
        return None
    ground = np.diff(pos, axis=0) / h[:, None]
    vel = ground - midpoint_current(s.extras.environment, pos, times)
    rates = np.diff(att[:, 0]) / h
    controls = U[:, lay.model_controls] * 1.0
    knots = m.attitude_knots(times, att, controls)
    energy = (float(np.dot(m.chord_power(vehicle, vel), h)) + yaw_energy(vehicle, knots.tolist())
              + vehicle.hotel_power * float(times[-1] - times[0]))
    grid = GridData(
        times=times,
        states=np.column_stack([pos, _flown_node_attitude(m.n_att, times, knots)]),
        controls=controls,
        state_names=("x", "y", "z", *m.attitude_names),
        control_names=m.control_names,
        phase_of_interval=s.phase_of_interval[intervals],
    )
    return Trajectory(
        waypoints=[Waypoint(float(t), *map(float, p)) for t, p in zip(times, pos)],
        actions=[*m.labels(ground, rates), "stop"],
        energy=float(energy),
        status=status,
        vehicle=vehicle.name,
        planner="nlp",
        attitude_knots=knots,
        message=f"{res.solver}: {res.return_status} after {res.iterations} iterations",
        grid=grid,
        solver=res.stats(),
    )


def _flown_node_attitude(n_att: int, times: FloatArray, knots: FloatArray) -> FloatArray:
    """The flown attitude (n_att columns: yaw, then pitch) at each node time: the first
    knot at that time (a glider's pitch jumps there: the interval that ends at the node
    keeps its angle, except at the start)."""
    idx = np.searchsorted(knots[:, 0], times, side="left")
    out: FloatArray = knots[idx][:, 1:1 + n_att]
    return out
