"""Argument checks shared by every public function (one home, one wording).

Each check returns the value converted to a plain Python type or raises
:class:`~uniplan.errors.InputError` with a one-line message ``"<name>: expected ..., got
..."``. Stdlib only: numpy integers are accepted through :class:`numbers.Integral`, numpy
floats through :class:`numbers.Real`; ``bool`` is never a number here.
"""

from __future__ import annotations

import math
import numbers
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from uniplan.errors import InputError, SpecError
from uniplan.limits import MAX_POSITION

__all__ = [
    "COALESCE_MODES",
    "check_choice",
    "check_coalesce",
    "check_coalesced",
    "check_int",
    "check_max_steps",
    "check_offset",
    "check_positive_real",
    "check_probabilities",
    "check_quantiles",
    "check_real",
    "check_seed",
    "int_param",
    "is_int",
    "is_real",
    "nonnegative_int_param",
    "path_exists",
    "path_is_dir",
    "path_is_file",
    "path_os_error",
    "positive_real_param",
    "short_repr",
    "text_int",
]

COALESCE_MODES = ("auto", "merge", "off")
"""Exact coalescing of trials, named the same in the library, CLI, specs and metadata."""


def is_int(value: Any) -> bool:
    """True for Python and numpy integers, False for bool and everything else."""
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def is_real(value: Any) -> bool:
    """True for Python and numpy reals (integers included), False for bool and the rest."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def short_repr(value: Any, limit: int = 60) -> str:
    """``repr(value)``, cut to about ``limit`` characters (a 400-digit integer, a long
    list), so that an error message stays one readable line."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[: limit - 24]}... ({len(text):,} characters)"


def _bounds_text(low: int | float | None, high: int | float | None) -> str:
    if high == MAX_POSITION:  # the engines' 64-bit limit reads better as a power of two
        return f" >= {low:,} and not beyond 2^63 - 1 (64-bit integers)"
    if low is not None and high is not None:
        return f" in {low:,}..{high:,}"
    if low is not None:
        return f" >= {low:,}"
    if high is not None:
        return f" <= {high:,}"
    return ""


def check_int(
    value: Any,
    name: str,
    *,
    low: int | None = None,
    high: int | None = None,
    error: type[InputError] = InputError,
) -> int:
    """``int(value)`` if it is an integer in [low, high], else ``error`` naming ``name``."""
    if not is_int(value):
        raise error(f"{name}: expected an integer{_bounds_text(low, high)}, got {value!r}")
    out = int(value)
    if (low is not None and out < low) or (high is not None and out > high):
        raise error(f"{name}: expected an integer{_bounds_text(low, high)}, got {out:,}")
    return out


def check_seed(
    value: Any,
    name: str = "seed",
    *,
    low: int = 0,
    high: int | None = None,
    error: type[InputError] = InputError,
) -> int:
    """A generator seed: an integer >= 0 (numpy's seed sequences refuse negatives; OMPL's
    start at ``low=1``), the one seed check of every world generator, random source and
    bridge (``3.0``, ``True`` and ``"3"`` are refused everywhere)."""
    return check_int(value, name, low=low, high=high, error=error)


def int_param(
    value: Any,
    name: str,
    *,
    low: int | None = None,
    high: int | None = None,
    error: type[InputError] = InputError,
) -> int:
    """An integer given as a number or as decimal text (``"7"``, from a source name or a
    spec field), in [low, high]: :func:`check_int` after reading the text, so ``"3.0"``
    is refused as ``3.0`` is."""
    if isinstance(value, str):
        try:
            value = text_int(value)
        except ValueError:
            bounds = _bounds_text(low, high)
            raise error(f"{name}: expected an integer{bounds}, got {value!r}") from None
    return check_int(value, name, low=low, high=high, error=error)


_INT_TEXT = re.compile(r"\s*[+-]?[0-9]+\s*")


def text_int(text: str) -> int:
    """The integer written in ``text``: decimal digits with an optional sign and blanks
    around, the one rule of every parser (specs, source names, files, ``x,y`` places).

    Raises ValueError (as ``int`` does) for anything else: ``"3.0"``, ``"1_000"``, ``""``,
    so callers keep their own located message.
    """
    if not isinstance(text, str) or not _INT_TEXT.fullmatch(text):
        raise ValueError(f"not an integer: {text!r}")
    return int(text)


def check_offset(value: Any, name: str = "offset") -> int:
    """A digit position: an integer in 0..2^63 - 1."""
    return check_int(value, name, low=0, high=MAX_POSITION)


def check_max_steps(value: Any, name: str = "max_steps") -> int:
    """A budget of actions: an integer in 1..2^63 - 1."""
    return check_int(value, name, low=1, high=MAX_POSITION)


def check_real(
    value: Any,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> float:
    """A finite real in [low, high] (or (low, high] with ``low_open``)."""
    if not is_real(value):
        raise InputError(f"{name}: expected a real number, got {short_repr(value)}")
    try:
        out = float(value)
    except OverflowError:  # a huge Python int
        raise InputError(
            f"{name}: expected a finite real number, got {short_repr(value)}"
        ) from None
    if not math.isfinite(out):
        raise InputError(f"{name}: expected a finite real number, got {value!r}")
    below = low is not None and (out <= low if low_open else out < low)
    if below or (high is not None and out > high):
        lower = "" if low is None else (f"> {low}" if low_open else f">= {low}")
        upper = "" if high is None else f"<= {high}"
        bounds = " and ".join(b for b in (lower, upper) if b)
        raise InputError(f"{name}: expected a real number {bounds}, got {out!r}")
    return out


def check_positive_real(value: Any, name: str) -> float:
    """A finite real > 0."""
    return check_real(value, name, low=0.0, low_open=True)


def check_choice(value: Any, name: str, choices: Sequence[str]) -> str:
    """One of the strings ``choices`` (a bool or a number is never one of them)."""
    if not isinstance(value, str) or value not in choices:
        expected = ", ".join(repr(m) for m in choices)
        raise InputError(f"{name}: expected one of {expected}, got {value!r}")
    return value


def check_coalesce(value: Any, name: str = "coalesce") -> str:
    """One of ``"auto"``, ``"merge"``, ``"off"``."""
    return check_choice(value, name, COALESCE_MODES)


def check_coalesced(value: Any, name: str = "coalesced") -> str:
    """The engine that ran a study: ``"merge"`` or ``"off"`` (``"auto"`` is resolved)."""
    return check_choice(value, name, COALESCE_MODES[1:])


def check_probabilities(values: Sequence[Any], k: int, name: str = "probs") -> tuple[float, ...]:
    """k non-negative reals summing to 1 within 1e-9 (a digit distribution p_0..p_(k-1))."""
    try:
        items = list(values)
    except TypeError:
        raise InputError(f"{name}: expected {k} probabilities, got {values!r}") from None
    if len(items) != k:
        raise InputError(f"{name}: expected {k} probabilities (one per digit), got {len(items)}")
    probs = tuple(check_real(p, f"{name}[{i}]", low=0.0) for i, p in enumerate(items))
    if abs(math.fsum(probs) - 1.0) > 1e-9:
        raise InputError(f"{name}: expected probabilities summing to 1, got {math.fsum(probs)!r}")
    return probs


def check_quantiles(values: Sequence[Any], name: str = "quantiles") -> tuple[float, ...]:
    """Levels q with 0 < q < 1."""
    try:
        items = list(values)
    except TypeError:
        raise InputError(f"{name}: expected a list of levels in (0, 1), got {values!r}") from None
    out = []
    for i, q in enumerate(items):
        level = check_real(q, f"{name}[{i}]")
        if not 0.0 < level < 1.0:
            raise InputError(f"{name}: expected levels in (0, 1), got {level!r}")
        out.append(level)
    return tuple(out)


def nonnegative_int_param(value: Any, name: str) -> int:
    """A plan or world parameter in 0..2^63 - 1 given as an integer or as text (``"8"``):
    :func:`int_param` with those bounds."""
    return int_param(value, name, low=0, high=MAX_POSITION)


def positive_real_param(value: Any, name: str) -> float:
    """A plan or world parameter > 0 given as a number or as text (``"0.25"``)."""
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise InputError(f"{name}: expected a real number > 0, got {value!r}") from None
    return check_positive_real(value, name)


# -- paths that never raise: ``Path.is_file()`` and friends raise OSError for a name the
# OS refuses (ENAMETOOLONG: over 255 bytes per component on Linux), so a long world spec
# or output name used to crash; these answer False instead.


def path_is_file(path: str | os.PathLike) -> bool:
    """Whether ``path`` is an existing file; False when the OS refuses the name."""
    try:
        return Path(path).is_file()
    except (OSError, ValueError):  # ValueError: an embedded NUL byte
        return False


def path_is_dir(path: str | os.PathLike) -> bool:
    """Whether ``path`` is an existing folder; False when the OS refuses the name."""
    try:
        return Path(path).is_dir()
    except (OSError, ValueError):
        return False


def path_exists(path: str | os.PathLike) -> bool:
    """Whether ``path`` exists; False when the OS refuses the name."""
    try:
        return Path(path).exists()
    except (OSError, ValueError):
        return False


def path_os_error(path: str | os.PathLike) -> str | None:
    """Why the OS refuses the name ``path`` (e.g. "File name too long"), or None."""
    try:
        os.stat(path)
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as exc:
        return getattr(exc, "strerror", None) or str(exc)
    return None


# ------------------------------------------------------------------ generator spec fields
def spec_items(spec: str, prefix: str) -> list[tuple[str, str]]:
    """The ``key=value`` fields of a generator spec ``prefix:key=value:...``, in order.

    Raises
    ------
    SpecError
        When the spec does not start with ``prefix:``, a field has no ``=`` or a key is
        given twice (``balls:d=3:d=4`` would silently take the last).
    """
    parts = spec.split(":")
    if parts[0] != prefix:
        raise SpecError(f"spec {spec!r}: expected it to start with '{prefix}:'")
    items = []
    for part in parts[1:]:
        key, sep, value = part.partition("=")
        if not sep:
            raise SpecError(f"spec {spec!r}: expected key=value, got {part!r}")
        if any(key == k for k, _ in items):
            raise SpecError(f"spec {spec!r}: key {key!r} given twice")
        items.append((key, value))
    return items


def spec_int(value: str, key: str, spec: str, low: int = 0, high: int | None = MAX_POSITION) -> int:
    """An integer field of a generator spec in [low, high], else a SpecError naming it
    (``high=None``: no upper bound here, the generator checks its own limit)."""
    try:
        out = int(value)
    except ValueError:
        raise SpecError(f"spec {spec!r}, key {key!r}: expected an integer, got {value!r}") from None
    if out < low or (high is not None and out > high):
        bounds = f" >= {low:,}" if out < low else _bounds_text(low, high)
        raise SpecError(f"spec {spec!r}, key {key!r}: expected an integer{bounds}, got {out}")
    return out


def spec_real(value: str, key: str, spec: str) -> float:
    """A real field of a generator spec, else a SpecError naming it."""
    try:
        return float(value)
    except ValueError:
        raise SpecError(f"spec {spec!r}, key {key!r}: expected a real, got {value!r}") from None


def spec_range(value: str, key: str, spec: str) -> tuple[float, float]:
    """A range ``a..b`` (or one real ``a``: ``a..a``) in a generator spec."""
    lo, _, hi = value.partition("..")
    return spec_real(lo, key, spec), spec_real(hi or lo, key, spec)


def spec_point(value: str, key: str, spec: str, d: int = 2) -> tuple[float, ...]:
    """A point ``x,y[,...]`` of ``d`` reals in a generator spec, else a SpecError."""
    try:
        point = tuple(float(p) for p in value.split(","))
    except ValueError:
        point = ()
    if len(point) != d:
        form = ",".join("xyzw"[k] if k < 4 else f"x{k + 1}" for k in range(d))
        raise SpecError(f"spec {spec!r}, key {key!r}: expected '{form}', got {value!r}")
    return point
