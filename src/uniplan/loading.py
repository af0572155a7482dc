"""The one world loader: ``load_world(spec)`` for every kind of world.

A world is named by one string, a file path or a generator spec:

* files by suffix: ``.map`` (Moving AI), ``.3dmap`` (Moving AI 3-D voxels),
  ``.png``/``.gif``/``.bmp``/``.tif(f)`` (images), other suffixes a text map;
  ``.json``/``.toml`` documents are told apart by their top-level keys (``bounds``: a
  continuous world);
* generator specs ``<kind>:...``: ``random:``, ``maze:``, ``grid:`` (discrete),
  ``discs:`` and ``balls:`` (continuous).

Each kind's loader lives in the kind's own module; this module only holds the tables
that route a name to it, so a new world kind is one module plus one line here (see
docs/architecture.md, "How to add a world kind"). Loader entries are ``"module:function"``
strings imported on first use: loading a grid never imports the continuous engine.
"""

from __future__ import annotations

import importlib
import json
import re
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from uniplan import checks as _checks
from uniplan.errors import InputError, MapFormatError, SpecError

__all__ = ["DOCUMENT_SUFFIXES", "SPEC_KINDS", "load_world", "read_document", "world_kinds"]

SPEC_KINDS: dict[str, str] = {
    "random": "uniplan.worlds.spec:generate",
    "maze": "uniplan.worlds.spec:generate",
    "grid": "uniplan.worlds.spec:generate",
    "discs": "uniplan.continuous.io:load_continuous_world",
    "lattice": "uniplan.worlds.lattice_files:load_lattice_spec",
    "balls": "uniplan.continuous.io:load_continuous_world",
}
"""Generator spec prefix -> loader taking the whole spec string."""

FILE_SUFFIXES: dict[str, str] = {
    ".map": "uniplan.worlds.loaders:load_movingai",
    ".3dmap": "uniplan.worlds.voxels:load_3dmap",
    ".png": "uniplan.worlds.loaders:load_png",
    ".gif": "uniplan.worlds.loaders:load_png",
    ".bmp": "uniplan.worlds.loaders:load_png",
    ".tif": "uniplan.worlds.loaders:load_png",
    ".tiff": "uniplan.worlds.loaders:load_png",
    ".scen": "uniplan.worlds.loaders:refuse_scenario_file",
    ".3dscen": "uniplan.worlds.loaders:refuse_scenario_file",
}
"""File suffix -> loader taking a :class:`~pathlib.Path`; other suffixes are text maps."""

TEXT_MAP_LOADER = "uniplan.worlds.loaders:load_text"

DOCUMENT_SUFFIXES = (".json", ".toml")
DOCUMENT_KINDS: tuple[tuple[str, str], ...] = (
    ("bounds", "uniplan.continuous.io:read_world_file"),
    ("primitives", "uniplan.worlds.lattice_files:load_lattice_file"),
    ("table", "uniplan.worlds.automaton:load_automaton_file"),
)
"""(top-level key, loader taking a Path) for JSON/TOML world documents, first match wins."""

_KIND = re.compile(r"^([a-z][a-z0-9_-]*):(.*)$")
MAX_PATH_TEXT = 4096


def _resolve(entry: str) -> Callable[..., Any]:
    module, _, name = entry.partition(":")
    return getattr(importlib.import_module(module), name)


def world_kinds() -> tuple[str, ...]:
    """The generator spec kinds :func:`load_world` knows, e.g. ``("random", "maze", ...)``."""
    return tuple(SPEC_KINDS)


def read_document(path: Path) -> dict[str, Any]:
    """A JSON or TOML file as a dict; one-line MapFormatError naming the file otherwise."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise MapFormatError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    try:
        data = tomllib.loads(text) if path.suffix.lower() == ".toml" else json.loads(text)
    except (ValueError, RecursionError) as exc:  # also an integer of > 4300 digits
        msg = " ".join(str(exc).split()) or type(exc).__name__
        raise MapFormatError(f"{path}: malformed {path.suffix.lstrip('.')} ({msg})") from None
    if not isinstance(data, dict):
        raise MapFormatError(f"{path}: expected a table/object of world keys")
    return data


def _load_document(path: Path):
    data = read_document(path)
    for key, entry in DOCUMENT_KINDS:
        if key in data:
            return _resolve(entry)(path)
    keys = ", ".join(repr(k) for k, _ in DOCUMENT_KINDS)
    raise MapFormatError(f"{path}: not a world file (expected one of the keys {keys})")


def _load_file(path: Path):
    suffix = path.suffix.lower()
    if suffix in DOCUMENT_SUFFIXES:
        return _load_document(path)
    return _resolve(FILE_SUFFIXES.get(suffix, TEXT_MAP_LOADER))(path)


def _is_file(path: Path) -> bool:
    try:
        return path.is_file()
    except OSError:  # e.g. a name longer than the file system allows
        return False


def load_world(spec: str | Path):
    """A world from a file path or a generator spec.

    Parameters
    ----------
    spec : str or Path
        See the module docstring; e.g. ``"maps/arena.map"``,
        ``"random:100x100:density=0.28:seed=226"``, ``"maze:25x25:seed=3:braid=0.2"``,
        ``"grid:5x5x5"``, ``"discs:n=20:seed=1"``, ``"world.toml"``.

    Returns
    -------
    world
        A discrete world (``world.family == "discrete"``: GridWorld, Automaton) or a
        continuous one (``"continuous"``: ContinuousWorld). Generated worlds are cached by
        spec; treat worlds as read-only.
    """
    if isinstance(spec, Path):
        return _load_file(spec)
    if not isinstance(spec, str) or not spec.strip():
        raise SpecError(f"world spec: expected a file path or a spec string, got {spec!r}")
    spec = spec.strip()
    if len(spec) > MAX_PATH_TEXT:
        raise SpecError(f"world spec: expected at most {MAX_PATH_TEXT} characters, got {len(spec)}")
    if spec.startswith("-"):  # `--world --json`: the option's value was left out
        raise SpecError(
            f"world {spec!r}: looks like a command-line option, not a file or a spec "
            f"(was the world left out? name a file starting with '-' as ./{spec})"
        )
    path = Path(spec)
    if _is_file(path):
        return _load_file(path)
    match = _KIND.match(spec)
    kind = match.group(1) if match else spec
    if kind in SPEC_KINDS and (match or kind == "discs"):
        return _resolve(SPEC_KINDS[kind])(spec)
    if path.suffix.lower() in (*DOCUMENT_SUFFIXES, *FILE_SUFFIXES, ".txt"):
        raise MapFormatError(f"{spec}: no such file")
    if _checks.path_is_dir(path):
        raise SpecError(f"world {spec!r}: is a folder, expected a map file or a spec")
    kinds = ", ".join(SPEC_KINDS)
    if match and "/" not in spec and "\\" not in spec:
        raise SpecError(
            f"world spec {spec!r}: unknown kind {match.group(1)!r} (expected one of {kinds})"
        )
    raise SpecError(
        f"world {spec!r}: no such file, and not a spec (expected a path or a spec "
        f"'<kind>:...' with kind one of {kinds})"
    )
