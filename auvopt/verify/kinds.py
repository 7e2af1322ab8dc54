"""The verifier's record of each vehicle kind: its own checks and power, by parameter class.

The checks every kind shares are in :mod:`auvopt.verify.motion`, :mod:`auvopt.verify.course`
and :mod:`auvopt.verify.mission`; what differs between kinds is one :class:`KindChecks`
per kind, written in the kind's module (:mod:`auvopt.verify.hover`,
:mod:`auvopt.verify.torpedo`, :mod:`auvopt.verify.glider`) and registered here with one
line. The planners have their own records (the checker shares no code with them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from auvopt.errors import InvalidInput
from auvopt.trajectory import Trajectory
from auvopt.vehicle import GliderParams, HoverParams, TorpedoParams, Vehicle
from auvopt.verify import glider, hover, torpedo
from auvopt.verify.core import FloatArray, Segments, Tolerances, Violation

__all__ = ["KindChecks", "checks_of", "kinds", "register_kind"]

P = TypeVar("P")


@dataclass(frozen=True)
class KindChecks(Generic[P]):
    """What the verifier checks and prices differently for one kind.

    Every function takes the kind's parameter block ``model`` (``Vehicle.model``) and
    the segments ``seg`` (through the water in a current).

    Attributes
    ----------
    params : type
        The kind's parameter class, the key of the registry.
    motion : callable
        ``(vehicle, model, seg, att, tol) -> violations``: the per-segment limits; ``att``
        is the attitude at mid-segment (None when the knots are unusable).
    power : callable
        ``(model, seg, tol) -> (n-1,)``: propulsion power of every segment [W], hotel
        excluded; ``nan`` where the kind cannot fly the segment.
    attitude : callable or None
        ``(model, trajectory, tol, allowed_pitch_jumps) -> violations``: the kind's own
        checks at the attitude knots, after the shared yaw checks.
    turn : callable or None
        ``(model, trajectory, seg, tol) -> violations``: the kind's own checks of the
        turns, after the course check.
    """

    params: type[P]
    motion: Callable[[Vehicle, P, Segments, FloatArray | None, Tolerances], list[Violation]]
    power: Callable[[P, Segments, Tolerances], FloatArray]
    attitude: Callable[[P, Trajectory, Tolerances, FloatArray], list[Violation]] | None = None
    turn: Callable[[P, Trajectory, Segments, Tolerances], list[Violation]] | None = None


_KINDS: dict[type, KindChecks[Any]] = {}


def register_kind(kind: KindChecks[P]) -> KindChecks[P]:
    """Register ``kind`` under its parameter class (replacing any record there).

    Parameters
    ----------
    kind : KindChecks
        The record.

    Returns
    -------
    KindChecks
        ``kind``, so a module can keep it as a name.
    """
    _KINDS[kind.params] = kind
    return kind


def checks_of(vehicle: Vehicle) -> KindChecks[Any]:
    """The record of the vehicle's kind, looked up by the type of ``vehicle.model``.

    Raises
    ------
    InvalidInput
        No kind is registered for that type.
    """
    try:
        return _KINDS[type(vehicle.model)]
    except KeyError:
        raise InvalidInput(f"unknown vehicle model type {type(vehicle.model).__name__}") from None


def kinds() -> tuple[KindChecks[Any], ...]:
    """Every registered record, in the order of registration."""
    return tuple(_KINDS.values())


register_kind(KindChecks(HoverParams, hover.check_motion, hover.segment_power))
register_kind(KindChecks(TorpedoParams, torpedo.check_motion, torpedo.segment_power,
                         attitude=torpedo.check_attitude, turn=torpedo.check_turn_radius))
register_kind(KindChecks(GliderParams, glider.check_motion, glider.segment_power))
