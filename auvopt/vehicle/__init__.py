"""Vehicles: the parameter data of each kind, the TOML vehicle files, the power models.

- :mod:`auvopt.vehicle.params`: :class:`Vehicle` and the per-kind parameter blocks
  (frozen dataclasses, SI units), each its kind's record: power law, flags, bounds;
- :mod:`auvopt.vehicle.files`: reading and validating vehicle files
  (:func:`load_vehicle`, :func:`bundled_vehicles`);
- :mod:`auvopt.vehicle.power`: the power laws in numpy (``docs/models.md`` §1).
"""

from auvopt.vehicle.files import bundled_vehicles, load_bundled, load_vehicle
from auvopt.vehicle.params import (
    GliderParams,
    HoverParams,
    Kind,
    ModelParams,
    TorpedoParams,
    Vehicle,
)

__all__ = [
    "GliderParams",
    "HoverParams",
    "Kind",
    "ModelParams",
    "TorpedoParams",
    "Vehicle",
    "bundled_vehicles",
    "load_bundled",
    "load_vehicle",
]
