"""The runner of discrete problems: rich plans on the one transition table.

A runner module is what a problem's ``runner`` attribute names (here
:class:`uniplan.problem.Problem`); :func:`uniplan.engine.run` and
:func:`uniplan.engine.trials` call its ``run`` and ``trials`` with validated arguments.
Every runner exposes ``PLAN_KINDS`` (the plan kinds it executes), ``DEFAULT_PLAN`` (the
kind a bare digit source stands for), ``COALESCE`` (whether exact coalescing applies),
``run`` and ``trials``.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["COALESCE", "DEFAULT_PLAN", "EXECUTORS", "PLAN_KINDS", "run", "trials"]

_RICH = ("uniplan.engine.rich_run:run_rich", "uniplan.engine.rich_trials:rich_trials")
_FEEDBACK = ("uniplan.engine.feedback:run", "uniplan.engine.feedback:trials")
EXECUTORS: dict[str, tuple[str, str]] = {
    "rich": _RICH,
    "bump-skip": _FEEDBACK,
    "bump-reflect": _FEEDBACK,
    "bump-run": _FEEDBACK,
}
"""Plan kind -> its ``(run, trials)`` executors as ``"module:function"`` (the feedback
runner :mod:`uniplan.engine.feedback` refuses ``coalesce="merge"``)."""
PLAN_KINDS = tuple(EXECUTORS)
DEFAULT_PLAN = "rich"
COALESCE = True


def _executor(plan: Any, which: int):
    entry = EXECUTORS[getattr(plan, "kind", DEFAULT_PLAN)][which]
    module, _, name = entry.partition(":")
    return getattr(importlib.import_module(module), name)


def run(problem: Any, plan: Any, max_steps: int, **options: Any):
    """Run ``plan`` on ``problem`` with its kind's executor (:data:`EXECUTORS`)."""
    return _executor(plan, 0)(problem, plan, max_steps, **options)


def trials(problem: Any, plan: Any, **options: Any):
    """Trials of ``plan`` on ``problem`` with its kind's executor (:data:`EXECUTORS`)."""
    return _executor(plan, 1)(problem, plan, **options)
