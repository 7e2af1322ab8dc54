"""Every back end has a wall-time limit (``max_wall_time``): a solve that reaches it stops,
the tries not yet made are skipped, and the call returns a verified fallback or a
SolverError that says so (docs/models.md §6)."""

from __future__ import annotations

import dataclasses
import math
import os
import time
from typing import Any

import numpy as np
import pytest

import auvopt
import auvopt.nlp.planner as nlp_planner
import auvopt.verify
from auvopt import Waypoint
from auvopt.nlp.clock import CAN_FORK, call_with_limit
from auvopt.nlp.instance import make_instance
from auvopt.nlp.solvers import WALL_TIME_STATUS, solve

PAPER = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(200.0, 15.0, 0.0, 40.0)]


def _hanging(monkeypatch: pytest.MonkeyPatch, seconds: float) -> None:
    """Every solver call sleeps ``seconds`` and calls no iteration callback."""
    real = nlp_planner.Planner.solver

    def solver(self: Any, *args: Any, **kwargs: Any) -> Any:
        tr, built = real(self, *args, **kwargs)

        def hang(**_: Any) -> Any:
            time.sleep(seconds)
            raise RuntimeError("the hang was not cut off")

        return tr, dataclasses.replace(built, function=hang, stop=None)

    monkeypatch.setattr(nlp_planner.Planner, "solver", solver)


@pytest.mark.skipif(not CAN_FORK, reason="a limited solve runs in a forked process")
def test_a_hanging_back_end_is_cut_off(monkeypatch: pytest.MonkeyPatch) -> None:
    _hanging(monkeypatch, 60.0)
    typhoon = auvopt.load_vehicle("typhoon")
    start = time.monotonic()
    with pytest.warns(auvopt.PlanWarning, match="falling back to the baseline"):
        traj = auvopt.plan(typhoon, PAPER, max_wall_time=1.0)
    elapsed = time.monotonic() - start
    assert elapsed < 10.0, elapsed  # the limit, the fallback's check, no 60 s hang
    assert str(traj.status) == "baseline_fallback"
    assert WALL_TIME_STATUS in traj.message


@pytest.mark.skipif(not CAN_FORK, reason="a limited solve runs in a forked process")
def test_tries_after_the_limit_are_not_made(monkeypatch: pytest.MonkeyPatch) -> None:
    """A glider transit has three guesses; the first solve hangs past the limit, so the
    other two are skipped and said so, and a verified guess stands in."""
    _hanging(monkeypatch, 60.0)
    glider = auvopt.load_vehicle("seaglider")
    wps = [Waypoint(0.0, 0.0, 0.0, 274.249), Waypoint(12249.408, -1747.627, -581.479, 298.123)]
    start = time.monotonic()
    with pytest.warns(auvopt.PlanWarning):
        traj = auvopt.plan(glider, wps, max_wall_time=1.0)
    assert time.monotonic() - start < 10.0
    assert str(traj.status) == "baseline_fallback" and traj.planner == "sawtooth"
    assert WALL_TIME_STATUS in traj.message
    assert "tries not made: the wall-time limit of 1 s" in traj.message
    assert auvopt.verify.verify(glider, traj, wps).passed


@pytest.mark.parametrize("back_end", ["ipopt", "sqp-osqp", "fatrop"])
def test_a_solve_stops_at_its_limit(back_end: str) -> None:
    """A limit far below the solve's time: IPOPT and sqp-osqp stop at their next
    iteration, fatrop's process is killed."""
    if back_end == "fatrop" and not CAN_FORK:
        pytest.skip("a limited fatrop solve runs in a forked process")
    remus = auvopt.load_vehicle("remus")
    wps = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(300.0, 200.0, 50.0, 60.0),
           Waypoint(700.0, -100.0, 300.0, 20.0)]
    planner = nlp_planner.Planner()
    opts = auvopt.PlanOptions(grid=300, solver=back_end)
    prep = planner.prepare(remus, wps, auvopt.Objective.ENERGY, opts)[0]
    tr = planner.built(prep.structure).transcription
    inst = make_instance(tr, remus, prep.waypoints, prep.baseline, prep.phases,
                         auvopt.Objective.ENERGY, 0.0)
    equality = list(np.asarray(inst.bounds.lbg == inst.bounds.ubg))
    _, built = planner.solver(prep.structure, opts, False, equality)
    start = time.monotonic()
    res = solve(built, back_end, inst.w0, inst.p, inst.bounds, limit=0.05)
    assert time.monotonic() - start < 5.0
    assert not res.success and WALL_TIME_STATUS in res.return_status, res.return_status


def test_an_exhausted_budget_with_no_fallback_is_a_solver_error(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """155 s is too early for the Typhoon's rules (159.8 s): no fallback; the error says
    the limit was reached."""
    _hanging(monkeypatch, 60.0)
    typhoon = auvopt.load_vehicle("typhoon")
    start = time.monotonic()
    with pytest.raises(auvopt.SolverError) as err:
        auvopt.plan(typhoon, [PAPER[0], PAPER[1].at(155.0)], max_wall_time=1.0)
    assert time.monotonic() - start < 10.0
    assert "wall-time limit" in str(err.value)


def test_call_with_limit_returns_or_gives_up() -> None:
    assert call_with_limit(lambda: 42, 5.0) == 42
    assert call_with_limit(lambda: 7, math.inf) == 7  # no limit: runs here
    if CAN_FORK:
        start = time.monotonic()
        assert call_with_limit(lambda: time.sleep(30), 0.5) is None
        assert time.monotonic() - start < 5.0


@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, "60", True])
def test_max_wall_time_must_be_positive(value: object) -> None:
    with pytest.raises(auvopt.InvalidInput, match="max_wall_time"):
        auvopt.PlanOptions(max_wall_time=value)  # type: ignore[arg-type]


def test_no_fatrop_retry_where_its_wall_time_cannot_be_bounded(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """fatrop's wall time is bounded only by a forked child: where none can be forked
    ``plan`` does not retry with it after IPOPT's local verdict of infeasibility (when a
    daemonic process could not fork, it ran for 1.8 h in a soak's Dask worker); an
    iteration limit still gets the SQP."""
    from auvopt.nlp import tries

    local = ["the baseline guess failed: ipopt returned 'Infeasible_Problem_Detected'"]
    both = [*local, "the far side failed: ipopt returned 'Maximum_Iterations_Exceeded'"]
    monkeypatch.setattr(tries, "CAN_FORK", True)
    assert tries.other_back_end("ipopt", local) == "fatrop"
    monkeypatch.setattr(tries, "CAN_FORK", False)
    assert tries.other_back_end("ipopt", local) is None
    assert tries.other_back_end("ipopt", both) == "sqp-osqp"
    assert tries.other_back_end("fatrop", local) == "ipopt"


def _in_daemon(task: Any) -> Any:
    """``task()`` run in a daemonic process (as in a Dask worker), its result sent back."""
    import multiprocessing

    ctx = multiprocessing.get_context("fork")
    receive, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=lambda: send.send(task()), daemon=True)
    proc.start()
    try:
        assert receive.poll(60.0), "the daemonic process did not answer"
        return receive.recv()
    finally:
        proc.kill()
        proc.join(5.0)


@pytest.mark.skipif(not CAN_FORK, reason="a limited solve runs in a forked process")
def test_a_daemonic_process_bounds_its_calls_too() -> None:
    """A daemonic process may not start a multiprocessing child; the limit forks one
    itself, so a call in a Dask worker stops at its deadline."""
    import multiprocessing

    def task() -> tuple[bool, Any, float]:
        start = time.monotonic()
        out = call_with_limit(lambda: time.sleep(30), 0.5)
        return multiprocessing.current_process().daemon, out, time.monotonic() - start

    daemon, out, seconds = _in_daemon(task)
    assert daemon and out is None and seconds < 5.0
    assert _in_daemon(lambda: call_with_limit(lambda: 6 * 7, 5.0)) == 42


def _gone(pid: int) -> bool:
    """Whether process ``pid`` has ended (a zombie that nobody reaps counts as ended)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] == "Z"
    except FileNotFoundError:
        return True


@pytest.mark.skipif(not (CAN_FORK and os.path.isdir("/proc")),
                    reason="a forked child, watched through /proc")
def test_a_child_whose_parent_was_killed_ends_itself(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Any) -> None:
    """The parent is killed (SIGKILL) while its limited call runs: the child it forked
    cannot be killed at the deadline any more, and ends itself ``ORPHAN_GRACE`` after."""
    import multiprocessing
    import signal

    from auvopt.nlp import clock

    monkeypatch.setattr(clock, "ORPHAN_GRACE", 0.5)
    pidfile = tmp_path / "child.pid"

    def hang() -> None:
        pidfile.write_text(str(os.getpid()))
        time.sleep(60)

    parent = multiprocessing.get_context("fork").Process(
        target=lambda: call_with_limit(hang, 1.0), daemon=True)
    parent.start()
    deadline = time.monotonic() + 30.0
    while not pidfile.exists() or not pidfile.read_text():
        assert time.monotonic() < deadline, "the child never started"
        time.sleep(0.05)
    os.kill(parent.pid, signal.SIGKILL)  # type: ignore[arg-type]
    parent.join(5.0)
    child = int(pidfile.read_text())
    while not _gone(child) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _gone(child), f"the orphaned child {child} still runs"
