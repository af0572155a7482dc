"""World specs: one string names any world, a file or a generator.

* a file path, by suffix: ``.map`` (Moving AI), ``.png``/``.gif``/``.bmp`` (image),
  ``.json``/``.toml`` (planar world file), anything else a text map;
* ``random:WxH[:density=0.29][:seed=0]`` (random obstacles, largest region kept);
* ``maze:WxH[:seed=0][:braid=0][:corridor=1][:wall=1]`` (W x H rooms);
* ``grid:WxH[xD...]`` (an empty n-D box);
* ``discs:...`` and other planar specs, delegated to ``uniplan.planar.load_planar_world``.

Malformed specs raise :class:`~uniplan.errors.SpecError` naming the key.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from uniplan.errors import SpecError

__all__ = [
    "DISCRETE_KINDS",
    "IMAGE_SUFFIXES",
    "PLANAR_KINDS",
    "PLANAR_SUFFIXES",
    "load_world",
    "parse_spec",
]

PLANAR_SUFFIXES = (".json", ".toml")
PLANAR_KINDS = ("discs",)  # generator kinds delegated to uniplan.planar
IMAGE_SUFFIXES = (".png", ".gif", ".bmp")
_KIND = re.compile(r"^([a-z][a-z0-9_-]*):(.*)$")
_SIZE = re.compile(r"^\d+(x\d+)*$")


def _int(spec: str, key: str, value: str) -> int:
    try:
        return int(value)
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


# kind -> (number of size extents (None = any >= 1), {key: (converter, default)})
DISCRETE_KINDS: dict[str, tuple[int | None, dict[str, tuple[Callable, Any]]]] = {
    "random": (2, {"density": (_float, 0.29), "seed": (_int, 0)}),
    "maze": (
        2,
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
    if n_extents is not None and len(size) != n_extents:
        raise SpecError(
            f"world spec {spec!r}: {kind} expects {n_extents} extents (WxH), got {size_text!r}"
        )
    if min(size) < 1:
        raise SpecError(f"world spec {spec!r}: extents must be >= 1, got {size_text!r}")
    params = {key: default for key, (_, default) in keys.items()}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep:
            raise SpecError(f"world spec {spec!r}: expected key=value, got {pair!r}")
        if key not in keys:
            expected = ", ".join(keys) or "no keys"
            raise SpecError(f"world spec {spec!r}: unknown key {key!r} (expected {expected})")
        params[key] = keys[key][0](spec, key, value)
    return kind, size, params


@functools.lru_cache(maxsize=16)
def _generate(spec: str):
    from uniplan.errors import InputError
    from uniplan.worlds import generators

    kind, size, params = parse_spec(spec)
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


def _load_planar(spec: str):
    try:
        from uniplan.planar import load_planar_world
    except ImportError:
        raise SpecError(
            f"world spec {spec!r}: planar worlds are not available "
            "(uniplan.planar.load_planar_world missing)"
        ) from None
    return load_planar_world(spec)


def _load_file(path: Path):
    from uniplan.worlds.grid import GridWorld

    suffix = path.suffix.lower()
    if suffix in PLANAR_SUFFIXES:
        return _load_planar(str(path))
    if suffix == ".map":
        return GridWorld.from_movingai(path)
    if suffix in IMAGE_SUFFIXES:
        return GridWorld.from_png(path)
    return GridWorld.from_text(path)


def load_world(spec: str | Path):
    """A world from a file path or a generator spec.

    Parameters
    ----------
    spec : str or Path
        See the module docstring; e.g. ``"maps/arena.map"``,
        ``"random:100x100:density=0.28:seed=226"``, ``"maze:25x25:seed=3:braid=0.2"``,
        ``"grid:5x5x5"``, ``"discs:n=20:seed=1"``.

    Returns
    -------
    GridWorld or PlanarWorld
        Generated worlds are cached by spec; treat worlds as read-only.
    """
    if isinstance(spec, Path):
        return _load_file(spec)
    if not isinstance(spec, str) or not spec.strip():
        raise SpecError(f"world spec: expected a file path or a spec string, got {spec!r}")
    spec = spec.strip()
    path = Path(spec)
    if path.is_file():
        return _load_file(path)
    if path.is_dir():
        raise SpecError(f"world {spec!r}: is a folder, expected a map file or a spec")
    match = _KIND.match(spec)
    if match and match.group(1) in DISCRETE_KINDS:
        return _generate(spec)
    if path.suffix.lower() in PLANAR_SUFFIXES + IMAGE_SUFFIXES + (".map", ".txt"):
        return _load_file(path)  # raises "no such file" naming it
    if spec in PLANAR_KINDS or (match and match.group(1) in PLANAR_KINDS):
        return _load_planar(spec)
    kinds = ", ".join((*DISCRETE_KINDS, *PLANAR_KINDS))
    if match and "/" not in spec and "\\" not in spec:
        raise SpecError(
            f"world spec {spec!r}: unknown kind {match.group(1)!r} (expected one of {kinds})"
        )
    raise SpecError(
        f"world {spec!r}: no such file, and not a spec (expected a path or a spec "
        f"'<kind>:...' with kind one of {kinds})"
    )
