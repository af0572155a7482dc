"""The ``uniplan`` command: a thin typer layer over the library.

Each command group lives in its own module exposing ``register(app)``; those modules
import only typer/rich/stdlib at import time and import heavy parts (numpy, numba,
python-flint, matplotlib) inside the command bodies, so ``uniplan --help`` is instant.
"""

from __future__ import annotations

import contextlib
import importlib
from collections.abc import Iterator
from typing import Any

import typer
from typer.core import TyperGroup

from uniplan import __version__
from uniplan.cli._common import fail


def _click_exceptions():
    """The exceptions module of the click that typer runs on (newer typer vendors it)."""
    try:
        from typer._click import exceptions
    except ImportError:  # older typer runs on the click package
        from click import exceptions
    return exceptions


class _OneLineErrors(TyperGroup):
    """The root command group, reporting click's own usage errors as one line.

    Bad option values, unknown options or commands and missing options become the
    ``error: ...`` line of every other error (exit code 2, and ``{"error": ...}`` on
    stdout under ``--json``; docs/conventions.md) instead of click's framed panel.
    """

    _as_json = False

    def make_context(self, info_name: str | None, args: list[str], *a: Any, **kw: Any) -> Any:
        self._as_json = "--json" in args
        with self._usage_errors():
            return super().make_context(info_name, args, *a, **kw)

    def get_help_option(self, ctx: Any) -> Any:
        """The root's ``--help``, shown as a plain flag like ``--version``."""
        option = super().get_help_option(ctx)
        if option is not None:
            option.metavar = ""
        return option

    def invoke(self, ctx: Any) -> Any:
        with self._usage_errors():
            return super().invoke(ctx)

    @contextlib.contextmanager
    def _usage_errors(self) -> Iterator[None]:
        exceptions = _click_exceptions()
        try:
            yield
        except getattr(exceptions, "NoArgsIsHelpError", ()) as exc:
            typer.echo(exc.ctx.get_help())  # a bare command group: its help, on stdout
            raise typer.Exit(2) from None
        except exceptions.ClickException as exc:
            ctx = getattr(exc, "ctx", None)
            hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
            raise fail(exc.format_message() + hint, self._as_json) from None


app = typer.Typer(
    cls=_OneLineErrors,
    name="uniplan",
    help=(
        "Universal plans: one action sequence, the digits of a normal number read as "
        "moves, solves every grid and planar planning problem with no sensing."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    # plain click help: typer's rich help imports rich.markdown and markdown_it, which
    # doubles the start-up time of `uniplan --help` (docs/benchmarks.md)
    rich_markup_mode=None,
)

# One module per command group; each defines register(app: typer.Typer) -> None.
_COMMAND_MODULES = [
    "digits_cmd",
    "bench_cmd",
    "study_cmd",
    "world_cmd",
    "run_cmd",
    "theory_cmd",
    "expect_cmd",
    "scaling_cmd",
]


def _version_callback(value: bool) -> None:
    if value:
        typer.echo(f"uniplan {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False,
        "--version",
        callback=_version_callback,
        is_eager=True,
        metavar="",  # a plain flag in --help (typer would print "<bool>" beside it)
        help="Show the version and exit.",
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
