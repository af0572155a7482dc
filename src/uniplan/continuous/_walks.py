"""Private numba walk kernels of the schedule plans (array in, array out, no checks).

Positions are exact integer lattice coordinates p[d]: the point is x_I + p * h with
h = s0 * 2^-M, recomputed coordinate by coordinate (x_k = x_I,k + p_k * h) for every
collision test, never accumulated.

``fp`` float64[2, d]: x_I, x_G. ``fs`` float64[2]: h, r^2 (the open goal ball).
``ip`` int64[7]: M, max_steps, collision (0 endpoint, 1 segment), record (0/1), count
visited (0/1), use lattice tables (0/1), the dynamic plan's depth cap. ``state``
int64[8]: unused, unused, steps n, depth (dynamic plan), segment k, outcome (0 running,
1 reached, 2 budget, 3 depth limit), distinct positions, digits consumed; ``pos``
int64[d] the lattice position.
``traj`` int64[n, d + 1]: position and step exponent of every step (when recorded).

Directions (convention 9): digit 0 -> -x, 1 -> +x, 2k -> +e_k, 2k + 1 -> -e_k (k >= 1).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from uniplan.continuous._kernels import (
    ENTRY,
    INNER,
    _flat_index,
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
)
from uniplan.continuous._lazy import lazy_span

RUNNING, REACHED, BUDGET, DEPTH = 0, 1, 2, 3
FRONT, LAZY, DIRECT = 4, 5, 6  # the path of a segment (:func:`_segment`), or DEPTH
TABLE_MAX_POINTS = 1 << 22
#: Up to this many points a long segment's table is filled up front even where a lazy
#: table exists (it stays in the CPU caches; larger ones are filled lazily, on use).
TABLE_CACHED_POINTS = 1 << 17
TABLE_MAX_DIMENSION = 14  # uint16 cells: free, goal and one edge bit per axis
_FREE, _GOAL = 1, 2
_FILL_CHUNK = 256  # points tested per call when a table is filled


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
def _direct_points(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work):
    """:func:`_direct_steps` in the endpoint model (also called from Python)."""
    return _direct_steps(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, 0)


@njit(**INNER)
def _direct_segments(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work):
    return _direct_steps(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, 1)


@njit(cache=True, nogil=True, inline="always")
def _direct_span(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work):
    """Stages t0..t1-1 by direct tests of the segment model, ``keys`` grown as needed."""
    t, reached = t0, False
    while True:
        t, reached, count = _direct_segments(
            geo, fp, fs, ip, digits, t, t1, pos, step, e, keys, count, traj, work
        )
        if reached or t >= t1:
            return t, reached, keys, count
        keys = grow(keys)


@njit(cache=True, nogil=True, inline="always")
def _table_shape(geo, fp, fs, pos, step):
    """Per-axis index ranges of the coset lattice through pos covering the box (+1 pad)."""
    box = geo[0]
    d = pos.shape[0]
    first = np.empty(d, dtype=np.int64)
    size = np.empty(d, dtype=np.int64)
    stride = np.empty(d, dtype=np.int64)
    sz = step * fs[0]
    for k in range(d):
        xk = fp[0, k] + pos[k] * fs[0]
        a_lo = np.int64(np.floor((box[0, k] - xk) / sz)) - 1
        a_hi = np.int64(np.ceil((box[1, k] - xk) / sz)) + 1
        first[k] = a_lo
        size[k] = a_hi - a_lo + 1
    total = np.int64(1)
    for k in range(d - 1, -1, -1):
        stride[k] = total
        total *= size[k]
    return first, size, stride, total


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


@njit(**INNER)
def _fill_points(geo, fp, fs, pos, step, first, size, tab, work, xs, out):
    """The cells of a coset table: free, in the goal (endpoint model); the points are
    tested in chunks of the rows of ``xs`` by one call each."""
    isc, cur = work[4], work[5]
    d = pos.shape[0]
    for k in range(d):
        cur[k] = 0
    c = i = 0
    more = True
    while more:
        for k in range(d):
            xs[i, k] = fp[0, k] + (pos[k] + (cur[k] + first[k]) * step) * fs[0]
        more = _next_cell(cur, size)
        c, i = c + 1, i + 1
        if i == xs.shape[0] or not more:
            _free_points_into(geo, xs, i, out, isc)
            for j in range(i):
                if out[j]:
                    tab[c - i + j] = _FREE | (_GOAL if _in_goal(fp, fs, xs[j]) else 0)
            i = 0


@njit(**INNER)
def _fill_edges(geo, fp, fs, pos, step, first, size, stride, tab, work, xs, out):
    """Segment model: :func:`_fill_points`, then bit 4 << k of a free cell if the next
    cell on axis k is free and no obstacle meets the move between them."""
    _fill_points(geo, fp, fs, pos, step, first, size, tab, work, xs, out)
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


@njit(cache=True, nogil=True, inline="always")
def _visit_table(tab_seen, stride, base, p, keys, count):
    for c in range(tab_seen.shape[0]):
        if tab_seen[c]:
            _unflatten(c, stride, base, p)
            if 2 * (count + 1) > keys.shape[0]:
                keys = grow(keys)
            count = _insert(keys, count, p)
    return keys, count


@njit(**INNER)
def _table_steps(
    tab, seen, delta, mode, record, count_visited, digits, t0, t1, idx, stride, base, traj, e, p
):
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


@njit(cache=True, nogil=True, inline="always")
def _table_span(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, fill, mode):
    """Walk stages t0..t1-1 of one segment by table lookups."""
    record, count_visited = ip[3], ip[4]
    d = pos.shape[0]
    first, size, stride, total = _table_shape(geo, fp, fs, pos, step)
    tab = np.zeros(total, dtype=np.uint16)
    xs, out = fill
    if mode == 0:
        _fill_points(geo, fp, fs, pos, step, first, size, tab, work, xs, out)
    else:
        _fill_edges(geo, fp, fs, pos, step, first, size, stride, tab, work, xs, out)
    seen = np.zeros(total if count_visited else 0, dtype=np.uint8)
    delta = np.empty(2 * d, dtype=np.int64)
    for a in range(2 * d):
        delta[a] = _sign(a) * stride[a >> 1]
    idx = -_flat_index(first, stride)
    base = np.empty((3, d), dtype=np.int64)
    for k in range(d):  # not base[0, :] = pos: slice assignment compiles its error text
        base[0, k], base[1, k], base[2, k] = pos[k], first[k], step
    p = work[5]
    t, idx, reached = _table_steps(
        tab, seen, delta, mode, record, count_visited, digits, t0, t1, idx, stride, base, traj, e, p
    )
    keys, count = _visit_table(seen, stride, base, p, keys, count)
    _unflatten(idx, stride, base, pos)
    return t, reached, keys, count


@njit(cache=True, nogil=True, inline="always")
def _segment(box, fs, ip, seg_first, seg_exp, levels, n, k, left):
    """The segment of stage n + 1, searched from segment k on, and its path: (k, e, span,
    step, path), span its stages left (at most ``left``), path FRONT (a table filled up
    front), LAZY (level e's lazy table), DIRECT or DEPTH (e beyond the lattice depth).
    Plain Python too (``_segment.py_func``): it calls no other kernel."""
    depth_max, max_steps, d = ip[0], ip[1], box.shape[1]
    nseg = seg_first.shape[0]
    while k + 1 < nseg and seg_first[k + 1] <= n + 1:
        k += 1
    e = seg_exp[k]
    last = seg_first[k + 1] - 1 if k + 1 < nseg else max_steps
    span = min(min(last, max_steps) - n, left)
    step = np.int64(1) << max(depth_max - e, 0)
    pts = 1.0  # the points of the coset table (4 cells of pad per axis)
    for a in range(d):
        pts *= (box[1, a] - box[0, a]) / (step * fs[0]) + 4.0
    use_tables = ip[5] != 0 and d <= TABLE_MAX_DIMENSION
    lazy = use_tables and ip[2] == 0 and e < levels
    path = DIRECT
    if e > depth_max:
        path = DEPTH
    elif use_tables and pts <= TABLE_MAX_POINTS and 2.0 * pts <= span:
        path = FRONT if pts <= TABLE_CACHED_POINTS or not lazy else LAZY
    elif lazy:
        path = LAZY
    return k, e, span, step, path


@njit(**ENTRY)
def walk_segments(geo, fp, fs, ip, digits, seg_first, seg_exp, state, pos, keys, traj, lt):
    """:func:`walk_schedule` in the segment model: every segment of the chunk, by a table
    filled up front (path FRONT) or by direct tests. Returns ``keys``."""
    d = pos.shape[0]
    work = _scratch(d)
    fill = (np.empty((_FILL_CHUNK, d)), np.zeros(_FILL_CHUNK, dtype=np.uint8))
    n, k, count = state[2], state[4], state[6]
    outcome = RUNNING
    t = np.int64(0)  # not 0: a literal would compile every callee twice (Literal[int], int64)
    while t < digits.shape[0] and outcome == RUNNING:
        k, e, span, step, path = _segment(
            geo[0], fs, ip, seg_first, seg_exp, 0, n, k, digits.shape[0] - t
        )
        if path == DEPTH:
            outcome = DEPTH
            break
        if path == FRONT:
            t1, hit, keys, count = _table_span(
                geo, fp, fs, ip, digits, t, t + span, pos, step, e, keys, count, traj, work, fill, 1
            )
        else:
            t1, hit, keys, count = _direct_span(
                geo, fp, fs, ip, digits, t, t + span, pos, step, e, keys, count, traj, work
            )
        n += t1 - t
        t = t1
        if hit:
            outcome = REACHED
        elif n >= ip[1]:
            outcome = BUDGET
    state[2], state[4], state[6] = n, k, count
    state[5] = outcome
    state[7] += t
    return keys


@njit(**ENTRY)
def table_span_points(geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, fill):
    """:func:`_table_span` in the endpoint model: (t, reached, keys, count)."""
    return _table_span(
        geo, fp, fs, ip, digits, t0, t1, pos, step, e, keys, count, traj, work, fill, 0
    )


def _piece(kernel, more, geo, fp, fs, ip, digits, t, piece, state, pos, keys, traj, work):
    """Walk the stages of segment k (level e) left in this chunk from stage t by a span
    kernel (its last arguments ``more``), ``piece`` = (k, e, span, step); returns
    ``keys``. The lazy and direct kernels stop early when keys must grow."""
    k, e, span, step = piece
    count, t1 = int(state[6]), t
    while True:
        args = (geo, fp, fs, ip, digits, t1, t + span, pos, step, e, keys, count, traj, work)
        if kernel is table_span_points:
            t1, hit, keys, count = kernel(*args, *more)
        else:
            t1, hit, count = kernel(*args, *more)
        if hit or t1 >= t + span:
            break
        keys = grow(keys)
    state[2] += t1 - t
    state[4], state[6], state[7] = k, count, state[7] + t1 - t
    if hit:
        state[5] = REACHED
    elif state[2] >= ip[1]:
        state[5] = BUDGET
    return keys


def walk_schedule(geo, fp, fs, ip, digits, seg_first, seg_exp, state, pos, keys, traj, lt):
    """Advance a scale-free or fixed plan over a digit chunk (``state``, ``pos`` and the
    returned ``keys`` carry on). Stage n (1-based) uses the step 2^(M - e) lattice units,
    e = seg_exp[k] for the last segment k with seg_first[k] <= n, and the direction of
    its digit; each segment takes the path of :func:`_segment`, and every path gives the
    direct tests' results. The segment model walks in :func:`walk_segments`; the endpoint
    model segment by segment from here (a few dozen per run), by :func:`table_span_points`,
    :func:`lazy_span` or :func:`_direct_points`, each compiled when a run first takes it.
    """
    if ip[2] == 1:
        return walk_segments(
            geo, fp, fs, ip, digits, seg_first, seg_exp, state, pos, keys, traj, lt
        )
    d, levels, done = pos.shape[0], lt[1].shape[0], int(state[7])
    work = _scratch.py_func(d)  # in Python: _scratch would compile (with NRT) to be called
    fill = (np.empty((_FILL_CHUNK, d)), np.zeros(_FILL_CHUNK, dtype=np.uint8))
    kernels = {FRONT: (table_span_points, (fill,)), DIRECT: (_direct_points, ()),
               LAZY: (lazy_span, (lt, np.empty(2 * d, dtype=np.int64)))}  # fmt: skip
    while state[5] == RUNNING and int(state[7]) - done < digits.shape[0]:
        t = int(state[7]) - done
        *piece, path = _segment.py_func(
            geo[0], fs, ip, seg_first, seg_exp, levels, state[2], state[4], digits.shape[0] - t
        )
        if path == DEPTH:
            state[4], state[5] = piece[0], DEPTH
        else:
            kernel, more = kernels[path]
            keys = _piece(
                kernel, more, geo, fp, fs, ip, digits, t, piece, state, pos, keys, traj, work
            )
    return keys
