"""Validation and defaults shared by :func:`run` and :func:`trials`."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from uniplan.errors import DigitSourceError, InputError

DEFAULT_MAX_STEPS = 10_000_000
"""Default budget of one run / one trial: 10^7 actions (the paper's pi averages are
~2*10^5; Champernowne trials need up to ~1.8*10^8 and must raise it)."""

CHUNK = 1 << 22
"""Digits read from the source per chunk (4 MiB): memory stays bounded."""


def check_max_steps(max_steps: Any) -> int:
    if isinstance(max_steps, bool) or not isinstance(max_steps, int | np.integer):
        raise InputError(f"max_steps: expected a positive integer, got {max_steps!r}")
    if max_steps <= 0:
        raise InputError(f"max_steps: expected a positive integer, got {max_steps}")
    return int(max_steps)


def check_problem(problem: Any) -> None:
    """Fail at once (never loop) when X_G cannot be reached from x_I."""
    for attr in ("world", "start_state", "goal_mask", "require_reachable"):
        if not hasattr(problem, attr):
            raise InputError(f"problem: expected a uniplan.problem.Problem, got {problem!r}")
    problem.require_reachable()


def world_name(problem: Any) -> str:
    return str(getattr(problem.world, "name", type(problem.world).__name__))


class DigitWindow:
    """Digits [w0, w0 + length) of a study, read CHUNK at a time into one reused buffer.

    Reading a long stream in chunks is faster than one huge read (the unpacking stays in
    the CPU caches), and the buffer is not reallocated between windows.
    """

    def __init__(self, read: Callable[[int, int], np.ndarray]):
        self.read = read
        self._buffer = np.zeros(0, dtype=np.uint8)
        self.digits_read = 0
        self.seconds = 0.0

    def __call__(self, w0: int, length: int) -> np.ndarray:
        import time

        began = time.perf_counter()
        if self._buffer.size < length:
            self._buffer = np.empty(length, dtype=np.uint8)
        filled = 0
        while filled < length:
            piece = self.read(w0 + filled, min(CHUNK, length - filled))
            self._buffer[filled : filled + piece.size] = piece
            filled += piece.size
            if piece.size == 0:
                break
        if filled == 0:
            raise DigitSourceError(f"digit source: no digits at position {w0}")
        self.digits_read += filled
        self.seconds += time.perf_counter() - began
        return self._buffer[:filled]


def deal_tasks(active: np.ndarray, n_tasks: int) -> np.ndarray:
    """Deal the active trials round-robin into ``n_tasks`` rows (padded with -1)."""
    n_tasks = max(1, min(n_tasks, active.size))
    width = -(-active.size // n_tasks)
    tasks = np.full((n_tasks, width), -1, dtype=np.int64)
    for i in range(n_tasks):
        part = active[i::n_tasks]
        tasks[i, : part.size] = part
    return tasks
