"""Vehicle descriptions: immutable data, one small parameter block per kind.

A :class:`Vehicle` holds the limits every kind shares (depth, speeds, yaw rate, hotel
power, battery, the optional surge acceleration bounds and yaw power constant) and a
kind-specific block: :class:`HoverParams` (Typhoon, MARTA), :class:`TorpedoParams`
(Remus) or :class:`GliderParams` (SeaGlider). Vehicles are read from TOML files by
:func:`auvopt.load_vehicle`. All quantities are SI.

The parameter class is the kind's record in this, the lowest, layer: what the other
layers ask of a kind that follows from its parameters alone (its power law, vertical
speed bound, whether the pitch is a state, ...) is a class attribute or method of it, so
no module tests the type of ``Vehicle.model``. :data:`MODEL_CLASS` registers the classes.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from enum import Enum
from typing import Any, ClassVar

import numpy as np

from auvopt.errors import InvalidInput
from auvopt.vehicle.power import glide_buoyancy

__all__ = ["MODEL_CLASS", "GliderParams", "HoverParams", "Kind", "ModelParams", "TorpedoParams",
           "Vehicle"]


class Kind(str, Enum):
    """The vehicle kinds: each has its own baseline rules and NLP model."""

    HOVER = "hover"
    TORPEDO = "torpedo"
    GLIDER = "glider"


@dataclass(frozen=True)
class HoverParams:
    """Hovering vehicle: independent surge and heave thrusters.

    Power ``P = k_heave*|w|^3 + k_surge*|u_h|^3`` [W] for heave speed ``w`` and
    horizontal speed ``u_h`` [m/s].

    Attributes
    ----------
    max_heave_speed : float
        Bound on ``|w|`` [m/s].
    k_heave, k_surge : float
        Power constants [W s^3/m^3].
    """

    max_heave_speed: float
    k_heave: float
    k_surge: float

    #: the vehicle moves vertically on its own thrusters: its attitude is a yaw only (the
    #: pitch stays 0) and ``max_speed``, the surge limits and a state's speed are horizontal
    independent_heave: ClassVar[bool] = True
    #: the pitch is a state of its own (rate bound, ``|theta| <= max_pitch`` at every
    #: knot, 0 at the start, reset between the rule-based plan's legs)
    pitch_state: ClassVar[bool] = False
    #: the surge speed may carry ``max_acceleration`` / ``max_deceleration``
    surge_acceleration: ClassVar[bool] = True

    def limits_text(self) -> str:
        """The kind-specific limits as short text (the ``auvopt vehicles`` table)."""
        return f"heave <= {self.max_heave_speed:g} m/s"

    def propulsion_power(self, uh: float, w: float) -> float:
        """Power [W] at horizontal speed ``uh`` and vertical speed ``w`` [m/s]:
        ``k_heave*|w|^3 + k_surge*uh^3``."""
        return self.k_heave * abs(w) ** 3 + self.k_surge * uh**3

    def vertical_speed_bound(self, vehicle: Vehicle) -> float:
        """Bound on ``|w|`` [m/s]: ``max_heave_speed``."""
        return self.max_heave_speed

    def pitch_limit(self) -> float:
        """Bound on a pitch state [rad]: none (``inf``), the pitch stays 0."""
        return math.inf

    def cubic_cruise(self) -> tuple[float, float] | None:
        """``(k, v_min)`` of the cruise power ``k*v^3`` [W] for ``v >= v_min`` [m/s]."""
        return self.k_surge, 0.0

    def relaxed_for_rules(self) -> HoverParams:
        """The parameters without the limits the rule-based plan ignores: all of them."""
        return self


@dataclass(frozen=True)
class TorpedoParams:
    """Torpedo-shaped vehicle: speed along the body axis, pitch and yaw rates.

    Power ``P = k_surge*|v|^3`` [W] for speed ``v`` [m/s].

    Attributes
    ----------
    max_pitch : float
        Bound on ``|theta|`` [rad].
    max_pitch_rate : float
        Bound on ``|dtheta/dt|`` [rad/s].
    k_surge : float
        Power constant [W s^3/m^3].
    min_speed : float
        Lower bound on ``v`` [m/s] at all times: the vehicle cannot stop; 0 (off) by
        default. The rule-based plan refuses its stops and holds; the optimiser and the
        verifier enforce it.
    min_turn_radius : float
        ``|r| <= v / min_turn_radius`` [m]; 0 (off: turns on the spot) by default. The
        rule-based plan refuses its turns on the spot; the optimiser and the verifier
        enforce it.
    """

    max_pitch: float
    max_pitch_rate: float
    k_surge: float
    min_speed: float = 0.0
    min_turn_radius: float = 0.0

    independent_heave: ClassVar[bool] = False
    pitch_state: ClassVar[bool] = True
    surge_acceleration: ClassVar[bool] = True

    def limits_text(self) -> str:
        """The kind-specific limits as short text (the ``auvopt vehicles`` table)."""
        return f"pitch <= {self.max_pitch:g} rad, pitch rate <= {self.max_pitch_rate:g} rad/s"

    def propulsion_power(self, uh: float, w: float) -> float:
        """Power [W] at horizontal speed ``uh`` and vertical speed ``w`` [m/s]:
        ``k_surge*v^3``, ``v = sqrt(uh^2 + w^2)``."""
        speed = math.sqrt(uh**2 + w**2)
        return self.k_surge * speed**3

    def vertical_speed_bound(self, vehicle: Vehicle) -> float:
        """Bound on ``|w|`` [m/s]: the vehicle's ``max_speed``."""
        return vehicle.max_speed

    def pitch_limit(self) -> float:
        """Bound on the pitch state ``|theta|`` [rad]: ``max_pitch``."""
        return self.max_pitch

    def cubic_cruise(self) -> tuple[float, float] | None:
        """``(k, v_min)`` of the cruise power ``k*v^3`` [W] for ``v >= v_min`` [m/s]."""
        return self.k_surge, self.min_speed

    def relaxed_for_rules(self) -> TorpedoParams:
        """The parameters without the limits the rule-based plan ignores (it refuses the
        stops and turns on the spot they forbid): no ``min_speed``, no ``min_turn_radius``."""
        return dataclasses.replace(self, min_speed=0.0, min_turn_radius=0.0)


@dataclass(frozen=True)
class GliderParams:
    """Buoyancy-driven glider with an Eriksen-type glide polar.

    Lift ``L = q l^2 a alpha``, drag ``D = q l^2 (b q^(-1/4) + c alpha^2)``,
    ``q = rho V^2 / 2``. A steady glide at path angle ``theta`` needs net buoyancy
    ``B = K (1 - sqrt(1 - 4/(lam tan^2 theta)))`` with
    ``lam = a^2 q^(1/4)/(b c)``, ``K = q l^2 a^2 sin|theta|/(2 c cos^2 theta)``;
    power ``P = |B| |V sin theta|`` [W].

    Attributes
    ----------
    min_pitch, max_pitch : float
        Bounds on the glide angle ``|theta|`` [rad].
    max_buoyancy : float
        Bound on ``|B|`` [N].
    polar_a, polar_b, polar_c : float
        Glide-polar coefficients ``a`` [1/rad], ``b`` [Pa^(1/4)], ``c`` [1/rad^2].
    water_density : float
        ``rho`` [kg/m^3].
    hull_length : float
        ``l`` [m].
    """

    min_pitch: float
    max_pitch: float
    max_buoyancy: float
    polar_a: float
    polar_b: float
    polar_c: float
    water_density: float
    hull_length: float

    independent_heave: ClassVar[bool] = False
    pitch_state: ClassVar[bool] = False
    #: the speed follows the buoyancy: no surge acceleration bounds
    surge_acceleration: ClassVar[bool] = False

    def limits_text(self) -> str:
        """The kind-specific limits as short text (the ``auvopt vehicles`` table)."""
        return (f"pitch {self.min_pitch:g}..{self.max_pitch:g} rad, "
                f"buoyancy <= {self.max_buoyancy:.4g} N")

    def propulsion_power(self, uh: float, w: float) -> float:
        """Power [W] at horizontal speed ``uh`` and vertical speed ``w`` [m/s]:
        ``|B| |w|`` with the steady-glide buoyancy (``nan`` past a stall); 0 at rest."""
        speed = math.sqrt(uh**2 + w**2)
        if speed == 0.0:
            return 0.0
        theta = math.atan2(w, uh)
        return abs(glide_buoyancy(self, speed, theta)) * abs(w)

    def vertical_speed_bound(self, vehicle: Vehicle) -> float:
        """Bound on ``|w|`` [m/s]: the vehicle's ``max_speed``."""
        return vehicle.max_speed

    def pitch_limit(self) -> float:
        """Bound on a pitch state [rad]: none (``inf``), the pitch is the path angle."""
        return math.inf

    def cubic_cruise(self) -> tuple[float, float] | None:
        """None: the cruise is a glide, not a ``k*v^3`` law."""
        return None

    def relaxed_for_rules(self) -> GliderParams:
        """The parameters without the limits the rule-based plan ignores: all of them."""
        return self


ModelParams = HoverParams | TorpedoParams | GliderParams

_MAY_BE_INF = frozenset({"battery_capacity", "max_acceleration", "max_deceleration"})
"""Vehicle options for which ``inf`` means no limit."""

MODEL_CLASS: dict[Kind, type[ModelParams]] = {
    Kind.HOVER: HoverParams, Kind.TORPEDO: TorpedoParams, Kind.GLIDER: GliderParams}
"""The parameter block of each kind."""

_KIND_OF = {cls: kind for kind, cls in MODEL_CLASS.items()}


@dataclass(frozen=True)
class Vehicle:
    """An AUV: shared limits plus its kind's parameter block.

    Attributes
    ----------
    name : str
        Display name (``"Remus"``).
    kind : Kind
        ``hover``, ``torpedo`` or ``glider``; matches the type of ``model``.
    max_depth : float
        Depth bound ``0 <= z <= max_depth`` [m].
    cruise_speed, max_speed : float
        Cruise and maximum speed through the water [m/s] (surge for hover and torpedo,
        glide speed for the glider).
    max_yaw_rate : float
        Bound on ``|dpsi/dt|`` [rad/s].
    hotel_power : float
        Constant electronics power [W], drawn always; 0 by default.
    battery_capacity : float
        Usable energy [J]; ``inf`` (unlimited) by default.
    max_acceleration : float
        Bound on the rate at which the surge speed grows [m/s^2]: the horizontal surge
        speed ``u_h`` of a hover vehicle, the speed ``v`` along the body axis of a
        torpedo. ``inf`` (no limit) by default. With a finite bound the vehicle starts and
        ends the mission at rest. Not supported for a glider, whose speed follows its
        buoyancy. Enforced by the optimisation planner and the verifier; the rule-based
        baseline ignores it.
    max_deceleration : float
        Bound on the rate at which the surge speed falls [m/s^2]; ``inf`` by default (a
        vehicle file defaults it to its ``max_acceleration``).
    k_yaw : float
        Yaw power constant [W s^3/rad^3]: turning at yaw rate ``r = dpsi/dt`` [rad/s]
        adds ``P += k_yaw*|r|^3`` [W] to the propulsion power, every kind. 0 (turns cost
        nothing) by default.
    model : HoverParams or TorpedoParams or GliderParams
        The kind-specific parameters.
    description, source : str
        Free text from the vehicle file.
    file : str
        Where the vehicle was read from.
    """

    name: str
    kind: Kind
    max_depth: float
    cruise_speed: float
    max_speed: float
    max_yaw_rate: float
    model: ModelParams
    hotel_power: float = 0.0
    battery_capacity: float = math.inf
    max_acceleration: float = math.inf
    max_deceleration: float = math.inf
    k_yaw: float = 0.0
    description: str = ""
    source: str = ""
    file: str = ""

    def __post_init__(self) -> None:
        if _KIND_OF[type(self.model)] is not self.kind:
            raise InvalidInput(
                f"vehicle {self.name!r}: kind {self.kind.value!r} does not match "
                f"parameters of type {type(self.model).__name__}"
            )

    def with_options(self, **overrides: float) -> Vehicle:
        """A copy with some parameters replaced, shared or kind-specific.

        Unknown names raise :class:`~auvopt.InvalidInput` listing the known ones;
        values are checked as a vehicle file's would be (finite, non-negative; ``inf`` is
        allowed for ``battery_capacity``, ``max_acceleration`` and ``max_deceleration``,
        where it means no limit), then by :meth:`check_limits`.
        """
        shared = {f.name for f in dataclasses.fields(self)} - {"name", "kind", "model",
                                                               "description", "source", "file"}
        specific = {f.name for f in dataclasses.fields(self.model)}
        unknown = sorted(set(overrides) - shared - specific)
        if unknown:
            raise InvalidInput(
                f"unknown vehicle option(s) {unknown} for a {self.kind.value} vehicle; "
                f"known: {sorted(shared | specific)}"
            )
        for key, value in overrides.items():
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
                raise InvalidInput(f"vehicle option {key} must be a number, got {value!r}")
            if key in _MAY_BE_INF:
                if math.isnan(value) or value < 0:
                    raise InvalidInput(f"vehicle option {key} must be >= 0 (inf: no limit), "
                                       f"got {value}")
            elif math.isnan(value) or value < 0 or math.isinf(value):
                raise InvalidInput(f"vehicle option {key} must be finite and >= 0, got {value}")
        own: dict[str, Any] = {k: float(v) for k, v in overrides.items() if k in specific}
        common: dict[str, Any] = {k: float(v) for k, v in overrides.items() if k in shared}
        out = dataclasses.replace(self, model=dataclasses.replace(self.model, **own), **common)
        out.check_limits()
        return out

    def check_limits(self) -> None:
        """The rules of a vehicle file on the values: limits and constants > 0 (except
        ``hotel_power``, ``min_speed``, ``min_turn_radius`` and ``k_yaw``, >= 0),
        ``cruise_speed <= max_speed``, ``min_speed <= max_speed``, ``min_pitch <= max_pitch
        < pi/2``; ``max_acceleration`` and ``max_deceleration`` > 0 and may be ``inf`` (no
        limit), which they must be for a glider (its speed follows the buoyancy).

        Raises
        ------
        InvalidInput
            Naming the parameter, its value and the rule.
        """
        may_be_zero = {"hotel_power", "min_speed", "min_turn_radius", "k_yaw"}
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                  if isinstance(getattr(self, f.name), float)}
        values.update({f.name: getattr(self.model, f.name)
                       for f in dataclasses.fields(self.model)})
        for key, value in values.items():
            if not value >= 0 or (value == 0 and key not in may_be_zero):
                rule = ">= 0" if key in may_be_zero else "> 0"
                raise InvalidInput(f"vehicle {self.name!r}: {key}={value:g} must be {rule}")
        pairs = [("cruise_speed", "max_speed"), ("min_speed", "max_speed"),
                 ("min_pitch", "max_pitch")]
        for lo, hi in pairs:
            if lo in values and hi in values and values[lo] > values[hi]:
                raise InvalidInput(f"vehicle {self.name!r}: {lo}={values[lo]:g} exceeds "
                                   f"{hi}={values[hi]:g}")
        if values.get("max_pitch", 0.0) >= math.pi / 2:
            raise InvalidInput(f"vehicle {self.name!r}: max_pitch={values['max_pitch']:g} rad "
                               f"must be below pi/2")
        if not self.model.surge_acceleration:
            for key in ("max_acceleration", "max_deceleration"):
                bound = float(getattr(self, key))
                if math.isfinite(bound):
                    raise InvalidInput(
                        f"vehicle {self.name!r}: {key}={bound:g} m/s^2 is not supported for "
                        f"a {self.kind.value}, whose speed follows its buoyancy; leave {key} "
                        f"at inf (no limit)")
