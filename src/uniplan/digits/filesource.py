"""A user's digit sequence read from a text file (``file:PATH``).

The file holds digits 0-9 and letters A-Z/a-z (values 10-35) of one base. Whitespace
(spaces, tabs, line breaks) is ignored, and so is a single radix point, so
``3.14159...`` reads as 3 1 4 1 5 9 ... (integer digits first, as for the constants).
Any other character is an error naming the file, line and column.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from uniplan.digits.sources import DigitSource, check_base
from uniplan.errors import DigitSourceError

__all__ = ["FileSource"]

_SKIP, _POINT, _BAD = 254, 253, 255
_CODE = np.full(256, _BAD, dtype=np.uint8)
_CODE[ord("0") : ord("9") + 1] = np.arange(10)
_CODE[ord("A") : ord("Z") + 1] = np.arange(10, 36)
_CODE[ord("a") : ord("z") + 1] = np.arange(10, 36)
_CODE[[ord(" "), ord("\t"), ord("\r"), ord("\n"), ord("\f"), ord("\v")]] = _SKIP
_CODE[ord(".")] = _POINT
_BOM = b"\xef\xbb\xbf"


class FileSource(DigitSource):
    """Digits read from a text file, positions counted from the file's first digit.

    Parameters
    ----------
    path : path-like
        The text file.
    base : int, optional
        The file's base. If given, every digit must be < ``base`` and reads in other
        bases are refused. If omitted, the file reads in any base larger than its
        largest digit (a larger digit is reported with its line and column).
    """

    def __init__(self, path: str | os.PathLike[str], base: int | None = None) -> None:
        self.path = Path(path)
        self.name = f"file:{path}"
        self.base = None if base is None else check_base(base)
        try:
            self._raw = self.path.read_bytes()
        except FileNotFoundError:
            raise DigitSourceError(f"{self.path}: no such digit file") from None
        except OSError as exc:
            raise DigitSourceError(f"{self.path}: cannot read digit file: {exc}") from None
        self._start = len(_BOM) if self._raw.startswith(_BOM) else 0
        self._values = self._parse()
        if self.base is not None:
            self._check_digits_below(self.base)

    def __len__(self) -> int:
        return int(self._values.size)

    def _where(self, index: int) -> str:
        """'PATH, line L, column C' of byte ``index`` of the file (1-based)."""
        line = self._raw.count(b"\n", 0, index) + 1
        column = index - (self._raw.rfind(b"\n", 0, index) + 1) + 1
        return f"{self.path}, line {line}, column {column}"

    def _parse(self) -> np.ndarray:
        codes = _CODE[np.frombuffer(self._raw, dtype=np.uint8)[self._start :]]
        bad = np.flatnonzero(codes == _BAD)
        if bad.size:
            index = self._start + int(bad[0])
            char = self._raw[index : index + 1]
            shown = repr(chr(char[0])) if char[0] < 128 else f"byte 0x{char[0]:02x}"
            raise DigitSourceError(f"{self._where(index)}: expected a digit 0-9/A-Z, got {shown}")
        points = np.flatnonzero(codes == _POINT)
        if points.size > 1:
            index = self._start + int(points[1])
            raise DigitSourceError(f"{self._where(index)}: a second radix point '.'")
        values = codes[codes < _POINT]
        if values.size == 0:
            raise DigitSourceError(f"{self.path}: the file holds no digits")
        return values

    def _check_digits_below(self, base: int) -> None:
        too_big = np.flatnonzero(self._values >= base)
        if not too_big.size:
            return
        digit_index = int(too_big[0])
        byte_index = int(
            np.flatnonzero(_CODE[np.frombuffer(self._raw, np.uint8)] < _POINT)[digit_index]
        )
        value = int(self._values[digit_index])
        raise DigitSourceError(
            f"{self._where(byte_index)}: digit {value} is not a base-{base} digit "
            f"(expected 0..{base - 1})"
        )

    def _digits(self, offset: int, count: int, base: int) -> np.ndarray:
        if self.base is not None and base != self.base:
            raise DigitSourceError(
                f"{self.name} holds base-{self.base} digits, cannot read them in base {base}"
            )
        if offset + count > self._values.size:
            raise DigitSourceError(
                f"{self.name} holds {self._values.size:,} digits; positions {offset:,}.."
                f"{offset + count - 1:,} asked"
            )
        chunk = self._values[offset : offset + count]
        if self.base is None and chunk.max() >= base:
            self._check_digits_below(base)
        return chunk.copy()
