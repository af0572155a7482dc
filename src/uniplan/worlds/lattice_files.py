"""Lattice world files, lattice specs and the keyed JSON/TOML reader they share.

Lattice world file (TOML or JSON; docs/lattice.md)::

    map = "maps/arena.map"          # any map uniplan loads, relative to this file
    primitives = "unicycle-reverse" # a built-in set name or a .mprim path (relative)
    start = [3, 4, 0]               # x, y, heading
    goal = [20, 7]                  # x, y (any heading) or x, y, heading
    headings = 16                   # built-in sets only (default 16)
    radius = 2.0                    # built-in sets only: smallest arc radius, cells
    footprint = [2.0, 1.0]          # optional rectangle length, width in cells
    resolution = 0.05               # optional: must equal the .mprim resolution_m

Spec form: ``lattice:map=PATH:primitives=NAME_OR_PATH[:headings=16][:radius=R]
[:start=x,y,h][:goal=x,y[,h]][:footprint=LxW]``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from uniplan.checks import is_int, is_real, path_exists, path_is_file, text_int
from uniplan.errors import MapFormatError, SpecError

__all__ = ["LATTICE_KEYS", "load_lattice_file", "load_lattice_spec", "read_keyed_file"]

LATTICE_KEYS = (
    "map", "primitives", "start", "goal", "headings", "radius", "footprint", "resolution",
)  # fmt: skip
_RES_TOL = 1e-6


def read_keyed_file(path: str | Path) -> dict[str, Any]:
    """The top-level table of a ``.json``/``.toml`` file (:func:`uniplan.loading.read_document`)."""
    from uniplan.checks import path_os_error
    from uniplan.loading import read_document

    path = Path(path)
    if not path_is_file(path):
        why = path_os_error(path)
        raise MapFormatError(f"{path}: {why}" if why else f"{path}: no such file")
    return read_document(path)


def _ints(where: str, key: str, value: Any, sizes: tuple[int, ...]) -> tuple[int, ...]:
    ok = isinstance(value, list | tuple) and len(value) in sizes
    if ok:
        ok = all(is_int(v) for v in value)
    if not ok:
        want = " or ".join(str(s) for s in sizes)
        raise MapFormatError(f"{where}: key {key!r} expected {want} integers, got {value!r}")
    return tuple(int(v) for v in value)


def _number(where: str, key: str, value: Any, *, integer: bool = False) -> float | int:
    good = is_int(value) if integer else is_real(value)
    if not good or not math.isfinite(value) or value <= 0:
        noun = "a positive integer" if integer else "a positive number"
        raise MapFormatError(f"{where}: key {key!r} expected {noun}, got {value!r}")
    return value


def _primitives(where: str, text: str, base: Path, headings: int, radius: float | None):
    from uniplan.errors import InputError
    from uniplan.worlds.mprim import read_mprim
    from uniplan.worlds.primitives import BUILTIN_SETS, builtin_set

    if text in BUILTIN_SETS:
        params = {} if radius is None else {"radius": float(radius)}
        try:
            return builtin_set(text, headings, **params)
        except InputError as exc:
            raise MapFormatError(f"{where}: {exc}") from None
    path = Path(text)
    path = path if path.is_absolute() else base / path
    if path.suffix.lower() != ".mprim" and not path_is_file(path):
        raise MapFormatError(
            f"{where}: key 'primitives' expected a .mprim file or one of "
            f"{', '.join(BUILTIN_SETS)}, got {text!r}"
        )
    return read_mprim(path)


def build_lattice(where: str, data: dict[str, Any], base: Path, name: str):
    """A LatticeWorld from a key table (file or spec); ``where`` prefixes every error."""
    from uniplan.errors import InputError
    from uniplan.loading import load_world
    from uniplan.worlds.lattice import LatticeWorld

    unknown = [k for k in data if k not in LATTICE_KEYS]
    if unknown:
        raise MapFormatError(
            f"{where}: unknown key {unknown[0]!r} (expected {', '.join(LATTICE_KEYS)})"
        )
    for key in ("map", "primitives"):
        if not isinstance(data.get(key), str) or not data[key].strip():
            raise MapFormatError(f"{where}: key {key!r} expected a path or name string")
    headings = int(_number(where, "headings", data.get("headings", 16), integer=True))
    radius = data.get("radius")
    if radius is not None:
        radius = _number(where, "radius", radius)
    prims = _primitives(where, data["primitives"].strip(), base, headings, radius)
    if "resolution" in data:
        res = _number(where, "resolution", data["resolution"])
        if abs(res - prims.resolution) > _RES_TOL * max(1.0, res):
            raise MapFormatError(
                f"{where}: map resolution {res:g} m does not match the primitives' "
                f"resolution_m {prims.resolution:g}"
            )
    map_path = Path(data["map"].strip())
    map_spec: str | Path = map_path if map_path.is_absolute() else base / map_path
    if not path_exists(map_spec) and ":" in data["map"]:
        map_spec = data["map"].strip()  # a generator spec such as maze:25x25:seed=1
    try:
        grid = load_world(map_spec if isinstance(map_spec, str) else Path(map_spec))
    except InputError as exc:
        raise MapFormatError(f"{where}: key 'map': {exc}") from None
    if getattr(grid, "ndim", None) != 2 or not hasattr(grid, "free"):
        raise MapFormatError(f"{where}: key 'map' expected a 2-D grid map, got {grid.name!r}")
    start = _ints(where, "start", data["start"], (3,)) if "start" in data else None
    goal = _ints(where, "goal", data["goal"], (2, 3)) if "goal" in data else None
    footprint = data.get("footprint")
    try:
        return LatticeWorld(grid, prims, footprint=footprint, start=start, goal=goal, name=name)
    except MapFormatError:
        raise
    except InputError as exc:
        raise MapFormatError(f"{where}: {exc}") from None


def load_lattice_file(path: str | Path):
    """A :class:`~uniplan.worlds.lattice.LatticeWorld` from a TOML/JSON lattice file."""
    path = Path(path)
    return build_lattice(str(path), read_keyed_file(path), path.parent, path.name)


def _spec_value(spec: str, key: str, value: str) -> Any:
    if key in ("start", "goal"):
        try:
            return [text_int(v) for v in value.split(",")]
        except ValueError:
            raise SpecError(f"world spec {spec!r}: key {key!r} expected integers x,y[,h]") from None
    if key == "footprint":
        try:
            return [float(v) for v in value.split("x")]
        except ValueError:
            raise SpecError(f"world spec {spec!r}: key 'footprint' expected LxW") from None
    if key in ("headings", "radius", "resolution"):
        try:
            return text_int(value) if key == "headings" else float(value)
        except ValueError:
            raise SpecError(f"world spec {spec!r}: key {key!r} expected a number") from None
    return value


def load_lattice_spec(spec: str):
    """A lattice from ``lattice:map=PATH:primitives=NAME[:key=value...]`` (paths from cwd)."""
    body = spec.partition(":")[2]
    data: dict[str, Any] = {}
    pairs = body.split(":") if body else []
    merged: list[str] = []
    for pair in pairs:  # a generator map such as map=maze:9x9:seed=1 keeps its own colons
        if ("=" in pair and pair.partition("=")[0] in LATTICE_KEYS) or not merged:
            merged.append(pair)
        else:
            merged[-1] += ":" + pair
    for pair in merged:
        key, sep, value = pair.partition("=")
        if not sep:
            raise SpecError(f"world spec {spec!r}: expected key=value, got {pair!r}")
        if key in data:
            raise SpecError(f"world spec {spec!r}: key {key!r} given twice")
        data[key] = _spec_value(spec, key, value)
    if "map" not in data or "primitives" not in data:
        raise SpecError(f"world spec {spec!r}: expected lattice:map=PATH:primitives=NAME")
    try:
        return build_lattice(f"world spec {spec!r}", data, Path("."), spec)
    except MapFormatError as exc:
        raise SpecError(str(exc)) from None
