"""Digits in a base 2^k without unpacking: views of the binary expansion.

A digit sequence read in base b = 2^k is a bit string cut into k-bit groups, most
significant bit first. :class:`PackedDigits` holds such a bit string as bytes (for the
constants, a read-only view of the memory-mapped cache: no copy, no unpacking) and where
the requested digits start in it:

    digit i = bits [bit_offset + i k, bit_offset + (i + 1) k) of ``data``,

bit 0 being the most significant bit of ``data[0]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uniplan.digits.radix import unpack_bits

__all__ = ["PackedDigits", "pack_digits"]


@dataclass(frozen=True, eq=False)
class PackedDigits:
    """``count`` k-bit digits packed most significant bit first in the bytes ``data``.

    Attributes
    ----------
    data : numpy.ndarray
        Read-only uint8 array holding at least ``bit_offset + count * k`` bits.
    bit_offset : int
        Bit of ``data`` where digit 0 starts (0 = top bit of ``data[0]``).
    bits_per_digit : int
        k, with base b = 2^k.
    count : int
        Number of digits.
    """

    data: np.ndarray
    bit_offset: int
    bits_per_digit: int
    count: int

    @property
    def base(self) -> int:
        """b = 2^k."""
        return 1 << self.bits_per_digit

    def unpack(self) -> np.ndarray:
        """The digits as a fresh uint8 array (equal to ``source.digits(...)``)."""
        if self.count == 0:
            return np.empty(0, dtype=np.uint8)
        return unpack_bits(self.data, self.bit_offset, self.count, self.bits_per_digit)

    def __len__(self) -> int:
        return self.count


def _read_only(data: np.ndarray) -> np.ndarray:
    view = np.asarray(data, dtype=np.uint8).view(np.ndarray)
    view.flags.writeable = False
    return view


def packed_view(data: np.ndarray, bit_offset: int, k: int, count: int) -> PackedDigits:
    """A :class:`PackedDigits` over ``data`` (made a read-only view)."""
    return PackedDigits(_read_only(data), int(bit_offset), int(k), int(count))


def pack_digits(digits: np.ndarray, k: int) -> PackedDigits:
    """Pack digits 0..2^k - 1 into a bit string, k bits each, most significant first.

    The fallback of sources that compute digits one by one (Champernowne, files).
    """
    values = np.asarray(digits, dtype=np.uint8)
    bits = np.unpackbits(values[:, None], axis=1)[:, 8 - k :]
    return packed_view(np.packbits(bits.ravel()), 0, k, values.size)
