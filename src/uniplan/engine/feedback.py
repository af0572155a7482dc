"""Runs and studies of the discrete feedback plans (bump-skip, bump-reflect, bump-run).

The runner protocol of :mod:`uniplan.engine`: ``run(problem, plan, max_steps)`` and
``trials(problem, plan, *, offsets, max_steps, threads, progress, coalesce)``, returning
:class:`~uniplan.engine.results.RunResult` and :class:`FeedbackTrialSet` (a
:class:`~uniplan.engine.results.TrialSet`). The plans are defined in
:mod:`uniplan.plans.feedback` and docs/feedback.md (convention 11).

Digits are streamed through one window ``[w0, w0 + L)`` from the smallest digit
position a running trial needs, as in the independent engine; each trial runs on its own
(one per parallel iteration). Coalescing is refused: a feedback trial's future depends
on (x, p, bump flags), and merging is not implemented for it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from uniplan.checks import check_coalesce, check_max_steps
from uniplan.engine import _feedback_kernels as fk
from uniplan.engine._common import CHUNK, DigitWindow, SourceReader, check_problem, world_name
from uniplan.engine.results import Outcome, RunResult, TrialSet
from uniplan.engine.rich_trials import TrialsInterrupted, numba_threads
from uniplan.errors import DigitSourceError, InputError
from uniplan.limits import DEFAULT_MAX_STEPS, DEFAULT_SPACING, DEFAULT_TRIALS
from uniplan.plans.feedback import FEEDBACK_KINDS, FeedbackPlan, opposite_actions

__all__ = ["DEFAULT_PLAN", "PLAN_KINDS", "FeedbackTrialSet", "hitting_times", "run", "trials"]

PLAN_KINDS = tuple(FEEDBACK_KINDS)
DEFAULT_PLAN = "bump-skip"
MAX_WINDOW = 1 << 27
"""At most this many digits (128 MiB) are held at once."""
MEMORY_BUDGET = 512 * 2**20
"""Bytes of per-trial visit maps held at once; larger studies run in batches."""

Progress = Callable[[int, int], None]


class FeedbackTrialSet(TrialSet):
    """A :class:`TrialSet` of a feedback plan: a trial reads a number of digits that is
    not a multiple of its steps (``extra["digits_read"]``), so its digit window, its hit
    position and the disjoint-window interval of :meth:`summary` come from those."""

    @property
    def window_ends(self) -> np.ndarray:
        """Per trial, the digit position just past the last digit it read."""
        read = self.extra.get("digits_read")
        if read is None:
            return super().window_ends
        return self.offsets + np.asarray(read, dtype=np.int64)

    @property
    def hit_positions(self) -> np.ndarray:
        """Per trial, the digit position at which it reached X_G (-1 where it did not)."""
        return np.asarray(self.extra.get("hit_positions", self.offsets + self.steps))


class _Compiled:
    """The arrays the kernels read: table, goal mask, c and opp."""

    def __init__(self, table: Any, goal_mask: Any, start: int, plan: FeedbackPlan):
        if not isinstance(plan, FeedbackPlan):
            raise InputError(f"plan: expected a FeedbackPlan, got {type(plan).__name__}")
        self.table = np.ascontiguousarray(np.asarray(table), dtype=np.int64)
        self.n_states, n_actions = self.table.shape
        amap = plan.map_for(n_actions)
        self.base = amap.base
        self.lut = np.ascontiguousarray(amap.lut, dtype=np.uint8)
        self.opp = opposite_actions(n_actions)
        self.goal = np.asarray(goal_mask, dtype=np.uint8)
        self.start = int(start)
        self.kind = plan.code

    @classmethod
    def of(cls, problem: Any, plan: FeedbackPlan) -> _Compiled:
        """Compile a checked Problem (an unreachable goal raises at once)."""
        check_problem(problem)
        return cls(problem.world.table, problem.goal_mask, problem.start_state, plan)

    def state(self, offsets: np.ndarray, starts: np.ndarray | None = None) -> np.ndarray:
        """Initial trial states: rows x, p, n, v, flags; one column per trial."""
        st = np.zeros((5, offsets.size), dtype=np.int64)
        st[0] = self.start if starts is None else starts
        st[1] = offsets
        st[3] = -1
        return st


def run(
    problem: Any,
    plan: FeedbackPlan,
    max_steps: int = DEFAULT_MAX_STEPS,
    record_trajectory: bool = False,
    record_visits: bool = False,
) -> RunResult:
    """Execute a feedback plan on ``problem`` until it first stands in X_G.

    Parameters
    ----------
    problem : Problem
        A discrete problem; an unreachable goal raises UnreachableGoalError at once.
    plan : FeedbackPlan
    max_steps : int
        At most this many actions are applied (blocked attempts count).
    record_trajectory, record_visits : bool
        Also return x_0..x_steps and per-state visit counts.

    Returns
    -------
    RunResult
        ``steps`` counts applied actions (skipped digits are not steps); ``applied`` is
        the same count, ``offset`` the plan's first digit position.
    """
    max_steps = check_max_steps(max_steps)
    cp = _Compiled.of(problem, plan)
    read = SourceReader(plan.source, cp.base)
    st = cp.state(np.array([plan.offset], dtype=np.int64))
    seen = np.zeros(cp.n_states, dtype=np.uint8)
    seen[cp.start] = 1
    record = record_trajectory or record_visits
    parts = [np.array([cp.start], dtype=np.int64)]
    status = 1 if cp.goal[cp.start] else 0
    while status == 0:
        digits = read(int(st[1, 0]), CHUNK)
        if digits.size == 0:
            raise DigitSourceError(f"digit source: no digits at position {int(st[1, 0])}")
        end = min(max_steps, int(st[2, 0]) + CHUNK)
        traj = np.empty(end - int(st[2, 0]) if record else 0, dtype=np.int64)
        status, got = fk.walk_record(
            cp.kind, cp.table, cp.goal, cp.lut, cp.opp, digits, int(st[1, 0]), st, end, seen, traj
        )
        if record:
            parts.append(traj[:got])
        if status == 2 and int(st[2, 0]) < max_steps:
            status = 0
    path = np.concatenate(parts)
    reached = status == 1
    return RunResult(
        steps=int(st[2, 0]) if reached else None,
        reached=bool(reached),
        visited=int(seen.sum()),
        offset=plan.offset,
        max_steps=max_steps,
        outcome=Outcome.REACHED if reached else Outcome.BUDGET_EXHAUSTED,
        trajectory=path if record_trajectory else None,
        visit_counts=np.bincount(path, minlength=cp.n_states) if record_visits else None,
        visited_mask=seen.astype(bool),
        world=world_name(problem),
        source=plan.source_name,
        n_states=cp.n_states,
        applied=int(st[2, 0]),
        problem=problem,
    )


def _coalesce_off(coalesce: Any) -> None:
    if check_coalesce(coalesce) == "merge":
        raise InputError("coalesce 'merge': not available for feedback plans (use 'auto' or 'off')")


def trials(
    problem: Any,
    plan: FeedbackPlan,
    *,
    n: int = DEFAULT_TRIALS,
    spacing: int = DEFAULT_SPACING,
    offsets: Sequence[int] | np.ndarray | None = None,
    max_steps: int = DEFAULT_MAX_STEPS,
    threads: int | None = None,
    progress: Progress | None = None,
    coalesce: Any = "auto",
) -> FeedbackTrialSet:
    """Run a study: trial i runs ``plan`` from digit offset ``offsets[i]``.

    Parameters
    ----------
    problem : Problem
    plan : FeedbackPlan
        Its own offset is trial 1's unless ``offsets`` is given.
    n, spacing : int
        Trial i = 1..n reads from plan.offset + (i-1) * spacing (convention 5) unless
        ``offsets`` is given (``spacing`` is then only recorded).
    offsets : sequence of int, optional
    max_steps : int
        Budget of applied actions per trial.
    threads : int, optional
        Numba threads (default all); results are identical for any thread count.
    progress : callable(finished, total), optional
    coalesce : {"auto", "off"}
        ``"merge"`` is refused; "auto" means "off".

    Returns
    -------
    FeedbackTrialSet
        ``extra`` holds ``plan``, ``digits_read`` and ``hit_positions`` (per trial).
    """
    max_steps = check_max_steps(max_steps)
    _coalesce_off(coalesce)
    from uniplan.engine.dispatch import trial_offsets

    if offsets is None:
        offs, spacing_used = trial_offsets(plan.offset, n, spacing, None, max_steps)
    else:
        offs, _ = trial_offsets(0, 1, 0, offsets, max_steps)
        spacing_used = spacing
    cp = _Compiled.of(problem, plan)
    read = SourceReader(plan.source, cp.base)
    st = cp.state(offs)
    status = np.zeros(offs.size, dtype=np.int8)
    visited = np.zeros(offs.size, dtype=np.int64)
    meta = dict(world=world_name(problem), source=plan.source_name, spacing=spacing_used)
    batch = max(1, MEMORY_BUDGET // cp.n_states)
    order = np.argsort(offs, kind="stable")
    with numba_threads(threads):
        for lo in range(0, offs.size, batch):
            idx = order[lo : lo + batch]
            try:
                _run_batch(cp, read, st, status, visited, idx, max_steps, progress)
            except KeyboardInterrupt:
                done = status != 0
                raise TrialsInterrupted(
                    _trial_set(plan, offs, st, status, visited, done, max_steps, meta)
                ) from None
    return _trial_set(plan, offs, st, status, visited, None, max_steps, meta)


def _run_batch(cp, read, st, status, visited, idx, max_steps, progress) -> None:
    """Run the trials ``idx`` to their end, window by window."""
    sub = np.ascontiguousarray(st[:, idx])
    stat = np.where(cp.goal[sub[0]] == 1, 1, 0).astype(np.int8)
    seen = np.zeros(idx.size * cp.n_states, dtype=np.uint8)
    seen[np.arange(idx.size) * cp.n_states + sub[0]] = 1
    end = np.full(idx.size, max_steps, dtype=np.int64)
    window = DigitWindow(read)
    try:
        while (stat == 0).any():
            running = np.flatnonzero(stat == 0)
            pos = sub[1, running]
            w0 = int(pos.min())
            length = int(min(MAX_WINDOW, max(CHUNK, int(pos.max()) - w0 + CHUNK)))
            digits = window(w0, length)
            active = running[pos < w0 + digits.size].astype(np.int64)
            fk.advance_feedback(
                cp.kind, cp.table, cp.goal, cp.lut, cp.opp, digits, w0, sub, end, stat, seen,
                cp.n_states, active,
            )  # fmt: skip
            if progress is not None:
                progress(int((status != 0).sum() + (stat != 0).sum()), status.size)
    finally:
        st[:, idx] = sub
        status[idx] = stat
        visited[idx] = seen.reshape(idx.size, cp.n_states).sum(axis=1, dtype=np.int64)


def _trial_set(plan, offs, st, status, visited, keep, max_steps, meta) -> FeedbackTrialSet:
    keep = np.ones(offs.size, dtype=bool) if keep is None else keep
    reached = status[keep] == 1
    steps = np.where(reached, st[2, keep], -1).astype(np.int64)
    return FeedbackTrialSet(
        offsets=offs[keep].copy(),
        steps=steps,
        reached=reached,
        visited=visited[keep],
        max_steps=max_steps,
        complete=bool(keep.all()),
        executed_steps=int(st[2, keep].sum()),
        coalesced="off",
        extra={
            "plan": plan.kind,
            "digits_read": (st[1, keep] - offs[keep]).tolist(),
            "hit_positions": np.where(reached, st[1, keep], -1).tolist(),
        },
        **meta,
    )


def hitting_times(
    table: Any, goal_mask: Any, plan: FeedbackPlan, max_steps: int, threads: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Steps until ``plan`` (from its offset) first stands in X_G, from every state.

    Parameters
    ----------
    table : (n_states, n_actions) int array
        f of the world.
    goal_mask : bool array of length n_states
    plan : FeedbackPlan
    max_steps : int
        Steps simulated per start at most.

    Returns
    -------
    (hit, digits_read) : int64 arrays per start state; ``hit`` is -1 where X_G was not
    reached within ``max_steps`` (0 for a start in X_G).
    """
    max_steps = check_max_steps(max_steps)
    goal = np.asarray(goal_mask, dtype=bool)
    cp = _Compiled(table, goal, 0, plan)
    if goal.shape != (cp.n_states,):
        raise InputError(f"goal mask: expected shape ({cp.n_states},), got {goal.shape}")
    starts = np.arange(cp.n_states, dtype=np.int64)
    st = cp.state(np.full(cp.n_states, plan.offset, dtype=np.int64), starts)
    stat = np.where(goal, 1, 0).astype(np.int8)
    seen = np.zeros(cp.n_states, dtype=np.uint8)  # shared scratch: not counted here
    end = np.full(cp.n_states, max_steps, dtype=np.int64)
    window = DigitWindow(SourceReader(plan.source, cp.base))
    with numba_threads(threads):
        while (stat == 0).any():
            running = np.flatnonzero(stat == 0)
            w0 = int(st[1, running].min())
            digits = window(
                w0, int(min(MAX_WINDOW, max(CHUNK, int(st[1, running].max()) - w0 + CHUNK)))
            )
            active = running[st[1, running] < w0 + digits.size].astype(np.int64)
            fk.advance_feedback(
                cp.kind, cp.table, cp.goal, cp.lut, cp.opp, digits, w0, st, end, stat, seen, 0,
                active,
            )  # fmt: skip
    hit = np.where(stat == 1, st[2], -1).astype(np.int64)
    return hit, (st[1] - plan.offset).astype(np.int64)
