"""The NLP's values and derivatives as CasADi functions, built once per NLP dict."""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import NDArray

__all__ = ["Derivatives", "Pattern"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class Pattern:
    """A sparsity pattern as coordinate lists (CasADi's column-major nonzero order)."""

    rows: IntArray
    cols: IntArray
    shape: tuple[int, int]

    @classmethod
    def of(cls, sp: ca.Sparsity) -> Pattern:
        """The nonzeros of a CasADi sparsity, in the order of its ``nonzeros()``."""
        colind = np.asarray(sp.colind(), dtype=np.int64)
        rows = np.asarray(sp.row(), dtype=np.int64)
        cols = np.repeat(np.arange(sp.size2(), dtype=np.int64), np.diff(colind))
        return cls(rows, cols, (int(sp.size1()), int(sp.size2())))


def _values(dm: ca.DM) -> FloatArray:
    return np.asarray(dm.nonzeros(), dtype=float)


class Derivatives:
    """``f``, ``grad f``, ``g``, the sparse ``jac g`` and the upper triangle of the
    Lagrangian Hessian ``sigma f + lam_g' g`` of an NLP dict ``{x, p, f, g}`` (SX).

    Parameters
    ----------
    nlp : dict
        The NLP, as for ``casadi.nlpsol``.
    custom : dict of casadi.Function
        Replacement ``jac_g`` (``(x, p) -> (g, jac_g_x)``) and ``hess_lag``
        (``(x, p, lam_f, lam_g) -> triu(hess)``), as ``nlpsol`` takes them (see
        :attr:`~auvopt.nlp.transcription.Transcription.derivatives`); else CasADi's AD.
    """

    def __init__(self, nlp: dict[str, ca.SX], custom: dict[str, ca.Function]) -> None:
        w, p, f, g = nlp["x"], nlp["p"], nlp["f"], nlp["g"]
        self.n, self.m = int(w.numel()), int(g.numel())
        self._fg = ca.Function("sqp_fg", [w, p], [f, g])
        self._grad = ca.Function("sqp_grad_f", [w, p], [ca.gradient(f, w)])
        if "jac_g" in custom:
            self._jac = custom["jac_g"]
        else:
            self._jac = ca.Function("sqp_jac_g", [w, p], [g, ca.jacobian(g, w)])
        if "hess_lag" in custom:
            self._hess = custom["hess_lag"]
        else:
            sigma, lam = ca.SX.sym("sigma"), ca.SX.sym("lam_g", self.m)
            lag = sigma * f + ca.dot(lam, g)
            self._hess = ca.Function("sqp_hess_lag", [w, p, sigma, lam],
                                     [ca.triu(ca.hessian(lag, w)[0])])
        self.jac_pattern = Pattern.of(self._jac.sparsity_out(1))
        self.hess_pattern = Pattern.of(self._hess.sparsity_out(0))

    def fg(self, w: FloatArray, p: FloatArray) -> tuple[float, FloatArray]:
        """Objective and constraint values."""
        f, g = self._fg(w, p)
        return float(f), np.asarray(g, dtype=float).ravel()

    def grad_f(self, w: FloatArray, p: FloatArray) -> FloatArray:
        """Objective gradient, dense."""
        return np.asarray(self._grad(w, p), dtype=float).ravel()

    def jac_g(self, w: FloatArray, p: FloatArray) -> FloatArray:
        """Constraint Jacobian nonzeros, in the order of ``jac_pattern``."""
        return _values(self._jac(w, p)[1])

    def hess_lag(self, w: FloatArray, p: FloatArray, sigma: float,
                 lam_g: FloatArray) -> FloatArray:
        """Upper-triangle Lagrangian Hessian nonzeros, in the order of
        ``hess_pattern``."""
        return _values(self._hess(w, p, sigma, lam_g))
