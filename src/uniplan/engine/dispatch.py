"""``run`` and ``trials`` for every kind of problem: validate, then hand to its runner.

The problem names its runner module (``problem.runner``, e.g. ``"uniplan.engine.discrete"``
for :class:`~uniplan.problem.Problem`, ``"uniplan.continuous.runner"`` for a continuous one);
the runner says which plan kinds it executes. So the CLI, the studies and the bridges call
these two functions for any world and never test the kind themselves.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from types import ModuleType
from typing import Any

import numpy as np

from uniplan.checks import check_coalesce, check_int, check_max_steps, check_offset
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_MAX_STEPS, DEFAULT_SPACING, DEFAULT_TRIALS, MAX_POSITION
from uniplan.plans.registry import make_plan

__all__ = ["check_plan", "plan_for", "run", "runner_of", "trial_offsets", "trials"]


def runner_of(problem: Any) -> ModuleType:
    """The runner module of a problem (InputError if ``problem`` is not a uniplan problem)."""
    name = getattr(problem, "runner", None)
    if not isinstance(name, str):
        raise InputError(
            f"problem: expected a uniplan problem (uniplan.problem.make_problem), "
            f"got {type(problem).__name__}"
        )
    return importlib.import_module(name)


def world_label(problem: Any) -> str:
    """The world's name as errors quote it."""
    return str(getattr(problem.world, "name", type(problem.world).__name__))


def check_plan(problem: Any, plan: Any, runner: ModuleType | None = None) -> None:
    """Refuse a plan whose kind does not apply to the problem's kind of world."""
    runner = runner or runner_of(problem)
    kind = getattr(plan, "kind", None)
    if kind in runner.PLAN_KINDS:
        return
    if kind is None:
        if callable(getattr(plan, "actions", None)) and "rich" in runner.PLAN_KINDS:
            return  # any object with actions(start, count, n_actions) is a discrete plan
        raise InputError(f"plan: expected a uniplan plan (make_plan), got {type(plan).__name__}")
    raise InputError(
        f"plan {kind!r}: needs a {getattr(plan, 'family', 'other')} world; "
        f"{world_label(problem)} is {problem.family} (its plans: {', '.join(runner.PLAN_KINDS)})"
    )


def plan_for(problem: Any, plan: Any, runner: ModuleType | None = None) -> Any:
    """``plan`` itself, or for a digit source (a name or a DigitSource) the default plan."""
    runner = runner or runner_of(problem)
    if isinstance(plan, str) or (
        callable(getattr(plan, "digits", None)) and getattr(plan, "kind", None) is None
    ):
        plan = make_plan(runner.DEFAULT_PLAN, plan)
    check_plan(problem, plan, runner)
    return plan


def run(problem: Any, plan: Any, max_steps: int = DEFAULT_MAX_STEPS, **options: Any):
    """Execute ``plan`` on ``problem`` until the goal detector fires or the budget ends.

    Parameters
    ----------
    problem : Problem or a continuous problem
        P = (X, U, f, x_I, X_G) from :func:`uniplan.problem.make_problem`. A discrete
        goal that cannot be reached raises UnreachableGoalError at once.
    plan : plan or digit source
        u~ (:func:`uniplan.plans.make_plan`); a digit source (``"pi"``) stands for the
        problem's default plan (rich on discrete worlds, scale-free on continuous ones).
    max_steps : int
        Budget: at most this many actions are applied.
    **options
        Kind-specific extras, e.g. ``record_trajectory`` (every kind), ``record_visits``
        (discrete), ``count_visited`` and ``tables`` (continuous).

    Returns
    -------
    RunResult or ContinuousRunResult
        Every result has ``steps`` (None when not reached), ``reached``, ``outcome``,
        ``visited``, ``offset`` and ``max_steps`` (convention 4 of docs/conventions.md).
    """
    runner = runner_of(problem)
    plan = plan_for(problem, plan, runner)
    return runner.run(problem, plan, check_max_steps(max_steps), **options)


def trial_offsets(
    first: int, n: Any, spacing: Any, offsets: Sequence[int] | np.ndarray | None, max_steps: int
) -> tuple[np.ndarray, int | None]:
    """Offsets of the trials (convention 5) and the spacing (None for explicit offsets)."""
    if offsets is not None:
        arr = np.asarray(offsets)
        if arr.ndim != 1 or arr.size == 0 or not np.issubdtype(arr.dtype, np.integer):
            raise InputError(f"offsets: expected a non-empty list of integers, got {offsets!r}")
        if (arr < 0).any():
            raise InputError(f"offsets: expected integers >= 0, got {int(arr.min())}")
        out, spacing_used = arr.astype(np.int64), None
        last = int(out.max()) + max_steps
    else:
        n = check_int(n, "n", low=1)
        spacing_used = check_int(spacing, "spacing", low=0)
        last = first + (n - 1) * spacing_used + max_steps
    if last > MAX_POSITION:
        raise InputError(
            f"trials: the last trial would read digit position {last:,}, beyond 2^63 - 1 "
            "(positions are 64-bit integers)"
        )
    if offsets is None:
        out = first + np.arange(n, dtype=np.int64) * spacing_used
    return out, spacing_used


def trials(
    problem: Any,
    plan: Any,
    n: int = DEFAULT_TRIALS,
    spacing: int = DEFAULT_SPACING,
    max_steps: int = DEFAULT_MAX_STEPS,
    offsets: Sequence[int] | np.ndarray | None = None,
    threads: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    coalesce: str = "auto",
    **options: Any,
):
    """Run a study: trial i = 1..n applies the plan read from digit offset + (i-1)*spacing.

    Parameters
    ----------
    problem : Problem or a continuous problem
        From :func:`uniplan.problem.make_problem`.
    plan : plan or digit source
        The plan template (its offset is trial 1's); a digit source stands for the
        problem's default plan read from digit 0.
    n, spacing : int
        Trial i reads from ``plan.offset + (i - 1) * spacing`` (convention 5 of
        docs/conventions.md), unless ``offsets`` gives every trial's first digit.
    max_steps : int
        Budget per trial.
    threads : int, optional
        Threads (default: all). Results are identical for any thread count.
    progress : callable(finished, n), optional
        Called as trials finish.
    coalesce : {"auto", "merge", "off"}
        Exact coalescing of trials that stand on the same state at the same digit
        position (identical results, fewer executed steps; docs/engine.md). ``"auto"``
        merges where it applies and pays; ``"merge"`` on a kind of world where it does
        not apply is refused.
    **options
        Kind-specific extras (continuous: ``count_visited``, ``tables``).

    Returns
    -------
    TrialSet
        On Ctrl-C, :class:`~uniplan.engine.TrialsInterrupted` carries the finished trials.
    """
    runner = runner_of(problem)
    plan = plan_for(problem, plan, runner)
    max_steps = check_max_steps(max_steps)
    coalesce = check_coalesce(coalesce)
    if coalesce == "merge" and not runner.COALESCE:
        raise InputError(
            f"coalesce 'merge': applies to discrete worlds only ({world_label(problem)} is "
            f"{problem.family})"
        )
    first = check_offset(getattr(plan, "offset", 0))
    offs, spacing_used = trial_offsets(first, n, spacing, offsets, max_steps)
    return runner.trials(
        problem, plan, offsets=offs, spacing=spacing_used, max_steps=max_steps,
        threads=threads, progress=progress, coalesce=coalesce, **options,
    )  # fmt: skip
