"""The Moving AI pathfinding benchmark (Sturtevant 2012) for universal plans.

Every ``.scen`` file under a folder names its ``.map`` (found as
:mod:`uniplan.bridges.movingai_files` describes; ``.3dscen`` files and their ``.3dmap``
voxel maps run the same way on 6-connected 3-D grids); each scenario row gives a bucket,
a start, a goal and an *8-connected* optimal length (sqrt 2 diagonals). The robot of the
paper moves 4-connected, so the reference here is the 4-connected shortest path length
d_4 computed by BFS (``Problem.distance``), which is >= the 8-connected one. For each
scenario the universal plan runs at several offsets (trial i at ``(i - 1) * spacing``)
and the ratio steps / d_4 is reported by map and bucket.

Scenarios whose goal is not 4-connected to the start (room-64-64-16 has two regions)
are reported as unsolvable and not run: the robot could not tell, the library can.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from uniplan.bridges.movingai_files import (
    MapResolver,
    Scenario,
    find_scenario_files,
    read_scen,
)
from uniplan.bridges.movingai_scenario import check_scenario_map, load_scenario, scenario_problem
from uniplan.checks import check_int
from uniplan.errors import InputError
from uniplan.limits import DEFAULT_MAX_STEPS, DEFAULT_SPACING

__all__ = [
    "BucketSummary",
    "MovingAIBench",
    "Scenario",
    "ScenarioResult",
    "find_scenario_files",
    "load_scenario",
    "read_scen",
    "run_bench",
    "scenario_problem",
    "select_scenarios",
]


def select_scenarios(scenarios: Sequence[Scenario], per_bucket: int | None) -> list[Scenario]:
    """The first ``per_bucket`` scenarios of each bucket (all if None), in file order."""
    if per_bucket is None:
        return list(scenarios)
    per_bucket = check_int(per_bucket, "per_bucket", low=1)
    taken: dict[int, int] = {}
    out = []
    for scenario in scenarios:
        if taken.get(scenario.bucket, 0) < per_bucket:
            taken[scenario.bucket] = taken.get(scenario.bucket, 0) + 1
            out.append(scenario)
    return out


@dataclass(frozen=True)
class ScenarioResult:
    """The universal plan on one scenario: d_4 and steps at each offset (-1: not reached)."""

    scenario: Scenario
    optimal4: int | None
    offsets: tuple[int, ...]
    steps: tuple[int, ...]

    @property
    def solvable(self) -> bool:
        """Whether the goal is 4-connected to the start (d_4 is known)."""
        return self.optimal4 is not None

    def ratios(self) -> list[float]:
        """steps / d_4 per offset; inf where the budget ran out (d_4 = 0 gives 1.0)."""
        if self.optimal4 is None:
            return []
        d = max(self.optimal4, 1)
        return [math.inf if s < 0 else (1.0 if self.optimal4 == 0 else s / d) for s in self.steps]

    def to_json(self) -> dict[str, Any]:
        """The scenario, d_8, d_4 and one ``{"offset", "steps", "reached"}`` entry per run.

        Runs that did not reach the goal have ``"steps": None``.
        """
        s = self.scenario
        return {
            "map": s.map_name,
            "scen": s.scen_file,
            "line": s.line,
            "bucket": s.bucket,
            "start": list(s.start),
            "goal": list(s.goal),
            "optimal8": s.optimal8,
            "optimal4": self.optimal4,
            "runs": [
                {"offset": o, "steps": None if t < 0 else t, "reached": t >= 0}
                for o, t in zip(self.offsets, self.steps, strict=True)
            ],
        }


@dataclass(frozen=True)
class BucketSummary:
    """steps / d_4 over the runs of one (map, bucket); medians count failures as inf."""

    map_name: str
    bucket: int
    n_scenarios: int
    n_runs: int
    n_reached: int
    median_ratio: float
    mean_ratio_reached: float | None
    mean_optimal4: float

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict."""
        return dict(self.__dict__)


@dataclass(frozen=True)
class MovingAIBench:
    """All results of one ``uniplan bench movingai`` run."""

    folder: str
    source: str
    spacing: int
    max_steps: int
    results: tuple[ScenarioResult, ...]
    unsolvable: int
    interrupted: bool = False
    wall_time: float = 0.0
    params: dict = field(default_factory=dict)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> MovingAIBench:
        """Rebuild a bench from :meth:`to_json` output (e.g. to redraw its figure)."""
        results = []
        for sc in data["scenarios"]:
            scenario = Scenario(
                sc["scen"],
                sc["line"],
                sc["bucket"],
                sc["map"],
                0,
                0,
                tuple(sc["start"]),
                tuple(sc["goal"]),
                sc["optimal8"],
            )
            offsets = tuple(r["offset"] for r in sc["runs"])
            steps = tuple(-1 if r["steps"] is None else r["steps"] for r in sc["runs"])
            results.append(ScenarioResult(scenario, sc["optimal4"], offsets, steps))
        return cls(
            data["folder"],
            data["source"],
            data["spacing"],
            data["max_steps"],
            tuple(results),
            data["unsolvable_scenarios"],
            data["interrupted"],
            data["wall_time"],
            data.get("params", {}),
        )

    def by_bucket(self) -> list[BucketSummary]:
        """One summary per (map, bucket), maps in name order, buckets ascending."""
        groups: dict[tuple[str, int], list[ScenarioResult]] = {}
        for r in self.results:
            if r.solvable:
                groups.setdefault((r.scenario.map_name, r.scenario.bucket), []).append(r)
        return [_summarise(key, groups[key]) for key in sorted(groups)]

    def by_map(self) -> list[BucketSummary]:
        """One summary per map (bucket -1 meaning all buckets)."""
        groups: dict[str, list[ScenarioResult]] = {}
        for r in self.results:
            if r.solvable:
                groups.setdefault(r.scenario.map_name, []).append(r)
        return [_summarise((name, -1), groups[name]) for name in sorted(groups)]

    def by_bucket_band(self, edges: Sequence[int] = (0, 5, 10, 25, 50, 100)) -> list[dict]:
        """steps / d_4 over all maps for bucket bands [edges[i], edges[i+1])."""
        bands = []
        for i, lo in enumerate(edges):
            hi = edges[i + 1] if i + 1 < len(edges) else None
            mine = [
                r
                for r in self.results
                if r.solvable and r.scenario.bucket >= lo and (hi is None or r.scenario.bucket < hi)
            ]
            if mine:
                label = f"{lo}-{hi - 1}" if hi is not None else f">= {lo}"
                summary = _summarise(("all", lo), mine).to_json()
                bands.append({"buckets": label, **summary})
        return bands

    def to_json(self) -> dict[str, Any]:
        """The bench as a dict that :meth:`from_json` reads back.

        Holds the run parameters, the summaries :meth:`by_map`, :meth:`by_bucket` and
        :meth:`by_bucket_band`, and every scenario's runs.
        """
        return {
            "folder": self.folder,
            "source": self.source,
            "spacing": self.spacing,
            "max_steps": self.max_steps,
            "interrupted": self.interrupted,
            "wall_time": self.wall_time,
            "unsolvable_scenarios": self.unsolvable,
            "params": self.params,
            "by_map": [s.to_json() for s in self.by_map()],
            "by_bucket": [s.to_json() for s in self.by_bucket()],
            "by_bucket_band": self.by_bucket_band(),
            "scenarios": [r.to_json() for r in self.results],
        }


def _summarise(key: tuple[str, int], results: list[ScenarioResult]) -> BucketSummary:
    ratios = np.array([q for r in results for q in r.ratios()], dtype=np.float64)
    finite = ratios[np.isfinite(ratios)]
    return BucketSummary(
        key[0],
        key[1],
        len(results),
        int(ratios.size),
        int(finite.size),
        float(np.median(ratios)) if ratios.size else math.nan,
        float(finite.mean()) if finite.size else None,
        float(np.mean([r.optimal4 for r in results])),
    )


def _run_scenario(world: Any, scenario: Scenario, source: Any, offsets, max_steps: int):
    from uniplan.engine import trials
    from uniplan.worlds.problem import Problem

    check_scenario_map(world, scenario)
    problem = Problem(world, scenario.start, scenario.goal)
    if problem.distance is None:
        return ScenarioResult(scenario, None, (), ())
    if not offsets:  # reference lengths only
        return ScenarioResult(scenario, int(problem.distance), (), ())
    trial_set = trials(problem, source, n=len(offsets), max_steps=max_steps, offsets=list(offsets))
    steps = tuple(int(s) for s in np.asarray(trial_set.steps))
    return ScenarioResult(scenario, int(problem.distance), tuple(offsets), steps)


def _selected_scenarios(folder: Path, per_bucket: int | None, maps) -> list[Scenario]:
    wanted = None if maps is None else {Path(m).name.removesuffix(".map") for m in maps}
    jobs = [
        s
        for scen in find_scenario_files(folder)
        for s in select_scenarios(read_scen(scen), per_bucket)
        if wanted is None or Path(s.map_name).stem in wanted
    ]
    if not jobs:
        raise InputError(f"{folder}: no scenarios selected (maps={list(maps or [])})")
    return jobs


def _world_of(resolver: MapResolver, scenario: Scenario, cache: dict[Path, Any]) -> Any:
    """The scenario's map as a GridWorld (each map file loaded once)."""
    from uniplan.worlds import GridWorld

    path = resolver.resolve(scenario)
    if path not in cache:
        if path.suffix.lower() == ".3dmap":
            from uniplan.worlds.voxels import load_3dmap

            cache[path] = load_3dmap(path)
        else:
            cache[path] = GridWorld.from_movingai(path)
    return cache[path]


def run_bench(
    folder: str | Path,
    source: Any = "pi",
    n_offsets: int = 3,
    spacing: int = DEFAULT_SPACING,
    max_steps: int = DEFAULT_MAX_STEPS,
    per_bucket: int | None = 1,
    maps: Sequence[str] | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    maps_dir: str | Path | None = None,
) -> MovingAIBench:
    """Run the universal plan on the scenarios of every ``.map``/``.scen`` pair in ``folder``.

    Parameters
    ----------
    n_offsets, spacing : trial i (i = 1..n_offsets) reads the digits from (i - 1) * spacing;
        ``n_offsets=0`` computes the reference lengths d_4 only.
    max_steps : budget per run (a run over budget counts as inf in the medians).
    per_bucket : scenarios taken per (scen file, bucket), None for all.
    maps : map names (``"room-32-32-4"`` or ``"room-32-32-4.map"``) to keep; all if None.
    progress : called as ``progress(done, total, label)`` after each scenario.
    maps_dir : a folder of maps searched first (``--maps DIR``); see
        :class:`~uniplan.bridges.movingai_files.MapResolver` for the search order.

    Notes
    -----
    A KeyboardInterrupt stops early and returns what has been computed
    (``interrupted=True``).
    """
    import time

    from uniplan.plans.rich import resolve_source, source_name

    n_offsets = check_int(n_offsets, "n_offsets", low=0)
    folder = Path(folder)
    resolver = MapResolver(folder, maps_dir)
    jobs = _selected_scenarios(folder, per_bucket, maps)
    src = resolve_source(source)
    offsets = tuple(i * int(spacing) for i in range(int(n_offsets)))
    worlds: dict[Path, Any] = {}
    results, began, interrupted = [], time.perf_counter(), False
    try:
        for done, scenario in enumerate(jobs, start=1):
            world = _world_of(resolver, scenario, worlds)
            results.append(_run_scenario(world, scenario, src, offsets, int(max_steps)))
            if progress is not None:
                progress(done, len(jobs), scenario.map_name)
    except KeyboardInterrupt:  # includes the engine's TrialsInterrupted
        interrupted = True
    return MovingAIBench(
        str(folder),
        source_name(src),
        int(spacing),
        int(max_steps),
        tuple(results),
        sum(not r.solvable for r in results),
        interrupted,
        time.perf_counter() - began,
        {"n_offsets": int(n_offsets), "per_bucket": per_bucket},
    )
