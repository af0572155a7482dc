"""``uniplan scaling`` and ``uniplan passage``: hitting times against world size or gap width."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from uniplan.cli._common import JsonOption, check_output, handle_errors, print_json, stdout_console


def _ints(text: str, option: str) -> list[int]:
    from uniplan.checks import text_int
    from uniplan.errors import InputError

    try:
        return [text_int(p) for p in text.split(",") if p.strip()]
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
    cover: Annotated[
        bool, typer.Option("--cover", help="Also cover times and their bounds.")
    ] = False,
    figure: Annotated[Path | None, typer.Option("--figure", help="PNG: log-log plot.")] = None,
    spec: Annotated[
        Path | None, typer.Option("--spec", help="Scaling spec (TOML/JSON, kind = 'scaling').")
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", help="With --spec: folder for JSON, tables, figures.")
    ] = None,
    no_progress: Annotated[bool, typer.Option("--no-progress", help="Hide the bar.")] = False,
    as_json: JsonOption = False,
) -> None:
    """Mean hitting (and cover) times against |X|: exact for uniform random digits, sampled.

    One row per size of a family of worlds, fitted exponents with confidence intervals.
    """
    if spec is not None:
        run_scaling_spec(spec, out, not no_progress, as_json)
        return
    from uniplan.cli._progress import ProgressBar
    from uniplan.study.scaling import scaling_study

    names = [] if sources == "none" else [s.strip() for s in sources.split(",") if s.strip()]
    check_output(figure, "--figure", figure=True)
    with ProgressBar(None, "sizes", enabled=not no_progress) as bar:
        result = scaling_study(family, _ints(sizes, "--sizes"), names, trials, cover=cover,
                               progress=bar)  # fmt: skip
    out_json = result.to_json()
    if figure is not None:
        from uniplan.figures.scaling import scaling_png

        out_json["figure"] = str(scaling_png(result, figure))
    if as_json:
        print_json(out_json)
        return
    console = stdout_console()
    fits = [(f"hit {k}", f) for k, f in result.fits.items()]
    fits += [(f"cover {k}", f) for k, f in result.cover_fits.items()]
    for name, fit in fits:
        text = "no fit (censored)" if fit is None else (
            f"exponent {fit.exponent:.3f} [{fit.low:.3f}, {fit.high:.3f}]")  # fmt: skip
        console.print(f"{name}: {text}", markup=False)
    if figure is not None:
        console.print(f"figure: {out_json['figure']}", markup=False)


def run_scaling_spec(path: Path, out: Path | None, progress: bool, as_json: bool) -> None:
    """Run a scaling spec file into ``out`` (default ./NAME-scaling); shared with study run."""
    from uniplan.cli._common import check_folder
    from uniplan.cli._progress import ProgressBar
    from uniplan.study.scaling_spec import load_scaling_spec, write_scaling_run

    spec = load_scaling_spec(path)
    folder = out or Path(f"{spec.name}-scaling")
    check_folder(folder, "--out")
    with ProgressBar(None, "sizes", enabled=progress) as bar:
        data = write_scaling_run(spec, folder, bar)
    if as_json:
        print_json(data)
        return
    text = f"scaling study {spec.name}: {data['tables']}, {len(data['figures'])} figures"
    stdout_console().print(f"{text} in {folder}/", markup=False)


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
