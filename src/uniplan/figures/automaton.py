"""Figures of discrete worlds that are no map: an automaton as its transition graph, and
a run on any discrete world as the number of distinct states visited against steps."""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from uniplan.errors import InputError
from uniplan.figures.steps import _save

__all__ = ["AUTOMATON_LIMIT", "automaton_figure", "visited_curve"]

AUTOMATON_LIMIT = 40
"""Automata with more states are not drawn (the graph would be unreadable)."""


def automaton_figure(obj: Any, problem: Any = None, title: str | None = None, out: Any = None):
    """A small automaton as its transition graph: states on a circle, one arrow colour per
    action (self-loops, the blocked moves, are not drawn)."""
    n = obj.n_states
    if n > AUTOMATON_LIMIT:
        raise InputError(
            f"{obj.name}: automata of more than {AUTOMATON_LIMIT} states are not drawn"
        )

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
    default = f"{obj.name}: {n} states, {obj.n_actions} actions (colours)"
    ax.set_title(title if title is not None else default, fontsize=9)
    ax.set_aspect("equal")
    ax.axis("off")
    return _save(fig, out)


def visited_curve(obj: Any, title: str | None = None):
    """Distinct states visited against steps of a run recorded with its trajectory."""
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
    ax.set_title(title if title is not None else obj.summary(), fontsize=8)
    return fig
