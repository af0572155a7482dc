"""Runs and trials of the continuous plans, in any dimension d >= 2.

Every position is x_I + p * h with h = s0 * 2^-M, p in Z^d (int64) and the lattice depth
M = 50 - ceil(log2(max extent / s0)) (49 for the default s0 = W/2 on a cube), so
|p_k| < 2^50 and the float point x_I + p * h used for collision tests is a function of
p alone: no rounding error accumulates over a run. A plan that asks for a step finer
than s0 * 2^-M stops with the outcome ``DEPTH_LIMIT`` (the scale-free plan with w = 1
needs depth M only after more than 2^(M(M+1)/2) stages; the dynamic plan after M
consecutive halvings).

Digits are read in base 2d, in chunks (4096 steps at first, doubling to 2^22), so memory
stays bounded however long the run. Trials run on a pool of threads (the kernels release
the GIL); each trial is independent, so results do not depend on the thread count.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np

from uniplan.checks import check_max_steps
from uniplan.continuous import _dynamic, _lazy, _walks, blocks
from uniplan.continuous._kernels import _EMPTY, _insert
from uniplan.continuous.distinct import DistinctPoints
from uniplan.continuous.plans import ContinuousPlan, resolve_source
from uniplan.continuous.problem import ContinuousProblem
from uniplan.continuous.results import ContinuousRunResult
from uniplan.digits import LockedSource
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_MAX_STEPS

__all__ = ["check_depth_cap", "lattice_depth", "run_continuous", "trials_at", "walk_through_goal"]

_FIRST_CHUNK = 1 << 12
_MAX_CHUNK = 1 << 22
_COUNTING_CHUNK = 1 << 18  # steps per chunk when positions are recorded for counting
_LATTICE_BITS = 50


def lattice_depth(world, s0: float) -> int:
    """Finest depth M such that x_I + p * s0 * 2^-M keeps every |p_k| < 2^50."""
    extent = max(world.extents)
    bits = math.log2(extent) - math.log2(s0)  # no overflow for a subnormal s0
    depth = _LATTICE_BITS - max(0, math.ceil(bits))
    if depth < 0:
        raise InputError(f"s0 = {s0}: too small for a world of size {extent} (ratio > 2^50)")
    return depth


def check_problem(problem, plan) -> int | None:
    """Refuse a problem or plan that is not continuous; returns :func:`check_depth_cap`."""
    if not isinstance(problem, ContinuousProblem):
        raise InputError(f"problem: expected a ContinuousProblem, got {type(problem).__name__}")
    if not isinstance(plan, ContinuousPlan):
        raise InputError(f"plan: expected a continuous plan, got {type(plan).__name__}")
    return check_depth_cap(problem.world, plan)


def check_depth_cap(world, plan) -> int | None:
    """The cap M of ``dynamic:depth=M``, checked against the lattice depth (None: no cap).

    Raises
    ------
    InputError
        When s0 * 2^-M is finer than the exact lattice of the world and s0.
    """
    cap = getattr(plan, "depth", None)
    if cap is not None:
        finest = lattice_depth(world, plan.unit_step(world))
        if cap > finest:
            raise InputError(
                f"depth={cap}: expected at most {finest} for this world and s0 (the step "
                f"s0 * 2^-{cap} is finer than the exact lattice s0 * 2^-{finest})"
            )
    return cap


class _Setup:
    """Arrays shared by all runs of one (problem, plan kind, budget)."""

    def __init__(self, problem, plan, max_steps, record, count_visited, tables):
        world = problem.world
        self.d = world.d
        self.walk, self.per = plan.walk, plan.digits_per_step
        self.s0 = plan.unit_step(world)
        self.depth = lattice_depth(world, self.s0)
        self.h = math.ldexp(self.s0, -self.depth)
        r = problem.goal_radius
        self.fp = np.array([problem.start, problem.goal], dtype=np.float64)
        self.fs = np.array([self.h, r * r], dtype=np.float64)
        mode = 0 if problem.collision == "endpoint" else 1
        cap = getattr(plan, "depth", None)
        self.ip = np.array(
            [self.depth, max_steps, mode, int(record), int(count_visited), int(tables),
             self.depth + 1 if cap is None else cap],
            dtype=np.int64,
        )  # fmt: skip
        if self.walk == "schedule":
            self.seg_first, self.seg_exp = plan.schedule(max_steps)
        self.geo = problem.compiled
        self.start_in_goal = problem.in_goal(problem.start)
        lazy = tables and mode == 0 and self.walk == "schedule"
        self.levels = _lazy.table_levels(
            self.geo.box, problem.start, self.s0,
            self.depth if lazy and self.d <= _walks.TABLE_MAX_DIMENSION else -1,
            _walks.TABLE_MAX_POINTS,
        )  # fmt: skip
        # the dynamic plan's block table (with its line bits in the segment model)
        self.blocks = blocks.no_block_table(self.d)
        if self.walk == "dynamic" and tables and cap is None:
            self.blocks = blocks.problem_block_table(
                problem, self.fp, self.fs, s0=self.s0, depth=self.depth, max_steps=max_steps,
                segment=mode == 1,
            )  # fmt: skip


def _walk_schedule(setup, ip, digits, state, pos, keys, traj, lt):
    return _walks.walk_schedule(
        setup.geo, setup.fp, setup.fs, ip, digits, setup.seg_first, setup.seg_exp,
        state, pos, keys, traj, lt,
    )  # fmt: skip


def _walk_dynamic(setup, ip, digits, state, pos, keys, traj, lt):
    """The dynamic plan or ``bump-halve`` (``plan.digits_per_step`` 2 or 1): through the
    block table if it has one (those walks never count visits in the kernel)."""
    if lt[0].size:
        walk = (_dynamic.walk_dynamic_blocks, _dynamic.walk_dynamic_segments)[int(ip[2])]
        walk(setup.geo, setup.fp, setup.fs, ip, digits, state, pos, traj, lt, bool(ip[3]))
        return keys
    return _dynamic.walk_dynamic(
        setup.geo, setup.fp, setup.fs, ip, digits, state, pos, keys, traj, setup.per
    )


#: plan.walk -> the chunk walker (every plan kind of :data:`runner.PLAN_KINDS` names one).
WALKS: dict[str, Callable] = {
    "schedule": _walk_schedule,
    "dynamic": _walk_dynamic,
    "bump": _walk_dynamic,
}


def _execute(setup: _Setup, plan, source, max_steps: int, record: bool, on_chunk=None):
    """Walk the plan chunk by chunk; returns the run state, position and trajectory chunks.

    The dynamic plan counts distinct positions by recording them and sorting
    (:class:`DistinctPoints`) rather than in the kernel's hash set (cache misses).
    With ``on_chunk``, each chunk's trajectory rows go to ``on_chunk(rows)`` instead of
    being kept.
    """
    d = setup.d
    state = np.zeros(8, dtype=np.int64)
    pos = np.zeros(d, dtype=np.int64)
    keys = np.full((1024, d), _EMPTY, dtype=np.int64)  # the set of visited lattice points
    state[6] = _insert(keys, 0, pos)  # the start is visited
    ip = setup.ip
    distinct = None
    if setup.walk == "dynamic" and setup.ip[4]:
        distinct = DistinctPoints((0,) * d)
        ip = setup.ip.copy()
        ip[3], ip[4] = 1, 0  # record positions, no hash set
    chunks: list[np.ndarray] = []
    if setup.start_in_goal:
        state[5] = _walks.REACHED
    chunk = _FIRST_CHUNK
    walk = WALKS[setup.walk]
    lt = _lazy.new_table(setup.levels) if setup.walk == "schedule" else setup.blocks
    while state[5] == _walks.RUNNING:
        n_steps = int(min(chunk, max_steps - state[2]))
        first = plan.offset + int(state[7])
        digits = np.ascontiguousarray(
            source.digits(first, n_steps * plan.digits_per_step, base=2 * d), dtype=np.uint8
        )
        if digits.size < plan.digits_per_step:
            raise InputError(f"digit source: no digits at position {first}")
        traj = np.empty((n_steps if record or distinct else 0, d + 1), dtype=np.int64)
        before = int(state[2])
        keys = walk(setup, ip, digits, state, pos, keys, traj, lt)
        taken = traj[: int(state[2]) - before]
        if on_chunk is not None:
            on_chunk(taken)
        elif record:
            chunks.append(taken)
        if distinct is not None:
            distinct.add(taken[:, :d])
        chunk = min(2 * chunk, _MAX_CHUNK if distinct is None else _COUNTING_CHUNK)
    if distinct is not None:
        state[6] = distinct.count
    return state, pos, chunks


def run_continuous(
    problem: ContinuousProblem,
    plan: ContinuousPlan,
    max_steps: int | None = DEFAULT_MAX_STEPS,
    record_trajectory: bool = False,
    count_visited: bool = True,
    tables: bool = True,
) -> ContinuousRunResult:
    """Execute a plan from x_I until x enters X_G = B_r(x_G) ∩ int X.

    Parameters
    ----------
    problem : ContinuousProblem
    plan : ScaleFreePlan, DynamicStepPlan, FixedStepPlan or BumpHalvePlan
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
    """
    check_problem(problem, plan)
    max_steps = DEFAULT_MAX_STEPS if max_steps is None else check_max_steps(max_steps)
    setup = _Setup(problem, plan, max_steps, record_trajectory, count_visited, tables)
    source = resolve_source(plan.source)
    state, pos, chunks = _execute(setup, plan, source, max_steps, record_trajectory)
    result = ContinuousRunResult.from_state(
        plan, state, pos, setup.fp[0], setup.h, setup.s0, setup.depth, bool(setup.ip[4]),
        chunks, max_steps, record_trajectory,
    )  # fmt: skip
    return dataclasses.replace(result, problem=problem)


def walk_through_goal(
    problem: ContinuousProblem,
    plan: ContinuousPlan,
    max_steps: int,
    on_chunk: Callable[[np.ndarray], None],
) -> tuple[float, float]:
    """Execute ``max_steps`` steps of the plan without stopping at X_G (the Section 5
    robot keeps executing after its goal detector fires), passing the trajectory on.

    ``on_chunk(rows)`` receives, chunk by chunk in order, int64 rows (p_1..p_d, e): the
    lattice position p after each step (x = x_I + p h) and the step exponent. The moves
    are those of :func:`run_continuous` (same collision model and digits); only the goal
    test is switched off, so the walk always runs the full budget (or stops at the depth
    limit). Returns (h, s0): the lattice unit and the unit step.
    """
    check_problem(problem, plan)
    max_steps = check_max_steps(max_steps)
    setup = _Setup(problem, plan, max_steps, True, False, plan.walk == "schedule")
    setup.fs[1] = -1.0  # r^2 < 0: no point is in the goal ball
    setup.start_in_goal = False
    _execute(setup, plan, resolve_source(plan.source), max_steps, True, on_chunk)
    return setup.h, setup.s0


def trials_at(
    problem: ContinuousProblem,
    plan: ContinuousPlan,
    *,
    offsets: np.ndarray,
    spacing: int | None,
    max_steps: int,
    threads: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    coalesce: str = "auto",
    count_visited: bool = True,
    tables: bool = True,
):
    """Trials at the given (validated) offsets; the runner's ``trials``.

    Returns a :class:`uniplan.engine.TrialSet` (steps -1 where not reached) whose
    ``extra`` holds the plan parameters and the problem. Exact coalescing does not apply
    (``coalesce`` is "auto" or "off", checked by :func:`uniplan.engine.trials`). Ctrl-C
    raises :class:`uniplan.engine.TrialsInterrupted` carrying the finished prefix.
    """
    from uniplan.engine.driver import run_trial_pool

    check_problem(problem, plan)
    setup = _Setup(problem, plan, max_steps, False, count_visited, tables)
    source = LockedSource(resolve_source(plan.source))

    def one(offset: int) -> tuple[int, bool, int]:
        state, _, _ = _execute(setup, plan.with_offset(offset), source, max_steps, False)
        reached = bool(state[5] == _walks.REACHED)
        return int(state[2]) if reached else -1, reached, int(state[6]) if count_visited else -1

    return run_trial_pool(
        one, np.asarray(offsets, dtype=np.int64), threads=threads, progress=progress,
        world=problem.world.name, source=source.name, spacing=spacing, max_steps=max_steps,
        extra={**plan.params(), **problem.to_json()}, digits_per_step=plan.digits_per_step,
    )  # fmt: skip
