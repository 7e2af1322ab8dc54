"""Solver back ends behind one call: IPOPT, fatrop and our SQP with OSQP as QP engine.

Each back end turns a :class:`~auvopt.nlp.transcription.Transcription` into a solver
once (:func:`build_solver`): a CasADi ``nlpsol`` Function (IPOPT, fatrop) or an
:class:`~auvopt.nlp.sqp.SqpSolver` (``sqp-osqp``, :mod:`auvopt.nlp.sqp`); :func:`solve`
runs it within a wall-time limit (:mod:`auvopt.nlp.clock`) and reports a
:class:`SolveResult`.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from auvopt.nlp.clock import StopAt, call_with_limit
from auvopt.nlp.compiled import Upgrade, compile_mode, compiled_solver
from auvopt.nlp.transcription import Transcription
from auvopt.trajectory import SolverStats

__all__ = ["WALL_TIME_STATUS", "Bounds", "BuiltSolver", "SolveResult", "build_solver", "solve",
           "upgraded"]

#: the status of a solve stopped at its wall-time limit
WALL_TIME_STATUS = "stopped at the wall-time limit"

if TYPE_CHECKING:  # the SQP (scipy.sparse: 0.5 s) is imported when it is first built
    from auvopt.nlp.sqp import SqpSolver

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Bounds:
    """Numeric bounds of one NLP instance: ``lbx <= w <= ubx``, ``lbg <= g(w) <= ubg``."""

    lbx: FloatArray
    ubx: FloatArray
    lbg: FloatArray
    ubg: FloatArray


@dataclass(frozen=True)
class SolveResult:
    """Raw outcome of one solve: primal ``w``, multipliers, and the solver's report."""

    w: FloatArray
    lam_x: FloatArray
    lam_g: FloatArray
    objective: float
    return_status: str
    success: bool
    iterations: int
    seconds: float
    solver: str

    def stats(self) -> SolverStats:
        """The part of the outcome a :class:`~auvopt.Trajectory` reports."""
        return SolverStats(solver=self.solver, return_status=self.return_status,
                           success=self.success, iterations=self.iterations,
                           solve_seconds=self.seconds, objective=self.objective)

    @classmethod
    def from_error(cls, w0: FloatArray, n_g: int, err: Exception, solver: str,
                   seconds: float = 0.0) -> SolveResult:
        """A solve that raised ``err``: :meth:`failed` with the error's first line."""
        return cls.failed(w0, n_g, f"error: {err}".splitlines()[0][:200], solver, seconds)

    @classmethod
    def failed(cls, w0: FloatArray, n_g: int, status: str, solver: str,
               seconds: float = 0.0) -> SolveResult:
        """A solve that returned nothing: the guess ``w0`` with zero multipliers (``n_g``
        constraints), ``success=False`` and ``status`` as the reason."""
        return cls(w=w0, lam_x=np.zeros_like(w0), lam_g=np.zeros(n_g), objective=float("nan"),
                   return_status=status, success=False, iterations=0, seconds=seconds,
                   solver=solver)


def _ipopt_options(max_iter: int, tol: float, warm: bool,
                   mu_strategy: str = "monotone") -> dict[str, Any]:
    """IPOPT's options; ``mu_strategy`` its barrier-parameter rule for a cold solve
    (IPOPT's default ``monotone`` is the library's: docs/models.md §8)."""
    opts: dict[str, Any] = {
        "print_time": False,
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "ipopt.max_iter": max_iter,
        "ipopt.tol": tol,
        "ipopt.acceptable_tol": max(1e-6, 100 * tol),
        "ipopt.acceptable_iter": 5,
        "ipopt.hessian_approximation": "exact",
        "ipopt.linear_solver": "mumps",
    }
    if not warm:  # a warm start has its own barrier settings below
        opts["ipopt.mu_strategy"] = mu_strategy
    else:  # re-solve from a neighbouring solution (docs/models.md §8: these paid off)
        opts.update({
            "ipopt.warm_start_init_point": "yes",
            "ipopt.mu_init": 1e-9,
            "ipopt.warm_start_bound_push": 1e-9,
            "ipopt.warm_start_bound_frac": 1e-9,
            "ipopt.warm_start_slack_bound_push": 1e-9,
            "ipopt.warm_start_slack_bound_frac": 1e-9,
            "ipopt.warm_start_mult_bound_push": 1e-9,
        })
    return opts


def _fatrop_options(max_iter: int, tol: float, equality: list[bool]) -> dict[str, Any]:
    return {
        "print_time": False,
        "structure_detection": "auto",
        "equality": equality,
        "fatrop.print_level": 0,
        "fatrop.max_iter": max_iter,
        "fatrop.tol": tol,
    }


#: iterations of a warm ``sqp-osqp`` re-solve: from a neighbouring solution it converges
#: in a few, else the caller falls back to IPOPT sooner
WARM_SQP_MAX_ITER = 15


@dataclass
class BuiltSolver:
    """A built solver and how its wall time is limited.

    Attributes
    ----------
    function : casadi.Function or SqpSolver
        The ``nlpsol`` Function, or our SQP (``sqp-osqp``), which keeps its own clock.
    name : str
        The back end (``"ipopt"``, ``"fatrop"``, ``"sqp-osqp"``).
    stop : StopAt or None
        Its iteration callback (IPOPT); None: a limited ``nlpsol`` solve runs in a child
        process (fatrop calls no callback). Not used by the SQP.
    upgrade : Upgrade or None
        IPOPT with its functions compiling to C in the background
        (:mod:`auvopt.nlp.compiled`): :func:`upgraded` swaps the compiled solver in.
    compile_opts : dict or None
        IPOPT in the virtual machine that may still be compiled (``AUVOPT_COMPILE=auto``):
        its ``nlpsol`` options, for the compiled twin.
    uses : int
        How often :func:`upgraded` handed it out.
    """

    function: ca.Function | SqpSolver
    name: str
    stop: StopAt | None
    upgrade: Upgrade | None = None
    compile_opts: dict[str, Any] | None = None
    uses: int = 0


#: ``AUVOPT_COMPILE=auto`` compiles a solver when it is handed out for this many solves:
#: a structure solved again and again (a sweep, a study, a re-plan loop) repays the
#: compile; a one-shot call would pay the C generation (0.06-0.25 s) and exit before the
#: compiler is done
COMPILE_AFTER = 3


def _ipopt(tr: Transcription, opts: dict[str, Any], stop: StopAt) -> BuiltSolver:
    """IPOPT in CasADi's virtual machine, or compiled (:mod:`auvopt.nlp.compiled`) when the
    NLP has no Python derivative callbacks: at once with ``AUVOPT_COMPILE=wait``, after
    ``COMPILE_AFTER`` uses with ``auto``."""
    vm = ca.nlpsol("auvopt_ipopt", "ipopt", tr.nlp, opts)
    if tr.derivatives:  # Python callbacks cannot be generated as C
        return BuiltSolver(vm, "ipopt", stop)
    mode = compile_mode()
    if mode == "auto":
        return BuiltSolver(vm, "ipopt", stop, compile_opts=opts)
    out = compiled_solver(vm, opts) if mode == "wait" else None
    return BuiltSolver(vm if out is None else cast(ca.Function, out), "ipopt", stop)


def _start_compile(solver: BuiltSolver) -> BuiltSolver:
    """``solver`` compiled from the disk cache, or with its background compile started."""
    opts, solver.compile_opts = solver.compile_opts, None
    out = compiled_solver(cast(ca.Function, solver.function), opts or {})
    if isinstance(out, Upgrade):
        solver.upgrade = out
        return solver
    return solver if out is None else BuiltSolver(out, solver.name, solver.stop)


def upgraded(solver: BuiltSolver) -> BuiltSolver:
    """``solver`` handed out once more: compiled from the disk cache or with its compile
    started at its ``COMPILE_AFTER``-th use, and its compiled twin once the background
    compile is over (the virtual machine's solver again when the compile failed)."""
    solver.uses += 1
    if solver.compile_opts is not None and solver.uses >= COMPILE_AFTER:
        solver = _start_compile(solver)
    if solver.upgrade is None or not solver.upgrade.done():
        return solver
    fn = solver.upgrade.solver()
    return BuiltSolver(solver.function if fn is None else fn, solver.name, solver.stop)


def build_solver(tr: Transcription, name: str, *, max_iter: int, tol: float,
                 warm: bool = False, equality: list[bool] | None = None) -> BuiltSolver:
    """The solver of back end ``name`` for this transcription: IPOPT and fatrop as CasADi
    ``nlpsol`` Functions (IPOPT with the transcription's own derivative functions where it
    has them, see :attr:`~auvopt.nlp.transcription.Transcription.derivatives`, else
    compiled to C where it can be, :mod:`auvopt.nlp.compiled`), ``sqp-osqp``
    as :class:`~auvopt.nlp.sqp.SqpSolver` (its derivatives and OSQP workspace built once
    per transcription; ``warm``: at most ``WARM_SQP_MAX_ITER`` iterations)."""
    ng = int(tr.nlp["g"].numel())
    if name == "fatrop":
        if equality is None:
            raise ValueError("fatrop needs the equality flags of the constraints")
        # fatrop derives its own stage-wise derivatives (it rejects jac_g / hess_lag)
        return BuiltSolver(ca.nlpsol("auvopt_fatrop", "fatrop", tr.nlp,
                                     _fatrop_options(max_iter, tol, equality)), name, None)
    if name == "ipopt":
        stop = StopAt(tr.n_w, ng, tr.n_params)
        opts = {**_ipopt_options(max_iter, tol, warm), **tr.derivatives}
        env = tr.structure.extras.environment
        if env is not None and env.reaches_surface:
            # IPOPT relaxes every bound by 1e-8 of its scaled size: a path that hugs a
            # coast at the surface then sits 1e-8 L above it and, its depth clipped to 0,
            # 1e-8 L below the floor there (44 um for a 4.4 km leg). Exact bounds here.
            opts["ipopt.bound_relax_factor"] = 0.0
        return _ipopt(tr, {**opts, "iteration_callback": stop}, stop)
    if name == "sqp-osqp":
        from auvopt.nlp.sqp import SqpSettings, sqp_solver

        limit = min(max_iter, WARM_SQP_MAX_ITER) if warm else max_iter
        return BuiltSolver(sqp_solver(tr, SqpSettings(limit, tol)), name, None)
    raise ValueError(f"unknown solver back end {name!r}")


def _status_text(stats: dict[str, Any]) -> str:
    """The solver's status as words (fatrop reports a number; CasADi's unified status
    names it)."""
    raw = str(stats.get("return_status", "unknown"))
    if raw.lstrip("-").isdigit() and "unified_return_status" in stats:
        return f"{stats['unified_return_status']} ({raw})"
    return raw


def _run(fn: ca.Function, name: str, args: dict[str, Any]) -> SolveResult:
    """One call of the ``nlpsol`` Function and its statistics."""
    t0 = time.perf_counter()
    try:
        out = fn(**args)
    except RuntimeError as err:  # CasADi raises RuntimeError on evaluation failures
        return SolveResult.from_error(args["x0"], len(args["lbg"]), err, name,
                                      time.perf_counter() - t0)
    seconds = time.perf_counter() - t0
    stats = fn.stats()
    return SolveResult(
        w=np.asarray(out["x"], dtype=float).ravel(),
        lam_x=np.asarray(out["lam_x"], dtype=float).ravel(),
        lam_g=np.asarray(out["lam_g"], dtype=float).ravel(),
        objective=float(out["f"]),
        return_status=_status_text(stats),
        success=bool(stats.get("success", False)),
        iterations=int(stats.get("iter_count", 0)),
        seconds=seconds,
        solver=name,
    )


def _run_sqp(sqp: SqpSolver, name: str, w0: FloatArray, p: FloatArray, b: Bounds,
             lam_x0: FloatArray | None, lam_g0: FloatArray | None, limit: float,
             stopped: str) -> SolveResult:
    """One SQP solve in this process: it checks its own clock every iteration and gives
    OSQP the time left."""
    from auvopt.nlp.sqp.method import Problem

    t0 = time.perf_counter()
    prob = Problem(np.asarray(p, dtype=float), b.lbx, b.ubx, b.lbg, b.ubg)
    try:
        out = sqp(np.asarray(w0, dtype=float), prob, lam_x0, lam_g0,
                  time.monotonic() + limit)
    except (RuntimeError, ValueError) as err:  # CasADi's evaluation errors, OSQP's set-up
        return SolveResult.from_error(w0, len(b.lbg), err, name, time.perf_counter() - t0)
    seconds = time.perf_counter() - t0
    if out.stopped:
        return SolveResult.failed(out.w, len(b.lbg), stopped, name, seconds)
    return SolveResult(w=out.w, lam_x=out.lam_x, lam_g=out.lam_g, objective=out.objective,
                       return_status=out.status, success=out.success,
                       iterations=out.iterations, seconds=seconds, solver=name)


def solve(solver: BuiltSolver, name: str, w0: FloatArray, p: FloatArray, b: Bounds,
          lam_x0: FloatArray | None = None, lam_g0: FloatArray | None = None, *,
          limit: float = math.inf) -> SolveResult:
    """Run a built solver once within ``limit`` seconds of wall time; never raises for a
    solver failure (see ``success``).

    An initial guess that is not finite is not run (some back ends never return from
    one); a solver that raises (CasADi's ``RuntimeError`` on an evaluation failure) is a
    failed solve, not a crash; a solve stopped at its limit reports
    :data:`WALL_TIME_STATUS`.
    """
    if not np.all(np.isfinite(w0)):
        return SolveResult.failed(w0, len(b.lbg), "not run: the initial guess is not finite",
                                  name)
    args: dict[str, Any] = {"x0": w0, "p": p, "lbx": b.lbx, "ubx": b.ubx,
                            "lbg": b.lbg, "ubg": b.ubg}
    if lam_x0 is not None:
        args["lam_x0"] = lam_x0
    if lam_g0 is not None:
        args["lam_g0"] = lam_g0
    stopped = f"{WALL_TIME_STATUS} of {limit:.3g} s"
    fn = solver.function
    sqp = sys.modules.get("auvopt.nlp.sqp")  # imported when an SQP is built, else none exists
    if sqp is not None and isinstance(fn, sqp.SqpSolver):
        return _run_sqp(fn, name, w0, p, b, lam_x0, lam_g0, limit, stopped)
    fn = cast(ca.Function, fn)
    if solver.stop is not None:
        solver.stop.arm(limit)
        res = _run(fn, name, args)
        if solver.stop.tripped:
            return SolveResult.failed(res.w, len(b.lbg), stopped, name, res.seconds)
        return res
    t0 = time.perf_counter()
    try:
        out = call_with_limit(lambda: _run(fn, name, args), limit)
    except RuntimeError as err:
        return SolveResult.from_error(w0, len(b.lbg), err, name, time.perf_counter() - t0)
    if out is None:
        return SolveResult.failed(w0, len(b.lbg), stopped, name, time.perf_counter() - t0)
    return out
