"""Wall-time limits of the solver back ends.

IPOPT calls an iteration callback after every iteration: :class:`StopAt` stops it once
the clock passes its deadline (IPOPT then reports ``User_Requested_Stop``). Our SQP
(:mod:`auvopt.nlp.sqp`) checks the deadline itself and gives OSQP the time left. fatrop
calls no callback, so its solves run in a forked child process (:func:`call_with_limit`)
that is killed at the deadline. The child is forked with ``os.fork`` itself, not a
``multiprocessing.Process``, so that a daemonic process (a Dask worker's) bounds it
too; the child also ends itself ``ORPHAN_GRACE`` seconds after its deadline, so a parent
killed before it could kill the child leaves no solver running. Only where the platform
cannot fork does the solve run in this process, without a limit.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
import os
import signal
import time
import traceback
import warnings
from collections.abc import Callable
from typing import Any, TypeVar

import casadi as ca

__all__ = ["CAN_FORK", "ORPHAN_GRACE", "StopAt", "call_with_limit", "remaining"]

T = TypeVar("T")

#: whether a solve can run in a child process that is killed at its deadline (in a
#: daemonic process too: the child is forked with ``os.fork`` itself)
CAN_FORK = hasattr(os, "fork") and "fork" in multiprocessing.get_all_start_methods()
#: seconds past its deadline after which a limited call's child ends itself (SIGALRM)
ORPHAN_GRACE = 10.0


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


def _child(receive: Any, send: Any, fn: Callable[[], Any], lifetime: float
           ) -> None:  # pragma: no cover - runs in the forked child
    """Send ``fn()`` back and exit; the default SIGALRM action ends the child after
    ``lifetime`` seconds whatever it is doing (in C code too)."""
    code = 1
    try:
        receive.close()
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
        signal.setitimer(signal.ITIMER_REAL, lifetime)
        send.send(fn())
        code = 0
    except BaseException:  # the parent sees no result: its message names the exit code
        traceback.print_exc()
    finally:
        os._exit(code)


def _reap(pid: int) -> str:
    """Kill the child ``pid`` if it still runs, wait for it, and say how it ended."""
    with contextlib.suppress(ProcessLookupError):  # gone already: nothing to kill
        os.kill(pid, signal.SIGKILL)
    try:
        _, status = os.waitpid(pid, 0)
    except ChildProcessError:  # reaped already (SIGCHLD ignored): its status is lost
        return "exit status unknown"
    if os.WIFSIGNALED(status):
        return f"signal {os.WTERMSIG(status)}"
    return f"exit code {os.WEXITSTATUS(status)}"


def call_with_limit(fn: Callable[[], T], seconds: float) -> T | None:
    """``fn()`` run in a forked child process, its (picklable) result sent back; None when
    it has not returned within ``seconds`` (the child is then killed). Without fork, or
    with an infinite limit, ``fn()`` runs here.

    Raises
    ------
    RuntimeError
        The child ended without a result (an exception in ``fn``, printed by the child,
        or a signal).
    """
    if not CAN_FORK or not math.isfinite(seconds):
        return fn()
    receive, send = multiprocessing.Pipe(duplex=False)
    with warnings.catch_warnings():
        # Python >= 3.12 warns on fork in a threaded process (a Dask worker's): the child
        # only runs the solver, sends the result and leaves by os._exit (multiprocessing's
        # fork context, used before, does the same fork)
        warnings.filterwarnings("ignore", "This process .* is multi-threaded",
                                DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # pragma: no cover - the child never returns from _child
        _child(receive, send, fn, seconds + ORPHAN_GRACE)
    send.close()
    try:
        if not receive.poll(seconds):
            return None
        with contextlib.suppress(EOFError):  # EOF: the child died without a result
            out: T = receive.recv()
            return out
    finally:
        ended = _reap(pid)
        receive.close()
    raise RuntimeError(f"the solver's process ended without a result ({ended})")
