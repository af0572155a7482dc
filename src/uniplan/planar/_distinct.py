"""Exact count of distinct lattice points, by sorting instead of a hash set.

The dynamic plan visits millions of distinct fine-lattice points; a hash set of them
misses the CPU caches on almost every insertion (~4 M steps/s). Instead the walk records
its positions (it already can, for trajectories) and this accumulator sorts them in
batches: the points of a run are packed into one int64 key each (relative to the
smallest coordinates and divided by their common power of two, which is exact), and
a vectorised ``numpy.sort`` brings equal keys together. The batch grows with the
set, so every point is sorted O(log n) times at most.
"""

from __future__ import annotations

import numpy as np

_MIN_BATCH = 1 << 20


def _distinct_rows(points: np.ndarray) -> np.ndarray:
    """The distinct rows of an (n, 2) int64 array (any order)."""
    lo = points.min(axis=0)
    rel = points - lo
    bits = int(np.bitwise_or.reduce(rel.ravel()))
    shift = (bits & -bits).bit_length() - 1 if bits else 0
    rel >>= shift
    if int(rel.max()) >= 1 << 31:  # not packable into one key: a slower exact path
        return np.unique(points, axis=0)
    keys = np.sort((rel[:, 0] << 32) | rel[:, 1])  # a vectorised sort: faster than np.unique
    keys = keys[np.concatenate(([True], keys[1:] != keys[:-1]))]
    out = np.empty((keys.size, 2), dtype=np.int64)
    out[:, 0] = ((keys >> 32) << shift) + lo[0]
    out[:, 1] = ((keys & 0xFFFFFFFF) << shift) + lo[1]
    return out


class DistinctPoints:
    """Distinct lattice points (i, j) added batch by batch; ``count`` is exact."""

    def __init__(self, first: tuple[int, int] = (0, 0)):
        self._points = np.array([first], dtype=np.int64)
        self._pending: list[np.ndarray] = []
        self._n_pending = 0

    def add(self, points: np.ndarray) -> None:
        """Add the rows of an (n, 2) int64 array (copied)."""
        if points.shape[0] == 0:
            return
        self._pending.append(np.array(points[:, :2], dtype=np.int64))
        self._n_pending += points.shape[0]
        if self._n_pending >= max(_MIN_BATCH, self._points.shape[0]):
            self._flush()

    def _flush(self) -> None:
        if self._pending:
            self._points = _distinct_rows(np.concatenate([self._points, *self._pending]))
            self._pending, self._n_pending = [], 0

    @property
    def count(self) -> int:
        self._flush()
        return int(self._points.shape[0])
