"""
The paper's scenario: baseline against optimum
==============================================

Franchi et al. (WNS3 2018) fly each vehicle from the surface, (0, 0, 0) at t = 0, to
(15, 0, 40) m at t = 200 s (2000 s for the SeaGlider) with their rule-based
``CheckPath``: dive, rotate in place, go straight, every manoeuvre at its maximum rate.
:func:`auvopt.scenarios.paper.run_paper` plans the same mission with the re-implemented
rules (:func:`auvopt.check_path`) and with the energy-minimising NLP
(:func:`auvopt.plan`), for the Typhoon (hover), the Remus (torpedo) and the SeaGlider
(glider). ``auvopt paper`` on the command line does the same.
"""

import matplotlib.pyplot as plt
import numpy as np

from auvopt.scenarios.paper import run_paper

result = run_paper()
for row in result.rows:
    print(f"{row.vehicle:10} baseline {row.baseline_energy:10.2f} J   "
          f"optimised {row.optimised_energy:10.4g} J   ({row.status})")

# %%
# The x–z paths, like the paper's Figure 7
# ----------------------------------------
#
# Each trajectory is sampled densely with :meth:`auvopt.Trajectory.positions` (plus its
# waypoint times, so that the corners are exact). The Remus baseline dives past the stop
# at its 1.05 rad pitch limit and comes back; the optimum descends slowly near that
# limit and uses all 200 s. ``result.plot("paper_xz.png")`` draws the same figure to a
# file.

fig, axes = plt.subplots(1, len(result.cases), figsize=(12.0, 3.8), layout="constrained")
for ax, case in zip(axes, result.cases):
    for traj, style, label in ((case.baseline, "--", "baseline (rules)"),
                               (case.optimised, "-", "optimised (NLP)")):
        t = np.union1d(np.linspace(traj.start_time, traj.end_time, 500), traj.times)
        p = traj.positions(t)
        ax.plot(p[:, 0], p[:, 2], style, label=f"{label}: {traj.energy:.4g} J")
    ax.set_title(case.vehicle.name)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("depth z [m]")
    ax.invert_yaxis()
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
plt.show()
