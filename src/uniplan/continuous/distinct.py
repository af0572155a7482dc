"""Exact count of distinct lattice points, by sorting instead of a hash set.

The dynamic plan visits millions of distinct fine-lattice points; a hash set of them
misses the CPU caches on almost every insertion (~4 M steps/s). Instead the walk records
its positions (it already can, for trajectories) and this accumulator keeps the points
seen as one sorted array of int64 keys: each point relative to the smallest coordinates
seen, divided by the common power of two of the points' differences, each coordinate in
as many bits as its range needs (exact). A batch of new points (repeats of the row
before, blocked moves, dropped at once) is packed, sorted with numpy and merged in; when
the bounds or the power of two change, the keys are packed anew, which keeps their
order. When the keys would need more than 63 bits, rows are compared whole
(``numpy.unique``, slower, exact).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from uniplan.continuous import _distinct_kernels as _k

__all__ = ["DistinctPoints"]

_MIN_BATCH = 1 << 20


def _layout(lo: np.ndarray, hi: np.ndarray, bits: int) -> tuple | None:
    """(lo, shift, offsets, widths) of the keys of points in [lo, hi] whose differences
    OR to ``bits``, or None past 63 bits (the last coordinate in the low bits)."""
    shift = (bits & -bits).bit_length() - 1 if bits else 0
    widths = np.array([(int(w) >> shift).bit_length() for w in hi - lo], dtype=np.int64)
    offsets = np.cumsum(widths[::-1])[::-1] - widths
    return (lo.copy(), shift, offsets, widths) if int(widths.sum()) <= 63 else None


class DistinctPoints:
    """Distinct lattice points (rows of d int64 coordinates) added batch by batch;
    ``count`` is exact.

    Parameters
    ----------
    first : sequence of int
        The first point (the start, p = 0); its length is d.
    """

    def __init__(self, first: Sequence[int] = (0, 0)):
        self._first = np.array(first, dtype=np.int64)
        self._lo, self._hi, self._bits = self._first.copy(), self._first.copy(), 0
        self._layout = _layout(self._lo, self._hi, 0)
        self._keys = np.zeros(1, dtype=np.int64)  # the first point
        self._rows: np.ndarray | None = None  # the points (d, n), once keys pass 63 bits
        self._pending: list[np.ndarray] = []

    def add(self, points: np.ndarray) -> None:
        """Add the rows of an (n, >= d) int64 array (its first d columns; copied)."""
        new, bits = _k.drop_repeats(np.asarray(points, dtype=np.int64), self._first.shape[0],
                                     self._first, self._lo, self._hi)  # fmt: skip
        self._pending.append(new)
        self._bits |= int(bits)
        if sum(p.shape[1] for p in self._pending) >= max(_MIN_BATCH, self._size()):
            self._flush()

    def _size(self) -> int:
        return int(self._keys.shape[0] if self._rows is None else self._rows.shape[1])

    def _flush(self) -> None:
        if not self._pending:
            return
        new, self._pending = np.concatenate(self._pending, axis=1), []
        layout = _layout(self._lo, self._hi, self._bits)
        if layout is None or self._rows is not None:  # points compared whole
            old = _k.unpack(self._keys, *self._layout) if self._rows is None else self._rows
            self._rows = np.unique(np.concatenate([old, new], axis=1), axis=1)
            return
        old, self._layout = self._layout, layout
        if not all(np.array_equal(a, b) for a, b in zip(old, layout, strict=True)):
            self._keys = _k.pack(_k.unpack(self._keys, *old), *layout[:3])  # keeps their order
        self._keys = _k.merge_distinct(self._keys, np.sort(_k.pack(new, *layout[:3])))

    @property
    def count(self) -> int:
        """The number of distinct points added so far (the first one included)."""
        self._flush()
        return self._size()
