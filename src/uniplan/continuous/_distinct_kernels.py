"""Private numba kernels of :mod:`uniplan.continuous.distinct` (array in, array out)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def drop_repeats(rows, d):
    """The first d columns of ``rows`` without rows equal to the row before them."""
    out = np.empty((rows.shape[0], d), dtype=np.int64)
    m = 0
    for t in range(rows.shape[0]):
        same = m > 0
        for k in range(d):
            same = same and rows[t, k] == out[m - 1, k]
        if not same:
            for k in range(d):
                out[m, k] = rows[t, k]
            m += 1
    return out[:m]


@njit(cache=True, nogil=True)
def key_layout(points):
    """(lo, shift, widths): the smallest coordinates, the common power of two of
    points - lo, and the bits of each coordinate's range after that shift."""
    n, d = points.shape
    lo = points[0].copy()
    hi = points[0].copy()
    for t in range(n):
        for k in range(d):
            lo[k] = min(lo[k], points[t, k])
            hi[k] = max(hi[k], points[t, k])
    bits = np.int64(0)
    for t in range(n):
        for k in range(d):
            bits |= points[t, k] - lo[k]
    shift = 0
    while bits != 0 and (bits >> shift) & 1 == 0:
        shift += 1
    widths = np.zeros(d, dtype=np.int64)
    for k in range(d):
        r = (hi[k] - lo[k]) >> shift
        while r >> widths[k]:
            widths[k] += 1
    return lo, shift, widths


@njit(cache=True, nogil=True)
def pack(points, lo, shift, offsets):
    """One int64 key per row: ((p_k - lo_k) >> shift) << offsets_k, summed."""
    keys = np.zeros(points.shape[0], dtype=np.int64)
    for t in range(points.shape[0]):
        key = np.int64(0)
        for k in range(points.shape[1]):
            key |= ((points[t, k] - lo[k]) >> shift) << offsets[k]
        keys[t] = key
    return keys


@njit(cache=True, nogil=True)
def unpack_distinct(keys, lo, shift, offsets, widths):
    """The rows of the distinct values of the sorted ``keys``."""
    d = lo.shape[0]
    out = np.empty((keys.shape[0], d), dtype=np.int64)
    m = 0
    for t in range(keys.shape[0]):
        if t == 0 or keys[t] != keys[t - 1]:
            for k in range(d):
                v = (keys[t] >> offsets[k]) & ((np.int64(1) << widths[k]) - 1)
                out[m, k] = (v << shift) + lo[k]
            m += 1
    return out[:m]
