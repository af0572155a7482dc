"""What ``uniplan trials`` writes: progress, tables, and the CSV/Parquet/JSON files.

Shared by the grid and the planar ``trials`` commands (kept light: typer, rich, stdlib).
The progress bar is :class:`uniplan.cli._progress.TrialsBar`.
"""

from __future__ import annotations

import json
from pathlib import Path

from uniplan.cli._common import stdout_console
from uniplan.errors import InputError

__all__ = ["print_trials_table", "write_out_json", "write_tables"]


def write_tables(result, out: dict, csv: Path | None, parquet: Path | None) -> None:
    """Write the per-trial CSV / Parquet files asked for; record their paths in ``out``."""
    if csv is not None:
        out["csv"] = str(result.to_csv(csv))
    if parquet is not None:
        out["parquet"] = str(result.to_parquet(parquet))


def write_out_json(out: dict, out_json: Path | None) -> None:
    """Write ``out`` (the ``--json`` object) to the ``--out-json`` file, if asked for."""
    if out_json is None:
        return

    try:
        out_json.write_text(json.dumps(out) + "\n", encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{out_json}: cannot write ({exc.strerror})") from None
    out["out_json"] = str(out_json)


def print_trials_table(result, world: str) -> None:
    """The trials (up to 30) and their summary statistics as rich tables on stdout."""
    from rich.table import Table

    s = result.summary()
    console = stdout_console()
    if len(result) <= 30:
        table = Table(title=f"{result.source} on {world}")
        for col in ("trial", "offset", "steps", "reached", "visited"):
            table.add_column(col, justify="right")
        for i, rec in enumerate(result.records(), 1):
            steps = "-" if rec["steps"] is None else f"{rec['steps']:,}"
            table.add_row(
                str(i), f"{rec['offset']:,}", steps, str(rec["reached"]), f"{rec['visited']:,}"
            )
        console.print(table)
    table = Table(title=f"summary: {result.source} on {world}, {s.n} trials")
    table.add_column("statistic")
    table.add_column("steps", justify="right")

    def fmt(v):
        return "-" if v is None else f"{v:,.1f}" if isinstance(v, float) else f"{v:,}"

    rows = [
        ("reached", f"{s.n_reached} of {s.n}"),
        ("mean", fmt(s.mean)),
        (f"{round(100 * s.ci_level)}% CI of E[steps]", f"{fmt(s.ci_low)} .. {fmt(s.ci_high)}"),
        ("trials with disjoint digit windows (CI)", fmt(s.ci_trials)),
        ("median", fmt(s.median)),
        ("min", fmt(s.min)),
        ("max", fmt(s.max)),
    ]
    rows += [(k, fmt(v)) for k, v in s.quantiles.items()]
    for row in rows:
        table.add_row(*row)
    console.print(table)
