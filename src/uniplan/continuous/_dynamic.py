"""Private numba kernels of the dynamic step plan and of ``bump-halve`` (conventions 9, 11).

Dynamic plan: iteration k reads two base-2d digits: alpha_(2k) picks the direction and
the robot moves by 2^(M - depth) lattice units; alpha_(2k+1) = 2d - 1 increments the
depth (halves the step) up to the cap ``ip[6]`` (M + 1 without a cap: the next step then
ends the run with DEPTH), any other digit decrements it, never below 0 (the step never
exceeds s0). The block-table walks serve the uncapped plan only (the clamp in their loop
cost 12 % of their speed): ``dynamic:depth=M`` runs by direct tests. ``bump-halve``:
one digit per step for the direction; a blocked move increments the depth, a free one
decrements it (never below 0). Array layouts as in
:mod:`uniplan.continuous._walks`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from uniplan.continuous._blocks import _resolve
from uniplan.continuous._kernels import _insert, _record, _try_move, grow
from uniplan.continuous._walks import (
    BUDGET,
    DEPTH,
    REACHED,
    RUNNING,
    _in_goal,
    _point_of,
    _scratch,
    _sign,
)


@njit(cache=True, nogil=True, _nrt=False)
def _dynamic_steps(geo, fp, fs, ip, digits, t, pos, n, dep, keys, count, traj, work, per):
    """Direct-test steps of the dynamic plan (``per`` = 2 digits per step: direction,
    then size) or of ``bump-halve`` (``per`` = 1: a bump halves, a free move doubles)."""
    x, xc, lo, hi, isc, _ = work
    d = pos.shape[0]
    halve = 2 * d - 1
    depth_max, max_steps, mode, record, count_visited = ip[0], ip[1], ip[2], ip[3], ip[4]
    cap = ip[6]
    limit = keys.shape[0] // 2 - 1
    _point_of(fp, fs, pos, xc)
    _point_of(fp, fs, pos, x)
    outcome = RUNNING
    while t + per - 1 < digits.shape[0] and outcome == RUNNING and count < limit:
        if dep > depth_max:
            outcome = DEPTH
            break
        step = np.int64(1) << (depth_max - dep)
        ok = _try_move(geo, fp, fs, mode, pos, digits[t], step, x, xc, lo, hi, isc)
        n += 1
        if ok:
            if count_visited:
                count = _insert(keys, count, pos)
            if _in_goal(fp, fs, x):
                outcome = REACHED
        if record:
            _record(traj, t // per, pos, dep)
        if per == 2:
            dep = min(dep + 1, cap) if digits[t + 1] == halve else max(dep - 1, 0)
        else:
            dep = max(dep - 1, 0) if ok else dep + 1
        t += per
        if outcome == RUNNING and n >= max_steps:
            outcome = BUDGET
    return t, n, dep, count, outcome


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _ends(lines, base, lo, hi):
    """(not FREE, BLOCKED): the masks of bits lo ... hi in the first and the last of
    their words from ``base`` on, branch free."""
    ones, six, one = ~np.uint64(0), np.uint64(6), np.uint64(1)
    u, v = base + np.uint64(2) * (lo >> six), base + np.uint64(2) * (hi >> six)
    tail = ones >> (np.uint64(63) - (hi & np.uint64(63)))
    head = (ones << (lo & np.uint64(63))) & (tail | (np.uint64(0) - np.uint64(v > u)))
    tail &= np.uint64(0) - np.uint64(v > u)
    busy = (~lines[u] & head) | (~lines[v] & tail)
    return busy, (lines[u + one] & head) | (lines[v + one] & tail)


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _line_class(lines, row, lo, hi, k):
    """1 if blocks lo ... hi of layout ``row`` // (d + 2) of the line bits
    (:func:`uniplan.continuous._blocks.line_bits`) are all FREE, 0 if one is BLOCKED,
    else 2: the end words, and for a move of k > 64 blocks (known before the table's
    answer: a predicted branch) the words between them by their bits (the loop: more
    than two words of those, k >= 2^12)."""
    six, two, one = np.uint64(6), np.uint64(2), np.uint64(1)
    base, top = lines[row], lines[row + one]
    busy, hit = _ends(lines, base, lo, hi)
    if k > 64:
        first, last = (lo >> six) + one, max(hi >> six, (lo >> six) + one) - one
        b, h = _ends(lines, top, min(first, last), last)
        some = np.uint64(0) - np.uint64(last >= first)  # words between the ends
        busy, hit = busy | (b & some), hit | (h & some)
        for w in range(top + two * (first >> six) + two, top + two * (last >> six), two):
            busy, hit = busy | ~lines[w], hit | lines[w + one]
    return np.int64(busy == 0) + 2 * np.int64((busy != 0) & (hit == 0))


@njit(cache=True, nogil=True, _nrt=False, inline="always")
def _segment_class(lines, at, d, axi, db, inside):
    """(f, end FREE): the line bits' answer to the move of db blocks along axis axi from
    the blocks ``at`` (:func:`_line_class`; 0 out of the box), and whether its end block
    is FREE (then the end point is free)."""
    lo = np.uint64((at[np.uint64(axi)] + min(db, 0)) & inside)  # out of the box: from bit 0 on
    row = np.uint64((d + 2) * axi + d)
    f = _line_class(lines, row, lo, lo + np.uint64(abs(db) & inside), abs(db)) & inside
    end_free = False
    if f >= 2:
        end = np.uint64(at[np.uint64(axi)] + db)
        word = lines[lines[row] + np.uint64(2) * (end >> np.uint64(6))]
        end_free = ((word >> (end & np.uint64(63))) & np.uint64(1)) != 0
    return f, end_free


@njit(cache=True, nogil=True, _nrt=False)
def _block_walk(geo, fp, fs, ip, digits, state, pos, traj, work, bt, record, segment):
    """The walk through the block table (:mod:`uniplan.continuous._blocks`), endpoint or
    (``segment``) segment model; the results of :func:`_dynamic_steps` without the
    visited set, written to ``state``.

    Compiled per literal ``segment`` (0 endpoint model; segment model: d = 2, 3, or 1 for
    any d): each model's walk has no trace of the other, the loops over the axes of d =
    2, 3 are unrolled. ``at[k]``: the current block's bit in layout k of the line bits.
    Array indices are uint64 (known >= 0): numba then skips its negative-index fix-up.
    """
    at = work[5]
    tab, tbl, lb, geom, lines = bt
    d = segment if segment > 1 else pos.shape[0]
    depth_max, max_steps = ip[0], ip[1]
    n, dep = state[2], state[3]
    sh, j = geom[0, 0], geom[0, 1]
    halve, width = 2 * d - 1, 4 * d
    c = np.int64(0)
    for k in range(d):
        c += ((pos[k] >> sh) - geom[1, k]) * geom[2, k]
        at[k] = 0
        for m in range(d if segment else 0):
            at[k] += ((pos[m] >> sh) - geom[1, m]) * np.int64(lines[(d + 2) * k + m])
    iters = min(digits.shape[0] // 2, max_steps - n)
    outcome, it = RUNNING, 0
    while it < iters:
        a = digits[np.uint64(2 * it)]
        axi = np.int64(a >> 1)
        ax = np.uint64(axi)
        if dep <= j:
            row = np.uint64(dep * width + 2 * np.int64(a))
            dc = tbl[row]
            st = tbl[row + np.uint64(1)]
        else:
            if dep > depth_max:
                outcome = DEPTH
                break
            st = _sign(a) << (depth_max - dep)
            dc = (((pos[ax] + st) >> sh) - (pos[ax] >> sh)) * geom[2, ax]
        npa = pos[ax] + st
        two = np.uint64(2) * ax
        inside = ~(((npa - lb[two]) | (lb[two + np.uint64(1)] - npa)) >> 63)  # -1 or 0
        db = (npa >> sh) - (pos[ax] >> sh)
        end_free = False
        if segment:
            f, end_free = _segment_class(lines, at, d, axi, db, inside)
        else:
            block = np.uint64(c + (dc & inside))
            word = tab[block >> np.uint64(5)] >> ((block & np.uint64(31)) << np.uint64(1))
            f = np.int64(word & np.uint64(3)) & inside
        if f >= 2:
            f = _resolve(geo, fp, fs, pos, ax, npa, work, segment, end_free)
            if f == 2:
                outcome = REACHED
                f = 1
        m = -f
        pos[ax] += st & m
        c += dc & m
        for k in range(d if segment else 0):
            at[k] += (db * np.int64(lines[(d + 2) * k + axi])) & m
        if record:
            _record(traj, it, pos, dep)
        dep = max(dep + 2 * np.int64(digits[np.uint64(2 * it + 1)] == halve) - 1, 0)
        it += 1
        if outcome == REACHED:
            break
    n += it
    if outcome == RUNNING and n >= max_steps:
        outcome = BUDGET
    state[2], state[3], state[5] = n, dep, outcome
    state[7] += 2 * it


@njit(cache=True, nogil=True)
def walk_dynamic_blocks(geo, fp, fs, ip, digits, state, pos, traj, bt, record):
    """:func:`walk_dynamic` through the block table ``bt`` (endpoint model, no visited set),
    the rows (p, depth) into ``traj`` if ``record``; a run compiles only its model's walk."""
    _block_walk(geo, fp, fs, ip, digits, state, pos, traj, _scratch(pos.shape[0]), bt, record, 0)


@njit(cache=True, nogil=True)
def _segments(geo, fp, fs, ip, digits, state, pos, traj, bt, record):
    _block_walk(geo, fp, fs, ip, digits, state, pos, traj, _scratch(pos.shape[0]), bt, record, 1)


@njit(cache=True, nogil=True)
def _segments_2(geo, fp, fs, ip, digits, state, pos, traj, bt, record):
    _block_walk(geo, fp, fs, ip, digits, state, pos, traj, _scratch(2), bt, record, 2)


@njit(cache=True, nogil=True)
def _segments_3(geo, fp, fs, ip, digits, state, pos, traj, bt, record):
    _block_walk(geo, fp, fs, ip, digits, state, pos, traj, _scratch(3), bt, record, 3)


def walk_dynamic_segments(geo, fp, fs, ip, digits, state, pos, traj, bt, record):
    """:func:`walk_dynamic_blocks` in the segment model: the kernel of d = 2, 3 or d > 3."""
    walk = (_segments_2, _segments_3)[pos.shape[0] - 2] if pos.shape[0] < 4 else _segments
    walk(geo, fp, fs, ip, digits, state, pos, traj, bt, record)


@njit(cache=True, nogil=True)
def walk_dynamic(geo, fp, fs, ip, digits, state, pos, keys, traj, per):
    """Advance the dynamic step plan (``per`` = 2) or ``bump-halve`` (``per`` = 1) over a
    chunk of digits by direct tests; returns ``keys`` (:func:`walk_dynamic_blocks` walks
    the dynamic plan through a block table)."""
    work = _scratch(pos.shape[0])
    n, dep, count = state[2], state[3], state[6]
    t = np.int64(0)  # a literal 0 would compile _dynamic_steps twice
    while True:
        t, n, dep, count, outcome = _dynamic_steps(
            geo, fp, fs, ip, digits, t, pos, n, dep, keys, count, traj, work, per
        )
        if outcome != RUNNING or t + per - 1 >= digits.shape[0]:
            break
        keys = grow(keys)
    state[2], state[3], state[6] = n, dep, count
    state[5] = outcome
    state[7] += t
    return keys
