"""A file that is not NetCDF is refused in one line naming it (docs/ocean_data.md), in
Python and on the command line; a NetCDF file xarray cannot open is refused the same way."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from auvopt import InvalidInput, load_ocean
from auvopt.cli.specs import parse_current
from auvopt.environment import load_current, load_current_and_land, load_seabed
from auvopt.environment.netcdf import HDF5_SIGNATURE, is_netcdf
from tests.cli.test_cli import assert_one_error_line, run

xr = pytest.importorskip("xarray")
pytest.importorskip("cf_xarray")

NOT_NETCDF = r"cannot be read as NetCDF: neither a NetCDF-3 nor a NetCDF-4/HDF5 file$"


@pytest.fixture
def junk(tmp_path: Path) -> dict[str, Path]:
    """Files named .nc that are not NetCDF: random bytes, text, empty."""
    out = {n: tmp_path / f"{n}.nc" for n in ("random", "text", "empty")}
    out["random"].write_bytes(np.random.default_rng(3).bytes(3000))
    out["text"].write_text("time,u,v\n0,0.1,0.2\n")
    out["empty"].write_bytes(b"")
    return out


@pytest.mark.parametrize("kind", ["random", "text", "empty"])
def test_load_ocean_refuses_a_file_that_is_not_netcdf(junk: dict[str, Path], kind: str) -> None:
    path = junk[kind]
    message = rf"^{re.escape(repr(str(path)))} {NOT_NETCDF}"
    for load in (load_ocean, load_current, load_current_and_land, load_seabed):
        with pytest.raises(InvalidInput, match=message) as err:
            load(path)
        assert "\n" not in str(err.value) and "engine" not in str(err.value)
    with pytest.raises(InvalidInput, match=message):
        load_ocean(seabed=path)


def test_a_netcdf_signature_that_xarray_cannot_open_is_refused(tmp_path: Path) -> None:
    """The HDF5 signature after a 512-byte user block, then junk: NetCDF-looking, not
    readable; the reader's reason in one line."""
    path = tmp_path / "broken.nc"
    path.write_bytes(bytes(512) + HDF5_SIGNATURE + bytes(range(256)) * 4)
    assert is_netcdf(path)
    with pytest.raises(InvalidInput, match=rf"^{re.escape(repr(str(path)))} cannot be read "
                                           r"as NetCDF: \S") as err:
        load_ocean(path)
    assert "\n" not in str(err.value)


def test_netcdf_3_and_4_files_have_a_netcdf_signature(tmp_path: Path) -> None:
    ds = xr.Dataset({"u": (("x",), np.arange(4.0))}, coords={"x": np.arange(4.0)})
    ds.to_netcdf(tmp_path / "four.nc")
    ds.to_netcdf(tmp_path / "three.nc", format="NETCDF3_CLASSIC")
    ds.to_netcdf(tmp_path / "offset.nc", format="NETCDF3_64BIT")
    assert all(is_netcdf(tmp_path / n) for n in ("four.nc", "three.nc", "offset.nc"))


def test_a_netcdf_4_file_after_a_user_block_loads(tmp_path: Path) -> None:
    """512 bytes before the HDF5 superblock (a user block, as h5jam writes): xarray's
    guess looks at byte 0 only, the loaders name netCDF4 and read it."""
    plain, padded = tmp_path / "plain.nc", tmp_path / "padded.nc"
    shape = (2, 3)
    xr.Dataset({"u": (("y", "x"), np.full(shape, 0.25)), "v": (("y", "x"), np.zeros(shape))},
               coords={"y": [0.0, 100.0], "x": [0.0, 50.0, 100.0]}).to_netcdf(plain)
    padded.write_bytes(bytes(512) + plain.read_bytes())
    assert is_netcdf(padded)
    current = load_current(padded)
    np.testing.assert_allclose(current.u, 0.25, rtol=0, atol=1e-15)
    assert parse_current(str(padded)) == current


@pytest.mark.parametrize(("flag", "kind"), [("--current", "random"), ("--seabed", "text"),
                                            ("--current", "empty")])
def test_the_cli_says_the_file_is_not_netcdf(capsys: pytest.CaptureFixture[str],
                                             junk: dict[str, Path], flag: str, kind: str
                                             ) -> None:
    path = str(junk[kind])
    code, out, err = run(capsys, "plan", "remus", "-w", "0,0,0,5", "-w", "300,100,0,5",
                         flag, path)
    assert_one_error_line(code, out, err, f"{flag} {path!r}: not a readable NetCDF file "
                                          "(neither a NetCDF-3 nor a NetCDF-4/HDF5 file)")
    assert err.startswith("auvopt: error: ") and "engine" not in err
