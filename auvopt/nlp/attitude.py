"""The attitude an NLP solution flies: its knots through the chords' mid-time directions.

On interval ``k`` the model moves along the attitude at the interval's mid time,
``c_k = (a_k + a_{k+1}) / 2`` for node attitudes ``a_k`` (the attitude is linear in the
interval, ``docs/models.md`` §4). Only ``c_k`` is tied to the motion: the node values
``a_k`` follow from ``c_k`` and the start by ``a_{k+1} = 2 c_k - a_k``, so a start that
does not point along the first chord makes them alternate about the course (a heading
that swings past its course and back on every interval while the chord goes straight).

The attitude a result reports is therefore built from the ``c_k`` (``docs/models.md``
§4.1): a knot at every mid time with value ``c_k`` (a heading on the 2 pi branch nearest
the one before), and at every inner node the point that splits ``[c_{k-1}, c_k]`` in the
ratio of the turns the NLP made on the two half-intervals that meet there (the NLP's node
value itself wherever it lies between them). Each half-interval then turns by at most
what the NLP's rate turned it (the yaw and pitch rates, the turn radius and the yaw power
stay within the NLP's own bounds), while the attitude on every interval lies between
the courses of that chord and of the chords it meets. The first node keeps the start
attitude (pinned by the mission); the last node holds the last chord's course.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["flown_knots", "flown_nodes"]

FloatArray = NDArray[np.float64]


def flown_nodes(values: FloatArray, angle: bool = False) -> tuple[FloatArray, FloatArray]:
    """Mid-interval values ``c`` (N,) and flown node values (N+1,) of one attitude angle.

    Parameters
    ----------
    values : ndarray, shape (N+1,)
        The NLP's node values of an angle that is linear on each interval [rad].
    angle : bool, optional
        The values are headings, defined modulo ``2 pi``: each mid value is moved by a
        multiple of ``2 pi`` to within ``pi`` of the one before (of the start for the
        first), so the flown heading turns the short way between chords.

    Returns
    -------
    mids : ndarray, shape (N,)
        ``c_k = (a_k + a_{k+1}) / 2``, the angle at each interval's mid time.
    nodes : ndarray, shape (N+1,)
        ``a_0``; inside, the point that splits ``[c_{k-1}, c_k]`` in the ratio of the
        turns ``|a_k - c_{k-1}| : |a_{k+1} - c_k|`` the NLP made on the two half-intervals
        (the NLP's own ``a_k`` wherever it lies between them); ``c_{N-1}`` last.
    """
    a = np.asarray(values, dtype=float)
    mids = 0.5 * (a[:-1] + a[1:])
    into = np.abs(a[1:] - mids)       # |turn| on the second half of each interval
    out_of = np.abs(mids - a[:-1])    # |turn| on the first half
    if angle:
        # the chord fixes its direction modulo 2 pi only: take the nearest branch
        step = np.diff(np.concatenate([a[:1], mids]))
        mids = a[0] + np.cumsum(step - 2.0 * np.pi * np.round(step / (2.0 * np.pi)))
    first, second = into[:-1], out_of[1:]
    total = first + second
    share = np.divide(first, total, out=np.full_like(total, 0.5), where=total > 0.0)
    inner = mids[:-1] + (mids[1:] - mids[:-1]) * share
    nodes = np.concatenate([a[:1], inner, mids[-1:]])
    return mids, nodes


def flown_knots(times: FloatArray, yaw: FloatArray, pitch: FloatArray | None = None,
                pitch_per_interval: FloatArray | None = None) -> FloatArray:
    """``Trajectory.attitude_knots`` (rows ``t, yaw, pitch``) of an NLP solution.

    Parameters
    ----------
    times : ndarray, shape (N+1,)
        Node times [s], increasing.
    yaw : ndarray, shape (N+1,)
        Node yaws of the NLP [rad] (unwrapped), linear on each interval.
    pitch : ndarray, shape (N+1,), optional
        Node pitches of the NLP when the pitch is a state (torpedo) [rad].
    pitch_per_interval : ndarray, shape (N,), optional
        The pitch when it is an interval control (glider): constant on each interval, a
        jump at every node (two knots at the node's time).

    Returns
    -------
    ndarray, shape (2N+1, 3) or (3N, 3) with ``pitch_per_interval``
        Knots at every node and mid time (:func:`flown_nodes`); pitch 0 when neither
        pitch argument is given.
    """
    t = np.asarray(times, dtype=float)
    mid_t = 0.5 * (t[:-1] + t[1:])
    y_mid, y_node = flown_nodes(yaw, angle=True)
    n = len(mid_t)
    if pitch_per_interval is not None:
        th = np.asarray(pitch_per_interval, dtype=float)
        # node k carries the pitch of interval k-1, then (same time) that of interval k
        rows = [[t[0], y_node[0], th[0]]]
        for k in range(n):
            rows.append([mid_t[k], y_mid[k], th[k]])
            rows.append([t[k + 1], y_node[k + 1], th[k]])
            if k + 1 < n:
                rows.append([t[k + 1], y_node[k + 1], th[k + 1]])
        return np.asarray(rows, dtype=float)
    if pitch is None:
        p_mid, p_node = np.zeros(n), np.zeros(n + 1)
    else:
        p_mid, p_node = flown_nodes(pitch)
    out = np.empty((2 * n + 1, 3))
    out[0::2] = np.column_stack([t, y_node, p_node])
    out[1::2] = np.column_stack([mid_t, y_mid, p_mid])
    return out
