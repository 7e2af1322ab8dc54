"""Exact, fast derivatives of an NLP whose current is a B-spline (gridded data).

CasADi differentiates a spline call inside its own Hessian once per Hessian direction,
tens of times per interval, which made a gridded current several times slower than an
analytic one. Instead, with ``z = (m, t)`` the chord's midpoint (``m`` only for a steady
field) and ``z0`` a frozen copy of it:

- the constraints are differentiated through the first-order expansion
  ``c(z) ~ c(z0) + J(z0) (z - z0)``: at ``z0 = z`` its Jacobian is exact;
- the Lagrangian gets ``(z - z0)^T H (z - z0) / 2`` per interval, ``H`` the Hessian of
  ``-lam_k^T c`` at ``z0`` (``lam_k`` the multipliers of the interval's equalities
  ``c_k - c(z) = 0``): at ``z0 = z`` the Lagrangian's Hessian is exact.

The Taylor data ``(z0, c, J)`` and ``H`` come from the field's ``spline_jet``: one numpy
evaluation of the spline's values, gradients and Hessians at all midpoints at once (a
tensor-product contraction, ``auvopt.environment._bspline``), shared by ``jac_g`` and
``hess_lag`` at the same iterate; everything else is spline-free SX. A 4-D
``(x, y, z, t)`` field's Hessian costs several times less this way than through CasADi's
derivative splines.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.environment import CurrentField

if TYPE_CHECKING:
    from auvopt.nlp.transcription import Transcription

FloatArray = NDArray[np.float64]

__all__ = ["current_function", "spline_derivatives", "taylor_size"]


def _nz(current: CurrentField) -> int:
    """Arguments of the current: ``z = (m, t)``, or ``m`` for a steady field."""
    return 4 if current.time_dependent else 3


def taylor_size(current: CurrentField) -> int:
    """Taylor data per interval: ``z0`` (nz), ``c`` (3), ``J`` (3 x nz)."""
    return 4 * _nz(current) + 3


class _JetMemo:
    """The field's ``spline_jet`` at the last midpoints asked for: IPOPT evaluates
    ``jac_g`` and ``hess_lag`` at the same iterate, so the spline runs once per iterate."""

    def __init__(self, current: CurrentField) -> None:
        self.current = current
        self.last: tuple[bytes, tuple[FloatArray, FloatArray, FloatArray]] | None = None

    def __call__(self, z: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        key = z.tobytes()
        last = self.last  # one read: another thread may replace it meanwhile
        if last is not None and last[0] == key:
            return last[1]
        jet: tuple[FloatArray, FloatArray, FloatArray] = (
            self.current.spline_jet(z))  # type: ignore[attr-defined]
        self.last = (key, jet)
        return jet


class _Jet(ca.Callback):
    """The field's Taylor data ``(z, c, vec J)`` (``hessian=False``) or weighted Hessians
    ``vec sum_i lam_i d^2 c_i / dz^2`` at every interval's midpoint at once, evaluated in
    numpy (``spline_jet`` of the field: the same spline, several times faster than
    CasADi's derivative splines). Inputs ``Z`` ``(nz, n)`` [and ``Lam`` ``(3, n)``]."""

    def __init__(self, name: str, memo: _JetMemo, nz: int, n: int, hessian: bool) -> None:
        ca.Callback.__init__(self)
        self.memo, self.nz, self.n, self.hessian = memo, nz, n, hessian
        self.construct(name, {"enable_fd": False})

    def get_n_in(self) -> int:
        return 2 if self.hessian else 1

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self.nz if i == 0 else 3, self.n)

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        rows = self.nz * self.nz if self.hessian else 4 * self.nz + 3
        return ca.Sparsity.dense(rows, self.n)

    def has_eval_buffer(self) -> bool:
        return True

    def eval_buffer(self, arg: Sequence[memoryview], res: Sequence[memoryview]) -> int:
        """Read and write CasADi's own buffers (a dense ``(r, n)`` matrix is column-major:
        numpy's ``(n, r)``), 5x cheaper than converting DMs."""
        z = np.frombuffer(arg[0], dtype=np.float64).reshape(self.n, self.nz)
        out = np.frombuffer(res[0], dtype=np.float64).reshape(self.n, -1)
        c, jac, hess = self.memo(z)
        if self.hessian:
            lam = np.frombuffer(arg[1], dtype=np.float64).reshape(self.n, 3)
            out[:] = np.einsum("nc,ncij->nij", lam, hess).reshape(self.n, -1)
        else:  # (z, c, vec J), vec column-major: J's columns one after another
            out[:, :self.nz] = z
            out[:, self.nz:self.nz + 3] = c
            out[:, self.nz + 3:] = jac.transpose(0, 2, 1).reshape(self.n, -1)
        return 0


def current_function(current: CurrentField | None, coeffs: ca.SX | None
                     ) -> Callable[[ca.SX, ca.SX], ca.SX]:
    """The current at a point ``(q, t)``: zero, the field itself, or (Taylor data
    ``coeffs = (z0, c0, vec J0)``) its expansion ``c0 + J0 (z - z0)``."""
    if current is None:
        return lambda q, t: ca.SX.zeros(3)
    if coeffs is None:
        return current.symbolic
    nz = _nz(current)
    z0, c0 = coeffs[:nz], coeffs[nz:nz + 3]
    j0 = ca.reshape(coeffs[nz + 3:4 * nz + 3], 3, nz)
    return lambda q, t: c0 + ca.mtimes(j0, ca.vertcat(q, t)[:nz] - z0)


def spline_derivatives(tr: Transcription, current: CurrentField) -> dict[str, ca.Function]:
    """``nlpsol`` options ``jac_g`` and ``hess_lag`` of ``tr`` (see module docstring)."""
    w, p, g, f = tr.nlp["x"], tr.nlp["p"], tr.nlp["g"], tr.nlp["f"]
    n, nz, nt = tr.structure.n_intervals, _nz(current), taylor_size(current)
    step = tr.step_function(linearised=True)
    coeffs = ca.SX.sym("coeffs", nt * n)
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", g.numel())
    z = [tr.midpoint(tr.kinematics(w[tr.x_slice(k)], w[tr.u_slice(k)], p))[:nz]
         for k in range(n)]
    mids = ca.Function("current_midpoints", [w, p], [ca.horzcat(*z)])
    memo = _JetMemo(current)  # numpy derivatives of the spline, all intervals at once
    jets = (_Jet("current_taylor_all", memo, nz, n, False),
            _Jet("current_hessian_all", memo, nz, n, True))
    tr.callbacks.extend(jets)  # CasADi keeps no reference to a Python callback
    rows = np.concatenate([
        np.arange(tr.current_rows(k).start, tr.current_rows(k).stop) for k in range(n)])
    wm0, pm0, lgm0 = ca.MX.sym("x", tr.n_w), ca.MX.sym("p", tr.n_params), ca.MX.sym(
        "lam_g", g.numel())
    zm = mids(wm0, pm0)
    of_w = ca.Function("current_coeffs", [wm0, pm0], [ca.vec(jets[0](zm))])
    curv = ca.Function("current_curvature", [wm0, pm0, lgm0], [ca.vec(
        jets[1](zm, ca.reshape(-lgm0[rows.tolist()], 3, n)))])
    g_lin: list[ca.SX] = []
    hq = ca.SX.sym("curvature", nz * nz * n)
    quad = ca.SX(0)
    for k in range(n):
        ck = coeffs[nt * k:nt * (k + 1)]
        x_next, _, path_k, _ = step(w[tr.x_slice(k)], w[tr.u_slice(k)], p, ck)
        g_lin += [w[tr.x_slice(k + 1)] - x_next, path_k]
        dz = z[k] - ck[:nz]
        quad += 0.5 * ca.bilin(ca.reshape(hq[nz * nz * k:nz * nz * (k + 1)], nz, nz), dz, dz)
    g_l = ca.vertcat(*g_lin)
    jac = ca.Function("jac_spline_free", [w, p, coeffs], [ca.jacobian(g_l, w)])
    gamma = lam_f * f + ca.dot(lam_g, g_l) + quad
    hess = ca.Function("hess_spline_free", [w, p, lam_f, lam_g, coeffs, hq],
                       [ca.triu(ca.hessian(gamma, w)[0])])
    g_fun = ca.Function("g", [w, p], [g])
    # MX wrappers: the spline data once per call, then the spline-free graphs
    wm, pm = ca.MX.sym("x", tr.n_w), ca.MX.sym("p", tr.n_params)
    lfm, lgm = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    cm = of_w(wm, pm)
    return {
        "jac_g": ca.Function("nlp_jac_g", [wm, pm], [g_fun(wm, pm), jac(wm, pm, cm)],
                             ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [wm, pm, lfm, lgm],
                                [hess(wm, pm, lfm, lgm, cm, curv(wm, pm, lgm))],
                                ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
    }
