"""Figures of d-dimensional worlds and runs: a 3-D view (matplotlib's 3-D axes) of the
balls, boxes and voxels, the path coloured by step size as in the planar figure, an
animated GIF of a run, and for d > 3 (or on request) a projection on two chosen axes."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg", force=False)

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import BoundaryNorm
from matplotlib.patches import Circle, Rectangle
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from uniplan.errors import InputError

__all__ = [
    "animate_spatial_run",
    "draw_projection",
    "plot_spatial_run",
    "plot_spatial_world",
    "world_figure",
]

_GREY = {"facecolor": "0.6", "edgecolor": "0.35", "lw": 0.3}


def _check_axes(d: int, axes) -> tuple[int, ...]:
    if axes is None:
        return (0, 1, 2) if d == 3 else (0, 1)
    axes = tuple(int(a) for a in axes)
    if len(axes) not in (2, 3) or len(set(axes)) != len(axes) or not all(0 <= a < d for a in axes):
        raise InputError(f"axes: expected 2 or 3 distinct axes in 0..{d - 1}, got {list(axes)}")
    return axes


def _sphere(ax, centre, r, **style) -> None:
    u, v = np.mgrid[0 : 2 * np.pi : 18j, 0 : np.pi : 10j]
    ax.plot_surface(
        centre[0] + r * np.cos(u) * np.sin(v),
        centre[1] + r * np.sin(u) * np.sin(v),
        centre[2] + r * np.cos(v),
        linewidth=0,
        antialiased=False,
        shade=True,
        **style,
    )


def _cuboid(lo, hi) -> list:
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    corners = np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)])
    faces = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [corners[list(f)] for f in faces]


def _boxes_of(world) -> list[tuple[float, ...]]:
    boxes = list(world.boxes)
    if world.voxels is not None:
        boxes += world.voxels.boxes()
    return boxes


def _draw_3d(ax, world, axes, start=None, goal=None, goal_radius=None) -> None:
    d = world.d
    for ball in world.balls:
        _sphere(ax, [ball[a] for a in axes], ball[d], color="0.6", alpha=0.35)
    faces = []
    for box in _boxes_of(world):
        faces += _cuboid([box[a] for a in axes], [box[d + a] for a in axes])
    if faces:
        ax.add_collection3d(Poly3DCollection(faces, alpha=0.3, **_GREY))
    if goal is not None:
        _sphere(ax, [goal[a] for a in axes], goal_radius, color="#2ca02c", alpha=0.5)
    if start is not None:
        ax.scatter(*[[start[a]] for a in axes], color="#d62728", s=20, depthshade=False)
    for setter, a in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), axes, strict=True):
        setter(world.lo[a], world.hi[a])
    ax.set_box_aspect([world.extents[a] for a in axes])
    ax.set_xlabel(f"x{axes[0] + 1}", fontsize=8)
    ax.set_ylabel(f"x{axes[1] + 1}", fontsize=8)
    ax.set_zlabel(f"x{axes[2] + 1}", fontsize=8)
    ax.tick_params(labelsize=6)


def draw_projection(ax, world, axes, start=None, goal=None, goal_radius=None) -> None:
    """The shadow of every obstacle on the plane of two axes (balls project to discs)."""
    d, (a, b) = world.d, axes
    ax.add_patch(
        Rectangle((world.lo[a], world.lo[b]), world.extents[a], world.extents[b], fill=False)
    )
    for ball in world.balls:
        ax.add_patch(Circle((ball[a], ball[b]), ball[d], alpha=0.35, **_GREY))
    for box in _boxes_of(world):
        size = (box[d + a] - box[a], box[d + b] - box[b])
        ax.add_patch(Rectangle((box[a], box[b]), *size, alpha=0.35, **_GREY))
    if goal is not None:
        ax.add_patch(Circle((goal[a], goal[b]), goal_radius, facecolor="#2ca02c", alpha=0.5))
    if start is not None:
        ax.plot(start[a], start[b], "o", color="#d62728", ms=5, zorder=5)
    ax.set_xlim(world.lo[a], world.hi[a])
    ax.set_ylim(world.lo[b], world.hi[b])
    ax.set_aspect("equal")
    ax.set_xlabel(f"x{a + 1} (projection)", fontsize=8)
    ax.set_ylabel(f"x{b + 1}", fontsize=8)


def _figure(world, axes, problem):
    fig = plt.figure(figsize=(6, 5.5))
    args = (problem.start, problem.goal, problem.goal_radius) if problem is not None else ()
    if len(axes) == 3:
        ax = fig.add_subplot(projection="3d")
        _draw_3d(ax, world, axes, *args)
    else:
        ax = fig.add_subplot()
        draw_projection(ax, world, axes, *args)
    return fig, ax


def plot_spatial_world(world, problem=None, title=None, out=None, axes=None):
    """A world alone (3-D view, or the projection on two ``axes``); returns the figure."""
    axes = _check_axes(world.d, axes)
    fig, ax = _figure(world, axes, problem)
    if title:
        ax.set_title(title, fontsize=9)
    return _finish(fig, out)


def _path(result, axes, fig, ax):
    pos = result.positions[:, list(axes)]
    exps = np.rint(np.log2(result.unit / result.step_sizes)).astype(int)
    segs = np.stack([pos[:-1], pos[1:]], axis=1)
    levels = np.arange(exps.min(), exps.max() + 2) - 0.5
    norm = BoundaryNorm(levels, plt.get_cmap("viridis").N)
    kind = Line3DCollection if len(axes) == 3 else LineCollection
    lines = kind(segs, cmap="viridis", norm=norm, lw=0.8)
    lines.set_array(exps)
    (ax.add_collection3d if len(axes) == 3 else ax.add_collection)(lines)
    bar = fig.colorbar(lines, ax=ax, fraction=0.04, pad=0.08, shrink=0.7)
    bar.set_ticks(np.arange(exps.min(), exps.max() + 1))
    bar.set_label("step exponent e (step = s0 * 2^-e)", fontsize=8)
    return lines


def _status(result, title) -> str:
    done = f"{result.steps:,} steps" if result.reached else f"not reached ({result.steps_taken:,})"
    return f"{title + ': ' if title else ''}{result.plan} in {result.dimension}-D, {done}"


def plot_spatial_run(problem, result, title=None, out=None, axes=None):
    """The world and the run's path, each move coloured by its step size s0 * 2^-e.

    ``result`` must have been recorded with ``record_trajectory=True``. In d = 2 the
    planar figure is drawn; for d > 3 the projection on ``axes`` (default x1, x2).
    """
    if result.positions is None:
        raise InputError("figure: needs a run recorded with record_trajectory=True")
    if problem.d == 2 and axes is None:
        from uniplan.figures.planar import plot_planar_run

        return plot_planar_run(problem, result, title=title, out=out)
    axes = _check_axes(problem.d, axes)
    fig, ax = _figure(problem.world, axes, problem)
    if len(result.positions) > 1:
        _path(result, axes, fig, ax)
    ax.set_title(_status(result, title), fontsize=9)
    return _finish(fig, out)


def animate_spatial_run(problem, result, out, frames: int = 60, axes=None, fps: int = 12):
    """An animated GIF: the path grows frame by frame while a 3-D view turns around."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    if result.positions is None or len(result.positions) < 2:
        raise InputError("animation: needs a recorded run of at least one step")
    axes = _check_axes(problem.d, axes if axes is not None or problem.d != 2 else (0, 1))
    fig, ax = _figure(problem.world, axes, problem)
    lines = _path(result, axes, fig, ax)
    segs, colours = lines.get_segments(), lines.get_array()
    n = len(segs)
    ax.set_title(_status(result, None), fontsize=9)

    def frame(k: int):
        m = max(1, round(n * (k + 1) / frames))
        lines.set_segments(segs[:m])
        lines.set_array(colours[:m])
        if len(axes) == 3:
            ax.view_init(elev=25, azim=-60 + 270 * k / frames)
        return (lines,)

    anim = FuncAnimation(fig, frame, frames=frames, blit=False)
    anim.save(Path(out), writer=PillowWriter(fps=fps))
    plt.close(fig)
    return Path(out)


def world_figure(world, problem=None, title=None, out=None):
    """The router's picture of a continuous world (``world show``, notebooks): obstacles,
    start and goal ball of ``problem`` (default the world's own); the plane flat, d = 3 as
    a 3-D view, d > 3 projected on x1, x2."""
    problem = problem if problem is not None else world.make_problem()
    if title is None:
        title = _world_title(world, problem)
    if world.d != 2:
        return plot_spatial_world(world, problem, title=title, out=out)
    from uniplan.figures.planar import plot_world

    return plot_world(world, problem.start, problem.goal, problem.goal_radius,
                      title=title, out=out)  # fmt: skip


def _world_title(world, problem) -> str:
    point = "(" + ", ".join(f"{v:g}" for v in problem.start) + ")"
    return f"{world.name}: start {point}, goal ball r = {problem.goal_radius:g}"


def _finish(fig, out):
    if out is not None:
        fig.savefig(Path(out), dpi=150)
        plt.close(fig)
    return fig
