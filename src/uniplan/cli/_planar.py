"""Planar worlds for ``uniplan run`` and ``uniplan trials`` (called by ``run_cmd``).

Imports only stdlib at import time; the library is imported inside the functions.
Before running, a flood fill of a fine discretization X_grid(x_I, m) checks that the
start's component meets the goal ball; when it does not, a warning goes to stderr (the
run still happens: a passage narrower than the grid spacing can fool the check).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from uniplan.cli._common import parse_point, print_json, stdout_console

PLAN_KINDS = ("scale-free", "dynamic", "fixed", "rich")


def planar_problem(world, start, goal, goal_radius, collision):
    """The PlanarProblem of the CLI options (points parsed; None: the world's defaults)."""
    from uniplan.planar import PlanarProblem

    return PlanarProblem(
        world,
        start=parse_point(start, "--start") if start else None,
        goal=parse_point(goal, "--goal") if goal else None,
        goal_radius=goal_radius,
        collision=collision,
    )


def _plan(kind: str, source, offset: int, w: float, s0: float | None):
    from uniplan.errors import InputError
    from uniplan.planar import DynamicStepPlan, FixedStepPlan, ScaleFreePlan

    if kind == "scale-free":
        return ScaleFreePlan(source, offset=offset, w=w, s0=s0)
    if w != 1.0:
        raise InputError(f"--w: applies to --plan scale-free only, not --plan {kind}")
    if kind == "dynamic":
        return DynamicStepPlan(source, offset=offset, s0=s0)
    if kind in ("fixed", "rich"):  # a rich plan at one resolution
        return FixedStepPlan(source, offset=offset, s=s0)
    raise InputError(f"--plan: expected one of {', '.join(PLAN_KINDS)}, got {kind!r}")


def _source(name: str, seed: int | None):
    from uniplan.digits import get_source

    return get_source(name) if seed is None else get_source(name, seed=seed)


def _warn_if_unreachable(problem) -> dict:
    from uniplan.planar import connectivity_report

    report = connectivity_report(problem)
    if not report["reachable"]:
        sys.stderr.write(
            f"warning: the goal ball looks unreachable from the start (flood fill of the "
            f"grid with spacing {report['spacing']:.3g}); the run may never end\n"
        )
        sys.stderr.flush()
    return report


def _warn_if_fixed_lattice_misses(problem, plan) -> None:
    """A fixed step s only explores X_grid(x_I) at spacing s: check that one too."""
    from uniplan.errors import InputError
    from uniplan.planar import FixedStepPlan, x_grid

    if not isinstance(plan, FixedStepPlan):
        return
    s = plan.unit_step(problem.world)
    try:
        grid = x_grid(problem.world, problem.start, 0, s0=s)
    except InputError:  # finer than 2^24 grid points: too fine to check cheaply
        return
    if not grid.start_reaches_goal(problem.goal, problem.goal_radius):
        sys.stderr.write(
            f"warning: with the fixed step {s:.3g} the lattice through the start never "
            "meets the goal ball; the run cannot succeed\n"
        )
        sys.stderr.flush()


def _budget(max_steps: int | None) -> int:
    from uniplan.planar import DEFAULT_MAX_STEPS

    return DEFAULT_MAX_STEPS if max_steps is None else max_steps


def run_planar_cli(
    world,
    *,
    start: str | None,
    goal: str | None,
    goal_radius: float | None,
    source: str,
    seed: int | None,
    offset: int,
    max_steps: int | None,
    plan: str,
    w: float,
    s0: float | None,
    collision: str,
    as_json: bool,
    figure: Path | None,
) -> None:
    """One planar run; prints ``{"steps", "reached", "visited", "offset", "plan", ...}``."""
    from uniplan.planar import run_planar

    problem = planar_problem(world, start, goal, goal_radius, collision)
    the_plan = _plan(plan, _source(source, seed), offset, w, s0)
    check = _warn_if_unreachable(problem)
    _warn_if_fixed_lattice_misses(problem, the_plan)
    result = run_planar(problem, the_plan, _budget(max_steps), record_trajectory=figure is not None)
    out: dict[str, Any] = {**result.to_json(), **the_plan.params(), **problem.to_json()}
    out["s0"] = result.unit
    out["connectivity"] = check
    if figure is not None:
        from uniplan.figures.planar import plot_planar_run

        plot_planar_run(problem, result, title=f"{out['source']} from digit {offset}", out=figure)
        out["figure"] = str(figure)
    if as_json:
        print_json(out)
        return
    console = stdout_console()
    console.print(
        f"{world.name}, {out['source']} from digit {offset}: {result.summary()}",
        highlight=False,
        soft_wrap=True,
    )
    if figure is not None:
        console.print(f"figure written to {figure}", highlight=False, soft_wrap=True)


def trials_planar_cli(
    world,
    *,
    start: str | None,
    goal: str | None,
    goal_radius: float | None,
    source: str,
    seed: int | None,
    n: int,
    spacing: int,
    max_steps: int | None,
    plan: str,
    w: float,
    s0: float | None,
    collision: str,
    threads: int | None,
    as_json: bool,
    figure: Path | None,
    csv: Path | None,
    out_json: Path | None = None,
    parquet: Path | None = None,
) -> None:
    """A planar study; prints ``{"trials": [...], "summary": {...}, ...}``."""
    from uniplan.planar import planar_trials

    problem = planar_problem(world, start, goal, goal_radius, collision)
    the_plan = _plan(plan, _source(source, seed), 0, w, s0)
    _warn_if_unreachable(problem)
    _warn_if_fixed_lattice_misses(problem, the_plan)
    from uniplan.engine import TrialsInterrupted

    interrupted = False
    from uniplan.cli._trials_output import TrialsBar

    with TrialsBar(n, label="planar trials") as bar:
        try:
            result = planar_trials(
                problem,
                the_plan,
                n=n,
                spacing=spacing,
                max_steps=_budget(max_steps),
                threads=threads,
                progress=bar,
            )
        except TrialsInterrupted as exc:
            result, interrupted = exc.partial, True
    from uniplan.cli._trials_output import write_out_json, write_tables

    out = result.to_json()
    write_tables(result, out, csv, parquet)
    if figure is not None:
        from uniplan.figures.planar import plot_trial_histogram

        plot_trial_histogram({the_plan.kind: result}, out=figure)
        out["figure"] = str(figure)
    write_out_json(out, out_json)
    if as_json:
        print_json(out)
    else:
        _print_summary(world, the_plan, result)
    if interrupted:
        sys.stderr.write(f"interrupted: {len(result)} of {n} trials had finished\n")
        import typer

        raise typer.Exit(code=130)


def _print_summary(world, the_plan, result) -> None:
    console = stdout_console()
    console.print(
        f"{world.name}, {the_plan.kind}, {result.source}: {result.summary()}",
        highlight=False,
        soft_wrap=True,
    )
