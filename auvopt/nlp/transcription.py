"""Direct multiple shooting on a multi-phase grid, laid out stage by stage.

The mission is cut into *phases* (one per leg; a glider leg may have several, one per
dive or climb). Phase ``j`` has ``N_j`` intervals of equal length ``h_j`` (a decision
variable, so arrival times may be fixed or free). The NLP's variables are ordered
``x_0, u_0, x_1, u_1, ..., u_{N-1}, x_N`` and its constraints stage by stage
``[x_{k+1} - F(x_k, u_k); path(u_k)]``, the layout structure-exploiting solvers
(fatrop) need.

Node state (scaled): ``[x/L, y/L, z/L, attitude..., t/T, h/T]``; interval control:
``[model controls..., dh/T]``. ``t`` is the elapsed time and ``h`` the length of the
interval that starts at the node; ``h' = h + dh`` where ``dh`` is bounded to 0 except on
the last interval of a phase, so ``h`` is constant within a phase and every constraint is
stage-local. ``L`` and ``T`` are parameters (length and time scales).

Objective: ``(w_E * sum_k h_k (P(u_k) + P_hotel) + w_T * t_N) / J_scale``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.nlp.models import KindModel

__all__ = ["COMMON_PARAMS", "Structure", "Transcription"]

#: parameters appended after the model's own
COMMON_PARAMS = ("hotel_power", "w_energy", "w_time", "objective_scale", "length_scale",
                 "time_scale")


@dataclass(frozen=True)
class Structure:
    """Everything the NLP's shape depends on (the cache key, with the solver).

    Attributes
    ----------
    model : KindModel
    phase_intervals : tuple of int
        Intervals per phase, each >= 1.
    """

    model: KindModel
    phase_intervals: tuple[int, ...]

    @property
    def n_intervals(self) -> int:
        """Total intervals ``N``."""
        return sum(self.phase_intervals)

    @property
    def nx(self) -> int:
        """Node state size: 3 positions, attitude, time, interval length."""
        return 3 + self.model.n_att + 2

    @property
    def nu(self) -> int:
        """Interval control size: the model's controls and ``dh``."""
        return self.model.n_u + 1

    @property
    def phase_of_interval(self) -> NDArray[np.int64]:
        """Phase index of each interval, shape (N,)."""
        return np.repeat(np.arange(len(self.phase_intervals)), self.phase_intervals)

    @property
    def phase_start_nodes(self) -> NDArray[np.int64]:
        """Node index where each phase starts, plus the final node, shape (n_phases+1,)."""
        return np.concatenate([[0], np.cumsum(self.phase_intervals)]).astype(np.int64)


class Transcription:
    """The NLP of a :class:`Structure`: CasADi expressions and index maps."""

    def __init__(self, structure: Structure) -> None:
        self.structure = structure
        s = structure
        self.n_params = len(s.model.param_names) + len(COMMON_PARAMS)
        self.stage = s.nx + s.nu
        self.n_w = s.n_intervals * self.stage + s.nx

    def x_slice(self, k: int) -> slice:
        """Slice of node ``k``'s state in the variable vector."""
        i = k * self.stage
        return slice(i, i + self.structure.nx)

    def u_slice(self, k: int) -> slice:
        """Slice of interval ``k``'s controls in the variable vector."""
        i = k * self.stage + self.structure.nx
        return slice(i, i + self.structure.nu)

    @cached_property
    def node_index(self) -> NDArray[np.int64]:
        """Indices of node states, shape (N+1, nx)."""
        s = self.structure
        return np.array([np.arange(self.x_slice(k).start, self.x_slice(k).stop)
                         for k in range(s.n_intervals + 1)], dtype=np.int64)

    @cached_property
    def control_index(self) -> NDArray[np.int64]:
        """Indices of interval controls, shape (N, nu)."""
        s = self.structure
        return np.array([np.arange(self.u_slice(k).start, self.u_slice(k).stop)
                         for k in range(s.n_intervals)], dtype=np.int64)

    def step_function(self) -> ca.Function:
        """``F(x, u, p) -> (x_next, stage_energy [J])`` for one interval."""
        m, s = self.structure.model, self.structure
        x, u, p = ca.SX.sym("x", s.nx), ca.SX.sym("u", s.nu), ca.SX.sym("p", self.n_params)
        nm = len(m.param_names)
        prm, hotel, L, T = p[:nm], p[nm], p[nm + 4], p[nm + 5]
        na = m.n_att
        att, h = x[3:3 + na], x[3 + na + 1] * T
        uc = u[:m.n_u]
        rates = m.rates(uc, prm)
        att_mid = att + 0.5 * h * rates
        vel = m.velocity(att_mid, uc, prm)
        x_next = ca.vertcat(
            x[:3] + h / L * vel,
            att + h * rates,
            x[3 + na] + x[3 + na + 1],
            x[3 + na + 1] + u[m.n_u],
        )
        energy = h * (m.power(att_mid, uc, prm) + hotel)
        return ca.Function("step", [x, u, p], [x_next, energy])

    @cached_property
    def nlp(self) -> dict[str, ca.SX]:
        """The NLP dict ``{x, p, f, g}`` for ``casadi.nlpsol``."""
        s, m = self.structure, self.structure.model
        w = ca.SX.sym("w", self.n_w)
        p = ca.SX.sym("p", self.n_params)
        nm = len(m.param_names)
        w_e, w_t, scale, T = p[nm + 1], p[nm + 2], p[nm + 3], p[nm + 5]
        step = self.step_function()
        g: list[ca.SX] = []
        energy = ca.SX(0)
        for k in range(s.n_intervals):
            xk, uk = w[self.x_slice(k)], w[self.u_slice(k)]
            x_next, e_k = step(xk, uk, p)
            g += [w[self.x_slice(k + 1)] - x_next, m.path(uk[:m.n_u], p[:nm])]
            energy += e_k
        t_final = w[self.x_slice(s.n_intervals)][3 + m.n_att] * T
        f = (w_e * energy + w_t * t_final) / scale
        return {"x": w, "p": p, "f": f, "g": ca.vertcat(*g)}

    @cached_property
    def n_path(self) -> int:
        """Path constraints per interval."""
        m = self.structure.model
        return int(m.path(ca.SX.sym("u", m.n_u), ca.SX.sym("p", len(m.param_names))).numel())

    @cached_property
    def energy_function(self) -> ca.Function:
        """``E(w, p)``: energy of a variable vector [J] (objective without the time term)."""
        w, p = self.nlp["x"], self.nlp["p"]
        step = self.step_function()
        e = ca.SX(0)
        for k in range(self.structure.n_intervals):
            e += step(w[self.x_slice(k)], w[self.u_slice(k)], p)[1]
        return ca.Function("energy", [w, p], [e])
