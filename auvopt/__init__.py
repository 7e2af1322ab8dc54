"""auvopt: feasible, energy-aware trajectories for Autonomous Underwater Vehicles.

Rule-based baseline (:func:`check_path`, after Franchi et al., WNS3 2018) and an
optimisation planner (:func:`plan`) that returns the same :class:`Trajectory` type.
"""

from auvopt.baseline import check_path
from auvopt.battery import Endurance, endurance
from auvopt.environment import (
    Cylinder,
    DepthProfileCurrent,
    DoubleGyre,
    Environment,
    FlatSeabed,
    GriddedCurrent,
    GriddedSeabed,
    RankineVortex,
    Seamount,
    ShearCurrent,
    Sphere,
    UniformCurrent,
)
from auvopt.errors import (
    AuvoptError,
    InfeasibleMission,
    InvalidInput,
    SolverError,
    VehicleFileError,
    VerificationError,
)
from auvopt.fronts import TradeoffResult, tradeoff
from auvopt.nlp.planner import Planner, PlanWarning, plan
from auvopt.nlp.problem import Objective, PlanOptions
from auvopt.studies import StudyResult, study
from auvopt.thinning import thin
from auvopt.trajectory import GridData, SolverStats, Status, Trajectory
from auvopt.vehicle import GliderParams, HoverParams, Kind, TorpedoParams, Vehicle
from auvopt.vehicle_file import bundled_vehicles, load_bundled, load_vehicle
from auvopt.waypoint import Waypoint, wrap_angle

__version__ = "0.1.0"

__all__ = [
    "AuvoptError",
    "Cylinder",
    "DepthProfileCurrent",
    "DoubleGyre",
    "Endurance",
    "Environment",
    "FlatSeabed",
    "GliderParams",
    "GridData",
    "GriddedCurrent",
    "GriddedSeabed",
    "HoverParams",
    "InfeasibleMission",
    "InvalidInput",
    "Kind",
    "Objective",
    "PlanOptions",
    "PlanWarning",
    "Planner",
    "RankineVortex",
    "Seamount",
    "ShearCurrent",
    "SolverError",
    "SolverStats",
    "Sphere",
    "Status",
    "StudyResult",
    "TorpedoParams",
    "TradeoffResult",
    "Trajectory",
    "UniformCurrent",
    "Vehicle",
    "VehicleFileError",
    "VerificationError",
    "Waypoint",
    "__version__",
    "bundled_vehicles",
    "check_path",
    "endurance",
    "load_bundled",
    "load_vehicle",
    "plan",
    "study",
    "thin",
    "tradeoff",
    "wrap_angle",
]
