"""The scaling-law figure: hitting times against |X| on log-log axes, with theory curves."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["passage_png", "scaling_png"]


def scaling_png(result, path: str | Path) -> Path:
    """Exact and sampled means against |X|, fitted exponents in the legend, and the
    reference curves N ln N * 2/pi (stationary hitting time of the 2-D torus) and
    N ln^2 N / pi (cover time of the 2-D torus, Dembo-Peres-Rosen-Zeitouni 2004)."""
    n = np.asarray(result.n_states, float)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    fit = result.fits["exact"]
    ax.loglog(
        n,
        result.exact,
        "ko-",
        label=f"exact i.i.d. (a = {fit.exponent:.3f} [{fit.low:.3f}, {fit.high:.3f}])",
    )
    for src, means in result.sampled.items():
        f = result.fits.get(src)
        label = src if f is None else f"{src} (a = {f.exponent:.3f} [{f.low:.3f}, {f.high:.3f}])"
        ax.loglog(n, means, "s--", alpha=0.8, label=f"{label}, {result.n_trials} trials")
    grid = np.geomspace(n.min(), n.max(), 50)
    ax.loglog(grid, 2 / np.pi * grid * np.log(grid), ":", label="(2/pi) N ln N (torus hitting)")
    ax.loglog(grid, grid * np.log(grid) ** 2 / np.pi, "-.", label="(1/pi) N ln^2 N (torus cover)")
    ax.set_xlabel("|X| (states reachable from the start)")
    ax.set_ylabel("mean steps to the goal")
    ax.set_title(f"scaling: family {result.family}")
    ax.legend(fontsize=7)
    path = Path(path)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def passage_png(result, path: str | Path) -> Path:
    """Pooled mean steps against eps on log-log axes, one curve per plan.

    Filled markers: every trial (all sources) reached the goal; open markers: some
    trials hit the budget, so the point is a lower bound; skipped widths are not drawn.
    The dotted line is the budget.
    """
    eps = np.asarray(result.eps, float)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for i, plan in enumerate(result.plans):
        means = np.asarray(result.pooled(plan), float)
        done = np.array([all(result.cells[plan][s][j].complete for s in result.sources)
                         for j in range(eps.size)])  # fmt: skip
        fit = result.fits[plan]["pooled"]
        label = plan + (" (no fit: censored)" if fit is None else
                        f" (a = {fit.exponent:.2f} [{fit.low:.2f}, {fit.high:.2f}])")  # fmt: skip
        color = f"C{i}"
        ax.loglog(eps, means, "-", color=color, alpha=0.7, label=label)
        ax.loglog(eps[done], means[done], "o", color=color)
        ax.loglog(eps[~done], means[~done], "o", color=color, mfc="none")
    ax.axhline(result.max_steps, color="k", ls=":", lw=1, label=f"budget {result.max_steps:.0e}")
    ax.invert_xaxis()
    ax.set_xlabel("passage width eps")
    ax.set_ylabel("mean steps to the goal (open: lower bound)")
    sources = ", ".join(result.sources)
    ax.set_title(f"narrow passage: {result.n_trials} trials per source ({sources})", fontsize=9)
    ax.legend(fontsize=7)
    path = Path(path)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path
