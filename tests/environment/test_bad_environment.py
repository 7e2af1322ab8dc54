"""Bad input of the mission environment and what the user gets (the table is
docs/robustness.md, "Bad input: the mission environment"; the machinery is
``tests/bad_input.py``): currents, seabeds, no-go zones, ``environment=`` of ``plan``,
``tradeoff``, ``study`` and ``verify``, and the ``--current``, ``--seabed``,
``--min-altitude`` and ``--avoid`` flags (docs/environment.md).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from auvopt import (
    Cylinder,
    DepthProfileCurrent,
    DoubleGyre,
    Environment,
    FlatSeabed,
    GriddedCurrent,
    GriddedSeabed,
    InfeasibleMission,
    InvalidInput,
    RankineVortex,
    Seamount,
    ShearCurrent,
    Sphere,
    UniformCurrent,
    check_path,
    plan,
)
from auvopt.studies import study
from auvopt.studies.front import tradeoff
from auvopt.verify import verify

from ..bad_input import (
    NLP,
    PAPER,
    REMUS,
    TR,
    P,
    Row,
    check_command_line,
    check_library_error,
    command_line_rows,
    library_rows,
)
from ..problems import PAPER_LEG

_S, _E = PAPER_LEG  # the paper's leg, free arrival

SEABED_30 = Environment(seabed=FlatSeabed(30.0), min_altitude=2.0)  # floor 28 m, stop at 40 m
WRECK = Environment(zones=(Sphere(15.0, 0.0, 40.0, radius=2.0, name="wreck"),))  # at the stop
PIER = Environment(zones=(Cylinder(15.0, 0.0, radius=2.0, name="pier"),))        # at the stop
CROSS_3 = Environment(current=UniformCurrent(0.0, 3.0))  # across the leg, > Remus's 2.3 m/s
AXES = ([0.0, 1.0, 2.0], [0.0, 1.0], [0.0, 10.0])
ZEROS = np.zeros((3, 2, 2))


def _write_environment_files(d: Path) -> None:
    """The ``--current``, ``--seabed`` and ``--avoid`` files the rows refer to as ``{dir}``."""
    x, y, z = (np.array(a) for a in AXES)
    np.savez(d / "current_axis_not_increasing.npz", x=np.array([0.0, 1.0, 1.0]), y=y, z=z,
             u=ZEROS, v=ZEROS)
    np.savez(d / "current_wrong_shape.npz", x=x, y=y, z=z, u=np.zeros((2, 3, 2)), v=ZEROS)
    np.savez(d / "current_missing_v.npz", x=x, y=y, z=z, u=ZEROS)
    np.savez(d / "current_extra_array.npz", x=x, y=y, z=z, u=ZEROS, v=ZEROS, speed=ZEROS)
    np.savez(d / "seabed_wrong_shape.npz", x=x, y=y, depth=np.ones((2, 3)))
    (d / "profile_header.csv").write_text("depth,u,v\n0,0,0.3\n10,0,0\n", encoding="utf-8")
    (d / "profile_not_a_number.csv").write_text("z,u,v\n0,0,0.3\n10,0,abc\n", encoding="utf-8")
    (d / "profile_not_increasing.csv").write_text("z,u,v\n0,0,0.3\n20,0,0.2\n10,0,0\n",
                                                  encoding="utf-8")
    (d / "zones_kind_unknown.toml").write_text(
        '[[zone]]\nkind = "cube"\nx = 1\ny = 2\nradius = 1\n', encoding="utf-8")
    (d / "zones_radius_negative.toml").write_text(
        '[[zone]]\nkind = "sphere"\nx = 1\ny = 2\nz = 3\nradius = -1\n', encoding="utf-8")
    (d / "zones_not_toml.toml").write_text("[[zone\n", encoding="utf-8")


def _current_rows() -> list[Row]:
    cur = (*P, "--current")
    return [
        Row("current-u-nan", lambda: UniformCurrent(math.nan, 0.3), InvalidInput,
            ("UniformCurrent.u", "finite", "got nan"), (*cur, "nan,0.3"),
            ("--current 'nan,0.3'", "U must be finite", "'nan'")),
        Row("current-v-inf", lambda: UniformCurrent(0.0, math.inf), InvalidInput,
            ("UniformCurrent.v", "finite", "got inf"), (*cur, "0,inf,0"),
            ("--current '0,inf,0'", "V must be finite", "'inf'")),
        Row("current-w-nan", lambda: UniformCurrent(0.0, 0.3, math.nan), InvalidInput,
            ("UniformCurrent.w", "finite", "got nan"), (*cur, "0,0.3,nan"),
            ("--current '0,0.3,nan'", "W must be finite", "'nan'")),
        Row("current-component-str", lambda: UniformCurrent("0.3", 0.0), InvalidInput,
            ("UniformCurrent.u", "real number", "'0.3'"), (*cur, "0,abc"),
            ("--current '0,abc'", "V 'abc'", "not a number")),
        Row("current-spec-one-number", None, InvalidInput,
            ("--current '0.3'", "expected U,V[,W]", ".npz", ".csv", ".nc"), (*cur, "0.3")),
        Row("current-file-missing", None, InvalidInput,
            ("--current '/nonexistent/current.npz'", "no such file"),
            (*cur, "/nonexistent/current.npz")),
        Row("current-list", lambda: Environment(current=[0.0, 0.3, 0.0]), InvalidInput,
            ("Environment.current", "CurrentField or None", "[0.0, 0.3, 0.0]")),
        Row("current-grid-axis-not-increasing",
            lambda: GriddedCurrent([0.0, 1.0, 1.0], *AXES[1:], ZEROS, ZEROS), InvalidInput,
            ("GriddedCurrent.x", "strictly increasing",
             "GriddedCurrent.x[2]=1 <= GriddedCurrent.x[1]=1"),
            (*cur, "{dir}/current_axis_not_increasing.npz")),
        Row("current-grid-axis-short",
            lambda: GriddedCurrent([0.0], *AXES[1:], np.zeros((1, 2, 2)), np.zeros((1, 2, 2))),
            InvalidInput, ("GriddedCurrent.x", ">= 2 points", "(1,)")),
        Row("current-grid-shape",
            lambda: GriddedCurrent(*AXES, np.zeros((2, 3, 2)), ZEROS), InvalidInput,
            ("GriddedCurrent.u", "shape (3, 2, 2)", "got (2, 3, 2)"),
            (*cur, "{dir}/current_wrong_shape.npz")),
        Row("current-grid-time-shape",
            lambda: GriddedCurrent(*AXES, ZEROS, ZEROS, t=[0.0, 3600.0]), InvalidInput,
            ("GriddedCurrent.u", "shape (3, 2, 2, 2)", "got (3, 2, 2)")),
        Row("current-grid-time-not-increasing",
            lambda: GriddedCurrent(*AXES, np.zeros((3, 2, 2, 2)), np.zeros((3, 2, 2, 2)),
                                   t=[5.0, 5.0]), InvalidInput,
            ("GriddedCurrent.t", "strictly increasing", "t[1]=5 <= GriddedCurrent.t[0]=5")),
        Row("current-grid-nan",
            lambda: GriddedCurrent(*AXES, np.full((3, 2, 2), math.nan), ZEROS), InvalidInput,
            ("GriddedCurrent.u", "finite", "= nan")),
        Row("current-file-missing-array", None, InvalidInput,
            ("missing array(s) 'v'", "expected arrays x, y, z, u, v"),
            (*cur, "{dir}/current_missing_v.npz")),
        Row("current-file-unexpected-array", None, InvalidInput,
            ("unexpected array(s) 'speed'", "expected arrays x, y, z, u, v"),
            (*cur, "{dir}/current_extra_array.npz")),
        Row("current-profile-not-increasing",
            lambda: DepthProfileCurrent([0.0, 20.0, 10.0], [0.0] * 3, [0.3, 0.2, 0.0]),
            InvalidInput, ("DepthProfileCurrent.z", "strictly increasing",
                           "z[2]=10 <= DepthProfileCurrent.z[1]=20"),
            (*cur, "{dir}/profile_not_increasing.csv")),
        Row("current-profile-shape",
            lambda: DepthProfileCurrent([0.0, 20.0, 30.0], [0.0] * 2, [0.0] * 3), InvalidInput,
            ("DepthProfileCurrent.u", "shape (3,)", "got (2,)")),
        Row("current-csv-header", None, InvalidInput,
            ("header must be z,u,v[,w]", "'depth,u,v'"), (*cur, "{dir}/profile_header.csv")),
        Row("current-csv-not-a-number", None, InvalidInput,
            ("line 3: v 'abc'", "not a number"), (*cur, "{dir}/profile_not_a_number.csv")),
        Row("current-shear-nan", lambda: ShearCurrent(0.0, 0.0, dudz=math.nan), InvalidInput,
            ("ShearCurrent.dudz", "finite", "got nan")),
        Row("current-vortex-radius-negative", lambda: RankineVortex(0.0, 0.0, -1.0, 0.5),
            InvalidInput, ("RankineVortex.radius", "> 0", "got -1")),
        Row("current-vortex-speed-negative", lambda: RankineVortex(0.0, 0.0, 10.0, -0.5),
            InvalidInput, ("RankineVortex.max_speed", ">= 0", "got -0.5", "clockwise=True")),
        Row("current-gyre-length-zero", lambda: DoubleGyre(Lx=0.0), InvalidInput,
            ("DoubleGyre.Lx", "> 0", "got 0")),
        Row("current-stronger-than-vehicle-nlp",
            lambda: plan(REMUS, PAPER, environment=CROSS_3, grid=10), InfeasibleMission,
            ("3 m/s", "2.3 m/s", "max_speed"), (*P, *NLP, "--current", "0,3")),
        Row("current-paper-bad-spec", None, InvalidInput, ("--current '0.3'", "expected U,V[,W]"),
            ("paper", "--no-figure", "--current", "0.3")),
        Row("current-tradeoff-nan", None, InvalidInput,
            ("--current 'nan,0'", "U must be finite", "'nan'"), (*TR, "--current", "nan,0")),
    ]


def _seabed_rows() -> list[Row]:
    sb = (*P, "--seabed")
    return [
        Row("seabed-flat-negative", lambda: FlatSeabed(-5.0), InvalidInput,
            ("FlatSeabed.depth", "> 0", "got -5"), (*P, "--seabed=-5"),
            ("--seabed '-5'", "FlatSeabed.depth", "> 0", "got -5")),
        Row("seabed-flat-nan", lambda: FlatSeabed(math.nan), InvalidInput,
            ("FlatSeabed.depth", "finite", "got nan"), (*sb, "nan")),
        Row("seabed-spec-word", None, InvalidInput,
            ("--seabed 'deep'", "expected a depth in m", "seamount:DEPTH,HEIGHT,X0,Y0,RADIUS"),
            (*sb, "deep")),
        Row("seabed-seamount-fields", None, InvalidInput,
            ("'seamount:60,40,5'", "seamount:DEPTH,HEIGHT,X0,Y0,RADIUS", "got 3 field(s)"),
            (*sb, "seamount:60,40,5")),
        Row("seabed-seamount-height-negative", lambda: Seamount(60.0, -40.0, 5.0, 0.0, 5.0),
            InvalidInput, ("Seamount.height", ">= 0", "got -40"),
            (*sb, "seamount:60,-40,5,0,5")),
        Row("seabed-seamount-radius-zero", lambda: Seamount(60.0, 40.0, 5.0, 0.0, 0.0),
            InvalidInput, ("Seamount.radius", "> 0", "got 0"), (*sb, "seamount:60,40,5,0,0")),
        Row("seabed-grid-shape", lambda: GriddedSeabed(*AXES[:2], np.ones((2, 3))),
            InvalidInput, ("GriddedSeabed.depth", "shape (3, 2)", "got (2, 3)"),
            (*sb, "{dir}/seabed_wrong_shape.npz")),
        Row("seabed-number", lambda: Environment(seabed=60), InvalidInput,
            ("Environment.seabed", "Seabed or None", "got 60")),
        Row("min-altitude-negative",
            lambda: Environment(seabed=FlatSeabed(60.0), min_altitude=-1.0), InvalidInput,
            ("Environment.min_altitude", ">= 0", "got -1"),
            (*sb, "60", "--min-altitude=-1"), ("--min-altitude '-1'", "finite number >= 0")),
        Row("min-altitude-nan",
            lambda: Environment(seabed=FlatSeabed(60.0), min_altitude=math.nan), InvalidInput,
            ("Environment.min_altitude", "finite", "got nan"),
            (*sb, "60", "--min-altitude", "nan"), ("--min-altitude 'nan'", "finite number >= 0")),
        Row("min-altitude-without-seabed", None, InvalidInput,
            ("--min-altitude '5'", "needs --seabed"), (*P, "--min-altitude", "5")),
        Row("min-altitude-without-seabed-tradeoff", None, InvalidInput,
            ("--min-altitude '5'", "needs --seabed"), (*TR, "--min-altitude", "5")),
    ]


def _zone_rows() -> list[Row]:
    av = (*P, "--avoid")
    return [
        Row("zone-cylinder-radius-negative", lambda: Cylinder(1.0, 2.0, -1.0), InvalidInput,
            ("Cylinder.radius", "> 0", "got -1"), (*av, "cylinder:x=1,y=2,radius=-1")),
        Row("zone-sphere-radius-negative", lambda: Sphere(1.0, 2.0, 3.0, -1.0), InvalidInput,
            ("Sphere.radius", "> 0", "got -1"), (*av, "{dir}/zones_radius_negative.toml"),
            ("zone 1", "Sphere.radius", "> 0", "got -1")),
        Row("zone-margin-negative", lambda: Cylinder(1.0, 2.0, 1.0, margin=-1.0), InvalidInput,
            ("Cylinder.margin", ">= 0", "got -1"), (*av, "cylinder:x=1,y=2,radius=1,margin=-1")),
        Row("zone-z-min-above-z-max", lambda: Cylinder(1.0, 2.0, 1.0, z_min=20.0, z_max=10.0),
            InvalidInput, ("Cylinder.z_min=20", "<= z_max=10"),
            (*av, "cylinder:x=1,y=2,radius=1,z_min=20,z_max=10")),
        Row("zone-kind-unknown", None, InvalidInput,
            ("--avoid 'cube:x=1,y=2,radius=1'", "expected cylinder:", "sphere:"),
            (*av, "cube:x=1,y=2,radius=1")),
        Row("zone-key-missing", None, InvalidInput,
            ("missing z", "sphere needs x, y, z, radius"), (*av, "sphere:x=1,y=2,radius=1")),
        Row("zone-key-unknown", None, InvalidInput,
            ("unknown key 'colour'", "sphere takes x, y, z, radius"),
            (*av, "sphere:x=1,y=2,z=3,radius=1,colour=red")),
        Row("zone-key-twice", None, InvalidInput, ("x given twice",),
            (*av, "cylinder:x=1,y=2,x=3,radius=1")),
        Row("zone-value-nan", None, InvalidInput, ("x must be finite", "'nan'"),
            (*av, "cylinder:x=nan,y=2,radius=1")),
        Row("zone-file-kind-unknown", None, InvalidInput, ("zone 1", "kind must be", "'cube'"),
            (*av, "{dir}/zones_kind_unknown.toml")),
        Row("zone-file-not-toml", None, InvalidInput, ("zones_not_toml.toml", "not valid TOML"),
            (*av, "{dir}/zones_not_toml.toml")),
        Row("zone-file-missing", None, InvalidInput,
            ("--avoid '/nonexistent/zones.toml'", "no such file"),
            (*av, "/nonexistent/zones.toml")),
        Row("zones-one-zone", lambda: Environment(zones=Sphere(1.0, 2.0, 3.0, 1.0)),
            InvalidInput, ("Environment.zones", "sequence of zones (Cylinder, Sphere or another "
                           "Zone)", "got Sphere(")),
        Row("zones-not-a-zone", lambda: Environment(zones=[1]), InvalidInput,
            ("Environment.zones[0]", "must be a Zone (a Cylinder, a Sphere or a subclass)",
             "got 1")),
    ]


def _environment_rows() -> list[Row]:
    seabed = ("--seabed", "30", "--min-altitude", "2")
    below = ("waypoint 1", "z=40 m", "below the floor 28 m", "min_altitude=2 m")
    inside = ("waypoint 1", "inside no-go zone", "clearance -2 m < 0", "radius 2 m + margin 0 m")
    flat = Environment(seabed=FlatSeabed(60.0))
    return [
        *_current_rows(), *_seabed_rows(), *_zone_rows(),
        Row("environment-wrong-type-nlp",
            lambda: plan(REMUS, PAPER, environment=UniformCurrent(0.0, 0.3)), InvalidInput,
            ("environment must be", "Environment or None", "got UniformCurrent")),
        Row("environment-wrong-type-tradeoff",
            lambda: tradeoff(REMUS, _S, _E, arrival_times=[100], grid=10,
                             environment=UniformCurrent(0.0, 0.3)), InvalidInput,
            ("environment must be", "Environment or None", "got UniformCurrent")),
        Row("environment-wrong-type-verify",
            lambda: verify(REMUS, check_path(REMUS, PAPER), PAPER, environment="0,0.3"),
            InvalidInput, ("environment must be", "Environment or None", "got str")),
        Row("environment-wrong-type-study",
            lambda: study([REMUS], [(_S, _E)], grid=10, environment={"current": (0.0, 0.3)}),
            InvalidInput, ("environment must be", "Environment or None", "got dict")),
        Row("waypoint-below-seabed", lambda: SEABED_30.check_mission(PAPER), InfeasibleMission,
            below, (*P, *seabed), limit="seabed"),
        Row("waypoint-below-seabed-nlp",
            lambda: plan(REMUS, PAPER, environment=SEABED_30, grid=10), InfeasibleMission,
            below, (*P, *NLP, *seabed), limit="seabed"),
        Row("waypoint-below-seabed-tradeoff",
            lambda: tradeoff(REMUS, _S, _E, arrival_times=[100], grid=10, environment=SEABED_30),
            InfeasibleMission, below, (*TR, *seabed), limit="seabed"),
        Row("waypoint-in-zone", lambda: PIER.check_mission(PAPER), InfeasibleMission,
            (*inside, "'pier'"), (*P, "--avoid", "cylinder:x=15,y=0,radius=2,name=pier"),
            limit="no_go_zone"),
        Row("waypoint-in-zone-nlp", lambda: plan(REMUS, PAPER, environment=WRECK, grid=10),
            InfeasibleMission, (*inside, "'wreck'"),
            (*P, *NLP, "--avoid", "sphere:x=15,y=0,z=40,radius=2,name=wreck"),
            limit="no_go_zone"),
        Row("clearance-samples-zero",
            lambda: plan(REMUS, PAPER, environment=flat, grid=10, clearance_samples=0),
            InvalidInput, ("clearance_samples", "integer in [1, 100]", "got 0")),
        Row("clearance-samples-bool",
            lambda: plan(REMUS, PAPER, environment=flat, grid=10, clearance_samples=True),
            InvalidInput, ("clearance_samples", "integer in [1, 100]", "got True")),
    ]


ROWS: list[Row] = _environment_rows()


@pytest.fixture(scope="module")
def input_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The ``{dir}`` of the rows: the environment files of :func:`_write_environment_files`."""
    d = tmp_path_factory.mktemp("environment_files")
    _write_environment_files(d)
    return d


@pytest.mark.parametrize("row", library_rows(ROWS))
def test_bad_input_raises_one_library_error(row: Row) -> None:
    check_library_error(row)


@pytest.mark.parametrize("row", command_line_rows(ROWS))
def test_bad_input_on_the_command_line(row: Row, input_dir: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    check_command_line(row, input_dir, capsys)
