"""Direct multiple shooting on a multi-phase grid, laid out stage by stage.

The mission is cut into *phases* (one per leg; a glider leg may have several, one per
dive or climb). Phase ``j`` has ``N_j`` intervals of equal length ``h_j`` (a decision
variable, so arrival times may be fixed or free). The NLP's variables are ordered
``x_0, u_0, x_1, u_1, ..., u_{N-1}, x_N`` and its constraints stage by stage
``[x_{k+1} - F(x_k, u_k); path(u_k)]``, the layout structure-exploiting solvers
(fatrop) need.

Node state (scaled): ``[x/L, y/L, z/L, attitude..., t/T, h/T, extra states...]``; interval
control: ``[model controls..., dh/T, extra controls...]``; parameters: the kind model's,
then :data:`~auvopt.nlp.layout.COMMON_PARAMS`. Every entry is indexed by its name in the
structure's :class:`~auvopt.nlp.layout.Layout` (the extras of :mod:`auvopt.nlp.extras`:
surge speed and acceleration, the previous yaw rate, the midpoint current).
``t`` is the elapsed time and ``h`` the length of the interval that starts at the node;
``h' = h + dh`` where ``dh`` is bounded to 0 except on the last interval of a phase, so
``h`` is constant within a phase and every constraint is stage-local. ``L`` and ``T`` are
parameters (length and time scales).

Objective: ``(w_E * sum_k h_k (P(u_k) + P_hotel) + w_T * t_N + w_S * S) / J_scale`` with the
yaw smoothing ``S = sum_k h_k (r_k - r_{k-1})^2`` (``w_S > 0`` only in a current, see
:mod:`auvopt.nlp.extras`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.environment import DepthProfileCurrent, GriddedCurrent
from auvopt.nlp.extras import Extras, current_at, extra_path, yaw_power
from auvopt.nlp.layout import Layout
from auvopt.nlp.models import KindModel
from auvopt.nlp.spline_field import (
    LinearisedNLP,
    current_function,
    spline_derivatives,
    taylor_size,
)

__all__ = ["Structure", "Transcription"]

#: current fields interpolated by a B-spline (see :attr:`Transcription.derivatives`)
INTERPOLATED = (GriddedCurrent, DepthProfileCurrent)


@dataclass(frozen=True)
class Structure:
    """Everything the NLP's shape depends on (the cache key, with the solver).

    Attributes
    ----------
    model : KindModel
    phase_intervals : tuple of int
        Intervals per phase, each >= 1.
    extras : Extras
        Currents, acceleration limits, yaw power, seabed and zones (default: none).
    """

    model: KindModel
    phase_intervals: tuple[int, ...]
    extras: Extras = field(default_factory=Extras)

    @property
    def n_intervals(self) -> int:
        """Total intervals ``N``."""
        return sum(self.phase_intervals)

    @property
    def layout(self) -> Layout:
        """The names of the NLP's parameters, node states and interval controls."""
        m, ex = self.model, self.extras
        return Layout.of(m.param_names, m.attitude_names, m.control_names,
                         ex.state_names, ex.control_names)

    @property
    def nx(self) -> int:
        """Node state size: 3 positions, attitude, time, interval length, extras."""
        return self.layout.nx

    @property
    def nu(self) -> int:
        """Interval control size: the model's controls, ``dh`` and the extras."""
        return self.layout.nu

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
        self.layout = structure.layout
        self.n_params = len(self.layout.params)
        self.stage = self.layout.nx + self.layout.nu
        self.n_w = structure.n_intervals * self.stage + self.layout.nx
        #: Python callbacks inside :attr:`derivatives` (CasADi holds no reference to them)
        self.callbacks: list[ca.Callback] = []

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

    def kinematics(self, x: ca.SX, u: ca.SX, p: ca.SX) -> dict[str, ca.SX]:
        """Interval quantities in SI units: length ``h``, mid-interval attitude, ground
        velocity, the node's absolute position and time, and the control/state parts."""
        m, ex, lay = self.structure.model, self.structure.extras, self.layout
        prm = p[lay.model_params]
        L, T = p[lay.param("length_scale")], p[lay.param("time_scale")]
        h = x[lay.state("h")] * T
        uc, ux = u[lay.model_controls], u[lay.extra_controls]
        rates = m.rates(uc, prm)
        att_mid = x[lay.attitude] + 0.5 * h * rates
        current = (u[lay.control("c_x"):lay.control("c_z") + 1] if ex.current_controls
                   else ca.SX.zeros(3))
        ground = m.velocity(att_mid, uc, prm) + current_at(ex, current)
        origin = ca.vertcat(p[lay.param("origin_x")], p[lay.param("origin_y")], 0.0)
        return {"h": h, "rates": rates, "att_mid": att_mid, "ground": ground, "uc": uc,
                "ux": ux, "xs": x[lay.extra_states], "p_abs": origin + L * x[:3],
                "t_abs": p[lay.param("start_time")] + T * x[lay.state("t")]}

    def midpoint(self, kin: dict[str, ca.SX]) -> ca.SX:
        """``(m, t_mid)``: the chord's midpoint [m] and mid time [s], shape (4, 1)."""
        return ca.vertcat(kin["p_abs"] + 0.5 * kin["h"] * kin["ground"],
                          kin["t_abs"] + 0.5 * kin["h"])

    def current_rows(self, k: int) -> slice:
        """Rows of interval ``k``'s three current equalities in ``g``."""
        m, ex = self.structure.model, self.structure.extras
        n_model = int(m.path(ca.SX.sym("u", m.n_u), ca.SX.sym("p", len(m.param_names))).numel())
        start = k * (self.layout.nx + self.n_path) + self.layout.nx + n_model
        start += int(ex.accel)  # the acceleration model's equality comes first
        return slice(start, start + 3)

    def step_function(self, linearised: bool = False) -> ca.Function:
        """``F(x, u, p) -> (x_next, stage_energy [J], path, smoothing)`` for one interval
        (the smoothing ``h (r_k - r_{k-1})^2`` of :mod:`auvopt.nlp.extras`, or 0).

        ``linearised``: ``F(x, u, p, coeffs)`` with the current from its Taylor data (see
        :mod:`auvopt.nlp.spline_field`; exact where they were taken at this interval's
        midpoint; the derivatives of :attr:`derivatives` come from it).
        """
        m, ex, lay = self.structure.model, self.structure.extras, self.layout
        x, u, p = ca.SX.sym("x", lay.nx), ca.SX.sym("u", lay.nu), ca.SX.sym("p", self.n_params)
        cur = ex.environment.current if ex.environment is not None else None
        coeffs = ca.SX.sym("coeffs", taylor_size(cur) if linearised and cur else 0)
        prm, L = p[lay.model_params], p[lay.param("length_scale")]
        kin = self.kinematics(x, u, p)
        h, uc, ux, xs, ground = kin["h"], kin["uc"], kin["ux"], kin["xs"], kin["ground"]
        r = uc[m.control(m.yaw_control)]
        nxt = {"r_prev": r}  # the previous interval's yaw rate, for the next one
        if ex.accel:
            nxt["surge"] = x[lay.state("surge")] + h * u[lay.control("accel")]
        power = m.power(kin["att_mid"], uc, prm) + yaw_power(ex, uc, p[lay.param("k_yaw")], m)
        energy = h * (power + p[lay.param("hotel_power")])
        if ex.battery:
            nxt["energy"] = x[lay.state("energy")] + energy / p[lay.param("energy_scale")]
        x_next = ca.vertcat(
            x[:3] + h / L * ground,
            x[lay.attitude] + h * kin["rates"],
            x[lay.state("t")] + x[lay.state("h")],
            x[lay.state("h")] + u[lay.control("dh")],
            *[nxt[name] for name in ex.state_names],
        )
        field = current_function(cur, coeffs if linearised else None)
        g_extra, _, _ = extra_path(ex, m, uc, ux, xs, h, kin["p_abs"], kin["t_abs"],
                                   ground, field)
        path = ca.vertcat(m.path(uc, prm), *g_extra)
        smooth = (h * (r - x[lay.state("r_prev")]) ** 2 if ex.smooth_yaw else ca.SX(0.0))
        inputs = [x, u, p, coeffs] if linearised else [x, u, p]
        return ca.Function("step", inputs, [x_next, energy, path, smooth])

    @cached_property
    def extra_path_bounds(self) -> tuple[list[float], list[float]]:
        """Bounds of the extras' path constraints (after the model's own)."""
        m, ex = self.structure.model, self.structure.extras
        sym = ca.SX.sym
        _, lo, hi = extra_path(ex, m, sym("u", m.n_u), sym("ux", len(ex.control_names)),
                               sym("xs", len(ex.state_names)), sym("h"), sym("p", 3),
                               sym("t"), sym("g", 3), lambda q, t: ca.SX.zeros(3))
        return lo, hi

    @cached_property
    def nlp(self) -> dict[str, ca.SX]:
        """The NLP dict ``{x, p, f, g}`` for ``casadi.nlpsol``."""
        s, lay = self.structure, self.layout
        w = ca.SX.sym("w", self.n_w)
        p = ca.SX.sym("p", self.n_params)
        w_e, w_t = p[lay.param("w_energy")], p[lay.param("w_time")]
        scale, T = p[lay.param("objective_scale")], p[lay.param("time_scale")]
        step = self.step_function()
        g: list[ca.SX] = []
        energy, smooth = ca.SX(0), ca.SX(0)
        for k in range(s.n_intervals):
            xk, uk = w[self.x_slice(k)], w[self.u_slice(k)]
            x_next, e_k, path_k, s_k = step(xk, uk, p)
            g += [w[self.x_slice(k + 1)] - x_next, path_k]
            energy += e_k
            smooth += s_k
        t_final = w[self.x_slice(s.n_intervals)][lay.state("t")] * T
        f = (w_e * energy + w_t * t_final + p[lay.param("yaw_smoothing")] * smooth) / scale
        return {"x": w, "p": p, "f": f, "g": ca.vertcat(*g)}

    @cached_property
    def derivatives(self) -> dict[str, ca.Function]:
        """``nlpsol`` options ``jac_g`` and ``hess_lag`` for a current sampled on a grid.

        A B-spline call inside CasADi's own Hessian is differentiated once per Hessian
        direction (tens of times per interval). Here the constraints are differentiated
        through the field's first-order expansion ``c0 + J0 (z - z0)`` about the midpoint
        ``z0 = z(w)``, and the Lagrangian gets
        ``(z - z0)^T H (z - z0) / 2`` with ``H`` the Hessian of ``-lam_k^T c`` at ``z0``
        (``lam_k`` the multipliers of interval ``k``'s equalities ``c_k - c(z) = 0``). At
        ``z0 = z`` both are exact; the spline is evaluated once per interval for its value and
        gradient and once for the weighted Hessian. Empty for every other NLP.
        """
        env = self.structure.extras.environment
        if env is None or not isinstance(env.current, INTERPOLATED):
            return {}
        found = spline_derivatives(self._linearised(), env.current)
        self.callbacks.extend(found.callbacks)
        return found.functions

    def _linearised(self) -> LinearisedNLP:
        """The NLP as :func:`~auvopt.nlp.spline_field.spline_derivatives` needs it."""
        n, w, p = self.structure.n_intervals, self.nlp["x"], self.nlp["p"]
        env = self.structure.extras.environment
        nt = taylor_size(env.current) if env is not None and env.current is not None else 0
        step = self.step_function(linearised=True)

        def g_linearised(coeffs: ca.SX) -> ca.SX:
            g: list[ca.SX] = []
            for k in range(n):
                x_next, _, path_k, _ = step(w[self.x_slice(k)], w[self.u_slice(k)], p,
                                            coeffs[nt * k:nt * (k + 1)])
                g += [w[self.x_slice(k + 1)] - x_next, path_k]
            return ca.vertcat(*g)

        mids = [self.midpoint(self.kinematics(w[self.x_slice(k)], w[self.u_slice(k)], p))
                for k in range(n)]
        rows = np.concatenate([np.arange(self.current_rows(k).start, self.current_rows(k).stop)
                               for k in range(n)])
        return LinearisedNLP(w, p, self.nlp["f"], self.nlp["g"], mids, g_linearised, rows)

    @cached_property
    def n_path(self) -> int:
        """Path constraints per interval."""
        return int(self.step_function().size1_out(2))
