"""Validation and defaults shared by :func:`run` and :func:`trials`."""

from __future__ import annotations

from typing import Any

import numpy as np

from uniplan.errors import InputError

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
