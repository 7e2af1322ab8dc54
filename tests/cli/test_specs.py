"""The environment flags' parsers (:mod:`auvopt.cli.specs`): every spec form of
``--current``, ``--seabed``, ``--min-altitude`` and ``--avoid`` and every bad-spec message
(``auvopt plan`` and ``auvopt tradeoff`` with these flags are tested in
``tests/cli/test_cli_environment.py``).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from auvopt.cli.specs import (
    build_environment,
    describe_environment,
    parse_avoid,
    parse_current,
    parse_min_altitude,
    parse_seabed,
)
from auvopt.environment import (
    Cylinder,
    DepthProfileCurrent,
    Environment,
    FlatSeabed,
    GriddedCurrent,
    GriddedSeabed,
    Seamount,
    Sphere,
    UniformCurrent,
)
from auvopt.errors import InvalidInput

# ----------------------------------------------------------------------------------------
# file fixtures


AXES = {"x": np.array([0.0, 50.0, 100.0]), "y": np.array([-20.0, 20.0]),
        "z": np.array([0.0, 30.0, 60.0])}


def write_npz(path: Path, **arrays: Any) -> str:
    """``arrays`` saved at exactly ``path`` (``np.savez`` of a name would add ``.npz``)."""
    with path.open("wb") as stream:
        np.savez(stream, **arrays)
    return str(path)


@pytest.fixture
def current_npz(tmp_path: Path) -> str:
    shape = (3, 2, 3)
    return write_npz(tmp_path / "current.npz", **AXES, u=np.full(shape, 0.2),
                     v=np.full(shape, -0.1))


def write_text(path: Path, text: str) -> str:
    path.write_text(text, encoding="utf-8")
    return str(path)


# ----------------------------------------------------------------------------------------
# --current


@pytest.mark.parametrize(("spec", "uvw"), [
    ("0,0.3", (0.0, 0.3, 0.0)),
    ("0.1, -0.2, 0.01", (0.1, -0.2, 0.01)),
    ("1e-1,0,0", (0.1, 0.0, 0.0)),
])
def test_current_numbers_are_a_uniform_current(spec: str, uvw: tuple[float, ...]) -> None:
    assert parse_current(spec) == UniformCurrent(*uvw)


def test_current_npz_is_a_gridded_current(current_npz: str) -> None:
    c = parse_current(current_npz)
    assert isinstance(c, GriddedCurrent) and not c.time_dependent
    np.testing.assert_allclose(c.velocity([[50.0, 0.0, 30.0]]), [[0.2, -0.1, 0.0]], atol=1e-12)


def test_current_npz_with_w_and_t(tmp_path: Path) -> None:
    t = np.array([0.0, 100.0])
    u = np.zeros((3, 2, 3, 2))
    u[..., 1] = 0.4  # ramps from 0 to 0.4 m/s over 100 s
    path = write_npz(tmp_path / "c.NPZ", **AXES, t=t, u=u, v=np.zeros_like(u),
                     w=np.full_like(u, 0.01))
    c = parse_current(path)
    assert isinstance(c, GriddedCurrent) and c.time_dependent
    np.testing.assert_allclose(c.velocity([[50.0, 0.0, 30.0]], 100.0), [[0.4, 0.0, 0.01]],
                               atol=1e-12)


def test_current_csv_is_a_depth_profile(tmp_path: Path) -> None:
    path = write_text(tmp_path / "profile.csv",
                      "# ADCP profile\nz,u,v\n0,0.3,0\n\n50,0.1,0.05\n100,0,0\n")
    c = parse_current(path)
    assert isinstance(c, DepthProfileCurrent)
    np.testing.assert_allclose(c.velocity([[0.0, 0.0, 50.0]]), [[0.1, 0.05, 0.0]], atol=1e-12)


def test_current_csv_with_w_in_any_column_order(tmp_path: Path) -> None:
    path = write_text(tmp_path / "p.csv", " w , z,v,u\n0.01,0,0,0.2\n0.02,40,0,0.1\n")
    c = parse_current(path)
    assert isinstance(c, DepthProfileCurrent)
    np.testing.assert_allclose(c.velocity([[0.0, 0.0, 40.0]]), [[0.1, 0.0, 0.02]], atol=1e-12)


# ----------------------------------------------------------------------------------------
# NetCDF


@pytest.fixture(scope="module")
def nc_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    xr = pytest.importorskip("xarray")
    folder = tmp_path_factory.mktemp("nc")
    dims = ("x", "y", "z")
    shape = (3, 2, 3)
    xr.Dataset({"u": (dims, np.full(shape, 0.2)), "v": (dims, np.zeros(shape)),
                "w": (dims, np.full(shape, 0.01))},
               coords=AXES).to_netcdf(folder / "current.nc")
    xr.Dataset({"uo": (dims, np.full(shape, 0.3)), "vo": (dims, np.full(shape, 0.1))},
               coords=AXES).to_netcdf(folder / "renamed.nc")
    xr.Dataset({"depth": (("y", "x"), np.full((2, 3), 50.0))},
               coords={"x": AXES["x"], "y": AXES["y"]}).to_netcdf(folder / "seabed.nc")
    xr.Dataset({"elevation": (("x", "y"), np.full((3, 2), 70.0))},
               coords={"x": AXES["x"], "y": AXES["y"]}).to_netcdf(folder / "bathy.nc")
    (folder / "junk.nc").write_text("not netcdf")
    return {p.stem: str(p) for p in folder.iterdir()}


def test_current_netcdf_reads_w_when_present(nc_files: dict[str, str]) -> None:
    c = parse_current(nc_files["current"])
    assert isinstance(c, GriddedCurrent) and c.w is not None
    np.testing.assert_allclose(c.velocity([[10.0, 0.0, 10.0]]), [[0.2, 0.0, 0.01]], atol=1e-12)


def test_current_netcdf_with_renamed_variables(nc_files: dict[str, str]) -> None:
    c = parse_current(f"{nc_files['renamed']}:u=uo, v=vo")
    np.testing.assert_allclose(c.velocity([[10.0, 0.0, 10.0]]), [[0.3, 0.1, 0.0]], atol=1e-12)


def test_seabed_netcdf(nc_files: dict[str, str]) -> None:
    s = parse_seabed(nc_files["seabed"])
    assert isinstance(s, GriddedSeabed)
    np.testing.assert_allclose(s.depth([[10.0, 0.0]]), [50.0])
    np.testing.assert_allclose(parse_seabed(f"{nc_files['bathy']}:depth=elevation")
                               .depth([[10.0, 0.0]]), [70.0])


@pytest.mark.parametrize(("spec", "needles"), [
    ("renamed:u=east", ["no variable 'east'", "FILE.nc:NAME=VARIABLE"]),
    ("renamed:q=uo", ["unknown name 'q'", "u, v, w, x, y, z, t"]),
    ("renamed:u", ["'u' is not NAME=VARIABLE"]),
    ("renamed:u=uo,u=vo", ["u is given twice ('uo' and 'vo')"]),
    ("junk", ["not a readable NetCDF file"]),
])
def test_bad_netcdf_current_specs(spec: str, needles: list[str], nc_files: dict[str, str]
                                  ) -> None:
    stem, _, names = spec.partition(":")
    text = nc_files[stem] + (f":{names}" if names else "")
    with pytest.raises(InvalidInput) as err:
        parse_current(text)
    assert str(err.value).startswith(f"--current {text!r}: ")
    for needle in needles:
        assert needle in str(err.value)


def test_bad_netcdf_seabed_names_the_variable(nc_files: dict[str, str]) -> None:
    with pytest.raises(InvalidInput, match=r"--seabed .*bathy\.nc.*no variable 'depth_m'.*"
                                           r"NAME one of depth, elevation, x, y"):
        parse_seabed(f"{nc_files['bathy']}:depth=depth_m")


def test_netcdf_names_found_without_renaming(nc_files: dict[str, str]) -> None:
    """``uo``/``vo`` and ``elevation`` (positive up: negated) are recognised by name."""
    c = parse_current(nc_files["renamed"])
    np.testing.assert_allclose(c.velocity([[10.0, 0.0, 10.0]]), [[0.3, 0.1, 0.0]], atol=1e-12)
    np.testing.assert_allclose(parse_seabed(nc_files["bathy"]).depth([[10.0, 0.0]]), [-70.0])


def test_netcdf_without_xarray_names_the_extra(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    path = write_text(tmp_path / "c.nc", "")
    monkeypatch.setitem(sys.modules, "xarray", None)
    for parse, flag in ((parse_current, "--current"), (parse_seabed, "--seabed")):
        with pytest.raises(InvalidInput) as err:
            parse(path)
        message = str(err.value)
        assert message.startswith(f"{flag} {path!r}: ")
        assert "netcdf extra" in message and 'pip install "auvopt[netcdf]"' in message


# ----------------------------------------------------------------------------------------
# --seabed and --min-altitude


def test_seabed_forms(tmp_path: Path) -> None:
    assert parse_seabed("60") == FlatSeabed(60.0)
    assert parse_seabed(" 45.5 ") == FlatSeabed(45.5)
    assert parse_seabed("seamount:60,30,10,0,20") == Seamount(60.0, 30.0, 10.0, 0.0, 20.0)
    assert parse_seabed("Seamount: 60, 30, 10, 0, 20") == Seamount(60.0, 30.0, 10.0, 0.0, 20.0)
    depth = np.array([[50.0, 60.0], [55.0, 65.0], [60.0, 70.0]])
    s = parse_seabed(write_npz(tmp_path / "bathy.npz", x=AXES["x"], y=AXES["y"], depth=depth))
    assert isinstance(s, GriddedSeabed)
    np.testing.assert_allclose(s.depth([[0.0, -20.0], [100.0, 20.0]]), [50.0, 70.0])


def test_min_altitude() -> None:
    assert parse_min_altitude("5") == 5.0
    assert parse_min_altitude("0") == 0.0


# ----------------------------------------------------------------------------------------
# --avoid


def test_avoid_inline_forms() -> None:
    assert parse_avoid("cylinder:x=10,y=0,radius=3") == (Cylinder(10.0, 0.0, 3.0),)
    assert parse_avoid("cylinder: x=10, y=0, radius=3, z_min=5, z_max=30, margin=1, "
                       "name=pier") == (Cylinder(10.0, 0.0, 3.0, 5.0, 30.0, 1.0, "pier"),)
    assert parse_avoid("sphere:x=1,y=2,z=3,radius=4") == (Sphere(1.0, 2.0, 3.0, 4.0),)
    assert parse_avoid("SPHERE:x=1,y=2,z=3,radius=4,margin=0.5,name=mine") == (
        Sphere(1.0, 2.0, 3.0, 4.0, 0.5, "mine"),)


ZONES_TOML = """\
# no-go zones of the harbour survey
[[zone]]
kind = "cylinder"
name = "pier"
x = 10
y = 0.0
radius = 3.0
z_max = 12.5
margin = 1.0

[[zone]]
kind = "sphere"
x = 40.0
y = 5.0
z = 20.0
radius = 4.0
"""


def test_avoid_toml_file(tmp_path: Path) -> None:
    zones = parse_avoid(write_text(tmp_path / "zones.toml", ZONES_TOML))
    assert zones == (Cylinder(10.0, 0.0, 3.0, None, 12.5, 1.0, "pier"),
                     Sphere(40.0, 5.0, 20.0, 4.0))


# ----------------------------------------------------------------------------------------
# bad specs: each message names the flag, the text and what is expected


BAD_FLAG_VALUES: list[tuple[Callable[[str], Any], str, str, list[str]]] = [
    (parse_current, "--current", "0.3", ["expected U,V[,W] in m/s", ".npz", ".csv", ".nc"]),
    (parse_current, "--current", "1,2,3,4", ["expected U,V[,W]"]),
    (parse_current, "--current", "0,,1", ["expected U,V[,W]"]),
    (parse_current, "--current", "0,fast", ["V 'fast' is not a number"]),
    (parse_current, "--current", "nan,0", ["U must be finite"]),
    (parse_current, "--current", "missing.npz", ["no such file"]),
    (parse_current, "--current", "missing.csv", ["no such file"]),
    (parse_current, "--current", "missing.nc", ["no such file"]),
    (parse_seabed, "--seabed", "deep", ["expected a depth in m", "seamount:DEPTH,HEIGHT,X0,"
                                        "Y0,RADIUS", ".npz", ".nc"]),
    (parse_seabed, "--seabed", "-5", ["FlatSeabed.depth must be > 0, got -5"]),
    (parse_seabed, "--seabed", "inf", ["FlatSeabed.depth must be finite"]),
    (parse_seabed, "--seabed", "seamount:60,30", ["expected seamount:DEPTH,HEIGHT,X0,Y0,RADIUS",
                                                  "got 2 field(s)"]),
    (parse_seabed, "--seabed", "seamount:60,high,0,0,5", ["HEIGHT 'high' is not a number"]),
    (parse_seabed, "--seabed", "seamount:60,30,0,0,0", ["Seamount.radius must be > 0"]),
    (parse_seabed, "--seabed", "missing.npz", ["no such file"]),
    (parse_min_altitude, "--min-altitude", "-1", ["expected a height above the seabed",
                                                  ">= 0"]),
    (parse_min_altitude, "--min-altitude", "low", ["expected a height above the seabed"]),
    (parse_min_altitude, "--min-altitude", "nan", ["finite number >= 0"]),
    (parse_avoid, "--avoid", "box:x=1,y=2", ["expected cylinder:x=..,y=..,radius=..",
                                             "sphere:x=..", ".toml"]),
    (parse_avoid, "--avoid", "x=1,y=2", ["expected cylinder:"]),
    (parse_avoid, "--avoid", "cylinder:x=1,y=2", ["missing radius",
                                                  "cylinder needs x, y, radius"]),
    (parse_avoid, "--avoid", "sphere:x=1,y=2,radius=3", ["missing z",
                                                         "sphere needs x, y, z, radius"]),
    (parse_avoid, "--avoid", "cylinder:x=1,y=2,r=3", ["unknown key 'r'", "cylinder takes x, "
                                                      "y, radius, z_min, z_max, margin, name"]),
    (parse_avoid, "--avoid", "sphere:x=1,y=2,z=3,radius=1,z_min=0", ["unknown key 'z_min'"]),
    (parse_avoid, "--avoid", "cylinder:x=1,y=north,radius=3", ["y 'north' is not a number"]),
    (parse_avoid, "--avoid", "cylinder:x=1,x=2,y=0,radius=3", ["x given twice"]),
    (parse_avoid, "--avoid", "cylinder:x=1,y", ["'y' is not KEY=VALUE"]),
    (parse_avoid, "--avoid", "cylinder:x=1,y=0,radius=-3", ["Cylinder.radius must be > 0"]),
    (parse_avoid, "--avoid", "cylinder:x=1,y=0,radius=3,z_min=20,z_max=10",
     ["Cylinder.z_min=20 must be <= z_max=10"]),
    (parse_avoid, "--avoid", "sphere:x=1,y=0,z=5,radius=3,margin=-1",
     ["Sphere.margin must be >= 0"]),
    (parse_avoid, "--avoid", "missing.toml", ["no such file"]),
]


@pytest.mark.parametrize(("parse", "flag", "spec", "needles"), BAD_FLAG_VALUES,
                         ids=[f"{b[1]} {b[2]}" for b in BAD_FLAG_VALUES])
def test_bad_spec_messages(parse: Callable[[str], Any], flag: str, spec: str,
                           needles: list[str], tmp_path: Path,
                           monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InvalidInput) as err:
        parse(spec)
    message = str(err.value)
    assert message.startswith(f"{flag} {spec!r}: "), message
    assert "\n" not in message
    for needle in needles:
        assert needle in message, (needle, message)


BAD_FILES: list[tuple[Callable[[str], Any], str, str, str, Any, list[str]]] = [
    # (parser, flag, file name, kind of content, content, needles)
    (parse_current, "--current", "c.npz", "npz", {"x": AXES["x"], "y": AXES["y"]},
     ["missing array(s) 'z', 'u', 'v'", "expected arrays x, y, z, u, v[, w][, t]"]),
    (parse_current, "--current", "c.npz", "npz",
     {**AXES, "u": np.zeros((3, 2, 3)), "v": np.zeros((3, 2, 3)), "U": np.zeros(3)},
     ["unexpected array(s) 'U'"]),
    (parse_current, "--current", "c.npz", "npz",
     {**AXES, "u": np.zeros((3, 2)), "v": np.zeros((3, 2, 3))},
     ["GriddedCurrent.u must have shape (3, 2, 3)"]),
    (parse_current, "--current", "c.npz", "text", "not a zip",
     ["not a readable .npz file"]),
    (parse_current, "--current", "p.csv", "text", "", ["empty file", "header z,u,v[,w]"]),
    (parse_current, "--current", "p.csv", "text", "depth,u,v\n0,1,0\n",
     ["header must be z,u,v[,w]", "'depth,u,v'"]),
    (parse_current, "--current", "p.csv", "text", "z,u,v\n0,1\n",
     ["line 2 has 2 field(s), the header 3"]),
    (parse_current, "--current", "p.csv", "text", "z,u,v\n0,0,0\n10,fast,0\n",
     ["line 3: u 'fast' is not a number"]),
    (parse_current, "--current", "p.csv", "text", "z,u,v\n0,0,0\n",
     ["DepthProfileCurrent.z must be a 1-D axis of >= 2 points"]),
    (parse_current, "--current", "p.csv", "text", "z,u,v\n10,0,0\n0,0,0\n",
     ["DepthProfileCurrent.z must be strictly increasing"]),
    (parse_current, "--current", "p.csv", "bytes", b"z,u,v\n\xff\xfe,0,0\n",
     ["not a readable CSV text file"]),
    (parse_seabed, "--seabed", "b.npz", "npz", {"x": AXES["x"], "y": AXES["y"]},
     ["missing array(s) 'depth'", "expected arrays x, y, depth"]),
    (parse_seabed, "--seabed", "b.npz", "npz",
     {"x": AXES["x"], "y": AXES["y"], "depth": np.zeros((2, 3))},
     ["GriddedSeabed.depth must have shape (3, 2)"]),
    (parse_avoid, "--avoid", "z.toml", "text", "[[zone]\n", ["not valid TOML"]),
    (parse_avoid, "--avoid", "z.toml", "text", "", ["no [[zone]] tables"]),
    (parse_avoid, "--avoid", "z.toml", "text", "[[zones]]\nkind='sphere'\n",
     ["unknown top-level key(s) 'zones'"]),
    (parse_avoid, "--avoid", "z.toml", "text", ZONES_TOML + "[[zone]]\nkind = 'box'\n",
     ["zone 3: kind must be \"cylinder\" or \"sphere\", got 'box'"]),
    (parse_avoid, "--avoid", "z.toml", "text", "[[zone]]\nx = 1\n",
     ["zone 1: kind must be", "got None"]),
    (parse_avoid, "--avoid", "z.toml", "text",
     "[[zone]]\nkind = 'sphere'\nx = 1\ny = 2\nz = 3\n", ["zone 1: missing radius"]),
    (parse_avoid, "--avoid", "z.toml", "text",
     "[[zone]]\nkind = 'sphere'\nx = 1\ny = 2\nz = '3'\nradius = true\n",
     ["zone 1: radius must be a number [m], got True"]),
    (parse_avoid, "--avoid", "z.toml", "text",
     "[[zone]]\nkind = 'cylinder'\nx = 1\ny = 2\nradius = 3\nname = 7\n",
     ["zone 1: name must be a string, got 7"]),
    (parse_avoid, "--avoid", "z.toml", "text",
     "[[zone]]\nkind = 'cylinder'\nx = 1\ny = 2\nradius = nan\n",
     ["zone 1: radius must be finite"]),
    (parse_avoid, "--avoid", "z.toml", "text",
     ZONES_TOML + "[[zone]]\nkind = 'cylinder'\nx = 1\ny = 2\nradius = 3\nheight = 4\n",
     ["zone 3: unknown key 'height'"]),
]


@pytest.mark.parametrize(("parse", "flag", "name", "kind", "content", "needles"), BAD_FILES,
                         ids=[f"{b[1]} {b[2]} {b[5][0]}" for b in BAD_FILES])
def test_bad_file_messages(parse: Callable[[str], Any], flag: str, name: str, kind: str,
                           content: Any, needles: list[str], tmp_path: Path) -> None:
    path = tmp_path / name
    if kind == "npz":
        write_npz(path, **content)
    elif kind == "bytes":
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    with pytest.raises(InvalidInput) as err:
        parse(str(path))
    message = str(err.value)
    assert message.startswith(f"{flag} {str(path)!r}: "), message
    for needle in needles:
        assert needle in message, (needle, message)


# ----------------------------------------------------------------------------------------
# the environment


def test_build_environment_combines_every_flag(tmp_path: Path) -> None:
    zones = write_text(tmp_path / "zones.toml", ZONES_TOML)
    env = build_environment("0,0.3", "seamount:60,30,10,0,20", "5",
                            ["sphere:x=1,y=2,z=3,radius=1", zones])
    assert env == Environment(UniformCurrent(0.0, 0.3), Seamount(60.0, 30.0, 10.0, 0.0, 20.0),
                              5.0, (Sphere(1.0, 2.0, 3.0, 1.0),
                                    Cylinder(10.0, 0.0, 3.0, None, 12.5, 1.0, "pier"),
                                    Sphere(40.0, 5.0, 20.0, 4.0)))
    text = describe_environment(env)
    for needle in ("current uniform (u, v, w) = (0, 0.3, 0) m/s",
                   "seabed seamount on 60 m, 30 m high at (10, 0), radius 20 m",
                   "min altitude 5 m", "3 no-go zone(s)", "'pier' cylinder at (10, 0), "
                   "z -inf..12.5 m, radius 3 m + margin 1 m", "sphere at (40, 5, 20)"):
        assert needle in text, (needle, text)
    assert build_environment().is_calm
    assert describe_environment(Environment()) == "calm"


def test_describe_gridded_and_profile_fields(current_npz: str, tmp_path: Path) -> None:
    seabed = write_npz(tmp_path / "b.npz", x=AXES["x"], y=AXES["y"],
                       depth=np.full((3, 2), 50.0))
    text = describe_environment(build_environment(current_npz, seabed))
    assert "current gridded on 3x2x3 nodes (x 0..100 m, y -20..20 m, z 0..60 m)" in text
    assert "seabed gridded on 3x2 nodes (depth 50..50 m), min altitude 0 m" in text
    profile = write_text(tmp_path / "p.csv", "z,u,v\n0,0,0\n40,0.1,0\n")
    assert describe_environment(build_environment(profile)) == (
        "current depth profile at 2 depths (z 0..40 m)")


def test_min_altitude_needs_a_seabed() -> None:
    with pytest.raises(InvalidInput, match=r"^--min-altitude '5': needs --seabed"):
        build_environment(current="0,0.3", min_altitude="5")
