"""``auvopt plan`` and ``auvopt tradeoff`` with the environment flags, end to end through
``main`` (the flags' parsers are tested in ``tests/cli/test_specs.py``).

Uniform current references: a plan made for still water and flown blind through a
uniform current ``c`` ends ``|c| T`` away from its target (``T`` the mission's duration).
"""

from __future__ import annotations

import contextlib
import io
import json
import math

import pytest

import auvopt
from auvopt import cli
from auvopt.environment import Environment, UniformCurrent
from auvopt.vehicle.files import load_vehicle

from ..problems import CLI_PAPER, CLI_PAPER_LEG, paper_mission

REMUS_LEG = ["remus", *CLI_PAPER]
CURRENT = "0,0.3,0"
SPEED = 0.3  # |c| of CURRENT [m/s]
T = 200.0    # duration of REMUS_LEG [s]


def run_main(*argv: str) -> tuple[int, str, str]:
    """``cli.main(argv)`` with stdout and stderr captured (usable in module fixtures)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(list(argv))
    return code, out.getvalue(), err.getvalue()


def assert_one_error_line(code: int, out: str, err: str, *needles: str) -> None:
    """Exit 2, nothing on stdout, one ``auvopt: error:`` line naming every needle."""
    assert code == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("auvopt: error: ")
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


def miss_line(text: str) -> tuple[float, float]:
    """(final, max) miss [m] of the baseline drift line in ``text``."""
    line = next(ln for ln in text.splitlines() if ln.startswith("baseline drift"))
    final = float(line.split("final miss ")[1].split(" m")[0])
    worst = float(line.split("max miss ")[1].split(" m")[0])
    return final, worst


# ----------------------------------------------------------------------------------------
# auvopt plan end to end


@pytest.fixture(scope="module")
def remus_nlp_in_current() -> tuple[int, str, str]:
    return run_main("plan", *REMUS_LEG, "--planner", "nlp", "--current", CURRENT)


def test_plan_nlp_in_a_current_says_so_and_prints_the_baseline_drift(
        remus_nlp_in_current: tuple[int, str, str]) -> None:
    code, out, err = remus_nlp_in_current
    assert code == 0, err
    assert "Remus [nlp, optimal]" in out
    assert "environment: current uniform (u, v, w) = (0, 0.3, 0) m/s" in out
    final, worst = miss_line(out)
    assert final == pytest.approx(SPEED * T, rel=1e-3)
    assert worst == pytest.approx(SPEED * T, rel=1e-3)


def test_plan_nlp_in_a_current_is_the_library_plan(
        remus_nlp_in_current: tuple[int, str, str]) -> None:
    _, out, _ = remus_nlp_in_current
    vehicle = load_vehicle("remus")
    mission = paper_mission("remus")
    traj = auvopt.plan(vehicle, mission, environment=Environment(UniformCurrent(0.0, 0.3)))
    assert f"energy {traj.energy:.3f} J" in out
    still = auvopt.plan(vehicle, mission)
    assert not math.isclose(traj.energy, still.energy, rel_tol=1e-3)


def test_plan_baseline_with_an_environment_reports_its_verification() -> None:
    code, out, err = run_main("plan", *REMUS_LEG, "--current", CURRENT, "--seabed", "60",
                              "--min-altitude", "5")
    assert code == 0, err
    assert "Remus [baseline]" in out
    assert ("environment: current uniform (u, v, w) = (0, 0.3, 0) m/s; seabed flat at 60 m, "
            "min altitude 5 m") in out
    assert "the rule-based baseline ignores the environment and fails verify in it (" in out
    assert miss_line(out)[0] == pytest.approx(SPEED * T, rel=1e-3)


def test_plan_baseline_in_calm_bathymetry_passes_verify() -> None:
    code, out, err = run_main("plan", *REMUS_LEG, "--seabed", "100",
                              "--avoid", "sphere:x=100,y=100,z=20,radius=5")
    assert code == 0, err
    assert "the rule-based baseline ignores the environment and passes verify in it" in out
    assert "baseline drift" not in out  # no current


def test_plan_json_keeps_stdout_json_and_notes_on_stderr() -> None:
    code, out, err = run_main("plan", *REMUS_LEG, "--current", CURRENT, "--format", "json")
    assert code == 0, err
    json.loads(out)
    notes = err.splitlines()
    assert notes[0].startswith("auvopt: note: environment: current uniform")
    assert notes[-1].startswith("auvopt: note: baseline drift in the current")


def test_plan_free_time_in_a_current_explains_the_missing_drift() -> None:
    code, out, err = run_main("plan", "remus", "-w", "0,0,0,0", "-w", "-,15,0,40",
                              "--planner", "nlp", "--objective", "time", "--grid", "20",
                              "--current", "0.1,0")
    assert code == 0, err
    assert "baseline drift: not computed (free times" in out


def test_plan_seabed_above_a_waypoint_is_a_one_line_error() -> None:
    code, out, err = run_main("plan", *REMUS_LEG, "--seabed", "30")
    assert_one_error_line(code, out, err, "waypoint 1", "below the floor 30 m")


@pytest.mark.parametrize(("flags", "needles"), [
    (["--current", "0,x"], ["--current '0,x': V 'x' is not a number"]),
    (["--current", "nowhere.npz"], ["--current 'nowhere.npz': no such file"]),
    (["--seabed", "deep"], ["--seabed 'deep': expected a depth in m"]),
    (["--seabed", "60", "--min-altitude", "-2"], ["--min-altitude '-2': expected a height"]),
    (["--min-altitude", "2"], ["--min-altitude '2': needs --seabed"]),
    (["--avoid", "cylinder:x=1,y=2", "--avoid", "box"], ["--avoid 'cylinder:x=1,y=2': "
                                                         "missing radius"]),
    (["--avoid", "cylinder:x=15,y=0,radius=2"], ["waypoint 1 is inside no-go zone"]),
])
def test_plan_bad_environment_flags_are_one_line_errors(flags: list[str], needles: list[str]
                                                        ) -> None:
    assert_one_error_line(*run_main("plan", *REMUS_LEG, "--planner", "nlp", *flags), *needles)


# ----------------------------------------------------------------------------------------
# auvopt tradeoff


def test_tradeoff_with_environment_flags() -> None:
    code, out, err = run_main("tradeoff", "remus", *CLI_PAPER_LEG,
                              "--times", "100,200", "--grid", "20", "--no-progress",
                              "--current", "0,0.1", "--seabed", "80", "--min-altitude", "5",
                              "--avoid", "cylinder:x=7.5,y=0,radius=2")
    assert code == 0, err
    assert out.startswith("environment: current uniform (u, v, w) = (0, 0.1, 0) m/s; seabed "
                          "flat at 80 m, min altitude 5 m; 1 no-go zone(s): cylinder at "
                          "(7.5, 0)")
    rows = [ln.split() for ln in out.splitlines() if ln.strip().startswith(("100.000",
                                                                            "200.000"))]
    assert [r[-1] for r in rows] == ["optimal", "optimal"]


def test_tradeoff_bad_environment_flag_is_a_one_line_error() -> None:
    assert_one_error_line(*run_main("tradeoff", "remus", *CLI_PAPER_LEG,
                                    "--avoid", "sphere:x=1"),
                          "--avoid 'sphere:x=1': missing y, z, radius")
