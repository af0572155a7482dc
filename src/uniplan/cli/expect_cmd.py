"""``uniplan expect``: exact hitting-time statistics of i.i.d. digits on a discrete world.

Imports only typer/rich/stdlib at import time (the library is imported inside the
command body, so ``uniplan --help`` stays instant).
"""

from __future__ import annotations

import enum
from typing import Annotated

import typer

from uniplan.cli._common import JsonOption, handle_errors, parse_cell, print_json, stdout_console


class Method(enum.StrEnum):
    """The ``uniplan expect --method`` choices (:func:`uniplan.analysis.hitting.hitting_times`)."""

    auto = "auto"
    direct = "direct"
    amg = "amg"
    iterative = "iterative"


def _floats(text: str, option: str) -> list[float]:
    """Comma-separated reals, or a one-line InputError naming ``option``."""
    from uniplan.errors import InputError

    try:
        values = [float(p) for p in text.split(",") if p.strip()]
    except ValueError:
        raise InputError(f"{option} {text!r}: expected numbers separated by commas") from None
    if not values:
        raise InputError(f"{option} {text!r}: expected numbers separated by commas")
    return values


def _problem(world: str, start: str | None, goal: str | None):
    from uniplan.cli.theory_cmd import _discrete_world
    from uniplan.worlds.problem import Problem

    w = _discrete_world(world)
    return Problem(
        w,
        parse_cell(start, "--start", w) if start else None,
        parse_cell(goal, "--goal", w) if goal else None,
    )


@handle_errors
def expect_command(
    world: Annotated[
        str, typer.Option("--world", help="Discrete world file or spec, e.g. grid:20x20.")
    ],
    start: Annotated[
        str | None, typer.Option("--start", help="Start x,y (default: the map's S).")
    ] = None,
    goal: Annotated[
        str | None, typer.Option("--goal", help="Goal x,y (default: the map's G).")
    ] = None,
    probs: Annotated[
        str | None,
        typer.Option("--probs", help="Digit probabilities p0,p1,... (default: uniform)."),
    ] = None,
    quantiles: Annotated[
        str | None,
        typer.Option("--quantiles", help="Levels in (0,1), e.g. 0.1,0.5,0.9 (exact law)."),
    ] = None,
    method: Annotated[
        Method, typer.Option("--method", help="auto, direct (SuperLU), amg or iterative.")
    ] = Method.auto,
    as_json: JsonOption = False,
) -> None:
    """Exact E[tau], std and quantiles of the steps to the goal under i.i.d. digits."""
    from uniplan.analysis.hitting import check_probs, hitting_times
    from uniplan.analysis.hitting_dist import check_quantiles

    levels = None
    if quantiles is not None:
        levels = check_quantiles(_floats(quantiles, "--quantiles"), "--quantiles").tolist()
    problem = _problem(world, start, goal)
    p = None
    if probs is not None:
        p = check_probs(_floats(probs, "--probs"), int(problem.world.n_actions), "--probs")
    ht = hitting_times(problem, p, method.value)
    out = ht.to_json(levels)
    if as_json:
        print_json(out)
        return
    console = stdout_console()
    console.print(ht.summary(), markup=False, soft_wrap=True)
    if levels is not None:
        shown = ", ".join(
            f"q{k}: {v:,}" if v is not None else f"q{k}: unknown"
            for k, v in out["quantiles"].items()
        )
        console.print(f"quantiles (steps): {shown}", markup=False, soft_wrap=True)


def register(app: typer.Typer) -> None:
    """Add ``expect`` to the ``uniplan`` app."""
    app.command("expect")(expect_command)
