"""Private numba kernels: the dynamic step plan through a table of lattice blocks.

The lattice points p of the box are grouped into blocks of S = 2^sh lattice units per
axis (block b_k = p_k >> sh). Before a run, every block is classified as BLOCKED (it
lies robustly inside one ball or box), FREE (no ball, box, polygon, blocked voxel, full
broadphase cell or goal ball meets the block grown by a margin far above the rounding
of any point test) or MIXED, each obstacle marking the blocks around it. A move into a
FREE or BLOCKED block is then decided by one table lookup, a move into a MIXED block by
exactly the direct point test (:func:`uniplan.continuous._kernels._point_free`), so the
results are those of the direct path bit for bit (tested). Whether a point is strictly
inside the box is decided exactly by integer bounds lb (the first and last p_k whose
float coordinate x_I,k + p_k h lies strictly inside), found by bisection on the very
expression of the point tests.

Why: in the dynamic plan the step size changes every iteration, so the coset tables of
the schedule plans do not apply; and a branch on "the move is free" mispredicts half of
the time (a direct step cost about 40 ns). Here the hot loop has no data-dependent
branch: its outcome f in {0, 1} masks the position update; only MIXED blocks and steps
finer than a block take a branch.

Table: 2 bits per block in uint64 words, read only by the walks (one table serves all
trials of a setup). ``bt`` = (tab, tbl, lb, geom, lines): tbl int64[4d (j + 1)] holds,
for depth e <= j and digit a, the block index change and the lattice step (interleaved);
lb int64[2d] the bounds (lo_k, hi_k); geom int64[4, d] = (sh, j, 0, ...), first block
per axis, flat strides, blocks per axis. Blocks are s0 / 2^j wide, so a step of depth
e <= j moves by exactly 2^(j - e) blocks; finer steps compute the change from p.

Segment model: ``lines`` (:func:`line_bits`; empty in the endpoint model) holds the
FREE and BLOCKED bits of the blocks once per axis, a line's blocks side by side. A move
that crosses FREE blocks only is free and outside X_G (FREE blocks meet no obstacle and
no goal ball); one that crosses a BLOCKED block is blocked (the segment holds a lattice
point of that block, robustly inside an obstacle); any other is decided by exactly the
direct segment test.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from uniplan.continuous._kernels import (
    _box_meets,
    _cell_meets,
    _cell_span,
    _flat_index,
    _in_goal,
    _next_index,
    _point_free,
    _voxels_meet,
)

BLOCKED, FREE, MIXED = 0, 1, 2
_HIGH = np.int64(1) << 60


@njit(cache=True, nogil=True)
def lattice_bounds(fp, fs, box):
    """int64[2d]: per axis the first and last p with box_lo < x_I + p h < box_hi."""
    out = np.empty(2 * box.shape[1], dtype=np.int64)
    for i in range(out.shape[0]):  # bisection: the first p past box_lo, the last before box_hi
        k, a, b = i // 2, -_HIGH, _HIGH
        while b - a > 1:
            m = a + (b - a) // 2
            x = fp[0, k] + m * fs[0]
            if (x > box[0, k]) if i % 2 == 0 else not (x < box[1, k]):
                b = m
            else:
                a = m
        out[i] = a + 1 - i % 2
    return out


@njit(cache=True, nogil=True, _nrt=False)
def _block_box(fp, fs, geom, i, margin, lo, hi):
    """Float bounds of absolute block i (int64[d]) grown by the margin."""
    sh = geom[0, 0]
    h = fs[0]
    for k in range(i.shape[0]):
        lo[k] = fp[0, k] + (i[k] << sh) * h - margin
        hi[k] = fp[0, k] + (((i[k] + 1) << sh) - 1) * h + margin


@njit(cache=True, nogil=True, _nrt=False)
def _sphere_class(centres, q, r, lo, hi, margin):
    """BLOCKED if [lo, hi] lies robustly inside the closed ball of centre row q and
    radius r, MIXED if it may meet it, else FREE."""
    near = 0.0
    far = 0.0
    for k in range(lo.shape[0]):
        z = centres[q, k]
        dz = min(max(z, lo[k]), hi[k]) - z
        near += dz * dz
        fz = max(z - lo[k], hi[k] - z)
        far += fz * fz
    if r > margin and far <= (r - margin) * (r - margin):
        return BLOCKED
    return MIXED if near <= (r + margin) * (r + margin) else FREE


@njit(cache=True, nogil=True, _nrt=False)
def _box_class(boxes, q, lo, hi):
    d = lo.shape[0]
    inside = True
    for k in range(d):
        inside = inside and boxes[q, k] <= lo[k] and hi[k] <= boxes[q, d + k]
    if inside:
        return BLOCKED
    return MIXED if _box_meets(boxes, q, lo, hi) else FREE


@njit(cache=True, nogil=True, _nrt=False)
def _cell_class(geo, c, lo, hi):
    """MIXED if a point of [lo, hi] can be assigned to broadphase cell c by the point
    tests' own (monotone) floor formula, else FREE."""
    grid, dims = geo[1], geo[2]
    r = c
    for k in range(lo.shape[0]):
        i = r // dims[1, k]
        r = r % dims[1, k]
        a = min(max(np.int64(np.floor((lo[k] - grid[0, k]) * grid[1, k])), 0), dims[0, k] - 1)
        b = min(max(np.int64(np.floor((hi[k] - grid[0, k]) * grid[1, k])), 0), dims[0, k] - 1)
        if i < a or i > b:
            return FREE
    return MIXED


@njit(cache=True, nogil=True, _nrt=False)
def _item_class(geo, fp, fs, kind, q, lo, hi, margin, isc):
    """Class of [lo, hi] against item q of kind 0 ball, 1 box, 2 full cell, 3 the voxels,
    4 the goal ball (which only makes a block MIXED), 5 a polygon (every block over its
    bounding box is MIXED)."""
    d = lo.shape[0]
    if kind == 0:
        return _sphere_class(geo[6], q, geo[6][q, d], lo, hi, margin)
    if kind == 1:
        return _box_class(geo[7], q, lo, hi)
    if kind == 2:
        return _cell_class(geo, q, lo, hi)
    if kind == 5:
        return MIXED
    if kind == 3:
        meets = _voxels_meet(geo[8], geo[9], geo[10], lo, hi, isc[0], isc[1], isc[2])
        return MIXED if meets else FREE
    v = _sphere_class(fp, 1, math.sqrt(fs[1]), lo, hi, margin)
    return FREE if v == FREE else MIXED


@njit(cache=True, nogil=True, _nrt=False)
def _mark(geo, fp, fs, geom, tab, kind, q, a, b, margin, work):
    """Mark the blocks over the float box [a, b] (a superset of those item q can meet):
    BLOCKED wins over MIXED, MIXED over FREE."""
    first, last, cur, lo, hi, isc = work
    d = a.shape[0]
    size = np.ldexp(fs[0], geom[0, 0])
    for k in range(d):
        first[k] = max(np.int64(np.floor((a[k] - fp[0, k]) / size)) - 1, geom[1, k])
        last[k] = min(np.int64(np.floor((b[k] - fp[0, k]) / size)) + 1, geom[1, k] + geom[3, k] - 1)
        if first[k] > last[k]:
            return
        cur[k] = first[k]
    while True:
        block = _flat_index(cur, geom[2]) - _flat_index(geom[1], geom[2])
        old = _get(tab, block)
        if old != BLOCKED:
            _block_box(fp, fs, geom, cur, margin, lo, hi)
            v = _item_class(geo, fp, fs, kind, q, lo, hi, margin, isc)
            if v == BLOCKED or (v == MIXED and old == FREE):
                _set(tab, block, v)
        if not _next_index(cur, first, last):
            return


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _get(tab, block):
    return np.int64((tab[block >> 5] >> np.uint64((block & 31) << 1)) & np.uint64(3))


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _set(tab, block, value):
    shift = np.uint64((block & 31) << 1)
    word = tab[block >> 5] & ~(np.uint64(3) << shift)
    tab[block >> 5] = word | (np.uint64(value) << shift)


@njit(cache=True, nogil=True, _nrt=False)
def _flat_box(r, strides, origin, size, a, b):
    """Bounds [a, b] of the grid cell of flat index r (an approximation is enough: it
    only bounds the blocks :func:`_mark` tests exactly)."""
    for k in range(a.shape[0]):
        i = r // strides[k]
        r = r % strides[k]
        a[k] = origin[k] + i * size[k]
        b[k] = origin[k] + (i + 1) * size[k]


@njit(cache=True, nogil=True)
def classify_blocks(geo, fp, fs, geom, margin):
    """The table of ``geom``: every block FREE, then marked by every ball, box, polygon,
    full broadphase cell and blocked voxel, and by the goal ball."""
    _box, grid, dims, _cs, _ci, cf, balls, boxes, vox, vgeo, vdims, polys, pv = geo
    d = fp.shape[1]
    blocks = np.int64(1)
    for k in range(d):
        blocks *= geom[3, k]
    tab = np.full((blocks + 31) // 32, np.uint64(0x5555555555555555), dtype=np.uint64)
    work = (
        np.empty(d, np.int64), np.empty(d, np.int64), np.empty(d, np.int64),
        np.empty(d), np.empty(d), np.zeros((3, d), np.int64),
    )  # fmt: skip
    a, b = np.empty(d), np.empty(d)
    for q in range(balls.shape[0]):
        for k in range(d):
            a[k], b[k] = balls[q, k] - balls[q, d], balls[q, k] + balls[q, d]
        _mark(geo, fp, fs, geom, tab, 0, q, a, b, margin, work)
    for q in range(boxes.shape[0]):
        for k in range(d):
            a[k], b[k] = boxes[q, k], boxes[q, d + k]
        _mark(geo, fp, fs, geom, tab, 1, q, a, b, margin, work)
    for q in range(polys.shape[0]):
        v0, v1 = polys[q, 0], polys[q, 1]
        a[0], b[0] = pv[v0:v1, 0].min(), pv[v0:v1, 0].max()
        a[1], b[1] = pv[v0:v1, 1].min(), pv[v0:v1, 1].max()
        _mark(geo, fp, fs, geom, tab, 5, q, a, b, margin, work)
    for c in range(cf.shape[0]):
        if cf[c]:
            _flat_box(c, dims[1], grid[0], 1.0 / grid[1], a, b)
            _mark(geo, fp, fs, geom, tab, 2, c, a, b, margin, work)
    for v in range(vox.shape[0]):
        if vox[v]:
            _flat_box(v, vdims[1], vgeo[0], vgeo[1], a, b)
            _mark(geo, fp, fs, geom, tab, 3, v, a, b, margin, work)
    rg = math.sqrt(fs[1])
    for k in range(d):
        a[k], b[k] = fp[1, k] - rg, fp[1, k] + rg
    _mark(geo, fp, fs, geom, tab, 4, 0, a, b, margin, work)
    return tab


@njit(cache=True, nogil=True)
def line_bits(tab, geom):
    """uint64[d (d + 2) + 2 d (w + w')], per axis ax: at (d + 2) ax + m the strides S of
    layout ax (the axes ordered as (the others, ax): the blocks of a line along ax are
    consecutive bits), then the offset of its words and of its word bits; from d (d + 2)
    on, per layout, w = ceil(blocks / 64) word pairs: the FREE and the BLOCKED bits of
    blocks 64 u ... 64 u + 63; then, per layout, w' = ceil(w / 64) pairs: whether word u
    is all FREE, whether it has a BLOCKED bit (bit u). A segment move of k blocks along
    ax (k = 0 within the block, else 2^i) is free when its k + 1 blocks are all FREE,
    blocked when one is BLOCKED: two words of each level to read (k < 2^12).
    """
    d = geom.shape[1]
    cells, head = geom[3], d * (d + 2)
    blocks = np.int64(1)
    for k in range(d):
        blocks *= cells[k]
    w, v = (blocks + 63) >> 6, (blocks + 4095) >> 12
    out = np.zeros(head + 2 * d * (w + v), dtype=np.uint64)
    for ax in range(d):
        row = (d + 2) * ax
        out[row + ax], s = 1, cells[ax]
        for m in range(d - 1, -1, -1):
            if m != ax:
                out[row + m], s = s, s * cells[m]
        out[row + d], out[row + d + 1] = head + 2 * w * ax, head + 2 * d * w + 2 * v * ax
    cur, zero, last = np.zeros(d, np.int64), np.zeros(d, np.int64), cells - 1
    for b in range(blocks):  # cur: the index of block b (last axis fastest)
        c = _get(tab, b)
        for ax in range(d if c != MIXED else 0):
            i = np.int64(0)
            for m in range(d):
                i += cur[m] * np.int64(out[(d + 2) * ax + m])
            out[head + 2 * (w * ax + (i >> 6)) + 1 - c] |= np.uint64(1) << np.uint64(i & 63)
        _next_index(cur, zero, last)
    for u in range(d * w):
        i, bit = head + 2 * d * w + 2 * (v * (u // w) + ((u % w) >> 6)), np.uint64(u % w & 63)
        out[i] |= np.uint64(out[head + 2 * u] == ~np.uint64(0)) << bit
        out[i + 1] |= np.uint64(out[head + 2 * u + 1] != 0) << bit
    return out


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _line_meets(geo, lo, hi, ax):
    """:func:`uniplan.continuous._kernels._cells_meet` for a box [lo, hi] flat on every
    axis but ax: the same cells and tests, so the same answer, without the index loop."""
    grid, dims = geo[1], geo[2]
    c = span = 0
    for k in range(lo.shape[0]):  # one cell on every axis but ax
        first, last = _cell_span(grid, dims, k, lo[k], hi[k])
        c, span = c + first * dims[1, k], span + (last - first) * dims[1, k]
    end = c + span + dims[1, ax]
    hit = False
    while not hit and c < end:
        hit = _cell_meets(geo, c, lo, hi, False)
        c += dims[1, ax]
    return hit


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _resolve(geo, fp, fs, pos, ax, npa, work, segment, end_free):
    """The move to npa on axis ax by the direct point test (or ``segment`` test: the
    answer of :func:`uniplan.continuous._kernels._segment_free`, the end point's test
    skipped when its block is FREE, ``end_free``): 0 blocked, 1 free, 2 free and in the
    goal."""
    x, xc, lo, hi, isc, _ = work
    for k in range(pos.shape[0]):
        lo[k] = hi[k] = xc[k] = x[k] = fp[0, k] + pos[k] * fs[0]
    x[ax] = fp[0, ax] + npa * fs[0]
    lo[ax], hi[ax] = min(xc[ax], x[ax]), max(xc[ax], x[ax])
    free = end_free or _point_free(geo, x, isc)
    if segment:
        free = free and not _line_meets(geo, lo, hi, ax)
        if free and geo[8].shape[0] > 0:
            free = not _voxels_meet(geo[8], geo[9], geo[10], lo, hi, isc[0], isc[1], isc[2])
    code = 0
    if free:
        code = 2 if _in_goal(fp, fs, x) else 1
    return code
