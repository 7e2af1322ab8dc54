"""
Energy against arrival time
===========================

How much energy does an extra second buy? :func:`auvopt.tradeoff` sweeps the arrival
time of one leg from the earliest feasible one, each point an energy-optimal NLP
warm-started from its neighbour, and keeps the rule-based baseline's energy at each
time for comparison (``docs/tradeoff.md``). Here the paper's Remus leg, without and with
a hotel load of 20 W: with hotel power, waiting costs energy, so the front has an
energy-optimal arrival.
"""

import matplotlib.pyplot as plt
import numpy as np

import auvopt
from auvopt import Waypoint

remus = auvopt.load_vehicle("remus")
start = Waypoint(t=0.0, x=0.0, y=0.0, z=0.0)
stop = Waypoint(t=None, x=15.0, y=0.0, z=40.0)  # stop.t is ignored by tradeoff
times = np.geomspace(25.0, 400.0, 12)

front = auvopt.tradeoff(remus, start, stop, arrival_times=times)
print(front.format())

# %%
# With a hotel load
# -----------------
#
# ``Vehicle.with_options(hotel_power=...)`` adds a constant power to every second of the
# mission; the front then has a minimum, ``front.energy_optimal_arrival``.

hotel = auvopt.tradeoff(remus.with_options(hotel_power=20.0), start, stop, arrival_times=times)
print(f"energy-optimal arrival with 20 W hotel load: {hotel.energy_optimal_arrival:.1f} s "
      f"({hotel.energy_optimal_energy:.1f} J)")

fig, ax = plt.subplots(figsize=(7.0, 4.2), layout="constrained")
ax.loglog(front.arrival_times, front.energies, "o-", label="optimised, no hotel load")
ax.loglog(hotel.arrival_times, hotel.energies, "s-", label="optimised, 20 W hotel load")
ax.loglog(front.arrival_times, front.baseline_energies, "--", color="0.4",
          label="baseline (rules), no hotel load")
ax.axvline(front.earliest_arrival, color="0.6", lw=0.8)
ax.set_xlabel("arrival time [s]")
ax.set_ylabel("energy [J]")
ax.set_title("Remus, (0, 0, 0) to (15, 0, 40) m")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize="small")
plt.show()
