"""The figure of a run and of a study for any kind of problem (one place routes them).

Entries are keyed by the problem's runner module (one per kind of problem) and name the
drawing function as ``"module:function"``, imported on first use.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["plot_problem_run", "plot_problem_trials", "plot_world_of"]

RUN_FIGURES = {
    "uniplan.engine.discrete": "uniplan.figures.grid:plot_run",
    "uniplan.continuous.runner": "uniplan.figures.spatial:plot_spatial_run",
}
TRIALS_FIGURES = {
    "uniplan.engine.discrete": "uniplan.figures.steps:plot_steps_hist",
    "uniplan.continuous.runner": "uniplan.figures.steps:plot_steps_hist",
}


RUN_FIGURES_BY_WORLD = {"LatticeWorld": "uniplan.figures.lattice:plot_lattice_run"}
"""World class name -> run figure, before the runner's (issue 13: lattices run on the
discrete runner but draw the car's path)."""


def _resolve(table: dict[str, str], problem: Any):
    from uniplan.errors import InputError

    entry = table.get(getattr(problem, "runner", ""))
    if table is RUN_FIGURES:
        entry = RUN_FIGURES_BY_WORLD.get(type(getattr(problem, "world", None)).__name__, entry)
    if entry is None:
        raise InputError(f"figure: no figure for a {type(problem).__name__}")
    module, _, name = entry.partition(":")
    return getattr(importlib.import_module(module), name)


def plot_problem_run(problem: Any, result: Any, title: str | None = None, out: Any = None):
    """Draw one run (its trajectory on the world) and optionally save it."""
    return _resolve(RUN_FIGURES, problem)(problem, result, title=title, out=out)


def plot_problem_trials(problem: Any, result: Any, title: str | None = None, out: Any = None):
    """Draw a study's steps (histogram and ECDF) and optionally save it."""
    return _resolve(TRIALS_FIGURES, problem)(result, title=title, out=out)


def _grid_world(world: Any, problem: Any, title: str | None, out: Any) -> None:
    from uniplan.errors import InputError
    from uniplan.figures.grid import close, plot_world

    if getattr(world, "ndim", None) != 2:
        raise InputError(f"{world.name}: only 2-D grid worlds can be drawn (use 'world info')")
    close(plot_world(problem if problem is not None else world, title=title, out=out))


def _lattice_world(world: Any, problem: Any, title: str | None, out: Any) -> None:
    from uniplan.figures.lattice import draw_lattice_problem

    draw_lattice_problem(world, problem, title=title, out=out)


def _continuous_world(world: Any, problem: Any, title: str | None, out: Any) -> None:
    from uniplan.figures.spatial import plot_world_of as draw

    draw(world, problem, title, out)


WORLD_FIGURES = {
    "GridWorld": _grid_world,
    "LatticeWorld": _lattice_world,
    "ContinuousWorld": _continuous_world,
}


def plot_world_of(world: Any, problem: Any = None, title: str | None = None, out: Any = None):
    """Draw a world (with the problem's start and goal when given) to ``out``."""
    from uniplan.errors import InputError

    draw = WORLD_FIGURES.get(type(world).__name__)
    if draw is None:
        raise InputError(f"{world.name}: only 2-D grid worlds can be drawn (use 'world info')")
    draw(world, problem, title, out)
