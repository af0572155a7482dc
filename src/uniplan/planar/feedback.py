"""The planar feedback plan ``bump-halve``: the step halves on a bump, digits give
only directions (convention 11 of docs/conventions.md, docs/feedback.md).

Stage n reads the digit alpha_(offset + n - 1) for the direction (0 left, 1 right, 2 up,
3 down) and tries a move of s0 * 2^-d, d starting at 0 (s0: half the width of the
world's box unless given). A blocked move (the collision test of the problem fails)
counts as a step, the robot stays, and d increases by one (the step halves); a free move
decreases d by one, never below 0 (the step doubles, never above s0). Positions stay on
the exact lattice of :mod:`uniplan.planar.run`; d > M ends the run with ``DEPTH_LIMIT``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from uniplan.checks import check_coalesce
from uniplan.errors import InputError
from uniplan.planar import _feedback_kernels as FK
from uniplan.planar import _kernels
from uniplan.planar.plans import PlanarPlan, resolve_source
from uniplan.planar.problem import PlanarProblem
from uniplan.planar.results import PlanarRunResult
from uniplan.planar.run import (
    DEFAULT_MAX_STEPS,
    LockedSource,
    _check_budget,
    _cpu_count,
    _result,
    _Setup,
    _trial_set,
)

if TYPE_CHECKING:
    from uniplan.engine.results import TrialSet

__all__ = ["PLAN_KINDS", "BumpHalvePlan", "run_feedback", "trials_feedback"]

PLAN_KINDS = ("bump-halve",)
_FIRST_CHUNK = 1 << 12
_MAX_CHUNK = 1 << 20


@dataclass(frozen=True)
class BumpHalvePlan(PlanarPlan):
    """``bump-halve``: one digit per step for the direction; halve on a bump, double
    after a free move (never above s0)."""

    kind = "bump-halve"

    def schedule(self, max_steps: int) -> tuple[np.ndarray, np.ndarray]:
        """Not a schedule plan: the step depends on the bumps (one dummy segment)."""
        return np.ones(1, dtype=np.int64), np.zeros(1, dtype=np.int64)


def _execute(setup: _Setup, plan: BumpHalvePlan, source, max_steps: int, record: bool):
    state = np.zeros(8, dtype=np.int64)
    keys, count = _kernels.visit(_kernels.new_visit_set(1024), 0, 0, 0)
    state[6] = count
    chunks: list[np.ndarray] = []
    if setup.start_in_goal:
        state[5] = 1
    chunk = _FIRST_CHUNK
    while state[5] == 0:
        n_steps = int(min(chunk, max_steps - state[2]))
        digits = np.ascontiguousarray(
            source.digits(plan.offset + int(state[7]), n_steps, base=4), dtype=np.uint8
        )
        if digits.size == 0:
            raise InputError(f"digit source: no digits at position {plan.offset + int(state[7])}")
        traj = np.empty((digits.size if record else 0, 3), dtype=np.int64)
        before = int(state[2])
        keys = FK.walk_bump_halve(setup.geo, setup.fp, setup.ip, digits, state, keys, traj)
        if record:
            chunks.append(traj[: int(state[2]) - before])
        chunk = min(2 * chunk, _MAX_CHUNK)
    return state, chunks


def _check_plan(plan) -> None:
    if not isinstance(plan, BumpHalvePlan):
        raise InputError(f"plan: expected a BumpHalvePlan, got {type(plan).__name__}")


def run_feedback(
    problem: PlanarProblem,
    plan: BumpHalvePlan,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    record_trajectory: bool = False,
    count_visited: bool = True,
) -> PlanarRunResult:
    """Execute ``bump-halve`` from x_I until x enters X_G (blocked attempts count).

    Returns a :class:`PlanarRunResult` (``step_sizes``: the size each step tried).
    """
    _check_plan(plan)
    max_steps = _check_budget(max_steps)
    setup = _Setup(problem, plan, max_steps, record_trajectory, count_visited, False)
    state, chunks = _execute(setup, plan, resolve_source(plan.source), max_steps, record_trajectory)
    return _result(setup, plan, state, chunks, max_steps, record_trajectory)


def trials_feedback(
    problem: PlanarProblem,
    plan: BumpHalvePlan,
    *,
    n: int = 1000,
    spacing: int = 100_000,
    offsets: Sequence[int] | None = None,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    threads: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    coalesce: object = "auto",
    count_visited: bool = True,
) -> TrialSet:
    """Trial i = 1..n runs ``bump-halve`` from offset plan.offset + (i - 1) * spacing,
    or from ``offsets[i]`` (``spacing`` is then only recorded; None: explicit offsets).

    Trials run on a thread pool; each is independent (results do not depend on
    ``threads``). ``coalesce="merge"`` is refused.
    """
    _check_plan(plan)
    if check_coalesce(coalesce) == "merge":
        raise InputError("coalesce 'merge': not available for feedback plans (use 'auto' or 'off')")
    max_steps = _check_budget(max_steps)
    explicit = offsets is not None and spacing is None
    if offsets is None:
        for value, what, least in ((n, "n", 1), (spacing, "spacing", 0)):
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < least:
                raise InputError(f"{what}: expected an integer >= {least}, got {value!r}")
        offsets = [plan.offset + k * spacing for k in range(n)]
    offsets = np.asarray(offsets, dtype=np.int64)
    if offsets.ndim != 1 or offsets.size == 0 or (offsets < 0).any():
        raise InputError("offsets: expected a non-empty list of integers >= 0")
    setup = _Setup(problem, plan, max_steps, False, count_visited, False)
    source = LockedSource(resolve_source(plan.source))
    steps = np.full(offsets.size, -1, dtype=np.int64)
    reached = np.zeros(offsets.size, dtype=bool)
    visited = np.zeros(offsets.size, dtype=np.int64)

    def one(k: int) -> int:
        state, _ = _execute(setup, plan.with_offset(int(offsets[k])), source, max_steps, False)
        reached[k] = state[5] == 1
        steps[k] = state[2] if reached[k] else -1
        visited[k] = state[6] if count_visited else -1
        return k

    workers = threads or _cpu_count()
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        for done, _ in enumerate(pool.map(one, range(offsets.size)), start=1):
            if progress is not None:
                progress(done, offsets.size)
    return _trial_set(
        problem, plan, source, offsets, steps, reached, visited, explicit, spacing, max_steps,
        workers,
    )  # fmt: skip
