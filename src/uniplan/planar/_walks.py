"""Private numba walk kernels of the planar engine (array in, array out, no validation).

Positions are exact lattice coordinates (i, j): the point is x_I + (i, j) * h with
h = s0 * 2^-M, recomputed from (i, j) for every collision test, never accumulated.

Run state ``state`` (int64[8], updated in place):
0 i, 1 j, 2 steps taken n, 3 depth d (dynamic plan), 4 segment index k (schedule plans),
5 outcome (0 running, 1 reached, 2 budget exhausted, 3 depth limit), 6 distinct positions
visited (when counted), 7 digits consumed.

``fp`` = float64[6]: x_I, y_I, h, x_G, y_G, r^2 (the open goal ball B_r(x_G)).
``ip`` = int64[6]: M (lattice depth), max_steps, collision (0 endpoint, 1 segment),
record trajectory (0/1), count visited (0/1), use lattice tables (0/1).

Directions (convention 2, y up): digit 0 left, 1 right, 2 up, 3 down.

Lattice tables: within one segment of a schedule plan the robot moves on the coset
lattice p + S (Z x Z), S = 2^(M - e) lattice units. When the segment is long compared
with the number of coset points in the box, the kernel tabulates once, for every coset
point, "free", "in the goal" and (segment model) "the edge to the right / up neighbour
is free", with exactly the tests the direct path uses, then walks by table lookups. The
result is identical to the direct path (tested); only the speed differs.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from uniplan.planar._kernels import _grow, _insert, _point_free, _segment_free, _visit

# _insert (and its _slot hash) is inlined here: numba's cache of this file is not
# invalidated when _kernels.py changes, so a change of the visited-set hash must change
# this file too (last: the splitmix64 finalizer of 2026-12-17), or stale code would
# insert with the old hash into sets that _grow rehashes with the new one.

RUNNING, REACHED, BUDGET, DEPTH = 0, 1, 2, 3
_DX = np.array([-1, 1, 0, 0], dtype=np.int64)
_DY = np.array([0, 0, 1, -1], dtype=np.int64)
TABLE_MAX_POINTS = 1 << 22
_FREE, _GOAL, _RIGHT, _UP = 1, 2, 4, 8


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _in_goal(fp, x, y):
    dx = x - fp[3]
    dy = y - fp[4]
    return dx * dx + dy * dy < fp[5]


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _try_move(gp, dims, cs, ci, cf, sh, pv, fp, mode, i, j, ni, nj):
    x = fp[0] + ni * fp[2]
    y = fp[1] + nj * fp[2]
    if mode == 0:
        ok = _point_free(gp, dims, cs, ci, cf, sh, pv, x, y)
    else:
        x0 = fp[0] + i * fp[2]
        y0 = fp[1] + j * fp[2]
        ok = _segment_free(gp, dims, cs, ci, cf, sh, pv, x0, y0, x, y)
    return ok, x, y


@njit(cache=True, nogil=True)
def _table_extent(geo, fp, i, j, step):
    """Column/row ranges of the coset lattice through (i, j) covering the box (+1 pad)."""
    gp = geo[0]
    size = step * fp[2]
    x, y = fp[0] + i * fp[2], fp[1] + j * fp[2]
    a_lo = np.int64(np.floor((gp[0] - x) / size)) - 1
    a_hi = np.int64(np.ceil((gp[2] - x) / size)) + 1
    b_lo = np.int64(np.floor((gp[1] - y) / size)) - 1
    b_hi = np.int64(np.ceil((gp[3] - y) / size)) + 1
    return a_lo, a_hi, b_lo, b_hi


@njit(cache=True, nogil=True, _nrt=False)
def _fill_table(geo, fp, mode, i, j, step, a_lo, b_lo, nx, ny, tab):
    gp, dims, cs, ci, cf, sh, pv = geo
    for b in range(ny):
        for a in range(nx):
            x = fp[0] + (i + (a + a_lo) * step) * fp[2]
            y = fp[1] + (j + (b + b_lo) * step) * fp[2]
            if _point_free(gp, dims, cs, ci, cf, sh, pv, x, y):
                tab[b * nx + a] = _FREE | (_GOAL if _in_goal(fp, x, y) else 0)
    if mode == 1:
        for b in range(ny - 1):
            for a in range(nx - 1):
                c = b * nx + a
                if tab[c] & _FREE:
                    x0 = fp[0] + (i + (a + a_lo) * step) * fp[2]
                    y0 = fp[1] + (j + (b + b_lo) * step) * fp[2]
                    x1 = fp[0] + (i + (a + 1 + a_lo) * step) * fp[2]
                    y1 = fp[1] + (j + (b + 1 + b_lo) * step) * fp[2]
                    if _segment_free(gp, dims, cs, ci, cf, sh, pv, x0, y0, x1, y0):
                        tab[c] |= _RIGHT
                    if _segment_free(gp, dims, cs, ci, cf, sh, pv, x0, y0, x0, y1):
                        tab[c] |= _UP


@njit(cache=True, nogil=True)
def _build_table(geo, fp, mode, i, j, step, a_lo, a_hi, b_lo, b_hi):
    nx, ny = a_hi - a_lo + 1, b_hi - b_lo + 1
    tab = np.zeros(nx * ny, dtype=np.uint8)
    _fill_table(geo, fp, mode, i, j, step, a_lo, b_lo, nx, ny, tab)
    return tab, nx


@njit(cache=True, nogil=True)
def _table_span(geo, fp, ip, digits, t0, t1, i, j, step, e, keys, count, traj):
    """Walk stages t0..t1-1 of one segment by table lookups; returns the new run state."""
    mode, record, count_visited = ip[2], ip[3], ip[4]
    a_lo, a_hi, b_lo, b_hi = _table_extent(geo, fp, i, j, step)
    tab, nx = _build_table(geo, fp, mode, i, j, step, a_lo, a_hi, b_lo, b_hi)
    seen = np.zeros(tab.shape[0] if count_visited else 0, dtype=np.uint8)
    delta = np.array([-1, 1, nx, -nx], dtype=np.int64)
    idx = (-b_lo) * nx + (-a_lo)
    reached = False
    t = t0
    while t < t1:
        a = digits[t]
        nxt = idx + delta[a]
        if mode == 0:
            ok = tab[nxt] & _FREE
        elif a == 0:
            ok = tab[nxt] & _RIGHT
        elif a == 1:
            ok = tab[idx] & _RIGHT
        elif a == 2:
            ok = tab[idx] & _UP
        else:
            ok = tab[nxt] & _UP
        if ok:
            idx = nxt
            if count_visited:
                seen[idx] = 1
            reached = (tab[idx] & _GOAL) != 0
        if record:
            traj[t, 0] = i + ((idx % nx) + a_lo) * step
            traj[t, 1] = j + ((idx // nx) + b_lo) * step
            traj[t, 2] = e
        t += 1
        if reached:
            break
    for c in range(seen.shape[0]):
        if seen[c]:
            keys, count = _visit(
                keys, count, i + ((c % nx) + a_lo) * step, j + ((c // nx) + b_lo) * step
            )
    ni = i + ((idx % nx) + a_lo) * step
    nj = j + ((idx // nx) + b_lo) * step
    return t, ni, nj, reached, keys, count


@njit(cache=True, nogil=True, _nrt=False)
def _direct_steps(geo, fp, ip, digits, t0, t1, i, j, step, e, keys, count, traj):
    """Stages t0..t1-1 with direct collision tests; stops early when ``keys`` must grow."""
    gp, dims, cs, ci, cf, sh, pv = geo
    mode, record, count_visited = ip[2], ip[3], ip[4]
    limit = keys.shape[0] // 2 - 1
    reached = False
    t = t0
    while t < t1 and count < limit:
        a = digits[t]
        ni = i + _DX[a] * step
        nj = j + _DY[a] * step
        ok, x, y = _try_move(gp, dims, cs, ci, cf, sh, pv, fp, mode, i, j, ni, nj)
        if ok:
            i, j = ni, nj
            if count_visited:
                count = _insert(keys, count, i, j)
            reached = _in_goal(fp, x, y)
        if record:
            traj[t, 0], traj[t, 1], traj[t, 2] = i, j, e
        t += 1
        if reached:
            break
    return t, i, j, reached, count


@njit(cache=True, nogil=True)
def _direct_span(geo, fp, ip, digits, t0, t1, i, j, step, e, keys, count, traj):
    """Walk stages t0..t1-1 of one segment with direct collision tests."""
    t, reached = t0, False
    while True:
        t, i, j, reached, count = _direct_steps(
            geo, fp, ip, digits, t, t1, i, j, step, e, keys, count, traj
        )
        if reached or t >= t1:
            return t, i, j, reached, keys, count
        keys = _grow(keys)


@njit(cache=True, nogil=True)
def _table_points(geo, fp, step):
    gp = geo[0]
    size = step * fp[2]
    return ((gp[2] - gp[0]) / size + 4.0) * ((gp[3] - gp[1]) / size + 4.0)


@njit(cache=True, nogil=True)
def walk_schedule(geo, fp, ip, digits, seg_first, seg_exp, state, keys, traj):
    """Advance a one-digit-per-step plan (scale-free or fixed) over a digit chunk.

    Stage n (1-based) uses the step 2^(M - e) lattice units, e = seg_exp[k] for the last
    segment k with seg_first[k] <= n, and the direction of its digit. Returns ``keys``.
    """
    i, j, n, k, count = state[0], state[1], state[2], state[4], state[6]
    depth_max, max_steps, use_tables = ip[0], ip[1], ip[5]
    nseg = seg_first.shape[0]
    outcome = RUNNING
    t = 0
    while t < digits.shape[0] and outcome == RUNNING:
        while k + 1 < nseg and seg_first[k + 1] <= n + 1:
            k += 1
        e = seg_exp[k]
        if e > depth_max:
            outcome = DEPTH
            break
        last = seg_first[k + 1] - 1 if k + 1 < nseg else max_steps
        span = min(min(last, max_steps) - n, digits.shape[0] - t)
        step = np.int64(1) << (depth_max - e)
        pts = _table_points(geo, fp, step)
        if use_tables and pts <= TABLE_MAX_POINTS and 2.0 * pts <= span:
            t1, i, j, hit, keys, count = _table_span(
                geo, fp, ip, digits, t, t + span, i, j, step, e, keys, count, traj
            )
        else:
            t1, i, j, hit, keys, count = _direct_span(
                geo, fp, ip, digits, t, t + span, i, j, step, e, keys, count, traj
            )
        n += t1 - t
        t = t1
        if hit:
            outcome = REACHED
        elif n >= max_steps:
            outcome = BUDGET
    state[0], state[1], state[2], state[4], state[6] = i, j, n, k, count
    state[5] = outcome
    state[7] += t
    return keys


@njit(cache=True, nogil=True, _nrt=False)
def _dynamic_steps(geo, fp, ip, digits, t, i, j, n, d, keys, count, traj):
    gp, dims, cs, ci, cf, sh, pv = geo
    depth_max, max_steps, mode, record, count_visited = ip[0], ip[1], ip[2], ip[3], ip[4]
    limit = keys.shape[0] // 2 - 1
    outcome = RUNNING
    while t + 1 < digits.shape[0] and outcome == RUNNING and count < limit:
        if d > depth_max:
            outcome = DEPTH
            break
        step = np.int64(1) << (depth_max - d)
        a = digits[t]
        ni = i + _DX[a] * step
        nj = j + _DY[a] * step
        ok, x, y = _try_move(gp, dims, cs, ci, cf, sh, pv, fp, mode, i, j, ni, nj)
        n += 1
        if ok:
            i, j = ni, nj
            if count_visited:
                count = _insert(keys, count, i, j)
            if _in_goal(fp, x, y):
                outcome = REACHED
        if record:
            s = t // 2
            traj[s, 0], traj[s, 1], traj[s, 2] = i, j, d
        d = d + 1 if digits[t + 1] == 3 else max(d - 1, 0)
        t += 2
        if outcome == RUNNING and n >= max_steps:
            outcome = BUDGET
    return t, i, j, n, d, count, outcome


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _block_steps(geo, fp, ip, digits, i, j, n, d, traj, bt, record):
    """The endpoint-model walk through the block table (:mod:`uniplan.planar._blocks`):
    the results of :func:`_dynamic_steps` without the visited set. Inlined with a
    constant ``record``; indices are uint64 (no negative-index fix-up)."""
    gp, dims, cs, ci, cf, sh, pv = geo
    tab, tbl, lb, geom = bt
    depth_max, max_steps = ip[0], ip[1]
    shift, jmax = geom[0, 0], geom[0, 1]
    c = ((i >> shift) - geom[1, 0]) * geom[2, 0] + ((j >> shift) - geom[1, 1]) * geom[2, 1]
    iters = min(digits.shape[0] // 2, max_steps - n)
    outcome = RUNNING
    it = 0
    while it < iters:
        a = np.int64(digits[np.uint64(2 * it)])
        ax = a >> 1
        on_y = -ax  # -1 for a move along y, 0 along x
        cur = (j & on_y) | (i & ~on_y)
        if d <= jmax:
            row = np.uint64(8 * d + 2 * a)
            dc = tbl[row]
            st = tbl[row + np.uint64(1)]
        else:
            if d > depth_max:
                outcome = DEPTH
                break
            st = (_DX[a] + _DY[a]) << (depth_max - d)
            dc = (((cur + st) >> shift) - (cur >> shift)) * geom[2, ax]
        nxt = cur + st
        two = np.uint64(2 * ax)
        inside = ~(((nxt - lb[two]) | (lb[two + np.uint64(1)] - nxt)) >> 63)  # -1 or 0
        block = np.uint64(c + (dc & inside))
        word = tab[block >> np.uint64(5)] >> ((block & np.uint64(31)) << np.uint64(1))
        f = np.int64(word & np.uint64(3)) & inside
        if f >= 2:
            ni = (i & on_y) | (nxt & ~on_y)
            nj = (nxt & on_y) | (j & ~on_y)
            x = fp[0] + ni * fp[2]
            y = fp[1] + nj * fp[2]
            f = 0
            if _point_free(gp, dims, cs, ci, cf, sh, pv, x, y):
                f = 1
                if _in_goal(fp, x, y):
                    outcome = REACHED
        m = -f & st
        i += m & ~on_y
        j += m & on_y
        c += dc & -f
        if record:
            traj[it, 0], traj[it, 1], traj[it, 2] = i, j, d
        d = max(d + 2 * np.int64(digits[np.uint64(2 * it + 1)] == 3) - 1, 0)
        it += 1
        if outcome == REACHED:
            break
    n += it
    if outcome == RUNNING and n >= max_steps:
        outcome = BUDGET
    return 2 * it, i, j, n, d, outcome


@njit(cache=True, nogil=True, _nrt=False)
def walk_dynamic_blocks(geo, fp, ip, digits, state, traj, bt):
    """:func:`walk_dynamic` through the block table ``bt`` (endpoint model, no visited
    set in the kernel, no trajectory). Separate entry points, so that a run compiles
    only the variant it uses."""
    i, j, n, d = state[0], state[1], state[2], state[3]
    t, i, j, n, d, outcome = _block_steps(geo, fp, ip, digits, i, j, n, d, traj, bt, False)
    state[0], state[1], state[2], state[3], state[5] = i, j, n, d, outcome
    state[7] += t


@njit(cache=True, nogil=True, _nrt=False)
def walk_dynamic_blocks_recorded(geo, fp, ip, digits, state, traj, bt):
    """:func:`walk_dynamic_blocks` writing the trajectory rows (i, j, d) into ``traj``."""
    i, j, n, d = state[0], state[1], state[2], state[3]
    t, i, j, n, d, outcome = _block_steps(geo, fp, ip, digits, i, j, n, d, traj, bt, True)
    state[0], state[1], state[2], state[3], state[5] = i, j, n, d, outcome
    state[7] += t


@njit(cache=True, nogil=True)
def walk_dynamic(geo, fp, ip, digits, state, keys, traj):
    """Advance the dynamic step plan (convention 7) over a chunk of digit pairs.

    Iteration k reads two digits: the first picks the direction and the robot moves by
    2^(M - d) lattice units; the second updates the depth d: 0, 1, 2 decrement it
    (double the step, never above s0: d stays >= 0), 3 increments it (halves the step).
    Direct tests; :func:`walk_dynamic_blocks` is the same walk through a block table.
    """
    i, j, n, d, count = state[0], state[1], state[2], state[3], state[6]
    t = 0
    while True:
        t, i, j, n, d, count, outcome = _dynamic_steps(
            geo, fp, ip, digits, t, i, j, n, d, keys, count, traj
        )
        if outcome != RUNNING or t + 1 >= digits.shape[0]:
            break
        keys = _grow(keys)
    state[0], state[1], state[2], state[3], state[6] = i, j, n, d, count
    state[5] = outcome
    state[7] += t
    return keys
