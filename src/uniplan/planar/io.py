"""Planar world files (JSON/TOML) and generator specs.

File schema (docs/conventions.md, interfaces; TOML uses the same keys)::

    {"bounds": [xmin, ymin, xmax, ymax], "discs": [[cx, cy, r], ...],
     "rects": [[x0, y0, x1, y1], ...], "polygons": [[[x, y], ...], ...],
     "start": [x, y], "goal": [x, y], "goal_radius": r}

Only ``bounds`` is required. Generator spec::

    discs:n=20[:r=0.03..0.08][:seed=0][:size=1x1][:start=x,y][:goal=x,y][:goal_radius=r]

``size=WxH`` gives the box [0, W] x [0, H] (default the unit square); start, goal and the
goal radius default to the upper-left point (W/20, H - H/20), the lower-right point
(W - W/10, H/10) and min(W, H)/20, as in the paper's figures.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

from uniplan import checks as _checks
from uniplan.errors import InputError, MapFormatError, SpecError
from uniplan.planar.numbers import MAX_COORDINATE
from uniplan.planar.world import PlanarWorld, random_discs

__all__ = ["load_planar_world", "parse_discs_spec", "read_planar_file", "write_planar_file"]

_KEYS = ("bounds", "discs", "rects", "polygons", "start", "goal", "goal_radius")


def _shape_error(where: str, key: str, expected: str, got) -> MapFormatError:
    return MapFormatError(f"{where}, key {key!r}: expected {expected}, got {got!r}")


def _numbers(value, width: int | None, where: str, key: str) -> list:
    if not isinstance(value, list):
        raise _shape_error(where, key, "a list of numbers", value)
    if width is not None and len(value) != width:
        raise _shape_error(where, key, f"{width} numbers", value)
    for v in value:
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise _shape_error(where, key, "finite numbers", value)
        if isinstance(v, int) and abs(v) > MAX_COORDINATE:  # D7: float(v) would overflow
            raise MapFormatError(
                f"{where}, key {key!r}: a {len(str(abs(v)))}-digit integer is too large "
                "for the lattice (|x| <= 2^500)"
            )
        if not math.isfinite(v):
            raise _shape_error(where, key, "finite numbers", value)
    return value


def _check_schema(data, where: str) -> dict:
    if not isinstance(data, dict):
        raise MapFormatError(f"{where}: expected a table/object of planar world keys")
    unknown = sorted(set(data) - set(_KEYS))
    if unknown:
        raise MapFormatError(f"{where}, key {unknown[0]!r}: unknown key (allowed: {_KEYS})")
    if "bounds" not in data:
        raise MapFormatError(f"{where}, key 'bounds': missing (expected [xmin, ymin, xmax, ymax])")
    _numbers(data["bounds"], 4, where, "bounds")
    for key, width in (("discs", 3), ("rects", 4)):
        items = data.get(key, [])
        if not isinstance(items, list):
            raise _shape_error(where, key, "a list", items)
        for k, item in enumerate(items):
            _numbers(item, width, where, f"{key}[{k}]")
    polygons = data.get("polygons", [])
    if not isinstance(polygons, list):
        raise _shape_error(where, "polygons", "a list of polygons", polygons)
    for k, poly in enumerate(polygons):
        if not isinstance(poly, list):
            raise _shape_error(where, f"polygons[{k}]", "a list of [x, y] vertices", poly)
        for v, vertex in enumerate(poly):
            _numbers(vertex, 2, where, f"polygons[{k}][{v}]")
    for key in ("start", "goal"):
        if key in data:
            _numbers(data[key], 2, where, key)
    if "goal_radius" in data:
        _numbers([data["goal_radius"]], 1, where, "goal_radius")
    return data


def read_planar_file(path) -> PlanarWorld:
    """Load a planar world from a .json or .toml file.

    Raises
    ------
    MapFormatError
        The file is not valid JSON/TOML or does not follow the schema (the key is named).
    InputError
        A value is out of range (negative radius, start inside an obstacle, ...).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise MapFormatError(
            f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.reason})"
        ) from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read planar world file ({exc.strerror})") from None
    try:
        if path.suffix.lower() == ".toml":
            data = tomllib.loads(text)
        else:
            data = json.loads(text)
    except (ValueError, RecursionError) as exc:  # malformed, or an int of > 4300 digits
        msg = " ".join(str(exc).split())
        raise MapFormatError(f"{path}: malformed {path.suffix.lstrip('.')} ({msg})") from None
    data = _check_schema(data, str(path))
    try:
        return PlanarWorld(
            bounds=tuple(data["bounds"]),
            discs=tuple(tuple(d) for d in data.get("discs", [])),
            rects=tuple(tuple(r) for r in data.get("rects", [])),
            polygons=tuple(tuple(tuple(v) for v in p) for p in data.get("polygons", [])),
            start=tuple(data["start"]) if "start" in data else None,
            goal=tuple(data["goal"]) if "goal" in data else None,
            goal_radius=data.get("goal_radius"),
            name=str(path),
        )
    except InputError as exc:
        text = str(exc)
        raise type(exc)(text if text.startswith(f"{path}: ") else f"{path}: {text}") from None


def _toml_value(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(float(value))


def write_planar_file(world: PlanarWorld, path) -> None:
    """Save a planar world as JSON (default) or TOML (suffix .toml); floats round-trip."""
    path = Path(path)
    data = world.to_dict()
    if path.suffix.lower() == ".toml":
        text = "".join(f"{key} = {_toml_value(value)}\n" for key, value in data.items())
    else:
        text = json.dumps(data, indent=1) + "\n"
    path.write_text(text, encoding="utf-8")


def parse_discs_spec(spec: str) -> dict:
    """Parse ``discs:n=..:r=a..b:seed=..[:size=WxH]...`` into keyword arguments."""
    opts: dict = {}
    for key, value in _checks.spec_items(spec, "discs"):
        if key in ("n", "seed"):
            # n: no 64-bit bound here, the generator names its own limit
            opts[key] = _checks.spec_int(value, key, spec, high=None if key == "n" else 2**63 - 1)
        elif key == "r":
            opts["r_range"] = _checks.spec_range(value, key, spec)
        elif key == "size":
            w, _, h = value.lower().partition("x")
            w_real = _checks.spec_real(w, key, spec)
            opts["bounds"] = (0.0, 0.0, w_real, _checks.spec_real(h, key, spec) if h else w_real)
        elif key in ("start", "goal"):
            opts[key] = _checks.spec_point(value, key, spec)
        elif key in ("goal_radius", "clearance"):
            opts[key] = _checks.spec_real(value, key, spec)
        else:
            raise SpecError(
                f"spec {spec!r}: unknown key {key!r} "
                "(expected n, r, seed, size, start, goal, goal_radius, clearance)"
            )
    if "n" not in opts:
        raise SpecError(f"spec {spec!r}: missing key 'n' (e.g. discs:n=20:seed=1)")
    return opts


def load_planar_world(spec_or_path) -> PlanarWorld:
    """A planar world from a ``discs:...`` generator spec or a .json/.toml file path."""
    if isinstance(spec_or_path, PlanarWorld):
        return spec_or_path
    text = str(spec_or_path)
    if text.startswith("discs:") or text == "discs":
        opts = parse_discs_spec(text)
        return random_discs(name=text, **opts)
    path = Path(text)
    if path.suffix.lower() not in (".json", ".toml"):
        raise SpecError(f"planar world {text!r}: expected a discs:... spec or a .json/.toml file")
    if not _checks.path_is_file(path):
        reason = _checks.path_os_error(path)
        raise InputError(
            f"{text}: planar world file not found" + (f" ({reason})" if reason else "")
        )
    return read_planar_file(path)
