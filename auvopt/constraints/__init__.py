"""Conditions on where and when the vehicle may be (``docs/constraints.md``).

:class:`Constraint` is the public base type (a CasADi form the planner enforces, an exact
numpy clearance the verifier checks); the library's own are :class:`OperatingArea` (a
convex polygon and a depth band), :class:`AcousticRange` (within range of a node) and
:class:`AcousticLink` (a Thorp link budget to a node, :func:`transmission_loss`) and
:class:`Separation` (keep clear of a node: another vehicle, a ship).
"""

from auvopt.constraints.acoustic import (
    AcousticLink,
    AcousticRange,
    thorp_absorption,
    transmission_loss,
)
from auvopt.constraints.area import OperatingArea
from auvopt.constraints.base import Constraint, check_constraints, clearance_matrix
from auvopt.constraints.node import NodeConstraint
from auvopt.constraints.separation import Separation

__all__ = [
    "AcousticLink",
    "AcousticRange",
    "Constraint",
    "NodeConstraint",
    "OperatingArea",
    "Separation",
    "check_constraints",
    "clearance_matrix",
    "thorp_absorption",
    "transmission_loss",
]
