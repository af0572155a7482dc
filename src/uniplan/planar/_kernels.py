"""Private numba kernels of the planar engine (array in, array out, no validation).

``geo`` is the tuple :class:`uniplan.planar.geometry.CompiledWorld` (see below). Positions are exact
integer lattice coordinates (i, j): the point is x_I + (i, j) * h with h = s0 * 2^-M;
the float point is recomputed from (i, j) for every collision test, never accumulated.

The walks themselves live in :mod:`uniplan.planar._walks`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_EMPTY = np.iinfo(np.int64).min


# Geometry arrays (unpacked once from ``geo`` at every kernel entry). Hot loops run in
# functions compiled with ``_nrt=False`` (no reference counting: they allocate nothing);
# with reference counting the atomic updates of the seven arrays made a step 4x slower.
# gp float64[8] = xmin, ymin, xmax, ymax, grid x0, grid y0, 1/cell width, 1/cell height
# dims int64[2] = gx, gy; cs/ci/cf = cell_start, cell_items, cell_full (CSR broadphase);
# sh float64[n, 5] = kind (0 disc, 1 rect, 2 polygon), then cx, cy, r, 0 | x0, y0, x1, y1
# | first vertex, end vertex, 0, 0; ps/pv = polygon vertex ranges and vertices.
@njit(cache=True, nogil=True, _nrt=False)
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


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _contains(sh, pv, k, x, y):
    kind = sh[k, 0]
    if kind == 0.0:
        dx = x - sh[k, 1]
        dy = y - sh[k, 2]
        hit = dx * dx + dy * dy <= sh[k, 3] * sh[k, 3]
    elif kind == 1.0:
        hit = (sh[k, 1] <= x) & (x <= sh[k, 3]) & (sh[k, 2] <= y) & (y <= sh[k, 4])
    else:
        hit = _in_polygon(pv, np.int64(sh[k, 1]), np.int64(sh[k, 2]), x, y)
    return hit


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _cell(gp, dims, x, y):
    col = np.int64(np.floor((x - gp[4]) * gp[6]))
    row = np.int64(np.floor((y - gp[5]) * gp[7]))
    col = min(max(col, 0), dims[0] - 1)
    row = min(max(row, 0), dims[1] - 1)
    return col, row


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _point_free(gp, dims, cs, ci, cf, sh, pv, x, y):
    free = (gp[0] < x) & (x < gp[2]) & (gp[1] < y) & (y < gp[3])
    if free:
        col, row = _cell(gp, dims, x, y)
        c = row * dims[0] + col
        if cf[c]:
            free = False
        else:
            for t in range(cs[c], cs[c + 1]):
                if _contains(sh, pv, ci[t], x, y):
                    free = False
                    break
    return free


@njit(cache=True, nogil=True)
def point_free(geo, x, y):
    """True if (x, y) lies strictly inside the box and outside every closed obstacle."""
    gp, dims, cs, ci, cf, sh, pv = geo
    return _point_free(gp, dims, cs, ci, cf, sh, pv, x, y)


@njit(cache=True, nogil=True, _nrt=False)
def _orient(ax, ay, bx, by, cx, cy):
    v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (v > 0.0) - (v < 0.0)


@njit(cache=True, nogil=True, _nrt=False)
def _on_segment(ax, ay, bx, by, px, py):
    return (min(ax, bx) <= px) & (px <= max(ax, bx)) & (min(ay, by) <= py) & (py <= max(ay, by))


@njit(cache=True, nogil=True, _nrt=False)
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


@njit(cache=True, nogil=True, _nrt=False)
def _polygon_meets_segment(pv, a, b, x0, y0, x1, y1):
    meets = _in_polygon(pv, a, b, x0, y0) or _in_polygon(pv, a, b, x1, y1)
    if not meets:
        for v in range(a, b):
            w = v + 1 if v + 1 < b else a
            if _segments_meet(x0, y0, x1, y1, pv[v, 0], pv[v, 1], pv[w, 0], pv[w, 1]):
                meets = True
                break
    return meets


@njit(cache=True, nogil=True, _nrt=False)
def _meets_segment(sh, pv, k, x0, y0, x1, y1):
    """True if obstacle k meets the closed axis-aligned segment (x0, y0)-(x1, y1)."""
    lo_x, hi_x = min(x0, x1), max(x0, x1)
    lo_y, hi_y = min(y0, y1), max(y0, y1)
    kind = sh[k, 0]
    if kind == 0.0:
        cx, cy, r = sh[k, 1], sh[k, 2], sh[k, 3]
        qx = min(max(cx, lo_x), hi_x)
        qy = min(max(cy, lo_y), hi_y)
        hit = (qx - cx) * (qx - cx) + (qy - cy) * (qy - cy) <= r * r
    elif kind == 1.0:
        hit = (lo_x <= sh[k, 3]) & (hi_x >= sh[k, 1]) & (lo_y <= sh[k, 4]) & (hi_y >= sh[k, 2])
    else:
        a, b = np.int64(sh[k, 1]), np.int64(sh[k, 2])
        hit = _polygon_meets_segment(pv, a, b, x0, y0, x1, y1)
    return hit


@njit(cache=True, nogil=True, _nrt=False)
def _segment_free(gp, dims, cs, ci, cf, sh, pv, x0, y0, x1, y1):
    free = _point_free(gp, dims, cs, ci, cf, sh, pv, x1, y1)
    if free:
        c0, r0 = _cell(gp, dims, min(x0, x1), min(y0, y1))
        c1, r1 = _cell(gp, dims, max(x0, x1), max(y0, y1))
        for row in range(r0, r1 + 1):
            for col in range(c0, c1 + 1):
                c = row * dims[0] + col
                if cf[c]:
                    free = False
                else:
                    for t in range(cs[c], cs[c + 1]):
                        if _meets_segment(sh, pv, ci[t], x0, y0, x1, y1):
                            free = False
                            break
                if not free:
                    break
            if not free:
                break
    return free


@njit(cache=True, nogil=True)
def segment_free(geo, x0, y0, x1, y1):
    """True if the whole axis-aligned move from free (x0, y0) to (x1, y1) stays free."""
    gp, dims, cs, ci, cf, sh, pv = geo
    return _segment_free(gp, dims, cs, ci, cf, sh, pv, x0, y0, x1, y1)


# -- distinct-position set (open addressing on the lattice pair (i, j)) -----------------
@njit(cache=True, nogil=True)
def new_visit_set(capacity):
    """An empty set of lattice points, capacity a power of two."""
    return np.full((capacity, 2), _EMPTY, dtype=np.int64)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _slot(keys, i, j):
    mask = keys.shape[0] - 1
    # splitmix64's finalizer: lattice points are often multiples of a large power of
    # two, whose low bits a multiplicative hash leaves zero (all in a few slots)
    h = (np.uint64(i) * np.uint64(0x9E3779B97F4A7C15)) ^ np.uint64(j)
    h = (h ^ (h >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    h = (h ^ (h >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    s = np.int64((h ^ (h >> np.uint64(31))) & np.uint64(mask))
    while keys[s, 0] != _EMPTY and (keys[s, 0] != i or keys[s, 1] != j):
        s = (s + 1) & mask
    return s


@njit(cache=True, nogil=True)
def _grow(keys):
    bigger = new_visit_set(2 * keys.shape[0])
    for t in range(keys.shape[0]):
        if keys[t, 0] != _EMPTY:
            u = _slot(bigger, keys[t, 0], keys[t, 1])
            bigger[u, 0] = keys[t, 0]
            bigger[u, 1] = keys[t, 1]
    return bigger


@njit(cache=True, nogil=True)
def _visit(keys, count, i, j):
    s = _slot(keys, i, j)
    if keys[s, 0] == _EMPTY:
        keys[s, 0] = i
        keys[s, 1] = j
        count += 1
        if 2 * count > keys.shape[0]:
            keys = _grow(keys)
    return keys, count


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _insert(keys, count, i, j):
    """Insert (i, j) without growing (the caller keeps the load below 1/2); new count."""
    s = _slot(keys, i, j)
    if keys[s, 0] == _EMPTY:
        keys[s, 0] = i
        keys[s, 1] = j
        count += 1
    return count


@njit(cache=True, nogil=True)
def visit(keys, count, i, j):
    """Insert (i, j); return (keys, count), keys possibly regrown (load kept <= 1/2)."""
    return _visit(keys, count, i, j)


@njit(cache=True, nogil=True, _nrt=False)
def _free_points_into(geo, xs, ys, out):
    gp, dims, cs, ci, cf, sh, pv = geo
    for t in range(xs.shape[0]):
        out[t] = _point_free(gp, dims, cs, ci, cf, sh, pv, xs[t], ys[t])


@njit(cache=True, nogil=True)
def free_points(geo, xs, ys):
    """Vectorised point_free over arrays of points (uint8 mask)."""
    out = np.zeros(xs.shape[0], dtype=np.uint8)
    _free_points_into(geo, xs, ys, out)
    return out
