"""The vehicle's actual state at one time: what a re-plan starts from
(``docs/replanning.md``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from auvopt.environment import Environment, check_environment
from auvopt.errors import InvalidInput
from auvopt.nlp.guess_env import midpoint_current
from auvopt.trajectory import Trajectory
from auvopt.vehicle import Vehicle
from auvopt.verify import DEFAULT_TOLERANCES
from auvopt.waypoint import Waypoint, finite_number

__all__ = ["VehicleState"]


@dataclass(frozen=True)
class VehicleState:
    """Where the vehicle is and how it moves at one instant.

    Parameters
    ----------
    x, y : float
        Horizontal position [m].
    z : float
        Depth [m], positive down.
    yaw : float
        Heading [rad] (any winding; compared wrapped).
    pitch : float
        Flight-path angle [rad], positive descending (a torpedo's pitch state; hover
        vehicles have none and gliders steer it as a control, so it is ignored for them).
    speed : float
        Surge speed through the water [m/s], >= 0: horizontal for a hover vehicle (its
        heave is separate), along the path otherwise.
    """

    x: float
    y: float
    z: float
    yaw: float = 0.0
    pitch: float = 0.0
    speed: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "z", "yaw", "pitch", "speed"):
            object.__setattr__(self, name, finite_number(f"VehicleState.{name}",
                                                         getattr(self, name)))
        if self.speed < 0.0:
            raise InvalidInput(f"VehicleState.speed must be >= 0 m/s, got {self.speed:g}")

    @property
    def position(self) -> tuple[float, float, float]:
        """``(x, y, z)`` [m]."""
        return (self.x, self.y, self.z)

    def waypoint(self, t: float) -> Waypoint:
        """The state's position as a waypoint at time ``t`` [s]."""
        return Waypoint(t, self.x, self.y, self.z)

    def check(self, vehicle: Vehicle) -> None:
        """Reject a state outside the vehicle's envelope.

        Enforced within the verifier's default tolerances (``auvopt.verify.Tolerances``:
        a state that a verified plan passes through is accepted):
        ``-depth <= z <= max_depth + depth``, ``speed <= max_speed (1 + speed_rtol)`` and,
        for a torpedo, ``|pitch| <= max_pitch + angle``.

        Raises
        ------
        InvalidInput
            Naming the offending value and the limit.
        """
        tol = DEFAULT_TOLERANCES
        if self.z < -tol.depth:
            raise InvalidInput(f"state depth z={self.z:g} m is above the sea surface (z >= 0)")
        if self.z > vehicle.max_depth + tol.depth:
            raise InvalidInput(f"state depth z={self.z:g} m exceeds {vehicle.name}'s "
                               f"max_depth {vehicle.max_depth:g} m")
        if self.speed > vehicle.max_speed * (1 + tol.speed_rtol):
            raise InvalidInput(f"state speed {self.speed:.9g} m/s exceeds {vehicle.name}'s "
                               f"max_speed {vehicle.max_speed:g} m/s")
        limit = vehicle.model.pitch_limit()  # inf: the pitch is no state of its own
        if abs(self.pitch) > limit + tol.angle:
            raise InvalidInput(f"state pitch {self.pitch:g} rad exceeds {vehicle.name}'s "
                               f"max_pitch {limit:g} rad")

    @classmethod
    def from_trajectory(cls, trajectory: Trajectory, t: float, *,
                        vehicle: Vehicle | None = None,
                        environment: Environment | None = None) -> VehicleState:
        """The state a trajectory commands at time ``t``.

        Position ``trajectory.positions(t)``, yaw and pitch ``trajectory.attitude(t)``;
        the speed is that of the segment flown from ``t`` on (right-continuous) through the
        water: its ground velocity minus the ``environment``'s current at the chord's
        midpoint (the planner's model, ``docs/environment.md``); horizontal for a hover
        ``vehicle``.

        Raises
        ------
        InvalidInput
            ``t`` outside the trajectory's span.
        """
        env = check_environment(environment)
        tt = finite_number("VehicleState.t", t)
        p = trajectory.positions(tt)[0]
        yaw, pitch = trajectory.attitude(tt)[0]
        times, points = trajectory.times, trajectory.points
        k = int(np.clip(np.searchsorted(times, tt, side="right") - 1, 0, len(times) - 2))
        v = trajectory.velocities(tt)[0]
        if times[k + 1] > times[k]:
            v = v - midpoint_current(env, points[k:k + 2], times[k:k + 2])[0]
        horizontal = vehicle is not None and vehicle.model.independent_heave
        speed = float(np.hypot(v[0], v[1]) if horizontal else np.linalg.norm(v))
        return cls(float(p[0]), float(p[1]), float(p[2]), float(yaw), float(pitch), speed)
