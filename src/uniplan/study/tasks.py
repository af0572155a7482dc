"""The adapter between studies and the engines: a task (one batch of trials) -> rows.

This is the only module of :mod:`uniplan.study` that calls the engines, and it calls only
the one interface every kind of world shares (``uniplan.loading.load_world``,
``uniplan.problem.make_problem``, ``uniplan.plans.make_plan``, ``uniplan.engine.trials``
and ``run``). A task is a plain frozen dataclass so it pickles to Dask workers; worlds
and problems are cached per process.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from dataclasses import dataclass
from typing import Any

from uniplan import checks as _checks
from uniplan.errors import InputError, SpecError
from uniplan.study.spec import Condition, PlanSpec, StudySpec, WorldSpec
from uniplan.study.store import TrialRow

__all__ = [
    "Task",
    "TaskInterrupted",
    "TaskResult",
    "load_study_world",
    "make_tasks",
    "plan_for",
    "problem_for",
    "run_task",
    "source_for",
    "typical_run",
]


@dataclass(frozen=True)
class Task:
    """One batch of trials of one condition: trial numbers, their offsets, the budget."""

    condition: int
    world: WorldSpec
    source: str
    plan: PlanSpec
    trials: tuple[int, ...]
    offsets: tuple[int, ...]
    max_steps: int
    coalesce: str = "auto"
    back_to_back: bool = False
    """Design "back-to-back": ``offsets`` holds only the first trial's offset; each next
    trial starts at the digit after the last one its predecessor read."""

    @property
    def key(self) -> str:
        """A unique task name, ``"uniplan-task-<condition>-<first trial>-<n trials>"``."""
        return f"uniplan-task-{self.condition}-{self.trials[0]}-{len(self.trials)}"


@dataclass(frozen=True)
class TaskResult:
    """Rows of a finished task, and the seconds its computation took."""

    rows: tuple[TrialRow, ...]
    seconds: float


def make_tasks(
    spec: StudySpec, done: dict[int, set[int]], resume: dict[int, int] | None = None
) -> list[Task]:
    """Split the trials not yet in ``done`` into batches of ``spec.batch`` trials.

    A back-to-back study gets one task per condition with all of its missing trials
    (each starts where the previous one stopped), the first at ``resume[condition]``
    (the digit after the last stored trial's window; default ``first_offset``).
    """
    tasks = []
    for cond in spec.conditions:
        todo = [i for i in range(1, spec.trials + 1) if i not in done.get(cond.index, ())]
        if spec.design == "back-to-back":
            if todo:
                start = (resume or {}).get(cond.index, spec.first_offset)
                tasks.append(_task(spec, cond, tuple(todo), (start,)))
            continue
        for k in range(0, len(todo), spec.batch):
            chunk = tuple(todo[k : k + spec.batch])
            tasks.append(_task(spec, cond, chunk))
    return tasks


def _task(
    spec: StudySpec, cond: Condition, trials: tuple[int, ...], offsets: tuple[int, ...] = ()
) -> Task:
    return Task(
        condition=cond.index,
        world=cond.world,
        source=cond.source,
        plan=cond.plan,
        trials=trials,
        offsets=offsets or tuple(spec.offset_of(i) for i in trials),
        max_steps=spec.max_steps,
        coalesce=spec.coalesce,
        back_to_back=spec.design == "back-to-back",
    )


class TaskInterrupted(KeyboardInterrupt):
    """Ctrl-C/SIGTERM inside a task; ``result`` holds the trials that had finished."""

    def __init__(self, result: TaskResult) -> None:
        super().__init__(f"interrupted after {len(result.rows)} finished trials")
        self.result = result


def run_task(task: Task) -> TaskResult:
    """Run one batch of trials with the real engine and return its rows.

    On Ctrl-C the engine hands back the trials that had finished; they are raised as
    :class:`TaskInterrupted` so the caller can still store them.
    """
    t0 = time.perf_counter()
    if task.back_to_back:
        return _run_back_to_back(task, t0)
    try:
        result = _trials(task)
    except KeyboardInterrupt as exc:
        partial = getattr(exc, "partial", None)
        if partial is None:
            raise
        rows = _rows(task, partial, exact=False)
        raise TaskInterrupted(TaskResult(rows, time.perf_counter() - t0)) from None
    seconds = time.perf_counter() - t0
    return TaskResult(rows=_rows(task, result), seconds=seconds)


def _run_back_to_back(task: Task, t0: float) -> TaskResult:
    """Trials one after another: trial k + 1 reads from the digit after trial k's window."""
    rows: list[TrialRow] = []
    offset = task.offsets[0]
    try:
        for trial in task.trials:
            row, offset = _one_trial(dataclasses.replace(task, trials=(trial,), offsets=(offset,)))
            rows.append(row)
    except KeyboardInterrupt:
        raise TaskInterrupted(TaskResult(tuple(rows), time.perf_counter() - t0)) from None
    return TaskResult(rows=tuple(rows), seconds=time.perf_counter() - t0)


def _one_trial(task: Task) -> tuple[TrialRow, int]:
    """One trial and the digit after its window: ``run`` when the plan reads a fixed
    number of digits a step, else a one-trial ``trials`` (which reports its window)."""
    from uniplan.engine import run

    offset = task.offsets[0]
    problem = problem_for(task.world, task.plan.collision)
    plan = _plan(task, offset)
    per_step = getattr(plan, "digits_per_step", None)
    if not _checks.is_int(per_step):
        result = _trials(task)
        return _rows(task, result)[0], int(result.window_ends[0])
    r = run(problem, plan, task.max_steps)
    steps = int(r.steps) if r.reached else None
    hit = offset + per_step * steps if r.reached else None
    row = TrialRow(task.condition, task.trials[0], offset, steps, bool(r.reached),
                   int(r.visited), hit)  # fmt: skip
    return row, hit if hit is not None else offset + per_step * task.max_steps


def _plan(task: Task, offset: int):
    try:
        return plan_for(task.plan, source_for(task.source), offset)
    except SpecError:
        raise
    except InputError as exc:
        raise SpecError(f"plan {task.plan.label!r} on world {task.world.name!r}: {exc}") from None


def _rows(task: Task, result: Any, exact: bool = True) -> tuple[TrialRow, ...]:
    """TrialSet arrays -> rows; checks the engine returned the offsets asked for."""
    offsets = [int(o) for o in result.offsets]
    if exact and offsets != list(task.offsets):
        raise RuntimeError(f"engine returned offsets {offsets[:3]}..., expected the task's")
    trial_of = dict(zip(task.offsets, task.trials, strict=True))
    rows = []
    for off, steps, reached, visited, hit in zip(
        offsets, result.steps, result.reached, result.visited, result.hit_positions, strict=True
    ):
        trial = trial_of[off]
        rows.append(
            TrialRow(
                condition=task.condition,
                trial=trial,
                offset=off,
                steps=int(steps) if bool(reached) else None,
                reached=bool(reached),
                visited=int(visited),
                hit=int(hit) if bool(reached) else None,
            )
        )
    return tuple(rows)


# ------------------------------------------------------------------ sources and worlds
@functools.lru_cache(maxsize=32)
def source_for(name: str):
    """A DigitSource from a study's source string, e.g. ``pi`` or ``random:seed=7``."""
    from uniplan.digits import get_source

    return get_source(name)


@functools.lru_cache(maxsize=16)
def load_study_world(spec: str):
    """``load_world(spec)``, built once per process (the spec check and the runs share it)."""
    from uniplan.loading import load_world

    return load_world(spec)


@functools.lru_cache(maxsize=16)
def problem_for(world: WorldSpec, collision: str = "endpoint"):
    """The planning problem of a study world (cached per process), for any kind of world.

    ``collision`` is passed on only when it is not the default (discrete worlds have no
    collision model; the spec check refuses the key on their plans).
    """
    from uniplan.problem import make_problem

    loaded = load_study_world(world.spec)
    start = _place(loaded, world.start)
    goal = _place(loaded, world.goal)
    try:
        problem = make_problem(
            loaded, start, goal,
            goal_radius=world.goal_radius,
            collision=None if collision == "endpoint" else collision,
        )  # fmt: skip
        require = getattr(problem, "require_reachable", None)
        if require is not None:
            require()
        _warn_traps(world, problem)
    except SpecError:
        raise
    except InputError as exc:  # a blocked or outside cell, an unreachable goal: say where
        raise SpecError(f"world {world.name!r}: {exc}") from None
    return problem


def _warn_traps(world: WorldSpec, problem) -> None:
    """Say what the problem's own checks find (``problem.diagnose()``: traps, where no
    universal plan exists, or a start cut off from the goal ball), once per world and
    process, for every kind of world."""
    import warnings

    for text in problem.diagnose().get("warnings", ()):
        warnings.warn(f"world {world.name!r}: {text}", UserWarning, stacklevel=3)


def _place(loaded, place):
    """A spec's start/goal: a corner name (the nearest free cell) or coordinates."""
    if isinstance(place, str):
        return corner_cell(loaded, place)
    return place


def corner_cell(world, corner: str) -> tuple[int, int]:
    """The free cell nearest (Manhattan) to a corner of the map; ties: lowest state."""
    if not callable(getattr(world, "cell_of", None)):
        raise SpecError(f"corner {corner!r} needs a 2-D grid world; give [x, y] coordinates")
    cells = [world.cell_of(s) for s in range(world.n_states)]
    if any(len(c) != 2 for c in cells[:1]):
        raise SpecError(f"corner {corner!r} needs a 2-D grid world")
    width = getattr(world, "width", None) or 1 + max(c[0] for c in cells)
    height = getattr(world, "height", None) or 1 + max(c[1] for c in cells)
    cx = 0 if corner.endswith("left") else width - 1
    cy = 0 if corner.startswith("top") else height - 1
    best = min(range(len(cells)), key=lambda s: (abs(cells[s][0] - cx) + abs(cells[s][1] - cy), s))
    return tuple(int(v) for v in cells[best])


# ------------------------------------------------------------------ engine calls
def plan_for(plan: PlanSpec, source, offset: int):
    """The plan object of a plan spec (its kind's parameters only; None: the default)."""
    from uniplan.plans import make_plan, plan_class

    params = {key: getattr(plan, key) for key in plan_class(plan.kind).parameters}
    return make_plan(plan.kind, source, offset, **params)


def _trials(task: Task):
    import numpy as np

    from uniplan.engine import trials

    problem = problem_for(task.world, task.plan.collision)
    try:
        plan = plan_for(task.plan, source_for(task.source), task.offsets[0])
        return trials(
            problem, plan,
            max_steps=task.max_steps,
            offsets=np.asarray(task.offsets, dtype=np.int64),
            coalesce=task.coalesce,
        )  # fmt: skip
    except SpecError:
        raise
    except InputError as exc:  # a plan that does not apply to the world's kind: say which
        raise SpecError(f"plan {task.plan.label!r} on world {task.world.name!r}: {exc}") from None


def typical_run(cond: Condition, offset: int, max_steps: int):
    """Re-run one trial with its trajectory recorded (for the Figure 5 style drawing).

    Returns ``(problem, result)``; ``max_steps`` caps the recorded length (a long
    Champernowne run is drawn as its first ``max_steps`` steps, as the paper does).
    """
    from uniplan.engine import run

    problem = problem_for(cond.world, cond.plan.collision)
    plan = plan_for(cond.plan, source_for(cond.source), offset)
    return problem, run(problem, plan, max_steps, record_trajectory=True)
