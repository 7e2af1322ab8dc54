"""The mission environment (``docs/environment.md``): ocean currents, bathymetry and no-go zones.

Coordinates: ``x, y`` horizontal [m], ``z`` depth [m] positive down (``z = 0`` is the
surface), ``t`` mission time [s]. Every field evaluates in numpy (for checking) and as a
CasADi expression (for the NLP) with the same formula; gridded fields use one CasADi
B-spline interpolant for both. All objects are immutable, compared and hashed by
content (their ``key``) and picklable.
"""

from auvopt.environment.currents import (
    CurrentField,
    DepthProfileCurrent,
    DoubleGyre,
    GriddedCurrent,
    RankineVortex,
    ShearCurrent,
    UniformCurrent,
)
from auvopt.environment.environment import Environment, check_environment, with_constraints
from auvopt.environment.geo import GeoFrame
from auvopt.environment.netcdf import load_current, load_current_and_land, load_seabed
from auvopt.environment.ocean import load_ocean
from auvopt.environment.seabed import (
    FlatSeabed,
    GriddedSeabed,
    Seabed,
    SeabedClearance,
    Seamount,
)
from auvopt.environment.zones import Cylinder, Sphere, Zone

__all__ = [
    "CurrentField",
    "Cylinder",
    "DepthProfileCurrent",
    "DoubleGyre",
    "Environment",
    "FlatSeabed",
    "GeoFrame",
    "GriddedCurrent",
    "GriddedSeabed",
    "RankineVortex",
    "Seabed",
    "SeabedClearance",
    "Seamount",
    "ShearCurrent",
    "Sphere",
    "UniformCurrent",
    "Zone",
    "check_environment",
    "load_current",
    "load_current_and_land",
    "load_ocean",
    "load_seabed",
    "with_constraints",
]
