"""Private numba kernels of :mod:`uniplan.continuous.distinct` (array in, array out)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def drop_repeats(rows, d, first, lo, hi):
    """(the first d columns of ``rows``, any layout, without the rows equal to the row
    before them, as columns (d, m); the OR of their p_k - first_k), lo and hi widened to
    them in place (a pass per column: vectorised)."""
    out = np.empty((d, rows.shape[0]), dtype=np.int64)
    m, bits = 0, np.int64(0)
    for t in range(rows.shape[0]):
        same = t > 0
        for k in range(d):
            v = out[k, m] = rows[t, k]
            same &= v == rows[max(t - 1, 0), k]
        m += not same
    for k in range(d):
        a, b, f, column = lo[k], hi[k], first[k], out[k]
        for t in range(m):
            a, b, bits = min(a, column[t]), max(b, column[t]), bits | (column[t] - f)
        lo[k], hi[k] = a, b
    return out[:, :m], bits


@njit(cache=True, nogil=True)
def pack(points, lo, shift, offsets):
    """One int64 key per point (column of the (d, n) ``points``): ((p_k - lo_k) >> shift)
    << offsets_k, summed."""
    keys = np.zeros(points.shape[1], dtype=np.int64)
    for k in range(points.shape[0]):
        for t in range(points.shape[1]):
            keys[t] |= ((points[k, t] - lo[k]) >> shift) << offsets[k]
    return keys


@njit(cache=True, nogil=True)
def unpack(keys, lo, shift, offsets, widths):
    """The points (d, n) of the keys (the inverse of :func:`pack`)."""
    out = np.empty((lo.shape[0], keys.shape[0]), dtype=np.int64)
    for k in range(lo.shape[0]):
        for t in range(keys.shape[0]):
            out[k, t] = (((keys[t] >> offsets[k]) & ((1 << widths[k]) - 1)) << shift) + lo[k]
    return out


@njit(cache=True, nogil=True)
def merge_distinct(a, b):
    """The sorted distinct values of the sorted arrays a and b."""
    out = np.empty(a.shape[0] + b.shape[0], dtype=np.int64)
    i = j = m = 0
    while i < a.shape[0] or j < b.shape[0]:
        take_a = j == b.shape[0] or (i < a.shape[0] and a[i] <= b[j])
        v = a[i] if take_a else b[j]
        i, j = i + take_a, j + (not take_a)
        out[m] = v
        m += m == 0 or out[m - 1] != v
    return out[:m]
