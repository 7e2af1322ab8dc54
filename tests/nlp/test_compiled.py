"""IPOPT with its NLP functions compiled to C (:mod:`auvopt.nlp.compiled`).

The test session runs with ``AUVOPT_COMPILE=off`` (``tests/conftest.py``); these tests
turn it on with a temporary cache directory and a small grid (a compile of about a
second). The compiler is wrapped in a script that counts its calls.
"""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

import auvopt
from auvopt import Environment, Waypoint
from auvopt.nlp import compiled
from auvopt.nlp.instance import Instance, make_instance
from auvopt.nlp.options import Objective, PlanOptions
from auvopt.nlp.planner import Planner
from auvopt.nlp.solvers import (
    COMPILE_AFTER,
    WALL_TIME_STATUS,
    BuiltSolver,
    SolveResult,
    solve,
)
from auvopt.nlp.transcription import Transcription

MISSION = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(200.0, 15.0, 0.0, 40.0)]
OPTS = PlanOptions(grid=6)
CC = shutil.which("cc") or shutil.which("gcc")
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler")


@pytest.fixture
def cache(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Path:
    """A fresh cache directory; ``AUVOPT_COMPILE=wait``; ``$CC`` a script that logs each
    call to ``calls`` and runs the real compiler."""
    monkeypatch.setenv("AUVOPT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("AUVOPT_COMPILE", "wait")
    _script(monkeypatch, tmp_path, f'echo x >> "{tmp_path}/calls"\nexec "{CC}" "$@"')
    return tmp_path


def _script(monkeypatch: pytest.MonkeyPatch, where: Path, body: str) -> None:
    path = where / "fake_cc"
    path.write_text(f"#!/bin/sh\n{body}\n")
    path.chmod(0o755)
    monkeypatch.setenv("CC", str(path))


def _calls(where: Path) -> int:
    log = where / "calls"
    return len(log.read_text().splitlines()) if log.exists() else 0


def _built(planner: Planner, environment: Environment | None = None
           ) -> tuple[Transcription, BuiltSolver, Instance]:
    remus = auvopt.load_vehicle("remus")
    prep = planner.prepare(remus, MISSION, Objective.ENERGY, OPTS, environment)[0]
    tr = planner.built(prep.structure).transcription
    inst = make_instance(tr, remus, prep.waypoints, prep.baseline, prep.phases,
                         Objective.ENERGY, 0.0)
    equality = list(np.asarray(inst.bounds.lbg == inst.bounds.ubg))
    _, built = planner.solver(prep.structure, OPTS, False, equality)
    return tr, built, inst


def _solve(planner: Planner) -> tuple[BuiltSolver, SolveResult]:
    _, built, inst = _built(planner)
    return built, solve(built, "ipopt", inst.w0, inst.p, inst.bounds)


@pytest.fixture(scope="module")
def reference() -> SolveResult:
    """The solve in CasADi's virtual machine (the session's ``AUVOPT_COMPILE=off``)."""
    built, res = _solve(Planner())
    assert not compiled.is_compiled(built.function)
    return res


def _same(res: SolveResult, ref: SolveResult) -> None:
    assert res.success and res.iterations == ref.iterations
    assert res.objective == pytest.approx(ref.objective, rel=1e-9, abs=1e-12)
    np.testing.assert_allclose(res.w, ref.w, rtol=1e-9, atol=1e-9)


@needs_cc
@pytest.mark.compile
def test_compiled_solve_is_the_virtual_machines(cache: Path, reference: SolveResult) -> None:
    built, res = _solve(Planner())
    assert compiled.is_compiled(built.function)
    assert _calls(cache) == 1
    _same(res, reference)
    _, _, inst = _built(Planner())  # the wall-time limit still stops it
    stopped = solve(built, "ipopt", inst.w0, inst.p, inst.bounds, limit=0.0)
    assert stopped.return_status.startswith(WALL_TIME_STATUS)
    again, res2 = _solve(Planner())  # a new planner: the library from the disk cache
    assert compiled.is_compiled(again.function)
    assert _calls(cache) == 1
    _same(res2, reference)


@needs_cc
@pytest.mark.compile
def test_background_compile_is_swapped_in(cache: Path, monkeypatch: pytest.MonkeyPatch,
                                          reference: SolveResult) -> None:
    monkeypatch.setenv("AUVOPT_COMPILE", "auto")
    planner = Planner()
    for _ in range(COMPILE_AFTER - 1):  # too few solves to repay a compile
        first, res = _solve(planner)
        assert not compiled.is_compiled(first.function) and first.upgrade is None
        _same(res, reference)
    assert _calls(cache) == 0
    first, res = _solve(planner)  # the compile starts in the background
    assert not compiled.is_compiled(first.function) and first.upgrade is not None
    _same(res, reference)
    assert first.upgrade.wait(60.0)
    built, res = _solve(planner)
    assert compiled.is_compiled(built.function) and built.upgrade is None
    assert built.stop is first.stop
    _same(res, reference)
    assert _calls(cache) == 1


def test_full_queue_stays_in_the_virtual_machine(cache: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("AUVOPT_COMPILE", "auto")
    monkeypatch.setattr(compiled, "MAX_QUEUED", 0)
    planner = Planner()
    for _ in range(COMPILE_AFTER):
        built = _built(planner)[1]
    assert built.upgrade is None and not compiled.is_compiled(built.function)
    assert _calls(cache) == 0


@pytest.mark.parametrize("body", [
    "exit 1",                                              # a compile error
    'for a; do o="$a"; done; echo junk > "$o"',            # a library that does not load
    "exec sleep 5",                                           # timed out
])
def test_failed_compile_falls_back(cache: Path, monkeypatch: pytest.MonkeyPatch,
                                   capfd: pytest.CaptureFixture[str], body: str,
                                   reference: SolveResult) -> None:
    _script(monkeypatch, cache, body)
    monkeypatch.setattr(compiled, "TIMEOUT_S", 0.5)
    built, res = _solve(Planner())
    assert not compiled.is_compiled(built.function)
    _same(res, reference)
    assert capfd.readouterr() == ("", "")
    assert not [p for p in (cache / "cache").iterdir() if p.name.startswith(".tmp-")]


def test_old_temporary_files_are_removed(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _script(monkeypatch, cache, "exit 1")
    folder = cache / "cache"
    folder.mkdir()
    old, new = folder / ".tmp-old.so", folder / ".tmp-new.so"
    for f in (old, new):
        f.write_text("")
    stale = time.time() - 3 * compiled.TIMEOUT_S
    os.utime(old, (stale, stale))
    _built(Planner())
    assert not old.exists() and new.exists()


def test_no_compiler_falls_back(cache: Path, monkeypatch: pytest.MonkeyPatch,
                                reference: SolveResult) -> None:
    monkeypatch.setenv("CC", "/nonexistent")
    assert compiled.compiler() is None
    built, res = _solve(Planner())
    assert not compiled.is_compiled(built.function)
    _same(res, reference)
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", str(cache))  # no cc, no gcc
    assert compiled.compiler() is None
    assert not compiled.is_compiled(_solve(Planner())[0].function)


def test_unwritable_cache_falls_back(cache: Path, monkeypatch: pytest.MonkeyPatch,
                                     reference: SolveResult) -> None:
    (cache / "file").write_text("")
    monkeypatch.setenv("AUVOPT_CACHE_DIR", str(cache / "file" / "nlp"))
    built, res = _solve(Planner())
    assert not compiled.is_compiled(built.function)
    _same(res, reference)
    assert _calls(cache) == 0


def test_off_and_custom_derivatives_stay_in_the_virtual_machine(
        cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    profile = auvopt.DepthProfileCurrent([0.0, 20.0, 100.0], [0.1, 0.2, 0.3], [0.0, 0.0, 0.0])
    tr, built, _ = _built(Planner(), Environment(current=profile))
    assert tr.derivatives and not compiled.is_compiled(built.function)
    monkeypatch.setenv("AUVOPT_COMPILE", "off")
    assert not compiled.is_compiled(_built(Planner())[1].function)
    monkeypatch.setenv("AUVOPT_COMPILE", "no such mode")
    assert compiled.compile_mode() == "off"
    assert _calls(cache) == 0


def test_cache_directory(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("AUVOPT_CACHE_DIR", str(tmp_path / "own"))
    assert compiled.cache_dir() == tmp_path / "own"
    monkeypatch.delenv("AUVOPT_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert compiled.cache_dir() == tmp_path / "auvopt" / "nlp"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path))
    assert compiled.cache_dir() == tmp_path / ".cache" / "auvopt" / "nlp"
    monkeypatch.delenv("AUVOPT_COMPILE", raising=False)
    assert compiled.compile_mode() == "auto"
