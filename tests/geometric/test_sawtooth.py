"""The saw-tooth transit of a glider (docs/models.md §5): closed forms of its glides, its
depth band, and a verified trajectory."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

import auvopt
from auvopt import Waypoint
from auvopt.geometric.sawtooth import band_of, earliest_duration, leg_glides
from auvopt.geometric.transit import sawtooth_trajectory, transit_durations
from auvopt.nlp.models.glider import glide_progress
from auvopt.vehicle.power import glide_buoyancy, glide_speed_range
from auvopt.verify import verify

from ..problems import assert_verified

GLIDER = auvopt.load_vehicle("seaglider")
G = GLIDER.model
BAND = band_of(GLIDER.max_depth, 274.249, 298.123)


def test_band_is_the_envelope_less_a_margin_and_holds_the_ends() -> None:
    assert band_of(1000.0, 274.0, 298.0) == (5.0, 995.0)
    assert band_of(1000.0, 0.0, 998.0) == (0.0, 998.0)  # the leg's own ends are inside
    assert band_of(1000.0, 100.0, 200.0, floor=600.0) == (5.0, 595.0)
    assert band_of(1000.0, 100.0, 200.0, floor=600.0, top=50.0) == (55.0, 595.0)
    assert band_of(1000.0, 20.0, 200.0, top=50.0) == (20.0, 995.0)


class Shelf(auvopt.Constraint):
    """A user's depth band, 10-70 m everywhere, that a saw-tooth is told of."""

    name = "shelf"

    def symbolic(self, p: ca.SX, t: ca.SX) -> ca.SX:
        return ca.vertcat(p[2] - 10.0, 70.0 - p[2])

    def clearance(self, p: np.ndarray, t: np.ndarray) -> np.ndarray:
        return np.column_stack([p[:, 2] - 10.0, 70.0 - p[:, 2]])

    def depth_band(self) -> tuple[float, float]:
        return 10.0, 70.0


#: a leg whose free saw-tooth turns at 101 m
SHELF_LEG = [Waypoint(0.0, 103.8, 66.0, 57.4), Waypoint(1255.3, -111.0, -107.9, 51.5)]


@pytest.mark.parametrize("constraint", [
    auvopt.OperatingArea([(-141, -138), (136, -138), (136, 96), (-141, 96)], max_depth=80.0),
    Shelf()], ids=["area", "user"])
def test_turning_points_keep_inside_a_constraints_depth_band(
        constraint: auvopt.Constraint) -> None:
    free = sawtooth_trajectory(GLIDER, SHELF_LEG)
    assert free is not None and max(w.z for w in free.waypoints) > 100.0
    env = auvopt.Environment(constraints=(constraint,))
    traj = sawtooth_trajectory(GLIDER, SHELF_LEG, environment=env)
    assert traj is not None
    top, bottom = constraint.depth_band()
    depths = [w.z for w in traj.waypoints]
    assert top <= min(depths) and max(depths) <= bottom
    assert verify(GLIDER, traj, SHELF_LEG, environment=env).passed


@pytest.mark.parametrize("slack", [1.3, 2.0, 5.0])
def test_glides_keep_the_closed_forms(slack: float) -> None:
    """h = sum |dz_i| / tan(theta), T = h / (V cos theta), every glide feasible."""
    h, z0, z1 = 1841.8246, 274.249, 298.123
    duration = slack * earliest_duration(G, GLIDER.max_speed, h, z0, z1, BAND)
    glides = leg_glides(G, GLIDER.max_speed, h, z0, z1, duration, BAND)
    assert glides is not None
    assert glides.depths[0] == z0 and glides.depths[-1] == z1
    assert glides.travel == pytest.approx(h * math.tan(glides.angle), rel=1e-12)
    assert h / (glides.speed * math.cos(glides.angle)) == pytest.approx(duration, rel=1e-12)
    v_lo, v_hi = glide_speed_range(G, GLIDER.max_speed, glides.angle)
    assert v_lo < glides.speed < v_hi
    assert G.min_pitch <= glides.angle <= G.max_pitch
    assert all(BAND[0] <= d <= BAND[1] for d in glides.depths)
    signs = np.sign(np.diff(glides.depths))
    assert np.all(signs[1:] == -signs[:-1])  # dives and climbs alternate


def test_least_energy_angle_on_the_grid() -> None:
    """The chosen angle's |B| Z is the least over the angles where glides exist."""
    h, z0, z1, duration = 1841.8246, 274.249, 298.123, 12249.408
    best = leg_glides(G, GLIDER.max_speed, h, z0, z1, duration, BAND)
    assert best is not None
    cost = abs(glide_buoyancy(G, best.speed, best.angle)) * best.travel
    for angle in np.linspace(G.min_pitch, G.max_pitch, 48):
        speed = h / (duration * math.cos(angle))
        v_lo, v_hi = glide_speed_range(G, GLIDER.max_speed, float(angle))
        if v_lo < speed < v_hi:
            other = abs(glide_buoyancy(G, speed, float(angle))) * h * math.tan(angle)
            assert cost <= other * (1 + 1e-12)


@pytest.mark.parametrize("count", [2, 4, 6])
def test_glide_count_asked_for(count: int) -> None:
    glides = leg_glides(G, GLIDER.max_speed, 3000.0, 100.0, 100.0, 20000.0, BAND, count)
    assert glides is not None and glides.count == count


def test_no_glides_when_too_fast_or_vertical() -> None:
    fastest = earliest_duration(G, GLIDER.max_speed, 2000.0, 100.0, 100.0, BAND)
    assert leg_glides(G, GLIDER.max_speed, 2000.0, 100.0, 100.0, 0.9 * fastest, BAND) is None
    assert leg_glides(G, GLIDER.max_speed, 0.0, 100.0, 300.0, 5000.0, BAND) is None


def test_earliest_duration_is_near_the_proof_bound() -> None:
    """The fastest saw-tooth is within 1 % of the mean-speed bound h / u_max."""
    u_max, _ = glide_progress(G, GLIDER.max_speed)
    h = 2500.0
    fastest = earliest_duration(G, GLIDER.max_speed, h, 300.0, 320.0, BAND)
    assert h / u_max <= fastest <= 1.01 * h / u_max


def test_transit_trajectory_verifies_and_prices_its_glides() -> None:
    wps = [Waypoint(0.0, 0.0, 0.0, 274.249), Waypoint(12249.408, -1747.627, -581.479, 298.123)]
    assert_verified(GLIDER, sawtooth_trajectory(GLIDER, wps), wps, "sawtooth")


def test_later_legs_turn_in_place_first() -> None:
    wps = [Waypoint(0.0, 0.0, 0.0, 100.0), Waypoint(8000.0, 1500.0, 0.0, 500.0),
           Waypoint(20000.0, 1500.0, 2000.0, 50.0)]
    durations = transit_durations(GLIDER, wps)
    assert durations is not None and all(math.isfinite(d) and d > 0 for d in durations)
    traj = sawtooth_trajectory(GLIDER, wps)
    assert traj is not None and "set yaw" in traj.actions
    assert verify(GLIDER, traj, wps).passed
