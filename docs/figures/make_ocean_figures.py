#!/usr/bin/env python
"""Figure and numbers of docs/ocean_data.md §5: planning on ocean-model files in lat/lon.

Run from a checkout (no install needed; needs the netcdf, geo and plot extras)::

    python docs/figures/make_ocean_figures.py            # writes docs/figures/ocean_map.png
    python docs/figures/make_ocean_figures.py --out /tmp # elsewhere

Writes the CMEMS- and GEBCO-shaped files of :mod:`auvopt.scenarios.ocean`, loads them with
:func:`auvopt.load_ocean` about the origin (43.40 N, 7.30 E) from 2026-03-01T06:00Z with a
10 m minimum altitude, plans a Remus and a SeaGlider mission given in latitude and
longitude, checks both with :func:`auvopt.verify.verify` in that environment (stops
otherwise), prints what the page quotes and draws ``ocean_map.png``: land, depth contours,
the surface current at the start and both paths, in degrees.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

try:
    import auvopt
except ImportError:  # running from a source checkout without installing
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    import auvopt

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from auvopt.output.geo import geo_track
from auvopt.scenarios import ocean
from auvopt.verify import verify

MISSIONS = {
    "remus": [(0.0, 43.40, 7.30, 5.0), (1800.0, 43.41, 7.315, 5.0)],
    "seaglider": [(0.0, 43.30, 7.15, 20.0), (40000.0, 43.29, 7.21, 20.0)],
}


def planned(env: auvopt.Environment, frame: auvopt.GeoFrame, name: str
            ) -> auvopt.Trajectory:
    vehicle, wps = auvopt.load_vehicle(name), frame.waypoints(MISSIONS[name])
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", auvopt.PlanWarning)
        traj = auvopt.plan(vehicle, wps, environment=env)
    seconds = time.perf_counter() - t0
    report = verify(vehicle, traj, wps, environment=env)
    if not report.passed:
        raise SystemExit(f"{name} fails verify: {[str(v) for v in report.violations]}")
    iters = traj.solver.iterations if traj.solver else "-"
    print(f"{vehicle.name}: {traj.status}, {traj.energy:.4g} J, {iters} iterations, "
          f"{seconds:.1f} s, deepest {max(w.z for w in traj.waypoints):.4g} m")
    return traj


def draw(env: auvopt.Environment, frame: auvopt.GeoFrame,
         trajs: dict[str, auvopt.Trajectory], path: Path) -> None:
    lat = np.linspace(ocean.AREA[0], ocean.AREA[1], 160)
    lon = np.linspace(ocean.AREA[2], ocean.AREA[3], 200)
    glon, glat = np.meshgrid(lon, lat)
    x, y = frame.to_local(glat.ravel(), glon.ravel())
    if env.seabed is None or env.current is None:
        raise SystemExit("the environment has no seabed or no current")
    depth = env.seabed.depth(np.column_stack([x, y])).reshape(glat.shape)
    fig, ax = plt.subplots(figsize=(7.5, 6))
    ax.contourf(glon, glat, depth < 0, levels=[0.5, 1.5], colors=["0.6"])
    cs = ax.contour(glon, glat, np.maximum(depth, 0), levels=[50, 100, 200, 400],
                    colors="0.75", linewidths=0.7)
    ax.clabel(cs, fmt="%d m", fontsize=7)
    qlat, qlon = np.meshgrid(lat[::12], lon[::12], indexing="ij")
    qx, qy = frame.to_local(qlat.ravel(), qlon.ravel())
    c = env.current.velocity(np.column_stack([qx, qy, np.full(qx.size, 1.0)]), 0.0)
    wet = env.seabed.depth(np.column_stack([qx, qy])) > 1.0
    ax.quiver(qlon.ravel()[wet], qlat.ravel()[wet], c[wet, 0], c[wet, 1], color="tab:blue",
              scale=8, width=0.003, label="surface current at the start")
    for traj, colour in zip(trajs.values(), ("tab:red", "tab:green")):
        track = geo_track(frame, traj)
        ax.plot(track[:, 2], track[:, 1], color=colour, lw=2, label=f"{traj.vehicle} plan")
        ax.plot(track[[0, -1], 2], track[[0, -1], 1], "o", color=colour)
    ax.set_xlabel("longitude [deg E]")
    ax.set_ylabel("latitude [deg N]")
    ax.set_aspect(1 / np.cos(np.radians(43.4)))
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("CMEMS/GEBCO-shaped sea: land (grey), depth contours, plans")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args()
    frame = auvopt.GeoFrame(*ocean.ORIGIN)
    with tempfile.TemporaryDirectory() as tmp:
        ocean.write_cmems(Path(tmp) / "cmems.nc")
        ocean.write_gebco(Path(tmp) / "gebco.nc")
        env = auvopt.load_ocean(Path(tmp) / "cmems.nc", Path(tmp) / "gebco.nc",
                                origin=frame, start="2026-03-01T06:00Z", min_altitude=10.0)
    trajs = {name: planned(env, frame, name) for name in MISSIONS}
    draw(env, frame, trajs, args.out / "ocean_map.png")


if __name__ == "__main__":
    main()
