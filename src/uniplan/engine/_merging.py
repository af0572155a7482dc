"""Trials in lockstep that merge into later trials on the fly (exact, multi-threaded).

Trials, latest offset first, are dealt to one task per thread in contiguous runs, so a
trial and its successor (the next later offset) are usually in the same task, where the
successor started first and is ahead; with round-robin dealing the successor sat in
another task and merges depended on which task ran first (measured in
docs/benchmarks.md: 37% of the paper protocol's steps executed, against 52-69%). Every
K digits (absolute positions multiple
of K) a trial records its state and compares it with the record of its successor (or of
the trial its successor merged into) at the same position: equal states mean equal
futures, and the trial stops. When all have stopped, ``resolve_merges`` gives each
merged trial its target's goal position and builds its exact visited set from
last-visit positions; a merged trial whose target ends beyond its own budget (or did not
reach X_G) is continued on its own, without merging, so budgets stay exact.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from uniplan.engine import _kernels, _merge_kernels
from uniplan.engine._common import CHUNK, DigitWindow, deal_tasks
from uniplan.engine._compile import CompiledProblem
from uniplan.engine._independent import MAX_WINDOW, REACHED, RUNNING

CHECK_EVERY = 8192
"""K: trials record and compare their state at absolute positions that are multiples of K."""

RECORD_SPAN = 1 << 20
"""Each trial records its first RECORD_SPAN / K checkpoints (merges later are missed)."""


BYTES_PER_CELL = 6
"""Memory per (trial, state): a uint16 last-visit map and an int32 composite row."""


def fits_memory(n_trials: int, n_states: int, budget: int = 512 * 2**20) -> bool:
    """Whether a merging study of this size stays within ``budget`` bytes."""
    return n_trials * (n_states + 1) * BYTES_PER_CELL <= budget


class MergingStudy:
    """State of a merging study; same members as ``IndependentStudy``."""

    def __init__(self, cp: CompiledProblem, read: Callable, offsets: np.ndarray,
                 max_steps: int, n_threads: int = 1):  # fmt: skip
        n = offsets.size
        self.cp, self.read, self.n, self.n_threads = cp, read, n, n_threads
        self.max_steps = max_steps
        self.off = offsets.astype(np.int64)
        self.order = np.argsort(self.off, kind="stable")
        self.rows = np.full(n, cp.start_row, dtype=np.int64)
        self.final_pos = self.off.copy()
        self.end = self.off + max_steps
        self.status = np.zeros(n, dtype=np.int8)
        K = CHECK_EVERY
        intervals = max_steps // K + 3
        dtype = np.uint16 if intervals < 2**16 else np.uint32 if intervals < 2**32 else np.uint64
        self.last = np.zeros(n * cp.stride, dtype=dtype)
        self.last[np.arange(n) * cp.stride + (cp.start_row >> cp.sh)] = 1
        n_rec = max(1, min(RECORD_SPAN, max_steps) // max(K, 1) + 1)
        self.rec = np.zeros((n, n_rec), dtype=cp.table.dtype)
        self.rec_first = (self.off + K - 1) // max(K, 1) * K
        self.target = np.full(n, -1, dtype=np.int64)
        later = self.order[1:]
        distinct = self.off[later] > self.off[self.order[:-1]]
        self.target[self.order[:-1][distinct]] = later[distinct]
        self._fix_duplicate_targets()
        self.into = np.full(n, -1, dtype=np.int64)
        self.mpos = np.full(n, np.iinfo(np.int64).max, dtype=np.int64)
        self.executed = 0
        self._visited = np.zeros(n, dtype=np.int64)
        self.window = DigitWindow(read)
        self._table = _kernels.absorbing_table(cp.table, cp.goal_row, cp.sh)
        if cp.start_in_goal:
            self.status[:] = REACHED
            self._visited[:] = 1

    def _fix_duplicate_targets(self) -> None:
        """Trials sharing an offset all target the next distinct offset."""
        for i in range(self.n - 2, -1, -1):
            t, u = self.order[i], self.order[i + 1]
            if self.target[t] < 0 and self.off[t] == self.off[u]:
                self.target[t] = self.target[u]

    def _pass(self, K: int, on_window) -> None:
        cp, pos, status = self.cp, self.final_pos, self.status
        st = (status, pos, self.end, self.rows)
        mg = (self.rec, self.rec_first, self.target, self.into, self.mpos)
        while True:
            running = status == RUNNING
            if not running.any():
                return
            w0 = int(pos[running].min())
            furthest = int(pos[running].max())
            digits = self.window(w0, min(MAX_WINDOW, max(CHUNK, furthest - w0 + CHUNK)))
            active = np.flatnonzero(running & (pos < w0 + digits.size))
            active = active[np.argsort(-self.off[active], kind="stable")]  # latest first
            before = int(pos[active].sum())
            _merge_kernels.advance_merging(
                self._table, cp.sh, cp.goal_row, digits, w0, st, self.last, cp.stride,
                deal_tasks(active, self.n_threads, contiguous=True), K, mg,
            )  # fmt: skip
            self.executed += int(pos[active].sum()) - before
            if on_window is not None:
                on_window(status)

    def run(self, on_window: Callable[[np.ndarray], None] | None = None) -> None:
        if self.cp.start_in_goal:
            return
        self._pass(CHECK_EVERY, on_window)
        # every row read by resolve_merges is written first: no fill needed
        comp = np.empty((self.n, self.cp.stride), dtype=np.int32)
        self._visited = _merge_kernels.resolve_merges(
            self.order, self.status, self.into, self.mpos, self.final_pos, self.rec_first,
            CHECK_EVERY, self.max_steps, self.off, self.last, self.cp.stride, comp,
        )  # fmt: skip
        again = self.status == RUNNING
        if again.any():
            self._pass(0, on_window)
            maps = self.last.reshape(self.n, self.cp.stride)[again, 1:]
            self._visited[again] = (maps > 0).sum(axis=1)

    def visited(self) -> np.ndarray:
        """Distinct states per trial (exact for ended trials)."""
        out = self._visited.copy()
        ended = (self.status == REACHED) | (self.status == 2)
        todo = ended & (out == 0)
        if todo.any():  # ended but not yet resolved (interrupted before resolution)
            maps = self.last.reshape(self.n, self.cp.stride)[todo, 1:]
            out[todo] = (maps > 0).sum(axis=1)
        return out
