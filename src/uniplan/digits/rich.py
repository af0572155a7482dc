"""Rich but not normal digit sequences (issue 15.2; proofs in docs/sequences.md).

Every source here contains every finite word (it is *rich*, so the paper's Theorem 1
makes it a universal plan) but its digit frequencies are not all b^-k (it is not
normal). All are defined in every base b = 2..36 and read at any offset by index
arithmetic, without generating the prefix:

* ``padded:r=R`` (R >= 0, default 1): Champernowne with R L zeros after each L-digit
  numeral: 0 0^R, 1 0^R, ..., b-1 0^R, 10 0^(2R), ... The frequency of 0 tends to
  (R + 1/b) / (R + 1). ``padded:r=0`` is Champernowne itself.
* ``listing:r=R`` (R >= 1, default 1): for n = 1, 2, ...: the b^n words of length n in
  lexicographic order, then a run of R n b^n zeros. The frequency of 0 oscillates
  between about (R + 1) / (R + b) and (R + 1/b) / (R + 1): it has no limit.
* ``sparse``: the numeral of n followed by n zeros, n = 0, 1, 2, ...: 0, 1 0, 2 00,
  3 000, ... The frequency of 0 tends to 1.
* ``biased:p=P:seed=N`` (0 < P < 1, default 1/2; seed default 0): i.i.d. digits with
  P(0) = P and the other digits equally likely, from PCG64. Rich with probability 1 as
  a random sequence, not normal with probability 1 when P != 1/b; one seeded stream is
  a finite-state sequence (see docs/sequences.md for what that means for richness).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from uniplan.checks import check_int, check_seed, int_param
from uniplan.digits.sources import DigitSource
from uniplan.digits.synthetic import champernowne_block
from uniplan.errors import DigitSourceError

__all__ = [
    "RICH_SOURCES",
    "BiasedSource",
    "ListingSource",
    "PaddedChampernowneSource",
    "SparseSource",
    "rich_source",
    "sparse_numeral_start",
]

#: The names of the rich, not normal sources (with their parameter forms).
RICH_SOURCES: tuple[str, ...] = ("padded[:r=R]", "listing[:r=R]", "sparse", "biased[:p=P][:seed=N]")
_INT64_MAX = (1 << 63) - 1
MAX_R = 10**6


def _numerals(numbers: np.ndarray, length: int, base: int) -> np.ndarray:
    """Rows of the base-b numerals of ``numbers`` (int64), each with ``length`` digits."""
    table = np.empty((numbers.size, length), dtype=np.uint8)
    rest = numbers.copy()
    for column in range(length - 1, -1, -1):
        rest, table[:, column] = np.divmod(rest, base)
    return table


def _strided_block(lo: int, hi: int, first: int, length: int, stride: int, base: int):
    """Digits lo..hi-1 of a block whose i-th record is the ``length``-digit numeral of
    first + i followed by stride - length zeros."""
    n0, n1 = lo // stride, (hi - 1) // stride + 1
    if first + n1 > _INT64_MAX:
        raise DigitSourceError(f"offset {lo:,} in a block of {length}-digit numerals too large")
    rows = np.zeros((n1 - n0, stride), dtype=np.uint8)
    rows[:, :length] = _numerals(np.arange(first + n0, first + n1, dtype=np.int64), length, base)
    skip = lo - n0 * stride
    return rows.reshape(-1)[skip : skip + hi - lo]


class PaddedChampernowneSource(DigitSource):
    """Champernowne's word with R L zeros written after every L-digit numeral.

    Base 4, R = 1: 0 0 1 0 2 0 3 0 1 0 0 0 1 1 0 0 ... (position 0 is the digit of 0).

    Parameters
    ----------
    r : int
        Zeros per numeral digit, 0..10^6 (0 gives Champernowne's word).
    """

    def __init__(self, r: int = 1) -> None:
        self.r = check_int(r, "padded: r", low=0, high=MAX_R, error=DigitSourceError)
        self.name = f"padded:r={self.r}"

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        out = np.empty(count, dtype=np.uint8)
        scale = self.r + 1
        position, stop, filled = offset, offset + count, 0
        while position < stop:
            # the padded word is Champernowne's with every block stretched by R + 1
            length, start, first = champernowne_block(position // scale, base)
            start *= scale
            size = (base if length == 1 else (base - 1) * first) * length * scale
            end = min(stop, start + size)
            out[filled : filled + end - position] = _strided_block(
                position - start, end - start, first, length, length * scale, base
            )
            filled += end - position
            position = end
        return out


class ListingSource(DigitSource):
    """All words of length n in lexicographic order, then R n b^n zeros, n = 1, 2, ...

    Base 2, R = 1: 0 1 00, 00 01 10 11 00000000, 000 001 ... (spaces for reading only).

    Parameters
    ----------
    r : int
        Length of the zero run after level n, in units of the level's n b^n digits:
        1..10^6.
    """

    def __init__(self, r: int = 1) -> None:
        self.r = check_int(r, "listing: r", low=1, high=MAX_R, error=DigitSourceError)
        self.name = f"listing:r={self.r}"

    def _level(self, position: int, base: int) -> tuple[int, int]:
        """(n, start) of the level holding ``position``: O(log position) steps."""
        n, start = 1, 0
        while position >= start + (self.r + 1) * n * base**n:
            start += (self.r + 1) * n * base**n
            n += 1
        return n, start

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        out = np.zeros(count, dtype=np.uint8)
        position, stop = offset, offset + count
        while position < stop:
            n, start = self._level(position, base)
            words_end = start + n * base**n
            level_end = start + (self.r + 1) * n * base**n
            if position < words_end:
                end = min(stop, words_end)
                out[position - offset : end - offset] = _strided_block(
                    position - start, end - start, 0, n, n, base
                )
            position = min(stop, level_end)  # the zero run is already in `out`
        return out


def sparse_numeral_start(n: int, base: int) -> int:
    """Position of the numeral of n in the sparse word: sum over m < n of len(m) + m."""
    position, low, width = 0, 0, 1
    while n >= base**width:
        position += (base**width - low) * width
        low, width = base**width, width + 1
    return position + (n - low) * width + n * (n - 1) // 2


class SparseSource(DigitSource):
    """The numeral of n followed by n zeros, for n = 0, 1, 2, ...

    Base 10: 0 1 0 2 0 0 3 0 0 0 4 0 0 0 0 ... A read costs O(log offset) to find the
    first numeral (binary search) and one step per numeral it touches (at most about
    sqrt(2 count) of them).
    """

    name = "sparse"

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        out = np.zeros(count, dtype=np.uint8)
        low, high = 0, 2 * math.isqrt(offset) + 2  # the numeral of high starts past offset
        while high - low > 1:  # largest n with start(n) <= offset
            mid = (low + high) // 2
            if sparse_numeral_start(mid, base) <= offset:
                low = mid
            else:
                high = mid
        n, stop = low, offset + count
        position = sparse_numeral_start(n, base)
        while position < stop:
            numeral = _int_digits(n, base)
            lo, hi = max(position, offset), min(position + len(numeral), stop)
            if lo < hi:
                out[lo - offset : hi - offset] = numeral[lo - position : hi - position]
            position += len(numeral) + n
            n += 1
        return out


def _int_digits(n: int, base: int) -> list[int]:
    out = []
    while True:
        n, d = divmod(n, base)
        out.append(d)
        if n == 0:
            return out[::-1]


class BiasedSource(DigitSource):
    """I.i.d. digits with P(0) = p and the other b - 1 digits equally likely.

    With w_0, w_1, ... the 64-bit outputs of numpy's ``PCG64(seed)``, hi = w_i >> 32,
    lo = w_i mod 2^32 and T = floor(p 2^32): digit i is 0 when hi < T, else
    1 + floor((b - 1) lo / 2^32). So P(0) = T / 2^32 exactly (for the ideal generator),
    and digits 1..b-1 share the rest up to a bias below b / 2^32.

    Parameters
    ----------
    p : str or Fraction
        Probability of the digit 0, strictly between 0 and 1 (exact decimal or fraction
        text such as ``"0.4"`` or ``"2/5"``).
    seed : int
        Non-negative PCG64 seed.
    """

    def __init__(self, p: str | Fraction = "0.5", seed: int = 0) -> None:
        text = str(p)
        bad = f"biased: p: expected a number in (0, 1), got {text!r}"
        try:
            value = Fraction(text)
        except (ValueError, ZeroDivisionError):
            raise DigitSourceError(bad) from None
        if not 0 < value < 1:
            raise DigitSourceError(bad)
        self.p, self.threshold = value, math.floor(value * (1 << 32))
        if self.threshold == 0:
            raise DigitSourceError(f"biased: p: {text} is below 2^-32, the resolution of p")
        self.seed = check_seed(seed, "biased: seed", error=DigitSourceError)
        self.name = f"biased:p={text}:seed={self.seed}"

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        generator = np.random.PCG64(self.seed)
        generator.advance(offset)
        words = generator.random_raw(count)
        hi, lo = words >> np.uint64(32), words & np.uint64(0xFFFFFFFF)
        rest = np.uint64(1) + ((lo * np.uint64(base - 1)) >> np.uint64(32))
        return np.where(hi < np.uint64(self.threshold), np.uint64(0), rest).astype(np.uint8)


def _int_text(text: str, name: str) -> int:
    return int_param(text, name, error=DigitSourceError)  # the class checks the range


def _text(text: str, name: str) -> str:
    return text


_KINDS = {  # kind -> (class, {parameter: reader of its text in a source name})
    "padded": (PaddedChampernowneSource, {"r": _int_text}),
    "listing": (ListingSource, {"r": _int_text}),
    "sparse": (SparseSource, {}),
    "biased": (BiasedSource, {"p": _text, "seed": _int_text}),
}


def is_rich_name(key: str) -> bool:
    """True when ``key`` (lower case) names one of this module's sources."""
    return key.split(":", 1)[0] in _KINDS


def rich_source(name: str) -> DigitSource:
    """The source called ``name``: ``padded:r=2``, ``listing``, ``biased:p=0.4:seed=7``, ...

    Raises
    ------
    DigitSourceError
        Unknown parameter, a parameter given twice, or a malformed value (one line).
    """
    kind, *parts = name.strip().lower().split(":")
    cls, allowed = _KINDS[kind]
    params: dict[str, object] = {}
    for part in parts:
        key, eq, value = part.partition("=")
        if not eq or not value:
            raise DigitSourceError(f"digit source {name!r}: expected KEY=VALUE, got {part!r}")
        if key not in allowed:
            takes = ", ".join(allowed) if allowed else "no parameters"
            raise DigitSourceError(f"digit source {name!r}: unknown parameter {key!r} ({takes})")
        if key in params:
            raise DigitSourceError(f"digit source {name!r}: parameter {key!r} given twice")
        params[key] = allowed[key](value, f"{kind}: {key}")
    return cls(**params)
