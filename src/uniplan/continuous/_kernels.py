"""Private numba kernels of the continuous engine: collision tests (no validation).

``geo`` is the tuple :class:`uniplan.continuous.geometry.CompiledSpace`. Points are float64
arrays x[d] recomputed from exact integer lattice coordinates by the walks. Obstacle ids
of the broadphase lists are balls, then boxes, then polygons (d = 2 only; vertex ranges
in ``polys``, vertices in ``pverts``). Hot functions are compiled with ``_nrt=False`` (no
reference counting) and allocate nothing: the caller passes scratch arrays.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_EMPTY = np.iinfo(np.int64).min
#: Options of a kernel that only other kernels call: no CPython or C entry to compile
#: (a wrapper that unboxes the 13 arrays of ``geo`` costs about as much as the kernel).
INNER_NRT = {"cache": True, "nogil": True, "no_cpython_wrapper": True, "no_cfunc_wrapper": True}
INNER = {**INNER_NRT, "_nrt": False}
#: Options of a kernel that Python calls: no C entry (``cfunc``) to compile.
ENTRY = {"cache": True, "nogil": True, "no_cfunc_wrapper": True}


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _flat_index(cur, strides):
    """The flat (C order) index of the multi-index ``cur``."""
    c = 0
    for k in range(cur.shape[0]):
        c += cur[k] * strides[k]
    return c


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _cell_index(grid, dims, x):
    c = 0
    for k in range(x.shape[0]):
        ck = np.int64(np.floor((x[k] - grid[0, k]) * grid[1, k]))
        ck = min(max(ck, 0), dims[0, k] - 1)
        c += ck * dims[1, k]
    return c


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _in_ball(balls, k, x):
    d = x.shape[0]
    s = 0.0
    for a in range(d):
        dx = x[a] - balls[k, a]
        s += dx * dx
    return s <= balls[k, d] * balls[k, d]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _ball_meets(balls, k, lo, hi):
    d = lo.shape[0]
    s = 0.0
    for a in range(d):
        c = balls[k, a]
        q = min(max(c, lo[a]), hi[a])
        s += (q - c) * (q - c)
    return s <= balls[k, d] * balls[k, d]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _box_meets(boxes, k, lo, hi):
    d = lo.shape[0]
    hit = True
    for a in range(d):
        hit = hit & (lo[a] <= boxes[k, d + a]) & (hi[a] >= boxes[k, a])
    return hit


@njit(**INNER)
def _on_segment(ax, ay, bx, by, px, py):
    return (min(ax, bx) <= px) & (px <= max(ax, bx)) & (min(ay, by) <= py) & (py <= max(ay, by))


@njit(**INNER)
def _in_polygon(pv, a, b, x, y):
    """Closed even-odd point-in-polygon test of the polygon pv[a:b]."""
    # One return at the end: numba inlines early returns from loops badly (10x slower).
    inside = False
    on_edge = False
    for k in range(a, b):
        x0, y0 = pv[k, 0], pv[k, 1]
        q = k + 1 if k + 1 < b else a
        x1, y1 = pv[q, 0], pv[q, 1]
        cross = (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)
        if cross == 0.0 and _on_segment(x0, y0, x1, y1, x, y):
            on_edge = True
            break
        if (y0 > y) != (y1 > y):
            if x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                inside = not inside
    return inside or on_edge


@njit(**INNER)
def _orient(ax, ay, bx, by, cx, cy):
    v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (v > 0.0) - (v < 0.0)


@njit(**INNER)
def _segments_meet(ax, ay, bx, by, cx, cy, dx, dy):
    """True if the closed segments ab and cd share a point."""
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    meets = (o1 != o2) and (o3 != o4)
    meets = meets or (o1 == 0 and _on_segment(ax, ay, bx, by, cx, cy))
    meets = meets or (o2 == 0 and _on_segment(ax, ay, bx, by, dx, dy))
    meets = meets or (o3 == 0 and _on_segment(cx, cy, dx, dy, ax, ay))
    return meets or (o4 == 0 and _on_segment(cx, cy, dx, dy, bx, by))


@njit(**INNER)
def _polygon_meets_plane(polys, pv, q, lx, ly, hx, hy):
    """True if polygon q meets the closed segment (lx, ly)-(hx, hy) (of any direction)."""
    a, b = polys[q, 0], polys[q, 1]
    meets = _in_polygon(pv, a, b, lx, ly) or _in_polygon(pv, a, b, hx, hy)
    if not meets:
        for v in range(a, b):
            w = v + 1 if v + 1 < b else a
            if _segments_meet(lx, ly, hx, hy, pv[v, 0], pv[v, 1], pv[w, 0], pv[w, 1]):
                meets = True
                break
    return meets


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _next_index(cur, first, last):
    """Step the index ``cur`` through the box [first, last] (last axis fastest); False
    once it has passed the last index (``cur`` is then back at ``first``)."""
    k = cur.shape[0] - 1
    while k >= 0:
        cur[k] += 1
        if cur[k] <= last[k]:
            break
        cur[k] = first[k]
        k -= 1
    return k >= 0


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _unflatten(r, stride, base, p):
    """p_k = base[0, k] + (i_k + base[1, k]) * base[2, k] for the multi-index i of flat
    index r (a point of a coset table: position, first index, step per axis)."""
    for k in range(p.shape[0]):
        p[k] = base[0, k] + ((r // stride[k]) + base[1, k]) * base[2, k]
        r = r % stride[k]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _record(traj, s, p, e):
    """Row s of a trajectory: the lattice position p and the step exponent e."""
    for k in range(p.shape[0]):
        traj[s, k] = p[k]
    traj[s, p.shape[0]] = e


@njit(**INNER)
def _voxel_range(vgeo, vdims, k, a, b):
    """First and last voxel index on axis k whose closed interval meets [a, b]."""
    o, s, n = vgeo[0, k], vgeo[1, k], vdims[0, k]
    v0 = max(np.int64(np.floor((a - o) / s)) - 1, 0)
    v1 = min(np.int64(np.floor((b - o) / s)) + 1, n - 1)
    while v0 <= v1 and o + (v0 + 1) * s < a:
        v0 += 1
    while v1 >= v0 and o + v1 * s > b:
        v1 -= 1
    return v0, v1


@njit(**INNER)
def _voxels_meet(vox, vgeo, vdims, lo, hi, first, last, cur):
    """True if a blocked closed voxel meets the closed box [lo, hi] (scratch first/last/cur)."""
    d = lo.shape[0]
    empty = False
    for k in range(d):
        first[k], last[k] = _voxel_range(vgeo, vdims, k, lo[k], hi[k])
        empty = empty or first[k] > last[k]
        cur[k] = first[k]
    hit = False
    while not empty:
        if vox[_flat_index(cur, vdims[1])]:
            hit = True
            break
        empty = not _next_index(cur, first, last)
    return hit


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _point_free(geo, x, scratch):
    """True if x lies strictly inside the box and outside every closed obstacle.

    ``scratch`` is int64[3, d] working space (voxel index counters).
    """
    box, grid, dims, cs, ci, cf, balls, boxes, vox, vgeo, vdims, polys, pv = geo
    d = x.shape[0]
    free = True
    for k in range(d):
        free = free & (box[0, k] < x[k]) & (x[k] < box[1, k])
    if free:
        c = _cell_index(grid, dims, x)
        if cf[c]:
            free = False
        else:
            nb = balls.shape[0]
            nx = nb + boxes.shape[0]
            for t in range(cs[c], cs[c + 1]):
                q = ci[t]
                if q < nb:
                    hit = _in_ball(balls, q, x)
                elif q < nx:
                    hit = _box_meets(boxes, q - nb, x, x)  # the same two tests per axis
                else:
                    hit = _in_polygon(pv, polys[q - nx, 0], polys[q - nx, 1], x[0], x[1])
                if hit:
                    free = False
                    break
    if free and vox.shape[0] > 0:
        free = not _voxels_meet(vox, vgeo, vdims, x, x, scratch[0], scratch[1], scratch[2])
    return free


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _cell_meets(geo, c, lo, hi, plane):
    """True if broadphase cell c is full or a listed obstacle of it meets the closed box
    [lo, hi]; ``plane`` (a constant) takes d = 2 in scalar code (the same tests in the
    same arithmetic, so the same answer)."""
    cs, ci, cf = geo[3], geo[4], geo[5]
    balls, boxes, polys, pv = geo[6], geo[7], geo[11], geo[12]
    lx, ly, hx, hy = lo[0], lo[1], hi[0], hi[1]
    nb = balls.shape[0]
    nx = nb + boxes.shape[0]
    hit = cf[c] != 0
    t = cs[c]
    while not hit and t < cs[c + 1]:
        q = ci[t]
        if q >= nx:
            hit = _polygon_meets_plane(polys, pv, q - nx, lx, ly, hx, hy)
        elif not plane:
            hit = _ball_meets(balls, q, lo, hi) if q < nb else _box_meets(boxes, q - nb, lo, hi)
        elif q < nb:
            px = min(max(balls[q, 0], lx), hx) - balls[q, 0]
            py = min(max(balls[q, 1], ly), hy) - balls[q, 1]
            hit = px * px + py * py <= balls[q, 2] * balls[q, 2]
        else:
            k = q - nb
            hit = (lx <= boxes[k, 2]) & (hx >= boxes[k, 0])
            hit = hit & (ly <= boxes[k, 3]) & (hy >= boxes[k, 1])
        t += 1
    return hit


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _cell_span(grid, dims, k, lo, hi):
    """The first and last broadphase cell index on axis k over [lo, hi] (clamped)."""
    a = np.int64(np.floor((lo - grid[0, k]) * grid[1, k]))
    b = np.int64(np.floor((hi - grid[0, k]) * grid[1, k]))
    return min(max(a, 0), dims[0, k] - 1), min(max(b, 0), dims[0, k] - 1)


@njit(**INNER)
def _cells_meet(geo, lo, hi, first, last, cur):
    """True if a full cell or a listed obstacle of the cells over [lo, hi] meets it."""
    grid, dims = geo[1], geo[2]
    for k in range(lo.shape[0]):
        first[k], last[k] = _cell_span(grid, dims, k, lo[k], hi[k])
        cur[k] = first[k]
    hit = False
    done = False
    while not done:
        hit = _cell_meets(geo, _flat_index(cur, dims[1]), lo, hi, False)
        done = hit or not _next_index(cur, first, last)
    return hit


@njit(**INNER)
def _cells_meet_plane(geo, lo, hi):
    """:func:`_cells_meet` for d = 2 in scalar code."""
    grid, dims = geo[1], geo[2]
    c0, c1 = _cell_span(grid, dims, 0, lo[0], hi[0])
    r0, r1 = _cell_span(grid, dims, 1, lo[1], hi[1])
    hit = False
    a = c0
    while not hit and a <= c1:
        b = r0
        while not hit and b <= r1:
            hit = _cell_meets(geo, a * dims[1, 0] + b * dims[1, 1], lo, hi, True)
            b += 1
        a += 1
    return hit


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _span_free(geo, x0, x1, lo, hi, scratch):
    """True if no obstacle meets the closed axis-aligned segment x0 -> x1 (its box).

    ``lo``/``hi`` are float64[d] and ``scratch`` int64[3, d] working space.
    """
    for k in range(x0.shape[0]):
        lo[k] = min(x0[k], x1[k])
        hi[k] = max(x0[k], x1[k])
    if x0.shape[0] == 2:
        free = not _cells_meet_plane(geo, lo, hi)
    else:
        free = not _cells_meet(geo, lo, hi, scratch[0], scratch[1], scratch[2])
    if free and geo[8].shape[0] > 0:
        free = not _voxels_meet(geo[8], geo[9], geo[10], lo, hi, scratch[0], scratch[1], scratch[2])
    return free


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _segment_free(geo, x0, x1, lo, hi, scratch):
    """True if the whole axis-aligned move from free x0 to x1 stays free."""
    return _point_free(geo, x1, scratch) and _span_free(geo, x0, x1, lo, hi, scratch)


@njit(**ENTRY, _nrt=False)
def _free_points_into(geo, xs, n, out, scratch):
    """out[t] = the point test of row t of xs, t < n: the one compiled copy of the test
    that :func:`free_points` (the diagnostics' grid, the bridges' point tests) and the
    tables filled up front call (a cell is filled once, so a call per chunk of cells
    costs nothing, and typing the test inlined again would)."""
    for t in range(n):  # without reference counting (the test unpacks geo)
        out[t] = _point_free(geo, xs[t], scratch)


def free_points(geo, xs: np.ndarray) -> np.ndarray:
    """Point tests over the rows of xs (n, d): a uint8 mask (one kernel to compile)."""
    out = np.zeros(xs.shape[0], dtype=np.uint8)
    _free_points_into(geo, xs, xs.shape[0], out, np.zeros((3, xs.shape[1]), dtype=np.int64))
    return out


@njit(**ENTRY)
def segment_free(geo, x0, x1):
    """True if the axis-aligned move from x0 to x1 stays free (x1 free included)."""
    d = x0.shape[0]
    lo = np.empty(d)
    hi = np.empty(d)
    scratch = np.zeros((3, d), dtype=np.int64)
    return _segment_free(geo, x0, x1, lo, hi, scratch)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _sign(a):
    """+1 or -1: digit 0 -> -x, 1 -> +x, 2k -> +e_k, 2k + 1 -> -e_k (branch free)."""
    return np.int64(1) - 2 * ((np.int64(a) & 1) ^ np.int64(a < 2))


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _try_move(geo, fp, fs, mode, pos, a, step, x, xc, lo, hi, isc):
    """Move ``pos`` by ``step`` lattice units in the direction of digit a if f allows it
    (collision ``mode`` 0 endpoint, 1 segment); x and xc, the candidate and the current
    float points, stay in step with pos. True if the robot moved."""
    ax = a >> 1
    np_ax = pos[ax] + _sign(a) * step
    x[ax] = fp[0, ax] + np_ax * fs[0]
    if mode == 0:
        ok = _point_free(geo, x, isc)
    else:
        ok = _segment_free(geo, xc, x, lo, hi, isc)
    if ok:
        pos[ax] = np_ax
        xc[ax] = x[ax]
    else:
        x[ax] = xc[ax]
    return ok


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _in_goal(fp, fs, x):
    s = 0.0
    for k in range(x.shape[0]):
        dx = x[k] - fp[1, k]
        s += dx * dx
    return s < fs[1]


@njit(**INNER)
def _point_of(fp, fs, pos, x):
    for k in range(pos.shape[0]):
        x[k] = fp[0, k] + pos[k] * fs[0]


# -- distinct-position set (open addressing on lattice rows; empty rows hold _EMPTY) ----
@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _slot(keys, p):
    mask = keys.shape[0] - 1
    h = np.uint64(0x243F6A8885A308D3)
    for k in range(p.shape[0]):  # splitmix64's finalizer on each coordinate in turn
        h = h ^ np.uint64(p[k])
        h = (h ^ (h >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        h = (h ^ (h >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        h = h ^ (h >> np.uint64(31))
    s = np.int64(h & np.uint64(mask))
    while keys[s, 0] != _EMPTY:
        same = True
        for k in range(p.shape[0]):
            same = same and keys[s, k] == p[k]
        if same:
            break
        s = (s + 1) & mask
    return s


@njit(**ENTRY, _nrt=False)
def _insert(keys, count, p):
    """Insert p without growing (the caller keeps the load below 1/2); new count. Also
    called from Python (the start), so that a first run compiles one kernel for both."""
    s = _slot(keys, p)
    if keys[s, 0] == _EMPTY:
        for k in range(p.shape[0]):
            keys[s, k] = p[k]
        count += 1
    return count


@njit(**ENTRY)
def grow(keys):
    """The same set in a table twice as large."""
    bigger = np.full((2 * keys.shape[0], keys.shape[1]), _EMPTY, dtype=np.int64)
    for t in range(keys.shape[0]):
        if keys[t, 0] != _EMPTY:
            u = _slot(bigger, keys[t])
            for k in range(keys.shape[1]):
                bigger[u, k] = keys[t, k]
    return bigger
