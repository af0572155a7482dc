"""The one figure router: the picture of a world, a problem, a run or a study, for the
command line (``world show``, ``run --figure``, ``trials --figure``), study reports and
notebooks (every object's ``_repr_png_``).

Three tables name each picture as ``"module:function"`` (imported on first use), keyed by
the world's class name and, for a kind without an entry of its own, by its ``family``
(``"discrete"`` or ``"continuous"``):

* :data:`WORLD_FIGURES`: ``f(world, problem, title, out) -> Figure`` (``problem`` may be
  None),
* :data:`RUN_FIGURES`: ``f(problem, result, title, out) -> Figure``,
* :data:`TRIALS_FIGURE`: ``f(trials, title, out) -> Figure``, for every kind

(each saves to ``out`` when given, in its kind's format).

A function that cannot draw its object (a 3-D grid, a large automaton, a run recorded
without its path) raises :class:`~uniplan.errors.InputError`: the command line prints
that one line, a notebook shows the object's text instead (:func:`png_of` gives None).
"""

from __future__ import annotations

import importlib
import io
from typing import Any

__all__ = [
    "RUN_FIGURES",
    "TRIALS_FIGURE",
    "WORLD_FIGURES",
    "figure_of",
    "plot_problem_run",
    "plot_problem_trials",
    "plot_world_of",
    "png_of",
    "run_figure",
    "trials_figure",
    "world_figure",
]

WORLD_FIGURES = {
    "GridWorld": "uniplan.figures.grid:world_figure",
    "LatticeWorld": "uniplan.figures.lattice:world_figure",
    "Automaton": "uniplan.figures.automaton:automaton_figure",
    "continuous": "uniplan.figures.spatial:world_figure",
}
"""World class name (or family) -> the picture of the world, with a problem's places."""

RUN_FIGURES = {
    "LatticeWorld": "uniplan.figures.lattice:plot_lattice_run",
    "discrete": "uniplan.figures.grid:run_figure",
    "continuous": "uniplan.figures.spatial:plot_spatial_run",
}
"""World class name (or family) -> the picture of one run on its problem."""

TRIALS_FIGURE = "uniplan.figures.steps:trials_figure"
"""The picture of a study (its steps to the goal), the same for every kind of problem."""


def _load(entry: str):
    module, _, name = entry.partition(":")
    return getattr(importlib.import_module(module), name)


def _route(table: dict[str, str], world: Any):
    from uniplan.errors import InputError

    entry = table.get(type(world).__name__) or table.get(getattr(world, "family", ""))
    if entry is None:
        raise InputError(f"figure: no figure for a {type(world).__name__}")
    return _load(entry)


def world_figure(world: Any, problem: Any = None, title: str | None = None, out: Any = None):
    """The figure of a world (with the problem's start and goal when given)."""
    return _closed(_route(WORLD_FIGURES, world)(world, problem, title, out), out)


def run_figure(problem: Any, result: Any, title: str | None = None, out: Any = None):
    """The figure of one run (its path on the world, or what the kind shows of it)."""
    return _closed(_route(RUN_FIGURES, problem.world)(problem, result, title, out), out)


def trials_figure(result: Any, title: str | None = None, out: Any = None):
    """The figure of a study's steps to the goal."""
    return _closed(_load(TRIALS_FIGURE)(result, title, out), out)


def _closed(fig, out: Any):
    """A figure saved to ``out`` is closed (a command draws it once)."""
    if out is not None:
        import matplotlib.pyplot as plt

        plt.close(fig)
    return fig


def plot_world_of(world: Any, problem: Any = None, title: str | None = None, out: Any = None):
    """``world show``: draw a world (with the problem's places) and save it to ``out``."""
    return world_figure(world, problem, title, out)


def plot_problem_run(problem: Any, result: Any, title: str | None = None, out: Any = None):
    """``run --figure``: draw one run and optionally save it."""
    return run_figure(problem, result, title, out)


def plot_problem_trials(problem: Any, result: Any, title: str | None = None, out: Any = None):
    """``trials --figure``: draw a study's steps and optionally save it."""
    return trials_figure(result, title, out)


def figure_of(obj: Any):
    """The figure of any uniplan world, problem, run result or trial set.

    Raises
    ------
    InputError
        When the object has no picture (see the module docstring).
    """
    from uniplan.engine.results import RunCore, TrialSet
    from uniplan.errors import InputError

    if isinstance(obj, TrialSet):
        n, reached = len(obj), int(obj.reached.sum())
        return trials_figure(obj, f"{obj.world or 'trials'}: {reached} of {n} reached the goal")
    if isinstance(obj, RunCore):
        problem = getattr(obj, "problem", None)
        if problem is None:
            raise InputError("figure: a run without its problem has no picture")
        return run_figure(problem, obj, obj.summary())
    if hasattr(obj, "runner") and hasattr(obj, "world"):  # a problem
        return world_figure(obj.world, obj)
    return world_figure(obj)


def png_of(obj: Any, dpi: int = 80) -> bytes | None:
    """PNG bytes of :func:`figure_of` ``(obj)`` for a notebook, or None when it has no
    picture (IPython then shows its text); the figure is closed (not shown twice)."""
    import matplotlib.pyplot as plt

    from uniplan.errors import InputError

    try:
        fig = figure_of(obj)
    except InputError:
        return None
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return buf.getvalue()
