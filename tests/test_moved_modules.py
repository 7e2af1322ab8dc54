"""Module paths from before the role folders still import: the same module object as the
new path, with a DeprecationWarning that names it (CHANGELOG.md)."""

from __future__ import annotations

import importlib
import sys

import pytest

import auvopt


@pytest.mark.parametrize(("old", "new"), sorted(auvopt.MOVED_MODULES.items()))
def test_old_module_path_is_the_new_module(old: str, new: str) -> None:
    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=f"{old} has moved to {new}"):
        module = importlib.import_module(old)
    assert module is importlib.import_module(new)
    assert module.__name__ == new and module.__spec__ is not None
    assert module.__spec__.name == new


def test_old_names_of_documented_modules() -> None:
    for old in ("auvopt.cli_environment", "auvopt.ns3"):
        sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning):
        from auvopt.cli_environment import build_environment, parse_current
        from auvopt.ns3 import write_waypoints
    from auvopt.cli.specs import build_environment as new_build
    from auvopt.output.ns3 import write_waypoints as new_write
    assert build_environment is new_build and write_waypoints is new_write
    assert parse_current("0,0.3").v == pytest.approx(0.3)


def test_old_paths_of_the_command_line_specs_and_their_files() -> None:
    """The ``--current/--seabed/--avoid`` grammar moved from ``auvopt.environment`` to
    ``auvopt.cli``: the old paths give the very same objects, with a warning; the readers
    stay usable without argparse, and the description stays importable from the specs."""
    for old in ("auvopt.environment.specs", "auvopt.environment.files"):
        sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning,
                      match="auvopt.environment.specs has moved to auvopt.cli.specs"):
        from auvopt.environment.specs import (
            CURRENT_FORMS,
            build_environment,
            describe_environment,
            parse_avoid,
        )
    with pytest.warns(DeprecationWarning,
                      match="auvopt.environment.files has moved to auvopt.cli.spec_files"):
        from auvopt.environment.files import ZONE_KEYS, read_current_npz, read_toml_zones
    from auvopt.cli import spec_files, specs
    from auvopt.environment.describe import describe_environment as described
    assert (CURRENT_FORMS, build_environment, parse_avoid) == (
        specs.CURRENT_FORMS, specs.build_environment, specs.parse_avoid)
    assert describe_environment is specs.describe_environment is described
    assert ZONE_KEYS is spec_files.ZONE_KEYS
    assert read_current_npz is spec_files.read_current_npz
    assert read_toml_zones is spec_files.read_toml_zones
    assert describe_environment(build_environment("0,0.3")).startswith("current uniform")


#: ``auvopt.__all__`` as it was before the role folders (0.1.0)
PUBLIC_0_1 = (
    "AuvoptError", "Cylinder", "DepthProfileCurrent", "DoubleGyre", "Endurance",
    "Environment", "FlatSeabed", "GliderParams", "GridData", "GriddedCurrent",
    "GriddedSeabed", "HoverParams", "InfeasibleMission", "InvalidInput", "Kind", "Objective",
    "PlanOptions", "PlanWarning", "Planner", "RankineVortex", "Seamount", "ShearCurrent",
    "SolverError", "SolverStats", "Sphere", "Status", "StudyResult", "TorpedoParams",
    "TradeoffResult", "Trajectory", "UniformCurrent", "Vehicle", "VehicleFileError",
    "VerificationError", "Waypoint", "__version__", "bundled_vehicles", "check_path",
    "endurance", "load_bundled", "load_vehicle", "plan", "study", "thin", "tradeoff",
    "wrap_angle",
)


@pytest.mark.parametrize("name", PUBLIC_0_1)
def test_public_names_of_0_1_are_still_exported(name: str) -> None:
    assert name in auvopt.__all__
    assert getattr(auvopt, name) is not None


def test_unknown_module_is_still_an_import_error() -> None:
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("auvopt.no_such_module")
