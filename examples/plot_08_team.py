"""
Two vehicles that must not meet
===============================

Two Remus legs of 200 m in 300 s cross at the same instant: planned alone, the
vehicles meet at (100, 0, 10) m at t = 150 s. :func:`auvopt.plan_team` plans the
members in turn and keeps each one a :class:`auvopt.Separation` of 20 m from the
earlier members' plans (``docs/teams.md``): the first flies its own optimum, the second
goes round it.
"""

import numpy as np

import auvopt
from auvopt import Waypoint
from auvopt.output.views import plot_trajectory

remus = auvopt.load_vehicle("remus")
east = [Waypoint(0.0, 0, 0, 10), Waypoint(300.0, 200, 0, 10)]
north = [Waypoint(0.0, 100, -100, 10), Waypoint(300.0, 100, 100, 10)]

alone = [auvopt.plan(remus, east), auvopt.plan(remus, north)]
team = auvopt.plan_team([(remus, east), (remus, north)], separation=20.0)

t = np.linspace(0.0, 300.0, 3001)
for label, (a, b) in (("alone", alone), ("as a team", team.trajectories)):
    gap = np.linalg.norm(a.positions(t) - b.positions(t), axis=1)
    print(f"{label:>9}: closest approach {gap.min():7.3f} m at t = {t[gap.argmin()]:5.1f} s, "
          f"{a.energy + b.energy:7.1f} J")

# %%
# Plan view
# ---------
#
# The second member bends round the first one's position at the instant they would
# have met; both plans are verified against each other at the verifier's dense samples.

fig = plot_trajectory(list(team.trajectories), view="xy",
                      title="Two Remus, 20 m apart at every instant")
