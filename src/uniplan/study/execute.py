"""Run a study: split the missing trials into tasks, execute them, store rows as they finish.

Local execution runs the tasks one after another in this process (the engines spread
each batch over all cores themselves) or, with ``workers > 1``, in a pool of processes;
``scheduler=ADDRESS`` sends them to a Dask distributed cluster
(:mod:`uniplan.study.dask_exec`). Whatever the executor, every finished task is committed
to the store at once, so Ctrl-C, SIGTERM or SIGKILL lose at most the tasks in flight and
the next run computes only what is missing. Results do not depend on the executor, the
batch size or interruptions: each trial's result is a function of its condition and
offset alone.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import signal
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uniplan.study.progress import ProgressCallback, Reporter
from uniplan.study.spec import StudySpec
from uniplan.study.store import ResultStore
from uniplan.study.tasks import Task, TaskInterrupted, TaskResult, make_tasks, run_task

__all__ = ["RunOutcome", "StudyRun", "run_study"]


class RunOutcome(enum.Enum):
    """How a ``run_study`` call ended: every trial stored, or interrupted (resumable)."""

    COMPLETE = "complete"
    INTERRUPTED = "interrupted"


@dataclass(frozen=True)
class StudyRun:
    """What one ``run_study`` call did.

    ``n_new`` trials were computed by this call; ``n_added`` of them were new to the store
    (fewer when another process working on the same store stored some first).
    """

    name: str
    db: str
    outcome: RunOutcome
    n_total: int
    n_done: int
    n_new: int
    seconds: float
    steps_executed: int
    executor: str
    n_added: int | None = None

    def summary(self) -> str:
        """One line: outcome, trials stored of the total, trials computed now, speed and the db."""
        rate = self.steps_executed / self.seconds if self.seconds > 0 else 0.0
        state = "complete" if self.outcome is RunOutcome.COMPLETE else "interrupted"
        shared = ""
        if self.n_added is not None and self.n_added < self.n_new:
            shared = f", {self.n_new - self.n_added} of them stored first by another process"
        return (
            f"study {self.name}: {state}, {self.n_done} of {self.n_total} trials stored "
            f"({self.n_new} computed now in {self.seconds:.1f} s, {rate / 1e6:.1f} M steps/s"
            f"{shared}) in {self.db}"
        )

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict (``outcome`` as its string value)."""
        return {**dataclasses.asdict(self), "outcome": self.outcome.value}


def run_study(
    spec: StudySpec,
    db: str | Path,
    *,
    scheduler: str | None = None,
    client: Any = None,
    workers: int = 1,
    progress: ProgressCallback | None = None,
    on_task: Callable[[TaskResult], None] | None = None,
) -> StudyRun:
    """Run every trial of ``spec`` not yet stored in ``db``; return what was done.

    Parameters
    ----------
    spec : the validated study spec.
    db : path of the SQLite results store (created if absent; refused if it holds
        another spec's results).
    scheduler, client : a Dask scheduler address, or a ``distributed.Client``.
    workers : local worker processes (1: run in this process).
    progress : called with a :class:`~uniplan.study.progress.StudyProgress` (kind
        ``"study"``) at the start, after each task's rows are committed, and at the end
        (``"end"``, or ``"stop"`` when interrupted or failing). The library draws
        nothing; ``uniplan study run`` draws its bar from these events. ``True`` and
        ``False`` (a former flag) mean no callback.
    on_task : called after each task's rows are committed (tests use it).
    """
    executor = "dask" if (scheduler or client) else ("processes" if workers > 1 else "local")
    t0 = time.perf_counter()
    with ResultStore(db, spec) as store:
        done = {c.index: store.done_trials(c.index) for c in spec.conditions}
        tasks = make_tasks(spec, done, _resume_offsets(spec, store))
        n_total = spec.trials * len(spec.conditions)
        n_stored = n_total - sum(len(t.trials) for t in tasks)
        bar = Reporter(progress, "study", spec.name, n_total, n_stored)
        sink = _Sink(store, spec.max_steps, executor, bar, on_task)
        outcome = RunOutcome.COMPLETE
        try:
            with bar, _sigterm_as_interrupt():
                for result in _execute(tasks, scheduler, client, workers):
                    sink(result)
        except TaskInterrupted as exc:  # keep the trials of the batch that had finished
            sink(exc.result)
            outcome = RunOutcome.INTERRUPTED
        except KeyboardInterrupt:
            outcome = RunOutcome.INTERRUPTED
        n_done = store.count()
    return StudyRun(
        name=spec.name,
        db=str(db),
        outcome=outcome,
        n_total=n_total,
        n_done=n_done,
        n_new=sink.new,
        n_added=sink.added,
        seconds=time.perf_counter() - t0,
        steps_executed=sink.steps,
        executor=executor,
    )


def _resume_offsets(spec: StudySpec, store: ResultStore) -> dict[int, int]:
    """Back-to-back studies: per condition, the digit after its last stored trial's window."""
    if spec.design != "back-to-back":
        return {}
    from uniplan.plans import plan_class

    out = {}
    for cond in spec.conditions:
        rows = store.rows(cond.index)
        if rows:
            per_step = getattr(plan_class(cond.plan.kind), "digits_per_step", None) or 1
            out[cond.index] = rows[-1].window_end(spec.max_steps, per_step)
    return out


class _Sink:
    """Commits each finished task's rows and keeps the counts of this run."""

    def __init__(self, store: ResultStore, max_steps: int, executor: str, bar, on_task) -> None:
        self.store, self.max_steps, self.executor = store, max_steps, executor
        self.bar, self.on_task = bar, on_task
        self.new = self.added = 0
        self.steps = 0

    def __call__(self, result: TaskResult) -> None:
        self.added += self.store.add_batch(result.rows, result.seconds, self.executor)
        steps = sum(r.steps if r.reached else self.max_steps for r in result.rows)
        self.new += len(result.rows)
        self.steps += steps
        self.bar.advance(len(result.rows), steps)
        if self.on_task is not None:
            self.on_task(result)


def _execute(tasks: list[Task], scheduler, client, workers: int) -> Iterator[TaskResult]:
    if not tasks:
        return iter(())
    if scheduler is not None or client is not None:
        from uniplan.study.dask_exec import run_on_dask

        return run_on_dask(tasks, scheduler=scheduler, client=client)
    if workers > 1:
        return _run_in_processes(tasks, workers)
    return (run_task(t) for t in tasks)


def _run_in_processes(tasks: list[Task], workers: int) -> Iterator[TaskResult]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    ctx = multiprocessing.get_context("spawn")  # numba threads and fork do not mix
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
    try:
        futures = [pool.submit(run_task, t) for t in tasks]
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


@contextlib.contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    """Treat SIGTERM like Ctrl-C (finished batches are already committed)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)
