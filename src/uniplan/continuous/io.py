"""Continuous world files (JSON/TOML) and the ``discs:`` and ``balls:`` generator specs.

File schema (docs/conventions.md, interfaces; TOML with the same keys)::

    {"bounds": [lo_1..lo_d, hi_1..hi_d], "balls": [[c_1..c_d, r], ...],
     "boxes": [[lo_1..lo_d, hi_1..hi_d], ...], "polygons": [[[x, y], ...], ...],
     "voxels": {"origin": [..d], "size": s or [..d], "shape": [n_1..n_d],
                "blocked": [[v_1..v_d], ...]},
     "start": [..d], "goal": [..d], "goal_radius": r}

Only ``bounds`` is required; d = len(bounds) / 2. In 2-D ``discs`` and ``rects`` are
the names of ``balls`` and ``boxes`` (a planar file: ``{"bounds": [xmin, ymin, xmax,
ymax], "discs": [[cx, cy, r], ...], "rects": [[x0, y0, x1, y1], ...], "polygons": ...}``);
polygons exist in 2-D only. Instead of ``shape`` and ``blocked`` a voxel grid may give
``occupancy``, a nested d-deep list of 0/1 indexed ``occupancy[v_1][v_2]...``

Generator specs (start and goal kept free: a ball is redrawn when it comes too near)::

    discs:n=20[:r=0.03..0.08][:seed=0][:size=WxH][:start=x,y][:goal=x,y][:goal_radius=r]
    balls:d=3:n=50[:r=0.05..0.1][:seed=0][:size=1x1x1][:goal_radius=r][:clearance=c]

``discs:`` is ``balls:d=2`` with the box [0, W] x [0, H] (default the unit square);
start, goal and the goal radius default to the upper-left point (W/20, H - H/20), the
lower-right point (W - W/10, H/10) and min(W, H)/20, as in the paper's figures (in d
dimensions: lo + extent/20 on every axis but y, and so on).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from uniplan import checks as _checks
from uniplan.checks import short_repr
from uniplan.continuous.numbers import MAX_COORDINATE, check_coordinate, check_length
from uniplan.continuous.voxels import VoxelGrid
from uniplan.continuous.world import MAX_DIMENSION, ContinuousWorld
from uniplan.errors import InputError, MapFormatError, SpecError

__all__ = [
    "MAX_RANDOM_BALLS",
    "load_continuous_world",
    "parse_world_spec",
    "random_balls",
    "read_world_file",
    "world_from_dict",
    "write_world_file",
]

_KEYS = ("bounds", "balls", "boxes", "discs", "rects", "polygons", "voxels", "start", "goal")
_KEYS = (*_KEYS, "goal_radius")
_VOXEL_KEYS = ("origin", "size", "shape", "blocked", "occupancy")

#: Most balls a ``discs:``/``balls:`` generator draws (each is redrawn until it keeps clear).
MAX_RANDOM_BALLS = 100_000


def _numbers(value, where: str, key: str, width: int | None = None) -> list:
    def refuse(expected: str):
        return MapFormatError(f"{where}, key {key!r}: {expected}, got {short_repr(value)}")

    if not isinstance(value, list) or not all(_checks.is_real(v) for v in value):
        raise refuse("expected a list of numbers")
    if width is not None and len(value) != width:
        raise refuse(f"expected {width} numbers")
    for v in value:
        if _checks.is_int(v) and abs(v) > MAX_COORDINATE:  # float(v) would overflow
            raise MapFormatError(
                f"{where}, key {key!r}: a {len(str(abs(v)))}-digit integer is too large "
                "for the lattice (|x| <= 2^500)"
            )
        if not math.isfinite(v):
            raise refuse("expected finite numbers")
    return value


def _list_of_rows(data, key: str, where: str, width: int) -> list:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise MapFormatError(f"{where}, key {key!r}: expected a list, got {short_repr(items)}")
    return [_numbers(item, where, f"{key}[{k}]", width) for k, item in enumerate(items)]


def _voxels(spec, where: str) -> VoxelGrid:
    if not isinstance(spec, dict):
        raise MapFormatError(f"{where}, key 'voxels': expected a table with origin, size, ...")
    unknown = sorted(set(spec) - set(_VOXEL_KEYS))
    if unknown:
        raise MapFormatError(
            f"{where}, key 'voxels.{unknown[0]}': unknown (allowed: {_VOXEL_KEYS})"
        )
    for key in ("origin", "size"):
        if key not in spec:
            raise MapFormatError(f"{where}, key 'voxels.{key}': missing")
    size = (
        spec["size"]
        if _checks.is_real(spec["size"])
        else _numbers(spec["size"], where, "voxels.size")
    )
    origin = _numbers(spec["origin"], where, "voxels.origin")
    try:
        if "occupancy" in spec:
            try:
                occ = np.asarray(spec["occupancy"])
            except ValueError:  # a ragged nested list
                occ = np.asarray(None, dtype=object)
            if occ.dtype == object or not np.isin(occ, (0, 1)).all():
                raise MapFormatError(
                    f"{where}, key 'voxels.occupancy': expected a nested 0/1 array"
                )
            return VoxelGrid(occ.astype(bool), origin, size)
        if "shape" not in spec:
            raise MapFormatError(f"{where}, key 'voxels.shape': missing (or give 'occupancy')")
        shape = spec["shape"]
        if not isinstance(shape, list) or not all(_checks.is_int(n) for n in shape):
            raise MapFormatError(f"{where}, key 'voxels.shape': expected a list of integers")
        blocked = spec.get("blocked", [])
        if not isinstance(blocked, list) or not all(isinstance(b, list) for b in blocked):
            raise MapFormatError(f"{where}, key 'voxels.blocked': expected a list of index lists")
        return VoxelGrid.from_blocked(shape, blocked, origin, size)
    except MapFormatError:
        raise
    except InputError as exc:
        raise type(exc)(f"{where}, key 'voxels': {exc}") from None


def world_from_dict(data, where: str) -> ContinuousWorld:
    """A world from the keys of a file (``where`` names it in errors)."""
    if not isinstance(data, dict):
        raise MapFormatError(f"{where}: expected a table/object of world keys")
    unknown = sorted(set(data) - set(_KEYS))
    if unknown:
        raise MapFormatError(f"{where}, key {unknown[0]!r}: unknown key (allowed: {_KEYS})")
    if "bounds" not in data:
        raise MapFormatError(f"{where}, key 'bounds': missing (expected [lo_1..lo_d, hi_1..hi_d])")
    bounds = _numbers(data["bounds"], where, "bounds")
    if len(bounds) < 4 or len(bounds) % 2:
        raise MapFormatError(
            f"{where}, key 'bounds': expected 2d numbers [lo_1..lo_d, hi_1..hi_d] with d >= 2, "
            f"got {len(bounds)}"
        )
    d = len(bounds) // 2
    for alias in ("discs", "rects"):
        if alias in data and d != 2:
            raise MapFormatError(f"{where}, key {alias!r}: a 2-D name, this world has d = {d}")
    balls = _list_of_rows(data, "balls", where, d + 1) + _list_of_rows(data, "discs", where, 3)
    boxes = _list_of_rows(data, "boxes", where, 2 * d) + _list_of_rows(data, "rects", where, 4)
    polygons = data.get("polygons", [])
    if not isinstance(polygons, list) or not all(isinstance(p, list) for p in polygons):
        raise MapFormatError(f"{where}, key 'polygons': expected a list of vertex lists")
    for k, poly in enumerate(polygons):
        for v, vertex in enumerate(poly):
            _numbers(vertex, where, f"polygons[{k}][{v}]", 2)
    for key in ("start", "goal"):
        if key in data:
            _numbers(data[key], where, key, d)
    if "goal_radius" in data:
        _numbers([data["goal_radius"]], where, "goal_radius")
    try:
        return ContinuousWorld(
            bounds=tuple(bounds),
            balls=tuple(tuple(b) for b in balls),
            boxes=tuple(tuple(b) for b in boxes),
            polygons=tuple(tuple(tuple(v) for v in p) for p in polygons),
            voxels=_voxels(data["voxels"], where) if "voxels" in data else None,
            start=tuple(data["start"]) if "start" in data else None,
            goal=tuple(data["goal"]) if "goal" in data else None,
            goal_radius=data.get("goal_radius"),
            name=where,
        )
    except MapFormatError:
        raise
    except InputError as exc:
        text = str(exc)
        raise type(exc)(text if text.startswith(f"{where}: ") else f"{where}: {text}") from None


def read_world_file(path) -> ContinuousWorld:
    """Load a continuous world of any dimension from a .json or .toml file.

    Raises
    ------
    MapFormatError
        Not valid UTF-8 JSON/TOML, or not the schema (the key is named).
    InputError
        A value out of range (a radius < 0, a start inside an obstacle, ...).
    """
    from uniplan.loading import read_document

    path = Path(path)
    return world_from_dict(read_document(path), str(path))


def _toml_value(value) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return str(value) if _checks.is_int(value) else repr(float(value))


def write_world_file(world: ContinuousWorld, path) -> None:
    """Save a world as JSON (default) or TOML (suffix .toml); floats round-trip."""
    path = Path(path)
    data = world.to_dict()
    if path.suffix.lower() == ".toml":
        text = "".join(f"{key} = {_toml_value(value)}\n" for key, value in data.items())
    else:
        text = json.dumps(data, indent=1) + "\n"
    path.write_text(text, encoding="utf-8")


def random_balls(d: int, n: int, r_range=(0.05, 0.1), seed: int = 0, bounds=None,
                 start=None, goal=None, goal_radius=None, clearance=None,
                 name=None) -> ContinuousWorld:  # fmt: skip
    """n random balls in the box ``bounds`` (the unit cube by default), start and goal free.

    Centres are uniform in the box and radii uniform in r_range (numpy PCG64 with the
    given seed: the coordinates, then the radius of each ball). A ball is redrawn when it
    comes within ``clearance`` (default the goal radius) of the start or within the goal
    radius of the goal ball. Start, goal and radius default to the world's corner points
    (:meth:`ContinuousWorld.default_start` etc.).
    """
    d = _checks.check_int(d, "d", low=2, high=MAX_DIMENSION)
    n = _checks.check_int(n, "n", low=0, high=MAX_RANDOM_BALLS)  # beyond: the draw never ends
    seed = _checks.check_seed(seed, high=2**63 - 1)
    r_lo, r_hi = (check_coordinate(v, "r") for v in r_range)
    if not 0 <= r_lo <= r_hi:
        raise InputError(f"r: expected 0 <= rmin <= rmax, got {r_lo}..{r_hi}")
    bounds = (0.0,) * d + (1.0,) * d if bounds is None else tuple(bounds)
    empty = ContinuousWorld(bounds, start=start, goal=goal, goal_radius=goal_radius)
    if empty.d != d:
        raise InputError(f"size: expected {d} side lengths, got {empty.d}")
    x_i, x_g, radius = empty.default_start(), empty.default_goal(), empty.default_goal_radius()
    margin = radius if clearance is None else check_length(clearance, "clearance", zero=True)
    rng = np.random.default_rng(seed)
    balls: list[tuple[float, ...]] = []
    attempts = 0
    while len(balls) < n:
        attempts += 1
        if attempts > 1000 * (n + 1):
            raise InputError(f"balls: could not place {n} balls clear of start and goal")
        c = tuple(float(rng.uniform(lo, hi)) for lo, hi in zip(empty.lo, empty.hi, strict=True))
        r = float(rng.uniform(r_lo, r_hi))
        if math.dist(c, x_i) <= r + margin or math.dist(c, x_g) <= r + radius:
            continue
        balls.append((*c, r))
    label = name or f"balls:d={d}:n={n}:r={r_lo}..{r_hi}:seed={seed}"
    return ContinuousWorld(
        empty.bounds, balls=tuple(balls), start=x_i, goal=x_g, goal_radius=radius, name=label
    )


_SPEC_KEYS = {
    "discs": ("n", "r", "seed", "size", "start", "goal", "goal_radius", "clearance"),
    "balls": ("d", "n", "r", "seed", "size", "goal_radius", "clearance"),
}


def parse_world_spec(spec: str) -> dict:
    """Keyword arguments of :func:`random_balls` from a ``discs:...`` or ``balls:...`` spec."""
    prefix = spec.partition(":")[0]
    allowed = _SPEC_KEYS[prefix]
    opts: dict = {"d": 2, "r_range": (0.03, 0.08)} if prefix == "discs" else {}
    size = None
    seen: set[str] = set()
    for key, value in _checks.spec_items(spec, prefix):
        if key not in allowed:
            raise SpecError(f"spec {spec!r}: unknown key {key!r} (expected {', '.join(allowed)})")
        if key in seen:
            raise SpecError(f"spec {spec!r}: key {key!r} given twice")
        seen.add(key)
        if key in ("d", "n", "seed"):
            # n: no 64-bit bound here, the generator names its own limit
            opts[key] = _checks.spec_int(value, key, spec, high=None if key == "n" else 2**63 - 1)
        elif key == "r":
            opts["r_range"] = _checks.spec_range(value, key, spec)
        elif key == "size":
            size = tuple(_checks.spec_real(v, key, spec) for v in value.lower().split("x"))
        elif key in ("start", "goal"):
            opts[key] = _checks.spec_point(value, key, spec)
        else:
            opts[key] = _checks.spec_real(value, key, spec)
    for key in ("d", "n"):
        if key not in opts:
            example = "discs:n=20:seed=1" if prefix == "discs" else "balls:d=3:n=50:seed=1"
            raise SpecError(f"spec {spec!r}: missing key {key!r} (e.g. {example})")
    if size is not None:
        d = _checks.check_int(opts["d"], "d", low=2, high=MAX_DIMENSION)
        size = size * d if len(size) == 1 else size
        opts["bounds"] = (0.0,) * len(size) + size
    return opts


def load_continuous_world(spec_or_path) -> ContinuousWorld:
    """A world from a ``discs:...``/``balls:...`` spec or a .json/.toml file path."""
    if isinstance(spec_or_path, ContinuousWorld):
        return spec_or_path
    text = str(spec_or_path)
    if text.partition(":")[0] in _SPEC_KEYS:
        opts = parse_world_spec(text)
        try:
            return random_balls(name=text, **opts)
        except InputError as exc:
            raise SpecError(f"spec {text!r}: {exc}") from None
    path = Path(text)
    if path.suffix.lower() not in (".json", ".toml"):
        raise SpecError(f"world {text!r}: expected a discs:/balls: spec or a .json/.toml file")
    if not _checks.path_is_file(path):
        reason = _checks.path_os_error(path)
        raise InputError(f"{text}: world file not found" + (f" ({reason})" if reason else ""))
    return read_world_file(path)
