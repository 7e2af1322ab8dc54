"""The mission environment: current, seabed with a minimum altitude, and no-go zones."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from auvopt.constraints.base import Constraint, check_constraints, clearance_matrix
from auvopt.environment._base import Keyed
from auvopt.environment._checks import FloatArray, as_points, nonnegative
from auvopt.environment.currents import CurrentField, GriddedCurrent
from auvopt.environment.seabed import GriddedSeabed, Seabed, SeabedClearance
from auvopt.environment.zones import Zone
from auvopt.errors import InfeasibleMission, InvalidInput
from auvopt.waypoint import Waypoint

__all__ = ["LAND_CLEARANCE", "Environment", "check_environment", "with_constraints"]

#: water a path needs under it at the surface [m]: a floor ``h - min_altitude`` shallower
#: than this is land to the guesses (``docs/environment.md`` §4.1)
LAND_CLEARANCE = 0.5


def _zones(value: object) -> tuple[Zone, ...]:
    """``value`` as a tuple of zones (any sequence of :class:`Zone`: a :class:`Cylinder`,
    a :class:`Sphere` or a user's own subclass)."""
    if isinstance(value, Zone) or not isinstance(value, Sequence) or isinstance(value, str):
        raise InvalidInput(f"Environment.zones must be a sequence of zones (Cylinder, "
                           f"Sphere or another Zone), got {value!r}")
    for i, zone in enumerate(value):
        if not isinstance(zone, Zone):
            raise InvalidInput(f"Environment.zones[{i}] must be a Zone (a Cylinder, a "
                               f"Sphere or a subclass), got {zone!r}")
    return tuple(value)


@dataclass(frozen=True, eq=False)
class Environment(Keyed):
    """Where the mission is flown.

    The vehicle must keep ``z <= floor(x, y) = h(x, y) - min_altitude`` (``h`` the seabed
    depth, ``z`` depth positive down) and every zone's clearance ``>= 0``; the current
    ``c(p, t)`` moves the water (ground velocity = water-relative velocity + ``c``).

    Parameters
    ----------
    current : CurrentField or None
        Water velocity field; None: still water.
    seabed : Seabed or None
        Seabed depth; None: unbounded depth (only the vehicle's ``max_depth`` applies).
    min_altitude : float
        Minimum height above the seabed ``>= 0`` [m]; 0 by default.
    zones : sequence of Zone
        No-go zones (:class:`~auvopt.Cylinder`, :class:`~auvopt.Sphere` or a user's
        :class:`~auvopt.environment.Zone` subclass; stored as a tuple); none by default.
    constraints : sequence of Constraint
        The user's own and the library's position-and-time constraints
        (:class:`~auvopt.constraints.Constraint`, ``docs/constraints.md``): each one's
        clearance ``>= 0`` wherever the vehicle is; none by default.
    """

    current: CurrentField | None = None
    seabed: Seabed | None = None
    min_altitude: float = 0.0
    zones: tuple[Zone, ...] = ()
    constraints: tuple[Constraint, ...] = ()

    def __post_init__(self) -> None:
        if self.current is not None and not isinstance(self.current, CurrentField):
            raise InvalidInput(f"Environment.current must be a CurrentField or None, "
                               f"got {self.current!r}")
        if self.seabed is not None and not isinstance(self.seabed, Seabed):
            raise InvalidInput(f"Environment.seabed must be a Seabed or None, "
                               f"got {self.seabed!r}")
        object.__setattr__(self, "min_altitude",
                           nonnegative("Environment.min_altitude", self.min_altitude))
        object.__setattr__(self, "zones", _zones(self.zones))
        object.__setattr__(self, "constraints", check_constraints(self.constraints))

    @property
    def key(self) -> tuple[Any, ...]:
        """Content key: the keys of the current, seabed, zones and constraints plus
        ``min_altitude``."""
        return ("Environment",
                None if self.current is None else self.current.key,
                None if self.seabed is None else self.seabed.key,
                self.min_altitude,
                tuple(z.key for z in self.zones),
                tuple(c.key for c in self.constraints))

    @property
    def clearances(self) -> tuple[Constraint, ...]:
        """Every condition on where and when the vehicle may be, each a
        :class:`~auvopt.constraints.Constraint` with ``clearance >= 0``, in the order the
        planner enforces them: the seabed's :class:`~auvopt.environment.SeabedClearance`
        (``h(x, y) - min_altitude - z >= 0``), the zones, then :attr:`constraints`."""
        bed = () if self.seabed is None else (SeabedClearance(self.seabed, self.min_altitude),)
        return (*bed, *self.zones, *self.constraints)

    @property
    def reaches_surface(self) -> bool:
        """Whether the floor ``h - min_altitude`` comes within ``LAND_CLEARANCE`` (0.5 m) of the
        surface somewhere (land, or water too shallow to pass over): from the seabed's
        :attr:`~auvopt.environment.Seabed.shallowest`; False when it cannot say."""
        low = None if self.seabed is None else self.seabed.shallowest
        return low is not None and low - self.min_altitude < LAND_CLEARANCE

    @property
    def is_calm(self) -> bool:
        """True when nothing is set: no current, no seabed, no zones, no constraints."""
        return self.current is None and not self.clearances

    def floor(self, xy: ArrayLike) -> FloatArray:
        """Deepest allowed depth ``h(x, y) - min_altitude`` [m] at ``xy`` of shape ``(n, 2)``.

        ``inf`` everywhere when there is no seabed.
        """
        q = as_points(xy, 2, "xy")
        if self.seabed is None:
            return np.full(q.shape[0], math.inf)
        out: FloatArray = self.seabed.depth(q) - self.min_altitude
        return out

    def check_mission(self, waypoints: Sequence[Waypoint]) -> None:
        """Raise :class:`~auvopt.errors.InfeasibleMission` if a waypoint is not allowed.

        A waypoint ``i`` below the floor raises ``limit="seabed"`` (``value`` its depth,
        ``bound`` the floor); one inside a zone (clearance ``< 0``) raises
        ``limit="no_go_zone"`` (``value`` the clearance, ``bound`` 0); one where the
        seabed is at or above the surface raises ``limit="land"``. A waypoint outside the
        box (or a time outside the time axis) of a gridded current or seabed raises
        :class:`~auvopt.errors.InvalidInput`. ``leg`` is the leg
        arriving at the waypoint (``i - 1``; 0 for the first waypoint). Waypoints are
        checked in order, the seabed before the zones.
        """
        if not waypoints:
            return
        pos = np.array([w.position for w in waypoints], dtype=np.float64)
        self._check_extent(pos)
        self._check_times([w.t for w in waypoints])
        floor = self.floor(pos[:, :2])
        for i, z in enumerate(pos[:, 2]):
            if z > floor[i]:
                if floor[i] + self.min_altitude <= 0.0:
                    raise InfeasibleMission(
                        f"waypoint {i} at (x, y) = ({pos[i, 0]:g}, {pos[i, 1]:g}) m is on land "
                        f"(the seabed there is {-(floor[i] + self.min_altitude):g} m above the "
                        "surface)", limit="land", value=float(z), bound=float(floor[i]),
                        leg=max(i - 1, 0))
                raise self._seabed_error(i, float(z), float(floor[i]))
            for zone in self.zones:
                c = float(zone.clearance(pos[i:i + 1])[0])
                if c < 0.0:
                    raise _zone_error(i, zone, c)
        self._check_constraints(waypoints, pos)

    def _check_constraints(self, waypoints: Sequence[Waypoint], pos: FloatArray) -> None:
        """InfeasibleMission for a timed waypoint where a constraint's clearance is below
        ``-tolerance``: the vehicle must be there then, so no trajectory keeps it."""
        timed = [i for i, w in enumerate(waypoints) if w.t is not None]
        if not timed or not self.constraints:
            return
        t = np.array([float(waypoints[i].t) for i in timed])  # type: ignore[arg-type]
        for c in self.constraints:
            values = clearance_matrix(c, pos[timed], t)
            bad = np.flatnonzero(np.any(values < -c.tolerance, axis=1))
            if bad.size:
                k = int(bad[0])
                i, v = timed[k], float(np.min(values[k]))
                raise InfeasibleMission(
                    f"waypoint {i} at ({pos[i, 0]:g}, {pos[i, 1]:g}, {pos[i, 2]:g}) m, "
                    f"t={t[k]:g} s breaks constraint {c.label!r}: clearance {v:g} < 0 "
                    "(proof: the vehicle must be there at that time)",
                    limit=c.label, value=v, bound=0.0, leg=max(i - 1, 0))

    def _check_extent(self, pos: FloatArray) -> None:
        """InvalidInput for a waypoint outside a gridded field's box, where the field
        would only repeat its edge values."""
        for what, f in (("current", self.current), ("seabed", self.seabed)):
            if not isinstance(f, (GriddedCurrent, GriddedSeabed)):
                continue
            tol = 1e-9 * max(1.0, float(f.x[-1] - f.x[0]), float(f.y[-1] - f.y[0]))
            out = ((pos[:, 0] < f.x[0] - tol) | (pos[:, 0] > f.x[-1] + tol)
                   | (pos[:, 1] < f.y[0] - tol) | (pos[:, 1] > f.y[-1] + tol))
            if np.any(out):
                i = int(np.argmax(out))
                raise InvalidInput(
                    f"waypoint {i} at (x, y) = ({pos[i, 0]:g}, {pos[i, 1]:g}) m lies outside "
                    f"the gridded {what}'s extent x {f.x[0]:g}..{f.x[-1]:g} m, y "
                    f"{f.y[0]:g}..{f.y[-1]:g} m, where the field would only repeat its edge "
                    "values; extend the data or move the waypoint")

    def _check_times(self, times: Sequence[float | None]) -> None:
        """InvalidInput for a waypoint time outside a gridded current's time axis."""
        if not isinstance(self.current, GriddedCurrent) or self.current.t is None:
            return
        t = self.current.t
        for i, ti in enumerate(times):
            if ti is not None and not t[0] - 1e-9 <= ti <= t[-1] + 1e-9:
                raise InvalidInput(
                    f"waypoint {i} at t={ti:g} s lies outside the gridded current's time "
                    f"axis {t[0]:g}..{t[-1]:g} s, where the field would only repeat its "
                    "first or last step; choose another start or extend the data")

    def _seabed_error(self, i: int, z: float, floor: float) -> InfeasibleMission:
        return InfeasibleMission(
            f"waypoint {i} at depth z={z:g} m is below the floor {floor:g} m "
            f"(seabed depth minus min_altitude={self.min_altitude:g} m)",
            limit="seabed", value=z, bound=floor, leg=max(i - 1, 0))


def _zone_error(i: int, zone: Zone, clearance: float) -> InfeasibleMission:
    return InfeasibleMission(
        f"waypoint {i} is inside no-go zone {zone.label!r}: clearance {clearance:g} m < 0 "
        f"(radius {zone.radius:g} m + margin {zone.margin:g} m)",
        limit="no_go_zone", value=clearance, bound=0.0, leg=max(i - 1, 0))


def with_constraints(environment: Environment | None, constraints: object
                     ) -> Environment | None:
    """``environment`` with ``constraints`` (None or a sequence of
    :class:`~auvopt.constraints.Constraint`) added to its own; unchanged when there are
    none.

    Raises
    ------
    InvalidInput
        For an environment that is not one, or a constraint that is not one.
    """
    env = check_environment(environment)
    extra = check_constraints(constraints)
    if not extra:
        return env
    if env is None:
        return Environment(constraints=extra)
    return Environment(current=env.current, seabed=env.seabed, min_altitude=env.min_altitude,
                       zones=env.zones, constraints=(*env.constraints, *extra))


def check_environment(environment: object) -> Environment | None:
    """``environment`` if it is an :class:`Environment` or None.

    Raises
    ------
    InvalidInput
        For anything else, naming its type.
    """
    if environment is None or isinstance(environment, Environment):
        return environment
    raise InvalidInput(f"environment must be an auvopt.Environment or None, got "
                       f"{type(environment).__name__}")
