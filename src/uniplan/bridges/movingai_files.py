"""Moving AI benchmark files: ``.scen``/``.3dscen`` scenarios and where their maps are.

Scenario files name their map by a path such as ``maps/dao/arena.map`` (as the
benchmark is downloaded) or by a bare name, while users keep maps and scenarios in one
folder or in sibling folders. :class:`MapResolver` finds a scenario's map, in order:

1. under ``--maps DIR`` when given (the path, then the file name anywhere under it);
2. relative to the scenario file's folder;
3. relative to the bench folder;
4. by file name anywhere under the bench folder.

A file name found in several places is an error listing the candidates.

2-D rows: 9 tab-separated fields ``bucket map width height sx sy gx gy optimal``.
3-D (``.3dscen``, Brewer and Sturtevant 2018): ``version 1``, the map's name, then one
row ``sx sy sz gx gy gz optimal [ratio]`` per scenario (``optimal`` is the
26-connected length). 3-D rows carry no bucket: uniplan gives them
``bucket = floor(optimal / 4)``, the 2-D benchmark's rule.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from uniplan import checks
from uniplan.checks import text_int
from uniplan.errors import InputError, MapFormatError

__all__ = ["SCENARIO_SUFFIXES", "MapResolver", "Scenario", "find_scenario_files", "read_scen"]

SCENARIO_SUFFIXES = (".scen", ".3dscen")
_MAP_SUFFIXES = (".map", ".3dmap")


@dataclass(frozen=True)
class Scenario:
    """One scenario row (cells are ``(x, y)`` or ``(x, y, z)``, row 0 at the top).

    ``scen_path`` is the file the row came from (for finding its map).
    """

    scen_file: str
    line: int
    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple[int, ...]
    goal: tuple[int, ...]
    optimal8: float
    depth: int | None = None
    scen_path: str | None = None


def _lines(path: Path) -> list[str]:
    try:
        return path.read_text(encoding="utf-8").splitlines()
    except UnicodeDecodeError as exc:
        raise MapFormatError(
            f"{path}: not a UTF-8 scenario file (byte {exc.start}: {exc.reason})"
        ) from None
    except OSError as exc:
        raise MapFormatError(f"{path}: cannot read scenario file ({exc.strerror})") from None


def read_scen(path: str | Path) -> list[Scenario]:
    """Parse a Moving AI ``.scen`` (2-D) or ``.3dscen`` (3-D) file, by its suffix."""
    path = Path(path)
    lines = _lines(path)
    if not lines or not lines[0].strip().lower().startswith("version"):
        got = lines[0].strip() if lines else "an empty file"
        raise MapFormatError(f"{path}, line 1: expected 'version 1', got {got!r}")
    if path.suffix.lower() == ".3dscen":
        return _read_3d(path, lines)
    out = []
    for number, text in enumerate(lines[1:], start=2):
        if not text.strip():
            continue
        fields = text.split("\t") if "\t" in text else text.split()
        if len(fields) != 9:
            raise MapFormatError(f"{path}, line {number}: expected 9 fields, got {len(fields)}")
        try:
            bucket, width, height, sx, sy, gx, gy = (
                text_int(fields[i]) for i in (0, 2, 3, 4, 5, 6, 7)
            )
            optimal = float(fields[8])
        except ValueError:
            raise MapFormatError(f"{path}, line {number}: expected numbers, got {text!r}") from None
        out.append(
            Scenario(
                path.name,
                number,
                bucket,
                fields[1],
                width,
                height,
                (sx, sy),
                (gx, gy),
                optimal,
                None,
                str(path),
            )
        )
    return out


def _read_3d(path: Path, lines: list[str]) -> list[Scenario]:
    if len(lines) < 2 or len(lines[1].split()) != 1:
        got = lines[1].strip() if len(lines) > 1 else "end of file"
        raise MapFormatError(f"{path}, line 2: expected the map's file name, got {got!r}")
    map_name = lines[1].strip()
    out = []
    for number, text in enumerate(lines[2:], start=3):
        fields = text.split()
        if not fields:
            continue
        if len(fields) not in (7, 8):
            raise MapFormatError(
                f"{path}, line {number}: expected 7 or 8 fields "
                f"(sx sy sz gx gy gz optimal [ratio]), got {len(fields)}"
            )
        try:
            sx, sy, sz, gx, gy, gz = (text_int(f) for f in fields[:6])
            optimal = float(fields[6])
        except ValueError:
            raise MapFormatError(f"{path}, line {number}: expected numbers, got {text!r}") from None
        if not math.isfinite(optimal) or optimal < 0:
            raise MapFormatError(f"{path}, line {number}: expected a length >= 0, got {optimal}")
        out.append(
            Scenario(
                path.name,
                number,
                int(optimal // 4),
                map_name,
                0,
                0,
                (sx, sy, sz),
                (gx, gy, gz),
                optimal,
                0,
                str(path),
            )
        )
    return out


def find_scenario_files(folder: str | Path) -> list[Path]:
    """Every ``.scen``/``.3dscen`` file under ``folder`` (any depth, sorted)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"{folder}: expected a folder of Moving AI .map/.scen files")
    files = sorted(p for p in folder.rglob("*") if p.suffix.lower() in SCENARIO_SUFFIXES)
    if not files:
        raise InputError(f"{folder}: no .scen files found (nor .3dscen, in any subfolder)")
    return files


class MapResolver:
    """Finds the map file a scenario names (see the module docstring for the order).

    Parameters
    ----------
    folder : the bench folder.
    maps : an explicit folder of maps (``--maps DIR``), searched first.
    """

    def __init__(self, folder: str | Path, maps: str | Path | None = None) -> None:
        self.folder = Path(folder)
        self.maps = None if maps is None else Path(maps)
        if self.maps is not None and not self.maps.is_dir():
            raise InputError(f"--maps {self.maps}: expected a folder of map files")
        self._index: dict[Path, dict[str, list[Path]]] = {}
        self._found: dict[tuple[str, str], Path] = {}

    def _by_name(self, root: Path) -> dict[str, list[Path]]:
        if root not in self._index:
            index: dict[str, list[Path]] = {}
            for p in sorted(root.rglob("*")):
                if p.suffix.lower() in _MAP_SUFFIXES and p.is_file():
                    index.setdefault(p.name, []).append(p)
            self._index[root] = index
        return self._index[root]

    def _search(self, root: Path, name: str, where: str) -> Path | None:
        hits = self._by_name(root).get(name, [])
        if len(hits) > 1:
            listed = ", ".join(str(h) for h in hits)
            raise InputError(
                f"{where}: map {name!r} is ambiguous, {len(hits)} files of that name under "
                f"{root}: {listed} (keep one, or give --maps DIR)"
            )
        return hits[0] if hits else None

    def resolve(self, scenario: Scenario) -> Path:
        """The map file of ``scenario``; an InputError naming the places tried."""
        scen_dir = str(Path(scenario.scen_path).parent) if scenario.scen_path else ""
        key = (scen_dir, scenario.map_name)
        if key not in self._found:
            self._found[key] = self._resolve(scenario)
        return self._found[key]

    def _resolve(self, scenario: Scenario) -> Path:
        where = f"{scenario.scen_file}, line {scenario.line}"
        rel = Path(scenario.map_name)
        if rel.is_absolute() or ".." in rel.parts:
            rel = Path(rel.name)  # never leave the given folders
        tried: list[Path] = []
        roots = [self.maps] if self.maps is not None else []
        if scenario.scen_path:
            roots.append(Path(scenario.scen_path).parent)
        roots.append(self.folder)
        for root in roots:
            tried.append(root / rel)
            if checks.path_is_file(root / rel):  # never raises, even for a 300-byte name
                return root / rel
            if root is self.maps:
                hit = self._search(root, rel.name, where)
                if hit is not None:
                    return hit
        hit = self._search(self.folder, rel.name, where)
        if hit is not None:
            return hit
        places = ", ".join(str(t) for t in tried)
        raise InputError(
            f"{where}: map {scenario.map_name!r} not found (tried {places}, and the name "
            f"{rel.name!r} under {self.folder}); give --maps DIR"
        )
