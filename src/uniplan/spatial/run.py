"""Runs and trials of the scale-free, dynamic and fixed plans in d dimensions.

The runner of :class:`~uniplan.spatial.problem.SpatialProblem` (``problem.runner``):
``PLAN_KINDS``, ``DEFAULT_PLAN``, :func:`run` and :func:`trials`. Every position is
x_I + p * h with h = s0 * 2^-M, p in Z^d (int64) and M = 50 - ceil(log2(max extent /
s0)), so |p_k| < 2^50 and no rounding error accumulates. A plan asking for a step finer
than s0 * 2^-M stops with ``DEPTH_LIMIT``. In d = 2 runs go through the planar engine
(:mod:`uniplan.planar.run`): the results are those of today's planar worlds, bit for bit.

Digits are read in base 2d, in chunks (4096 steps at first, doubling to 2^22); trials run
on a pool of threads (the kernels release the GIL) and do not depend on its size.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from uniplan.checks import check_max_steps
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_MAX_STEPS
from uniplan.planar import DynamicStepPlan, PlanarPlan, blocks, run_planar
from uniplan.planar.distinct import DistinctPoints
from uniplan.planar.run import LockedSource
from uniplan.planar.run import trials_at as planar_trials_at
from uniplan.spatial import _blocks, _dynamic, _lazy, _walks
from uniplan.spatial._kernels import insert, new_visit_set
from uniplan.spatial.problem import SpatialProblem
from uniplan.spatial.results import SpatialRunResult

__all__ = ["lattice_depth", "run_spatial", "spatial_trials", "trials_at"]

_FIRST_CHUNK = 1 << 12
_MAX_CHUNK = 1 << 22
_COUNTING_CHUNK = 1 << 18
_LATTICE_BITS = 50


def lattice_depth(world, s0: float) -> int:
    """Finest depth M such that x_I + p * s0 * 2^-M keeps every |p_k| < 2^50."""
    ratio = max(world.extents) / s0
    depth = _LATTICE_BITS - max(0, math.ceil(math.log2(ratio)))
    if depth < 0:
        raise InputError(f"s0 = {s0}: too small for a world of size {ratio * s0} (ratio > 2^50)")
    return depth


def _check_budget(max_steps) -> int:
    return DEFAULT_MAX_STEPS if max_steps is None else check_max_steps(max_steps)


def _check(problem, plan) -> None:
    if not isinstance(problem, SpatialProblem):
        raise InputError(f"problem: expected a SpatialProblem, got {type(problem).__name__}")
    if not isinstance(plan, PlanarPlan):
        raise InputError(f"plan: expected a continuous plan, got {type(plan).__name__}")


class _Setup:
    """Arrays shared by all runs of one (problem, plan kind, budget)."""

    def __init__(self, problem: SpatialProblem, plan, max_steps, record, count_visited, tables):
        world = problem.world
        self.d = world.d
        self.s0 = plan.unit_step(world)
        self.depth = lattice_depth(world, self.s0)
        self.h = math.ldexp(self.s0, -self.depth)
        r = problem.goal_radius
        self.fp = np.array([problem.start, problem.goal], dtype=np.float64)
        self.fs = np.array([self.h, r * r], dtype=np.float64)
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
        lazy = tables and mode == 0 and not self.dynamic and self.d <= _walks.TABLE_MAX_DIMENSION
        self.levels = _lazy.table_levels(
            self.geo.box, problem.start, self.s0, self.depth if lazy else -1,
            _walks.TABLE_MAX_POINTS,
        )  # fmt: skip
        # the dynamic plan's block table (endpoint model only; direct tests otherwise)
        self.blocks = blocks.no_block_table(self.d)
        if self.dynamic and tables and mode == 0:
            self.blocks = blocks.problem_block_table(
                problem, s0=self.s0, depth=self.depth, d=self.d, max_steps=max_steps,
                bounds=lambda: _blocks.lattice_bounds(self.fp, self.fs, self.geo.box),
                classify=lambda geom: _blocks.classify_blocks(
                    self.geo, self.fp, self.fs, geom,
                    blocks.classification_margin(self.geo.box, self.fp[0]),
                ),
            )  # fmt: skip


def _advance(setup, ip, digits, state, pos, keys, traj, lt):
    if setup.dynamic:
        if lt[0].size:  # (the runs never count visits in this kernel)
            walk = _dynamic.walk_dynamic_blocks_recorded if ip[3] else _dynamic.walk_dynamic_blocks
            walk(setup.geo, setup.fp, setup.fs, ip, digits, state, pos, traj, lt)
            return keys
        return _dynamic.walk_dynamic(
            setup.geo, setup.fp, setup.fs, ip, digits, state, pos, keys, traj
        )
    return _walks.walk_schedule(
        setup.geo,
        setup.fp,
        setup.fs,
        ip,
        digits,
        setup.seg_first,
        setup.seg_exp,
        state,
        pos,
        keys,
        traj,
        lt,
    )


def _execute(setup: _Setup, plan, source, max_steps: int, record: bool):
    """Walk the plan chunk by chunk; returns the run state, position and trajectory chunks."""
    d = setup.d
    state = np.zeros(8, dtype=np.int64)
    pos = np.zeros(d, dtype=np.int64)
    keys = new_visit_set(1024, d)
    state[6] = insert(keys, 0, pos)  # the start is visited
    ip = setup.ip
    distinct = None
    if setup.dynamic and setup.ip[4]:
        distinct = DistinctPoints((0,) * d)
        ip = setup.ip.copy()
        ip[3], ip[4] = 1, 0
    chunks: list[np.ndarray] = []
    if setup.start_in_goal:
        state[5] = _walks.REACHED
    chunk = _FIRST_CHUNK
    base = 2 * d
    lt = setup.blocks if setup.dynamic else _lazy.new_table(setup.levels)
    while state[5] == _walks.RUNNING:
        n_steps = int(min(chunk, max_steps - state[2]))
        digits = np.ascontiguousarray(
            source.digits(plan.offset + int(state[7]), n_steps * plan.digits_per_step, base=base),
            dtype=np.uint8,
        )
        traj = np.empty((n_steps if record or distinct else 0, d + 1), dtype=np.int64)
        before = int(state[2])
        keys = _advance(setup, ip, digits, state, pos, keys, traj, lt)
        taken = traj[: int(state[2]) - before]
        if record:
            chunks.append(taken)
        if distinct is not None:
            distinct.add(taken[:, :d])
        chunk = min(2 * chunk, _MAX_CHUNK if distinct is None else _COUNTING_CHUNK)
    if distinct is not None:
        state[6] = distinct.count
    return state, pos, chunks


def _result(setup: _Setup, plan, state, pos, chunks, max_steps, record) -> SpatialRunResult:
    return SpatialRunResult.from_state(
        plan, state, pos, setup.fp[0], setup.h, setup.s0, setup.depth, bool(setup.ip[4]),
        chunks, max_steps, record, dimension=setup.d,
    )  # fmt: skip


def run_spatial(
    problem: SpatialProblem,
    plan: PlanarPlan,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    record_trajectory: bool = False,
    count_visited: bool = True,
    tables: bool = True,
    engine: str = "auto",
) -> SpatialRunResult:
    """Execute a plan from x_I until x enters X_G = B_r(x_G) ∩ int X.

    Parameters
    ----------
    problem : SpatialProblem
    plan : ScaleFreePlan, DynamicStepPlan or FixedStepPlan
        Its digits are read in base 2d.
    max_steps : int
        Budget of actions (default 10^7); the run stops with ``BUDGET_EXHAUSTED``.
    record_trajectory : bool
        Keep positions, lattice coordinates and step sizes of every step.
    count_visited : bool
        Count distinct positions.
    tables : bool
        Walk schedule plans through tables of their coset lattices (same results):
        filled lazily and kept across segments in the endpoint model, filled up front
        for long segments in the segment model; the dynamic plan (endpoint model)
        through the problem's block table. ``False`` tests every step directly.
    engine : {"auto", "planar", "spatial"}
        In d = 2 "auto" runs the planar engine; "spatial" forces the d-dimensional
        kernels (they give the same results; used by the tests).
    """
    _check(problem, plan)
    max_steps = _check_budget(max_steps)
    if _planar_engine(problem, engine):
        return SpatialRunResult.from_planar(
            run_planar(problem.planar, plan, max_steps, record_trajectory, count_visited, tables)
        )
    setup = _Setup(problem, plan, max_steps, record_trajectory, count_visited, tables)
    state, pos, chunks = _execute(
        setup, plan, resolve_source(plan.source), max_steps, record_trajectory
    )
    return _result(setup, plan, state, pos, chunks, max_steps, record_trajectory)


def _planar_engine(problem: SpatialProblem, engine: str) -> bool:
    if engine not in ("auto", "planar", "spatial"):
        raise InputError(f"engine: expected auto, planar or spatial, got {engine!r}")
    if problem.d != 2 or engine == "spatial":
        if problem.world.polygons:
            raise InputError("engine: polygons need the planar engine (d = 2)")
        if engine == "planar":
            raise InputError(
                f"engine: the planar engine needs d = 2, this world has d = {problem.d}"
            )
        return False
    return True


def resolve_source(source):
    """A digit source object (a name is resolved with :func:`uniplan.digits.get_source`)."""
    if isinstance(source, str):
        from uniplan.digits import get_source

        return get_source(source)
    if not hasattr(source, "digits"):
        raise InputError(f"source: expected a digit source name or object, got {source!r}")
    return source


def spatial_trials(
    problem: SpatialProblem,
    plan: PlanarPlan,
    n: int = 1000,
    spacing: int = 100_000,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    offsets: Sequence[int] | None = None,
    **options,
):
    """Trial i = 1..n from digit offset plan.offset + (i - 1) * spacing (convention 5).

    The validating front of :func:`trials_at` (``uniplan.engine.trials`` does the same
    for every kind of problem); ``options`` are those of :func:`trials_at`.
    """
    from uniplan.engine.dispatch import trial_offsets

    _check(problem, plan)
    max_steps = _check_budget(max_steps)
    offs, spacing_used = trial_offsets(plan.offset, n, spacing, offsets, max_steps)
    return trials_at(
        problem, plan, offsets=offs, spacing=spacing_used, max_steps=max_steps, **options
    )


def trials_at(
    problem: SpatialProblem,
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
    engine: str = "auto",
):
    """Trials at the given (validated) offsets; the runner's ``trials``.

    Returns a :class:`uniplan.engine.TrialSet` (steps -1 where not reached). Exact
    coalescing of trials that share digits is refused, as in the plane (``coalesce``
    "auto" or "off"). Ctrl-C raises :class:`uniplan.engine.TrialsInterrupted` carrying
    the finished prefix. ``engine`` as in :func:`run_spatial`.
    """
    _check(problem, plan)
    if coalesce not in ("off", "auto"):
        raise InputError(
            f"coalesce {coalesce!r}: applies to discrete worlds only (this one is continuous)"
        )
    offsets = np.asarray(offsets, dtype=np.int64)
    if _planar_engine(problem, engine):
        return planar_trials_at(
            problem.planar, plan, offsets=offsets, spacing=spacing, max_steps=max_steps,
            threads=threads, progress=progress, coalesce=coalesce,
            count_visited=count_visited, tables=tables,
        )  # fmt: skip
    explicit = spacing is None
    setup = _Setup(problem, plan, max_steps, False, count_visited, tables)
    source = LockedSource(resolve_source(plan.source))
    steps = np.full(offsets.size, -1, dtype=np.int64)
    reached = np.zeros(offsets.size, dtype=bool)
    visited = np.zeros(offsets.size, dtype=np.int64)

    def one(k: int) -> int:
        state, _, _ = _execute(setup, plan.with_offset(int(offsets[k])), source, max_steps, False)
        reached[k] = state[5] == _walks.REACHED
        steps[k] = state[2] if reached[k] else -1
        visited[k] = state[6] if count_visited else -1
        return k

    workers = max(1, threads or _cpu_count())
    done = 0
    pool = ThreadPoolExecutor(max_workers=workers)
    meta = (problem, plan, source.name, explicit, spacing, max_steps, workers)
    try:
        for done, _ in enumerate(pool.map(one, range(offsets.size)), start=1):
            if progress is not None:
                progress(done, offsets.size)
    except KeyboardInterrupt:
        pool.shutdown(wait=True, cancel_futures=True)
        from uniplan.engine import TrialsInterrupted

        part = slice(0, done)
        arrays = (offsets[part], steps[part], reached[part], visited[part])
        raise TrialsInterrupted(_trial_set(*meta, *arrays, complete=False)) from None
    pool.shutdown(wait=True)
    return _trial_set(*meta, offsets, steps, reached, visited)


def _trial_set(
    problem,
    plan,
    source,
    explicit,
    spacing,
    max_steps,
    workers,
    offsets,
    steps,
    reached,
    visited,
    complete=True,
):
    from uniplan.engine.results import TrialSet

    return TrialSet(
        offsets=offsets,
        steps=steps,
        reached=reached,
        visited=visited,
        world=problem.world.name,
        source=source,
        spacing=None if explicit else int(spacing),
        max_steps=max_steps,
        complete=complete,
        executed_steps=int(np.where(reached, steps, max_steps).sum()),
        extra={**plan.params(), **problem.to_json(), "threads": workers},
    )


def _cpu_count() -> int:
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
