"""Reproducible hard missions: where the paper's rules cannot fly, on fixed seeds.

The mission sets of ``benchmarks/hard_missions.py`` and of the tests of
``docs/models.md`` §5-§6, so that both draw the same missions:

- :func:`glider_transits`: SeaGlider legs of 0.5-5 km between depths across the
  envelope, each given 1.3-5x its shortest time by the mean-speed bound;
- :func:`torpedo_missions`: the paper's mission, a U-turn and random 2-3 waypoint
  missions for a torpedo (a time 1.5-5x the straight line at full speed per leg);
- :func:`multi_leg_mission`: a random 3-5 waypoint mission of a bundled vehicle (each
  leg 1.3-4x its fastest straight time plus a half turn).
"""

from __future__ import annotations

import math

import numpy as np

from auvopt.nlp.models.glider import glide_progress
from auvopt.vehicle import GliderParams, Vehicle
from auvopt.vehicle.files import load_vehicle
from auvopt.waypoint import Waypoint

__all__ = ["glider_transits", "multi_leg_mission", "torpedo_missions"]


def glider_transits(n: int, seed: int, vehicle: Vehicle | None = None) -> list[list[Waypoint]]:
    """``n`` one-leg transits (see the module docstring), drawn with ``seed``."""
    glider = vehicle or load_vehicle("seaglider")
    if not isinstance(glider.model, GliderParams):
        raise TypeError(f"{glider.name} is not a glider")
    u_max, w_max = glide_progress(glider.model, glider.max_speed)
    rng, out = np.random.default_rng(seed), []
    for _ in range(n):
        length, angle = rng.uniform(500, 5000), rng.uniform(-math.pi, math.pi)
        z0, z1 = rng.uniform(0, 0.9 * glider.max_depth, size=2)
        shortest = max(length / u_max, abs(z1 - z0) / w_max)
        out.append([Waypoint(0.0, 0.0, 0.0, float(z0)),
                    Waypoint(float(rng.uniform(1.3, 5.0) * shortest),
                             float(length * math.cos(angle)), float(length * math.sin(angle)),
                             float(z1))])
    return out


def torpedo_missions(n: int, seed: int, max_speed: float = 2.3) -> list[list[Waypoint]]:
    """The paper's mission, a U-turn and ``n`` random 2-3 waypoint missions."""
    rng = np.random.default_rng(seed)
    out = [[Waypoint(0.0, 0, 0, 0), Waypoint(200.0, 15, 0, 40)],
           [Waypoint(0.0, 0, 0, 10), Waypoint(120.0, 100, 0, 10), Waypoint(300.0, 0, 10, 10)]]
    for _ in range(n):
        wps = [Waypoint(0.0, 0.0, 0.0, float(rng.uniform(0, 60)))]
        for _ in range(int(rng.integers(1, 3))):
            p = rng.uniform([-150, -150, 0], [150, 150, 80])
            d = math.dist(p, wps[-1].position)
            t = float(wps[-1].t) + rng.uniform(1.5, 5.0) * max(d, 5.0) / max_speed  # type: ignore[arg-type]
            wps.append(Waypoint(t, *map(float, p)))
        out.append(wps)
    return out


def multi_leg_mission(vehicle: Vehicle, rng: np.random.Generator) -> list[Waypoint]:
    """A random 3-5 waypoint mission in a 240 m box, 0-60 m deep."""
    wps = [Waypoint(0.0, 0.0, 0.0, float(rng.uniform(0, 40)))]
    heave = vehicle.model.vertical_speed_bound(vehicle)
    for _ in range(int(rng.integers(2, 5))):
        p = rng.uniform([-120, -120, 0], [120, 120, 60])
        d, dz = math.dist(p[:2], wps[-1].position[:2]), abs(p[2] - wps[-1].z)
        fastest = max(d / vehicle.max_speed, dz / heave, 1.0) + math.pi / vehicle.max_yaw_rate
        t = float(wps[-1].t) + rng.uniform(1.3, 4.0) * fastest  # type: ignore[arg-type]
        wps.append(Waypoint(t, *map(float, p)))
    return wps
