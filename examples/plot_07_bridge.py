"""
A bridging node between two acoustic modems
===========================================

Two modems 4 km apart, at A = (0, 0, 10) and B = (4000, 0, 10) m, cannot hear each
other: at 25 kHz, a 165 dB source level, 85 dB noise and a 10 dB SNR threshold each
link closes at 2943.2 m (Thorp's absorption and a spreading loss, as ns-3's UAN module
computes it). :func:`auvopt.scenarios.bridge.run_bridge` plans a Remus that starts and
ends at (0, 300, 10) and holds both :class:`auvopt.AcousticLink` constraints during
1500-2500 s, so that it can relay between them (``docs/constraints.md`` §4).
"""

import auvopt
from auvopt.output.views import plot_trajectory
from auvopt.scenarios.bridge import run_bridge

result = run_bridge("remus")
print(result.format())

# %%
# Plan view with both link ranges
# -------------------------------
#
# Each constraint draws its outline: the circle of the link's range about its node.
# The relay point is where B's range begins, on the side of the start: the least travel
# that keeps both links.

fig = plot_trajectory(result.trajectory, view="xy",
                      environment=auvopt.Environment(constraints=result.constraints),
                      title="Remus relaying between A and B")
