"""Figures of discrete worlds, runs and trials (the paper's Figure 5a-d and beyond).

* :func:`plot_world`: free and blocked cells, start x_I red, goal X_G green;
* :func:`plot_run`: a run as in Figure 5: visited cells shaded, the path, the caption
  "N of M states visited in K steps";
* :func:`plot_steps_hist`, :func:`plot_steps_ecdf`: the distribution of steps of a
  study; :func:`compare_sources`: several digit sources on one plot (defined in
  :mod:`uniplan.figures.steps`, re-exported here);
* :func:`animate_walk`: an animated GIF of a walk (matplotlib ``PillowWriter``).

Inputs are a world (or a :class:`~uniplan.problem.Problem`) and either the engine's
result objects (``RunResult``: ``trajectory``, ``visit_counts``, ``steps``; ``TrialSet``:
``steps`` with -1 where not reached) or plain arrays. Every function returns the
matplotlib ``Figure`` and saves it when ``out`` is given. The backend is left to
matplotlib (Agg when there is no display); close figures you no longer need.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Rectangle

from uniplan.errors import InputError
from uniplan.figures.steps import PATH, _save, compare_sources, plot_steps_ecdf, plot_steps_hist

__all__ = [
    "RUN_PATH_LIMIT",
    "animate_walk",
    "compare_sources",
    "plot_run",
    "plot_steps_ecdf",
    "plot_steps_hist",
    "plot_world",
    "run_figure",
    "world_figure",
    "world_image",
]

FREE = (1.0, 1.0, 1.0)
BLOCKED = (0.15, 0.15, 0.15)
VISITED = (0.70, 0.82, 0.95)
START = "red"
GOAL = "#1a9e3a"


# -- inputs ------------------------------------------------------------------------
def _world_and_marks(world: Any, start: Any, goal: Any):
    """Unpack a Problem or a world; goal becomes a tuple of cells (or empty)."""
    if hasattr(world, "world") and hasattr(world, "goal_mask"):  # a Problem
        problem = world
        world = problem.world
        start = problem.start_cell if start is None else start
        goal = problem.goal_cells if goal is None else goal
    if getattr(world, "ndim", None) != 2:
        raise InputError(f"{getattr(world, 'name', 'world')}: only 2-D grid worlds can be drawn")
    start = getattr(world, "start_cell", None) if start is None else start
    goal = getattr(world, "goal_cells", None) if goal is None else goal
    if goal is not None and len(goal) and np.isscalar(goal[0]):
        goal = (tuple(goal),)
    start = None if start is None else tuple(int(c) for c in start)
    goals = tuple(tuple(int(c) for c in g) for g in (goal or ()))
    if start is not None:
        world.state_of(start, "start")  # InputError naming the cell
    for cell in goals:
        world.state_of(cell, "goal")
    return world, start, goals


def _trajectory(run: Any) -> np.ndarray:
    traj = getattr(run, "trajectory", run)
    if traj is None:
        raise InputError("run: no trajectory recorded (run with record_trajectory=True)")
    traj = np.asarray(traj, dtype=np.int64).ravel()
    if traj.size == 0:
        raise InputError("run: empty trajectory (expected at least the start state)")
    return traj


def _new_axes(ax, world, size: float = 5.0):
    if ax is not None:
        return ax.figure, ax
    h, w = world.free.shape
    scale = size / max(h, w)
    return plt.subplots(figsize=(max(2.0, w * scale), max(2.0, h * scale) + 0.4))


# -- worlds and runs -----------------------------------------------------------------
def world_image(world: Any, visited: np.ndarray | None = None) -> np.ndarray:
    """RGB float image ``(rows, cols, 3)``: free white, blocked dark, visited shaded."""
    image = np.empty((*world.free.shape, 3))
    image[:] = BLOCKED
    image[world.free] = FREE
    if visited is not None:
        cells = world.cells()[np.asarray(visited, dtype=bool)]
        image[cells[:, 1], cells[:, 0]] = VISITED
    return image


MARK_FRACTION = 0.035
"""Start and goal marks are at least this fraction of the figure's smaller side."""
_MARKED_GOALS = 50  # a larger goal region shows as its cells alone


def _draw_marks(ax, start, goals, cells: int | None = None) -> None:
    """Start and goal cells; where a cell is smaller than :data:`MARK_FRACTION` of the
    figure (``cells`` = cells along the longer side), a marker of that size on top."""
    for gx, gy in goals:
        ax.add_patch(Rectangle((gx - 0.5, gy - 0.5), 1, 1, color=GOAL, zorder=3))
    if start is not None:
        sx, sy = start
        ax.add_patch(Rectangle((sx - 0.5, sy - 0.5), 1, 1, color=START, zorder=4))
    if not cells:
        return
    side = float(min(ax.figure.get_size_inches())) * 72  # points
    mark = MARK_FRACTION * side
    if side / cells >= mark:
        return  # a cell is already as large as a mark
    style = {"ms": mark, "mec": "white", "mew": max(0.6, mark / 10), "ls": "none", "clip_on": False}
    if 0 < len(goals) <= _MARKED_GOALS:
        gx, gy = np.asarray(goals, dtype=float).T
        ax.plot(gx, gy, "s", color=GOAL, zorder=6, **style)
    if start is not None:
        ax.plot([start[0]], [start[1]], "o", color=START, zorder=7, **style)


def _finish_axes(ax, title: str | None) -> None:
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=9)


def plot_world(
    world: Any,
    start: Any = None,
    goal: Any = None,
    *,
    ax=None,
    title: str | None = None,
    out: str | Path | None = None,
):
    """Draw a 2-D grid world: free cells white, blocked dark, start red, goal green.

    ``world`` may be a Problem (its start/goal are drawn); otherwise the world's own
    S/G marks are drawn unless ``start``/``goal`` are given.
    """
    world, start, goals = _world_and_marks(world, start, goal)
    fig, ax = _new_axes(ax, world)
    ax.imshow(world_image(world), interpolation="nearest")
    _draw_marks(ax, start, goals, max(world.free.shape))
    size = "x".join(str(s) for s in world.size)
    _finish_axes(
        ax, title if title is not None else f"{world.name} ({size}, {world.n_states} free)"
    )
    return _save(fig, out)


def _path_segments(world: Any, traj: np.ndarray) -> np.ndarray:
    """Distinct undirected moves of the trajectory, as ((x0, y0), (x1, y1)) segments.

    A long walk crosses the same edges over and over; drawing each distinct edge once
    gives the same picture with at most 2|X| segments.
    """
    a, b = traj[:-1], traj[1:]
    moved = a != b
    lo, hi = np.minimum(a[moved], b[moved]), np.maximum(a[moved], b[moved])
    edges = np.unique(lo * world.n_states + hi)
    cells = world.cells()
    return np.stack([cells[edges // world.n_states], cells[edges % world.n_states]], axis=1)


def run_caption(visited: int, n_states: int, steps: int, reached: bool) -> str:
    """'N of M states visited in K steps' (Figure 5's caption), or 'goal not reached'."""
    text = f"{visited:,} of {n_states:,} states visited in {steps:,} steps"
    return text if reached else text + " (goal not reached)"


def plot_run(
    world: Any,
    run: Any,
    start: Any = None,
    goal: Any = None,
    *,
    steps: int | None = None,
    path: bool = True,
    ax=None,
    title: str | None = None,
    out: str | Path | None = None,
):
    """Draw a run as in the paper's Figure 5a-d.

    Parameters
    ----------
    world : GridWorld or Problem
    run : RunResult or array_like of int
        A ``RunResult`` recorded with its trajectory, or the trajectory itself
        (states x_0 = x_I, x_1, ..., start included).
    start, goal : cells, optional
        Default: the problem's (or the world's marks); start defaults to x_0.
    steps : int, optional
        Steps for the caption; default ``run.steps`` or ``len(trajectory) - 1``.
    path : bool
        Draw the path (each distinct move once) over the shaded visited cells.
    """
    world, start, goals = _world_and_marks(world, start, goal)
    traj = _trajectory(run)
    if traj.min() < 0 or traj.max() >= world.n_states:
        raise InputError(f"run: trajectory states must lie in 0..{world.n_states - 1}")
    start = world.cell_of(int(traj[0])) if start is None else start
    counts = getattr(run, "visit_counts", None)
    visited = (
        np.asarray(counts) > 0
        if counts is not None
        else np.bincount(traj, minlength=world.n_states) > 0
    )
    run_steps = getattr(run, "steps", None)
    steps = steps if steps is not None else run_steps if run_steps is not None else traj.size - 1
    reached = bool(getattr(run, "reached", True))
    if goals and not hasattr(run, "reached"):
        reached = any(world.state_of(g) == int(traj[-1]) for g in goals)
    fig, ax = _new_axes(ax, world)
    ax.imshow(world_image(world, visited), interpolation="nearest")
    if path and traj.size > 1:
        segments = _path_segments(world, traj)
        ax.add_collection(
            LineCollection(segments, colors=PATH, linewidths=0.5, alpha=0.7, zorder=2)
        )
    _draw_marks(ax, start, goals, max(world.free.shape))
    _finish_axes(ax, title)
    ax.set_xlabel(run_caption(int(visited.sum()), world.n_states, int(steps), reached), fontsize=9)
    return _save(fig, out)


# -- animation ------------------------------------------------------------------------
RUN_PATH_LIMIT = 20_000
"""Longer grid walks are drawn as their visited cells only (a path would hide them)."""


def world_figure(world: Any, problem: Any = None, title: str | None = None, out: Any = None):
    """The router's picture of a grid world (:mod:`uniplan.figures.dispatch`): 2-D only."""
    if getattr(world, "ndim", None) != 2:
        raise InputError(f"{world.name}: only 2-D grid worlds can be drawn (use 'world info')")
    return plot_world(problem if problem is not None else world, title=title, out=out)


def run_figure(problem: Any, result: Any, title: str | None = None, out: Any = None):
    """The router's picture of a discrete run: on a 2-D grid the walk on the map (the path
    only up to :data:`RUN_PATH_LIMIT` steps), elsewhere (automata, voxels) the distinct
    states visited against steps."""
    if getattr(result, "trajectory", None) is None:
        raise InputError("run: no trajectory recorded (run with record_trajectory=True)")
    if getattr(problem.world, "ndim", None) != 2 or not hasattr(problem.world, "free"):
        from uniplan.figures.automaton import visited_curve

        return _save(visited_curve(result, title), out)
    steps = len(result.trajectory) - 1
    return plot_run(
        problem, result, path=steps <= RUN_PATH_LIMIT, steps=steps, title=title, out=out
    )


def _frame_times(n_steps: int, frames: int) -> np.ndarray:
    return np.unique(
        np.linspace(0, n_steps, max(2, min(frames, n_steps + 1))).round().astype(np.int64)
    )


def animate_walk(
    world: Any,
    run: Any,
    out: str | Path,
    start: Any = None,
    goal: Any = None,
    *,
    frames: int = 120,
    fps: int = 12,
    dpi: int = 80,
) -> Path:
    """Write an animated GIF of a walk: visited cells fill in, the robot is a dot.

    ``frames`` snapshots are taken at evenly spaced steps of the trajectory (the last
    one at the end), so long walks give short GIFs. Returns the path written.
    """
    from matplotlib.animation import FuncAnimation, PillowWriter

    world, start, goals = _world_and_marks(world, start, goal)
    traj = _trajectory(run)
    if traj.max() >= world.n_states or traj.min() < 0:
        raise InputError(f"run: trajectory states must lie in 0..{world.n_states - 1}")
    if frames < 1 or fps < 1:
        raise InputError(f"animate_walk: expected frames >= 1 and fps >= 1, got {frames}, {fps}")
    first = np.full(world.n_states, np.iinfo(np.int64).max)
    np.minimum.at(first, traj, np.arange(traj.size))
    times = _frame_times(traj.size - 1, frames)
    cells = world.cells()
    fig, ax = _new_axes(None, world, size=4.0)
    image = ax.imshow(world_image(world, first <= 0), interpolation="nearest")
    _draw_marks(
        ax, start if start is not None else tuple(cells[traj[0]]), goals, max(world.free.shape)
    )
    (robot,) = ax.plot([], [], "o", color="black", ms=4, zorder=5)
    _finish_axes(ax, world.name)

    def draw(t):
        image.set_data(world_image(world, first <= t))
        x, y = cells[traj[t]]
        robot.set_data([x], [y])
        visited = int(np.count_nonzero(first <= t))
        ax.set_xlabel(run_caption(visited, world.n_states, int(t), True), fontsize=8)
        return image, robot

    anim = FuncAnimation(fig, draw, frames=times, blit=False)
    out = Path(out)
    anim.save(out, writer=PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    return out


def close(fig) -> None:
    """Close a figure returned by this module (frees its memory)."""
    plt.close(fig)
