"""Figures of motion-primitive lattices: the car's path with headings, traps, a GIF.

* :func:`plot_lattice`: the map, the start pose (red arrow), the goal cells (green),
  optionally the trap region (orange: cells where some heading reachable from the
  start can no longer reach the goal) and a path drawn through the primitives'
  intermediate poses with the heading at each lattice pose as an arrow;
* :func:`animate_lattice`: an animated GIF of the car driving a path (the style of
  :func:`uniplan.figures.grid.animate_walk`).

Cells are drawn as in :mod:`uniplan.figures.grid` (row 0 on top); a heading ``h``
points at the angle ``2 pi h / n`` from +x towards +y (downwards as drawn).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from uniplan.errors import InputError
from uniplan.figures.grid import GOAL, START, _finish_axes, _new_axes, world_image
from uniplan.figures.steps import _save

__all__ = [
    "animate_lattice",
    "lattice_curve",
    "plot_lattice",
    "plot_lattice_run",
    "trap_cells",
    "world_figure",
]

TRAP = (1.0, 0.62, 0.25)
PATH = "#1f4e9c"


def _states(world: Any, states: Any) -> np.ndarray:
    arr = np.asarray(getattr(states, "trajectory", states), dtype=np.int64).ravel()
    if arr.size == 0 or arr.min() < 0 or arr.max() >= world.n_states:
        raise InputError(f"path: expected states in 0..{world.n_states - 1}")
    return arr


def lattice_curve(world: Any, states: Any) -> np.ndarray:
    """The car's continuous path ``(m, 3)`` (x, y in cells, theta) through lattice states.

    Consecutive states are joined by the intermediate poses of the first action that
    leads from one to the other; repeated states (blocked actions) add nothing.
    """
    states = _states(world, states)
    poses = world.poses(states).astype(float)
    res = world.primitives.resolution
    by_angle = world.primitives.by_angle
    out = [np.array([[poses[0, 0], poses[0, 1], _theta(world, poses[0, 2])]])]
    for i in range(states.size - 1):
        s, t = states[i], states[i + 1]
        if s == t:
            continue
        hits = np.flatnonzero(world.table[s] == t)
        if hits.size == 0:
            raise InputError(f"path: state {t} does not follow state {s} by any primitive")
        prim = by_angle[int(poses[i, 2])][int(hits[0])]
        seg = prim.poses.copy()
        seg[:, :2] = seg[:, :2] / res + poses[i, :2]
        out.append(seg[1:])
    return np.vstack(out)


def _theta(world: Any, h: float) -> float:
    return 2 * np.pi * h / world.n_headings


def trap_cells(world: Any, traps: np.ndarray) -> np.ndarray:
    """Cells ``(x, y)`` with at least one trap heading (int64 ``(m, 2)``)."""
    mask = np.asarray(traps, dtype=bool)
    if mask.shape != (world.n_states,):
        raise InputError(f"traps: expected a bool mask of length {world.n_states}")
    cells = np.flatnonzero(mask.reshape(-1, world.n_headings).any(axis=1))
    return world.grid.cells()[cells]


def _arrows(ax, world, poses: np.ndarray, color: str, scale: float = 0.8, zorder: int = 6):
    theta = 2 * np.pi * poses[:, 2] / world.n_headings
    style = {"angles": "xy", "scale_units": "xy", "scale": 1 / scale, "width": 0.004,
             "headwidth": 4, "headlength": 4}  # fmt: skip
    ax.quiver(poses[:, 0], poses[:, 1], np.cos(theta), np.sin(theta), color=color,
              zorder=zorder, **style)  # fmt: skip


def _marks(world: Any, start: Any, goal: Any):
    start = getattr(world, "start_cell", None) if start is None else tuple(start)
    goal = getattr(world, "goal_cells", None) if goal is None else goal
    if goal is not None and len(goal) and np.isscalar(goal[0]):
        goal = world.goal_poses(tuple(goal))
    if start is not None:
        world.state_of(start, "start")
    return start, [tuple(g) for g in (goal or ())]


def plot_lattice(
    world: Any,
    start: Any = None,
    goal: Any = None,
    *,
    path: Any = None,
    traps: np.ndarray | None = None,
    ax=None,
    title: str | None = None,
    out: str | Path | None = None,
):
    """Draw a lattice world, optionally a path (states or a run) and the trap region.

    Parameters
    ----------
    world : LatticeWorld
    start, goal : optional
        A pose ``(x, y, h)`` and goal poses (or a cell ``(x, y)``); default the world's.
    path : array_like of int or RunResult, optional
        Lattice states (a run's ``trajectory``); drawn through the primitives' poses,
        with an arrow for the heading at each distinct lattice pose.
    traps : numpy.ndarray, optional
        bool mask of trap states (:func:`uniplan.worlds.traps.trap_states`).
    """
    start, goals = _marks(world, start, goal)
    fig, ax = _new_axes(ax, world.grid)
    image = world_image(world.grid)
    if traps is not None:
        cells = trap_cells(world, traps)
        image[cells[:, 1], cells[:, 0]] = TRAP
    ax.imshow(image, interpolation="nearest")
    for gx, gy, *_ in goals:
        ax.add_patch(Rectangle((gx - 0.5, gy - 0.5), 1, 1, color=GOAL, zorder=3))
    if path is not None:
        states = _states(world, path)
        curve = lattice_curve(world, states)
        ax.plot(curve[:, 0], curve[:, 1], color=PATH, lw=1.4, zorder=5)
        keep = np.concatenate([[True], states[1:] != states[:-1]])
        _arrows(ax, world, world.poses(states[keep]).astype(float), PATH)
    if start is not None:
        _arrows(ax, world, np.asarray([start], dtype=float), START, scale=1.4, zorder=7)
    n_traps = "" if traps is None else f", {int(np.count_nonzero(traps))} trap states"
    default = f"{world.name} ({world.n_headings} headings, {world.n_states} states{n_traps})"
    _finish_axes(ax, title if title is not None else default)
    return _save(fig, out)


def animate_lattice(
    world: Any, path: Any, out: str | Path, *, frames: int = 120, fps: int = 12, dpi: int = 80
) -> Path:
    """Write an animated GIF of the car (an arrow) driving a path of lattice states."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    if frames < 1 or fps < 1:
        raise InputError(f"animate_lattice: expected frames >= 1 and fps >= 1, got {frames}, {fps}")
    states = _states(world, path)
    curve = lattice_curve(world, states)
    times = np.unique(np.linspace(0, len(curve) - 1, min(frames, len(curve))).round().astype(int))
    _, goals = _marks(world, None, None)
    fig, ax = _new_axes(None, world.grid, size=4.0)
    ax.imshow(world_image(world.grid), interpolation="nearest")
    for gx, gy, *_ in goals:
        ax.add_patch(Rectangle((gx - 0.5, gy - 0.5), 1, 1, color=GOAL, zorder=3))
    (trace,) = ax.plot([], [], color=PATH, lw=1.2, zorder=4)
    car = ax.quiver([curve[0, 0]], [curve[0, 1]], [1.0], [0.0], color=START, angles="xy",
                    scale_units="xy", scale=1 / 0.9, width=0.012, zorder=6)  # fmt: skip
    _finish_axes(ax, world.name)

    def draw(t):
        trace.set_data(curve[: t + 1, 0], curve[: t + 1, 1])
        car.set_offsets([[curve[t, 0], curve[t, 1]]])
        car.set_UVC([np.cos(curve[t, 2])], [np.sin(curve[t, 2])])
        return trace, car

    anim = FuncAnimation(fig, draw, frames=times, blit=False)
    out = Path(out)
    anim.save(out, writer=PillowWriter(fps=fps), dpi=dpi)
    plt.close(fig)
    return out


def world_figure(world: Any, problem: Any = None, title=None, out=None):
    """The router's picture of a lattice (``world show``, notebooks): the lattice, its start
    and goal, and with a problem the trap region and a cheapest path
    (:func:`uniplan.worlds.lattice_optimal.optimal_path`)."""
    traps = path = start = goal = None
    if problem is not None:
        from uniplan.worlds.lattice_optimal import optimal_path
        from uniplan.worlds.traps import trap_states

        traps = trap_states(world, problem.start_state, problem.goal_mask)
        path = optimal_path(world, problem.start_state, problem.goal_mask).states
        start, goal = problem.start_cell, list(problem.goal_cells)
    return plot_lattice(world, start, goal, path=path, traps=traps, title=title, out=out)


def plot_lattice_run(problem: Any, result: Any, title: str | None = None, out: Any = None):
    """A run on a lattice (``uniplan run --figure``): the car's path with its headings."""
    traj = getattr(result, "trajectory", None)
    if traj is None:
        raise InputError("run: no trajectory recorded (run with record_trajectory=True)")
    return plot_lattice(problem.world, problem.start_cell, list(problem.goal_cells),
                        path=traj, title=title, out=out)  # fmt: skip
