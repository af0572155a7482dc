"""Slow, obviously correct references for the digit sources (tests only)."""

from __future__ import annotations

import math

import mpmath

CHARS = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"


def int_to_base(n: int, base: int) -> str:
    """n written in base b (0 -> '0')."""
    out = ""
    while True:
        n, d = divmod(n, base)
        out = CHARS[d] + out
        if n == 0:
            return out


def champernowne_prefix(base: int, length: int) -> str:
    """The word 0 1 2 ... written in base b and concatenated, by definition."""
    parts, total, n = [], 0, 0
    while total < length:
        word = int_to_base(n, base)
        parts.append(word)
        total += len(word)
        n += 1
    return "".join(parts)[:length]


def champernowne_start(number: int, base: int) -> int:
    """Position of the first digit of ``number`` in the Champernowne word (by counting)."""
    position, low, width = 0, 0, 1
    while True:
        high = base**width  # numbers low..high-1 have `width` digits (0 counts as 1 digit)
        if number < high:
            return position + (number - low) * width
        position += (high - low) * width
        low, width = high, width + 1


def _mp_value(name: str):
    return {
        "pi": lambda: mpmath.mp.pi,
        "e": lambda: mpmath.mp.e,
        "sqrt2": lambda: mpmath.sqrt(2),
        "ln2": lambda: mpmath.log(2),
        "golden": lambda: (1 + mpmath.sqrt(5)) / 2,
    }[name]()


def mpmath_digits(name: str, offset: int, count: int, base: int) -> str:
    """Positions offset..offset+count-1 of a constant in base b, integer digits first."""
    with mpmath.workprec(64):
        integer = int(mpmath.floor(_mp_value(name)))
    head = int_to_base(integer, base)
    first = max(offset - len(head), 0)
    stop = offset + count - len(head)
    out = head[offset : offset + count]
    if stop > first:
        with mpmath.workprec(int(stop * math.log2(base)) + 128):
            x = _mp_value(name)
            scaled = int(mpmath.floor((x - integer) * mpmath.mpf(base) ** stop))
        window = scaled % base ** (stop - first)
        out += int_to_base(window, base).rjust(stop - first, "0")
    return out


def bits_to_digits(data: bytes, bit_start: int, count: int, k: int) -> list[int]:
    """k-bit groups of a byte string, most significant bit first, via a bit string."""
    bits = "".join(f"{byte:08b}" for byte in data)
    return [int(bits[bit_start + i * k : bit_start + (i + 1) * k], 2) for i in range(count)]
