"""``uniplan study run|validate|report|export``, ``uniplan reproduce`` and ``uniplan demo``.

Imports only typer/rich/stdlib at import time; the study machinery is imported inside
the commands so ``uniplan --help`` stays instant. The library reports progress as
events; :class:`uniplan.cli._progress.StudyBars` draws them.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from uniplan.cli._common import (
    JsonOption,
    check_folder,
    check_output,
    handle_errors,
    print_json,
    stderr_console,
)
from uniplan.cli._progress import StudyBars
from uniplan.errors import InputError

study_app = typer.Typer(
    help="Studies: worlds x sources x plans x trials, stored in SQLite, resumable.",
    no_args_is_help=True,
)

SpecArg = Annotated[Path, typer.Argument(help="Study spec file (TOML), see docs/studies.md.")]
DbArg = Annotated[Path, typer.Argument(help="Results database written by 'study run'.")]
SchedulerOption = Annotated[
    str | None,
    typer.Option("--scheduler", help="Dask scheduler address (e.g. tcp://host:8786)."),
]
OutOption = Annotated[Path | None, typer.Option("--out", help="Output folder.")]
NoProgress = Annotated[bool, typer.Option("--no-progress", help="Hide the progress bar.")]


def _interrupted(run, as_json: bool) -> typer.Exit:
    msg = (
        f"interrupted: {run.n_done} of {run.n_total} trials are stored in {run.db}; "
        "run the same command again to resume"
    )
    if as_json:
        print_json({"error": msg, **run.to_json()})
    sys.stderr.write(msg + "\n")
    return typer.Exit(code=130)


@study_app.command("run")
@handle_errors
def run_cmd(
    spec_path: SpecArg,
    db: Annotated[
        Path | None, typer.Option("--db", help="Results database (default ./NAME.sqlite).")
    ] = None,
    scheduler: SchedulerOption = None,
    workers: Annotated[int, typer.Option("--workers", min=1, help="Local processes.")] = 1,
    quick: Annotated[
        bool,
        typer.Option("--quick", help="Use the spec's \\[quick] table (default: 50 trials)."),
    ] = False,
    no_progress: NoProgress = False,
    out: Annotated[
        Path | None, typer.Option("--out", help="Scaling specs: output folder (./NAME-scaling).")
    ] = None,
    as_json: JsonOption = False,
) -> None:
    """Run (or resume) a study; every finished batch of trials is committed at once.
    A scaling spec (kind = "scaling") runs as ``uniplan scaling --spec`` does."""
    from uniplan.study import RunOutcome, load_spec, run_study
    from uniplan.study.scaling_spec import spec_kind

    if spec_kind(spec_path) == "scaling":
        _run_scaling(spec_path, db, scheduler, workers, quick, out, no_progress, as_json)
        return
    if out is not None:
        raise InputError("--out: applies to scaling specs only (studies write --db)")
    if scheduler is not None and workers != 1:
        raise InputError("--workers: applies without --scheduler only (the cluster has its own)")
    spec = load_spec(spec_path)
    if quick:
        spec = spec.quick()
    db = db or Path(f"{spec.name}{'-quick' if quick else ''}.sqlite")
    with StudyBars(not no_progress) as bars:
        run = run_study(spec, db, scheduler=scheduler, workers=workers, progress=bars)
    if run.outcome is not RunOutcome.COMPLETE:
        raise _interrupted(run, as_json)
    if as_json:
        print_json(run.to_json())
    else:
        stderr_console().print(run.summary())


def _run_scaling(spec_path, db, scheduler, workers, quick, out, no_progress, as_json) -> None:
    from uniplan.cli.scaling_cmd import run_scaling_spec

    given = [name for name, v in (("--db", db), ("--scheduler", scheduler), ("--quick", quick),
                                  ("--workers", workers != 1)) if v]  # fmt: skip
    if given:
        raise InputError(f"{given[0]}: does not apply to a scaling spec (one local process)")
    run_scaling_spec(spec_path, out, not no_progress, as_json)


@study_app.command("validate")
@handle_errors
def validate_cmd(spec_path: SpecArg, as_json: JsonOption = False) -> None:
    """Check a spec (keys, types, world files, source names) without running anything."""
    from uniplan.study import load_spec
    from uniplan.study.scaling_spec import load_scaling_spec, spec_kind

    if spec_kind(spec_path) == "scaling":
        scaling = load_scaling_spec(spec_path)
        fams = [{"family": f.family, "sizes": list(f.sizes), "trials": f.trials}
                for f in scaling.families]  # fmt: skip
        if as_json:
            print_json({"kind": "scaling", "name": scaling.name, "families": fams,
                        "sources": list(scaling.sources), "cover": scaling.cover})  # fmt: skip
        else:
            print(f"{spec_path}: valid scaling spec {scaling.name!r}: "
                  + "; ".join(f"{f['family']} sizes {f['sizes']}" for f in fams))  # fmt: skip
        return
    spec = load_spec(spec_path)
    conditions = [c.key for c in spec.conditions]
    if as_json:
        print_json({**spec.to_json(), "conditions": conditions})
        return
    print(f"{spec_path}: valid study {spec.name!r} (spec hash {spec.spec_hash})")
    print(f"{len(conditions)} conditions x {spec.trials} trials, budget {spec.max_steps:,}:")
    for key in conditions:
        print(f"  {key}")


@study_app.command("status")
@handle_errors
def status_cmd(db: DbArg, as_json: JsonOption = False) -> None:
    """How many trials of each condition are stored, and the compute time so far."""
    from uniplan.study.store import ResultStore

    with ResultStore.open_existing(db) as store:
        spec = store.spec
        done = {c.key: len(store.done_trials(c.index)) for c in spec.conditions}
        timing = store.timing()
    total = spec.trials * len(done)
    payload = {
        "name": spec.name,
        "spec_hash": spec.spec_hash,
        "n_done": sum(done.values()),
        "n_total": total,
        "conditions": done,
        **timing,
    }
    if as_json:
        print_json(payload)
        return
    print(f"study {spec.name} (spec hash {spec.spec_hash}): {payload['n_done']} of {total} "
          f"trials stored, {timing['seconds']:.1f} s of compute")  # fmt: skip
    for key, n in done.items():
        print(f"  {key}: {n} of {spec.trials}")


@study_app.command("report")
@handle_errors
def report_cmd(
    db: DbArg,
    out: OutOption = None,
    no_figures: Annotated[
        bool, typer.Option("--no-figures", help="Leave the figures out (faster).")
    ] = False,
    as_json: JsonOption = False,
) -> None:
    """Render a stored study as HTML, Markdown and CSV (figures embedded in the HTML)."""
    from uniplan.study.report import write_report
    from uniplan.study.reproduce import study_result
    from uniplan.study.store import ResultStore

    with ResultStore.open_existing(db) as store:
        store.check_world_files()  # the runs are redrawn on the world: it must be the same
        folder = out or Path(f"{store.spec.name}-report")
        check_folder(folder, "--out")
        result = study_result(store, figures=not no_figures)
        table = store.table()
        title = f"Study {store.spec.name}" + (f": {store.spec.title}" if store.spec.title else "")
    paths = write_report(folder, [result], trial_tables=[table], title=title)
    if as_json:
        print_json({"report": paths.to_json(), "stats": [s.to_json() for s in result.stats]})
    else:
        print(f"report written to {paths.folder}/ ({paths.html.name}, {paths.markdown.name})")


@study_app.command("export")
@handle_errors
def export_cmd(
    db: DbArg,
    out: Annotated[Path, typer.Option("--out", help="File to write (.csv or .parquet).")],
    as_json: JsonOption = False,
) -> None:
    """Export every stored trial as CSV or Parquet (chosen by the file's suffix)."""
    from uniplan.study.store import ResultStore

    suffix = out.suffix.lower()
    if suffix not in (".csv", ".parquet"):
        raise InputError(f"--out {out}: expected a .csv or .parquet file name")
    with ResultStore.open_existing(db) as store:
        check_output(out, "--out")
        path = store.export_csv(out) if suffix == ".csv" else store.export_parquet(out)
        n = store.count()
    if as_json:
        print_json({"path": str(path), "rows": n})
    else:
        print(f"{n} trials written to {path}")


def _reproduce(out: Path, quick: bool, only, scheduler, progress: bool, as_json: bool) -> None:
    from uniplan.study.reproduce import builtin_specs, reproduce

    builtin_specs(only)  # an unknown --only name fails before the folder is made
    check_folder(out, "--out")
    with StudyBars(progress) as bars:
        result = reproduce(out, quick=quick, only=only, scheduler=scheduler, progress=bars)
    if not result.complete:
        sys.stderr.write(f"partial report (stored trials only): {result.report.html}\n")
        raise _interrupted(result.runs[-1], as_json)
    if as_json:
        print_json(result.to_json())
        return
    stderr_console().print(result.summary())
    print(f"report: {result.report.html}")


def reproduce_cmd(
    quick: Annotated[
        bool, typer.Option("--quick", help="Fewer trials, capped budgets (minutes).")
    ] = False,
    out: OutOption = None,
    only: Annotated[
        list[str] | None, typer.Option("--only", help="Run only this built-in study (repeat).")
    ] = None,
    scheduler: SchedulerOption = None,
    no_progress: NoProgress = False,
    as_json: JsonOption = False,
) -> None:
    """Re-run every study of the paper's Section 6 and write a report beside its numbers."""
    folder = out or Path("uniplan-reproduction-quick" if quick else "uniplan-reproduction")
    _reproduce(folder, quick, tuple(only) if only else None, scheduler, not no_progress, as_json)


def demo_cmd(out: OutOption = None, no_progress: NoProgress = False, as_json: JsonOption = False):
    """The main job in a few minutes: the paper's studies of 'reproduce --quick', report in
    ./uniplan-demo (the studies beyond the paper run with 'reproduce')."""
    from uniplan.study.reproduce import paper_studies

    _reproduce(out or Path("uniplan-demo"), True, paper_studies(), None, not no_progress, as_json)


def register(app: typer.Typer) -> None:
    """Add the study commands to the ``uniplan`` app."""
    app.add_typer(study_app, name="study")
    app.command("reproduce")(handle_errors(reproduce_cmd))
    app.command("demo")(handle_errors(demo_cmd))


__all__ = ["register"]
