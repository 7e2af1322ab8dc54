"""One mission on a built NLP: parameters, bounds and the baseline initial guess.

Mission data enter only through the parameter vector and the variable/constraint
bounds, so one built NLP serves every mission of the same structure.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from auvopt.nlp.extras import YAW_SMOOTHING
from auvopt.nlp.guess import BaselinePlan, Phase
from auvopt.nlp.guess_env import (
    STRAIGHT,
    Guess,
    clear_path,
    crab_yaw,
    follow_path_yaw,
    midpoint_current,
)
from auvopt.nlp.options import Objective
from auvopt.nlp.solvers import Bounds
from auvopt.nlp.transcription import Transcription
from auvopt.vehicle import Vehicle
from auvopt.waypoint import Waypoint

__all__ = ["Instance", "make_instance"]

FloatArray = NDArray[np.float64]
INF = math.inf
#: how far [rad] the NLP's yaw may stray from the guess's at any node: a turn either
#: way, never an extra full turn (``docs/models.md`` §5.4)
WINDING = 1.5 * math.pi


@dataclass(frozen=True)
class Instance:
    """Numbers of one solve: ``p``, bounds, the initial guess and the scaling used."""

    p: FloatArray
    bounds: Bounds
    w0: FloatArray
    origin: FloatArray      # (x0, y0, 0): positions are relative to it
    t0: float
    length_scale: float
    time_scale: float
    node_times_guess: FloatArray
    objective: Objective
    objective_scale: float


def _node_times(phases: Sequence[Phase], counts: Sequence[int], plan: BaselinePlan) -> tuple[
        FloatArray, FloatArray]:
    """Node times in mission time and the matching baseline times (linear per leg)."""
    tm, tb = [plan.targets[0]], [plan.times[0]]
    for ph, n in zip(phases, counts):
        b0, b1 = plan.times[ph.leg], plan.times[ph.leg + 1]
        m0, m1 = plan.targets[ph.leg], plan.targets[ph.leg + 1]
        base = np.linspace(ph.start, ph.end, n + 1)[1:]
        tb += list(base)
        tm += list(m0 + (base - b0) * (m1 - m0) / (b1 - b0))
    return np.asarray(tm), np.asarray(tb)


def _objective_weights(objective: Objective, time_price: float, e_ref: float,
                       t_ref: float) -> tuple[float, float, float]:
    """``(w_E, w_T, scale)``: the objective is ``(w_E E + w_T t_N) / scale``."""
    if objective is Objective.ENERGY:
        return 1.0, 0.0, e_ref
    if objective is Objective.TIME:
        return 1e-6 * t_ref / e_ref, 1.0, t_ref  # energy only breaks ties
    return 1.0, time_price, e_ref + time_price * t_ref


def _guess_path(tr: Transcription, plan: BaselinePlan, phases: Sequence[Phase],
                tb: FloatArray, origin: FloatArray, L: float, guess: Guess
                ) -> tuple[FloatArray, FloatArray]:
    """Guess positions (relative to ``origin``) and attitude at the nodes: the baseline's,
    moved clear of the seabed and zones (:mod:`auvopt.nlp.guess_env`)."""
    s, m = tr.structure, tr.structure.model
    base = plan.trajectory
    pos = base.positions(tb)
    att = base.attitude(tb, wrap=False)[:, : m.n_att]
    env = s.extras.environment
    if env is None or not s.extras.clearance:
        return pos - origin, att
    ends = s.phase_start_nodes
    legs: dict[int, list[int]] = {}
    for j, ph in enumerate(phases):
        legs.setdefault(ph.leg, []).extend([int(ends[j]), int(ends[j + 1])])
    leg_ends = [(min(v), max(v)) for v in legs.values()]
    cleared = clear_path(env, pos, leg_ends, L, guess, times=tb)
    moved = np.any(np.abs(cleared - pos) > 1e-12, axis=1)
    att = att.copy()
    att[:, 0] = follow_path_yaw(cleared, att[:, 0], moved)
    return cleared - origin, att


def _speed_states(surge: FloatArray, h: FloatArray, vehicle: Vehicle
                  ) -> tuple[FloatArray, FloatArray]:
    """Node surge speeds (at rest at both ends) and interval accelerations of a guess
    whose intervals fly at the speeds ``surge``."""
    v = np.concatenate([[0.0], 0.5 * (surge[1:] + surge[:-1]), [0.0]])
    a = np.clip(np.diff(v) / h, -vehicle.max_deceleration, vehicle.max_acceleration)
    return v, a


def make_instance(tr: Transcription, vehicle: Vehicle, wps: Sequence[Waypoint],
                  plan: BaselinePlan, phases: Sequence[Phase], objective: Objective,
                  time_price: float, guess: Guess = STRAIGHT) -> Instance:
    """Parameters, bounds and initial guess for one mission (see module docstring).

    ``guess``: which way the initial guess passes zones and high ground.
    """
    s, m, ex, lay = tr.structure, tr.structure.model, tr.structure.extras, tr.layout
    origin = np.array([wps[0].x, wps[0].y, 0.0])
    rel = np.array([w.position for w in wps]) - origin
    L = max(1.0, float(np.max(np.abs(rel))))
    tm, tb = _node_times(phases, s.phase_intervals, plan)
    t0 = float(tm[0])
    T = max(1.0, float(tm[-1] - t0))
    base = plan.trajectory
    pos, att = _guess_path(tr, plan, phases, tb, origin, L, guess)
    if ex.environment is not None and ex.environment.constraints:
        # a constraint's repair can take the guess far from the waypoints (to a relay
        # point between two acoustic nodes): scale by its extent too
        L = max(L, float(np.max(np.abs(pos))))
    h = np.diff(tm)
    sign = np.array([phases[j].sign for j in s.phase_of_interval], dtype=float)
    cur = midpoint_current(ex.environment, pos + origin, tm)
    if ex.environment is not None and ex.environment.current is not None \
            and ex.environment.current.is_uniform:
        # head into a uniform current (the crab angle): 13 iterations instead of 25 on
        # the benchmark's leg; in a vortex the same guess cost more iterations and once
        # a worse local optimum, so varying fields keep the baseline's heading
        att = att.copy()
        att[:, 0] = crab_yaw(pos, cur, h, att[:, 0])
    vel = np.diff(pos, axis=0) / h[:, None] - cur   # chords through the water
    u = m.guess_controls(vehicle, vel, np.diff(att, axis=0) / h[:, None], sign)
    e_ref = max(base.energy, 1e-9)
    if ex.environment is not None and ex.environment.constraints:
        # the baseline (a hold, say) can cost far less than any path that keeps them
        e_ref = max(e_ref, float(np.dot(m.chord_power(vehicle, vel), h)))
    w_e, w_t, scale = _objective_weights(objective, time_price, e_ref, base.duration)
    w_s = (YAW_SMOOTHING[objective.value] * scale / (T * vehicle.max_yaw_rate**2)
           if ex.smooth_yaw else 0.0)
    p = lay.pack_params({
        **dict(zip(m.param_names, m.params(vehicle))), "hotel_power": vehicle.hotel_power,
        "w_energy": w_e, "w_time": w_t, "objective_scale": scale, "length_scale": L,
        "time_scale": T, "k_yaw": vehicle.k_yaw, "origin_x": origin[0],
        "origin_y": origin[1], "start_time": t0, "yaw_smoothing": w_s, "energy_scale": e_ref})
    X = np.zeros((s.n_intervals + 1, lay.nx))
    U = np.zeros((s.n_intervals, lay.nu))
    X[:, :3], X[:, lay.attitude] = pos / L, att
    X[:, lay.state("t")], X[:, lay.state("h")] = (tm - t0) / T, np.append(h, h[-1]) / T
    U[:, lay.model_controls] = u
    U[:, lay.control("dh")] = np.append(np.diff(h), 0.0) / T
    if ex.accel and m.surge_control is not None:
        v, a = _speed_states(u[:, m.control(m.surge_control)], h, vehicle)
        X[:, lay.state("surge")], U[:, lay.control("accel")] = v, a
    if ex.smooth_yaw:
        X[:, lay.state("r_prev")] = np.concatenate([[0.0], u[:, m.control(m.yaw_control)]])
    if ex.current_controls:
        U[:, lay.control("c_x"):lay.control("c_z") + 1] = cur
    if ex.battery:  # the guess's energy so far, chord by chord
        yaw_rate = np.diff(att[:, 0]) / h
        power = m.chord_power(vehicle, vel) + vehicle.k_yaw * np.abs(yaw_rate) ** 3
        spent = np.concatenate([[0.0], np.cumsum((power + vehicle.hotel_power) * h)])
        X[:, lay.state("energy")] = spent / e_ref
    lbx, ubx = _variable_bounds(tr, vehicle, wps, plan, phases, rel, X, sign, L, T, t0)
    if ex.battery:  # used energy from 0 to at most the battery
        ie = tr.node_index[:, lay.state("energy")]
        lbx[ie], ubx[ie] = 0.0, vehicle.battery_capacity / e_ref
        lbx[ie[0]] = ubx[ie[0]] = 0.0
    w0 = np.zeros(tr.n_w)
    w0[tr.node_index] = X
    w0[tr.control_index] = U
    w0 = np.clip(w0, lbx, ubx)
    g_lo, g_hi = m.path_bounds(vehicle)
    e_lo, e_hi = tr.extra_path_bounds
    lbg = np.tile(np.concatenate([np.zeros(lay.nx), g_lo, e_lo]), s.n_intervals)
    ubg = np.tile(np.concatenate([np.zeros(lay.nx), g_hi, e_hi]), s.n_intervals)
    return Instance(p, Bounds(lbx, ubx, lbg, ubg), w0, origin, t0, L, T, tm, objective, scale)


def _variable_bounds(tr: Transcription, vehicle: Vehicle, wps: Sequence[Waypoint],
                     plan: BaselinePlan, phases: Sequence[Phase], rel: FloatArray,
                     X: FloatArray, sign: FloatArray, L: float, T: float, t0: float
                     ) -> tuple[FloatArray, FloatArray]:
    """``lbx, ubx``: depth, attitude, control and boundary conditions."""
    s, m, ex, lay = tr.structure, tr.structure.model, tr.structure.extras, tr.layout
    lbx, ubx = np.full(tr.n_w, -INF), np.full(tr.n_w, INF)
    ni, ci = tr.node_index, tr.control_index
    a_lo, a_hi = m.attitude_bounds(vehicle)
    lbx[ni[:, 2]], ubx[ni[:, 2]] = 0.0, vehicle.max_depth / L
    lbx[ni[:, lay.attitude]], ubx[ni[:, lay.attitude]] = a_lo, a_hi
    # the yaw stays within WINDING of the guess's: no extra full turn (a local optimum
    # that winds the yaw once more than the guess costs energy and is never the best)
    yaw = lay.state(m.attitude_names[0])
    lbx[ni[:, yaw]] = np.maximum(lbx[ni[:, yaw]], X[:, yaw] - WINDING)
    ubx[ni[:, yaw]] = np.minimum(ubx[ni[:, yaw]], X[:, yaw] + WINDING)
    it, ih, idh = lay.state("t"), lay.state("h"), lay.control("dh")
    lbx[ni[:, it]] = 0.0
    lbx[ni[:, ih]] = 1e-9
    lbx[ni[0, lay.attitude]] = ubx[ni[0, lay.attitude]] = X[0, lay.attitude]  # start heading
    lbx[ni[0, it]] = ubx[ni[0, it]] = 0.0
    ends = s.phase_start_nodes
    leg_end = {ph.leg: int(ends[j + 1]) for j, ph in enumerate(phases)}
    for leg, k in leg_end.items():
        lbx[ni[k, :3]] = ubx[ni[k, :3]] = rel[leg + 1] / L
        if plan.fixed[leg + 1]:
            lbx[ni[k, it]] = ubx[ni[k, it]] = (float(wps[leg + 1].t) - t0) / T  # type: ignore[arg-type]
    lbx[ni[0, :3]] = ubx[ni[0, :3]] = rel[0] / L
    for s_k in np.unique(sign):
        rows = ci[sign == s_k, lay.model_controls]
        u_lo, u_hi = m.control_bounds(vehicle, int(s_k))
        lbx[rows], ubx[rows] = np.asarray(u_lo), np.asarray(u_hi)
    # h is constant within a phase: dh = 0 except on a phase's last interval
    lbx[ci[:, idh]] = ubx[ci[:, idh]] = 0.0
    last = ends[1:-1] - 1
    lbx[ci[last, idh]], ubx[ci[last, idh]] = -INF, INF
    if ex.accel:  # surge speed state: at rest at both ends, accelerations bounded
        iv = lay.state("surge")
        lbx[ni[:, iv]], ubx[ni[:, iv]] = 0.0, vehicle.max_speed
        lbx[ni[[0, -1], iv]] = ubx[ni[[0, -1], iv]] = 0.0
        lbx[ci[:, lay.control("accel")]] = -vehicle.max_deceleration
        ubx[ci[:, lay.control("accel")]] = vehicle.max_acceleration
    if ex.smooth_yaw:  # the yaw rate before the start is 0
        lbx[ni[0, lay.state("r_prev")]] = ubx[ni[0, lay.state("r_prev")]] = 0.0
    return lbx, ubx
