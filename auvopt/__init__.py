"""auvopt: feasible, energy-aware trajectories for Autonomous Underwater Vehicles.

Rule-based baseline (:func:`check_path`, after Franchi et al., WNS3 2018) and an
optimisation planner (:func:`plan`) that returns the same :class:`Trajectory` type.
The package map is drawn in ``docs/architecture.md``.
"""

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import types
import typing
import warnings

from auvopt.analysis.endurance import Endurance, endurance
from auvopt.baseline import check_path
from auvopt.constraints import (
    AcousticLink,
    AcousticRange,
    Constraint,
    OperatingArea,
    Separation,
)
from auvopt.environment import (
    Cylinder,
    DepthProfileCurrent,
    DoubleGyre,
    Environment,
    FlatSeabed,
    GeoFrame,
    GriddedCurrent,
    GriddedSeabed,
    RankineVortex,
    Seamount,
    ShearCurrent,
    Sphere,
    UniformCurrent,
    load_ocean,
)
from auvopt.errors import (
    AuvoptError,
    InfeasibleMission,
    InvalidInput,
    MissingDependency,
    SolverError,
    VehicleFileError,
    VerificationError,
)
from auvopt.nlp.options import Objective, PlanOptions
from auvopt.nlp.planner import Planner, PlanWarning, plan, replan
from auvopt.nlp.state import VehicleState
from auvopt.nlp.team import TeamPlan, plan_team
from auvopt.output.thinning import thin
from auvopt.studies import (
    ClosedLoopResult,
    StudyResult,
    TradeoffResult,
    closed_loop,
    study,
    tradeoff,
)
from auvopt.trajectory import GridData, SolverStats, Status, Trajectory
from auvopt.vehicle import (
    GliderParams,
    HoverParams,
    Kind,
    TorpedoParams,
    Vehicle,
    bundled_vehicles,
    load_bundled,
    load_vehicle,
)
from auvopt.waypoint import Waypoint, wrap_angle

__version__ = "0.1.0"

__all__ = [
    "AcousticLink",
    "AcousticRange",
    "AuvoptError",
    "ClosedLoopResult",
    "Constraint",
    "Cylinder",
    "DepthProfileCurrent",
    "DoubleGyre",
    "Endurance",
    "Environment",
    "FlatSeabed",
    "GeoFrame",
    "GliderParams",
    "GridData",
    "GriddedCurrent",
    "GriddedSeabed",
    "HoverParams",
    "InfeasibleMission",
    "InvalidInput",
    "Kind",
    "MissingDependency",
    "Objective",
    "OperatingArea",
    "PlanOptions",
    "PlanWarning",
    "Planner",
    "RankineVortex",
    "Seamount",
    "Separation",
    "ShearCurrent",
    "SolverError",
    "SolverStats",
    "Sphere",
    "Status",
    "StudyResult",
    "TeamPlan",
    "TorpedoParams",
    "TradeoffResult",
    "Trajectory",
    "UniformCurrent",
    "Vehicle",
    "VehicleFileError",
    "VehicleState",
    "VerificationError",
    "Waypoint",
    "__version__",
    "bundled_vehicles",
    "check_path",
    "closed_loop",
    "endurance",
    "load_bundled",
    "load_ocean",
    "load_vehicle",
    "plan",
    "plan_team",
    "replan",
    "study",
    "thin",
    "tradeoff",
    "wrap_angle",
]

#: old module paths and where they live now: paths from before the role folders and paths
#: moved since (CHANGELOG.md, 0.2.0)
MOVED_MODULES = {
    "auvopt.battery": "auvopt.analysis.endurance",
    "auvopt.cli_environment": "auvopt.cli.specs",
    "auvopt.cli_tradeoff": "auvopt.cli.tradeoff",
    "auvopt.drift": "auvopt.analysis.drift",
    "auvopt.energy": "auvopt.vehicle.power",
    "auvopt.environment.files": "auvopt.cli.spec_files",
    "auvopt.environment.specs": "auvopt.cli.specs",
    "auvopt.environment_files": "auvopt.cli.spec_files",
    "auvopt.execution": "auvopt.studies.engines",
    "auvopt.export": "auvopt.output.tables",
    "auvopt.frontplot": "auvopt.studies.plot",
    "auvopt.fronts": "auvopt.studies.front",
    "auvopt.nlp.problem": "auvopt.nlp.options",
    "auvopt.nlp.reach": "auvopt.nlp.proofs",
    "auvopt.ns3": "auvopt.output.ns3",
    "auvopt.paper": "auvopt.scenarios.paper",
    "auvopt.paper_current": "auvopt.scenarios.paper_current",
    "auvopt.plotting": "auvopt.output.plot",
    "auvopt.thinning": "auvopt.output.thinning",
    "auvopt.vehicle_file": "auvopt.vehicle.files",
    "auvopt.verify_core": "auvopt.verify.core",
    "auvopt.verify_environment": "auvopt.verify.environment",
}


class _MovedModules(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Imports a module by its old path (:data:`MOVED_MODULES`): the very module object of
    its new path, with a :class:`DeprecationWarning` naming it."""

    _specs: typing.ClassVar[dict[str, importlib.machinery.ModuleSpec | None]] = {}

    def find_spec(self, fullname: str, path: object = None,
                  target: object = None) -> importlib.machinery.ModuleSpec | None:
        if fullname not in MOVED_MODULES:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType:
        new = MOVED_MODULES[spec.name]
        warnings.warn(f"{spec.name} has moved to {new}", DeprecationWarning, stacklevel=2)
        module = importlib.import_module(new)
        self._specs[module.__name__] = module.__spec__
        return module

    def exec_module(self, module: types.ModuleType) -> None:
        # importlib has put the old path's spec on the module: give it back its own
        module.__spec__ = self._specs[module.__name__]


sys.meta_path.append(_MovedModules())
