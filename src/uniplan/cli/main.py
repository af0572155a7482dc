"""The ``uniplan`` command: a thin typer layer over the library.

Each command group lives in its own module exposing ``register(app)``; those modules
import only typer/rich/stdlib at import time and import heavy parts (numpy, numba,
python-flint, matplotlib) inside the command bodies, so ``uniplan --help`` is instant.
"""

from __future__ import annotations

import importlib

import typer

from uniplan import __version__

app = typer.Typer(
    name="uniplan",
    help=(
        "Universal plans: one action sequence, the digits of a normal number read as "
        "moves, solves every grid and planar planning problem with no sensing."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode="rich",
)

# One module per command group; each defines register(app: typer.Typer) -> None.
_COMMAND_MODULES = [
    "digits_cmd",
    "bench_cmd",
    "study_cmd",
    "world_cmd",
    "run_cmd",
    "theory_cmd",
]


def _version_callback(value: bool) -> None:
    if value:
        typer.echo(f"uniplan {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version_callback, is_eager=True, help="Show the version."
    ),
) -> None:
    """Universal plans from the digits of normal numbers."""


for _name in _COMMAND_MODULES:
    importlib.import_module(f"uniplan.cli.{_name}").register(app)


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":
    main()
