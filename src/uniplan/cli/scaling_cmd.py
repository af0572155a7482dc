"""``uniplan scaling`` and ``uniplan passage``: hitting times against world size or gap width."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from uniplan.cli._common import JsonOption, check_output, handle_errors, print_json, stdout_console


def _ints(text: str, option: str) -> list[int]:
    from uniplan.errors import InputError

    try:
        return [int(p) for p in text.split(",") if p.strip()]
    except ValueError:
        raise InputError(f"{option} {text!r}: expected integers separated by commas") from None


@handle_errors
def scaling_command(
    family: Annotated[str, typer.Option("--family", help="box2, box3, random or maze.")] = "box2",
    sizes: Annotated[str, typer.Option("--sizes", help="Size parameters n, e.g. 4,8,16,32.")] = (
        "4,8,16,32,64"
    ),
    sources: Annotated[str, typer.Option("--sources", help="Digit sources (or 'none').")] = "pi",
    trials: Annotated[int, typer.Option("--trials", help="Trials per source and size.")] = 20,
    figure: Annotated[Path | None, typer.Option("--figure", help="PNG: log-log plot.")] = None,
    as_json: JsonOption = False,
) -> None:
    """Mean hitting times against |X| (exact i.i.d. and sampled sources), fitted exponents."""
    from uniplan.study.scaling import scaling_study

    names = [] if sources == "none" else [s.strip() for s in sources.split(",") if s.strip()]
    check_output(figure, "--figure", figure=True)
    result = scaling_study(family, _ints(sizes, "--sizes"), names, trials)
    out = result.to_json()
    if figure is not None:
        from uniplan.figures.scaling import scaling_png

        out["figure"] = str(scaling_png(result, figure))
    if as_json:
        print_json(out)
        return
    console = stdout_console()
    for name, fit in result.fits.items():
        console.print(
            f"{name}: exponent {fit.exponent:.3f} [{fit.low:.3f}, {fit.high:.3f}]", markup=False
        )
    if figure is not None:
        console.print(f"figure: {out['figure']}", markup=False)


@handle_errors
def passage_command(
    eps: Annotated[str, typer.Option("--eps", help="Gap widths, e.g. 0.2,0.05,0.01,0.002.")] = (
        "0.2,0.1,0.05,0.02,0.01,0.005,0.002"
    ),
    plans: Annotated[str, typer.Option("--plans", help="Plan descriptions, ';'-separated.")] = (
        "scale-free:w=1;scale-free:w=0.5;dynamic;fixed:s=0.01;fixed:s=0.002"
    ),
    sources: Annotated[
        str, typer.Option("--sources", "--source", help="Digit sources, e.g. pi,e,random.")
    ] = "pi",
    trials: Annotated[int, typer.Option("--trials", help="Trials per plan, source, width.")] = 20,
    max_steps: Annotated[int, typer.Option("--max-steps", help="Budget per trial.")] = 2_000_000,
    figure: Annotated[Path | None, typer.Option("--figure", help="PNG: steps vs eps.")] = None,
    no_progress: Annotated[bool, typer.Option("--no-progress", help="Hide the bar.")] = False,
    as_json: JsonOption = False,
) -> None:
    """Planar narrow passage: mean steps against gap width eps, exponent per plan."""
    from uniplan.cli._progress import ProgressBar
    from uniplan.errors import InputError
    from uniplan.study.passage import passage_study

    try:
        widths = [float(p) for p in eps.split(",") if p.strip()]
    except ValueError:
        raise InputError(f"--eps {eps!r}: expected numbers separated by commas") from None
    names = [p.strip() for p in plans.split(";") if p.strip()]
    srcs = [s.strip() for s in sources.split(",") if s.strip()]
    check_output(figure, "--figure", figure=True)
    with ProgressBar(None, "cells", enabled=not no_progress) as bar:
        result = passage_study(widths, names, srcs, trials, max_steps, progress=bar)
    out = result.to_json()
    if figure is not None:
        from uniplan.figures.scaling import passage_png

        out["figure"] = str(passage_png(result, figure))
    if as_json:
        print_json(out)
        return
    console = stdout_console()
    for name, fits in result.fits.items():
        fit = fits["pooled"]
        text = (
            "no fit (censored: some trials hit the budget)"
            if fit is None
            else (f"exponent {fit.exponent:.3f} [{fit.low:.3f}, {fit.high:.3f}]")
        )
        console.print(f"{name}: {text}", markup=False)
    verdict = out["verdict"]
    console.print(f"dynamic degrades faster: {verdict['answer']} ({verdict['reason']})",
                  markup=False)  # fmt: skip


def register(app: typer.Typer) -> None:
    """Add ``scaling`` and ``passage`` to the ``uniplan`` app."""
    app.command("scaling")(scaling_command)
    app.command("passage")(passage_command)
