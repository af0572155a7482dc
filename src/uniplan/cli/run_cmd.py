"""``uniplan run`` (one execution) and ``uniplan trials`` (a study of n offsets).

Every kind of world goes through the same path: ``load_world`` -> ``make_problem`` ->
``make_plan`` -> ``uniplan.engine.run`` / ``trials``; this module never asks what kind of
world it holds. Imports only typer/rich/stdlib at import time.
"""

from __future__ import annotations

import enum
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from uniplan.cli._common import (
    JsonOption,
    check_output,
    handle_errors,
    print_json,
    stderr_console,
    stdout_console,
)
from uniplan.cli._progress import TrialsBar
from uniplan.cli._trials_output import (
    print_trials_table,
    write_out_json,
    write_tables,
)
from uniplan.limits import DEFAULT_MAX_STEPS, MAX_TRIALS


class Coalesce(enum.StrEnum):
    """The ``--coalesce`` choices (the vocabulary of the library, specs and results)."""

    auto = "auto"
    merge = "merge"
    off = "off"


class Collision(enum.StrEnum):
    """The ``--collision`` choices: test the move's endpoint (the paper's model) or segment."""

    endpoint = "endpoint"
    segment = "segment"


WorldOpt = Annotated[
    str, typer.Option("--world", help="World file or spec, e.g. maze:25x25:seed=3.")
]
StartOpt = Annotated[
    str | None, typer.Option("--start", help="Start x,y (default: the world's own start).")
]
GoalOpt = Annotated[
    str | None, typer.Option("--goal", help="Goal x,y (default: the world's own goal).")
]
SourceOpt = Annotated[str, typer.Option("--source", help="Digit source: pi, e, champernowne, ...")]
MaxStepsOpt = Annotated[
    int | None, typer.Option("--max-steps", help=f"Budget per run (default {DEFAULT_MAX_STEPS:,}).")
]
PlanOpt = Annotated[
    str | None,
    typer.Option(
        "--plan",
        help="Plan description: rich (grids' default), scale-free[:w=W] (continuous "
        "default), dynamic, fixed[:s=S].",
    ),
]
WOpt = Annotated[float | None, typer.Option("--w", help="Weight w of a scale-free plan.")]
S0Opt = Annotated[float | None, typer.Option("--s0", help="Unit step s0 (continuous plans).")]
CollisionOpt = Annotated[
    Collision | None, typer.Option("--collision", help="Continuous collision test.")
]
RadiusOpt = Annotated[
    float | None, typer.Option("--goal-radius", help="Goal ball radius (continuous worlds).")
]
SeedOpt = Annotated[int | None, typer.Option("--seed", help="Seed of the random source.")]
ScenarioOpt = Annotated[
    int | None,
    typer.Option(
        "--scenario", min=0, help="With --world FILE.scen: run scenario K (0-based, file order)."
    ),
]
MapsOpt = Annotated[
    Path | None,
    typer.Option("--maps", help="With --scenario: folder of maps searched first."),
]
FigureOpt = Annotated[Path | None, typer.Option("--figure", help="Write a PNG figure.")]


def _source(name: str, seed: int | None):
    from uniplan.digits import get_source

    return get_source(name) if seed is None else get_source(name, seed=seed)


def _scenario_world(world_spec: str, scenario, maps, start, goal) -> tuple[Any, Any, Any, dict]:
    """(world, start, goal, extra JSON) of ``--world``, one Moving AI scenario included."""
    from uniplan.bridges.movingai_scenario import is_scenario_file, load_scenario
    from uniplan.errors import InputError
    from uniplan.loading import load_world

    if not is_scenario_file(world_spec):
        if scenario is not None or maps is not None:
            option = "--scenario" if scenario is not None else "--maps"
            raise InputError(f"{option}: applies to a Moving AI .scen/.3dscen --world only")
        return load_world(world_spec), start, goal, {}
    if scenario is None:
        raise InputError(
            f"--world {world_spec}: a Moving AI scenario file holds many problems; "
            "choose one with --scenario K (0-based, in file order)"
        )
    if start or goal:
        option = "--start" if start else "--goal"
        raise InputError(f"{option}: --scenario {scenario} gives its own start and goal")
    world, row, map_path = load_scenario(world_spec, scenario, maps)
    extra = {"scenario": scenario, "map": str(map_path), "scenario_line": row.line,
             "bucket": row.bucket, "optimal8": row.optimal8}  # fmt: skip
    return world, row.start, row.goal, extra


def _setup(world_spec, start, goal, goal_radius, collision, plan, source, seed, offset, w, s0,
           scenario=None, maps=None):  # fmt: skip
    """(problem, plan, diagnosis) of the command-line options, for any kind of world.

    ``diagnosis`` also carries the scenario's keys (``scenario``, ``map``, ...) when
    ``--world`` is a Moving AI scenario file.
    """
    from uniplan.engine.dispatch import runner_of
    from uniplan.plans import make_plan
    from uniplan.problem import make_problem

    world, start, goal, extra = _scenario_world(world_spec, scenario, maps, start, goal)
    place = getattr(world, "parse_place", None)
    problem = make_problem(
        world,
        place(start, "--start") if isinstance(start, str) and place else start,
        place(goal, "--goal") if isinstance(goal, str) and place else goal,
        goal_radius=goal_radius,
        collision=None if collision is None else collision.value,
    )
    description = plan or runner_of(problem).DEFAULT_PLAN
    the_plan = make_plan(description, _source(source, seed), offset, w=w, s0=s0)
    diagnosis = {**problem.diagnose(the_plan), **extra}
    for warning in diagnosis.get("warnings", ()):
        sys.stderr.write(f"warning: {warning}\n")
    sys.stderr.flush()
    return problem, the_plan, diagnosis


def _describe(problem, plan, diagnosis: dict, world: str) -> dict[str, Any]:
    return {**plan.params(), **problem.to_json(), **diagnosis, "world": world}


@handle_errors
def run_command(
    world: WorldOpt,
    source: SourceOpt = "pi",
    offset: Annotated[int, typer.Option("--offset", min=0, help="Digit position of u_1.")] = 0,
    start: StartOpt = None,
    goal: GoalOpt = None,
    max_steps: MaxStepsOpt = None,
    plan: PlanOpt = None,
    w: WOpt = None,
    s0: S0Opt = None,
    collision: CollisionOpt = None,
    goal_radius: RadiusOpt = None,
    seed: SeedOpt = None,
    scenario: ScenarioOpt = None,
    maps: MapsOpt = None,
    figure: FigureOpt = None,
    as_json: JsonOption = False,
) -> None:
    """Run one universal plan until the goal detector fires."""
    from uniplan.engine import run

    check_output(figure, "--figure", figure=True)
    problem, the_plan, diagnosis = _setup(
        world, start, goal, goal_radius, collision, plan, source, seed, offset, w, s0,
        scenario, maps,
    )  # fmt: skip
    budget = DEFAULT_MAX_STEPS if max_steps is None else max_steps
    result = run(problem, the_plan, budget, record_trajectory=figure is not None)
    out = {**result.to_json(), **_describe(problem, the_plan, diagnosis, world)}
    if figure is not None:
        from uniplan.figures.dispatch import plot_problem_run

        title = f"{out['source']} from digit {offset}"
        plot_problem_run(problem, result, title=title, out=figure)
        out["figure"] = str(figure)
    if as_json:
        print_json(out)
        return
    console = stdout_console()
    text = f"{world}, {out['source']} from digit {offset}: {result.summary()}"
    console.print(text, highlight=False, soft_wrap=True)
    if figure is not None:
        console.print(f"figure written to {figure}", highlight=False, soft_wrap=True)


@handle_errors
def trials_command(
    world: WorldOpt,
    source: SourceOpt = "pi",
    n: Annotated[int, typer.Option("--n", min=1, max=MAX_TRIALS, help="Number of trials.")] = 1000,
    spacing: Annotated[
        int, typer.Option("--spacing", min=0, help="Trial i reads from (i-1)*spacing.")
    ] = 100_000,
    start: StartOpt = None,
    goal: GoalOpt = None,
    max_steps: MaxStepsOpt = None,
    plan: PlanOpt = None,
    w: WOpt = None,
    s0: S0Opt = None,
    collision: CollisionOpt = None,
    goal_radius: RadiusOpt = None,
    seed: SeedOpt = None,
    scenario: ScenarioOpt = None,
    maps: MapsOpt = None,
    threads: Annotated[int | None, typer.Option("--threads", min=1, help="Threads.")] = None,
    coalesce: Annotated[
        Coalesce,
        typer.Option(
            "--coalesce",
            help="Exact coalescing of trials that share digits (identical results): auto, "
            "merge (discrete worlds) or off.",
        ),
    ] = Coalesce.auto,
    csv: Annotated[Path | None, typer.Option("--csv", help="Write per-trial CSV.")] = None,
    out_json: Annotated[Path | None, typer.Option("--out-json", help="Write JSON.")] = None,
    parquet: Annotated[Path | None, typer.Option("--parquet", help="Write Parquet.")] = None,
    figure: FigureOpt = None,
    as_json: JsonOption = False,
) -> None:
    """Run a study: trial i applies the plan read from digit (i-1)*spacing."""
    check_output(figure, "--figure", figure=True)
    for path, option in ((csv, "--csv"), (parquet, "--parquet"), (out_json, "--out-json")):
        check_output(path, option)
    problem, the_plan, diagnosis = _setup(
        world, start, goal, goal_radius, collision, plan, source, seed, 0, w, s0, scenario, maps
    )
    budget = DEFAULT_MAX_STEPS if max_steps is None else max_steps
    result, interrupted = _study(problem, the_plan, n, spacing, budget, threads, coalesce.value)
    out = {**result.to_json(), **_describe(problem, the_plan, diagnosis, world)}
    write_tables(result, out, csv, parquet)
    if figure is not None and len(result):
        from uniplan.figures.dispatch import plot_problem_trials

        title = f"{result.source} on {world}"
        plot_problem_trials(problem, result, title=title, out=figure)
        out["figure"] = str(figure)
    write_out_json(out, out_json)
    if as_json:
        print_json(out)
    else:
        print_trials_table(result, world)
    if interrupted:
        stderr_console().print(
            f"interrupted: {len(result)} of {n} trials had finished", highlight=False
        )
        raise typer.Exit(code=130)


def _study(problem, plan, n, spacing, max_steps, threads, coalesce):
    """``(TrialSet, interrupted)``: the study, or on Ctrl-C the trials that finished."""
    from uniplan.engine import TrialsInterrupted, trials

    with TrialsBar(n) as bar:
        try:
            result = trials(
                problem, plan, n=n, spacing=spacing, max_steps=max_steps,
                threads=threads, progress=bar, coalesce=coalesce,
            )  # fmt: skip
        except TrialsInterrupted as exc:
            return exc.partial, True
    return result, False


def register(app: typer.Typer) -> None:
    """Add ``run`` and ``trials`` to the ``uniplan`` command."""
    app.command("run")(run_command)
    app.command("trials")(trials_command)
