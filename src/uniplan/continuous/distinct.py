"""Exact count of distinct lattice points, by sorting instead of a hash set.

The dynamic plan visits millions of distinct fine-lattice points; a hash set of them
misses the CPU caches on almost every insertion (~4 M steps/s). Instead the walk records
its positions (it already can, for trajectories) and this accumulator sorts them in
batches: repeats of the previous row (blocked moves)
are dropped at once, the points are packed into one int64 key each (relative to the
smallest coordinates, divided by their common power of two, each coordinate in as many
bits as its range needs: exact), and a vectorised ``numpy.sort`` brings equal keys
together. When the keys would need more than 63 bits, rows are compared whole
(``numpy.unique``, slower, exact). The batch grows with the set, so every point is
sorted O(log n) times at most.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from uniplan.continuous import _distinct_kernels as _k

__all__ = ["DistinctPoints"]

_MIN_BATCH = 1 << 20


def _distinct_rows(points: np.ndarray) -> np.ndarray:
    """The distinct rows of an (n, d) int64 array (any order)."""
    lo, shift, widths = _k.key_layout(points)
    if int(widths.sum()) > 63:  # not packable into one key: the slower exact path
        return np.unique(points, axis=0)
    offsets = np.zeros_like(widths)
    offsets[:-1] = np.cumsum(widths[::-1])[::-1][1:]  # the last coordinate in the low bits
    keys = np.sort(_k.pack(points, lo, shift, offsets))  # numpy's sort: faster than numba's
    return _k.unpack_distinct(keys, lo, shift, offsets, widths)


class DistinctPoints:
    """Distinct lattice points (rows of d int64 coordinates) added batch by batch;
    ``count`` is exact.

    Parameters
    ----------
    first : sequence of int
        The first point (the start, p = 0); its length is d.
    """

    def __init__(self, first: Sequence[int] = (0, 0)):
        self._points = np.array([first], dtype=np.int64)
        self._pending: list[np.ndarray] = []
        self._n_pending = 0

    def add(self, points: np.ndarray) -> None:
        """Add the rows of an (n, >= d) int64 array (its first d columns; copied)."""
        if points.shape[0] == 0:
            return
        rows = np.ascontiguousarray(points, dtype=np.int64)
        self._pending.append(_k.drop_repeats(rows, self._points.shape[1]))
        self._n_pending += self._pending[-1].shape[0]
        if self._n_pending >= max(_MIN_BATCH, self._points.shape[0]):
            self._flush()

    def _flush(self) -> None:
        if self._pending:
            self._points = _distinct_rows(np.concatenate([self._points, *self._pending]))
            self._pending, self._n_pending = [], 0

    @property
    def count(self) -> int:
        """The number of distinct points added so far (the first one included)."""
        self._flush()
        return int(self._points.shape[0])
