"""A trajectory in latitude and longitude (:mod:`auvopt.output.geo`): one row
``(t, lat, lon, depth)`` per waypoint; ``GeoFrame.track`` is its deprecated spelling."""

from __future__ import annotations

import numpy as np
import pytest

import auvopt
from auvopt import GeoFrame, Trajectory, Waypoint
from auvopt.output.geo import geo_track

from ..problems import bundled

pytest.importorskip("pyproj")

FRAME = GeoFrame(43.40, 7.30)


def _trajectory() -> Trajectory:
    """The baseline through a waypoint given in degrees and one in the plane."""
    wps = [FRAME.waypoint(0.0, 43.40, 7.30, 5.0), FRAME.waypoint(1800.0, 43.41, 7.315, 20.0),
           Waypoint(2600.0, 1500.0, 1200.0, 0.0)]
    return auvopt.check_path(bundled("remus"), wps)


def test_geo_track_is_the_waypoints_in_degrees() -> None:
    traj = _trajectory()
    track = geo_track(FRAME, traj)
    pts = np.array([(w.t, w.x, w.y, w.z) for w in traj.waypoints])
    assert track.shape == (len(pts), 4) and track.dtype == np.float64
    np.testing.assert_array_equal(track[:, [0, 3]], pts[:, [0, 3]])
    lat, lon = FRAME.to_geo(pts[:, 1], pts[:, 2])
    np.testing.assert_array_equal(track[:, 1], lat)
    np.testing.assert_array_equal(track[:, 2], lon)
    assert track[0, 1:3] == pytest.approx([43.40, 7.30], abs=1e-9)
    assert np.any(np.all(np.abs(track[:, 1:3] - [43.41, 7.315]) < 1e-9, axis=1))
    back = FRAME.waypoints(track.tolist())
    np.testing.assert_allclose([(w.x, w.y) for w in back], pts[:, 1:3], rtol=0, atol=1e-6)


def test_geoframe_track_is_deprecated_and_gives_the_same_rows() -> None:
    traj = _trajectory()
    with pytest.warns(DeprecationWarning, match=r"GeoFrame.track is deprecated: use "
                                                r"auvopt.output.geo.geo_track"):
        old = FRAME.track(traj)
    np.testing.assert_array_equal(old, geo_track(FRAME, traj))
