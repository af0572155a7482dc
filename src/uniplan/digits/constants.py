"""Exact binary expansions of the classical constants (pi, e, sqrt 2, ln 2, golden ratio).

Each constant x is known here by its integer part and by

    F(n) = floor((x - floor(x)) * 2^n),

the first n bits of its fractional part, computed exactly:

* pi, e, ln 2 with FLINT's ball arithmetic (python-flint ``arb``, the fastest library
  measured on our machine, multi-threaded): the ball's error radius is checked, and
  F(n) is accepted only when the whole ball has the same floor, so every bit is certain;
  otherwise the working precision is raised and the value recomputed.
* sqrt 2 and the golden ratio (1 + sqrt 5) / 2 by exact integer square roots.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

from uniplan.checks import text_int

__all__ = ["CONSTANTS", "Constant", "fraction_bytes", "thread_count"]

_GUARD_BITS = 64


@dataclass(frozen=True)
class Constant:
    """A real constant: its integer part and an exact generator of fractional bits."""

    name: str
    integer_part: int
    description: str
    fraction_bits: Callable[[int], int]  # n -> floor(frac * 2^n), exact


def thread_count() -> int:
    """Threads FLINT may use: ``$UNIPLAN_THREADS`` or every core this process may use."""
    try:
        threads = text_int(os.environ.get("UNIPLAN_THREADS", ""))
    except ValueError:  # unset or not a number: every core
        threads = 0
    if threads > 0:
        return threads
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _arb_fraction(make: Callable[[], object], integer_part: int, nbits: int) -> int:
    """floor((x - integer_part) * 2^nbits) for the arb constant ``make()``, certified."""
    from flint import ctx, fmpz

    saved = ctx.prec, ctx.threads
    guard = _GUARD_BITS
    try:
        ctx.threads = thread_count()
        for _ in range(6):
            ctx.prec = nbits + guard + integer_part.bit_length()
            ball = make() - integer_part
            # multiplying by 2^n is exact; floor of a ball is one integer iff the ball
            # does not straddle an integer, i.e. iff all n bits are certain
            value = (ball * (fmpz(1) << nbits)).floor().unique_fmpz()
            if value is not None:
                return int(value)
            guard *= 8
    finally:
        ctx.prec, ctx.threads = saved
    raise ArithmeticError(f"could not certify {nbits} bits (ball too wide)")


def _pi_bits(nbits: int) -> int:
    from flint import arb

    return _arb_fraction(arb.pi, 3, nbits)


def _e_bits(nbits: int) -> int:
    from flint import arb

    return _arb_fraction(arb.const_e, 2, nbits)


def _ln2_bits(nbits: int) -> int:
    from flint import arb

    return _arb_fraction(arb.const_log2, 0, nbits)


def _sqrt2_bits(nbits: int) -> int:
    from flint import fmpz

    # floor(sqrt(2) * 2^n) = isqrt(2 * 4^n); subtract the integer part 1 * 2^n
    return int((fmpz(2) << (2 * nbits)).isqrt()) - (1 << nbits)


def _golden_bits(nbits: int) -> int:
    from flint import fmpz

    # floor((1 + sqrt 5) / 2 * 2^n) = (2^n + isqrt(5 * 4^n)) >> 1, exactly: with
    # m = 2^n + isqrt(5 * 4^n) and 0 <= f < 1, floor((m + f) / 2) = m >> 1.
    root = int((fmpz(5) << (2 * nbits)).isqrt())
    return (((1 << nbits) + root) >> 1) - (1 << nbits)


CONSTANTS: dict[str, Constant] = {
    c.name: c
    for c in (
        Constant("pi", 3, "pi = 3.14159...", _pi_bits),
        Constant("e", 2, "Euler's number e = 2.71828...", _e_bits),
        Constant("sqrt2", 1, "square root of 2 = 1.41421...", _sqrt2_bits),
        Constant("ln2", 0, "natural logarithm of 2 = 0.69314...", _ln2_bits),
        Constant("golden", 1, "golden ratio (1 + sqrt 5) / 2 = 1.61803...", _golden_bits),
    )
}


def fraction_bytes(name: str, nbytes: int) -> bytes:
    """The first ``8 * nbytes`` fractional bits of constant ``name``, packed MSB first."""
    value = CONSTANTS[name].fraction_bits(8 * nbytes)
    return value.to_bytes(nbytes, "big")
