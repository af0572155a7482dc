"""Figures of study reports: a typical run drawn as in the paper's Figure 5, and the
distribution of steps to the goal of each condition beside the paper's mean.

Only :mod:`uniplan.figures` imports matplotlib; this module uses the non-interactive
Agg backend and returns PNG bytes so reports can embed them.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["ompl_png", "png_bytes", "run_png", "steps_ecdf_png"]


def png_bytes(fig, dpi: int = 110) -> bytes:
    """Render a figure to PNG bytes and close it."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def run_png(problem, result, title: str) -> bytes:
    """The drawing of one run for any kind of problem, as the one figure router draws it
    (:func:`uniplan.figures.dispatch.run_figure`: a grid run as in Figure 5a-d, a
    continuous one as in Figure 5e-f)."""
    from uniplan.figures.dispatch import run_figure

    return png_bytes(run_figure(problem, result, title))


def steps_ecdf_png(
    groups: Sequence[tuple[str, np.ndarray, int]],
    paper_mean: float | None = None,
    title: str = "",
    exact: tuple[np.ndarray, np.ndarray] | None = None,
    exact_mean: float | None = None,
) -> bytes:
    """Empirical CDF of steps to the goal per condition (log x), beside the paper's mean.

    ``groups``: (label, steps of reached trials, number of trials) per condition; each
    curve ends at the share of trials that reached the goal. The curves are drawn by
    :func:`uniplan.figures.grid.compare_sources` (legend: mean of the reached trials and
    how many missed). ``exact``: (steps t, P(tau <= t)) of the exact i.i.d. law, drawn
    in black, with ``exact_mean`` as a dotted line.
    """
    from uniplan.figures.grid import compare_sources

    fig, ax = plt.subplots(figsize=(6.0, 3.4))
    if paper_mean:
        ax.axvline(paper_mean, color="k", ls="--", lw=0.8, label="paper's mean")
    studies = {}
    for label, steps, n_total in groups:
        steps = np.asarray(steps, dtype=np.int64)
        missed = np.full(n_total - steps.size, -1, dtype=np.int64)  # -1: not reached
        studies[label] = np.concatenate([steps, missed])
    if exact is not None:
        ax.plot(exact[0], exact[1], color="k", lw=1.6, label="exact i.i.d. law", zorder=5)
    if exact_mean is not None:
        ax.axvline(exact_mean, color="k", ls=":", lw=0.9, label=f"exact mean {exact_mean:,.0f}")
    compare_sources(studies, ax=ax, title=title)
    reached = [np.asarray(s)[np.asarray(s) > 0] for _, s, _ in groups]
    reached = [s for s in reached if s.size]
    if reached:  # the axis spans the data (not 10^0 when every trial took 10^4 steps)
        low = min(float(s.min()) for s in reached)
        high = max([float(s.max()) for s in reached] + [exact_mean or 0.0, paper_mean or 0.0])
        ax.set_xlim(max(low / 1.5, 0.5), high * 1.5)
    return png_bytes(fig)


def ompl_png(table: dict) -> bytes:
    """:func:`uniplan.figures.bridges.ompl_figure` (OMPL vs blind plans) as PNG bytes."""
    from uniplan.figures.bridges import ompl_figure

    return png_bytes(ompl_figure(table))
