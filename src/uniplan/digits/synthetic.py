"""Digit sources computed directly at any offset: Champernowne's number and PCG64.

Neither needs a cache: both are evaluated at an arbitrary position in O(count) numpy
work, without materialising the prefix.
"""

from __future__ import annotations

import numpy as np

from uniplan.checks import check_seed
from uniplan.digits.packed import PackedDigits, packed_view
from uniplan.digits.radix import power_of_two_exponent, unpack_bits
from uniplan.digits.sources import DigitSource
from uniplan.errors import DigitSourceError

__all__ = ["ChampernowneSource", "RandomSource", "champernowne_block"]

_INT64_MAX = (1 << 63) - 1


def champernowne_block(position: int, base: int) -> tuple[int, int, int]:
    """Locate ``position`` in the base-b Champernowne word 0 1 2 ... (b-1) 10 11 ...

    Numbers with L digits form one block: L = 1 holds the b numbers 0..b-1, and L >= 2
    holds the (b - 1) * b^(L-1) numbers b^(L-1)..b^L - 1, each written with L digits.

    Returns
    -------
    (L, start, first) : tuple of int
        Digit length of the block containing ``position``, the position where that
        block starts, and the first number written in it.
    """
    length, start, first, size = 1, 0, 0, base
    while position >= start + size:
        start += size
        length += 1
        first = base ** (length - 1)
        size = length * (base - 1) * first
    return length, start, first


class ChampernowneSource(DigitSource):
    """Champernowne's number in base b: 0, 1, 2, ... written in base b, concatenated.

    Base 4 gives 0 1 2 3 1 0 1 1 1 2 1 3 2 0 ... (position 0 is the digit of 0).
    """

    name = "champernowne"

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        out = np.empty(count, dtype=np.uint8)
        position, stop, filled = offset, offset + count, 0
        while position < stop:
            length, start, first = champernowne_block(position, base)
            block_stop = start + length * ((base - 1) * first if length > 1 else base)
            end = min(stop, block_stop)
            out[filled : filled + end - position] = self._block_digits(
                position - start, end - start, length, first, base
            )
            filled += end - position
            position = end
        return out

    @staticmethod
    def _block_digits(lo: int, hi: int, length: int, first: int, base: int) -> np.ndarray:
        """Digits lo..hi-1 (relative to the block start) of the block of L-digit numbers."""
        n0, n1 = lo // length, (hi - 1) // length + 1  # numbers touched, relative
        if first + n1 > _INT64_MAX:
            raise DigitSourceError(f"champernowne: offset {lo:,} in block L={length} too large")
        numbers = np.arange(first + n0, first + n1, dtype=np.int64)
        table = np.empty((numbers.size, length), dtype=np.uint8)
        for column in range(length - 1, -1, -1):  # L passes, each over all numbers
            numbers, table[:, column] = np.divmod(numbers, base)
        skip = lo - n0 * length
        return table.reshape(-1)[skip : skip + hi - lo]


class RandomSource(DigitSource):
    """The paper's pseudorandom actions: a seeded PCG64 stream, random access by offset.

    With w_0, w_1, ... the generator's 64-bit outputs (numpy ``PCG64(seed)``):

    * in a base 2^k the digits are consecutive k-bit groups of the bit string
      w_0 w_1 w_2 ... (each word most significant bit first), i.e. the binary
      expansion of a random real read in base 2^k;
    * in any other base b, digit p is floor(b * w_p / 2^64).

    ``PCG64.advance`` jumps to any word, so reads at any offset cost O(count).

    Parameters
    ----------
    seed : int
        Non-negative seed; the canonical name is ``"random:seed=<seed>"``.
    """

    def __init__(self, seed: int = 0) -> None:
        self.seed = check_seed(seed, error=DigitSourceError)
        self.name = f"random:seed={self.seed}"

    def _words(self, first: int, count: int) -> np.ndarray:
        generator = np.random.PCG64(self.seed)
        generator.advance(first)
        return generator.random_raw(count)

    def _packed(self, offset: int, count: int, k: int) -> PackedDigits:
        bit0, bit1 = offset * k, (offset + count) * k
        word0, word1 = bit0 // 64, -(-bit1 // 64)
        raw = self._words(word0, word1 - word0).astype(">u8").view(np.uint8)
        return packed_view(raw, bit0 - 64 * word0, k, count)

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        k = power_of_two_exponent(base)
        if k is not None:
            bit0, bit1 = offset * k, (offset + count) * k
            word0, word1 = bit0 // 64, -(-bit1 // 64)
            raw = self._words(word0, word1 - word0).astype(">u8").view(np.uint8)
            return unpack_bits(raw, bit0 - 64 * word0, count, k)
        words = self._words(offset, count)
        # floor(b * w / 2^64) without 128-bit integers: w = hi * 2^32 + lo
        hi, lo = words >> np.uint64(32), words & np.uint64(0xFFFFFFFF)
        b = np.uint64(base)
        return ((hi * b + ((lo * b) >> np.uint64(32))) >> np.uint64(32)).astype(np.uint8)
