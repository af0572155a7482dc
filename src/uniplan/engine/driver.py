"""The trial driver of the runners whose trials are independent Python-level runs.

:func:`run_trial_pool` runs ``one(offset)`` for every offset on a pool of threads (the
kernels release the GIL; each trial is independent, so results do not depend on the
thread count), reports ``progress(done, total)`` from the calling thread as trials
finish in order, and on Ctrl-C lets the running trials finish and raises
:class:`~uniplan.engine.TrialsInterrupted` carrying the finished prefix as a
:class:`~uniplan.engine.TrialSet` (``complete=False``).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from uniplan.engine.results import TrialSet
from uniplan.engine.rich_trials import TrialsInterrupted

__all__ = ["cpu_count", "run_trial_pool"]

Trial = Callable[[int], tuple[int, bool, int]]


def cpu_count() -> int:
    """The CPUs this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def run_trial_pool(
    one: Trial,
    offsets: np.ndarray,
    *,
    threads: int | None,
    progress: Callable[[int, int], None] | None,
    world: str,
    source: str,
    spacing: int | None,
    max_steps: int,
    extra: dict[str, Any],
    digits_per_step: int = 1,
) -> TrialSet:
    """Run ``one(offset) -> (steps or -1, reached, visited)`` at every offset.

    Returns the :class:`TrialSet` (``extra`` gains ``threads``, the pool's size).
    """
    n = int(offsets.size)
    steps = np.full(n, -1, dtype=np.int64)
    reached = np.zeros(n, dtype=bool)
    visited = np.zeros(n, dtype=np.int64)

    def trial(k: int) -> int:
        steps[k], reached[k], visited[k] = one(int(offsets[k]))
        return k

    workers = max(1, threads or cpu_count())
    meta = {"world": world, "source": source, "max_steps": max_steps}
    meta["digits_per_step"] = digits_per_step  # the trials' digit windows, partial sets too
    meta["spacing"] = None if spacing is None else int(spacing)
    meta["extra"] = {**extra, "threads": workers}

    def trial_set(keep: slice, complete: bool) -> TrialSet:
        arrays = offsets[keep], steps[keep], reached[keep], visited[keep]
        spent = np.where(arrays[2], arrays[1], max_steps)
        return TrialSet(*arrays, complete=complete, executed_steps=int(spent.sum()), **meta)

    done = 0
    pool = ThreadPoolExecutor(max_workers=workers)
    try:
        for done, _ in enumerate(pool.map(trial, range(n)), start=1):
            if progress is not None:
                progress(done, n)
    except KeyboardInterrupt:
        pool.shutdown(wait=True, cancel_futures=True)
        raise TrialsInterrupted(trial_set(slice(0, done), False)) from None
    pool.shutdown(wait=True)
    return trial_set(slice(0, n), True)
