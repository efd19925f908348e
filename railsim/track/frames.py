"""The track frames of railsim.track.geometry.TrackFrames as arrays, and their look-ups compiled.

The compiled vehicle kernel (railsim/vehicle/kernel.py) evaluates the design geometry of a curved
track inside its stage with these: the same interval table, the same interpolation (curvature linear
per interval, heading its integral, cubic Hermite plan position, cant angle linear) and the same three
Newton steps as ``TrackFrames.frame`` and ``TrackFrames.locate``, the readable path's reference
(tests/test_track_frames_compiled.py holds the two to round-off).

Plain numpy + numba; must not import Exudyn, railsim.config, airspring, wheelrail or comfort.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

INTERVAL_WIDTH = 15  # a row of TrackFrames' intervals (its __init__ names the columns)
SEGMENT_WIDTH = 4  # start, node spacing, first and last interval of a segment


def pack(frames) -> tuple[np.ndarray, np.ndarray]:
    """(intervals, segments) of a TrackFrames: (intervals, 15) and (segments, 4) float arrays; two empty
    arrays for None (straight track along the global x axis)."""
    if frames is None:
        return np.zeros((0, INTERVAL_WIDTH)), np.zeros((0, SEGMENT_WIDTH))
    intervals = np.ascontiguousarray(np.array(frames._intervals, dtype=float).reshape(-1, INTERVAL_WIDTH))
    segments = np.ascontiguousarray(np.array(frames._segments, dtype=float).reshape(-1, SEGMENT_WIDTH))
    return intervals, segments


@njit(cache=True, inline="always")
def _interval(intervals, segments, s):
    """The row of the interval holding s (clipped to the track) and s's offset in it."""
    length = intervals[-1, 0] + intervals[-1, 1]
    s = min(max(s, 0.0), length)
    k = 0
    for m in range(1, segments.shape[0]):  # the last segment starting at or before s
        if segments[m, 0] <= s:
            k = m
        else:
            break
    start, h, first, last = segments[k, 0], segments[k, 1], np.int64(segments[k, 2]), np.int64(segments[k, 3])
    row = min(first + np.int64((s - start) / h), last)
    return row, s - intervals[row, 0]


@njit(cache=True, inline="always")
def point(intervals, segments, s, out):
    """Plan position x, y, heading, cant angle and curvature at arc length s, into ``out`` (5,)."""
    i, u = _interval(intervals, segments, s)
    r = intervals[i]
    t = u / r[1]
    t2 = t * t
    t3 = t2 * t
    h00, h10, h01, h11 = 2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, 3 * t2 - 2 * t3, t3 - t2
    out[0] = h00 * r[2] + h10 * r[6] + h01 * r[4] + h11 * r[8]
    out[1] = h00 * r[3] + h10 * r[7] + h01 * r[5] + h11 * r[9]
    out[2] = r[10] + u * (r[11] + 0.5 * u * r[12])
    out[3] = r[13] + u * r[14]
    out[4] = r[11] + u * r[12]


@njit(cache=True, inline="always")
def locate(intervals, segments, x, y, s_guess, scratch):
    """Arc length of the centreline point nearest to the plan position (x, y): three Newton steps from
    ``s_guess``, clipped to the track (``scratch``: (5,))."""
    s = s_guess
    for _ in range(3):
        point(intervals, segments, s, scratch)
        s += (x - scratch[0]) * math.cos(scratch[2]) + (y - scratch[1]) * math.sin(scratch[2])
    length = intervals[-1, 0] + intervals[-1, 1]
    return min(max(s, 0.0), length)


@njit(cache=True, inline="always")
def frame(intervals, segments, s, origin, axes, scratch):
    """The track frame at arc length s: ``origin`` (3,) and ``axes`` (3, 3), the track's x (along it),
    y (left, in the canted plane) and z (normal to it) as columns; returns the curvature, 1/m."""
    point(intervals, segments, s, scratch)
    heading, cant = scratch[2], scratch[3]
    ch, sh, cc, sc = math.cos(heading), math.sin(heading), math.cos(cant), math.sin(cant)
    origin[0], origin[1], origin[2] = scratch[0], scratch[1], 0.0
    axes[0, 0], axes[1, 0], axes[2, 0] = ch, sh, 0.0
    axes[0, 1], axes[1, 1], axes[2, 1] = -sh * cc, ch * cc, -sc
    axes[0, 2], axes[1, 2], axes[2, 2] = -sh * sc, ch * sc, cc
    return scratch[4]


__all__ = ["INTERVAL_WIDTH", "SEGMENT_WIDTH", "frame", "locate", "pack", "point"]
