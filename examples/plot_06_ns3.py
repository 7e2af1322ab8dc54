"""
Into ns-3: a waypoint file
==========================

ns-3's ``WaypointMobilityModel`` moves a node in straight lines at constant speed
between timed waypoints, which is what an auvopt trajectory is. :func:`auvopt.thin`
keeps the fewest waypoints within a tolerance of the trajectory at every time, and
:func:`auvopt.output.ns3.write_waypoints` writes them as ``time x y z`` lines that a
C++ scenario (``docs/ns3_waypoints.cc``) or :func:`auvopt.output.ns3.install` (the
``ns3`` extra) reads back exactly (``docs/ns3.md``).
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import auvopt
from auvopt.output.ns3 import load_waypoints, write_waypoints

typhoon = auvopt.load_vehicle("typhoon")
mission = [auvopt.Waypoint(0.0, 0.0, 0.0, 0.0), auvopt.Waypoint(150.0, 40.0, 0.0, 10.0),
           auvopt.Waypoint(300.0, 40.0, 30.0, 25.0)]
traj = auvopt.plan(typhoon, mission)

out = Path(tempfile.mkdtemp(prefix="auvopt-ns3-")) / "typhoon.waypoints"
write_waypoints(traj, out, tolerance=0.05)  # within 5 cm of the plan at every time
text = out.read_text()
print("\n".join(line for line in text.splitlines() if not line.startswith("#"))[:400])
kept = load_waypoints(out)
print(f"{len(traj.waypoints)} waypoints planned, {len(kept)} written to {out}")

# %%
# What ns-3 will fly
# ------------------
#
# The thinned waypoints, interpolated linearly in time as ``WaypointMobilityModel``
# does, against the planned trajectory: the largest distance at any time is within the
# tolerance.

t = np.linspace(traj.start_time, traj.end_time, 3001)
planned = traj.positions(t)
wt = np.array([w.t for w in kept])
ns3 = np.column_stack([np.interp(t, wt, [getattr(w, axis) for w in kept]) for axis in "xyz"])
print(f"largest distance from the plan: {np.linalg.norm(planned - ns3, axis=1).max():.4f} m")

fig, ax = plt.subplots(figsize=(7.0, 4.0), layout="constrained")
ax.plot(planned[:, 0], planned[:, 2], label="planned trajectory")
ax.plot([w.x for w in kept], [w.z for w in kept], "o--", ms=5,
        label=f"ns-3 waypoints ({len(kept)})")
ax.invert_yaxis()
ax.set_xlabel("x [m]")
ax.set_ylabel("depth z [m]")
ax.set_title("Typhoon: x-z view of the plan and of its ns-3 waypoints")
ax.grid(True, alpha=0.3)
ax.legend(fontsize="small")
plt.show()
