"""Wall-time limits of the solver back ends.

IPOPT calls an iteration callback after every iteration: :class:`StopAt` stops it once
the clock passes its deadline (IPOPT then reports ``User_Requested_Stop``). Our SQP
(:mod:`auvopt.nlp.sqp`) checks the deadline itself and gives OSQP the time left. fatrop
calls no callback, so its solves run in a forked child process (:func:`call_with_limit`)
that is killed at the deadline; where the platform cannot fork, or in a daemonic process
(which may have no children: a Dask worker's), they run in this process without a limit.
"""

from __future__ import annotations

import math
import multiprocessing
import time
from collections.abc import Callable
from typing import Any, TypeVar

import casadi as ca

__all__ = ["CAN_FORK", "StopAt", "call_with_limit", "can_limit", "remaining"]

T = TypeVar("T")

#: whether a solve can run in a child process that is killed at its deadline
CAN_FORK = "fork" in multiprocessing.get_all_start_methods()


def remaining(deadline: float) -> float:
    """Seconds left until ``deadline`` (a ``time.monotonic()`` value), >= 0."""
    return max(0.0, deadline - time.monotonic())


class StopAt(ca.Callback):
    """An ``nlpsol`` iteration callback that asks the solver to stop once
    ``time.monotonic()`` passes ``deadline``; ``tripped`` says whether it did.

    Parameters
    ----------
    nx, ng, np_ : int
        Sizes of the NLP's variables, constraints and parameters.
    """

    def __init__(self, nx: int, ng: int, np_: int) -> None:
        ca.Callback.__init__(self)
        self._sizes = {"x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "lam_p": np_, "f": 1}
        self.deadline = math.inf
        self.tripped = False
        self.construct("auvopt_stop_at", {})

    def get_n_in(self) -> int:
        return int(ca.nlpsol_n_out())

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return str(ca.nlpsol_out(i))

    def get_name_out(self, i: int) -> str:
        return "stop"

    def get_sparsity_in(self, i: int) -> Any:
        n = self._sizes.get(str(ca.nlpsol_out(i)))
        return ca.Sparsity(0, 0) if n is None else ca.Sparsity.dense(n)

    def eval(self, arg: Any) -> list[int]:
        if time.monotonic() > self.deadline:
            self.tripped = True
            return [1]
        return [0]

    def arm(self, seconds: float) -> None:
        """Stop the next solve after ``seconds`` from now."""
        self.deadline = time.monotonic() + seconds
        self.tripped = False


def _child(conn: Any, fn: Callable[[], Any]) -> None:  # pragma: no cover - in the child
    conn.send(fn())
    conn.close()


def can_limit() -> bool:
    """Whether :func:`call_with_limit` can stop a call at its deadline here (a forked
    child; not in a daemonic process such as a Dask worker, which may have none)."""
    return CAN_FORK and not multiprocessing.current_process().daemon


def call_with_limit(fn: Callable[[], T], seconds: float) -> T | None:
    """``fn()`` run in a forked child process, its (picklable) result sent back; None when
    it has not returned within ``seconds`` (the child is then killed). Without fork, in a
    daemonic process, or with an infinite limit, ``fn()`` runs here."""
    if not can_limit() or not math.isfinite(seconds):
        return fn()
    ctx = multiprocessing.get_context("fork")
    receive, send = ctx.Pipe(duplex=False)
    child = ctx.Process(target=_child, args=(send, fn), daemon=True)
    child.start()
    send.close()
    try:
        if receive.poll(seconds):
            try:
                out: T = receive.recv()
                return out
            except EOFError:  # the child died without a result
                raise RuntimeError(f"the solver's process ended without a result "
                                   f"(exit code {child.exitcode})") from None
        return None
    finally:
        if child.is_alive():
            child.kill()
        child.join(1.0)
        receive.close()
