"""Property tests over random vehicles and random missions, for both planners.

The property (docs/robustness.md): for any sane vehicle and any well-formed mission of 2-6
waypoints, ``check_path`` and ``plan`` either return a trajectory that passes the
independent check :func:`auvopt.verify.verify` against the mission (free times as
``t=None``) or raise :class:`auvopt.InfeasibleMission` -- never another exception, never
an unverified result. ``plan`` may also raise :class:`auvopt.SolverError` (the NLP
failed, the baseline cannot stand in, and infeasibility is not shown); the session
summary counts those.

Random vehicles are the bundled ones perturbed through :meth:`Vehicle.with_options`
within sane ranges (speeds, yaw rate, power constants, hotel power, depth, pitch limits,
buoyancy), keeping ``cruise_speed <= max_speed`` and ``min_pitch < max_pitch``. Random
missions mix general, horizontal, purely vertical and zero-length legs, a few
waypoints outside the depth envelope, and leg durations from a quarter to four times a
nominal duration, so that both feasible and infeasible missions occur.

Example counts come from the profiles of ``conftest.py`` (``HYPOTHESIS_PROFILE``).
"""

from __future__ import annotations

import math
import re
import time
import warnings
from collections.abc import Callable
from functools import cache
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import auvopt
from auvopt import AuvoptError, InfeasibleMission, SolverError, Waypoint
from auvopt.trajectory import Trajectory
from auvopt.vehicle import GliderParams, HoverParams, Kind, TorpedoParams, Vehicle
from auvopt.verify import verify

BUNDLED = ("typhoon", "marta", "remus", "seaglider")
KIND_OF = {"typhoon": Kind.HOVER, "marta": Kind.HOVER, "remus": Kind.TORPEDO,
           "seaglider": Kind.GLIDER}
NLP_OK = ("optimal", "acceptable")
ENERGY_RTOL = 1e-6  # claimed vs recomputed energy (the checker's own default)

BASELINE_SETTINGS = settings.get_profile("robustness.baseline")
NLP_SETTINGS = settings.get_profile("robustness.nlp")
OTHER_SETTINGS = settings.get_profile("robustness.nlp-other")

Draw = Callable[[st.SearchStrategy[Any]], Any]


@cache
def bundled(name: str) -> Vehicle:
    return auvopt.load_vehicle(name)


def _u(draw: Draw, lo: float, hi: float) -> float:
    return float(draw(st.floats(lo, hi, allow_nan=False, allow_infinity=False)))


@st.composite
def vehicles(draw: Draw, names: tuple[str, ...] = BUNDLED) -> Vehicle:
    """A bundled vehicle with its limits and constants perturbed within sane ranges."""
    v = bundled(draw(st.sampled_from(names)))
    m = v.model
    opts: dict[str, float] = {}
    if isinstance(m, GliderParams):
        opts["max_speed"] = _u(draw, 0.25, 1.0)
        opts["min_pitch"] = _u(draw, 0.15, 0.5)
        opts["max_pitch"] = _u(draw, opts["min_pitch"] + 0.1, 1.3)
        opts["max_buoyancy"] = m.max_buoyancy * _u(draw, 0.5, 3.0)
    else:
        opts["max_speed"] = v.max_speed * _u(draw, 0.5, 2.0)
        opts["k_surge"] = m.k_surge * _u(draw, 0.2, 5.0)
    opts["cruise_speed"] = opts["max_speed"] * _u(draw, 0.3, 1.0)
    opts["max_yaw_rate"] = _u(draw, 0.05, 1.0)
    opts["max_depth"] = v.max_depth * _u(draw, 0.3, 1.5)
    opts["hotel_power"] = draw(st.one_of(st.just(0.0), st.floats(0.1, 50.0)))
    if draw(st.integers(0, 9)) == 0:  # now and then a finite battery
        opts["battery_capacity"] = _u(draw, 10.0, 1e6)
    if isinstance(m, HoverParams):
        opts["max_heave_speed"] = _u(draw, 0.1, 0.6)
        opts["k_heave"] = m.k_heave * _u(draw, 0.2, 5.0)
    if isinstance(m, TorpedoParams):
        opts["max_pitch"] = _u(draw, 0.3, 1.4)
        opts["max_pitch_rate"] = _u(draw, 0.05, 1.0)
    return v.with_options(**opts)


def nominal_duration(v: Vehicle, h: float, dz: float) -> float:
    """A rough duration of a leg [s]: cruising plus the fixed manoeuvres of the kind."""
    m = v.model
    length = math.hypot(h, dz)
    turn = math.pi / v.max_yaw_rate
    if isinstance(m, HoverParams):
        return abs(dz) / m.max_heave_speed + h / v.cruise_speed + turn
    if isinstance(m, TorpedoParams):
        steep = abs(dz) / math.sin(m.max_pitch) + abs(dz) / math.tan(m.max_pitch)
        return (length + steep) / v.cruise_speed + turn + 2 * m.max_pitch / m.max_pitch_rate
    return 2.0 * (length + abs(dz)) / (0.5 * v.max_speed) + turn


SHAPES = ("general", "general", "general", "horizontal", "vertical", "zero", "outside")


@st.composite
def missions(draw: Draw, v: Vehicle) -> list[Waypoint]:
    """2-6 timed waypoints; leg shapes and durations as in the module docstring."""
    n = draw(st.integers(2, 6))
    t = float(draw(st.sampled_from([0.0, 100.0, 12345.5])))
    deep = min(v.max_depth, 150.0)
    x, y, z = _u(draw, -100, 100), _u(draw, -100, 100), _u(draw, 0.0, deep)
    wps = [Waypoint(t, x, y, z)]
    for _ in range(n - 1):
        shape = draw(st.sampled_from(SHAPES))
        nx, ny, nz = x, y, z
        if shape in ("general", "horizontal"):
            nx, ny = x + _u(draw, -150, 150), y + _u(draw, -150, 150)
        if shape in ("general", "vertical"):
            nz = _u(draw, 0.0, deep)
        if shape == "outside":
            nz = draw(st.sampled_from([-1.0, v.max_depth + 1.0]))
        nominal = nominal_duration(v, math.hypot(nx - x, ny - y), nz - z)
        t += max(0.5, nominal * _u(draw, 0.25, 4.0))
        x, y, z = nx, ny, nz
        wps.append(Waypoint(t, x, y, z))
    return wps


def _retimed(wps: list[Waypoint], leg: int, arrival: float) -> list[Waypoint]:
    """The mission with waypoint ``leg + 1`` (and every later one) moved to ``arrival``."""
    shift = arrival - float(wps[leg + 1].t) + 1e-9 * max(1.0, abs(arrival))  # type: ignore[arg-type]
    return [*wps[: leg + 1], *(w.at(float(w.t) + shift) for w in wps[leg + 1:])]  # type: ignore[arg-type]


def _check_infeasible(err: InfeasibleMission, wps: list[Waypoint]) -> None:
    assert err.limit, f"InfeasibleMission without a limit: {err}"
    assert str(err), "InfeasibleMission without a message"
    if err.earliest_arrival is not None:
        assert err.leg is not None, err
        assert err.earliest_arrival > float(wps[err.leg + 1].t), err  # type: ignore[arg-type]
        shown = re.search(r"earliest feasible arrival t=([-+.0-9eE]+) s", str(err))
        assert shown, err
        assert math.isclose(float(shown.group(1)), err.earliest_arrival, rel_tol=1e-5), err


def _check_baseline(v: Vehicle, wps: list[Waypoint]) -> str:
    try:
        traj = auvopt.check_path(v, wps)
    except InfeasibleMission as err:
        _check_infeasible(err, wps)
        return f"infeasible:{err.limit}"
    report = verify(v, traj, wps, allowed_pitch_jumps=traj.lumped_pitch_resets)
    assert report.passed, [str(x) for x in report.violations]
    assert math.isclose(report.energy, traj.energy, rel_tol=ENERGY_RTOL, abs_tol=1e-9)
    assert str(traj.status) == "baseline"
    assert traj.waypoints[0] == wps[0] and traj.waypoints[-1] == wps[-1]
    return "verified"


@pytest.mark.parametrize("name", BUNDLED)
@BASELINE_SETTINGS
@given(data=st.data())
def test_baseline_random_missions_verified_or_infeasible(missions_ran, name, data):
    v = data.draw(vehicles((name,)), label="vehicle")
    wps = data.draw(missions(v), label="mission")
    outcome = _check_baseline(v, wps)
    missions_ran.record("baseline", outcome.split(":")[0])
    missions_ran.note(f"baseline {outcome}")


@pytest.mark.parametrize("name", BUNDLED)
@BASELINE_SETTINGS
@given(data=st.data())
def test_baseline_earliest_arrival_is_truthful(missions_ran, name, data):
    """Retiming the failing leg to the reported earliest arrival fixes that leg: the plan
    succeeds, or fails on a later leg, or (glider) the leg has no feasible time at all."""
    v = data.draw(vehicles((name,)), label="vehicle")
    wps = data.draw(missions(v), label="mission")
    try:
        auvopt.check_path(v, wps)
    except InfeasibleMission as err:
        missions_ran.record("baseline", "infeasible")
        if err.earliest_arrival is None:
            return
        again = _retimed(wps, err.leg, err.earliest_arrival)
        try:
            traj = auvopt.check_path(v, again)
        except InfeasibleMission as later:
            if later.limit == "battery":  # a mission-wide limit: no leg
                return
            assert later.leg is not None and (
                later.leg > err.leg or (later.leg == err.leg and later.limit == "stall")), (
                f"retimed to {err.earliest_arrival}: {later}")
            return
        rep = verify(v, traj, again, allowed_pitch_jumps=traj.lumped_pitch_resets)
        assert rep.passed, [str(x) for x in rep.violations]
        return
    missions_ran.record("baseline", "verified")


def _free_times(draw: Draw, v: Vehicle, wps: list[Waypoint], objective: str) -> list[Waypoint]:
    """Free some intermediate times; the last one too where the objective allows it."""
    out = [wps[0]]
    for w in wps[1:-1]:
        out.append(w.at(None) if draw(st.integers(0, 3)) == 0 else w)
    last = wps[-1]
    if objective == "energy" and v.hotel_power > 0 and draw(st.integers(0, 3)) == 0:
        last = last.at(None)
    return [*out, last]


def _mission_for_check(wps: list[Waypoint], objective: str) -> list[Waypoint]:
    if objective in ("time", "weighted"):
        return [*wps[:-1], wps[-1].at(None)]
    return wps


Planned = tuple[Trajectory | AuvoptError, list[str]]
"""What one ``plan`` call gave: the trajectory or the library error, and the messages of
the :class:`auvopt.PlanWarning` warnings it issued."""


#: the wall-time limit of every plan call here [s], and what building the NLPs, the
#: guesses and the checks may add to it on a loaded machine
WALL_TIME, BUILD_SLACK = 20.0, 30.0


def plan_here(v: Vehicle, wps: list[Waypoint], objective: str,
              options: dict[str, Any]) -> Planned:
    """``auvopt.plan`` in this process, within its wall-time limit."""
    options = {"max_wall_time": WALL_TIME, **options}
    start = time.monotonic()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            out: Trajectory | AuvoptError = auvopt.plan(v, wps, objective, **options)
        except (InfeasibleMission, SolverError) as err:
            out = err
    elapsed = time.monotonic() - start
    assert elapsed <= options["max_wall_time"] + BUILD_SLACK, (elapsed, wps, options)
    return out, [str(w.message) for w in caught if issubclass(w.category, auvopt.PlanWarning)]


#: limits of InfeasibleMission that are proofs in themselves (the others say "proof:")
PROVEN = ("surface", "max_depth", "battery", "max_speed", "max_heave_speed", "max_pitch",
          "seabed", "no_go_zone")


def _check_nlp(v: Vehicle, wps: list[Waypoint], objective: str, options: dict[str, Any],
               missions_ran: Any) -> str:
    traj, plan_warnings = plan_here(v, wps, objective, options)
    if isinstance(traj, InfeasibleMission):
        assert traj.limit and str(traj), traj
        # only with a proof (docs/models.md §6): a waypoint outside the envelope, a mean
        # speed above a bound, the battery below the least energy
        assert traj.limit in PROVEN or "proof:" in str(traj), traj
        return f"infeasible:{traj.limit}"
    if isinstance(traj, SolverError):  # the NLP failed, no fallback, infeasibility not shown
        assert str(traj), traj
        return f"solver_error:{','.join(traj.baseline_breaks) or '-'}"
    assert isinstance(traj, Trajectory), traj
    mission = _mission_for_check(wps, objective)
    report = verify(v, traj, mission, allowed_pitch_jumps=traj.lumped_pitch_resets)
    assert report.passed, (str(traj.status), [str(x) for x in report.violations])
    assert math.isfinite(traj.energy)
    assert traj.energy <= v.battery_capacity * (1 + ENERGY_RTOL)
    status = str(traj.status)
    if status == "baseline_fallback":
        assert plan_warnings, "a fallback must come with a PlanWarning"
        assert not traj.success
        return "fallback"
    assert status in NLP_OK, status
    assert not plan_warnings, plan_warnings
    if objective == "energy" and all(w.t is not None for w in wps):
        try:
            base = auvopt.check_path(v, wps)
        except InfeasibleMission:
            missions_ran.note("nlp solved a mission the baseline cannot fly")
        else:
            if traj.energy > base.energy * (1 + 1e-6) + 1e-9:
                missions_ran.note("nlp energy above the baseline's")
    return "verified"


@pytest.mark.parametrize("name", BUNDLED)
@NLP_SETTINGS
@given(data=st.data())
def test_nlp_random_missions_verified_or_infeasible(missions_ran, name, data):
    v = data.draw(vehicles((name,)), label="vehicle")
    objective = data.draw(st.sampled_from(["energy", "energy", "time", "weighted"]),
                          label="objective")
    wps = _free_times(data.draw, v, data.draw(missions(v), label="mission"), objective)
    options: dict[str, Any] = {"grid": data.draw(st.integers(10, 25), label="grid")}
    if objective == "weighted":
        options["time_price"] = data.draw(st.floats(0.1, 100.0), label="time_price")
    outcome = _check_nlp(v, wps, objective, options, missions_ran)
    missions_ran.record("nlp", outcome.split(":")[0])
    missions_ran.note(f"nlp {outcome}")


@pytest.mark.slow
@pytest.mark.parametrize("solver", ["fatrop", "sqp-osqp"])
@pytest.mark.parametrize("name", BUNDLED)
@OTHER_SETTINGS
@given(data=st.data())
def test_nlp_other_solvers_random_missions(missions_ran, name, solver, data):
    """The same property with the other back ends (energy objective, all times fixed),
    each call within its wall-time limit (fatrop solves in a forked process that ``plan``
    kills at the limit; sqp-osqp checks its own clock every iteration)."""
    v = data.draw(vehicles((name,)), label="vehicle")
    wps = data.draw(missions(v), label="mission")
    options = {"grid": data.draw(st.integers(10, 25), label="grid"), "solver": solver}
    outcome = _check_nlp(v, wps, "energy", options, missions_ran)
    missions_ran.record(f"nlp-{solver}", outcome.split(":")[0])
