"""Digit sources alpha = alpha_1 alpha_2 ...: the common interface and the constants.

Positions follow convention 1 (docs/conventions.md): a constant's sequence in base b
is its base-b expansion written without the point, integer digits first; position 0 is
the first digit of the integer part (pi in base 4: 3 0 2 1 0 0 3 3 3 ...; pi in base 2:
1 1 0 0 1 0 0 1 ...). A constant whose integer part is 0 (ln 2) starts with that
single digit 0.
"""

from __future__ import annotations

import contextlib
import math
import os
import threading
import time
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from uniplan import limits as _limits
from uniplan.checks import check_int, is_int
from uniplan.digits import progress
from uniplan.digits._child import (
    CHILD_MIN_BYTES,
    fraction_bytes_interruptible,
    radix_interruptible,
)
from uniplan.digits.cache import DigitCache, get_cache
from uniplan.digits.constants import CONSTANTS
from uniplan.digits.packed import PackedDigits, pack_digits, packed_view
from uniplan.digits.radix import (
    integer_digits,
    power_of_two_exponent,
    to_string,
    unpack_bits,
)
from uniplan.errors import DigitSourceError

__all__ = [
    "ConstantSource",
    "DigitSource",
    "LockedSource",
    "PrecomputeResult",
    "check_base",
    "check_index",
]

MIN_BASE, MAX_BASE = 2, 36
# cache sizes: at least 2^17 bytes (2^20 bits) per file, at most 2^30 bytes
# (8.6e9 bits of a constant, about 4.3e9 base-4 digits): beyond that the computation
# would need tens of GiB of memory.
MIN_CACHE_BYTES, MAX_CACHE_BYTES = 1 << 17, 1 << 30
#: Computations of at least this many bytes (a few tenths of a second) are announced
#: (:mod:`uniplan.digits.progress`); smaller ones take too little time to mention.
ANNOUNCE_BYTES = CHILD_MIN_BYTES
_EXTRA_BITS = 64  # radix conversion: bits beyond m * log2(b), so all m digits settle


#: Largest digit position (offsets, counts): the engines hold positions as int64.
MAX_POSITION = _limits.MAX_POSITION


def check_base(base: object) -> int:
    """Validate a base (an int in 2..36)."""
    return check_int(base, "base", low=MIN_BASE, high=MAX_BASE, error=DigitSourceError)


def check_index(value: object, what: str) -> int:
    """Validate an offset or count (a non-negative int)."""
    if not is_int(value):
        raise DigitSourceError(f"{what}: expected a non-negative integer, got {value!r}")
    value = int(value)
    if value < 0:
        raise DigitSourceError(f"{what}: expected a non-negative integer, got {value}")
    if value > MAX_POSITION:
        raise DigitSourceError(
            f"{what}: expected at most {MAX_POSITION:,} (2^63 - 1, digit positions are "
            f"64-bit), got {value:,}"
        )
    return value


@dataclass(frozen=True)
class PrecomputeResult:
    """What ``precompute`` did: digits now available, time taken, cache files."""

    source: str
    base: int
    digits: int
    seconds: float
    cached: bool
    files: tuple[tuple[str, int], ...] = ()

    @property
    def bytes(self) -> int:
        """Total size of the cache files backing the source."""
        return sum(size for _, size in self.files)

    def summary(self) -> str:
        """One human-readable line."""
        if not self.cached:
            return f"{self.source}: digits are computed directly, nothing to cache"
        return (
            f"{self.source}: {self.digits:,} base-{self.base} digits ready in "
            f"{self.seconds:.2f} s; cache {self.bytes:,} bytes in {len(self.files)} file(s)"
        )

    def to_json(self) -> dict:
        """Plain-dict form for ``--json``."""
        return {
            "source": self.source,
            "base": self.base,
            "digits": self.digits,
            "seconds": self.seconds,
            "cached": self.cached,
            "bytes": self.bytes,
            "files": [{"path": p, "bytes": b} for p, b in self.files],
        }


class DigitSource(ABC):
    """An infinite digit sequence alpha, readable in any base 2..36 at any offset.

    Subclasses implement :meth:`_digits`; :meth:`digits` validates its arguments.
    """

    name: str

    @property
    def native_packed(self) -> bool:
        """True when :meth:`packed` returns the source's own bits (it overrides the
        default, which packs :meth:`digits`)."""
        return type(self)._packed is not DigitSource._packed

    def digits(self, offset: int, count: int, base: int = 4) -> np.ndarray:
        """Digits at positions offset, ..., offset + count - 1 in ``base``.

        Parameters
        ----------
        offset : int
            Position of the first digit (0 = first digit of the integer part).
        count : int
            Number of digits.
        base : int
            Base b in 2..36.

        Returns
        -------
        numpy.ndarray
            uint8 array of length ``count`` with values in 0..b-1 (a fresh array).
        """
        offset = check_index(offset, "offset")
        count = check_index(count, "count")
        base = check_base(base)
        if offset + count - 1 > MAX_POSITION:
            raise DigitSourceError(
                f"offset + count: the last position {offset + count - 1:,} is beyond "
                f"{MAX_POSITION:,} (2^63 - 1)"
            )
        if count == 0:
            return np.empty(0, dtype=np.uint8)
        return self._digits(offset, count, base)

    def packed(self, offset: int, count: int, base: int = 4) -> PackedDigits:
        """The same digits in a base b = 2^k as packed bits, without unpacking them.

        Parameters
        ----------
        offset, count : int
            As for :meth:`digits`.
        base : int
            A power of two: 2, 4, 8, 16 or 32.

        Returns
        -------
        PackedDigits
            ``data`` (read-only uint8), ``bit_offset``, ``bits_per_digit`` = k and
            ``count``: digit i is bits [bit_offset + i k, bit_offset + (i + 1) k) of
            ``data``, most significant first, and ``.unpack()`` equals
            ``digits(offset, count, base)``. Constants and ``random`` return views of
            their binary expansion (no copy); other sources pack their digits.
        """
        offset = check_index(offset, "offset")
        count = check_index(count, "count")
        k = power_of_two_exponent(check_base(base))
        if k is None:
            raise DigitSourceError(f"base: expected a power of two for packed digits, got {base}")
        if count == 0:
            return packed_view(np.empty(0, dtype=np.uint8), 0, k, 0)
        return self._packed(offset, count, k)

    def _packed(self, offset: int, count: int, k: int) -> PackedDigits:
        """Validated arguments, count >= 1 (default: pack :meth:`_digits`)."""
        return pack_digits(self._digits(offset, count, 1 << k), k)

    def digit_string(self, offset: int, count: int, base: int = 4) -> str:
        """The same digits written as one string of characters 0-9, A-Z."""
        return to_string(self.digits(offset, count, base))

    def precompute(self, count: int, base: int = 4) -> PrecomputeResult:
        """Make positions 0..count-1 cheap to read (a no-op for computed sources)."""
        check_index(count, "count")
        return PrecomputeResult(self.name, check_base(base), count, 0.0, cached=False)

    @abstractmethod
    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        """Validated arguments, count >= 1."""

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name}>"


class ConstantSource(DigitSource):
    """Digits of pi, e, sqrt 2, ln 2 or the golden ratio, exact and cached on disk.

    Parameters
    ----------
    name : str
        One of ``"pi"``, ``"e"``, ``"sqrt2"``, ``"ln2"``, ``"golden"``.
    cache_dir : path-like, optional
        Cache folder (default ``$UNIPLAN_CACHE_DIR`` or the user cache directory).
    cache : DigitCache, optional
        A cache object to use instead (tests).
    """

    def __init__(
        self,
        name: str,
        cache_dir: str | os.PathLike[str] | None = None,
        cache: DigitCache | None = None,
    ) -> None:
        if name not in CONSTANTS:
            raise DigitSourceError(f"unknown constant {name!r}")
        self.name = name
        self.constant = CONSTANTS[name]
        self.cache = cache if cache is not None else get_cache(cache_dir)

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        head = integer_digits(self.constant.integer_part, base)
        if offset >= len(head):  # the usual case: fractional digits only, no extra copy
            return self._fraction_digits(offset - len(head), offset + count - len(head), base)
        out = np.empty(count, dtype=np.uint8)
        n_head = max(0, min(len(head), offset + count) - offset)
        out[:n_head] = head[offset : offset + n_head]
        first = max(offset - len(head), 0)  # index of the first fractional digit
        stop = offset + count - len(head)
        if stop > first:
            out[n_head:] = self._fraction_digits(first, stop, base)
        return out

    def _packed(self, offset: int, count: int, k: int) -> PackedDigits:
        # the sequence in base 2^k is the integer part in h k-bit digits, then the
        # fraction's bits: past the head, a view of the bits file
        head = len(integer_digits(self.constant.integer_part, 1 << k))
        if offset >= head:
            first, stop = offset - head, offset + count - head
            byte0, byte1 = first * k // 8, -(-stop * k // 8)
            self._check_size(byte1, f"{stop:,} base-{1 << k} fractional digits")
            return packed_view(self._read_bits(byte0, byte1), first * k - 8 * byte0, k, count)
        # the head's bits right-aligned in whole bytes, the fraction's bytes after them
        n_head = -(-head * k // 8)
        parts = [np.frombuffer(self.constant.integer_part.to_bytes(n_head, "big"), np.uint8)]
        stop = offset + count - head
        if stop > 0:
            self._check_size(-(-stop * k // 8), f"{stop:,} base-{1 << k} fractional digits")
            parts.append(np.asarray(self._read_bits(0, -(-stop * k // 8))))
        return packed_view(np.concatenate(parts), 8 * n_head - head * k + offset * k, k, count)

    def _fraction_digits(self, first: int, stop: int, base: int, grow: bool = True):
        k = power_of_two_exponent(base)
        if k is not None:
            byte0, byte1 = first * k // 8, -(-stop * k // 8)
            self._check_size(byte1, f"{stop:,} base-{base} fractional digits")
            buf = self._read_bits(byte0, byte1, grow)
            return unpack_bits(buf, first * k - 8 * byte0, stop - first, k)
        needed = max(self._bits_bytes(stop, base), stop)  # bits file, digits file
        self._check_size(needed, f"{stop:,} base-{base} fractional digits")
        limits = (MIN_CACHE_BYTES * 2, MAX_CACHE_BYTES)
        builder = self._radix_builder(base)
        return np.array(self.cache.read(self.name, base, first, stop, builder, limits, grow))

    def _read_bits(self, byte0: int, byte1: int, grow: bool = True) -> np.ndarray:
        limits = (MIN_CACHE_BYTES, MAX_CACHE_BYTES)
        return self.cache.read(self.name, 2, byte0, byte1, self._bits_builder, limits, grow)

    def _bits_builder(self, nbytes: int) -> np.ndarray:
        step = progress.task(f"computing {self.name} to {8 * nbytes:,} bits")
        with step if nbytes >= ANNOUNCE_BYTES else contextlib.nullcontext():
            return np.frombuffer(fraction_bytes_interruptible(self.name, nbytes), dtype=np.uint8)

    @staticmethod
    def _bits_bytes(ndigits: int, base: int) -> int:
        return -(-(math.ceil(ndigits * math.log2(base)) + _EXTRA_BITS) // 8)

    def _radix_builder(self, base: int):
        def build(ndigits: int) -> np.ndarray:
            nbytes = self._bits_bytes(ndigits, base)
            while True:
                bits = self._read_bits(0, nbytes, grow=False)
                step = progress.task(f"converting {self.name} to base {base}: {ndigits:,} digits")
                with step if ndigits >= ANNOUNCE_BYTES else contextlib.nullcontext():
                    digits = radix_interruptible(bits.tobytes(), 8 * nbytes, base, ndigits)
                if digits is not None:
                    return digits
                nbytes += 32  # a run of b-ary carries not settled: use more bits

        return build

    def _check_size(self, nbytes: int, what: str) -> None:
        if nbytes > MAX_CACHE_BYTES:
            raise DigitSourceError(
                f"{self.name}: {what} need {nbytes:,} cache bytes, more than the limit "
                f"{MAX_CACHE_BYTES:,}"
            )

    def precompute(self, count: int, base: int = 4) -> PrecomputeResult:
        """Fill the cache so positions 0..count-1 in ``base`` read without computing."""
        count, base = check_index(count, "count"), check_base(base)
        started = time.perf_counter()
        stop = count - len(integer_digits(self.constant.integer_part, base))
        if stop > 0:
            self._fraction_digits(stop - 1, stop, base, grow=False)
        seconds = time.perf_counter() - started
        files = [self.cache.path_for(self.name, 2)]
        if power_of_two_exponent(base) is None:
            files.append(self.cache.path_for(self.name, base))
        found = tuple((str(p), p.stat().st_size) for p in files if p.exists())
        return PrecomputeResult(self.name, base, count, seconds, cached=True, files=found)


class LockedSource:
    """Any digit source, its reads serialised by a lock: sources are not promised to be
    thread-safe, and trials on a pool of threads share one (the continuous runner's)."""

    def __init__(self, source) -> None:
        self._source = source
        self._lock = threading.Lock()
        self.name = getattr(source, "name", str(source))

    def digits(self, offset: int, count: int, base: int = 4):
        """``source.digits(offset, count, base)``, one read at a time."""
        with self._lock:
            return self._source.digits(offset, count, base=base)
