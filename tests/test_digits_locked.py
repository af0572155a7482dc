"""LockedSource: one read at a time, the digits of the source it wraps."""

from __future__ import annotations

import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from uniplan.digits import LockedSource, RandomSource


class _Unsafe:
    """A source that notices when two reads overlap (as a non-thread-safe one would
    corrupt its state)."""

    name = "unsafe"

    def __init__(self) -> None:
        self.inside = 0
        self.overlaps = 0
        self._count = threading.Lock()

    def digits(self, offset: int, count: int, base: int = 4):
        with self._count:
            self.inside += 1
            self.overlaps += self.inside > 1
        time.sleep(0.002)
        with self._count:
            self.inside -= 1
        return np.arange(offset, offset + count, dtype=np.int64) % base


def test_locked_reads_never_overlap():
    raw = _Unsafe()
    with ThreadPoolExecutor(4) as pool:
        list(pool.map(lambda k: raw.digits(k, 3), range(40)))
    assert raw.overlaps > 0  # the probe sees overlapping reads without the lock
    locked = LockedSource(_Unsafe())
    with ThreadPoolExecutor(4) as pool:
        out = list(pool.map(lambda k: locked.digits(k, 3), range(40)))
    assert locked._source.overlaps == 0
    assert [list(d) for d in out] == [[(k + i) % 4 for i in range(3)] for k in range(40)]
    assert locked.name == "unsafe"


def test_locked_source_gives_the_digits_of_its_source():
    source = RandomSource(seed=5)
    locked = LockedSource(source)
    assert np.array_equal(locked.digits(100, 50, base=6), source.digits(100, 50, base=6))
