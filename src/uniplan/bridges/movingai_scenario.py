"""One Moving AI scenario as a problem: ``scenario_problem("arena.map.scen", 7)``.

Scenario K (0-based, in file order) of a ``.scen`` (2-D) or ``.3dscen`` (3-D) file runs
on the map the scenario names, found as ``uniplan bench movingai`` finds it with the
scenario file's folder as the bench folder (:class:`~uniplan.bridges.movingai_files.MapResolver`:
``maps`` first, then the path relative to that folder, then the file name anywhere
under it); then, in the folder's parent and grandparent, the map's path and its file
name at most two folders down (``scen/`` beside ``maps/``, or Moving AI's
``mapf-scen-even/scen-even/`` beside ``mapf-map/``). Start and goal are the
scenario's; the map's size must be the one the scenario names and both cells passable.
This is what ``uniplan run|trials --world FILE.scen --scenario K [--maps DIR]`` runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from uniplan import checks
from uniplan.bridges.movingai_files import SCENARIO_SUFFIXES, MapResolver, Scenario, read_scen
from uniplan.errors import InputError, MapFormatError

__all__ = ["check_scenario_map", "is_scenario_file", "load_scenario", "scenario_problem"]


def is_scenario_file(spec: str | Path) -> bool:
    """Whether ``spec`` names a Moving AI scenario file (by its suffix)."""
    return Path(str(spec)).suffix.lower() in SCENARIO_SUFFIXES


def check_scenario_map(world: Any, scenario: Scenario) -> None:
    """MapFormatError (naming the scenario file and line) unless ``world`` fits ``scenario``."""
    where = f"{scenario.scen_file}, line {scenario.line}"
    if scenario.depth is None:
        if getattr(world, "ndim", 2) != 2:
            raise MapFormatError(f"{where}: a 2-D scenario needs a 2-D map, got {world.ndim}-D")
        if (world.width, world.height) != (scenario.width, scenario.height):
            raise MapFormatError(
                f"{where}: expected a {world.width}x{world.height} map for "
                f"{scenario.map_name}, got {scenario.width}x{scenario.height}"
            )
    elif world.ndim != 3:
        raise MapFormatError(f"{where}: a 3-D scenario needs a 3-D map, got {world.ndim}-D")
    for what, cell in (("start", scenario.start), ("goal", scenario.goal)):
        if not world.is_free(cell):
            raise MapFormatError(f"{where}: {what} {cell} is not a passable cell")


def _map_path(scenario: Scenario, folder: Path, maps: str | Path | None) -> Path:
    try:
        return MapResolver(folder, maps).resolve(scenario)
    except InputError as exc:
        if "not found" not in str(exc):
            raise
        found = _near(scenario, folder)
        if found is None:
            raise exc from None
        return found


def _near(scenario: Scenario, folder: Path) -> Path | None:
    """The map in the scenario folder's parent or grandparent: its path there, else its
    file name at most two folders down (the first level with a hit; several: an error)."""
    rel = Path(scenario.map_name)
    if rel.is_absolute() or ".." in rel.parts:
        rel = Path(rel.name)
    for up in list(folder.resolve().parents)[:2]:
        if checks.path_is_file(up / rel):
            return up / rel
        hits = sorted(
            {p for pattern in (f"*/{rel.name}", f"*/*/{rel.name}") for p in up.glob(pattern)
             if checks.path_is_file(p)}
        )  # fmt: skip
        if len(hits) > 1:
            raise InputError(
                f"{scenario.scen_file}, line {scenario.line}: map {rel.name!r} is ambiguous "
                f"near {folder}: {', '.join(str(h) for h in hits)} (give --maps DIR)"
            )
        if hits:
            return hits[0]
    return None


def _load_map(path: Path) -> Any:
    from uniplan.worlds import GridWorld

    if path.suffix.lower() == ".3dmap":
        from uniplan.worlds.voxels import load_3dmap

        return load_3dmap(path)
    return GridWorld.from_movingai(path)


def load_scenario(
    path: str | Path, index: int, maps: str | Path | None = None
) -> tuple[Any, Scenario, Path]:
    """``(world, scenario, map_path)`` of scenario ``index`` (0-based) of a scenario file.

    Parameters
    ----------
    path : str or Path
        A ``.scen`` or ``.3dscen`` file.
    index : int
        The scenario's position in the file (0 = the first row after ``version 1``).
    maps : str or Path, optional
        A folder of maps searched first (``--maps DIR``).

    Raises
    ------
    InputError
        One line: not a scenario file, an index outside ``0..n-1`` (n named), a map not
        found (the places tried named), a map of another size or a blocked start/goal.
    """
    path = Path(path)
    if not is_scenario_file(path):
        raise InputError(f"{path}: expected a Moving AI .scen or .3dscen file")
    if not checks.path_is_file(path):
        why = checks.path_os_error(path)
        raise InputError(f"{path}: {why}" if why else f"{path}: no such file")
    rows = read_scen(path)
    if not checks.is_int(index) or not 0 <= index < len(rows):
        raise InputError(
            f"--scenario {index!r}: expected 0..{len(rows) - 1} ({path.name} has "
            f"{len(rows)} scenarios, numbered from 0 in file order)"
            if rows
            else f"{path}: the file holds no scenario"
        )
    scenario = rows[int(index)]
    map_path = _map_path(scenario, path.parent, maps)
    world = _load_map(map_path)
    check_scenario_map(world, scenario)
    return world, scenario, map_path


def scenario_problem(path: str | Path, index: int, maps: str | Path | None = None):
    """The :class:`~uniplan.problem.Problem` of scenario ``index`` (0-based) of ``path``.

    Its start and goal are the scenario's (``x, y`` = column, row, row 0 on top); the
    world is the map the scenario names (see :func:`load_scenario` for the search and
    the errors). Run it like any problem: ``uniplan.engine.run(problem, "pi")``.
    """
    from uniplan.problem import make_problem

    world, scenario, _ = load_scenario(path, index, maps)
    return make_problem(world, scenario.start, scenario.goal)
