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
from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.environment import CurrentField

FloatArray = NDArray[np.float64]

__all__ = ["LinearisedNLP", "SplineDerivatives", "current_function", "spline_derivatives",
           "taylor_size"]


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


@dataclass(frozen=True)
class LinearisedNLP:
    """What :func:`spline_derivatives` needs of an NLP, and nothing else.

    Attributes
    ----------
    w, p : casadi.SX
        The variables and parameters.
    f, g : casadi.SX
        The objective and the constraints, with the current from the field itself.
    midpoints : sequence of casadi.SX
        ``z_k = (m_k, t_k)``: interval ``k``'s chord midpoint [m] and mid time [s] as
        expressions of ``w, p``, shape (4, 1) each.
    g_linearised : callable
        ``coeffs -> g``: the same constraints with interval ``k``'s current from its Taylor
        data ``coeffs[k nt:(k + 1) nt]`` (``nt`` = :func:`taylor_size`).
    current_rows : ndarray of int
        The rows of ``g`` holding the equalities ``c_k - c(z_k) = 0``, interval by
        interval, three each.
    """

    w: ca.SX
    p: ca.SX
    f: ca.SX
    g: ca.SX
    midpoints: Sequence[ca.SX]
    g_linearised: Callable[[ca.SX], ca.SX]
    current_rows: NDArray[np.int64]


@dataclass(frozen=True)
class SplineDerivatives:
    """``nlpsol``'s ``jac_g`` and ``hess_lag`` options, and the Python callbacks inside
    them: CasADi holds no reference to a Python callback, so the caller keeps these."""

    functions: dict[str, ca.Function]
    callbacks: tuple[ca.Callback, ...]


def spline_derivatives(nlp: LinearisedNLP, current: CurrentField) -> SplineDerivatives:
    """``nlpsol`` options ``jac_g`` and ``hess_lag`` of ``nlp`` (see module docstring)."""
    w, p, g, f = nlp.w, nlp.p, nlp.g, nlp.f
    n, nz, nt = len(nlp.midpoints), _nz(current), taylor_size(current)
    n_w, n_p = w.numel(), p.numel()
    coeffs = ca.SX.sym("coeffs", nt * n)
    lam_f, lam_g = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", g.numel())
    z = [mid[:nz] for mid in nlp.midpoints]
    mids = ca.Function("current_midpoints", [w, p], [ca.horzcat(*z)])
    memo = _JetMemo(current)  # numpy derivatives of the spline, all intervals at once
    jets = (_Jet("current_taylor_all", memo, nz, n, False),
            _Jet("current_hessian_all", memo, nz, n, True))
    rows = nlp.current_rows
    wm0, pm0, lgm0 = ca.MX.sym("x", n_w), ca.MX.sym("p", n_p), ca.MX.sym("lam_g", g.numel())
    zm = mids(wm0, pm0)
    of_w = ca.Function("current_coeffs", [wm0, pm0], [ca.vec(jets[0](zm))])
    curv = ca.Function("current_curvature", [wm0, pm0, lgm0], [ca.vec(
        jets[1](zm, ca.reshape(-lgm0[rows.tolist()], 3, n)))])
    hq = ca.SX.sym("curvature", nz * nz * n)
    quad = ca.SX(0)
    for k in range(n):
        dz = z[k] - coeffs[nt * k:nt * k + nz]
        quad += 0.5 * ca.bilin(ca.reshape(hq[nz * nz * k:nz * nz * (k + 1)], nz, nz), dz, dz)
    g_l = nlp.g_linearised(coeffs)
    jac = ca.Function("jac_spline_free", [w, p, coeffs], [ca.jacobian(g_l, w)])
    gamma = lam_f * f + ca.dot(lam_g, g_l) + quad
    hess = ca.Function("hess_spline_free", [w, p, lam_f, lam_g, coeffs, hq],
                       [ca.triu(ca.hessian(gamma, w)[0])])
    g_fun = ca.Function("g", [w, p], [g])
    # MX wrappers: the spline data once per call, then the spline-free graphs
    wm, pm = ca.MX.sym("x", n_w), ca.MX.sym("p", n_p)
    lfm, lgm = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
    cm = of_w(wm, pm)
    functions = {
        "jac_g": ca.Function("nlp_jac_g", [wm, pm], [g_fun(wm, pm), jac(wm, pm, cm)],
                             ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [wm, pm, lfm, lgm],
                                [hess(wm, pm, lfm, lgm, cm, curv(wm, pm, lgm))],
                                ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
    }
    return SplineDerivatives(functions, jets)
