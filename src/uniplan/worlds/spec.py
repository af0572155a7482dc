"""Discrete generator specs: one string names a generated grid world.

* ``random:WxH[xD][:density=0.29][:seed=0]`` (random obstacles, largest region kept);
* ``maze:WxH[xD][:seed=0][:braid=0][:corridor=1][:wall=1]`` (W x H [x D] rooms; 3-D
  voxel mazes take the seed only);
* ``grid:WxH[xD...]`` (an empty n-D box).

Files and every other kind of world are routed by :func:`uniplan.loading.load_world`.

Malformed specs raise :class:`~uniplan.errors.SpecError` naming the key.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from typing import Any

from uniplan.checks import text_int
from uniplan.errors import SpecError

__all__ = ["DISCRETE_KINDS", "generate", "parse_spec"]

_KIND = re.compile(r"^([a-z][a-z0-9_-]*):(.*)$")
_SIZE = re.compile(r"^\d+(x\d+)*$")


def _int(spec: str, key: str, value: str) -> int:
    try:
        return text_int(value)
    except ValueError:
        raise SpecError(
            f"world spec {spec!r}: key {key!r} expected an integer, got {value!r}"
        ) from None


def _float(spec: str, key: str, value: str) -> float:
    try:
        return float(value)
    except ValueError:
        raise SpecError(
            f"world spec {spec!r}: key {key!r} expected a number, got {value!r}"
        ) from None


# kind -> (numbers of size extents (None = any >= 1), {key: (converter, default)})
DISCRETE_KINDS: dict[str, tuple[tuple[int, ...] | None, dict[str, tuple[Callable, Any]]]] = {
    "random": ((2, 3), {"density": (_float, 0.29), "seed": (_int, 0)}),
    "maze": (
        (2, 3),
        {
            "seed": (_int, 0),
            "braid": (_float, 0.0),
            "corridor": (_int, 1),
            "wall": (_int, 1),
        },
    ),
    "grid": (None, {}),
}


def parse_spec(spec: str) -> tuple[str, tuple[int, ...], dict[str, Any]]:
    """Split a discrete generator spec into (kind, size, parameters), with defaults."""
    match = _KIND.match(spec)
    if not match or match.group(1) not in DISCRETE_KINDS:
        known = ", ".join(DISCRETE_KINDS)
        raise SpecError(f"world spec {spec!r}: expected one of {known} followed by ':WxH'")
    kind, rest = match.groups()
    n_extents, keys = DISCRETE_KINDS[kind]
    size_text, *pairs = rest.split(":")
    if not _SIZE.match(size_text):
        raise SpecError(f"world spec {spec!r}: expected a size like 25x25, got {size_text!r}")
    size = tuple(int(s) for s in size_text.split("x"))
    if n_extents is not None and len(size) not in n_extents:
        raise SpecError(
            f"world spec {spec!r}: {kind} expects 2 extents (WxH) or 3 (WxHxD, voxels), "
            f"got {size_text!r}"
        )
    if min(size) < 1:
        raise SpecError(f"world spec {spec!r}: extents must be >= 1, got {size_text!r}")
    params = {key: default for key, (_, default) in keys.items()}
    seen: set[str] = set()
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep:
            raise SpecError(f"world spec {spec!r}: expected key=value, got {pair!r}")
        if key not in keys:
            expected = ", ".join(keys) or "no keys"
            raise SpecError(f"world spec {spec!r}: unknown key {key!r} (expected {expected})")
        if key in seen:
            raise SpecError(f"world spec {spec!r}: key {key!r} given twice")
        seen.add(key)
        params[key] = keys[key][0](spec, key, value)
    return kind, size, params


@functools.lru_cache(maxsize=16)
def generate(spec: str):
    """The world of a discrete generator spec (``random:``, ``maze:``, ``grid:``), cached."""
    from uniplan.errors import InputError
    from uniplan.worlds import generators

    kind, size, params = parse_spec(spec)
    if kind in ("random", "maze") and len(size) == 3:
        from uniplan.worlds import voxels

        return voxels.from_spec(spec, kind, size, params)
    try:
        if kind == "random":
            return generators.random_world(*size, params["density"], params["seed"], name=spec)
        if kind == "maze":
            return generators.maze(*size, **params, name=spec)
        return generators.empty_grid(*size, name=spec)
    except SpecError:
        raise
    except InputError as exc:
        raise SpecError(f"world spec {spec!r}: {exc}") from None
