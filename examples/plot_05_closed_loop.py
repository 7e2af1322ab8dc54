"""
Re-planning in the closed loop
==============================

A plan made with a forecast current is flown in the true one (``docs/replanning.md``):
:func:`auvopt.closed_loop` flies the plan's commands (velocities through the water) in
the true current by RK4, and every ``replan_every`` seconds re-plans the rest of the
mission from the simulated state with :func:`auvopt.replan`, warm-started from the plan
being flown. The open loop is the first plan flown to its end blind.
"""

import matplotlib.pyplot as plt

import auvopt
from auvopt import Environment, UniformCurrent, Waypoint

remus = auvopt.load_vehicle("remus")
mission = [Waypoint(0.0, 0.0, 0.0, 0.0), Waypoint(200.0, 15.0, 0.0, 40.0)]
truth = Environment(current=UniformCurrent(0.1, 0.05))
forecast = Environment(current=UniformCurrent(0.07, 0.035))  # 30 % weak

result = auvopt.closed_loop(remus, mission, truth, forecast, replan_every=20.0)
print(result.table())

# %%
# The flown tracks
# ----------------
#
# Plan view and depth of both tracks: the open loop drifts with the 30 % of the current
# that the forecast missed; the closed loop corrects at each re-plan.

fig, (top, side) = plt.subplots(1, 2, figsize=(10.0, 4.0), layout="constrained")
for times, p, label in ((result.open_times, result.open_positions,
                         f"open loop: misses by {result.open_loop_error:.2f} m"),
                        (result.times, result.positions,
                         f"closed loop: misses by {result.closed_loop_error:.2f} m")):
    top.plot(p[:, 0], p[:, 1], label=label)
    side.plot(times, p[:, 2], label=label)
replan_times = [r.time for r in result.replans]
goal = mission[-1]
top.plot(goal.x, goal.y, "k*", ms=12, label="goal")
top.set_xlabel("x [m]")
top.set_ylabel("y [m]")
top.set_aspect("equal", adjustable="datalim")
top.legend(fontsize="small")
side.invert_yaxis()
for t in replan_times:
    side.axvline(t, color="0.8", lw=0.6)
side.set_xlabel("t [s] (grey: re-plans)")
side.set_ylabel("depth z [m]")
for ax in (top, side):
    ax.grid(True, alpha=0.3)
plt.show()
