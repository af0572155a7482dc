"""Studies: n trials of one rich plan, trial i reading the digits from (i-1) * spacing."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from uniplan.engine._coalesced import Sweep
from uniplan.engine._common import (
    DEFAULT_MAX_STEPS,
    SourceReader,
    check_max_steps,
    check_problem,
    world_name,
)
from uniplan.engine._compile import compile_problem
from uniplan.engine._independent import EXHAUSTED, REACHED, RUNNING, IndependentStudy
from uniplan.engine._merging import BYTES_PER_CELL, MergingStudy, fits_memory
from uniplan.engine.results import TrialSet
from uniplan.errors import InputError
from uniplan.plans.action_map import ActionMap
from uniplan.plans.rich import resolve_source, source_name

__all__ = ["TrialsInterrupted", "trials"]

Progress = Callable[[int, int], None]


class TrialsInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`trials`; ``partial`` holds the trials that had finished."""

    def __init__(self, partial: TrialSet):
        super().__init__(f"interrupted after {len(partial)} finished trials")
        self.partial = partial


def _check_offsets(offsets: Any, n: Any, spacing: Any) -> tuple[np.ndarray, int | None]:
    if offsets is not None:
        arr = np.asarray(offsets)
        if arr.ndim != 1 or arr.size == 0 or not np.issubdtype(arr.dtype, np.integer):
            raise InputError(f"offsets: expected a non-empty list of integers, got {offsets!r}")
        if (arr < 0).any():
            raise InputError(f"offsets: expected non-negative integers, got {int(arr.min())}")
        return arr.astype(np.int64), None
    for name, value, low in (("n", n, 1), ("spacing", spacing, 0)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
            raise InputError(f"{name}: expected an integer >= {low}, got {value!r}")
    return np.arange(int(n), dtype=np.int64) * int(spacing), int(spacing)


def _coalesce_mode(coalesce: bool | str | None, n: int, n_states: int, overlap: bool):
    if coalesce is None:  # auto: merge when trials can share digits and memory allows
        return "merge" if overlap and fits_memory(n, n_states) else None
    if coalesce is True or coalesce == "merge":
        return "merge"
    if coalesce == "sweep":
        return "sweep"
    if coalesce is False:
        return None
    raise InputError(f"coalesce: expected True, False, 'merge' or 'sweep', got {coalesce!r}")


@contextlib.contextmanager
def _numba_threads(threads: int | None):
    import numba

    if threads is None:
        yield numba.get_num_threads()
        return
    limit = numba.config.NUMBA_NUM_THREADS
    if isinstance(threads, bool) or not isinstance(threads, int) or not 1 <= threads <= limit:
        raise InputError(f"threads: expected an integer in 1..{limit}, got {threads!r}")
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        yield threads
    finally:
        numba.set_num_threads(old)


def trials(
    problem: Any,
    source: Any,
    n: int = 1000,
    spacing: int = 100_000,
    max_steps: int = DEFAULT_MAX_STEPS,
    action_map: ActionMap | Sequence[int] | None = None,
    offsets: Sequence[int] | np.ndarray | None = None,
    threads: int | None = None,
    progress: Progress | None = None,
    coalesce: bool | str | None = None,
) -> TrialSet:
    """Run a study: trial i applies the rich plan read from digit ``offsets[i]``.

    Parameters
    ----------
    problem : Problem
        P = (X, U, f, x_I, X_G); an unreachable goal raises at once.
    source : DigitSource or str
        alpha.
    n, spacing : int
        Trial i = 1..n reads from (i-1) * spacing (convention 5 of docs/conventions.md), unless
        ``offsets`` is given.
    max_steps : int
        Budget per trial.
    action_map : ActionMap, optional
        c; default digit d -> action d in base k.
    threads : int, optional
        Numba threads (default: all). Results are identical for any thread count.
    progress : callable(finished, n), optional
        Called as trials finish.
    coalesce : None, bool or {"merge", "sweep"}
        Merge trials that stand on the same state at the same digit position (exact:
        identical results, fewer executed steps). ``None`` (default): ``"merge"`` when
        the trials' digit ranges can overlap and its maps fit in 512 MiB, else
        ``False``. ``True``/``"merge"``: in the multi-threaded lockstep kernel, each
        trial merging into a later one; ``"sweep"``: one thread sweeping the digit
        positions (merges every pair met, so it executes the fewest steps, but on one
        thread: slower than "merge" in every case measured); ``False``:
        every trial on its own. See docs/engine.md.

    Returns
    -------
    TrialSet
        On Ctrl-C, :class:`TrialsInterrupted` is raised carrying the finished trials.
    """
    max_steps = check_max_steps(max_steps)
    offs, spacing_used = _check_offsets(offsets, n, spacing)
    check_problem(problem)
    span = int(offs.max() - offs.min())
    overlap = offs.size > 1 and span < (offs.size - 1) * max_steps
    mode = _coalesce_mode(coalesce, offs.size, problem.world.n_states, overlap)
    src = resolve_source(source)
    if action_map is None:
        amap = ActionMap.identity(problem.world.n_actions)
    else:
        amap = action_map if isinstance(action_map, ActionMap) else ActionMap(action_map)
    cp = compile_problem(problem, amap)

    read = SourceReader(src, cp.base)
    meta = {
        "world": world_name(problem),
        "source": source_name(src),
        "spacing": spacing_used,
        "max_steps": max_steps,
        "coalesced": mode or False,
    }
    per_trial = cp.stride * (BYTES_PER_CELL if mode == "merge" else 1)
    batch = max(1, MEMORY_BUDGET // per_trial)
    order = np.argsort(offs, kind="stable")
    out = _Collected(offs.size)
    with _numba_threads(threads) as n_threads:
        for lo in range(0, offs.size, batch):
            idx = order[lo : lo + batch]
            study = _make_study(mode, cp, read, offs[idx], max_steps, n_threads)
            try:
                study.run(out.ticker(progress))
            except KeyboardInterrupt:
                out.add(idx, study)
                raise TrialsInterrupted(out.trial_set(offs, meta, complete=False)) from None
            out.add(idx, study)
    return out.trial_set(offs, meta, complete=True)


MEMORY_BUDGET = 512 * 2**20
"""Bytes of per-trial maps held at once; larger studies run in batches of offsets."""


def _make_study(mode, cp, read, offs, max_steps, n_threads):
    if mode == "sweep":
        return Sweep(cp, read, offs, max_steps)
    if mode == "merge":
        return MergingStudy(cp, read, offs, max_steps, n_threads)
    return IndependentStudy(cp, read, offs, max_steps, n_threads)


class _Collected:
    """Per-trial results gathered batch by batch (in the caller's trial order)."""

    def __init__(self, n: int):
        self.n = n
        self.done = np.zeros(n, dtype=bool)
        self.reached = np.zeros(n, dtype=bool)
        self.final_pos = np.zeros(n, dtype=np.int64)
        self.visited = np.zeros(n, dtype=np.int64)
        self.executed = 0

    def ticker(self, progress: Progress | None):
        before = int(self.done.sum())

        def tick(status: np.ndarray) -> None:
            if progress is not None:
                progress(before + int((status != RUNNING).sum()), self.n)

        return tick

    def add(self, idx: np.ndarray, study) -> None:
        ended = (study.status == REACHED) | (study.status == EXHAUSTED)
        self.done[idx] = ended
        self.reached[idx] = study.status == REACHED
        self.final_pos[idx] = study.final_pos
        self.visited[idx] = study.visited()
        self.executed += int(study.executed)

    def trial_set(self, offs: np.ndarray, meta: dict, complete: bool) -> TrialSet:
        keep = self.done if not complete else np.ones(self.n, dtype=bool)
        reached = self.reached[keep]
        steps = np.where(reached, self.final_pos[keep] - offs[keep], -1).astype(np.int64)
        return TrialSet(
            offsets=offs[keep].copy(),
            steps=steps,
            reached=reached,
            visited=self.visited[keep],
            complete=complete,
            executed_steps=self.executed,
            **meta,
        )
