"""Digit arithmetic: bit slicing for bases 2^k, big-integer radix conversion otherwise.

A constant's fractional part x - floor(x) is held as its binary expansion: the integer
F = floor(frac * 2^n) packed most significant bit first. Digits in a base b = 2^k are
consecutive k-bit groups of those bits; digits in any other base come from the exact
integer floor(frac * b^m), obtained from F by one multiplication and one shift, then
written out in base b by GMP's subquadratic conversion.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "DIGIT_CHARS",
    "byte_spread_table",
    "digits_from_string",
    "fraction_to_radix",
    "integer_digits",
    "power_of_two_exponent",
    "to_string",
    "unpack_bits",
]

DIGIT_CHARS = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"
_CHAR_TABLE = np.frombuffer(DIGIT_CHARS.encode("ascii"), dtype=np.uint8)

# byte -> digit value for '0'-'9', 'a'-'z', 'A'-'Z'; 255 elsewhere
_VALUE_OF_BYTE = np.full(256, 255, dtype=np.uint8)
_VALUE_OF_BYTE[ord("0") : ord("9") + 1] = np.arange(10)
_VALUE_OF_BYTE[ord("a") : ord("z") + 1] = np.arange(10, 36)
_VALUE_OF_BYTE[ord("A") : ord("Z") + 1] = np.arange(10, 36)


def _spread_table(k: int) -> np.ndarray:
    """byte -> its 8/k k-bit digits, packed in one integer of 8/k bytes (memory order)."""
    shifts = np.arange(8 - k, -1, -k, dtype=np.uint8)
    rows = (np.arange(256, dtype=np.uint8)[:, None] >> shifts[None, :]) & np.uint8((1 << k) - 1)
    table = np.ascontiguousarray(rows).view({1: np.uint64, 2: np.uint32, 4: np.uint16}[k])
    table = table.ravel()
    table.setflags(write=False)  # shared by every caller
    return table


_SPREAD = {k: _spread_table(k) for k in (1, 2, 4)}


def byte_spread_table(k: int) -> np.ndarray:
    """Byte -> its 8/k digits of k bits (k = 1, 2, 4), as one uint64/32/16 word whose
    bytes in memory order are the digits, most significant first (read-only)."""
    return _SPREAD[k]


def power_of_two_exponent(base: int) -> int | None:
    """Return k if ``base == 2**k`` (k >= 1), else None."""
    if base >= 2 and base & (base - 1) == 0:
        return base.bit_length() - 1
    return None


def integer_digits(value: int, base: int) -> list[int]:
    """Digits of a non-negative integer in ``base``, most significant first (0 -> [0])."""
    out = []
    while True:
        value, d = divmod(value, base)
        out.append(d)
        if value == 0:
            return out[::-1]


def unpack_bits(buf: np.ndarray, bit_start: int, count: int, k: int) -> np.ndarray:
    """Read ``count`` k-bit digits starting at bit ``bit_start`` of the bytes ``buf``.

    Bits are numbered most significant first across the bytes (bit 0 is the top bit of
    ``buf[0]``). ``buf`` must hold at least ``bit_start + count * k`` bits. O(count)
    vectorised numpy work, no Python loop over digits.
    """
    bit_stop = bit_start + count * k
    byte0, byte1 = bit_start // 8, -(-bit_stop // 8)
    chunk = np.asarray(buf[byte0:byte1], dtype=np.uint8)
    lead = bit_start - 8 * byte0
    if k == 8 and lead == 0:
        return chunk.copy()
    if 8 % k == 0 and lead % k == 0:  # digits never straddle a byte: one table lookup
        first = lead // k
        return np.take(_SPREAD[k], chunk).view(np.uint8)[first : first + count]
    bits = np.unpackbits(chunk)[lead : lead + count * k].reshape(count, k)
    out = np.zeros(count, dtype=np.uint8)
    for i in range(k):  # k <= 5 passes over the whole array, not a loop over digits
        out <<= np.uint8(1)
        out |= bits[:, i]
    return out


def fraction_to_radix(fraction: int, nbits: int, base: int, ndigits: int) -> np.ndarray | None:
    """First ``ndigits`` base-``base`` digits of a real known as F = floor(frac * 2^nbits).

    The true fraction lies in [F / 2^n, (F + 1) / 2^n). The digits are floor(frac * b^m);
    they are certain when both ends of that interval give the same integer, i.e. when
    the remainder R of F * b^m modulo 2^n satisfies R + b^m <= 2^n. Returns None when the
    bits do not settle all m digits (the caller then supplies more bits).
    """
    import gmpy2

    scale = gmpy2.mpz(base) ** ndigits
    product = gmpy2.mpz(fraction) * scale
    digits_value = product >> nbits
    remainder = gmpy2.f_mod_2exp(product, nbits)
    if remainder + scale > gmpy2.mpz(1) << nbits:
        return None
    text = digits_value.digits(base).encode("ascii") if digits_value else b"0"
    values = _VALUE_OF_BYTE[np.frombuffer(text, dtype=np.uint8)]
    out = np.zeros(ndigits, dtype=np.uint8)
    out[ndigits - values.size :] = values  # leading zeros of floor(frac * b^m)
    return out


def to_string(digits: np.ndarray) -> str:
    """Write digits (values 0..35) as one string of characters 0-9, A-Z."""
    return _CHAR_TABLE[np.asarray(digits, dtype=np.uint8)].tobytes().decode("ascii")


def digits_from_string(text: str) -> np.ndarray:
    """Inverse of :func:`to_string` (case-insensitive); raises ValueError on other chars."""
    values = _VALUE_OF_BYTE[np.frombuffer(text.encode("ascii"), dtype=np.uint8)]
    if values.size and values.max() == 255:
        raise ValueError(f"not a digit string: {text[:40]!r}")
    return values
