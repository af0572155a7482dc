"""The figure of ``uniplan learn`` on a continuous world: the best path length found so far.

Left: best length against steps (log x), the optimum as a line (its bracket, when the
world has discs, as a band). Right, with an OMPL comparison: best length against
collision checks for uniplan and for OMPL's RRT* and Informed RRT* (median over seeds).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt

from uniplan.figures.theory import _save

__all__ = ["plot_path_learning"]


def _curve(ax, xs, ys, **style) -> None:
    pts = [(x, y) for x, y in zip(xs, ys, strict=True) if y is not None]
    if pts:
        ax.step(*zip(*pts, strict=True), where="post", **style)


def _optimum(ax, data: dict[str, Any]) -> None:
    best, lower = data.get("optimal_length"), data.get("optimal_lower")
    if best is None:
        return
    method = (data.get("optimum") or {}).get("method", "optimum")
    label = "optimum (visibility graph)" if method.startswith("visibility") else "fine reference"
    ax.axhline(best, ls="--", color="tab:green", label=label)
    if lower is not None and lower < best:
        ax.axhspan(lower, best, color="tab:green", alpha=0.2, lw=0)


def plot_path_learning(data: dict[str, Any], out: str | Path) -> Path:
    """Draw the JSON of ``uniplan learn`` on a continuous world (``history``, ``optimal_length``,
    ``optimal_lower``, ``ompl``) and save it to ``out``."""
    history = data["history"]
    ompl = data.get("ompl") or {}
    fig, axes = plt.subplots(1, 2 if ompl else 1, figsize=(11.5 if ompl else 6.4, 4.0))
    axes = list(axes) if ompl else [axes]
    steps = [h["steps"] for h in history]
    lengths = [h["best_length"] for h in history]
    _curve(axes[0], steps, lengths, color="tab:blue", label=f"uniplan {data.get('plan', '')}")
    _optimum(axes[0], data)
    axes[0].set_xlabel("steps of the plan")
    axes[0].set_title(f"{data.get('world', '')}: shortest path found so far", fontsize=9)
    if ompl:
        checks = [h["checks"] for h in history]
        _curve(axes[1], checks, lengths, color="tab:blue", label="uniplan")
        for (planner, curve), color in zip(ompl.items(), ("tab:orange", "tab:red"), strict=False):
            xs = [c["checks"] for c in curve]
            ys = [c["best_length"] for c in curve]
            axes[1].plot(xs, ys, "o-", color=color, ms=4, label=f"OMPL {planner}")
        _optimum(axes[1], data)
        axes[1].set_xlabel("collision checks")
        axes[1].set_title("at equal collision checks", fontsize=9)
    for ax in axes:
        ax.set_xscale("log")
        ax.set_ylabel("path length")
        ax.legend(fontsize=8)
    return _save(fig, out)
