"""``uniplan digits SOURCE ...`` and ``uniplan cache info|clear``.

Imports only typer/rich/stdlib at import time; the digit machinery (numpy,
python-flint, gmpy2) is imported inside the commands.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated

import typer

from uniplan.cli._common import (
    JsonOption,
    check_output,
    fail,
    handle_errors,
    print_json,
)

CacheDirOption = Annotated[
    Path | None,
    typer.Option(
        "--cache-dir",
        help="Digit cache folder (default: $UNIPLAN_CACHE_DIR or the user cache directory).",
    ),
]


@contextlib.contextmanager
def _cache_dir(cache_dir: Path | None) -> Iterator[None]:
    """Point the digit cache at ``cache_dir`` for the duration of one command."""
    if cache_dir is None:
        yield
        return
    old = os.environ.get("UNIPLAN_CACHE_DIR")
    os.environ["UNIPLAN_CACHE_DIR"] = str(cache_dir)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("UNIPLAN_CACHE_DIR", None)
        else:
            os.environ["UNIPLAN_CACHE_DIR"] = old


def _open_source(source: str, seed: int | None, base: int):
    """The source; a digit file is checked whole against ``--base``."""
    from uniplan.digits import get_source
    from uniplan.digits.sources import check_base
    from uniplan.errors import DigitSourceError

    is_random = source.strip().lower().startswith("random")
    if seed is not None and not is_random:
        raise DigitSourceError(f"--seed applies to the random source only, not {source!r}")
    if source.startswith("file:"):
        return get_source(source, base=check_base(base))
    return get_source(source, seed=seed) if seed is not None else get_source(source)


# the names of uniplan.digits.get_source (a literal: importing uniplan.digits costs numpy)
SOURCES_HELP = (
    "pi, e, sqrt2, ln2, golden, champernowne, random[:seed=N], padded[:r=R], listing[:r=R], "
    "sparse, biased[:p=P][:seed=N] or file:PATH."
)


@handle_errors
def digits_command(
    source: Annotated[
        str,
        typer.Argument(help=SOURCES_HELP),
    ],
    base: Annotated[int, typer.Option("--base", "-b", help="Base b, 2..36.")] = 4,
    offset: Annotated[
        int, typer.Option("--offset", help="First position (0 = first integer digit).")
    ] = 0,
    count: Annotated[int, typer.Option("--count", "-n", help="Number of digits.")] = 100,
    seed: Annotated[int | None, typer.Option("--seed", help="Seed of the random source.")] = None,
    precompute: Annotated[
        int | None,
        typer.Option("--precompute", help="Fill the cache with N digits and report time/size."),
    ] = None,
    stats: Annotated[
        bool, typer.Option("--stats", help="Digit statistics instead of digits.")
    ] = False,
    max_k: Annotated[int, typer.Option("--max-k", help="Longest block length for --stats.")] = 6,
    figure: Annotated[
        Path | None, typer.Option("--figure", help="With --stats: save a figure.")
    ] = None,
    cache_dir: CacheDirOption = None,
    as_json: JsonOption = False,
) -> None:
    """Print digits of a normal number (positions per convention 1, docs/conventions.md)."""
    if stats and precompute is not None:
        raise fail("--stats and --precompute cannot be combined", as_json)
    if not stats and (figure is not None or max_k != 6):
        option = "--figure" if figure is not None else "--max-k"
        raise fail(f"{option}: applies with --stats only", as_json)
    if precompute is not None and (offset != 0 or count != 100):
        option = "--offset" if offset != 0 else "--count"
        raise fail(f"{option}: --precompute N fills positions 0..N-1; drop {option}", as_json)
    check_output(figure, "--figure", figure=True)
    with _cache_dir(cache_dir):
        if stats:
            return _stats(source, base, offset, count, max_k, seed, as_json, figure)
        src = _open_source(source, seed, base)
        if precompute is not None:
            result = src.precompute(precompute, base=base)
            if as_json:
                print_json(result.to_json())
            else:
                typer.echo(result.summary())
            return None
        text = src.digit_string(offset, count, base=base)
    if as_json:
        print_json({"source": src.name, "base": base, "offset": offset, "digits": text})
    else:
        typer.echo(text)
    return None


def _stats(source, base, offset, count, max_k, seed, as_json, figure):
    try:
        from uniplan.cli._digit_stats import stats_command
    except ModuleNotFoundError as exc:
        if exc.name != "uniplan.cli._digit_stats":
            raise
        raise fail(
            "digit statistics are not available (uniplan.cli._digit_stats)", as_json
        ) from None
    return stats_command(
        source=source,
        base=base,
        offset=offset,
        count=count,
        max_k=max_k,
        seed=seed,
        as_json=as_json,
        figure=figure,
    )


cache_app = typer.Typer(
    name="cache", help="Inspect or clear the digit cache.", no_args_is_help=True
)


@cache_app.command("info")
@handle_errors
def cache_info(cache_dir: CacheDirOption = None, as_json: JsonOption = False) -> None:
    """List the cache files: source, base, fractional digits held, size, status."""
    from uniplan.digits import get_cache

    with _cache_dir(cache_dir):
        cache = get_cache()
        entries = cache.entries()
    total = sum(e.bytes for e in entries)
    if as_json:
        print_json(
            {"path": str(cache.root), "files": [e.to_json() for e in entries], "total_bytes": total}
        )
        return
    from rich.table import Table

    from uniplan.cli._common import stdout_console

    table = Table(title=f"digit cache: {cache.root}", title_justify="left")
    for column in ("file", "source", "base", "fraction digits", "bytes", "status"):
        table.add_column(column, justify="right" if column in ("base", "bytes") else "left")
    for e in entries:
        table.add_row(
            e.file, e.source, str(e.base), f"{e.fraction_digits:,}", f"{e.bytes:,}", e.status
        )
    console = stdout_console()
    console.print(table if entries else f"digit cache: {cache.root} (empty)")
    if entries:
        console.print(f"total: {total:,} bytes in {len(entries)} file(s)")


@cache_app.command("clear")
@handle_errors
def cache_clear(cache_dir: CacheDirOption = None, as_json: JsonOption = False) -> None:
    """Delete every digit cache file (they are recomputed on demand)."""
    from uniplan.digits import get_cache

    with _cache_dir(cache_dir):
        cache = get_cache()
        removed, freed = cache.clear()
    if as_json:
        print_json({"path": str(cache.root), "removed": removed, "bytes": freed})
    else:
        typer.echo(f"removed {removed} file(s), {freed:,} bytes, from {cache.root}")


def register(app: typer.Typer) -> None:
    """Add ``digits`` and ``cache`` to the ``uniplan`` command."""
    app.command("digits")(digits_command)
    app.add_typer(cache_app, name="cache")
