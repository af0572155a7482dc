"""The pictures that notebooks show for uniplan objects (their ``_repr_png_``).

:func:`figure_of` chooses by what the object is: a 2-D grid world or a discrete
problem is drawn by :func:`uniplan.figures.grid.plot_world`, a planar world or problem
by :func:`uniplan.figures.planar.plot_world`, a small automaton as its transition
graph, a trial set as the empirical distribution of its steps
(:func:`uniplan.figures.steps.plot_steps_ecdf`), a grid run with a recorded trajectory
as its walk on the map (other discrete runs: distinct states visited against steps), a
planar run with recorded positions as its path. :func:`png_of` renders it to PNG bytes
and closes the figure (so an inline backend does not show it a second time).
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

__all__ = ["AUTOMATON_LIMIT", "figure_of", "png_of"]

AUTOMATON_LIMIT = 40
"""Automata with more states are not drawn (the graph would be unreadable)."""


def png_of(obj: Any, dpi: int = 80) -> bytes | None:
    """PNG bytes of :func:`figure_of` ``(obj)``, or None when it has no picture."""
    import matplotlib.pyplot as plt

    fig = figure_of(obj)
    if fig is None:
        return None
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(fig)
    return buf.getvalue()


def figure_of(obj: Any):
    """The matplotlib figure that shows ``obj``, or None when there is none.

    Parameters
    ----------
    obj : object
        A world, problem, run result or trial set of uniplan.

    Returns
    -------
    matplotlib.figure.Figure or None
    """
    for test, draw in _DRAWERS:
        if test(obj):
            return draw(obj)
    return None


def _is_planar_problem(obj: Any) -> bool:
    return hasattr(obj, "world") and hasattr(obj, "goal_radius") and hasattr(obj, "collision")


def _is_planar_world(obj: Any) -> bool:
    return all(hasattr(obj, k) for k in ("bounds", "discs", "rects", "polygons"))


def _is_grid(obj: Any) -> bool:
    world = getattr(obj, "world", obj) if hasattr(obj, "goal_mask") else obj
    return getattr(world, "ndim", None) == 2 and hasattr(world, "free")


def _is_automaton(obj: Any) -> bool:
    return hasattr(obj, "table") and not hasattr(obj, "free") and hasattr(obj, "n_actions")


def _is_trial_set(obj: Any) -> bool:
    return all(hasattr(obj, k) for k in ("offsets", "steps", "reached"))


def _is_planar_run(obj: Any) -> bool:
    return getattr(obj, "positions", None) is not None and hasattr(obj, "final_position")


def _is_grid_run(obj: Any) -> bool:
    return getattr(obj, "trajectory", None) is not None and hasattr(obj, "visited")


def _planar(obj: Any):
    from uniplan.figures.planar import plot_world

    world = obj.world if _is_planar_problem(obj) else obj
    if getattr(world, "d", 2) != 2:  # a projection (d > 3) or a 3-D view
        from uniplan.figures.spatial import plot_spatial_world

        problem = obj if _is_planar_problem(obj) else None
        return plot_spatial_world(world, problem, title=world.name)
    if _is_planar_problem(obj):
        w = obj.world
        title = f"{w.name}: start {_pt(obj.start)}, goal ball r = {obj.goal_radius:g}"
        return plot_world(w, obj.start, obj.goal, obj.goal_radius, title=title)
    title = f"{obj.name} ({len(obj.discs)} discs, {len(obj.rects)} rects, "
    title += f"{len(obj.polygons)} polygons)"
    return plot_world(obj, obj.start, obj.goal, obj.goal_radius, title=title)


def _pt(p: Any) -> str:
    return "-" if p is None else "(" + ", ".join(f"{v:g}" for v in p) + ")"


def _grid(obj: Any):
    from uniplan.figures.grid import plot_world

    return plot_world(obj)


def _automaton(obj: Any):
    n = obj.n_states
    if n > AUTOMATON_LIMIT:
        return None
    import matplotlib.pyplot as plt

    angle = 2 * np.pi * np.arange(n) / n
    xy = np.column_stack([np.cos(angle), np.sin(angle)])
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    colors = plt.get_cmap("tab10")
    for u in range(obj.n_actions):
        for x in range(n):
            y = int(obj.table[x, u])
            if y != x:
                ax.annotate("", xy[y], xy[x], arrowprops={
                    "arrowstyle": "->", "color": colors(u % 10), "lw": 0.8,
                    "connectionstyle": f"arc3,rad={0.08 * (u + 1)}", "shrinkA": 9,
                    "shrinkB": 9})  # fmt: skip
    names = obj.names or [str(i) for i in range(n)]
    ax.scatter(xy[:, 0], xy[:, 1], s=260, c="white", edgecolors="0.2", zorder=3)
    for (px, py), label in zip(xy, names, strict=True):
        ax.text(px, py, label, ha="center", va="center", fontsize=7, zorder=4)
    ax.set_title(f"{obj.name}: {n} states, {obj.n_actions} actions (colours)", fontsize=9)
    ax.set_aspect("equal")
    ax.axis("off")
    return fig


def _trials(obj: Any):
    from uniplan.figures.steps import plot_steps_ecdf

    n, reached = len(obj.steps), int(np.sum(obj.reached))
    title = f"{obj.world or 'trials'}: {reached} of {n} reached the goal"
    return plot_steps_ecdf(obj, label=obj.source or "steps", title=title)


def _grid_run(obj: Any):
    """The walk on the map for a 2-D grid (path, visited cells, marks); for other discrete
    worlds (lattices, automata, voxels) distinct states visited against steps."""
    problem = getattr(obj, "problem", None)
    if problem is not None and _is_grid(problem):
        from uniplan.figures.grid import plot_run

        steps = len(obj.trajectory) - 1
        return plot_run(problem, obj, path=steps <= RUN_PATH_LIMIT, title=obj.summary())
    return _visited_curve(obj)


RUN_PATH_LIMIT = 20_000
"""Longer grid walks are drawn as their visited cells only (a path would hide them)."""


def _visited_curve(obj: Any):
    import matplotlib.pyplot as plt

    traj = np.asarray(obj.trajectory, dtype=np.int64)
    first = np.zeros(traj.size, dtype=bool)
    _, idx = np.unique(traj, return_index=True)
    first[idx] = True
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot(np.arange(traj.size), np.cumsum(first), lw=1.0)
    if obj.n_states:
        ax.axhline(obj.n_states, color="0.5", ls="--", lw=0.8, label=f"{obj.n_states} states")
        ax.legend(fontsize=8, loc="lower right")
    ax.set_xlabel("steps")
    ax.set_ylabel("distinct states visited")
    ax.set_title(obj.summary(), fontsize=8)
    return fig


def _planar_run(obj: Any):
    """The run on its world (obstacles, goal, moves coloured by step size) when it knows
    its problem, as every run of :func:`uniplan.engine.run` does; else the path alone."""
    import matplotlib.pyplot as plt

    if getattr(obj, "problem", None) is not None:
        from uniplan.figures.spatial import plot_spatial_run

        return plot_spatial_run(obj.problem, obj, title=obj.summary())
    pos = np.asarray(obj.positions, dtype=float)
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    ax.plot(pos[:, 0], pos[:, 1], lw=0.5, color="#1f77b4")
    ax.plot(*pos[0], "o", color="#d62728", ms=5)
    ax.plot(*pos[-1], "o", color="#2ca02c", ms=5)
    ax.set_aspect("equal")
    ax.set_title(obj.summary(), fontsize=8)
    return fig


_DRAWERS = (
    (_is_planar_problem, _planar),
    (_is_planar_world, _planar),
    (_is_grid, _grid),
    (_is_automaton, _automaton),
    (_is_trial_set, _trials),
    (_is_planar_run, _planar_run),
    (_is_grid_run, _grid_run),
)
