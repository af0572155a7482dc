"""Blind universal plans side by side with OMPL's RRT and RRTConnect (continuous, any d).

The two kinds of method are measured in the same units where that is honest:

* OMPL's planners see the map: every call of the state validity checker (sampled states
  and the discretised motion checks, at OMPL's default resolution of 1% of the space's
  extent) is counted, until the first solution reaches the goal ball;
* uniplan's plans are blind: one step applies one action and asks the world one question
  (is the endpoint, or with ``collision="segment"`` the whole segment, free?), so steps
  are its validity checks.

Both report success within a budget, wall time and the length of the path actually
travelled (for uniplan: the moves that were not blocked). OMPL runs are seeded with
``ompl.util.RNG.setSeed`` before each planner is built, which makes them reproducible
(the same checks in any process); uniplan trial i reads the digits from offset
``(i - 1) * spacing``. ``ompl`` is imported inside the functions that need it.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.checks import check_int, check_seed
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_SPACING

__all__ = [
    "OMPL_PLANNERS",
    "UNIPLAN_PLANS",
    "ComparisonRow",
    "MethodRun",
    "compare",
    "compare_worlds",
    "markdown_table",
    "ompl_available",
    "run_ompl",
    "run_uniplan",
    "summarise",
    "supports",
]

OMPL_PLANNERS = ("RRT", "RRTConnect")


def supports(problem: Any) -> bool:
    """Whether OMPL can plan on this problem (continuous problems of any dimension)."""
    return getattr(problem, "runner", None) == "uniplan.continuous.runner"


UNIPLAN_PLANS = ("scale-free", "dynamic")


@dataclass(frozen=True)
class MethodRun:
    """One run of one method on one planar problem.

    ``checks``: validity checks (OMPL) or steps (uniplan) until the goal ball was
    reached, None if it was not within the budget.
    """

    method: str
    solved: bool
    checks: int | None
    wall_time: float
    path_length: float | None
    seed: int

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict."""
        return {
            "method": self.method,
            "solved": self.solved,
            "checks": self.checks,
            "wall_time": self.wall_time,
            "path_length": self.path_length,
            "seed": self.seed,
        }


def ompl_available() -> bool:
    """True if the ``ompl`` Python bindings import."""
    try:
        import ompl.geometric  # noqa: F401
    except ImportError:
        return False
    return True


def _require_ompl():
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError as exc:
        raise InputError(f"OMPL is not installed (pip install 'uniplan[ompl]'): {exc}") from None
    return ob, og, ou


def _space(ob: Any, bounds: Sequence[float]):
    """RealVectorStateSpace(d) on the box [lo_1..lo_d, hi_1..hi_d]."""
    d = len(bounds) // 2
    space = ob.RealVectorStateSpace(d)
    box = ob.RealVectorBounds(d)
    for k in range(d):
        box.setLow(k, float(bounds[k]))
        box.setHigh(k, float(bounds[d + k]))
    space.setBounds(box)
    return space


def run_ompl(
    problem: Any,
    planner: str = "RRTConnect",
    seed: int = 1,
    time_limit: float = 1.0,
) -> MethodRun:
    """Solve one problem with OMPL's ``planner``; count validity checks until solved.

    ``problem`` is a continuous problem of dimension d (the space is
    ``RealVectorStateSpace(d)``): OMPL starts at its x_I,
    checks states with the world's free test (``ContinuousWorld.is_free``, int X) and
    aims at its goal ball. The goal is OMPL's ``GoalState`` at x_G with
    threshold r (the ball B_r(x_G)); ``seed`` (>= 1) goes to ``RNG.setSeed``.
    """
    if planner not in OMPL_PLANNERS:
        raise InputError(f"planner: expected one of {', '.join(OMPL_PLANNERS)}, got {planner!r}")
    seed = check_seed(seed, low=1)  # OMPL's RNG takes seeds >= 1
    ob, og, ou = _require_ompl()
    previous = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)  # re-seeding logs an error line; restored below
    try:
        return _solve(ob, og, ou, problem, planner, seed, float(time_limit))
    finally:
        ou.setLogLevel(previous)


def _solve(ob, og, ou, problem, planner: str, seed: int, time_limit: float):
    ou.RNG.setSeed(seed)
    space = _space(ob, problem.world.bounds)
    setup = og.SimpleSetup(space)
    calls = [0]

    d = len(problem.world.bounds) // 2

    def valid(state: Any) -> bool:
        calls[0] += 1
        return problem.world.is_free(tuple(state[k] for k in range(d)))

    setup.setStateValidityChecker(valid)
    start_state, goal_state = space.allocState(), space.allocState()
    for k in range(d):
        start_state[k], goal_state[k] = problem.start[k], problem.goal[k]
    setup.setStartAndGoalStates(start_state, goal_state, problem.goal_radius)
    setup.setPlanner(getattr(og, planner)(setup.getSpaceInformation()))
    began = time.perf_counter()
    setup.solve(time_limit)
    wall = time.perf_counter() - began
    solved = bool(setup.haveExactSolutionPath())
    length = float(setup.getSolutionPath().length()) if solved else None
    return MethodRun(planner, solved, calls[0] if solved else None, wall, length, seed)


def _make_plan(kind: str, source: Any, offset: int):
    from uniplan.continuous import DynamicStepPlan, ScaleFreePlan

    if kind == "scale-free":
        return ScaleFreePlan(source, offset=offset)
    if kind == "dynamic":
        return DynamicStepPlan(source, offset=offset)
    raise InputError(f"plan: expected one of {', '.join(UNIPLAN_PLANS)}, got {kind!r}")


def _travelled(trajectory: Any) -> float | None:
    if trajectory is None:
        return None
    points = np.asarray(trajectory, dtype=np.float64)
    if len(points) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def run_uniplan(
    problem: Any, kind: str, source: Any = "pi", offset: int = 0, max_steps: int = 100_000
) -> MethodRun:
    """Run uniplan's blind ``kind`` plan (``"scale-free"`` or ``"dynamic"``) once."""
    from uniplan.engine import run

    plan = _make_plan(kind, source, int(offset))
    began = time.perf_counter()
    result = run(problem, plan, int(max_steps), record_trajectory=True)
    wall = time.perf_counter() - began
    label = f"{kind} ({problem.collision})"
    length = _travelled(result.positions) if result.reached else None
    return MethodRun(label, bool(result.reached), result.steps, wall, length, int(offset))


@dataclass(frozen=True)
class ComparisonRow:
    """Summary of one method over n runs."""

    method: str
    n: int
    success_rate: float
    median_checks: float | None
    mean_checks: float | None
    median_wall_ms: float
    median_path_length: float | None

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict."""
        return dict(self.__dict__)


def summarise(runs: Sequence[MethodRun]) -> list[ComparisonRow]:
    """One :class:`ComparisonRow` per method, in first-seen order."""
    rows = []
    for method in dict.fromkeys(r.method for r in runs):
        mine = [r for r in runs if r.method == method]
        ok = [r for r in mine if r.solved]
        checks = [r.checks for r in ok]
        lengths = [r.path_length for r in ok if r.path_length is not None]
        rows.append(
            ComparisonRow(
                method,
                len(mine),
                len(ok) / len(mine),
                float(np.median(checks)) if checks else None,
                float(np.mean(checks)) if checks else None,
                float(np.median([r.wall_time for r in mine]) * 1e3),
                float(np.median(lengths)) if lengths else None,
            )
        )
    return rows


def compare(
    world: Any,
    n: int = 20,
    source: Any = "pi",
    spacing: int = DEFAULT_SPACING,
    max_steps: int = 100_000,
    time_limit: float = 1.0,
    planners: Sequence[str] = OMPL_PLANNERS,
    plans: Sequence[str] = UNIPLAN_PLANS,
    collisions: Sequence[str] = ("endpoint", "segment"),
    progress: Any = None,
) -> list[MethodRun]:
    """All methods on one planar world (its default start, goal and goal radius), n runs each.

    OMPL planner runs use seeds 1..n; uniplan runs use offsets ``(i - 1) * spacing``.
    ``progress``, if given, is called with ``(done, total)`` after each run.
    """
    n, spacing = check_int(n, "n", low=1), check_int(spacing, "spacing", low=0)
    base = world.make_problem()
    jobs: list[Any] = [(run_ompl, (base, p, i + 1, time_limit)) for p in planners for i in range(n)]
    for collision in collisions:
        problem = dataclasses.replace(base, collision=collision)
        jobs += [
            (run_uniplan, (problem, kind, source, i * spacing, max_steps))
            for kind in plans
            for i in range(n)
        ]
    _warm_up(jobs)
    runs = []
    for done, (func, args) in enumerate(jobs, start=1):
        runs.append(func(*args))
        if progress is not None:
            progress(done, len(jobs))
    return runs


def _warm_up(jobs: list) -> None:
    """Run the first job of each method once, untimed (numba compiles, OMPL loads)."""
    seen = set()
    for func, args in jobs:
        key = (func, args[1], args[0].collision)  # (planner or plan kind, collision)
        if key not in seen:
            seen.add(key)
            func(*args)


def compare_worlds(
    specs: Sequence[Any],
    n: int = 20,
    source: Any = "pi",
    spacing: int = DEFAULT_SPACING,
    max_steps: int = 100_000,
    time_limit: float = 1.0,
    progress: Any = None,
) -> dict[str, Any]:
    """:func:`compare` on several worlds (specs, paths or ``ContinuousWorld``) as one JSON dict.

    ``progress(done, total, label)`` is called after each run.
    """
    from uniplan.loading import load_world

    worlds = [w if hasattr(w, "is_free") else load_world(w) for w in specs]
    out = []
    for k, world in enumerate(worlds):
        label = f"{world.name} ({k + 1}/{len(worlds)})"

        def tick(done: int, total: int, label: str = label) -> None:
            if progress is not None:
                progress(done, total, label)

        runs = compare(world, n, source, spacing, max_steps, time_limit, progress=tick)
        problem = world.make_problem()
        out.append(
            {
                "world": world.name,
                "start": list(world.default_start()),
                "goal": list(problem.goal),
                "goal_radius": problem.goal_radius,
                "rows": [row.to_json() for row in summarise(runs)],
                "runs": [run.to_json() for run in runs],
            }
        )
    return {
        "n": int(n),
        "source": str(source),
        "spacing": int(spacing),
        "max_steps": int(max_steps),
        "time_limit": float(time_limit),
        "ompl_validity_resolution": "OMPL default (1% of the space's maximum extent)",
        "worlds": out,
    }


def markdown_table(table: dict[str, Any]) -> str:
    """The :func:`compare_worlds` result as Markdown (one table per world), for reports."""

    def fmt(value: Any, spec: str) -> str:
        return "-" if value is None else format(value, spec)

    lines = []
    for world in table["worlds"]:
        lines += [
            f"**{world['world']}**, start {tuple(world['start'])}, goal ball "
            f"B({tuple(world['goal'])}, {world['goal_radius']:g}), {table['n']} runs per method",
            "",
            "| method | success | median checks / steps | mean | median wall ms | "
            "median path length |",
            "|---|---:|---:|---:|---:|---:|",
        ]
        for r in world["rows"]:
            lines.append(
                f"| {r['method']} | {r['success_rate']:.0%} | {fmt(r['median_checks'], ',.0f')} "
                f"| {fmt(r['mean_checks'], ',.0f')} | {r['median_wall_ms']:.2f} "
                f"| {fmt(r['median_path_length'], '.2f')} |"
            )
        lines.append("")
    return "\n".join(lines)
