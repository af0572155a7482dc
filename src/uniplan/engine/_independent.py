"""Trials run independently: eight walkers in lockstep per task, tasks over threads.

The digits are streamed through a sliding window ``[w0, w0 + L)`` starting at the
smallest position any unfinished trial needs; every trial whose next digit lies in the
window advances until the window ends, its budget ends, or it reaches X_G. The window
reaches CHUNK digits past the furthest running trial (at most MAX_WINDOW digits), so all
trials of a study such as the paper's (offsets up to ~10^8) run concurrently in one
window: a task is then never left waiting on one long trial while its other slots idle.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from uniplan.engine import _kernels
from uniplan.engine._common import CHUNK
from uniplan.engine._compile import CompiledProblem
from uniplan.errors import DigitSourceError

RUNNING, REACHED, EXHAUSTED = 0, 1, 2

MAX_WINDOW = 1 << 27
"""At most this many digits (128 MiB) are held at once."""


def _window_length(w0: int, pos: np.ndarray, running: np.ndarray) -> int:
    furthest = int(pos[running].max())
    return int(min(MAX_WINDOW, max(CHUNK, furthest - w0 + CHUNK)))


def _tasks(active: np.ndarray, n_threads: int) -> np.ndarray:
    """Deal the active trials round-robin into tasks (rows padded with -1)."""
    n_tasks = max(1, min(4 * n_threads, active.size // (2 * _kernels.SLOTS)))
    width = -(-active.size // n_tasks)
    tasks = np.full((n_tasks, width), -1, dtype=np.int64)
    for i in range(n_tasks):
        part = active[i::n_tasks]
        tasks[i, : part.size] = part
    return tasks


def run_independent(
    cp: CompiledProblem,
    read: Callable[[int, int], np.ndarray],
    offsets: np.ndarray,
    max_steps: int,
    n_threads: int,
    on_window: Callable[[np.ndarray], None] | None = None,
):
    """Run every trial; returns ``(end_pos, status, seen, executed)``.

    ``read(position, count)`` returns digits; ``on_window(status)`` is called after each
    window (progress). On KeyboardInterrupt the arrays so far are attached to the
    exception as ``exc.engine_state``.
    """
    n = offsets.size
    rows = np.full(n, cp.start_row, dtype=np.int64)
    pos = offsets.astype(np.int64).copy()
    end = pos + max_steps
    status = np.zeros(n, dtype=np.int8)
    seen = np.zeros(n * cp.stride, dtype=np.uint8)
    seen[np.arange(n) * cp.stride + (cp.start_row >> cp.sh)] = 1
    if cp.start_in_goal:
        status[:] = REACHED
    executed = 0
    try:
        while True:
            running = status == RUNNING
            if not running.any():
                break
            w0 = int(pos[running].min())
            digits = read(w0, _window_length(w0, pos, running))
            if digits.size == 0:
                raise DigitSourceError(f"digit source: no digits at position {w0}")
            active = np.flatnonzero(running & (pos < w0 + digits.size))
            before = int(pos[active].sum())
            _kernels.advance_trials(
                cp.table,
                cp.sh,
                cp.goal_row,
                digits,
                w0,
                rows,
                pos,
                end,
                status,
                seen,
                cp.stride,
                _tasks(active, n_threads),
            )
            executed += int(pos[active].sum()) - before
            if on_window is not None:
                on_window(status)
    except KeyboardInterrupt as exc:
        exc.engine_state = (pos, status, seen, executed)
        raise
    return pos, status, seen, executed


def visited_counts(seen: np.ndarray, n: int, stride: int) -> np.ndarray:
    """Distinct states per trial from the flat byte maps (column 0 is scratch)."""
    maps = seen.reshape(n, stride)
    return maps[:, 1:].sum(axis=1, dtype=np.int64)
