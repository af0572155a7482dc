"""Figures of the bridges: the Moving AI benchmark and the OMPL side-by-side comparison.

* :func:`movingai_figure`: (a) steps of every run against the 4-connected optimum d_4
  (log-log, the line steps = d_4 for reference), coloured by map family; (b) the
  distribution of steps / d_4 per map (runs over budget counted beside the name);
* :func:`ompl_figure`: per planar world, the distribution of validity checks (OMPL) or
  steps (uniplan) to reach the goal ball, one box per method, success rate in the label.

Every function returns a matplotlib ``Figure`` and saves it when ``out`` is given.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

__all__ = ["movingai_figure", "ompl_figure"]

_FAMILY_COLOURS = {"empty": "#4c72b0", "random": "#dd8452", "maze": "#55a868", "room": "#c44e52"}


def _save(fig: Figure, out: str | Path | None) -> Figure:
    if out is not None:
        fig.savefig(out, dpi=150, bbox_inches="tight")
    return fig


def _hbox(ax: Any, data: list, **style: Any) -> dict:
    """Horizontal box plot (``orientation=`` from matplotlib 3.10, ``vert=`` before)."""
    try:
        return ax.boxplot(data, orientation="horizontal", **style)
    except TypeError:
        return ax.boxplot(data, vert=False, **style)


def _family(map_name: str) -> str:
    return map_name.split("-", 1)[0]


def movingai_figure(bench: Any, out: str | Path | None = None) -> Figure:
    """Moving AI results (a :class:`uniplan.bridges.movingai.MovingAIBench`)."""
    fig = Figure(figsize=(11.0, 4.6), layout="constrained")
    ax_runs, ax_buckets = fig.subplots(1, 2)
    for family, colour in _FAMILY_COLOURS.items():
        d4, steps = [], []
        for r in bench.results:
            if r.solvable and _family(r.scenario.map_name) == family:
                for s in r.steps:
                    if s >= 0:
                        d4.append(max(r.optimal4, 1))
                        steps.append(max(s, 1))
        if d4:
            ax_runs.scatter(d4, steps, s=8, alpha=0.6, color=colour, label=family)
    top = max([max(r.optimal4, 1) for r in bench.results if r.solvable] + [10])
    ax_runs.plot([1, top], [1, top], color="0.4", lw=0.8, ls="--", label="steps = $d_4$")
    ax_runs.set(
        xscale="log",
        yscale="log",
        xlabel="4-connected optimum $d_4$",
        ylabel="steps of the universal plan",
        title=f"(a) every run ({bench.source})",
    )
    ax_runs.legend(fontsize=8)
    names = sorted({r.scenario.map_name for r in bench.results if r.solvable})
    data, labels = [], []
    for name in names:
        ratios = [q for r in bench.results if r.scenario.map_name == name for q in r.ratios()]
        finite = [q for q in ratios if np.isfinite(q)]
        data.append(finite or [np.nan])
        failed = len(ratios) - len(finite)
        labels.append(name.removesuffix(".map") + (f" ({failed} over budget)" if failed else ""))
    box = _hbox(ax_buckets, data, widths=0.6, patch_artist=True)
    for patch, name in zip(box["boxes"], names, strict=True):
        patch.set_facecolor(_FAMILY_COLOURS.get(_family(name), "0.8"))
        patch.set_alpha(0.6)
    ax_buckets.set_yticks(range(1, len(names) + 1), labels, fontsize=7)
    ax_buckets.set(
        xscale="log", xlabel="steps / $d_4$ (runs that reached the goal)", title="(b) by map"
    )
    ax_buckets.invert_yaxis()
    return _save(fig, out)


def ompl_figure(table: dict, out: str | Path | None = None) -> Figure:
    """OMPL vs uniplan (the dict of :func:`uniplan.bridges.ompl.compare_worlds`)."""
    worlds = table["worlds"]
    ncols = min(2, len(worlds))
    nrows = -(-len(worlds) // ncols)
    fig = Figure(figsize=(6.5 * ncols, 3.6 * nrows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(nrows, ncols, squeeze=False).ravel())
    for ax in axes[len(worlds) :]:
        ax.set_visible(False)
    for k, (ax, world) in enumerate(zip(axes, worlds, strict=False)):
        methods = [row["method"] for row in world["rows"]]
        data, labels = [], []
        for row in world["rows"]:
            checks = [
                r["checks"] for r in world["runs"] if r["method"] == row["method"] and r["solved"]
            ]
            data.append(checks or [np.nan])
            labels.append(f"{row['method']}\n{row['success_rate']:.0%}")
        _hbox(ax, data, widths=0.6)
        ax.set_yticks(range(1, len(methods) + 1), labels if k % ncols == 0 else [], fontsize=7)
        ax.set(
            xscale="log",
            xlabel="validity checks (OMPL) / steps (uniplan) to the goal ball",
            title=f"{world['world']}, r = {world['goal_radius']:g}",
        )
        ax.invert_yaxis()
    return _save(fig, out)
