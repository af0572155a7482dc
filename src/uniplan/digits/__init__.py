"""Digit sequences alpha = alpha_1 alpha_2 ... of normal (or believed-normal) numbers.

>>> from uniplan.digits import get_source
>>> get_source("pi").digit_string(0, 17, base=4)
'30210033312222020'

Sources: ``pi``, ``e``, ``sqrt2``, ``ln2``, ``golden`` (exact, cached on disk),
``champernowne``, ``random`` (seeded PCG64; ``random:seed=7``), ``file:PATH`` and the
rich but not normal ``padded:r=R``, ``listing:r=R``, ``sparse``, ``biased:p=P:seed=N``
(:mod:`uniplan.digits.rich`).
``src.digits(offset, count, base=4)`` returns a uint8 array; positions follow convention 1
of docs/conventions.md (integer digits first, position 0 is the first of them).
``src.packed(offset, count, base=4)`` gives the same digits of a base 2^k as
:class:`PackedDigits` (k-bit groups of bytes, most significant first; a view of the
cache for the constants, without unpacking).
"""

from __future__ import annotations

import os
from typing import Any

from uniplan.checks import text_int
from uniplan.digits.cache import DigitCache, default_cache_dir, get_cache
from uniplan.digits.constants import CONSTANTS
from uniplan.digits.filesource import FileSource
from uniplan.digits.packed import PackedDigits
from uniplan.digits.radix import DIGIT_CHARS, digits_from_string, to_string
from uniplan.digits.rich import is_rich_name, rich_source
from uniplan.digits.sources import ConstantSource, DigitSource, LockedSource, PrecomputeResult
from uniplan.digits.synthetic import ChampernowneSource, RandomSource
from uniplan.errors import DigitSourceError

__all__ = [
    "DIGIT_CHARS",
    "SOURCE_NAMES",
    "ChampernowneSource",
    "ConstantSource",
    "DigitCache",
    "DigitSource",
    "FileSource",
    "LockedSource",
    "PackedDigits",
    "PrecomputeResult",
    "RandomSource",
    "default_cache_dir",
    "digits_from_string",
    "get_cache",
    "get_source",
    "to_string",
]

SOURCE_NAMES: tuple[str, ...] = ("pi", "e", "sqrt2", "ln2", "golden", "champernowne", "random")
_ALIASES = {"phi": "golden"}
_EXPECTED = (
    "expected pi, e, sqrt2, ln2, golden, champernowne, random[:seed=N], padded[:r=R], "
    "listing[:r=R], sparse, biased[:p=P][:seed=N] or file:PATH"
)


def get_source(name: str, **kw: Any) -> DigitSource:
    """The digit source called ``name``.

    Parameters
    ----------
    name : str
        ``"pi"``, ``"e"``, ``"sqrt2"``, ``"ln2"``, ``"golden"`` (alias ``"phi"``),
        ``"champernowne"``, ``"random"`` or ``"random:seed=N"``, or ``"file:PATH"``.
        Canonical names (``src.name``) are accepted back.

    Other Parameters
    ----------------
    seed : int, optional
        Seed of ``random`` (default 0).
    base : int, optional
        Base of the digits in a ``file:`` source (default: any base above its largest
        digit).
    cache_dir : path-like, optional
        Cache folder for the constants (default ``$UNIPLAN_CACHE_DIR`` or the user
        cache directory).

    Raises
    ------
    DigitSourceError
        Unknown name or keyword, or a malformed digit file.
    """
    if not isinstance(name, str):
        raise DigitSourceError(f"digit source: expected a name, got {name!r}")
    cache_dir: str | os.PathLike[str] | None = kw.pop("cache_dir", None)
    if name.startswith("file:"):
        _refuse_extra(name, kw, allowed=("base",))
        return FileSource(name[len("file:") :], base=kw.get("base"))
    key = _ALIASES.get(name.strip().lower(), name.strip().lower())
    if key == "random" or key.startswith("random:"):
        _refuse_extra(name, kw, allowed=("seed",))
        return RandomSource(_random_seed(name, key, kw.get("seed")))
    _refuse_extra(name, kw, allowed=())
    if is_rich_name(key):  # rich but not normal sequences: uniplan.digits.rich
        return rich_source(key)
    if key in CONSTANTS:
        return ConstantSource(key, cache_dir=cache_dir)
    if key == "champernowne":
        return ChampernowneSource()
    raise DigitSourceError(f"unknown digit source {name!r}: {_EXPECTED}")


def _refuse_extra(name: str, kw: dict, allowed: tuple[str, ...]) -> None:
    extra = sorted(set(kw) - set(allowed))
    if extra:
        raise DigitSourceError(f"digit source {name!r} takes no option {extra[0]!r}")


def _random_seed(name: str, key: str, seed: Any) -> int:
    if key == "random":
        return 0 if seed is None else seed
    text = key[len("random:") :]
    try:
        if not text.startswith("seed="):
            raise ValueError(text)
        parsed = text_int(text[5:])
    except ValueError:
        raise DigitSourceError(f"digit source {name!r}: expected random:seed=N") from None
    if seed is not None and seed != parsed:
        raise DigitSourceError(f"digit source {name!r} contradicts seed={seed!r}")
    return parsed
