"""Which real numbers a continuous world may hold (issue 14, defects D4 and D7).

The engine tests collisions in float64 on points x_I + i * h of an exact integer lattice
and compares squared distances. Squares of lengths below 2^-500 underflow (a world of
extent 1e-160 never reached its goal: its squared goal radius was 0) and squares of
coordinates above 2^500 overflow (a 400-digit integer, 1e308 centres, 1e300 bounds or a
goal radius of 1e308 raised OverflowError). Such numbers are refused here with a one-line
:class:`~uniplan.errors.InputError` naming the key: every coordinate has |x| <= 2^500,
every positive length (a box extent, a radius, a voxel size) lies in [2^-500, 2^500].
Inside these limits every intermediate value of the geometry stays a normal float.
"""

from __future__ import annotations

from uniplan.checks import check_real, is_int, short_repr
from uniplan.errors import InputError

__all__ = [
    "MAX_COORDINATE",
    "MIN_LENGTH",
    "check_coordinate",
    "check_length",
    "check_radius",
    "check_vector",
]

MAX_COORDINATE = 2.0**500  # about 3.3e150
MIN_LENGTH = 2.0**-500  # about 3.1e-151


def _real(value, what: str) -> float:
    if is_int(value) and abs(value) > MAX_COORDINATE:  # float(value) would overflow
        raise InputError(f"{what}: {short_repr(value)} is too large for the lattice (|x| <= 2^500)")
    return check_real(value, what)


def check_coordinate(value, what: str) -> float:
    """A finite float with |x| <= 2^500, else InputError naming ``what``."""
    out = _real(value, what)
    if abs(out) > MAX_COORDINATE:
        raise InputError(f"{what}: {out!r} is too large for the lattice (|x| <= 2^500)")
    return out


def check_vector(value, d: int, what: str) -> tuple[float, ...]:
    """d coordinates (each as :func:`check_coordinate`), else InputError naming ``what``."""
    try:
        items = tuple(value)
    except TypeError:
        raise InputError(f"{what}: expected {d} coordinates, got {value!r}") from None
    if len(items) != d:
        raise InputError(f"{what}: expected {d} coordinates, got {len(items)}")
    return tuple(check_coordinate(v, what) for v in items)


def check_length(value, what: str, *, zero: bool = False) -> float:
    """A length in [2^-500, 2^500] (or exactly 0 when ``zero``), else InputError."""
    out = _real(value, what)
    if zero and out == 0.0:
        return out
    if not out > 0:
        bound = ">= 0" if zero else "> 0"
        raise InputError(f"{what}: expected a length {bound}, got {out!r}")
    if out > MAX_COORDINATE:
        raise InputError(f"{what}: {out!r} is too large for the lattice (at most 2^500)")
    if out < MIN_LENGTH:
        raise InputError(
            f"{what}: {out!r} is too small for the lattice (at least 2^-500; its square underflows)"
        )
    return out


def check_radius(value, what: str = "goal_radius") -> float:
    """A goal radius r > 0 whose square is a normal float (see :func:`check_length`)."""
    return check_length(value, what)
