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
from uniplan.engine._common import CHUNK, DigitWindow, deal_tasks
from uniplan.engine._compile import CompiledProblem

RUNNING, REACHED, EXHAUSTED = 0, 1, 2

MAX_WINDOW = 1 << 27
"""At most this many digits (128 MiB) are held at once."""


def _window_length(w0: int, pos: np.ndarray, running: np.ndarray) -> int:
    furthest = int(pos[running].max())
    return int(min(MAX_WINDOW, max(CHUNK, furthest - w0 + CHUNK)))


TASKS_PER_THREAD = 1
"""One task per thread: each task's eight slots then draw from ~n / threads trials, and
the tail (slots idle while the task's last long trials finish) wastes ~2% of the lockstep
iterations on the paper's study, against ~12% with four tasks per thread (numba's
``prange`` splits tasks statically, so more tasks do not balance the threads either)."""


class IndependentStudy:
    """State of one study run trial by trial (the arrays survive an interruption).

    Attributes
    ----------
    final_pos : int64 array, the digit position each trial has read up to.
    status : int8 array, RUNNING / REACHED / EXHAUSTED.
    seen : flat byte maps, one of length ``cp.stride`` per trial.
    executed : int, steps simulated so far.
    """

    def __init__(
        self, cp: CompiledProblem, read: Callable, offsets: np.ndarray, max_steps: int,
        n_threads: int = 1,
    ):  # fmt: skip
        n = offsets.size
        self.cp, self.read, self.n, self.n_threads = cp, read, n, n_threads
        self.rows = np.full(n, cp.start_row, dtype=np.int64)
        self.final_pos = offsets.astype(np.int64).copy()
        self.end = self.final_pos + max_steps
        self.status = np.zeros(n, dtype=np.int8)
        self.seen = np.zeros(n * cp.stride, dtype=np.uint8)
        self.seen[np.arange(n) * cp.stride + (cp.start_row >> cp.sh)] = 1
        if cp.start_in_goal:
            self.status[:] = REACHED
        self.executed = 0
        self.window = DigitWindow(read)
        self._table = _kernels.absorbing_table(cp.table, cp.goal_row, cp.sh)

    def run(self, on_window: Callable[[np.ndarray], None] | None = None) -> None:
        """Advance window by window until every trial has ended."""
        cp, pos, status = self.cp, self.final_pos, self.status
        while True:
            running = status == RUNNING
            if not running.any():
                return
            w0 = int(pos[running].min())
            digits = self.window(w0, _window_length(w0, pos, running))
            active = np.flatnonzero(running & (pos < w0 + digits.size))
            before = int(pos[active].sum())
            tasks = deal_tasks(active, TASKS_PER_THREAD * self.n_threads)
            _kernels.advance_trials(
                self._table, cp.sh, cp.goal_row, digits, w0, self.rows, pos, self.end, status,
                self.seen, cp.stride, tasks,
            )  # fmt: skip
            self.executed += int(pos[active].sum()) - before
            if on_window is not None:
                on_window(status)

    def visited(self) -> np.ndarray:
        """Distinct states per trial (column 0 of each map is scratch)."""
        maps = self.seen.reshape(self.n, self.cp.stride)
        return maps[:, 1:].sum(axis=1, dtype=np.int64)
