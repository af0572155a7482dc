"""``uniplan world show W`` (render a world to PNG) and ``uniplan world info W``.

A world W is a file path (``.map``, text map, ``.png``, planar ``.json``/``.toml``) or a
generator spec such as ``random:100x100:density=0.28:seed=226`` or ``maze:25x25:seed=3``
(see docs/worlds.md). Imports only typer/stdlib at import time.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Annotated, Any

import typer

from uniplan.cli._common import (
    JsonOption,
    check_output,
    handle_errors,
    print_json,
    stdout_console,
)

world_app = typer.Typer(
    help="Inspect and render worlds (files or generator specs).", no_args_is_help=True
)

WorldArg = Annotated[
    str,
    typer.Argument(
        metavar="WORLD",
        help="A map file (.map, .txt, .png, planar .json/.toml) or a spec like maze:25x25:seed=3.",
    ),
]
StartOption = Annotated[
    str | None,
    typer.Option("--start", help="Start x,y: a cell, or a point of a planar world "
                 "(default: the map's S mark or the world's start)."),
]  # fmt: skip
GoalOption = Annotated[
    str | None,
    typer.Option("--goal", help="Goal x,y: a cell, or a point of a planar world "
                 "(default: the map's G marks or the world's goal)."),
]  # fmt: skip


_FILE_SUFFIXES = (".map", ".txt", ".png", ".gif", ".bmp", ".json", ".toml")


def _slug(name: str) -> str:
    """A file-name-safe form of a world name (``maze:5x5:seed=1`` -> ``maze_5x5_seed_1``)."""
    if Path(name).suffix.lower() in _FILE_SUFFIXES:
        name = Path(name).stem
    return re.sub(r"[^A-Za-z0-9.-]+", "_", name).strip("_")


def _info(spec: str, start: str | None, goal: str | None) -> tuple[Any, Any, dict[str, Any]]:
    """(world, problem or None, info): the problem when a start and a goal are known."""
    from uniplan.errors import MissingPlaceError
    from uniplan.loading import load_world
    from uniplan.problem import make_problem

    world = load_world(spec)
    place = getattr(world, "parse_place", None)
    start_v = place(start, "start") if start and place else start
    goal_v = place(goal, "goal") if goal and place else goal
    info = world.info()
    try:
        problem = make_problem(world, start_v, goal_v)
    except MissingPlaceError:  # a grid without marks: describe the world alone
        problem = None
    if problem is not None:  # the problem's own checks: traps, a start cut off, ...
        info.update({**problem.to_json(), **problem.diagnose()})
    return world, problem, info


def _print_info(info: dict[str, Any]) -> None:
    from rich.table import Table

    table = Table(show_header=False, box=None)
    for key, value in info.items():
        if isinstance(value, list) and len(value) > 8:
            value = f"[{len(value)} items]"
        table.add_row(f"[bold]{key}[/bold]", "-" if value is None else str(value))
    stdout_console().print(table)


@world_app.command("info")
@handle_errors
def info_cmd(
    world: WorldArg,
    start: StartOption = None,
    goal: GoalOption = None,
    as_json: JsonOption = False,
) -> None:
    """Describe a world: size, free cells, actions, connected components, marks.

    With a start and a goal (given, or the map's S/G marks, or a lattice or automaton
    file's start/goal), also tells whether the goal is reachable, the shortest path
    length, and whether a universal plan can exist: ``traps`` counts the states
    reachable from the start from which the goal is unreachable (a lattice goal x,y
    means any heading there; a lattice start is x,y,heading).
    """
    _, _, info = _info(world, start, goal)
    if as_json:
        print_json(info)
        return
    sentence = info.pop("universality", None)
    warnings = info.pop("warnings", ())
    _print_info(info)
    for line in [sentence] if sentence else warnings:  # the sentence says what they warn
        typer.echo(line)


@world_app.command("show")
@handle_errors
def show_cmd(
    world: WorldArg,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="PNG to write (default ./<world>.png).")
    ] = None,
    start: StartOption = None,
    goal: GoalOption = None,
    title: Annotated[str | None, typer.Option("--title", help="Figure title.")] = None,
    as_json: JsonOption = False,
) -> None:
    """Render a world to PNG: free cells white, blocked dark, start red, goal green."""
    from uniplan.errors import InputError
    from uniplan.figures.dispatch import plot_world_of

    loaded, problem, info = _info(world, start, goal)
    out = out or Path(f"{_slug(loaded.name) or 'world'}.png")
    if out.suffix.lower() != ".png":
        raise InputError(f"--out {out}: expected a .png file name")
    check_output(out, "--out")  # creates a missing folder, as --figure and --csv do
    try:
        plot_world_of(loaded, problem, title=title, out=out)
    except OSError as exc:
        raise InputError(f"--out {out}: cannot write ({exc.strerror or exc})") from None
    info["path"] = str(out)
    if as_json:
        print_json(info)
        return
    size = _size_text(info)
    free = f", {info['free']} free cells" if "free" in info else ""
    typer.echo(f"wrote {out} ({loaded.name}: {size}{free})")


def register(app: typer.Typer) -> None:
    """Add the ``world`` command group to the main app."""
    app.add_typer(world_app, name="world")


def _size_text(info: dict) -> str:
    """``WxH`` of a grid (``WxHxD`` of voxels), every extent of a continuous world."""
    if "extents" in info:
        return "x".join(str(float(v)) for v in info["extents"])
    dims = info.get("size") or [info[k] for k in ("width", "height") if k in info]
    return "x".join(str(v) for v in dims)
