"""Private numba kernels: the planar dynamic step plan through a table of lattice blocks.

The planar twin of :mod:`uniplan.spatial._blocks` (layout: :mod:`uniplan.planar.blocks`).
Every block of 2^sh x 2^sh lattice points is classified once per problem and step size:
BLOCKED (robustly inside one disc or rectangle), FREE (no disc, rectangle, polygon
bounding box, full broadphase cell or goal disc meets the block grown by a margin far
above rounding) or MIXED. The walk decides a move into a FREE or BLOCKED block by one
lookup, and a move into a MIXED block by exactly the direct point test
(:func:`uniplan.planar._kernels._point_free`); whether a point is strictly inside the
box, by exact integer bounds. So the results are the direct path's, bit for bit
(tested); the hot loop has no data-dependent branch (the outcome masks the update).

``bt`` = (tab, tbl, lb, geom): tab uint64 words of 2-bit classes, tbl and geom as
built by :func:`uniplan.planar.blocks.step_table` and
:func:`~uniplan.planar.blocks.block_geometry`, lb int64[4] = i_lo, i_hi, j_lo, j_hi.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

BLOCKED, FREE, MIXED = 0, 1, 2
RUNNING, REACHED, BUDGET, DEPTH = 0, 1, 2, 3  # the outcome codes of planar._walks
_HIGH = np.int64(1) << 60


@njit(cache=True, nogil=True)
def lattice_bounds(fp, gp):
    """int64[4]: the first and last i with xmin < x_I + i h < xmax, then the same for j."""
    out = np.empty(4, dtype=np.int64)
    for k in range(2):
        a, b = -_HIGH, _HIGH
        while b - a > 1:
            m = a + (b - a) // 2
            if fp[k] + m * fp[2] > gp[k]:
                b = m
            else:
                a = m
        out[2 * k] = b
        a, b = -_HIGH, _HIGH
        while b - a > 1:
            m = a + (b - a) // 2
            if fp[k] + m * fp[2] < gp[2 + k]:
                a = m
            else:
                b = m
        out[2 * k + 1] = a
    return out


@njit(cache=True, nogil=True, _nrt=False)
def _disc_class(cx, cy, r, box, margin):
    qx = min(max(cx, box[0]), box[1]) - cx
    qy = min(max(cy, box[2]), box[3]) - cy
    fx = max(cx - box[0], box[1] - cx)
    fy = max(cy - box[2], box[3] - cy)
    if r > margin and fx * fx + fy * fy <= (r - margin) * (r - margin):
        return BLOCKED
    return MIXED if qx * qx + qy * qy <= (r + margin) * (r + margin) else FREE


@njit(cache=True, nogil=True, _nrt=False)
def _item_class(geo, fp, kind, q, box, margin):
    """Class of box = (x0, x1, y0, y1) against shape q (kind 0), the full cell q (1) or
    the goal disc (2, which only makes a block MIXED)."""
    gp, dims, _cs, _ci, _cf, sh, _pv = geo
    if kind == 0:
        if sh[q, 0] == 0.0:
            return _disc_class(sh[q, 1], sh[q, 2], sh[q, 3], box, margin)
        if sh[q, 0] == 1.0:
            x0, y0, x1, y1 = sh[q, 1], sh[q, 2], sh[q, 3], sh[q, 4]
            if x0 <= box[0] and box[1] <= x1 and y0 <= box[2] and box[3] <= y1:
                return BLOCKED
            meets = box[0] <= x1 and box[1] >= x0 and box[2] <= y1 and box[3] >= y0
            return MIXED if meets else FREE
        return MIXED  # a polygon: every block over its bounding box
    if kind == 1:  # can a point of the box be assigned to cell q (the tests' floor)?
        col, row = q % dims[0], q // dims[0]
        c0 = min(max(np.int64(np.floor((box[0] - gp[4]) * gp[6])), 0), dims[0] - 1)
        c1 = min(max(np.int64(np.floor((box[1] - gp[4]) * gp[6])), 0), dims[0] - 1)
        r0 = min(max(np.int64(np.floor((box[2] - gp[5]) * gp[7])), 0), dims[1] - 1)
        r1 = min(max(np.int64(np.floor((box[3] - gp[5]) * gp[7])), 0), dims[1] - 1)
        return MIXED if c0 <= col <= c1 and r0 <= row <= r1 else FREE
    v = _disc_class(fp[3], fp[4], math.sqrt(fp[5]), box, margin)
    return FREE if v == FREE else MIXED


@njit(cache=True, nogil=True, _nrt=False)
def _mark(geo, fp, geom, tab, kind, q, a, margin, box):
    """Mark the blocks over the float box a = (x0, x1, y0, y1) (a superset of those item
    q can meet): BLOCKED wins over MIXED, MIXED over FREE."""
    sh = geom[0, 0]
    size = np.ldexp(fp[2], sh)
    i0 = max(np.int64(np.floor((a[0] - fp[0]) / size)) - 1, geom[1, 0])
    i1 = min(np.int64(np.floor((a[1] - fp[0]) / size)) + 1, geom[1, 0] + geom[3, 0] - 1)
    j0 = max(np.int64(np.floor((a[2] - fp[1]) / size)) - 1, geom[1, 1])
    j1 = min(np.int64(np.floor((a[3] - fp[1]) / size)) + 1, geom[1, 1] + geom[3, 1] - 1)
    for bi in range(i0, i1 + 1):
        for bj in range(j0, j1 + 1):
            block = (bi - geom[1, 0]) * geom[2, 0] + (bj - geom[1, 1]) * geom[2, 1]
            old = _get(tab, block)
            if old == BLOCKED:
                continue
            box[0] = fp[0] + (bi << sh) * fp[2] - margin
            box[1] = fp[0] + (((bi + 1) << sh) - 1) * fp[2] + margin
            box[2] = fp[1] + (bj << sh) * fp[2] - margin
            box[3] = fp[1] + (((bj + 1) << sh) - 1) * fp[2] + margin
            v = _item_class(geo, fp, kind, q, box, margin)
            if v == BLOCKED or (v == MIXED and old == FREE):
                _set(tab, block, v)


@njit(cache=True, nogil=True)
def classify_blocks(geo, fp, geom, margin):
    """The table of ``geom``: every block FREE, then marked by every shape, full
    broadphase cell and the goal disc."""
    gp, dims, _cs, _ci, cf, sh, pv = geo
    blocks = geom[3, 0] * geom[3, 1]
    tab = np.full((blocks + 31) // 32, np.uint64(0x5555555555555555), dtype=np.uint64)
    a = np.empty(4)
    box = np.empty(4)
    for q in range(sh.shape[0]):
        if sh[q, 0] == 0.0:
            a[0], a[1] = sh[q, 1] - sh[q, 3], sh[q, 1] + sh[q, 3]
            a[2], a[3] = sh[q, 2] - sh[q, 3], sh[q, 2] + sh[q, 3]
        elif sh[q, 0] == 1.0:
            a[0], a[1], a[2], a[3] = sh[q, 1], sh[q, 3], sh[q, 2], sh[q, 4]
        else:
            v0, v1 = np.int64(sh[q, 1]), np.int64(sh[q, 2])
            a[0], a[1] = pv[v0:v1, 0].min(), pv[v0:v1, 0].max()
            a[2], a[3] = pv[v0:v1, 1].min(), pv[v0:v1, 1].max()
        _mark(geo, fp, geom, tab, 0, q, a, margin, box)
    for c in range(cf.shape[0]):
        if cf[c]:
            col, row = c % dims[0], c // dims[0]
            a[0], a[1] = gp[4] + col / gp[6], gp[4] + (col + 1) / gp[6]
            a[2], a[3] = gp[5] + row / gp[7], gp[5] + (row + 1) / gp[7]
            _mark(geo, fp, geom, tab, 1, c, a, margin, box)
    rg = math.sqrt(fp[5])
    a[0], a[1], a[2], a[3] = fp[3] - rg, fp[3] + rg, fp[4] - rg, fp[4] + rg
    _mark(geo, fp, geom, tab, 2, 0, a, margin, box)
    return tab


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _get(tab, block):
    return np.int64((tab[block >> 5] >> np.uint64((block & 31) << 1)) & np.uint64(3))


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _set(tab, block, value):
    shift = np.uint64((block & 31) << 1)
    word = tab[block >> 5] & ~(np.uint64(3) << shift)
    tab[block >> 5] = word | (np.uint64(value) << shift)
