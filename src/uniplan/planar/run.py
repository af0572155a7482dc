"""Runs and studies of planar plans on the exact lattice.

Every position a plan can reach is x_I + (i, j) * h with h = s0 * 2^-M, integers i, j
(int64) and the lattice depth M = 50 - ceil(log2(max(W, H) / s0)) (49 for the default
s0 = W/2 on a square box), so |i|, |j| < 2^50 and the float point x_I + i * h used for
collision tests is a function of (i, j) alone: no rounding error accumulates over a
run. A plan that asks for a step finer than s0 * 2^-M stops with the outcome
``DEPTH_LIMIT`` (the scale-free plan with w = 1 needs depth M only after more than
2^(M(M+1)/2) stages; the dynamic plan after M consecutive halvings).

Digits are read in chunks (4096 steps at first, doubling to 2^22), so memory stays
bounded however long the run. Trials run on a pool of threads (the kernels release the
GIL); each trial is independent, so results do not depend on the thread count.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING

import numpy as np

from uniplan.checks import check_max_steps
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_MAX_STEPS
from uniplan.planar import _blocks, _kernels, blocks
from uniplan.planar import _walks as K
from uniplan.planar.distinct import DistinctPoints
from uniplan.planar.plans import DynamicStepPlan, PlanarPlan
from uniplan.planar.problem import PlanarProblem
from uniplan.planar.results import PlanarRunResult
from uniplan.plans.rich import resolve_source

if TYPE_CHECKING:
    from uniplan.engine.results import TrialSet

__all__ = ["DEFAULT_MAX_STEPS", "lattice_depth", "planar_trials", "run_planar", "trials_at"]

_FIRST_CHUNK = 1 << 12
_MAX_CHUNK = 1 << 22
_COUNTING_CHUNK = 1 << 18  # steps per chunk when positions are recorded for counting
_LATTICE_BITS = 50


def lattice_depth(world, s0: float) -> int:
    """Finest depth M such that x_I + (i, j) * s0 * 2^-M keeps |i|, |j| < 2^50."""
    ratio = max(world.width, world.height) / s0
    depth = _LATTICE_BITS - max(0, math.ceil(math.log2(ratio)))
    if depth < 0:
        raise InputError(f"s0 = {s0}: too small for a world of size {ratio * s0} (ratio > 2^50)")
    return depth


def _check_budget(max_steps) -> int:
    return DEFAULT_MAX_STEPS if max_steps is None else check_max_steps(max_steps)


class _Setup:
    """Arrays shared by all runs of one (problem, plan kind, budget)."""

    def __init__(
        self,
        problem: PlanarProblem,
        plan: PlanarPlan,
        max_steps: int,
        record: bool,
        count_visited: bool,
        tables: bool = True,
    ) -> None:
        world = problem.world
        self.s0 = plan.unit_step(world)
        self.depth = lattice_depth(world, self.s0)
        self.h = math.ldexp(self.s0, -self.depth)
        (x_i, y_i), (x_g, y_g) = problem.start, problem.goal
        r = problem.goal_radius
        self.fp = np.array([x_i, y_i, self.h, x_g, y_g, r * r], dtype=np.float64)
        mode = 0 if problem.collision == "endpoint" else 1
        self.ip = np.array(
            [self.depth, max_steps, mode, int(record), int(count_visited), int(tables)],
            dtype=np.int64,
        )
        self.dynamic = isinstance(plan, DynamicStepPlan)
        if not self.dynamic:
            self.seg_first, self.seg_exp = plan.schedule(max_steps)
        self.geo = problem.compiled
        self.start_in_goal = problem.in_goal(problem.start)
        # the dynamic plan's block table (endpoint model only; direct tests otherwise)
        self.blocks = blocks.no_block_table(2)
        if self.dynamic and tables and mode == 0:
            self.blocks = blocks.problem_block_table(
                problem, s0=self.s0, depth=self.depth, d=2, max_steps=max_steps,
                bounds=lambda: _blocks.lattice_bounds(self.fp, self.geo.gp),
                classify=lambda geom: _blocks.classify_blocks(
                    self.geo, self.fp, geom,
                    blocks.classification_margin(self.geo.gp[:4], self.fp[:2]),
                ),
            )  # fmt: skip


def _advance(setup: _Setup, ip: np.ndarray, digits: np.ndarray, state, keys, traj):
    if setup.dynamic:
        if setup.blocks[0].size:  # (the runs never count visits in this kernel)
            walk = K.walk_dynamic_blocks_recorded if ip[3] else K.walk_dynamic_blocks
            walk(setup.geo, setup.fp, ip, digits, state, traj, setup.blocks)
            return keys
        return K.walk_dynamic(setup.geo, setup.fp, ip, digits, state, keys, traj)
    return K.walk_schedule(
        setup.geo, setup.fp, ip, digits, setup.seg_first, setup.seg_exp, state, keys, traj
    )


def _execute(setup: _Setup, plan: PlanarPlan, source, max_steps: int, record: bool):
    """Walk the plan chunk by chunk; returns the run state and the trajectory chunks.

    The dynamic plan counts distinct positions by recording them and sorting
    (:class:`DistinctPoints`) rather than in the kernel's hash set (cache misses).
    """
    state = np.zeros(8, dtype=np.int64)
    keys, count = _kernels.visit(_kernels.new_visit_set(1024), 0, 0, 0)
    state[6] = count
    setup_ip = setup.ip
    distinct = None
    if setup.dynamic and setup.ip[4]:
        distinct = DistinctPoints()
        setup_ip = setup.ip.copy()
        setup_ip[3], setup_ip[4] = 1, 0  # record positions, no hash set
    chunks: list[np.ndarray] = []
    if setup.start_in_goal:
        state[5] = K.REACHED
    chunk = _FIRST_CHUNK
    while state[5] == K.RUNNING:
        n_steps = int(min(chunk, max_steps - state[2]))
        digits = np.ascontiguousarray(
            source.digits(plan.offset + int(state[7]), n_steps * plan.digits_per_step, base=4),
            dtype=np.uint8,
        )
        traj = np.empty((n_steps if record or distinct else 0, 3), dtype=np.int64)
        before = int(state[2])
        keys = _advance(setup, setup_ip, digits, state, keys, traj)
        taken = traj[: int(state[2]) - before]
        if record:
            chunks.append(taken)
        if distinct is not None:
            distinct.add(taken)
        chunk = min(2 * chunk, _MAX_CHUNK if distinct is None else _COUNTING_CHUNK)
    if distinct is not None:
        state[6] = distinct.count
    return state, chunks


def _result(setup: _Setup, plan: PlanarPlan, state, chunks, max_steps, record):
    return PlanarRunResult.from_state(
        plan, state, state[:2], setup.fp[:2], setup.h, setup.s0, setup.depth,
        bool(setup.ip[4]), chunks, max_steps, record,
    )  # fmt: skip


def run_planar(
    problem: PlanarProblem,
    plan: PlanarPlan,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    record_trajectory: bool = False,
    count_visited: bool = True,
    tables: bool = True,
) -> PlanarRunResult:
    """Execute a planar plan from x_I until x enters X_G = B_r(x_G) ∩ int X.

    Parameters
    ----------
    problem : PlanarProblem
    plan : ScaleFreePlan, DynamicStepPlan or FixedStepPlan
    max_steps : int
        Budget of actions (default 10^7); the run stops with ``BUDGET_EXHAUSTED``.
    record_trajectory : bool
        Keep positions, lattice coordinates and step sizes of every step.
    count_visited : bool
        Count distinct positions (a hash set; costs some speed).
    tables : bool
        Tabulate long segments of a schedule plan on their coset lattice, and walk the
        dynamic plan (endpoint model) through the problem's block table (same results,
        faster; ``False`` forces a direct collision test per step).
    """
    if not isinstance(plan, PlanarPlan):
        raise InputError(f"plan: expected a planar plan, got {type(plan).__name__}")
    max_steps = _check_budget(max_steps)
    if not isinstance(problem, PlanarProblem):
        raise InputError(f"problem: expected a PlanarProblem, got {type(problem).__name__}")
    setup = _Setup(problem, plan, max_steps, record_trajectory, count_visited, tables)
    state, chunks = _execute(setup, plan, resolve_source(plan.source), max_steps, record_trajectory)
    return _result(setup, plan, state, chunks, max_steps, record_trajectory)


class LockedSource:
    """Serialise digit reads: digit sources are not promised to be thread-safe."""

    def __init__(self, source) -> None:
        self._source = source
        self._lock = threading.Lock()
        self.name = getattr(source, "name", str(source))

    def digits(self, offset: int, count: int, base: int = 4):
        with self._lock:
            return self._source.digits(offset, count, base=base)


def planar_trials(
    problem: PlanarProblem,
    plan: PlanarPlan,
    n: int = 1000,
    spacing: int = 100_000,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    offsets: Sequence[int] | None = None,
    threads: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    count_visited: bool = True,
    tables: bool = True,
) -> TrialSet:
    """Trial i = 1..n from digit offset plan.offset + (i - 1) * spacing (convention 5).

    The same as :func:`uniplan.engine.trials` on a planar problem (which it calls).
    """
    from uniplan.engine import trials

    return trials(
        problem, plan, n=n, spacing=spacing, max_steps=_check_budget(max_steps),
        offsets=offsets, threads=threads, progress=progress, count_visited=count_visited,
        tables=tables,
    )  # fmt: skip


def trials_at(
    problem: PlanarProblem,
    plan: PlanarPlan,
    *,
    offsets: np.ndarray,
    spacing: int | None,
    max_steps: int,
    threads: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    coalesce: str = "auto",
    count_visited: bool = True,
    tables: bool = True,
) -> TrialSet:
    """Trials of a planar plan at the given (validated) offsets; the runner's ``trials``.

    Returns a :class:`uniplan.engine.TrialSet` (steps -1 where not reached) whose
    ``extra`` holds the plan parameters and the problem. ``threads`` defaults to the
    number of CPUs; ``progress(done, total)`` is called from the calling thread as trials
    finish (in order). On Ctrl-C the running trials finish and
    :class:`uniplan.engine.TrialsInterrupted` carries the finished prefix
    (``complete=False``). Exact coalescing does not apply (``coalesce`` is "auto" or
    "off", checked by the caller).
    """
    explicit = spacing is None
    setup = _Setup(problem, plan, max_steps, False, count_visited, tables)
    source = LockedSource(resolve_source(plan.source))
    steps = np.full(offsets.size, -1, dtype=np.int64)
    reached = np.zeros(offsets.size, dtype=bool)
    visited = np.zeros(offsets.size, dtype=np.int64)

    def one(k: int) -> int:
        state, _ = _execute(setup, plan.with_offset(int(offsets[k])), source, max_steps, False)
        reached[k] = state[5] == K.REACHED
        steps[k] = state[2] if reached[k] else -1
        visited[k] = state[6] if count_visited else -1
        return k

    workers = threads or _cpu_count()
    context, tail = (problem, plan, source), (explicit, spacing, max_steps, workers)
    done = 0
    pool = ThreadPoolExecutor(max_workers=max(1, workers))
    try:
        for done, _ in enumerate(pool.map(one, range(offsets.size)), start=1):
            if progress is not None:
                progress(done, offsets.size)
    except KeyboardInterrupt:
        pool.shutdown(wait=True, cancel_futures=True)
        from uniplan.engine import TrialsInterrupted

        keep = slice(0, done)  # pool.map yields in order: trials [0, done) are finished
        parts = (offsets[keep], steps[keep], reached[keep], visited[keep])
        raise TrialsInterrupted(_trial_set(*context, *parts, *tail, complete=False)) from None
    pool.shutdown(wait=True)
    return _trial_set(*context, offsets, steps, reached, visited, *tail)


def _trial_set(
    problem,
    plan,
    source,
    offsets,
    steps,
    reached,
    visited,
    explicit,
    spacing,
    max_steps,
    workers,
    complete=True,
) -> TrialSet:
    from uniplan.engine.results import TrialSet

    return TrialSet(
        offsets=offsets,
        steps=steps,
        reached=reached,
        visited=visited,
        world=problem.world.name,
        source=source.name,
        spacing=None if explicit else int(spacing),
        max_steps=max_steps,
        complete=complete,
        executed_steps=int(np.where(reached, steps, max_steps).sum()),
        extra={**plan.params(), **problem.to_json(), "threads": workers},
    )


def _cpu_count() -> int:
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
