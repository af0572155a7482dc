"""Private numba walk kernels of the schedule plans (array in, array out, no checks).

Positions are exact integer lattice coordinates p[d]: the point is x_I + p * h with
h = s0 * 2^-M, recomputed coordinate by coordinate (x_k = x_I,k + p_k * h) for every
collision test, never accumulated.

``fp`` float64[2, d]: x_I, x_G. ``fs`` float64[2]: h, r^2 (the open goal ball).
``ip`` int64[6]: M, max_steps, collision (0 endpoint, 1 segment), record (0/1), count
visited (0/1), use lattice tables (0/1). ``state`` int64[8]: unused, unused, steps n,
depth (dynamic plan), segment k, outcome (0 running, 1 reached, 2 budget, 3 depth
limit), distinct positions, digits consumed; ``pos`` int64[d] the lattice position.
``traj`` int64[n, d + 1]: position and step exponent of every step (when recorded).

Directions (convention 9): digit 0 -> -x, 1 -> +x, 2k -> +e_k, 2k + 1 -> -e_k (k >= 1).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from uniplan.continuous._kernels import (
    ENTRY,
    _free_points_into,
    _in_goal,
    _insert,
    _point_of,
    _record,
    _sign,
    _span_free,
    _try_move,
    _unflatten,
    grow,
    insert_rows,
)
from uniplan.continuous._lazy import lazy_span

RUNNING, REACHED, BUDGET, DEPTH = 0, 1, 2, 3
TABLE_MAX_POINTS = 1 << 22
#: Up to this many points a long segment's table is filled up front even where a lazy
#: table exists (it stays in the CPU caches; larger ones are filled lazily, on use).
TABLE_CACHED_POINTS = 1 << 17
TABLE_MAX_DIMENSION = 14  # uint16 cells: free, goal and one edge bit per axis
_FREE, _GOAL = 1, 2
_FILL_CHUNK = 1 << 14  # points tested per call when a table is filled
_SIGNS = np.array([-1, 1] + [1, -1] * (TABLE_MAX_DIMENSION - 1), dtype=np.int64)  # _sign(a)


@njit(cache=True, nogil=True, inline="always")
def _scratch(d):
    """(x, xc, lo, hi, iscratch, p): candidate point, current point, segment box, counters."""
    return (
        np.empty(d),
        np.empty(d),
        np.empty(d),
        np.empty(d),
        np.zeros((3, d), dtype=np.int64),
        np.empty(d, dtype=np.int64),
    )


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _direct_steps(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, mode):
    """Stages t0..t1-1 with direct collision tests (collision ``mode`` a constant: 0
    endpoint, 1 segment); stops early when ``keys`` must grow."""
    x, xc, lo, hi, isc, _ = work
    record, count_visited = ip[3], ip[4]
    limit = keys.shape[0] // 2 - 1
    _point_of(fp, fs, pos, xc)
    _point_of(fp, fs, pos, x)
    reached = False
    t = t0
    while t < t1 and count < limit:
        if _try_move(geo, fp, fs, mode, pos, digits[t], step, x, xc, lo, hi, isc):
            if count_visited:
                count = _insert(keys, count, pos)
            reached = _in_goal(fp, fs, x)
        if record:
            _record(traj, t, pos, e)
        t += 1
        if reached:
            break
    return t, reached, count


@njit(**ENTRY, _nrt=False)
def direct_points(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work):
    """:func:`_direct_steps` in the endpoint model: (t, reached, count)."""
    return _direct_steps(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, 0)


@njit(**ENTRY, _nrt=False)
def direct_segments(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work):
    """:func:`_direct_steps` in the segment model."""
    return _direct_steps(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, 1)


def _table_shape(box, fp, fs, pos, step):
    """Per-axis index ranges of the coset lattice through pos covering the box (+1 pad):
    first index, cells, flat stride (C order) and the cell count."""
    size_ = step * fs[0]
    xk = fp[0] + pos * fs[0]
    first = np.floor((box[0] - xk) / size_).astype(np.int64) - 1
    size = np.ceil((box[1] - xk) / size_).astype(np.int64) + 1 - first + 1
    stride = np.ones_like(size)
    stride[:-1] = np.cumprod(size[:0:-1])[::-1]
    return first, size, stride, int(stride[0] * size[0])


def _cell_points(fp, fs, pos, step, shape, cells):
    """Lattice points (int64[n, d]) and points x (float64[n, d]) of the table cells
    ``cells`` (flat indices), as the kernels compute them."""
    first, size, stride, _ = shape
    lattice = pos + ((cells[:, None] // stride) % size + first) * step
    return lattice, fp[0] + lattice * fs[0]


def _fill_table(geo, fp, fs, pos, step, shape, work, mode):
    """A coset table: cell flags free and in the goal, by the one compiled point test
    (:func:`_free_points_into`), in chunks; in the segment model also the edge bits."""
    first, size, stride, total = shape
    tab = np.zeros(total, dtype=np.uint16)
    out = np.zeros(min(total, _FILL_CHUNK), dtype=np.uint8)
    for c0 in range(0, total, _FILL_CHUNK):
        cells = np.arange(c0, min(total, c0 + _FILL_CHUNK), dtype=np.int64)
        xs = _cell_points(fp, fs, pos, step, shape, cells)[1]
        _free_points_into(geo, xs, xs.shape[0], out, work[4])
        goal = np.zeros(xs.shape[0])
        for k in range(xs.shape[1]):  # the sum of _in_goal, in its order
            dx = xs[:, k] - fp[1, k]
            goal += dx * dx
        free = out[: xs.shape[0]] != 0
        tab[cells] = free * (_FREE | _GOAL * (goal < fs[1]))
    if mode == 1:
        _fill_edges(geo, fp, fs, pos, step, first, size, stride, tab, work)
    return tab


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _next_cell(cur, size):
    """Step the table index ``cur`` (last axis fastest); False after the last cell."""
    k = cur.shape[0] - 1
    while k >= 0:
        cur[k] += 1
        if cur[k] < size[k]:
            break
        cur[k] = 0
        k -= 1
    return k >= 0


@njit(**ENTRY, _nrt=False)
def _fill_edges(geo, fp, fs, pos, step, first, size, stride, tab, work):
    """Segment model: bit 4 << k of a free cell if the next cell on axis k is free and
    no obstacle meets the move between them."""
    x, xc, lo, hi, isc, cur = work
    d = pos.shape[0]
    for k in range(d):
        cur[k] = 0
    c = 0
    more = True
    while more:
        if tab[c] & _FREE:
            for k in range(d):
                x[k] = fp[0, k] + (pos[k] + (cur[k] + first[k]) * step) * fs[0]
                xc[k] = x[k]
            for k in range(d):
                if cur[k] + 1 < size[k] and tab[c + stride[k]] & _FREE:
                    x[k] = fp[0, k] + (pos[k] + (cur[k] + 1 + first[k]) * step) * fs[0]
                    if _span_free(geo, xc, x, lo, hi, isc):
                        tab[c] |= np.uint16(4 << k)
                    x[k] = xc[k]
        more = _next_cell(cur, size)
        c += 1


@njit(**ENTRY, _nrt=False)
def _table_steps(
    tab, seen, delta, mode, record, count_visited, digits, t0, t1, idx, stride, base, traj, e, p
):
    """Stages t0..t1-1 by table lookups from cell ``idx``: (t, idx, reached)."""
    reached = False
    t = t0
    while t < t1 and not reached:
        a = digits[t]
        nxt = idx + delta[a]
        if mode == 0:
            ok = tab[nxt] & _FREE
        elif _sign(a) < 0:
            ok = tab[nxt] & np.uint16(4 << (a >> 1))
        else:
            ok = tab[idx] & np.uint16(4 << (a >> 1))
        if ok:
            idx = nxt
            if count_visited:
                seen[idx] = 1
            reached = (tab[idx] & _GOAL) != 0
        if record:
            _unflatten(idx, stride, base, p)
            _record(traj, t, p, e)
        t += 1
    return t, idx, reached


def _table_span(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work):
    """Walk stages t0..t1-1 of one segment through a table filled up front:
    (t, reached, keys, count); ``pos`` is moved along."""
    mode, record, count_visited = int(ip[2]), int(ip[3]), int(ip[4])
    shape = first, _, stride, total = _table_shape(geo[0], fp, fs, pos, step)
    tab = _fill_table(geo, fp, fs, pos, step, shape, work, mode)
    seen = np.zeros(total if count_visited else 0, dtype=np.uint8)
    delta = np.repeat(stride, 2) * _SIGNS[: 2 * pos.shape[0]]  # delta[a] = sign(a) e_(a >> 1)
    base = np.stack([pos, first, np.full_like(pos, step)])
    t, idx, reached = _table_steps(
        tab, seen, delta, mode, record, count_visited, digits, t0, t1,
        -int(first @ stride), stride, base, traj, e, work[5],
    )  # fmt: skip
    if count_visited:  # the visited cells, in the order of their flat index
        rows = _cell_points(fp, fs, pos, step, shape, np.flatnonzero(seen))[0]
        done, count = insert_rows(keys, count, rows, 0)
        while done < rows.shape[0]:
            keys = grow(keys)
            done, count = insert_rows(keys, count, rows, done)
    pos[:] = _cell_points(fp, fs, pos, step, shape, np.array([idx]))[0][0]
    return t, reached, keys, count


def _table_points(box, size: float) -> float:
    """Points of a coset table with cells of ``size`` (an upper bound, 4 cells of pad)."""
    pts = 1.0
    for k in range(box.shape[1]):
        pts *= (box[1, k] - box[0, k]) / size + 4.0
    return pts


def _work(d: int) -> tuple:
    """:func:`_scratch`, allocated in Python (a kernel returning arrays would need NRT)."""
    x, xc, lo, hi = (np.empty(d) for _ in range(4))
    return x, xc, lo, hi, np.zeros((3, d), dtype=np.int64), np.empty(d, dtype=np.int64)


def walk_schedule(geo, fp, fs, ip, digits, seg_first, seg_exp, state, pos, keys, traj, lt):
    """Advance a one-digit-per-step plan (scale-free or fixed) over a digit chunk.

    Stage n (1-based) uses the step 2^(M - e) lattice units, e = seg_exp[k] for the last
    segment k with seg_first[k] <= n, and the direction of its digit. A long segment
    whose coset table is small is tabulated up front; otherwise, in the endpoint model,
    levels e that have a lazy table (:mod:`uniplan.continuous._lazy`) walk through it;
    the rest by direct tests. Every path gives the direct tests' results. The segment
    loop runs in Python (a few dozen segments per run), so that a run compiles only the
    span kernels of the paths it takes. Returns ``keys``.
    """
    d = pos.shape[0]
    work, delta = _work(d), np.empty(2 * d, dtype=np.int64)
    n, k, count = int(state[2]), int(state[4]), int(state[6])
    depth_max, max_steps, mode = int(ip[0]), int(ip[1]), int(ip[2])
    use_tables = bool(ip[5]) and d <= TABLE_MAX_DIMENSION
    nseg, end, levels = seg_first.shape[0], digits.shape[0], lt[1].shape[0]
    outcome, t = RUNNING, 0
    while t < end and outcome == RUNNING:
        while k + 1 < nseg and seg_first[k + 1] <= n + 1:
            k += 1
        e = int(seg_exp[k])
        if e > depth_max:
            outcome = DEPTH
            break
        last = int(seg_first[k + 1]) - 1 if k + 1 < nseg else max_steps
        span = min(min(last, max_steps) - n, end - t)
        step = 1 << (depth_max - e)
        pts = _table_points(geo[0], step * fs[0])
        lazy = use_tables and mode == 0 and e < levels
        args = (geo, fp, fs, ip, digits, t, t + span, pos, step, e, keys, count, traj, work)
        if (
            use_tables
            and pts <= TABLE_MAX_POINTS
            and 2.0 * pts <= span
            and (pts <= TABLE_CACHED_POINTS or not lazy)
        ):
            t1, hit, keys, count = _table_span(*args)
        else:
            more = (lt, delta) if lazy else ()
            span_walk = lazy_span if lazy else (direct_points, direct_segments)[mode]
            while True:  # the kernels stop early when keys must grow
                t1, hit, count = span_walk(*args, *more)
                if hit or t1 >= t + span:
                    break
                keys = grow(keys)
                args = (*args[:5], t1, t + span, pos, step, e, keys, count, traj, work)
        n += t1 - t
        t = t1
        if hit:
            outcome = REACHED
        elif n >= max_steps:
            outcome = BUDGET
    state[2], state[4], state[6] = n, k, count
    state[5] = outcome
    state[7] += t
    return keys
