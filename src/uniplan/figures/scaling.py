"""The scaling-law figure: hitting times against |X| on log-log axes, with theory curves."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

__all__ = ["passage_png", "scaling_png"]


def _label(name: str, fit) -> str:
    return (
        name if fit is None else f"{name} (a = {fit.exponent:.2f} [{fit.low:.2f}, {fit.high:.2f}])"
    )


def scaling_png(result, path: str | Path) -> Path:
    """Hitting (and cover) times against |X| on log-log axes, with the theory lines.

    Solid black: the exact E[tau] of uniform i.i.d. digits; dashed: sampled hitting
    means; with cover times, dash-dotted triangles for the sampled cover means, a grey
    band between the Matthews lower and upper bounds of the i.i.d. walk's expected cover
    time, and the Aleliunas et al. bound d N (N - 1). References, not fits: (1/pi) N ln N
    (stationary hitting time of the 2-D torus; a box is about 4x it, see
    docs/baselines.md) and N ln^2 N / pi (cover time of the 2-D torus,
    Dembo-Peres-Rosen-Zeitouni 2004); the worlds are boxes with walls, not tori.
    """
    n = np.asarray(result.n_states, float)
    fig, ax = plt.subplots(figsize=(7.2, 5.4))
    ax.loglog(n, result.exact, "ko-", label=_label("hit: exact i.i.d.", result.fits["exact"]))
    for i, (src, means) in enumerate(result.sampled.items()):
        ax.loglog(n, means, "s--", color=f"C{i}", alpha=0.8,
                  label=_label(f"hit: {src}", result.fits.get(src)))  # fmt: skip
    for i, (src, means) in enumerate(result.cover.items()):
        ax.loglog(n, means, "^-.", color=f"C{i}",
                  label=_label(f"cover: {src}", result.cover_fits.get(src)))  # fmt: skip
    if result.bounds:
        lo = np.array([np.nan if v is None else v for v in result.bound_series("matthews_lower")])
        hi = np.array([np.nan if v is None else v for v in result.bound_series("matthews_upper")])
        ok = np.isfinite(lo) & np.isfinite(hi)
        if ok.any():
            ax.fill_between(n[ok], lo[ok], hi[ok], color="0.6", alpha=0.35,
                            label="cover: Matthews bounds (i.i.d.)")  # fmt: skip
        alel = np.array([np.nan if v is None else v for v in result.bound_series("aleliunas")])
        if np.isfinite(alel).any():
            d = result.bounds[0].degree
            ax.loglog(n, alel, "k:", lw=1, label=f"cover <= 2|E|(|V|-1) = {d} N (N-1) (Aleliunas)")
    grid = np.geomspace(n.min(), n.max(), 50)
    ax.loglog(grid, grid * np.log(grid) / np.pi, ":", color="C5",
              label="(1/pi) N ln N (2-D torus, stationary hitting)")  # fmt: skip
    ax.loglog(grid, grid * np.log(grid) ** 2 / np.pi, "-.", color="C6",
              label="(1/pi) N ln^2 N (2-D torus cover, DPRZ 2004)")  # fmt: skip
    ax.set_xlabel("|X| = N (states reachable from the start)")
    ax.set_ylabel("mean steps (hit: to the goal; cover: to visit all of X)")
    ax.set_title(f"scaling: family {result.family}, {result.n_trials} trials per source")
    ax.legend(fontsize=6.5)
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
