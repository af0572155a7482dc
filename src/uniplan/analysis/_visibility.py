"""Private numba kernels of the 2-D visibility graph: does a segment enter the open
interior of a polygon? (no validation)

A shortest path among closed polygonal obstacles is the limit of free paths that graze
the obstacles: its segments may touch a polygon's boundary (run along an edge, pass
through a vertex) but never enter its interior. ``enters(a, b, pv, first, end, eps)``
decides that for the simple polygon pv[first:end] (either orientation): a proper crossing
of an edge enters; otherwise the segment is cut at the polygon's vertices lying on it
and it enters if the midpoint of a piece is strictly inside. Orientation values within
a distance ``eps`` (a length) of a line count as on it, so grazing is never mistaken for
crossing.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _side(ax, ay, bx, by, px, py, eps):
    """-1, 0 or +1: the side of p relative to the line a -> b (0 within about the length
    eps of the line)."""
    v = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    tol = eps * (abs(bx - ax) + abs(by - ay))
    return 0 if abs(v) <= tol else (1 if v > 0 else -1)


@njit(cache=True, nogil=True)
def _strictly_inside(pv, first, end, x, y, eps):
    """True if (x, y) is inside the polygon and farther than eps from its boundary."""
    inside = False
    for k in range(first, end):
        x0, y0 = pv[k, 0], pv[k, 1]
        q = k + 1 if k + 1 < end else first
        x1, y1 = pv[q, 0], pv[q, 1]
        ux, uy = x1 - x0, y1 - y0
        uu = ux * ux + uy * uy
        t = 0.0 if uu == 0.0 else min(max(((x - x0) * ux + (y - y0) * uy) / uu, 0.0), 1.0)
        dx, dy = x0 + t * ux - x, y0 + t * uy - y
        if dx * dx + dy * dy <= eps * eps:
            return False
        if (y0 > y) != (y1 > y):
            if x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                inside = not inside
    return inside


@njit(cache=True, nogil=True)
def enters(ax, ay, bx, by, pv, first, end, eps):
    """True if the segment a -> b meets the open interior of polygon pv[first:end]."""
    ts = np.empty(end - first + 2)
    n = 0
    ts[n] = 0.0
    n += 1
    ts[n] = 1.0
    n += 1
    ux, uy = bx - ax, by - ay
    uu = ux * ux + uy * uy
    for k in range(first, end):
        q = k + 1 if k + 1 < end else first
        px, py, qx, qy = pv[k, 0], pv[k, 1], pv[q, 0], pv[q, 1]
        s1 = _side(ax, ay, bx, by, px, py, eps)
        s2 = _side(ax, ay, bx, by, qx, qy, eps)
        s3 = _side(px, py, qx, qy, ax, ay, eps)
        s4 = _side(px, py, qx, qy, bx, by, eps)
        if s1 * s2 < 0 and s3 * s4 < 0:
            return True
        if s1 == 0 and uu > 0.0:
            t = ((px - ax) * ux + (py - ay) * uy) / uu
            if 0.0 < t < 1.0:
                ts[n] = t
                n += 1
    cuts = np.sort(ts[:n])
    piece = eps / np.sqrt(uu) if uu > 0.0 else 1.0
    for i in range(n - 1):
        if cuts[i + 1] - cuts[i] > piece:
            t = 0.5 * (cuts[i] + cuts[i + 1])
            if _strictly_inside(pv, first, end, ax + t * ux, ay + t * uy, eps):
                return True
    return False


@njit(cache=True, nogil=True)
def visible_pairs(xa, xb, polys, pv, eps):
    """uint8[n]: 1 where segment xa[i] -> xb[i] enters no polygon (bounding boxes first)."""
    n = xa.shape[0]
    out = np.ones(n, dtype=np.uint8)
    m = polys.shape[0]
    lo = np.empty((m, 2))
    hi = np.empty((m, 2))
    for q in range(m):
        for k in range(2):
            lo[q, k] = pv[polys[q, 0] : polys[q, 1], k].min()
            hi[q, k] = pv[polys[q, 0] : polys[q, 1], k].max()
    for i in range(n):
        ax, ay, bx, by = xa[i, 0], xa[i, 1], xb[i, 0], xb[i, 1]
        for q in range(m):
            if max(ax, bx) <= lo[q, 0] or min(ax, bx) >= hi[q, 0]:
                continue
            if max(ay, by) <= lo[q, 1] or min(ay, by) >= hi[q, 1]:
                continue
            if enters(ax, ay, bx, by, pv, polys[q, 0], polys[q, 1], eps):
                out[i] = 0
                break
    return out
