"""``uniplan bench movingai DIR``, ``bench minigrid``, ``bench ompl``, ``bench explore``.

Side-by-side benchmarks against the ecosystem (see docs/bridges.md). Only typer/rich/
stdlib are imported here; the bridges (and gymnasium, minigrid, ompl) load inside the
commands.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from uniplan.cli._common import (
    JsonOption,
    check_output,
    handle_errors,
    print_json,
    stderr_console,
)
from uniplan.cli._progress import ProgressBar
from uniplan.limits import DEFAULT_MAX_STEPS

bench_app = typer.Typer(
    help="Benchmarks side by side: Moving AI maps, MiniGrid, OMPL.", no_args_is_help=True
)

SourceOption = Annotated[
    str, typer.Option("--source", help="Digit source (pi, e, random:seed=7...).")
]
OffsetsOption = Annotated[
    int, typer.Option("--offsets", min=1, help="Trials per problem (offsets 0, D, 2D, ...).")
]
SpacingOption = Annotated[int, typer.Option("--spacing", min=0, help="Offset spacing D.")]


def _progress(label: str) -> ProgressBar:
    """The benches' bar (:class:`uniplan.cli._progress.ProgressBar`, the CLI's one bar),
    showing the map or env each report names; off a terminal it draws nothing."""
    return ProgressBar(label=label, detail=True)


def _fmt(value: object, digits: int = 1) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            return "inf" if value == float("inf") else "-"
        return f"{value:,.{digits}f}"
    return f"{value:,}" if isinstance(value, int) else str(value)


def _table(title: str, columns: list[str], rows: list[list[object]]) -> None:
    from rich.table import Table

    from uniplan.cli._common import stdout_console

    table = Table(title=title)
    for i, column in enumerate(columns):
        table.add_column(column, justify="left" if i == 0 else "right")
    for row in rows:
        table.add_row(*(_fmt(v) for v in row))
    stdout_console().print(table)


@bench_app.command("movingai")
@handle_errors
def movingai(
    folder: Annotated[Path, typer.Argument(help="Folder of Moving AI .map/.scen files.")],
    source: SourceOption = "pi",
    offsets: OffsetsOption = 3,
    spacing: SpacingOption = 100_000,
    max_steps: Annotated[
        int, typer.Option("--max-steps", min=1, help="Budget per universal-plan run.")
    ] = DEFAULT_MAX_STEPS,
    per_bucket: Annotated[
        int, typer.Option("--per-bucket", min=0, help="Scenarios per bucket and .scen (0: all).")
    ] = 1,
    maps: Annotated[list[str] | None, typer.Option("--map", help="Only these maps.")] = None,
    maps_dir: Annotated[
        Path | None,
        typer.Option(
            "--maps",
            help="Folder of the maps (searched first; default: found "
            "beside the .scen, in FOLDER, or by name under FOLDER).",
        ),
    ] = None,
    figure: Annotated[
        Path | None, typer.Option("--figure", help="Write a figure (PNG/PDF/SVG).")
    ] = None,
    as_json: JsonOption = False,
) -> None:
    """Universal plan on every .scen/.3dscen under FOLDER: steps / optimum by map, bucket.

    2-D maps run 4-connected, .3dmap voxel maps 6-connected; the optimum is the BFS
    length in those moves.
    """
    from uniplan.bridges.movingai import run_bench

    check_output(figure, "--figure", figure=True)
    with _progress("movingai") as update:
        bench = run_bench(
            folder, source, offsets, spacing, max_steps, per_bucket or None, maps, update,
            maps_dir=maps_dir,
        )  # fmt: skip
    if bench.interrupted:
        stderr_console().print("[yellow]interrupted: partial results[/yellow]")
    if figure is not None:
        from uniplan.figures.bridges import movingai_figure

        movingai_figure(bench, figure)
    if as_json:
        print_json(bench.to_json())
        return
    rows = [
        [
            s.map_name,
            s.n_scenarios,
            s.n_runs,
            s.n_reached,
            s.mean_optimal4,
            s.median_ratio,
            s.mean_ratio_reached,
        ]
        for s in bench.by_map()
    ]
    cols = ["map", "scenarios", "runs", "reached", "mean d4", "median steps/d4", "mean (reached)"]
    _table(f"Moving AI, {bench.source}, {offsets} offsets", cols, rows)
    if bench.unsolvable:
        stderr_console().print(f"{bench.unsolvable} scenario(s) not 4-connected: not run")


def _minigrid_rows(reports: list) -> tuple[list, list[str]]:
    from uniplan.bridges.minigrid_bench import median_steps

    rows = [
        [
            r.env_id.removeprefix("MiniGrid-"),
            r.n_actions,
            r.optimal_native,
            median_steps(r.plan_native),
            median_steps(r.random_native),
            median_steps(r.random_full),
            "/".join(str(d) for d in r.died),
            r.optimal_absolute,
            median_steps(r.plan_absolute),
            "yes" if r.agree else "NO",
        ]
        for r in reports
        if r.status == "ok"
    ]
    cols = [
        "env",
        "k",
        "d native",
        "plan",
        "random (k)",
        "random (7)",
        "died p/k/7",
        "d abs",
        "plan abs",
        "gym agrees",
    ]
    return rows, cols


@bench_app.command("minigrid")
@handle_errors
def minigrid(
    env_ids: Annotated[list[str] | None, typer.Option("--env", help="MiniGrid ids.")] = None,
    all_envs: Annotated[bool, typer.Option("--all", help="Every registered MiniGrid id.")] = False,
    source: SourceOption = "pi",
    offsets: OffsetsOption = 3,
    spacing: SpacingOption = 100_000,
    seed: Annotated[int, typer.Option("--seed", help="Layout seed (env.reset).")] = 0,
    max_steps: Annotated[
        int, typer.Option("--max-steps", min=1, help="Budget per run (plan and random policy).")
    ] = 200_000,
    gym_max_steps: Annotated[
        int, typer.Option("--gym-max-steps", min=0, help="Replay trials up to this long in gym.")
    ] = 50_000,
    figure: Annotated[
        Path | None, typer.Option("--figure", help="Write a figure of steps per env.")
    ] = None,
    as_json: JsonOption = False,
) -> None:
    """Universal plan on MiniGrid: native actions vs random policy vs absolute moves."""
    from uniplan.errors import InputError

    if all_envs and env_ids:
        raise InputError("--all: cannot be combined with --env (give one or the other)")
    check_output(figure, "--figure", figure=True)
    from rich.markup import escape

    from uniplan.bridges.minigrid import DEFAULT_ENV_IDS, registered_env_ids
    from uniplan.bridges.minigrid_bench import bench_env

    ids = list(env_ids or (registered_env_ids() if all_envs else DEFAULT_ENV_IDS))
    reports = []
    with _progress("minigrid") as update:
        for done, env_id in enumerate(ids, start=1):
            reports.append(
                bench_env(env_id, source, offsets, spacing, seed, max_steps, gym_max_steps)
            )
            update(done, len(ids), env_id)
    err = stderr_console()
    for r in reports:
        if r.status != "ok":
            err.print(f"[yellow]skipped[/yellow] {escape(r.reason)}", highlight=False)
    if figure is not None:
        from uniplan.figures.bridges import minigrid_figure

        minigrid_figure(reports, figure)
    if as_json:
        out = {
            "source": source,
            "seed": seed,
            "max_steps": max_steps,
            "envs": [r.to_json() for r in reports],
        }
        print_json(out if figure is None else {**out, "figure": str(figure)})
        return
    rows, cols = _minigrid_rows(reports)
    _table(f"MiniGrid, median steps to goal over {offsets} trials ({source})", cols, rows)


@bench_app.command("ompl")
@handle_errors
def ompl(
    worlds: Annotated[list[str] | None, typer.Option("--world", help="Planar worlds.")] = None,
    n: Annotated[int, typer.Option("--n", min=1, help="Runs per method.")] = 20,
    source: SourceOption = "pi",
    spacing: SpacingOption = 100_000,
    max_steps: Annotated[
        int, typer.Option("--max-steps", min=1, help="uniplan's budget per run.")
    ] = 100_000,
    time_limit: Annotated[
        float, typer.Option("--time-limit", min=0.001, help="OMPL's seconds per run.")
    ] = 1.0,
    figure: Annotated[Path | None, typer.Option("--figure", help="Write a figure.")] = None,
    as_json: JsonOption = False,
) -> None:
    """uniplan's blind scale-free/dynamic plans vs OMPL's RRT and RRTConnect."""
    from uniplan.bridges.ompl import compare_worlds

    check_output(figure, "--figure", figure=True)
    specs = list(worlds or ["discs:n=4:seed=1", "discs:n=20:seed=1"])
    with _progress("ompl") as update:
        table = compare_worlds(specs, n, source, spacing, max_steps, time_limit, update)
    if figure is not None:
        from uniplan.figures.bridges import ompl_figure

        ompl_figure(table, figure)
    if as_json:
        print_json(table)
        return
    for world in table["worlds"]:
        rows = [
            [
                r["method"],
                r["n"],
                r["success_rate"],
                r["median_checks"],
                r["mean_checks"],
                r["median_wall_ms"],
                r["median_path_length"],
            ]
            for r in world["rows"]
        ]
        cols = ["method", "n", "success", "median checks/steps", "mean", "median ms", "path len"]
        _table(f"{world['world']} (r = {world['goal_radius']:g})", cols, rows)


@bench_app.command("explore")
@handle_errors
def explore(
    envs: Annotated[
        list[str] | None, typer.Option("--env", help="Env ID[:key=value]... (repeat).")
    ] = None,
    methods: Annotated[
        str, typer.Option("--methods", help="Comma list: plan, random, epsilon-greedy.")
    ] = "plan,random,epsilon-greedy",
    source: SourceOption = "pi",
    trials: Annotated[int, typer.Option("--trials", help="Trials per method and env.")] = 10,
    episode_steps: Annotated[
        int, typer.Option("--episode-steps", help="Step budget of one episode.")
    ] = 500,
    total_steps: Annotated[
        int, typer.Option("--total-steps", help="Steps per trial (episodes reset).")
    ] = 5000,
    spacing: SpacingOption = 100_000,
    seed: Annotated[int, typer.Option("--seed", help="Env seed of trial 1 (+i for i).")] = 0,
    epsilon: Annotated[float, typer.Option("--epsilon", help="Epsilon-greedy's epsilon.")] = 0.1,
    alpha: Annotated[float, typer.Option("--alpha", help="Q-learning step size.")] = 0.5,
    gamma: Annotated[float, typer.Option("--gamma", help="Q-learning discount.")] = 0.99,
    figure: Annotated[Path | None, typer.Option("--figure", help="Write a figure.")] = None,
    as_json: JsonOption = False,
) -> None:
    """Universal plan vs random vs epsilon-greedy as RL exploration (docs/bridges.md)."""
    check_output(figure, "--figure", figure=True)
    from uniplan.bridges.exploration import (
        DEFAULT_TASKS,
        ExploreConfig,
        explore_task,
        make_task_env,
    )

    config = ExploreConfig(
        source,
        trials,
        episode_steps,
        total_steps,
        spacing,
        seed,
        epsilon,
        alpha,
        gamma,
        methods=tuple(m.strip() for m in methods.split(",") if m.strip()),
    )
    specs = list(envs or DEFAULT_TASKS)
    for spec in specs:  # every env is checked before the first trial runs
        make_task_env(spec).close()
    results = []
    with _progress("explore") as update:
        for spec in specs:
            results.append(explore_task(spec, config, lambda d, t, s=spec: update(d, t, s)))
    if figure is not None:
        from uniplan.figures.exploration import exploration_figure

        exploration_figure(results, figure)
    if as_json:
        out = {"config": {**config.__dict__, "methods": list(config.methods)}}
        out["envs"] = [r.to_json() for r in results]
        print_json(out if figure is None else {**out, "figure": str(figure)})
        return
    rows = [
        [
            r.spec,
            m.method,
            f"{m.success_share:.2f}",
            m.median("first_success"),
            m.median("solved_steps"),
            m.median("solved_episodes"),
            m.mean_coverage[-1],
        ]
        for r in results
        for m in r.methods
    ]
    cols = ["env", "method", "success", "median first", "median solved", "episodes", "states"]
    _table(f"exploration, {trials} trials, {episode_steps}-step episodes ({source})", cols, rows)


def register(app: typer.Typer) -> None:
    """Add ``uniplan bench ...`` to the main app."""
    app.add_typer(bench_app, name="bench")
