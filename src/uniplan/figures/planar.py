"""Figures of planar runs and studies (paper Fig. 5e/5f): obstacles, the goal ball, the
path coloured by step size, and histograms comparing plans."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg", force=False)

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import BoundaryNorm
from matplotlib.patches import Circle, Polygon, Rectangle

__all__ = ["draw_world", "plot_planar_run", "plot_trial_histogram", "plot_world"]


def draw_world(ax, world, goal=None, goal_radius=None, start=None) -> None:
    """Draw the box, the obstacles (grey), the goal ball (green) and the start (red)."""
    xmin, ymin, xmax, ymax = world.bounds
    ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=1.0))
    style = {"facecolor": "0.55", "edgecolor": "0.3", "lw": 0.5}
    for cx, cy, r in world.discs:
        ax.add_patch(Circle((cx, cy), r, **style))
    voxels = world.voxels.boxes() if getattr(world, "voxels", None) is not None else []
    for x0, y0, x1, y1 in [*world.rects, *voxels]:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, **style))
    for poly in world.polygons:
        ax.add_patch(Polygon(poly, closed=True, **style))
    if goal is not None:
        ax.add_patch(Circle(goal, goal_radius, facecolor="#2ca02c", alpha=0.5, lw=0))
        ax.plot(*goal, "o", color="#2ca02c", ms=4)
    if start is not None:
        ax.plot(*start, "o", color="#d62728", ms=5, zorder=5)
    pad = 0.02 * max(xmax - xmin, ymax - ymin)
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for spine in ax.spines.values():  # the box itself is the frame
        spine.set_visible(False)


def plot_world(world, start=None, goal=None, goal_radius=None, title=None, out=None):
    """A planar world alone: box, obstacles, goal ball X_G (green), start x_I (red).

    Returns the figure (closed after saving if ``out`` is given).
    """
    fig, ax = plt.subplots(figsize=(5, 5))
    draw_world(ax, world, goal, goal_radius, start)
    if title:
        ax.set_title(title, fontsize=9)
    return _finish(fig, out)


def plot_planar_run(problem, result, title: str | None = None, out=None, ax=None):
    """The world and the run's path, each move coloured by its step size s0 * 2^-e.

    ``result`` must have been recorded with ``record_trajectory=True``.
    """
    if result.positions is None:
        raise ValueError("plot_planar_run needs a run recorded with record_trajectory=True")
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(5.5, 5))
    draw_world(ax, problem.world, problem.goal, problem.goal_radius, problem.start)
    pos = result.positions
    if len(pos) > 1:
        exps = np.rint(np.log2(result.unit / result.step_sizes)).astype(int)
        segs = np.stack([pos[:-1], pos[1:]], axis=1)
        levels = np.arange(exps.min(), exps.max() + 2) - 0.5
        norm = BoundaryNorm(levels, plt.get_cmap("viridis").N)
        lines = LineCollection(segs, cmap="viridis", norm=norm, lw=0.8)
        lines.set_array(exps)
        ax.add_collection(lines)
        bar = (fig or ax.figure).colorbar(lines, ax=ax, fraction=0.046, pad=0.04)
        bar.set_ticks(np.arange(exps.min(), exps.max() + 1))
        bar.set_label("step exponent e (step = s0 * 2^-e)")
    status = (
        f"{result.steps:,} steps" if result.reached else f"not reached ({result.steps_taken:,})"
    )
    ax.set_title(f"{title + ': ' if title else ''}{result.plan}, {status}", fontsize=9)
    return _finish(fig or ax.figure, out)


def plot_trial_histogram(trial_sets: dict, out=None, bins: int = 40):
    """Histograms (log-spaced bins) of the steps of reached trials, one per plan."""
    fig, ax = plt.subplots(figsize=(6, 4))
    hits = {name: ts.steps[ts.reached] for name, ts in trial_sets.items()}
    nonempty = [h for h in hits.values() if h.size]
    every = np.concatenate(nonempty) if nonempty else np.array([1])
    lo, hi = max(1, int(every.min())) if every.size else 1, max(2, int(every.max()))
    edges = np.geomspace(lo, hi + 1, bins + 1)
    for name, h in hits.items():
        ts = trial_sets[name]
        label = (
            (
                f"{name}: mean {h.mean():,.1f}, min {h.min():,}, max {h.max():,} "
                f"({h.size}/{ts.reached.size})"
            )
            if h.size
            else f"{name}: none reached"
        )
        ax.hist(h, bins=edges, alpha=0.55, label=label)
    ax.set_xscale("log")
    ax.set_xlabel("steps to reach the goal ball")
    ax.set_ylabel("trials")
    ax.legend(fontsize=8)
    return _finish(fig, out)


def _finish(fig, out):
    fig.tight_layout()
    if out is not None:
        fig.savefig(Path(out), dpi=150)
        plt.close(fig)
    return fig
