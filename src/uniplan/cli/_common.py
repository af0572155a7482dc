"""Shared plumbing for the command-line layer (kept light: typer, rich and stdlib only).

Conventions (docs/conventions.md, "Command-line and file interfaces"):

* ``--json`` prints exactly one JSON object on stdout and nothing else there;
  progress, logs and warnings go to stderr.
* A :class:`~uniplan.errors.UniplanError` (or a MemoryError) becomes a one-line message
  on stderr and exit code 2 (with ``--json`` also ``{"error": "..."}`` on stdout). No
  traceback.
"""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer

F = TypeVar("F", bound=Callable[..., Any])

JsonOption = Annotated[
    bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")
]

EXIT_USAGE = 2


def _json_default(obj: Any) -> Any:
    """Make numpy scalars/arrays and paths JSON-serialisable without importing numpy."""
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "__fspath__"):
        return str(obj)
    if hasattr(obj, "to_json"):
        return obj.to_json()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _clean_floats(obj: Any) -> Any:
    """Replace NaN/inf (not valid JSON) by None, recursively."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean_floats(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean_floats(v) for v in obj]
    return obj


def print_json(obj: Any) -> None:
    """Write one JSON object on stdout, followed by a newline: all of it or nothing.

    The text is built first, then written with SIGINT and SIGTERM held back, so a
    Ctrl-C during a large write (a slow pipe) cannot leave half an object on stdout;
    a signal that came meanwhile takes effect right after the write.
    """
    text = json.dumps(_clean_floats(json.loads(json.dumps(obj, default=_json_default))))
    write_all(text + "\n")


def write_all(text: str) -> None:
    """Write ``text`` on stdout in full before any SIGINT/SIGTERM is handled."""
    sys.stdout.flush()
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # an in-memory stdout (tests): one write
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    data = memoryview(text.encode(sys.stdout.encoding or "utf-8", errors="replace"))
    with _signals_held():
        while data:
            data = data[os.write(fd, data) :]


@contextlib.contextmanager
def _signals_held():
    """Block SIGINT and SIGTERM for this thread (POSIX); they are delivered on exit."""
    import signal

    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def stderr_console():
    """A rich console on stderr (progress bars, warnings, human tables of errors)."""
    from rich.console import Console

    return Console(stderr=True)


def bars_enabled(requested: bool = True) -> bool:
    """Whether to draw progress bars: asked for, and stderr is a terminal.

    In logs and pipes a live bar would leave only stray blank lines (rich cannot redraw
    there), so long work there reports by its final summary instead.
    """
    return requested and stderr_console().is_terminal


def stdout_console():
    """A rich console on stdout, for human-readable tables."""
    from rich.console import Console

    return Console()


def fail(message: str, as_json: bool = False) -> typer.Exit:
    """Report a user error as one line (and as JSON if requested); return the Exit to raise."""
    one_line = " ".join(str(message).split())
    if as_json:
        print_json({"error": one_line})
    sys.stderr.write(f"error: {one_line}\n")
    sys.stderr.flush()
    return typer.Exit(code=EXIT_USAGE)


def handle_errors(func: F) -> F:
    """Decorate a command so that UniplanError (or MemoryError) exits 2 with one line.

    The decorated command must accept a keyword argument ``as_json`` (the ``--json``
    flag) if it supports JSON output.
    """

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from uniplan.cli._announce import announcing
        from uniplan.errors import UniplanError

        as_json = bool(kwargs.get("as_json", False))
        try:
            with announcing():  # first-time digits and kernel compilation, on stderr
                return func(*args, **kwargs)
        except UniplanError as exc:
            raise fail(str(exc), as_json) from None
        except MemoryError as exc:  # e.g. a world or a count far too large for this machine
            raise fail(
                f"out of memory ({exc}); ask for a smaller world, count or budget", as_json
            ) from None
        except KeyboardInterrupt:
            sys.stderr.write("interrupted\n")
            raise typer.Exit(code=130) from None

    return wrapper  # type: ignore[return-value]


#: Options whose file must carry its format's suffix (so no other file is overwritten).
_OPTION_SUFFIXES = {"--parquet": (".parquet", ".pq")}


def check_output(path: Path | None, option: str, figure: bool = False) -> None:
    """Check, before any work, that the file ``path`` given to ``option`` can be written.

    Refuses a folder, a ``--parquet`` name not ending in ``.parquet`` (or ``.pq``) and
    (with ``figure``) a name whose suffix matplotlib cannot write;
    creates missing parent folders, then creates and removes the file if it did not
    exist, so an unwritable place (e.g. ``/proc/x.png``) fails at once, as one line.
    """
    if path is None:
        return
    from uniplan import checks as _checks
    from uniplan.errors import InputError

    if _checks.path_is_dir(path):
        raise InputError(f"{option} {path}: is a folder, expected a file name")
    wanted = _OPTION_SUFFIXES.get(option)
    if wanted and path.suffix.lower() not in wanted:
        raise InputError(f"{option} {path}: expected a file name ending in {' or '.join(wanted)}")
    if figure:
        from matplotlib.backend_bases import FigureCanvasBase

        formats = sorted(FigureCanvasBase.get_supported_filetypes())
        if path.suffix.lower().lstrip(".") not in formats:
            raise InputError(
                f"{option} {path}: expected a figure file name ending in one of "
                f".{', .'.join(formats)}"
            )
    existed = _checks.path_exists(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("ab"):
            pass
        if not existed:
            path.unlink()
    except OSError as exc:
        raise InputError(f"{option} {path}: cannot write ({exc.strerror or exc})") from None


def check_folder(path: Path, option: str) -> None:
    """Create the output folder ``path`` of ``option`` now, failing as one line if it cannot."""
    from uniplan import checks as _checks
    from uniplan.errors import InputError

    if _checks.path_exists(path) and not _checks.path_is_dir(path):
        raise InputError(f"{option} {path}: is a file, expected a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(
            f"{option} {path}: cannot create the folder ({exc.strerror or exc})"
        ) from None


def parse_cell(text: str, what: str = "cell", world: Any = None) -> Any:
    """A start or goal from command-line text: the world parses its own places
    (``world.parse_place``: a cell of a grid, a state of an automaton, a point of a
    continuous world); without a world, integers ``"x,y"`` (at least two)."""
    from uniplan.errors import InputError
    from uniplan.worlds.base import parse_cell_text

    place = getattr(world, "parse_place", None)
    if place is not None:
        return place(text, what)
    parts = parse_cell_text(text, what, "x,y")
    if len(parts) < 2:
        raise InputError(f"{what} {text!r}: expected at least two coordinates 'x,y'")
    return parts
