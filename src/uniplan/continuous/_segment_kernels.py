"""Private numba kernels: is a straight closed segment (any direction) in int X?

The engine's own segment test (:func:`uniplan.continuous._kernels._segment_free`) serves
axis-aligned moves only (its segment is a box). These kernels test a segment a -> b of any
direction against every obstacle kind, exactly up to floating-point rounding:

* ball: the distance from the centre to the closed segment is <= r;
* box (and a blocked voxel, a closed box too): the slab test of the segment's parameter
  interval [0, 1] against the closed box;
* polygon (d = 2): an end point lies in the closed polygon or the segment meets an edge
  (:func:`uniplan.continuous._kernels._polygon_meets_plane`, the engine's test).

The broadphase cells over the segment's bounding box are visited; a cell the segment does
not meet (a slab test on the cell grown by 2^-30 of its side, so that rounding never skips
a cell) is skipped, a full cell it meets blocks it. ``geo`` is
:class:`uniplan.continuous.geometry.CompiledSpace`; no validation.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from uniplan.continuous._kernels import (
    _cell_span,
    _flat_index,
    _next_index,
    _point_free,
    _polygon_meets_plane,
    _voxel_range,
)


@njit(cache=True, nogil=True)
def _slab(a, b, lo, hi):
    """True if the closed segment a -> b meets the closed box [lo, hi]."""
    t0, t1 = 0.0, 1.0
    meets = True
    for k in range(a.shape[0]):
        u = b[k] - a[k]
        if u == 0.0:
            if a[k] < lo[k] or a[k] > hi[k]:
                meets = False
                break
        else:
            s0 = (lo[k] - a[k]) / u
            s1 = (hi[k] - a[k]) / u
            if s0 > s1:
                s0, s1 = s1, s0
            t0 = max(t0, s0)
            t1 = min(t1, s1)
            if t0 > t1:
                meets = False
                break
    return meets


@njit(cache=True, nogil=True)
def _ball_near(balls, q, a, b):
    """True if the closed segment a -> b comes within the radius of ball q."""
    d = a.shape[0]
    uu, uc = 0.0, 0.0
    for k in range(d):
        u = b[k] - a[k]
        uu += u * u
        uc += u * (balls[q, k] - a[k])
    t = 0.0 if uu == 0.0 else min(max(uc / uu, 0.0), 1.0)
    s = 0.0
    for k in range(d):
        dx = a[k] + t * (b[k] - a[k]) - balls[q, k]
        s += dx * dx
    return s <= balls[q, d] * balls[q, d]


@njit(cache=True, nogil=True)
def _obstacle_near(geo, q, a, b):
    balls, boxes, polys, pv = geo[6], geo[7], geo[11], geo[12]
    nb = balls.shape[0]
    nx = nb + boxes.shape[0]
    if q < nb:
        return _ball_near(balls, q, a, b)
    if q < nx:
        d = a.shape[0]
        return _slab(a, b, boxes[q - nb, :d], boxes[q - nb, d:])
    return _polygon_meets_plane(polys, pv, q - nx, a[0], a[1], b[0], b[1])


@njit(cache=True, nogil=True)
def _cells_hit(geo, a, b, first, last, cur, lo, hi):
    """True if an obstacle listed in (or a full cell among) the cells the segment meets
    meets the segment."""
    grid, dims, cs, ci, cf = geo[1], geo[2], geo[3], geo[4], geo[5]
    d = a.shape[0]
    for k in range(d):
        first[k], last[k] = _cell_span(grid, dims, k, min(a[k], b[k]), max(a[k], b[k]))
        cur[k] = first[k]
    hit = False
    done = False
    while not done:
        for k in range(d):
            side = 1.0 / grid[1, k]
            pad = side * 2.0**-30
            lo[k] = grid[0, k] + cur[k] * side - pad
            hi[k] = grid[0, k] + (cur[k] + 1) * side + pad
            if cur[k] == 0:
                lo[k] = -np.inf
            if cur[k] == dims[0, k] - 1:
                hi[k] = np.inf
        if _slab(a, b, lo, hi):
            c = _flat_index(cur, dims[1])
            if cf[c]:
                hit = True
            else:
                for t in range(cs[c], cs[c + 1]):
                    if _obstacle_near(geo, ci[t], a, b):
                        hit = True
                        break
        done = hit or not _next_index(cur, first, last)
    return hit


@njit(cache=True, nogil=True)
def _voxels_hit(geo, a, b, first, last, cur, lo, hi):
    """True if a blocked closed voxel meets the segment."""
    vox, vgeo, vdims = geo[8], geo[9], geo[10]
    d = a.shape[0]
    empty = False
    for k in range(d):
        first[k], last[k] = _voxel_range(vgeo, vdims, k, min(a[k], b[k]), max(a[k], b[k]))
        empty = empty or first[k] > last[k]
        cur[k] = first[k]
    hit = False
    while not empty:
        if vox[_flat_index(cur, vdims[1])]:
            for k in range(d):
                lo[k] = vgeo[0, k] + cur[k] * vgeo[1, k]
                hi[k] = lo[k] + vgeo[1, k]
            if _slab(a, b, lo, hi):
                hit = True
                break
        empty = not _next_index(cur, first, last)
    return hit


@njit(cache=True, nogil=True)
def lines_free(geo, xa, xb):
    """uint8[n]: 1 where the closed segment xa[i] -> xb[i] lies in int X (both ends free)."""
    n, d = xa.shape
    out = np.zeros(n, dtype=np.uint8)
    scratch = np.zeros((3, d), dtype=np.int64)
    idx = np.zeros((3, d), dtype=np.int64)
    lo = np.empty(d)
    hi = np.empty(d)
    for i in range(n):
        a, b = xa[i], xb[i]
        free = _point_free(geo, a, scratch) and _point_free(geo, b, scratch)
        if free:
            free = not _cells_hit(geo, a, b, idx[0], idx[1], idx[2], lo, hi)
        if free and geo[8].shape[0] > 0:
            free = not _voxels_hit(geo, a, b, idx[0], idx[1], idx[2], lo, hi)
        out[i] = free
    return out
