"""d-dimensional world files (JSON/TOML) and the ``balls:`` generator spec.

File schema (docs/conventions.md, interfaces; TOML with the same keys)::

    {"bounds": [lo_1..lo_d, hi_1..hi_d], "balls": [[c_1..c_d, r], ...],
     "boxes": [[lo_1..lo_d, hi_1..hi_d], ...], "polygons": [[[x, y], ...], ...],
     "voxels": {"origin": [..d], "size": s or [..d], "shape": [n_1..n_d],
                "blocked": [[v_1..v_d], ...]},
     "start": [..d], "goal": [..d], "goal_radius": r}

Only ``bounds`` is required; d = len(bounds) / 2. In 2-D ``discs`` and ``rects`` are
accepted as names for ``balls`` and ``boxes``; polygons exist in 2-D only. Instead of
``shape`` and ``blocked`` a voxel grid may give ``occupancy``, a nested d-deep list of
0/1 indexed ``occupancy[v_1][v_2]...``

Generator spec (start and goal in opposite corners, kept free as ``discs:`` does)::

    balls:d=3:n=50[:r=0.05..0.1][:seed=0][:size=1x1x1][:goal_radius=r][:clearance=c]
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np

from uniplan import checks as _checks
from uniplan.errors import InputError, MapFormatError, SpecError
from uniplan.planar.numbers import check_length
from uniplan.spatial.voxels import VoxelGrid
from uniplan.spatial.world import SpatialWorld

__all__ = [
    "load_spatial_world",
    "parse_balls_spec",
    "random_balls",
    "read_continuous_file",
    "read_spatial_file",
    "write_spatial_file",
]

_KEYS = ("bounds", "balls", "boxes", "discs", "rects", "polygons", "voxels", "start", "goal")
_KEYS = (*_KEYS, "goal_radius")
_VOXEL_KEYS = ("origin", "size", "shape", "blocked", "occupancy")


def _is_number(v) -> bool:
    return not isinstance(v, bool) and isinstance(v, int | float)


def _numbers(value, where: str, key: str) -> list:
    if not isinstance(value, list) or not all(_is_number(v) for v in value):
        raise MapFormatError(f"{where}, key {key!r}: expected a list of numbers, got {_cut(value)}")
    return value


def _cut(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _list_of_rows(data, key: str, where: str) -> list:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise MapFormatError(f"{where}, key {key!r}: expected a list, got {_cut(items)}")
    return [_numbers(item, where, f"{key}[{k}]") for k, item in enumerate(items)]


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
        spec["size"] if _is_number(spec["size"]) else _numbers(spec["size"], where, "voxels.size")
    )
    origin = _numbers(spec["origin"], where, "voxels.origin")
    try:
        if "occupancy" in spec:
            occ = np.asarray(spec["occupancy"])
            if occ.dtype == object or not np.isin(occ, (0, 1)).all():
                raise MapFormatError(
                    f"{where}, key 'voxels.occupancy': expected a nested 0/1 array"
                )
            return VoxelGrid(occ.astype(bool), origin, size)
        if "shape" not in spec:
            raise MapFormatError(f"{where}, key 'voxels.shape': missing (or give 'occupancy')")
        shape = spec["shape"]
        if not isinstance(shape, list) or not all(
            isinstance(n, int) and not isinstance(n, bool) for n in shape
        ):
            raise MapFormatError(f"{where}, key 'voxels.shape': expected a list of integers")
        blocked = spec.get("blocked", [])
        if not isinstance(blocked, list) or not all(isinstance(b, list) for b in blocked):
            raise MapFormatError(f"{where}, key 'voxels.blocked': expected a list of index lists")
        return VoxelGrid.from_blocked(shape, blocked, origin, size)
    except MapFormatError:
        raise
    except InputError as exc:
        raise type(exc)(f"{where}, key 'voxels': {exc}") from None


def _world_from(data, where: str) -> SpatialWorld:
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
    balls = _list_of_rows(data, "balls", where) + _list_of_rows(data, "discs", where)
    boxes = _list_of_rows(data, "boxes", where) + _list_of_rows(data, "rects", where)
    polygons = data.get("polygons", [])
    if not isinstance(polygons, list) or not all(isinstance(p, list) for p in polygons):
        raise MapFormatError(f"{where}, key 'polygons': expected a list of vertex lists")
    for key in ("start", "goal"):
        if key in data:
            _numbers(data[key], where, key)
    try:
        return SpatialWorld(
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
        raise type(exc)(f"{where}: {exc}") from None


def read_spatial_file(path) -> SpatialWorld:
    """Load a world of any dimension from a .json or .toml file.

    Raises
    ------
    MapFormatError
        Not valid UTF-8 JSON/TOML, or not the schema (the key is named).
    InputError
        A value out of range (a radius <= 0, a start inside an obstacle, ...).
    """
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot read world file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    try:
        data = tomllib.loads(text) if path.suffix.lower() == ".toml" else json.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError, RecursionError, ValueError) as exc:
        msg = " ".join(str(exc).split())[:120]
        raise MapFormatError(f"{path}: malformed {path.suffix.lstrip('.')} ({msg})") from None
    return _world_from(data, str(path))


_SPATIAL_ONLY = ("balls", "boxes", "voxels")


def read_continuous_file(path) -> SpatialWorld:
    """A continuous world file: planar (today's schema, 4 bounds) or d-dimensional.

    A file with four bounds and none of the keys ``balls``, ``boxes``, ``voxels`` is
    read by :func:`uniplan.planar.io.read_planar_file` (a PlanarWorld, as before); any
    other by :func:`read_spatial_file`.
    """
    from uniplan.loading import read_document
    from uniplan.planar.io import read_planar_file

    path = Path(path)
    data = read_document(path)
    bounds = data.get("bounds")
    if isinstance(bounds, list) and len(bounds) == 4 and not set(_SPATIAL_ONLY) & set(data):
        return read_planar_file(path)
    return _world_from(data, str(path))


def _toml_value(value) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return str(value) if isinstance(value, int) else repr(float(value))


def write_spatial_file(world: SpatialWorld, path) -> None:
    """Save a world as JSON (default) or TOML (suffix .toml); floats round-trip."""
    path = Path(path)
    data = world.to_dict()
    if path.suffix.lower() == ".toml":
        text = "".join(f"{key} = {_toml_value(value)}\n" for key, value in data.items())
    else:
        text = json.dumps(data, indent=1) + "\n"
    path.write_text(text, encoding="utf-8")


def random_balls(
    d, n, r_range=(0.05, 0.1), seed=0, size=None, goal_radius=None, clearance=None, name=None
):
    """n random balls in the box [0, size]^d (unit cube by default), start and goal kept free.

    Centres are uniform and radii uniform in r_range (numpy PCG64, coordinates then the
    radius for each ball, as :func:`uniplan.planar.random_discs`: in d = 2 the worlds are
    the same). A ball is redrawn when it comes within ``clearance`` (default the goal
    radius) of the start or within the goal radius of the goal ball.
    """
    for value, what in ((d, "d"), (n, "n"), (seed, "seed")):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
            raise InputError(f"{what}: expected an integer >= 0, got {value!r}")
    if d < 2:
        raise InputError(f"d: expected a dimension >= 2, got {d}")
    r_lo, r_hi = (check_length(v, "r") for v in r_range)
    if r_lo > r_hi:
        raise InputError(f"r: expected rmin <= rmax, got {r_lo}..{r_hi}")
    size = (1.0,) * d if size is None else tuple(size)
    if len(size) != d:
        raise InputError(f"size: expected {d} side lengths, got {len(size)}")
    empty = SpatialWorld((0.0,) * d + size, goal_radius=goal_radius)
    x_i, x_g, radius = empty.default_start(), empty.default_goal(), empty.default_goal_radius()
    margin = radius if clearance is None else check_length(clearance, "clearance")
    rng = np.random.default_rng(seed)
    balls: list[tuple[float, ...]] = []
    attempts = 0
    while len(balls) < n:
        attempts += 1
        if attempts > 1000 * (n + 1):
            raise InputError(f"balls: could not place {n} balls clear of start and goal")
        c = tuple(float(rng.uniform(0.0, s)) for s in size)
        r = float(rng.uniform(r_lo, r_hi))
        if math.dist(c, x_i) <= r + margin or math.dist(c, x_g) <= r + radius:
            continue
        balls.append((*c, r))
    label = name or f"balls:d={d}:n={n}:r={r_lo}..{r_hi}:seed={seed}"
    return SpatialWorld(
        empty.bounds, balls=tuple(balls), start=x_i, goal=x_g, goal_radius=radius, name=label
    )


def parse_balls_spec(spec: str) -> dict:
    """Parse ``balls:d=..:n=..[:r=a..b][:seed=..][:size=AxBxC]...`` into keyword arguments."""
    opts: dict = {}
    for key, value in _checks.spec_items(spec, "balls"):
        if key in ("d", "n", "seed"):
            # n: no 64-bit bound here, the generator names its own limit
            opts[key] = _checks.spec_int(value, key, spec, high=None if key == "n" else 2**63 - 1)
        elif key == "r":
            opts["r_range"] = _checks.spec_range(value, key, spec)
        elif key == "size":
            opts["size"] = tuple(_checks.spec_real(v, key, spec) for v in value.lower().split("x"))
        elif key in ("goal_radius", "clearance"):
            opts[key] = _checks.spec_real(value, key, spec)
        else:
            raise SpecError(
                f"spec {spec!r}: unknown key {key!r} "
                "(expected d, n, r, seed, size, goal_radius, clearance)"
            )
    for key in ("d", "n"):
        if key not in opts:
            raise SpecError(f"spec {spec!r}: missing key {key!r} (e.g. balls:d=3:n=50:seed=1)")
    if "size" in opts and len(opts["size"]) == 1:
        opts["size"] = opts["size"] * opts["d"]
    return opts


def load_spatial_world(spec_or_path) -> SpatialWorld:
    """A world from a ``balls:...`` spec or a .json/.toml file (a planar world converts)."""
    if isinstance(spec_or_path, SpatialWorld):
        return spec_or_path
    text = str(spec_or_path)
    if text.startswith("balls:"):
        opts = parse_balls_spec(text)
        try:
            return random_balls(name=text, **opts)
        except InputError as exc:
            raise SpecError(f"spec {text!r}: {exc}") from None
    path = Path(text)
    if path.suffix.lower() not in (".json", ".toml"):
        raise SpecError(f"world {text!r}: expected a balls:... spec or a .json/.toml file")
    if not path.is_file():
        raise InputError(f"{text}: world file not found")
    return read_spatial_file(path)
