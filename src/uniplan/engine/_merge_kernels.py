"""Private numba kernels of the merging study engine (see ``_merging.py``).

Same absorbing compiled table and lockstep scheme as ``_kernels.advance_trials``
(goal tested once per block of steps, the block replayed for the walker that entered
X_G), plus:

* ``last[t * stride + x]`` = the last *interval* in which trial t stood on x, 0 for
  never (instead of a byte map): interval I covers the absolute positions
  ((I-1)K, IK], stored relative to the trial's first interval (+1). A walker never
  crosses an interval boundary inside the lockstep loop, so the value it writes is a
  per-slot constant held in a register (eight more live values than the independent
  engine's single mark 1: about 15% per step, measured). Merges happen at
  interval boundaries, so visited sets can be cut exactly there;
* every K-th absolute digit position a trial records its row in ``rec[t, c]`` (for its
  first C checkpoints) and compares its row with the record of a later trial at the
  same position; equal rows mean equal futures, and the trial stops as *merged*.

A record is written once by the trial that owns it; a reader sees either 0 (not yet
written: no merge) or the final value, so thread timing can only cause missed merges,
never a wrong result.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from uniplan.engine._kernels import _goal_entry, _lockstep_marks

U0 = np.uint64(0)
U1 = np.uint64(1)
SLOTS = 8
MERGED = 3


@njit(cache=True)
def _merge_target(t, p, row, K, rec, rec_first, target, into, mpos):
    """A later trial standing on ``row`` at absolute position p (its own path), or -1."""
    k = target[t]
    n_rec = rec.shape[1]
    for _ in range(64):
        if k < 0 or p < rec_first[k]:
            return -1
        if into[k] >= 0 and mpos[k] <= p:  # k had merged: its future is into[k]'s
            k = into[k]
            continue
        c = (p - rec_first[k]) // K
        if c >= n_rec:
            return -1
        v = rec[k, c]
        return k if v == row else -1
    return -1


@njit(cache=True)
def _fill(k, queue, nxt, st, w0, wend, K, sl):
    """Next runnable trial of the queue into slot k (or park the slot)."""
    status, pos, end, rows = st[0], st[1], st[2], st[3]
    s_t, s_r, s_q, s_lim, s_chk = sl[0], sl[1], sl[2], sl[3], sl[4]
    while nxt < queue.size:
        t = queue[nxt]
        nxt += 1
        if status[t] == 0 and w0 <= pos[t] < wend:
            s_t[k] = t
            s_r[k] = np.uint64(rows[t])
            s_q[k] = np.uint64(pos[t] - w0)
            s_lim[k] = np.uint64(min(end[t], wend) - w0)
            p = pos[t]
            s_chk[k] = np.uint64(((p + K - 1) // K) * K - w0) if K > 0 else s_lim[k]
            return nxt
    s_t[k] = -1
    s_r[k] = U0
    s_q[k] = U0
    s_lim[k] = np.uint64(0xFFFFFFFFFFFFFFFF)
    s_chk[k] = s_lim[k]
    return nxt


@njit(cache=True)
def _checkpoint(t, p, row, K, mg):
    """Record trial t's row at checkpoint p; True when it merges into a later trial."""
    rec, rec_first, target, into, mpos = mg[0], mg[1], mg[2], mg[3], mg[4]
    c = (p - rec_first[t]) // K
    if c < rec.shape[1]:
        rec[t, c] = row
    k = _merge_target(t, p, row, K, rec, rec_first, target, into, mpos)
    if k < 0:
        return False
    mpos[t] = p
    into[t] = k
    return True


@njit(cache=True)
def _merge_task(table, sh, goal_row, digits, w0, st, last, stride, queue, K, mg):
    """The trials of ``queue`` through the window, eight in lockstep, merging if K > 0."""
    if queue.size == 0:
        return
    status, pos, end, rows = st[0], st[1], st[2], st[3]
    g, s = np.uint64(goal_row), np.uint64(sh)
    wend = w0 + digits.size
    sl = (
        np.full(SLOTS, -1, np.int64),
        np.zeros(SLOTS, np.uint64),
        np.zeros(SLOTS, np.uint64),
        np.zeros(SLOTS, np.uint64),
        np.zeros(SLOTS, np.uint64),
    )
    s_t, s_r, s_q, s_lim, s_chk = sl[0], sl[1], sl[2], sl[3], sl[4]
    s_b = np.zeros(SLOTS, np.uint64)
    s_rb = np.zeros(SLOTS, np.uint64)
    park = np.uint64(queue[0]) * np.uint64(stride)
    nxt = 0
    for k in range(SLOTS):
        nxt = _fill(k, queue, nxt, st, w0, wend, K, sl)
    s_v = np.ones(SLOTS, last.dtype)
    rec_first = mg[1]
    while (s_t >= 0).any():
        n = min((s_lim - s_q).min(), (s_chk - s_q).min())
        for k in range(SLOTS):
            t = s_t[k]
            s_b[k] = np.uint64(t) * np.uint64(stride) if t >= 0 else park
            if t >= 0 and K > 0:  # interval of the positions up to the next checkpoint
                s_v[k] = (w0 + np.int64(s_chk[k])) // K - rec_first[t] // K + 1
            else:
                s_v[k] = 1
        j, jb = _lockstep_marks(table, s, g, digits, last, s_r, s_q, s_b, s_v, n, s_rb)
        for k in range(SLOTS):
            t = s_t[k]
            if t < 0:
                continue
            hit = s_r[k] >= g
            s_q[k] += _goal_entry(table, g, digits, s_rb[k], s_q[k], jb, j) if hit else j
            p = w0 + np.int64(s_q[k])
            done = False
            if hit:
                status[t] = 1
                done = True
            elif K > 0 and s_q[k] == s_chk[k] and p < end[t]:
                if _checkpoint(t, p, s_r[k], K, mg):
                    status[t] = MERGED
                    done = True
                else:
                    s_chk[k] += np.uint64(K)
            if not done and s_q[k] == s_lim[k]:
                done = True
                if p == end[t]:
                    status[t] = 2
            if done:
                rows[t] = s_r[k]
                pos[t] = p
                nxt = _fill(k, queue, nxt, st, w0, wend, K, sl)


@njit(parallel=True, cache=True)
def advance_merging(table, sh, goal_row, digits, w0, st, last, stride, tasks, K, mg):
    """Advance trials through the window ``[w0, w0 + digits.size)`` (see module doc).

    ``st = (status, pos, end, rows)``; ``mg = (rec, rec_first, target, into,
    mpos)``; ``K = 0`` disables checkpoints (plain independent trials). Status 3 means
    merged into trial ``into[t]`` at position ``mpos[t]``.
    """
    for i in prange(tasks.shape[0]):
        row = tasks[i]
        m = 0
        while m < row.size and row[m] >= 0:
            m += 1
        _merge_task(table, sh, goal_row, digits, w0, st, last, stride, row[:m], K, mg)


@njit(cache=True)
def resolve_merges(order, status, into, mpos, pos, rec_first, K, max_steps, offsets, last,
                   stride, comp):  # fmt: skip
    """Give merged trials the fate of their target (latest offsets first).

    A merged trial t (status 3) whose target reached X_G at position P within t's budget
    becomes reached at P; its composite row ``comp[t]`` (absolute last-visit interval,
    -1 never; int32) is the target's for intervals after the merge position ``mpos[t]`` and its
    own before. Otherwise t goes back to running (status 0) to be continued without
    merging. ``comp`` rows of ended trials come from their own ``last`` maps. Returns
    visited counts (0 for the trials sent back).
    """
    n = order.size
    visited = np.zeros(status.size, np.int64)
    for idx in range(n - 1, -1, -1):
        t = order[idx]
        base = t * stride
        first = rec_first[t] // K - 1  # own relative interval v -> absolute first + v
        if status[t] == MERGED:
            k = into[t]
            if status[k] != 1 or pos[k] - offsets[t] > max_steps:
                status[t] = 0
                into[t] = -1
                continue
            status[t] = 1
            pos[t] = pos[k]
            cut = mpos[t] // K  # the target's states after the merge position
            for x in range(1, stride):
                ck = comp[k, x]
                own = np.int64(last[base + x])
                comp[t, x] = ck if ck > cut else (first + own if own > 0 else -1)
        elif status[t] != 0:
            for x in range(1, stride):
                own = np.int64(last[base + x])
                comp[t, x] = first + own if own > 0 else -1
        count = 0
        for x in range(1, stride):
            if comp[t, x] >= 0:
                count += 1
        visited[t] = count
    return visited
