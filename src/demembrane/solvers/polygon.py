"""A closed polygon in the (u, v) plane whose vertices may be flagged uncertain.  No physics.

The boundary of a traced region (`solvers.tongue`) is such a polygon: (m, 2) points in
order, closed by the segment from the last point to the first.  A vertex is flagged where
the boundary is not resolved; the segments next to a flagged vertex are not a computed
boundary.  These functions cut it at a level v, list the levels it is unresolved at, clip
it at a top level and find its lowest level.
"""

from __future__ import annotations

import numpy as np


def segments(count: int) -> list:
    """(i, j) index pairs of the segments of a polygon of `count` points, the closing one
    included (a polygon of fewer than 3 points is an open line)."""
    return [(i, (i + 1) % count) for i in range(count if count >= 3 else count - 1)]


def cuts_at(points: np.ndarray, uncertain: np.ndarray, level: float) -> list:
    """[(u, uncertain)] where the level v = `level` cuts the polygon, by linear
    interpolation between its points, in u order; uncertain if the cut segment touches an
    uncertain point."""
    cuts = []
    for i, j in segments(len(points)):
        (u0, v0), (u1, v1) = points[i], points[j]
        if (v0 - level) * (v1 - level) <= 0 and v0 != v1:
            cuts.append(
                (u0 + (level - v0) / (v1 - v0) * (u1 - u0), bool(uncertain[i] or uncertain[j]))
            )
    return sorted(cuts)


def uncertain_ranges(points: np.ndarray, uncertain: np.ndarray) -> list:
    """[(v_lo, v_hi)]: the levels spanned by each run of segments that touch an uncertain
    point (the boundary not resolved there); a run through the closing segment continues
    the first."""
    runs, cur = [], None
    for i, j in segments(len(points)):
        if uncertain[i] or uncertain[j]:
            lo, hi = sorted((points[i, 1], points[j, 1]))
            cur = (lo, hi) if cur is None else (min(cur[0], lo), max(cur[1], hi))
        elif cur is not None:
            runs.append(cur)
            cur = None
    if cur is not None:
        if runs and uncertain[0]:  # the run through the closing segment continues the first
            runs[0] = (min(runs[0][0], cur[0]), max(runs[0][1], cur[1]))
        else:
            runs.append(cur)
    return [(float(lo), float(hi)) for lo, hi in runs]


def clip_top(points: np.ndarray, flags: np.ndarray, top: float) -> tuple:
    """(points, flags) with each point above `top` replaced by the crossings of its
    segments with v = `top`; a crossing is uncertain if either end of its segment is."""
    out, out_flags = [], []
    for i, p in enumerate(points):
        if p[1] <= top:
            out.append(p)
            out_flags.append(flags[i])
            continue
        for j in (i - 1, i + 1):
            if 0 <= j < len(points) and points[j][1] <= top:
                q = points[j]
                s = (top - q[1]) / (p[1] - q[1])
                out.append(q + s * (p - q))
                out_flags.append(flags[i] or flags[j])
    if not out:
        return np.zeros((0, 2)), np.zeros(0, bool)
    return np.array(out), np.array(out_flags, bool)


def lowest_level(points: np.ndarray, floor: float) -> float:
    """The lowest v of the polygon: 0 if it reaches `floor`, else the vertex of the parabola
    v(u) through the lowest point and its two neighbours (a rounded bottom lies between
    the points), if that parabola opens upwards."""
    i = int(np.argmin(points[:, 1]))
    low = float(points[i, 1])
    if low <= floor:
        return 0.0
    if 0 < i < len(points) - 1:
        u, v = points[i - 1 : i + 2, 0], points[i - 1 : i + 2, 1]
        if len(set(u)) == 3:
            c2, c1, c0 = np.polyfit(u, v, 2)
            if c2 > 0:
                return float(min(low, c0 - c1 * c1 / (4 * c2)))
    return low
