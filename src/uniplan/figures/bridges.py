"""Figures of the bridges: Moving AI, MiniGrid and the OMPL side-by-side comparison.

* :func:`movingai_figure`: (a) steps of every run against the 4-connected optimum d_4
  (log-log, the line steps = d_4 for reference), coloured by map family; (b) the
  distribution of steps / d_4 per map (runs over budget counted beside the name);
* :func:`minigrid_figure`: steps to the goal per MiniGrid env (log scale): the universal
  plan through MiniGrid's native actions, the uniform random policies (over the same
  native actions and MiniGrid's usual one over all 7 actions), and the plan with
  absolute moves; one dot per trial, a bar at the median, failed trials at the right;
* :func:`ompl_figure`: per planar world, the distribution of validity checks (OMPL) or
  steps (uniplan) to reach the goal ball, one box per method, success rate in the label.

Every function returns a matplotlib ``Figure`` and saves it when ``out`` is given.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

__all__ = ["minigrid_figure", "movingai_figure", "ompl_figure"]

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


#: (report attribute, label, colour) of the series of :func:`minigrid_figure`.
_MINIGRID_SERIES = (
    ("plan_native", "universal plan, native actions", "#4c72b0"),
    ("random_native", "random policy, native actions", "#8c8c8c"),
    ("random_full", "MiniGrid random policy (7 actions)", "#dd8452"),
    ("plan_absolute", "universal plan, absolute moves", "#55a868"),
)


def minigrid_figure(reports: Any, out: str | Path | None = None) -> Figure:
    """Steps to the goal per env (:class:`uniplan.bridges.minigrid_bench.MiniGridReport`).

    Trials that did not reach the goal (died on lava, or over budget) are drawn as one
    cross per series beyond the largest finite count, right of a dotted line, with
    their number beside it.
    """
    ok = [r for r in reports if r.status == "ok"]
    finite = [
        s for r in ok for attr, _, _ in _MINIGRID_SERIES for s in getattr(r, attr) if s is not None
    ]
    failed_at = 3.0 * max([*finite, 10])
    fig = Figure(figsize=(8.0, 1.2 + 0.55 * max(len(ok), 1)), layout="constrained")
    ax = fig.subplots()
    shift = np.linspace(-0.27, 0.27, len(_MINIGRID_SERIES))
    for (attr, label, colour), dy in zip(_MINIGRID_SERIES, shift, strict=True):
        for row, report in enumerate(ok):
            steps = getattr(report, attr)
            y = row + dy
            done = [max(s, 1) for s in steps if s is not None]
            ax.scatter(done, [y] * len(done), s=14, color=colour, alpha=0.7, lw=0,
                       label=label if row == 0 else None)  # fmt: skip
            missed = len(steps) - len(done)
            if missed:
                ax.scatter([failed_at], [y], marker="x", s=18, color=colour)
                ax.text(failed_at * 1.25, y, f"{missed}", va="center", fontsize=6, color=colour)
            if done and len(done) * 2 > len(steps):
                median = float(np.median([s if s is not None else np.inf for s in steps]))
                ax.plot([median] * 2, [y - 0.09, y + 0.09], color=colour, lw=2.2)
    ax.axvline(failed_at / 1.7, color="0.5", lw=0.8, ls=":")
    ax.text(failed_at, -0.75, "not\nreached", ha="center", va="top", fontsize=7)
    ax.set_yticks(range(len(ok)), [r.env_id.removeprefix("MiniGrid-") for r in ok], fontsize=8)
    ax.set_xlim(min([*finite, failed_at]) / 2, failed_at * 2.2)
    ax.set_ylim(len(ok) - 0.5, -0.8)
    skipped = len(reports) - len(ok)
    ax.set(
        xscale="log",
        xlabel="steps to the goal (one dot per trial, bar: median)",
        title="MiniGrid: universal plan vs random policies"
        + (f" ({skipped} env(s) skipped)" if skipped else ""),
    )
    if ok:
        fig.legend(fontsize=7, loc="outside lower center", ncol=2)
    return _save(fig, out)
