"""Private numba kernels of the planar engine (array in, array out, no validation).

``geo`` is the tuple :class:`uniplan.planar.geometry.CompiledWorld`. Positions are exact
integer lattice coordinates (i, j): the point is x_I + (i, j) * h with h = s0 * 2^-M;
the float point is recomputed from (i, j) for every collision test, never accumulated.

Run state ``state`` (int64[8], updated in place):
0 i, 1 j, 2 steps taken n, 3 depth d (dynamic plan), 4 segment index k (schedule plans),
5 outcome (0 running, 1 reached, 2 budget exhausted, 3 depth limit), 6 distinct positions
visited (when counted), 7 digits consumed.

Directions (DESIGN conv. 2, y up): digit 0 left, 1 right, 2 up, 3 down.
"""

from __future__ import annotations

import numpy as np
from numba import njit

RUNNING, REACHED, BUDGET, DEPTH = 0, 1, 2, 3
_DX = np.array([-1, 1, 0, 0], dtype=np.int64)
_DY = np.array([0, 0, 1, -1], dtype=np.int64)
_EMPTY = np.iinfo(np.int64).min


@njit(cache=True, nogil=True)
def _in_polygon(geo, p, x, y):
    """Closed even-odd point-in-polygon test of polygon p."""
    verts = geo.poly_verts
    a, b = geo.poly_start[p], geo.poly_start[p + 1]
    inside = False
    for k in range(a, b):
        x0, y0 = verts[k, 0], verts[k, 1]
        q = k + 1 if k + 1 < b else a
        x1, y1 = verts[q, 0], verts[q, 1]
        cross = (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)
        if cross == 0.0 and min(x0, x1) <= x <= max(x0, x1) and min(y0, y1) <= y <= max(y0, y1):
            return True
        if (y0 > y) != (y1 > y):
            if x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
                inside = not inside
    return inside


@njit(cache=True, nogil=True)
def _obstacle_contains(geo, k, x, y):
    nd = geo.discs.shape[0]
    nr = geo.rects.shape[0]
    if k < nd:
        dx = x - geo.discs[k, 0]
        dy = y - geo.discs[k, 1]
        r = geo.discs[k, 2]
        return dx * dx + dy * dy <= r * r
    if k < nd + nr:
        q = k - nd
        rc = geo.rects
        return rc[q, 0] <= x <= rc[q, 2] and rc[q, 1] <= y <= rc[q, 3]
    return _in_polygon(geo, k - nd - nr, x, y)


@njit(cache=True, nogil=True)
def _cell_index(geo, x, y):
    gx, gy = geo.dims[0], geo.dims[1]
    col = int(np.floor((x - geo.grid[0]) * geo.grid[2]))
    row = int(np.floor((y - geo.grid[1]) * geo.grid[3]))
    col = min(max(col, 0), gx - 1)
    row = min(max(row, 0), gy - 1)
    return col, row


@njit(cache=True, nogil=True)
def point_free(geo, x, y):
    """True if (x, y) lies strictly inside the box and outside every closed obstacle."""
    box = geo.box
    if not (box[0] < x < box[2] and box[1] < y < box[3]):
        return False
    col, row = _cell_index(geo, x, y)
    c = row * geo.dims[0] + col
    if geo.cell_full[c]:
        return False
    for t in range(geo.cell_start[c], geo.cell_start[c + 1]):
        if _obstacle_contains(geo, geo.cell_items[t], x, y):
            return False
    return True


@njit(cache=True, nogil=True)
def _orient(ax, ay, bx, by, cx, cy):
    v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (v > 0.0) - (v < 0.0)


@njit(cache=True, nogil=True)
def _on_segment(ax, ay, bx, by, px, py):
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@njit(cache=True, nogil=True)
def _segments_meet(ax, ay, bx, by, cx, cy, dx, dy):
    """True if the closed segments ab and cd share a point."""
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    if o1 != o2 and o3 != o4:
        return True
    if o1 == 0 and _on_segment(ax, ay, bx, by, cx, cy):
        return True
    if o2 == 0 and _on_segment(ax, ay, bx, by, dx, dy):
        return True
    if o3 == 0 and _on_segment(cx, cy, dx, dy, ax, ay):
        return True
    return o4 == 0 and _on_segment(cx, cy, dx, dy, bx, by)


@njit(cache=True, nogil=True)
def _obstacle_meets_segment(geo, k, x0, y0, x1, y1):
    """True if obstacle k meets the closed axis-aligned segment (x0, y0)-(x1, y1)."""
    nd = geo.discs.shape[0]
    nr = geo.rects.shape[0]
    lo_x, hi_x = min(x0, x1), max(x0, x1)
    lo_y, hi_y = min(y0, y1), max(y0, y1)
    if k < nd:
        cx, cy, r = geo.discs[k, 0], geo.discs[k, 1], geo.discs[k, 2]
        qx = min(max(cx, lo_x), hi_x)
        qy = min(max(cy, lo_y), hi_y)
        return (qx - cx) * (qx - cx) + (qy - cy) * (qy - cy) <= r * r
    if k < nd + nr:
        rc = geo.rects
        q = k - nd
        return lo_x <= rc[q, 2] and hi_x >= rc[q, 0] and lo_y <= rc[q, 3] and hi_y >= rc[q, 1]
    p = k - nd - nr
    if _in_polygon(geo, p, x0, y0) or _in_polygon(geo, p, x1, y1):
        return True
    verts = geo.poly_verts
    a, b = geo.poly_start[p], geo.poly_start[p + 1]
    for v in range(a, b):
        w = v + 1 if v + 1 < b else a
        if _segments_meet(x0, y0, x1, y1, verts[v, 0], verts[v, 1], verts[w, 0], verts[w, 1]):
            return True
    return False


@njit(cache=True, nogil=True)
def segment_free(geo, x0, y0, x1, y1):
    """True if the whole axis-aligned move from free (x0, y0) to (x1, y1) stays free."""
    if not point_free(geo, x1, y1):
        return False
    c0, r0 = _cell_index(geo, min(x0, x1), min(y0, y1))
    c1, r1 = _cell_index(geo, max(x0, x1), max(y0, y1))
    gx = geo.dims[0]
    for row in range(r0, r1 + 1):
        for col in range(c0, c1 + 1):
            c = row * gx + col
            if geo.cell_full[c]:
                return False
            for t in range(geo.cell_start[c], geo.cell_start[c + 1]):
                if _obstacle_meets_segment(geo, geo.cell_items[t], x0, y0, x1, y1):
                    return False
    return True


# -- distinct-position set (open addressing on the lattice pair (i, j)) -----------------
@njit(cache=True, nogil=True)
def new_visit_set(capacity):
    """An empty set of lattice points, capacity a power of two."""
    return np.full((capacity, 2), _EMPTY, dtype=np.int64)


@njit(cache=True, nogil=True)
def _slot(keys, i, j):
    mask = keys.shape[0] - 1
    h = (np.uint64(i) * np.uint64(0x9E3779B97F4A7C15)) ^ (
        np.uint64(j) * np.uint64(0xC2B2AE3D27D4EB4F)
    )
    s = np.int64((h ^ (h >> np.uint64(29))) & np.uint64(mask))
    while keys[s, 0] != _EMPTY and (keys[s, 0] != i or keys[s, 1] != j):
        s = (s + 1) & mask
    return s


@njit(cache=True, nogil=True)
def visit(keys, count, i, j):
    """Insert (i, j); return (keys, count), keys possibly regrown (load kept <= 1/2)."""
    s = _slot(keys, i, j)
    if keys[s, 0] != _EMPTY:
        return keys, count
    keys[s, 0] = i
    keys[s, 1] = j
    count += 1
    if 2 * count > keys.shape[0]:
        bigger = new_visit_set(2 * keys.shape[0])
        for t in range(keys.shape[0]):
            if keys[t, 0] != _EMPTY:
                u = _slot(bigger, keys[t, 0], keys[t, 1])
                bigger[u, 0] = keys[t, 0]
                bigger[u, 1] = keys[t, 1]
        keys = bigger
    return keys, count


# -- walks ----------------------------------------------------------------------------
# fp = float64[6]: x_I, y_I, h, x_G, y_G, r^2 (goal ball B_r(x_G), open)
# ip = int64[5]: M (lattice depth), max_steps, collision (0 endpoint, 1 segment),
#      record trajectory (0/1), count visited (0/1)
@njit(cache=True, nogil=True)
def _try_move(geo, fp, mode, i, j, ni, nj):
    x = fp[0] + ni * fp[2]
    y = fp[1] + nj * fp[2]
    if mode == 0:
        return point_free(geo, x, y), x, y
    return segment_free(geo, fp[0] + i * fp[2], fp[1] + j * fp[2], x, y), x, y


@njit(cache=True, nogil=True)
def _in_goal(fp, x, y):
    dx = x - fp[3]
    dy = y - fp[4]
    return dx * dx + dy * dy < fp[5]


@njit(cache=True, nogil=True)
def walk_schedule(geo, fp, ip, digits, seg_first, seg_exp, state, keys, traj):
    """Advance a one-digit-per-step plan (scale-free or fixed) over a digit chunk.

    Stage n (1-based) uses the step 2^(M - e) lattice units, e = seg_exp[k] for the last
    segment k with seg_first[k] <= n, and the direction of its digit. Returns ``keys``.
    """
    i, j, n, k, count = state[0], state[1], state[2], state[4], state[6]
    depth_max, max_steps, mode, record, count_visited = ip[0], ip[1], ip[2], ip[3], ip[4]
    nseg = seg_first.shape[0]
    outcome = RUNNING
    t = 0
    while t < digits.shape[0] and outcome == RUNNING:
        stage = n + 1
        while k + 1 < nseg and seg_first[k + 1] <= stage:
            k += 1
        e = seg_exp[k]
        if e > depth_max:
            outcome = DEPTH
            break
        step = np.int64(1) << (depth_max - e)
        a = digits[t]
        ni = i + _DX[a] * step
        nj = j + _DY[a] * step
        ok, x, y = _try_move(geo, fp, mode, i, j, ni, nj)
        n += 1
        if ok:
            i, j = ni, nj
            if count_visited:
                keys, count = visit(keys, count, i, j)
            if _in_goal(fp, x, y):
                outcome = REACHED
        if record:
            traj[t, 0], traj[t, 1], traj[t, 2] = i, j, e
        t += 1
        if outcome == RUNNING and n >= max_steps:
            outcome = BUDGET
    state[0], state[1], state[2], state[4], state[6] = i, j, n, k, count
    state[5] = outcome
    state[7] += t
    return keys


@njit(cache=True, nogil=True)
def walk_dynamic(geo, fp, ip, digits, state, keys, traj):
    """Advance the dynamic step plan (DESIGN conv. 7) over a chunk of digit pairs.

    Iteration k reads two digits: the first picks the direction and the robot moves by
    2^(M - d) lattice units; the second updates the depth d: 0, 1, 2 decrement it
    (double the step, never above s0: d stays >= 0), 3 increments it (halves the step).
    """
    i, j, n, d, count = state[0], state[1], state[2], state[3], state[6]
    depth_max, max_steps, mode, record, count_visited = ip[0], ip[1], ip[2], ip[3], ip[4]
    outcome = RUNNING
    t = 0
    while t + 1 < digits.shape[0] and outcome == RUNNING:
        if d > depth_max:
            outcome = DEPTH
            break
        step = np.int64(1) << (depth_max - d)
        a = digits[t]
        ni = i + _DX[a] * step
        nj = j + _DY[a] * step
        ok, x, y = _try_move(geo, fp, mode, i, j, ni, nj)
        n += 1
        if ok:
            i, j = ni, nj
            if count_visited:
                keys, count = visit(keys, count, i, j)
            if _in_goal(fp, x, y):
                outcome = REACHED
        if record:
            s = t // 2
            traj[s, 0], traj[s, 1], traj[s, 2] = i, j, d
        d = d + 1 if digits[t + 1] == 3 else max(d - 1, 0)
        t += 2
        if outcome == RUNNING and n >= max_steps:
            outcome = BUDGET
    state[0], state[1], state[2], state[3], state[6] = i, j, n, d, count
    state[5] = outcome
    state[7] += t
    return keys


@njit(cache=True, nogil=True)
def free_points(geo, xs, ys):
    """Vectorised point_free over arrays of points (uint8 mask)."""
    out = np.zeros(xs.shape[0], dtype=np.uint8)
    for t in range(xs.shape[0]):
        out[t] = point_free(geo, xs[t], ys[t])
    return out
