"""Private numba kernels of :mod:`uniplan.analysis.sync_exact` (no validation).

A subset S of the n states is a row of ``w = ceil(n / 64)`` uint64 words, state x being
bit ``x & 63`` of word ``x >> 6``; a level is a C-contiguous (count, w) array. ``table``
is the (n, k) int64 transition table f. Every kernel has a slow reference in
``tests/naive_sync.py`` and a test comparing the two.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def images(table, sets):
    """Row ``a * count + i`` of the result is S_i . a = {f(x, a) : x in S_i}."""
    count, w = sets.shape
    n, k = table.shape
    out = np.zeros((count * k, w), dtype=np.uint64)
    one = np.uint64(1)
    for i in range(count):
        for x in range(n):
            if (sets[i, x >> 6] >> np.uint64(x & 63)) & one:
                for a in range(k):
                    y = table[x, a]
                    out[a * count + i, y >> 6] |= one << np.uint64(y & 63)
    return out


@njit(cache=True)
def preimages(table, sets):
    """Row ``a * count + i`` of the result is S_i . a^-1 = {x : f(x, a) in S_i}."""
    count, w = sets.shape
    n, k = table.shape
    out = np.zeros((count * k, w), dtype=np.uint64)
    one = np.uint64(1)
    for i in range(count):
        for a in range(k):
            row = a * count + i
            for x in range(n):
                y = table[x, a]
                if (sets[i, y >> 6] >> np.uint64(y & 63)) & one:
                    out[row, x >> 6] |= one << np.uint64(x & 63)
    return out


@njit(cache=True)
def columns(sets, n):
    """The transposed index of a level: bit r of ``cols[x, r >> 6]`` is set when row r
    of ``sets`` contains state x, so the rows containing all of a set F are the AND of
    F's columns, 64 rows a word."""
    count = sets.shape[0]
    cols = np.zeros((n, max(1, (count + 63) >> 6)), dtype=np.uint64)
    one = np.uint64(1)
    for r in range(count):
        for x in range(n):
            if (sets[r, x >> 6] >> np.uint64(x & 63)) & one:
                cols[x, r >> 6] |= one << np.uint64(r & 63)
    return cols


@njit(cache=True)
def _members(sets, i, n, order, buf):
    """The states of row i, rarest first (``order`` lists all states by rarity)."""
    m = 0
    one = np.uint64(1)
    for t in range(n):
        x = order[t]
        if (sets[i, x >> 6] >> np.uint64(x & 63)) & one:
            buf[m] = x
            m += 1
    return m


@njit(cache=True)
def summary(cols):
    """The block index of a column index: bit b of ``sb[x, s]`` is set when block
    ``s * 64 + b`` of column x (64 rows) holds some row containing x."""
    n, nblk = cols.shape
    sb = np.zeros((n, max(1, (nblk + 63) >> 6)), dtype=np.uint64)
    one = np.uint64(1)
    for x in range(n):
        for blk in range(nblk):
            if cols[x, blk]:
                sb[x, blk >> 6] |= one << np.uint64(blk & 63)
    return sb


@njit(cache=True)
def _rarity(cols):
    """The states ordered by how few rows contain them (rarest first)."""
    n = cols.shape[0]
    count = np.zeros(n, dtype=np.int64)
    for x in range(n):
        for c in range(cols.shape[1]):
            v = cols[x, c]
            while v:
                v &= v - np.uint64(1)
                count[x] += 1
    return np.argsort(count)


@njit(cache=True)
def popcounts(sets):
    """|S_i| for every row."""
    out = np.zeros(sets.shape[0], dtype=np.int64)
    for i in range(sets.shape[0]):
        for c in range(sets.shape[1]):
            v = sets[i, c]
            while v:
                v &= v - np.uint64(1)
                out[i] += 1
    return out


@njit(cache=True)
def containment(small, big, want, same, limit):
    """Subset queries small[i] <= big[j] for j < limit[i], through the column index of
    ``big``.

    ``want`` 0: the first pair (i, j) as ``[i, j]`` ([-1, -1] if none); 1: per row of
    ``small``, whether it is contained in some row of ``big``; 2: per row of ``big``,
    whether it contains some row of ``small``. ``same``: small and big are one array of
    distinct rows and a row is never its own witness. ``limit``: with ``big`` sorted by
    size, largest first, the rows no smaller than small[i] (the only candidates), else
    ``big.shape[0]``. Per row of ``small`` the block index (:func:`summary`) is ANDed
    first, 4096 rows a word, so that only the blocks holding a row with all of its
    states are scanned word by word.
    """
    n = small.shape[1] * 64
    cols = columns(big, n)
    sb = summary(cols)
    order = _rarity(cols)
    buf = np.empty(n, dtype=np.int64)
    size = 2 if want == 0 else (big.shape[0] if want == 2 else small.shape[0])
    out = np.zeros(size, dtype=np.int64)
    if want == 0:
        out[:] = -1
    if big.shape[0] == 0:
        return out
    full = np.uint64(0xFFFFFFFFFFFFFFFF)
    one = np.uint64(1)
    nbig = big.shape[0]
    # (an empty row of small ANDs nothing: the masks keep it to the candidate rows)
    for i in range(small.shape[0]):
        lim = min(limit[i], nbig)
        if lim <= 0:
            continue
        m = _members(small, i, n, order, buf)
        done = False
        nb = (lim + 63) >> 6  # blocks of candidate rows
        lim_row = full if lim & 63 == 0 else (one << np.uint64(lim & 63)) - one
        lim_blk = full if nb & 63 == 0 else (one << np.uint64(nb & 63)) - one
        for s in range((nb + 63) >> 6):
            cand = lim_blk if s == (nb - 1) >> 6 else full
            for t in range(m):
                cand &= sb[buf[t], s]
                if cand == 0:
                    break
            while cand:
                b = 0
                while not (cand >> np.uint64(b)) & one:
                    b += 1
                cand &= ~(one << np.uint64(b))
                blk = s * 64 + b
                acc = lim_row if blk == nb - 1 else full
                if same and blk == i >> 6:
                    acc &= ~(one << np.uint64(i & 63))
                for t in range(m):
                    acc &= cols[buf[t], blk]
                    if acc == 0:
                        break
                if acc == 0:
                    continue
                if want == 1:
                    out[i] = 1
                    done = True
                    break
                for r in range(64):
                    if (acc >> np.uint64(r)) & one:
                        if want == 0:
                            out[0] = i
                            out[1] = blk * 64 + r
                            return out
                        out[blk * 64 + r] = 1
            if done:
                break
    return out


@njit(cache=True)
def _preimage_lists(table):
    """CSR lists of preimages: the x with f(x, a) = p are pre[a, start[a, p]:start[a, p + 1]]."""
    n, k = table.shape
    start = np.zeros((k, n + 1), dtype=np.int64)
    for a in range(k):
        for x in range(n):
            start[a, table[x, a] + 1] += 1
        for p in range(n):
            start[a, p + 1] += start[a, p]
    pre = np.zeros((k, n), dtype=np.int64)
    fill = start[:, :n].copy()
    for a in range(k):
        for x in range(n):
            p = table[x, a]
            pre[a, fill[a, p]] = x
            fill[a, p] += 1
    return start, pre


@njit(cache=True)
def pair_distances(table):
    """d2[x, y]: the length of a shortest word merging x and y (-1: none), by one
    backward breadth-first search over the n^2 ordered pairs from the diagonal."""
    n, k = table.shape
    start, pre = _preimage_lists(table)
    dist = np.full((n, n), -1, dtype=np.int64)
    queue = np.empty(n * n, dtype=np.int64)
    tail = 0
    for p in range(n):
        dist[p, p] = 0
        queue[tail] = p * n + p
        tail += 1
    head = 0
    while head < tail:
        p, q = divmod(queue[head], n)
        head += 1
        for a in range(k):
            for i in range(start[a, p], start[a, p + 1]):
                x = pre[a, i]
                for j in range(start[a, q], start[a, q + 1]):
                    y = pre[a, j]
                    if dist[x, y] < 0:
                        dist[x, y] = dist[p, q] + 1
                        queue[tail] = x * n + y
                        tail += 1
    return dist


@njit(cache=True)
def pair_bounds(sets, d2, cap):
    """Per row S_i, min(cap[i], max over pairs {x, y} of S_i of d2[x, y]): a lower bound
    on the length of any word synchronizing S_i (the scan stops once cap[i] is reached;
    a pair that never merges counts as cap[i])."""
    count = sets.shape[0]
    n = d2.shape[0]
    out = np.zeros(count, dtype=np.int64)
    buf = np.empty(n, dtype=np.int64)
    one = np.uint64(1)
    for i in range(count):
        m = 0
        for x in range(n):
            if (sets[i, x >> 6] >> np.uint64(x & 63)) & one:
                buf[m] = x
                m += 1
        best = 0
        for s in range(m):
            row = d2[buf[s]]
            for t in range(s + 1, m):
                v = row[buf[t]]
                if v < 0 or v > best:
                    best = cap[i] if v < 0 else v
            if best >= cap[i]:
                best = cap[i]
                break
        out[i] = best
    return out


@njit(cache=True)
def triple_distances(table):
    """d3[(x * n + y) * n + z]: the length of a shortest word merging x, y and z (-1:
    none; int16), by one backward breadth-first search over the n^3 ordered triples."""
    n, k = table.shape
    start, pre = _preimage_lists(table)
    dist = np.full(n * n * n, -1, dtype=np.int16)
    queue = np.empty(n * n * n, dtype=np.int32)  # n <= 256: n^3 < 2^31
    tail = 0
    for p in range(n):
        dist[(p * n + p) * n + p] = 0
        queue[tail] = (p * n + p) * n + p
        tail += 1
    head = 0
    while head < tail:
        c = np.int64(queue[head])
        head += 1
        pq, r = divmod(c, n)
        p, q = divmod(pq, n)
        for a in range(k):
            for i in range(start[a, p], start[a, p + 1]):
                x = pre[a, i]
                for j in range(start[a, q], start[a, q + 1]):
                    y = pre[a, j]
                    for m in range(start[a, r], start[a, r + 1]):
                        cc = (x * n + y) * n + pre[a, m]
                        if dist[cc] < 0:
                            dist[cc] = dist[c] + 1
                            queue[tail] = cc
                            tail += 1
    return dist


@njit(cache=True)
def triple_bounds(sets, d2, d3, cap):
    """Per row S_i, min(cap[i], max(d2 of the first pair {x, y} of S_i with the largest
    d2, max over z in S_i of d3[x, y, z])): a lower bound on the length of any word
    synchronizing S_i, as every word doing so merges x, y and z (every pair merges:
    no -1 in d2 or d3)."""
    count = sets.shape[0]
    n = d2.shape[0]
    out = np.zeros(count, dtype=np.int64)
    buf = np.empty(n, dtype=np.int64)
    one = np.uint64(1)
    for i in range(count):
        m = 0
        for x in range(n):
            if (sets[i, x >> 6] >> np.uint64(x & 63)) & one:
                buf[m] = x
                m += 1
        best, bx, by = 0, 0, 0
        if m < 2:
            continue
        for s in range(m):
            for t in range(s + 1, m):
                v = d2[buf[s], buf[t]]
                if v > best:
                    best, bx, by = v, buf[s], buf[t]
        base = (bx * n + by) * n
        for t in range(m):
            if best >= cap[i]:
                break
            v = np.int64(d3[base + buf[t]])
            if v > best:
                best = v
        out[i] = min(best, cap[i])
    return out
