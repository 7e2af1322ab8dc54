"""
A glider's long transit: the saw-tooth
======================================

The paper's rules fly a glider leg as one dive and one climb at the glide angle. On a
10 km SeaGlider transit at 10 m depth in 40000 s (about 11 h) that dive would reach
1234 m, below the vehicle's 1000 m envelope, so :func:`auvopt.check_path` refuses the
mission. :func:`auvopt.plan` starts instead from a saw-tooth of straight glides at one
path angle and one speed, turning inside the envelope (``docs/models.md`` §5.2,
:func:`auvopt.geometric.transit.sawtooth_trajectory`), every bound holding by
construction, and optimises from there.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import auvopt
from auvopt import Waypoint
from auvopt.geometric.transit import sawtooth_trajectory

glider = auvopt.load_vehicle("seaglider")
mission = [Waypoint(0.0, 0.0, 0.0, 10.0), Waypoint(40000.0, 10000.0, 0.0, 10.0)]

try:
    auvopt.check_path(glider, mission)
except auvopt.InfeasibleMission as err:
    print(f"the rules cannot fly it: {str(err)[:150]}...")

guess = sawtooth_trajectory(glider, mission)
best = auvopt.plan(glider, mission)
for name, traj in (("saw-tooth guess", guess), ("plan (NLP)", best)):
    report = auvopt.verify.verify(glider, traj, mission)
    print(f"{name}: {traj.energy:.1f} J, {len(traj.waypoints)} waypoints, "
          f"verified {report.passed}")

# %%
# Depth along the track
# ---------------------
#
# Distance along the straight line from start to stop against depth: the guess's
# two dives and two climbs, and the optimum that the NLP finds from it.

a, b = mission
heading = np.array([b.x - a.x, b.y - a.y]) / math.hypot(b.x - a.x, b.y - a.y)
fig, ax = plt.subplots(figsize=(8.0, 3.6), layout="constrained")
for traj, style, label in ((guess, "--", "saw-tooth guess"), (best, "-", "plan (NLP)")):
    t = np.union1d(np.linspace(traj.start_time, traj.end_time, 2000), traj.times)
    p = traj.positions(t)
    ax.plot((p[:, :2] - [a.x, a.y]) @ heading, p[:, 2], style,
            label=f"{label}: {traj.energy:.1f} J")
ax.axhline(glider.max_depth, color="0.5", lw=0.8, ls=":", label="max_depth")
ax.invert_yaxis()
ax.set_xlabel("distance along the track [m]")
ax.set_ylabel("depth z [m]")
ax.set_title(f"SeaGlider, {math.hypot(b.x - a.x, b.y - a.y) / 1000:.2f} km in {b.t:.0f} s")
ax.grid(True, alpha=0.3)
ax.legend(fontsize="small")
plt.show()
