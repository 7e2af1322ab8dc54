"""IPOPT's NLP functions compiled to C and kept in a disk cache.

CasADi evaluates the functions of an ``nlpsol`` (objective, constraints, their
derivatives) in its virtual machine; the same functions generated as C and compiled into
a shared library make an IPOPT solve 3-8 % faster (``benchmarks/compiled.py``)
with the same iterates. The library is named by the SHA-256 of its C source, the CasADi
version and the compiler command, and kept in :func:`cache_dir`, so a structure is
compiled once per machine, not once per process.

The environment variable ``AUVOPT_COMPILE`` chooses when (:func:`compile_mode`):
``auto`` (default) compiles a solver in a background thread from its third solve on
(``auvopt.nlp.solvers.COMPILE_AFTER``) while the solves use the virtual machine,
``wait`` compiles at once (tests, benchmarks), ``off`` never compiles. Any failure
(no compiler, a compile error or timeout, an unwritable cache, a library that does not
load) leaves the virtual machine in use, logged at debug level only.

Only CasADi-free work (the compiler's process, file moves) runs in the background thread:
CasADi releases the GIL, and its objects must stay on the thread that owns them.
"""

from __future__ import annotations

import atexit
import contextlib
import hashlib
import logging
import os
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca

__all__ = ["COMPILE_FLAGS", "MODES", "Upgrade", "cache_dir", "compile_mode", "compiled_solver",
           "compiler", "is_compiled"]

log = logging.getLogger(__name__)

#: values of ``AUVOPT_COMPILE``
MODES = ("auto", "off", "wait")
#: -O1: the solve of -Os in two thirds of its compile time; -O0 gives half the gain
COMPILE_FLAGS = ("-fPIC", "-shared", "-O1")
#: above this many characters of C, -O0: gcc's -O1 time grows much faster than the source
#: (0.75 MB: 6 s, 1.8 MB: 150 s and 1.8 GB of memory; -O0: 2 s and 5 s)
O1_MAX_CHARS = 1_200_000
LARGE_FLAGS = ("-fPIC", "-shared", "-O0")
#: seconds a compile may take before it is given up
TIMEOUT_S = 120.0
_SUFFIX = ".dll" if sys.platform == "win32" else ".so"


def compile_mode() -> str:
    """``AUVOPT_COMPILE`` (``auto`` when unset; an unknown value means ``off``)."""
    raw = os.environ.get("AUVOPT_COMPILE", "").strip().lower() or "auto"
    if raw not in MODES:
        log.debug("AUVOPT_COMPILE=%r is not one of %s: not compiling", raw, MODES)
        return "off"
    return raw


def cache_dir() -> Path:
    """``$AUVOPT_CACHE_DIR``, else ``$XDG_CACHE_HOME/auvopt/nlp``, else
    ``~/.cache/auvopt/nlp``."""
    own = os.environ.get("AUVOPT_CACHE_DIR")
    if own:
        return Path(own).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "auvopt" / "nlp"


def compiler() -> list[str] | None:
    """The C compiler command: ``$CC`` (split like a shell word list) if set, else ``cc``
    or ``gcc`` on the PATH; None when it cannot be found."""
    cc = os.environ.get("CC", "").strip()
    if cc:
        words = shlex.split(cc)
        found = shutil.which(words[0])
        return [found, *words[1:]] if found else None
    found = shutil.which("cc") or shutil.which("gcc")
    return [found] if found else None


@dataclass(frozen=True)
class Source:
    """The C of one solver's functions and the library it compiles to."""

    text: str
    command: tuple[str, ...]
    library: Path


def _c_source(solver: ca.Function) -> str:
    """The C of the ``nlpsol``'s oracle and every function it derived from it (what
    ``generate_dependencies`` writes, without writing to the working directory)."""
    gen = ca.CodeGenerator("auvopt_nlp.c", {"with_header": False})
    gen.add(solver.oracle())
    for name in solver.get_function():
        gen.add(solver.get_function(name))
    return str(gen.dump())


def source(solver: ca.Function) -> Source | None:
    """The C source and cache path for ``solver``; None without a compiler or when CasADi
    cannot generate it."""
    cc = compiler()
    if cc is None:
        log.debug("no C compiler: the NLP stays in CasADi's virtual machine")
        return None
    try:
        text = _c_source(solver)
    except RuntimeError as err:
        log.debug("no C for the NLP: %s", err)
        return None
    command = (*cc, *(COMPILE_FLAGS if len(text) <= O1_MAX_CHARS else LARGE_FLAGS))
    digest = hashlib.sha256("\0".join(
        (text, str(getattr(ca, "__version__", "")), *command)).encode()).hexdigest()
    return Source(text, command, cache_dir() / f"nlp_{digest[:40]}{_SUFFIX}")


def build(src: Source) -> bool:
    """Compile ``src`` into its library unless it exists; whether it exists after.

    The compiler writes a temporary file in the cache directory that is then renamed over
    the library: processes compiling the same source at once each leave a whole file.
    """
    if src.library.exists():
        return True
    tmp: str | None = None
    try:
        src.library.parent.mkdir(parents=True, exist_ok=True)
        _sweep(src.library.parent)
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=_SUFFIX, dir=src.library.parent)
        os.close(fd)
        _TEMPS.add(tmp)
        code, err = _compile([*src.command, "-x", "c", "-", "-o", tmp], src.text)
        if code != 0:
            log.debug("compile failed (%d): %s", code, err.decode(errors="replace")[:2000])
            return False
        os.replace(tmp, src.library)
        _TEMPS.discard(tmp)
        tmp = None
        return True
    except (OSError, subprocess.SubprocessError) as err:  # no cache dir, no process, timeout
        log.debug("compile failed: %s", err)
        return False
    finally:
        if tmp is not None:
            _TEMPS.discard(tmp)
            with contextlib.suppress(OSError):
                os.unlink(tmp)


_RUNNING: set[subprocess.Popen[bytes]] = set()  # compilers to stop when Python exits
_TEMPS: set[str] = set()  # and their temporary files to remove


def _kill(proc: subprocess.Popen[bytes]) -> None:
    """Kill a compiler and its children (it runs in a session of its own: a killed ``cc``
    leaves ``cc1`` running)."""
    if os.name == "posix":
        with contextlib.suppress(OSError):
            os.killpg(proc.pid, signal.SIGKILL)
    with contextlib.suppress(OSError):
        proc.kill()


@atexit.register
def _stop_compilers() -> None:
    """At exit, a background compile's result would never be used by this process."""
    for proc in list(_RUNNING):
        _kill(proc)
    for tmp in list(_TEMPS):
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def _compile(command: list[str], text: str) -> tuple[int, bytes]:
    """Run the compiler on ``text``: its exit code and error output; killed (with its
    children) after :data:`TIMEOUT_S`."""
    proc = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=os.name == "posix")
    _RUNNING.add(proc)
    try:
        _, err = proc.communicate(text.encode(), timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        _kill(proc)
        proc.communicate()
        raise
    finally:
        _RUNNING.discard(proc)
    return proc.returncode, err


def _sweep(folder: Path) -> None:
    """Remove temporary files older than two timeouts (left by a process that was killed
    while it compiled; a live compile's file is younger)."""
    now = time.time()
    for tmp in folder.glob(".tmp-*"):
        with contextlib.suppress(OSError):
            if now - tmp.stat().st_mtime > 2 * TIMEOUT_S:
                tmp.unlink()


def load(library: Path, opts: dict[str, Any]) -> ca.Function | None:
    """The IPOPT ``nlpsol`` of a compiled library with options ``opts``; None when it does
    not load."""
    try:
        return ca.nlpsol("auvopt_ipopt", "ipopt", str(library), opts)
    except RuntimeError as err:
        log.debug("compiled NLP %s does not load: %s", library, err)
        return None


class _Job:
    """One compile in a daemon thread (the interpreter does not wait for it at exit)."""

    def __init__(self, src: Source) -> None:
        self.src = src
        self.ok = False
        self._thread = threading.Thread(target=self._run, name="auvopt-compile", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        with _ONE_AT_A_TIME:
            self.ok = build(self.src)

    def running(self) -> bool:
        return self._thread.is_alive()

    def wait(self, seconds: float) -> None:
        self._thread.join(seconds)


#: background compiles queued at most: a study of many structures must not start a compiler
#: (up to a gigabyte of memory each) per structure; beyond it they stay uncompiled
MAX_QUEUED = 4
_JOBS: dict[Path, _Job] = {}  # one compile per library in this process
_JOBS_LOCK = threading.Lock()
_ONE_AT_A_TIME = threading.Lock()


def _start(src: Source) -> _Job | None:
    """The compile of ``src``, started unless this process has started it before (one
    that failed is not retried); None when the queue is full."""
    with _JOBS_LOCK:
        job = _JOBS.get(src.library)
        if job is not None:
            return job
        if sum(j.running() for j in _JOBS.values()) >= MAX_QUEUED:
            log.debug("%d compiles queued: %s is not compiled", MAX_QUEUED, src.library.name)
            return None
        job = _JOBS[src.library] = _Job(src)
        return job


class Upgrade:
    """The compiled twin of a solver, once its background compile is over.

    Parameters
    ----------
    job : _Job
        The compile.
    opts : dict
        The ``nlpsol`` options to load the library with (the same as the solver's).
    """

    def __init__(self, job: _Job, opts: dict[str, Any]) -> None:
        self._job = job
        self._opts = opts

    def done(self) -> bool:
        """Whether the compile is over (successful or not)."""
        return not self._job.running()

    def wait(self, seconds: float) -> bool:
        """Wait at most ``seconds`` for the compile; whether it is over."""
        self._job.wait(seconds)
        return self.done()

    def solver(self) -> ca.Function | None:
        """The compiled ``nlpsol``; None while compiling, or when the compile failed."""
        if not self.done() or not self._job.ok:
            return None
        return load(self._job.src.library, self._opts)


def compiled_solver(solver: ca.Function, opts: dict[str, Any]
                    ) -> ca.Function | Upgrade | None:
    """The compiled version of IPOPT ``nlpsol`` ``solver`` (built with ``opts``, which
    must not hold Python callbacks for its functions: those cannot be generated).

    Returns
    -------
    casadi.Function or Upgrade or None
        The compiled solver when its library is in the cache (or, with
        ``AUVOPT_COMPILE=wait``, once compiled); an :class:`Upgrade` while it compiles in
        the background (``auto``); None with ``off`` or on any failure.
    """
    mode = compile_mode()
    if mode == "off":
        return None
    src = source(solver)
    if src is None:
        return None
    if src.library.exists() or (mode == "wait" and build(src)):
        return load(src.library, opts)
    job = None if mode == "wait" else _start(src)
    return None if job is None else Upgrade(job, opts)


def is_compiled(solver: object) -> bool:
    """Whether ``solver`` is an ``nlpsol`` whose functions come from a compiled library."""
    if not isinstance(solver, ca.Function):
        return False
    try:
        return bool(solver.oracle().is_a("External"))
    except RuntimeError:  # not an nlpsol: it has no oracle
        return False
