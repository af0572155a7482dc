"""One execution of a rich plan on a discrete problem: apply u_1, u_2, ... until the
robot first stands in X_G (called by :func:`uniplan.engine.run`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from uniplan.engine import _kernels
from uniplan.engine._common import CHUNK, DigitWindow, SourceReader, check_problem, world_name
from uniplan.engine._compile import CompiledProblem, compile_problem
from uniplan.engine.results import Outcome, RunResult
from uniplan.errors import DigitSourceError
from uniplan.plans.action_map import ActionMap
from uniplan.plans.rich import RichPlan, source_name

__all__ = ["run_rich"]


def _plan_reader(plan: Any, n_actions: int):
    """(action map folded into the table, function (start, count, base) -> digits)."""
    if isinstance(plan, RichPlan):
        amap = plan.map_for(n_actions)
        reader = SourceReader(plan.source, amap.base)
        if reader.packed is None:
            return amap, plan.digits
        # packed bits unpacked into one reused buffer (each chunk is walked before the next)
        window, offset = DigitWindow(reader), plan.offset
        return amap, lambda start, count, base: window(offset + start, count)
    if not callable(getattr(plan, "actions", None)):
        raise TypeError(f"plan: expected a RichPlan or an object with actions(), got {plan!r}")
    return ActionMap.identity(n_actions), lambda start, count, base: np.asarray(
        plan.actions(start, count, n_actions), dtype=np.uint8
    )


def run_rich(
    problem: Any,
    plan: Any,
    max_steps: int,
    record_trajectory: bool = False,
    record_visits: bool = False,
) -> RunResult:
    """Execute ``plan`` on ``problem`` until the goal detector fires.

    Parameters
    ----------
    problem : Problem
        P = (X, U, f, x_I, X_G). An unreachable goal raises UnreachableGoalError at once.
    plan : RichPlan
        u~; digits are read in chunks of 2^22, so memory stays bounded.
    max_steps : int
        Budget: at most this many actions are applied.
    record_trajectory, record_visits : bool
        Also return x_0..x_steps, and per-state visit counts.

    Returns
    -------
    RunResult
        ``steps`` counts the actions applied until x_n first lies in X_G (blocked
        actions count, a start in X_G is 0 steps); ``visited`` the distinct states
        occupied, x_I included (convention 4 of docs/conventions.md).
    """
    check_problem(problem)
    amap, read = _plan_reader(plan, problem.world.n_actions)
    cp = compile_problem(problem, amap)
    seen = np.zeros(cp.stride, dtype=np.uint8)
    seen[cp.start_row >> cp.sh] = 1
    counts = np.zeros(cp.stride if record_visits else 1, dtype=np.int64)
    counts[cp.start_row >> cp.sh if record_visits else 0] += int(record_visits)
    parts = [np.array([cp.start_row >> cp.sh], dtype=np.int64)] if record_trajectory else []
    row, done = cp.start_row, 0
    while row < cp.goal_row and done < max_steps:
        digits = read(done, min(CHUNK, max_steps - done), cp.base)
        if digits.size == 0:
            raise DigitSourceError(f"digit source: no digits at plan position {done}")
        row, used = _advance(cp, digits, row, seen, counts, parts, record_trajectory, record_visits)
        done += used
    reached = row >= cp.goal_row
    return RunResult(
        steps=done if reached else None,
        reached=bool(reached),
        visited=int(seen[1:].sum()),
        offset=int(getattr(plan, "offset", 0)),
        max_steps=max_steps,
        outcome=Outcome.REACHED if reached else Outcome.BUDGET_EXHAUSTED,
        trajectory=cp.original_states(np.concatenate(parts)) if record_trajectory else None,
        visit_counts=_original_counts(cp, counts) if record_visits else None,
        visited_mask=cp.seen_to_original(seen),
        world=world_name(problem),
        source=source_name(getattr(plan, "source", plan)),
        n_states=cp.n_states,
        applied=done,
        problem=problem,
    )


def _advance(cp: CompiledProblem, digits, row, seen, counts, parts, record_traj, record_visits):
    if not (record_traj or record_visits):
        row, used = _kernels.walk(cp.table, cp.sh, cp.goal_row, digits, row, seen)
        return int(row), int(used)
    traj = np.empty(digits.size if record_traj else 1, dtype=np.int64)
    row, used = _kernels.walk_record(
        cp.table, cp.sh, cp.goal_row, digits, row, seen, traj, counts, record_traj, record_visits
    )
    if record_traj:
        parts.append(traj[: int(used)])
    return int(row), int(used)


def _original_counts(cp: CompiledProblem, counts: np.ndarray) -> np.ndarray:
    out = np.zeros(cp.n_states, dtype=np.int64)
    out[cp.old_of_new[1:]] = counts[1:]
    return out
