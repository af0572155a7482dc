"""``uniplan digits SOURCE --stats``: k-word frequencies, chi-square, richness, runs.

Called by :mod:`uniplan.cli.digits_cmd` (which owns the command and its options), and
the output of ``uniplan compare`` (:mod:`uniplan.cli.theory_cmd`); imports the library
only when called.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from uniplan.cli._common import print_json, stderr_console, stdout_console

#: The chi-square law is a fair approximation once each word is expected >= 5 times.
MIN_EXPECTED = 5


def stats_command(
    source: str,
    base: int,
    offset: int,
    count: int,
    max_k: int,
    seed: int | None,
    as_json: bool,
    figure: Path | None,
) -> None:
    """Compute and print the statistics of ``count`` digits of ``source`` from ``offset``.

    Raises :class:`~uniplan.errors.InputError` for k outside 1..8 (or b^k too large),
    a count below k or above the limit, or a negative offset.
    """
    from uniplan.analysis.digitstats import source_stats

    stats = source_stats(source, base, offset, count, max_k, seed)
    warn_if_too_few(count, base, max_k)
    out = stats.to_json()
    if figure is not None:
        from uniplan.figures.theory import plot_digit_stats

        out["figure"] = str(plot_digit_stats(stats, figure))
    if as_json:
        print_json(out)
        return
    _print_table(stats)
    if figure is not None:
        stdout_console().print(f"figure: {out['figure']}")


def needed_count(base: int, k: int) -> int:
    """Digits giving MIN_EXPECTED disjoint k-blocks per word: 5 * k * b^k."""
    return MIN_EXPECTED * k * base**k


def too_few_message(count: int, base: int, max_k: int) -> str | None:
    """A one-line warning when ``count`` digits expect < 5 blocks per k-word for some k."""
    low = [k for k in range(1, max_k + 1) if (count // k) / base**k < MIN_EXPECTED]
    if not low:
        return None
    ks = f"k = {low[0]}" if low[0] == max_k else f"k = {low[0]}..{max_k}"
    return (
        f"warning: {count:,} digits expect fewer than {MIN_EXPECTED} disjoint blocks per "
        f"word for {ks} in base {base}, so those p-values and frequencies say little; "
        f"use --count {needed_count(base, max_k)} or more for --max-k {max_k}"
        + (f" (or --max-k {low[0] - 1})" if low[0] > 1 else "")
    )


def warn_if_too_few(count: int, base: int, max_k: int) -> None:
    """Print :func:`too_few_message` on stderr (never on stdout, which may be JSON)."""
    message = too_few_message(count, base, max_k)
    if message is not None:
        stderr_console().print(message, highlight=False, markup=False, soft_wrap=True)


def _print_table(stats) -> None:
    from rich.table import Table

    table = Table(
        title=f"{stats.source}, base {stats.base}, {stats.count:,} digits from "
        f"position {stats.offset}"
    )
    for col in (
        "k",
        "words",
        "missing",
        "min..max count",
        "max rel. dev.",
        "chi2 (dof)",
        "p-value",
        "all words by",
    ):
        table.add_column(col, justify="right")
    for w in stats.words:
        table.add_row(
            str(w.k),
            f"{w.counts.size:,}",
            str(w.missing),
            f"{int(w.counts.min()):,}..{int(w.counts.max()):,}",
            f"{w.max_rel_dev:.4f}",
            f"{w.chi2:.1f} ({w.dof})",
            f"{w.p_value:.3g}" + (" *" if w.n_blocks / w.counts.size < 5 else ""),
            "-" if w.complete_at is None else f"{w.complete_at:,}",
        )
    console = stdout_console()
    console.print(table)
    r = stats.runs
    console.print(
        f"runs: {r.n_runs:,}, mean length {r.mean:.4f} (i.i.d. {r.expected_mean:.4f}), "
        f"longest {r.longest} at position {stats.offset + r.longest_at:,}"
    )
    if stats.drift is not None:
        console.print(
            f"walk drift over {stats.drift.window}-step windows: RMS displacement "
            f"{stats.drift.rms_ratio:.2f} x the i.i.d. value, "
            f"largest {stats.drift.max_displacement:.0f}"
        )
    if any(w.n_blocks / w.counts.size < 5 for w in stats.words):
        console.print("* fewer than 5 expected blocks per word: the chi-square p-value is rough")


def comparison_entry(stats) -> dict[str, Any]:
    """One source of ``uniplan compare --json``."""
    return {
        "source": stats.source,
        "p_values": [w.p_value for w in stats.words],
        "max_rel_dev": [w.max_rel_dev for w in stats.words],
        "low_expected": [w.n_blocks / w.counts.size < 5 for w in stats.words],
        "richness_profile": stats.richness_profile,
        "runs": stats.runs.to_json(),
        "drift": None if stats.drift is None else stats.drift.to_json(),
    }


def print_comparison(all_stats) -> None:
    """Rows: sources; columns: p-value per k, deviations, richness, runs, drift."""
    from rich import box
    from rich.table import Table

    first = all_stats[0]
    max_k = len(first.words)
    table = Table(
        title=f"base {first.base}, {first.count:,} digits per source from position "
        f"{first.offset}; chi-square p-values on disjoint k-blocks",
        box=box.SIMPLE_HEAD,
        padding=0,  # the box draws one space between columns: fits 80 characters for k <= 6
        show_edge=False,
    )
    width = max(len(s.source) for s in all_stats)
    table.add_column("source", no_wrap=True, min_width=width)
    for k in range(1, max_k + 1):
        table.add_column(f"p k={k}", justify="right", no_wrap=True)
    for column in ("dev k=1", f"{first.base}^{max_k} by", "run", "drift"):
        table.add_column(column, justify="right", no_wrap=True)
    for stats in all_stats:
        words, drift = stats.words, stats.drift
        last = words[-1].complete_at
        table.add_row(
            stats.source,
            *(f"{w.p_value:.2g}" + ("*" if w.n_blocks < 5 * w.counts.size else "") for w in words),
            f"{words[0].max_rel_dev:.3f}",
            "-" if last is None else f"{last:,}",
            str(stats.runs.longest),
            "-" if drift is None else f"{drift.rms_ratio:.2f}",
        )
    console = stdout_console()
    console.print(table)
    console.print(
        "dev: largest |count/expected - 1| of the digits; run: longest run of equal "
        "digits; drift: RMS displacement of the digit-driven walk over 1000-step windows "
        "/ its i.i.d. value (1 = diffusive); *: fewer than 5 expected blocks per word "
        "(--json has every k)"
    )
