"""The SQP iteration: QP step, l1 merit line search, stopping test.

Each iteration solves the QP of :mod:`.qp` with ``P`` the convexified Lagrangian Hessian
(:mod:`.hessian`), then backtracks on ``phi = f + mu * sum(violations of g)`` (variables
stay inside their bounds: every trial point is clipped into them). The maths is in
``docs/models.md`` §8.1.
"""

from __future__ import annotations

import time
import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.nlp.sqp.functions import Derivatives
from auvopt.nlp.sqp.hessian import Convexifier
from auvopt.nlp.sqp.newton import Linearisation, newton_step
from auvopt.nlp.sqp.qp import TIME_LIMIT, QpStep, QpWorkspace

if TYPE_CHECKING:
    from auvopt.nlp.transcription import Transcription

__all__ = ["SqpCore", "SqpOutcome", "SqpSettings", "SqpSolver", "sqp_solver"]

FloatArray = NDArray[np.float64]

SUCCEEDED = "Solve_Succeeded"
MAX_ITER = "Maximum_Iterations_Exceeded"
LINE_SEARCH = "Line search failed: no decrease of the l1 merit function"
#: Armijo's sufficient-decrease fraction and the smallest step tried
ARMIJO, MIN_STEP = 1e-4, 1e-8
#: below this KKT error an accurately solved QP's step is taken whole (no Maratos effect)
FULL_STEP_KKT = 1e-4
#: how many recent merit values the line search may compare with (non-monotone)
MEMORY = 4
#: the proximal shift's range and factor (:meth:`SqpSolver._adapt_shift`)
SHIFT_MIN, SHIFT_MAX, SHIFT_FACTOR = 1e-4, 1e4, 4.0
#: the shift at least, after a line search found no decrease
SHIFT_RETRY = 1.0
#: below this KKT error OSQP polishes its solution (an exact active-set solve)
POLISH_KKT = 1e-2
#: below this KKT error a solved QP's step is replaced by the Newton step on its active
#: set (:mod:`.newton`), when that keeps the active set
NEWTON_KKT = 1e-2
#: a step this short (relative to the iterate) is taken whole: the merit function cannot
#: tell its values apart
TINY_STEP = 1e-10
#: OSQP's tolerance where the Newton step is tried
EPS_NEWTON = 1e-4
#: OSQP tolerance range, tightened with the KKT error
EPS_MIN, EPS_MAX = 1e-10, 1e-4


@dataclass(frozen=True)
class SqpSettings:
    """Limits of one SQP solve: iterations (QPs) and the KKT tolerance."""

    max_iter: int
    tol: float


@dataclass(frozen=True)
class SqpOutcome:
    """What an SQP solve returns (multipliers with CasADi ``nlpsol``'s signs)."""

    w: FloatArray
    lam_x: FloatArray
    lam_g: FloatArray
    objective: float
    status: str
    success: bool
    iterations: int
    stopped: bool = False


@dataclass(frozen=True)
class Problem:
    """The numbers of one solve: parameters and bounds."""

    p: FloatArray
    lbx: FloatArray
    ubx: FloatArray
    lbg: FloatArray
    ubg: FloatArray


@dataclass
class Point:
    """An iterate and its NLP values."""

    w: FloatArray
    f: float
    g: FloatArray
    lam_g: FloatArray
    lam_x: FloatArray


def _violation(g: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
    return np.maximum(0.0, np.maximum(lo - g, g - hi))


def _complementarity(lam: FloatArray, v: FloatArray, lo: FloatArray, hi: FloatArray) -> float:
    """How far multipliers ``lam`` of ``lo <= v <= hi`` are from pushing only on an active
    bound with the right sign (``lam > 0`` at ``hi``, ``lam < 0`` at ``lo``)."""
    up = np.minimum(np.maximum(lam, 0.0), hi - v)
    down = np.minimum(np.maximum(-lam, 0.0), v - lo)
    return float(np.max(np.maximum(up, down), initial=0.0))


def _penalty(mu: float, lam_g: FloatArray) -> float:
    """The merit function's penalty: at least ``1.1 max |lam_g|`` (so the QP step is a
    descent direction of it), kept from one iteration to the next unless it is ten times
    what the multipliers ask (a cold start's first multipliers can be far too large, and a
    penalty that large makes the line search cut every step)."""
    need = 1.1 * float(np.max(np.abs(lam_g), initial=0.0)) + 1e-6
    return need if mu > 10.0 * need else max(mu, need)


class SqpCore:
    """What the SQP builds once per NLP: derivative functions, convexifier, OSQP.

    Parameters
    ----------
    nlp : dict
        ``{x, p, f, g}`` (SX), as for ``casadi.nlpsol``.
    custom : dict of casadi.Function
        Replacement ``jac_g`` / ``hess_lag`` (see :class:`~.functions.Derivatives`).
    """

    def __init__(self, nlp: dict[str, ca.SX], custom: dict[str, ca.Function]) -> None:
        self.fn = Derivatives(nlp, custom)
        self.convex = Convexifier(self.fn.hess_pattern)
        self.qp = QpWorkspace(self.fn.jac_pattern, self.convex.indices, self.convex.indptr)
        jp = self.fn.jac_pattern
        self._jr, self._jc = jp.rows, jp.cols

    def jv(self, jac: FloatArray, d: FloatArray) -> FloatArray:
        """``J d`` from ``J``'s nonzeros."""
        return np.bincount(self._jr, weights=jac * d[self._jc],
                           minlength=self.fn.m).astype(float)

    def jtv(self, jac: FloatArray, y: FloatArray) -> FloatArray:
        """``J' y`` from ``J``'s nonzeros."""
        return np.bincount(self._jc, weights=jac * y[self._jr],
                           minlength=self.fn.n).astype(float)


class SqpSolver:
    """An SQP solve with fixed limits on a shared :class:`~auvopt.nlp.sqp.method.SqpCore`.

    Parameters
    ----------
    core : SqpCore
    settings : SqpSettings
    """

    def __init__(self, core: SqpCore, settings: SqpSettings) -> None:
        self.core, self.settings = core, settings

    def __call__(self, w0: FloatArray, prob: Problem, lam_x0: FloatArray | None,
                 lam_g0: FloatArray | None, deadline: float) -> SqpOutcome:
        """Solve from ``w0`` (and multipliers, else zeros) until converged, out of
        iterations, or ``time.monotonic()`` passes ``deadline``."""
        fn = self.core.fn
        w = np.clip(w0, prob.lbx, prob.ubx)
        f, g = fn.fg(w, prob.p)
        pt = Point(w, f, g, np.zeros(fn.m) if lam_g0 is None else np.array(lam_g0, dtype=float),
                   np.zeros(fn.n) if lam_x0 is None else np.array(lam_x0, dtype=float))
        if not (np.isfinite(f) and np.all(np.isfinite(g))):
            return self._out(pt, "Evaluation failed: the NLP is not finite at the guess", 0)
        self.core.qp.reset()
        self._mu, self._shift = 0.0, 0.0
        self._history: list[tuple[float, float]] = []
        for it in range(self.settings.max_iter + 1):
            grad, jac = fn.grad_f(pt.w, prob.p), fn.jac_g(pt.w, prob.p)
            kkt, done = self._kkt(pt, grad, jac, prob)
            if done:
                return self._out(pt, SUCCEEDED, it, success=True)
            if it == self.settings.max_iter:
                return self._out(pt, MAX_ITER, it)
            left = deadline - time.monotonic()
            if left <= 0:
                return self._out(pt, "", it, stopped=True)
            lin = self._linearise(pt, grad, jac, prob)
            step = self._qp(lin, pt, kkt, left)
            if step.status == TIME_LIMIT:
                return self._out(pt, "", it, stopped=True)
            if not step.usable:
                return self._out(pt, f"QP failed: {step.status}", it)
            nxt = self._advance(pt, lin, step, prob, kkt)
            if nxt is None:  # the QP model is not trusted: a shorter, more damped step
                if self._shift >= SHIFT_MAX:
                    return self._out(pt, LINE_SEARCH, it + 1)
                self._shift = min(SHIFT_MAX, max(SHIFT_RETRY, SHIFT_FACTOR * self._shift))
                continue
            pt = nxt
        raise RuntimeError("unreachable: the loop returns at max_iter")  # pragma: no cover

    def _advance(self, pt: Point, lin: Linearisation, step: QpStep, prob: Problem,
                 kkt: float) -> Point | None:
        """The next iterate: the Newton step on the QP's active set where it is taken
        whole, else the QP step after the line search; None: the line search failed."""
        m = self.core.fn.m
        self._mu = _penalty(self._mu, step.y[:m])
        self._history = [*self._history[-(MEMORY - 1):],
                         (pt.f, float(np.sum(_violation(pt.g, prob.lbg, prob.ubg))))]
        if kkt < NEWTON_KKT and step.status == "solved":
            fn = self.core.fn
            exact = newton_step(lin, fn.hess_pattern, fn.jac_pattern, step.y, step.d)
            if exact is not None:
                tried = self._line_search(pt, exact.d, lin, prob, full=False, min_step=1.0)
                if tried is not None:  # taken whole, or not at all
                    return self._with_multipliers(tried[1], exact.y)
        tiny = np.max(np.abs(step.d), initial=0.0) <= TINY_STEP * (1.0 + np.max(np.abs(pt.w)))
        full = (step.status == "solved" and kkt <= FULL_STEP_KKT) or bool(tiny)
        found = self._line_search(pt, step.d, lin, prob, full=full, min_step=MIN_STEP)
        if found is None:
            return None
        alpha, nxt = found
        self._adapt_shift(alpha)
        return self._with_multipliers(nxt, step.y)

    def _with_multipliers(self, nxt: Point, y: FloatArray) -> Point:
        """``nxt`` with the step's multipliers ``y`` (taken whole, whatever the primal
        step length: a short step near a point that is already optimal must still
        bring the multipliers that prove it)."""
        m = self.core.fn.m
        nxt.lam_g, nxt.lam_x = y[:m].copy(), y[m:].copy()
        return nxt

    def _kkt(self, pt: Point, grad: FloatArray, jac: FloatArray, prob: Problem
             ) -> tuple[float, bool]:
        """The KKT error and whether it passes the stopping test: primal infeasibility
        <= tol, stationarity and complementarity <= tol * (1 + |f|)."""
        tol = self.settings.tol
        pr = float(np.max(_violation(pt.g, prob.lbg, prob.ubg), initial=0.0))
        du = float(np.max(np.abs(grad + self.core.jtv(jac, pt.lam_g) + pt.lam_x), initial=0.0))
        co = max(_complementarity(pt.lam_g, pt.g, prob.lbg, prob.ubg),
                 _complementarity(pt.lam_x, pt.w, prob.lbx, prob.ubx))
        scale = 1.0 + abs(pt.f)
        return max(pr, du, co), pr <= tol and max(du, co) <= tol * scale

    def _adapt_shift(self, alpha: float) -> None:
        """The proximal term ``shift * I`` added to ``P``: grown while the line search cuts
        the step (the QP model is trusted too far), shrunk to 0 while full steps pass."""
        if alpha >= 1.0:
            self._shift = 0.0 if self._shift < SHIFT_MIN else self._shift / SHIFT_FACTOR
        else:
            self._shift = min(SHIFT_MAX, max(SHIFT_MIN, self._shift * SHIFT_FACTOR))

    def _linearise(self, pt: Point, grad: FloatArray, jac: FloatArray, prob: Problem
                   ) -> Linearisation:
        """The QP's data at ``pt``: Lagrangian Hessian, Jacobian, gradient, bounds on
        ``[J; I] d``."""
        h = self.core.fn.hess_lag(pt.w, prob.p, 1.0, pt.lam_g)
        lo = np.concatenate([prob.lbg - pt.g, prob.lbx - pt.w])
        hi = np.concatenate([prob.ubg - pt.g, prob.ubx - pt.w])
        return Linearisation(h, jac, grad, lo, hi)

    def _qp(self, lin: Linearisation, pt: Point, kkt: float, seconds: float) -> QpStep:
        """The QP with the convexified Hessian, as accurate as the KKT error asks."""
        core = self.core
        # near the solution the Newton step replaces the QP's: the QP need only find the
        # active set (OSQP's polish does, from a loose solution)
        eps = EPS_NEWTON if kkt < NEWTON_KKT else float(np.clip(0.1 * kkt, EPS_MIN, EPS_MAX))
        return core.qp.solve(core.convex(lin.hess, self._shift), lin.jac, lin.grad, lin.lo,
                             lin.hi, np.concatenate([pt.lam_g, pt.lam_x]), eps=eps,
                             polish=kkt < POLISH_KKT, seconds=seconds)

    def _line_search(self, pt: Point, d: FloatArray, lin: Linearisation, prob: Problem,
                     full: bool, min_step: float) -> tuple[float, Point] | None:
        """Backtracking (Armijo, against the worst of the last :data:`MEMORY` merit
        values) on the l1 merit function along ``d``; ``full``: take the whole step.
        None: no step of at least ``min_step`` is accepted."""
        fn, mu = self.core.fn, self._mu
        viol0 = float(np.sum(_violation(pt.g, prob.lbg, prob.ubg)))
        lin_viol = float(np.sum(_violation(pt.g + self.core.jv(lin.jac, d), prob.lbg,
                                           prob.ubg)))
        slope = min(float(lin.grad @ d) + mu * (lin_viol - viol0), 0.0)
        phi0 = pt.f + mu * viol0
        ref = max(f + mu * v for f, v in self._history)
        alpha = 1.0
        while alpha >= min_step:
            w = np.clip(pt.w + alpha * d, prob.lbx, prob.ubx)
            f, g = fn.fg(w, prob.p)
            phi = f + mu * float(np.sum(_violation(g, prob.lbg, prob.ubg)))
            if np.isfinite(phi) and np.all(np.isfinite(g)) and (
                    full or phi <= ref + ARMIJO * alpha * slope + 1e-14 * abs(phi0)):
                return alpha, Point(w, f, g, pt.lam_g, pt.lam_x)
            full = False  # a full step that is not finite: backtrack
            alpha *= 0.5
        return None

    def _out(self, pt: Point, status: str, iterations: int, *, success: bool = False,
             stopped: bool = False) -> SqpOutcome:
        return SqpOutcome(pt.w, pt.lam_x, pt.lam_g, pt.f, status, success, iterations, stopped)


_CORES: weakref.WeakKeyDictionary[Transcription, SqpCore] = weakref.WeakKeyDictionary()


def sqp_solver(tr: Transcription, settings: SqpSettings) -> SqpSolver:
    """The SQP of a transcription: its :class:`~auvopt.nlp.sqp.method.SqpCore` is built on
    the first call and shared by every later one (the transcription owns it: one
    planner's, one thread's)."""
    core = _CORES.get(tr)
    if core is None:
        core = SqpCore(tr.nlp, tr.derivatives)
        _CORES[tr] = core
    return SqpSolver(core, settings)
