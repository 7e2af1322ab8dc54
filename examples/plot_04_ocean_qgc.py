"""
A plan in an ocean-model current, exported to QGroundControl
============================================================

Ocean-model files as they come (``docs/ocean_data.md`` §5): a CMEMS-shaped current and a
GEBCO-shaped bathymetry (written here by :mod:`auvopt.scenarios.ocean`, with mesoscale
eddies, a coast and an island), read by :func:`auvopt.load_ocean` about a
:class:`auvopt.GeoFrame` origin. The Remus plans a 1.6 km leg given in latitude and
longitude, keeps 10 m off the seabed, and the plan goes to a QGroundControl ``.plan``
file. Needs the ``netcdf`` and ``geo`` extras.
"""

import json
import tempfile
from pathlib import Path

import auvopt
from auvopt.output import export
from auvopt.output.views import plot_trajectory
from auvopt.scenarios import ocean

out = Path(tempfile.mkdtemp(prefix="auvopt-ocean-"))
ocean.write_cmems(out / "cmems.nc")
ocean.write_gebco(out / "gebco.nc")

frame = auvopt.GeoFrame(43.40, 7.30)
env = auvopt.load_ocean(out / "cmems.nc", out / "gebco.nc", origin=frame,
                        start="2026-03-01T06:00Z", min_altitude=10.0)
remus = auvopt.load_vehicle("remus")
mission = frame.waypoints([(0.0, 43.40, 7.30, 5.0), (1800.0, 43.41, 7.315, 5.0)])
traj = auvopt.plan(remus, mission, environment=env)
print(f"{traj.status}: {traj.energy:.4g} J, deepest {traj.positions(traj.times)[:, 2].max():.0f} m")

# %%
# The QGroundControl file
# -----------------------
#
# :func:`auvopt.output.export` writes the mission items in latitude, longitude and
# altitude (negative: below the surface); ``"geojson"``, ``"kml"``, ``"qgc-wpl"``,
# ``"moos"`` and ``"ros-yaml"`` are the other formats (``docs/exports.md``).

export(traj, out / "remus.plan", "qgc", origin=frame, dt=60.0)
plan_file = json.loads((out / "remus.plan").read_text())
items = plan_file["mission"]["items"]
print(f"wrote {out / 'remus.plan'}: {len(items)} mission items")
for item in items[:3]:
    print("  lat, lon, alt =", item["params"][4:7])

# %%
# Plan view
# ---------
#
# :func:`auvopt.output.views.plot_trajectory` draws the path in the plane of the
# frame with the current's arrows at the path's mean depth and start time, and the land
# of the current's grid as no-go zones.

fig = plot_trajectory(traj, view="xy", environment=env, title="Remus in a CMEMS-shaped field")
