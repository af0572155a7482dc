"""Figures of the theory tools: learning curves, certificates, digit statistics.

* :func:`plot_learning`: best recorded plan length vs steps (Section 5), with the BFS
  optimum as a dashed line;
* :func:`plot_sync`: |X . w_1..w_i| against i (how a synchronizing word collapses X);
* :func:`plot_certificate`: hitting time of X_G from every start, drawn on the grid;
* :func:`plot_digit_stats`: one source's word-frequency deviations, chi-square p-values
  and run lengths;
* :func:`compare_digit_stats`: several sources side by side (richness profile,
  largest k-word frequency deviation, chi-square p-value).

Each function saves the figure to ``out`` and returns the path (the figure is closed).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

__all__ = [
    "compare_digit_stats",
    "plot_certificate",
    "plot_digit_stats",
    "plot_learning",
    "plot_sync",
]


def _save(fig, out: str | Path) -> Path:
    path = Path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_learning(result: Any, out: str | Path) -> Path:
    """Best recorded plan length vs steps, from a :class:`~uniplan.analysis.LearnResult`."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    if result.history:
        steps = [s for s, _ in result.history] + [result.max_steps]
        lengths = [n for _, n in result.history] + [result.history[-1][1]]
        ax.step(steps, lengths, where="post", color="tab:blue", label="best recorded plan")
        ax.plot(steps[:-1], lengths[:-1], "o", color="tab:blue", ms=4)
    ax.axhline(result.optimal_length, ls="--", color="tab:green", label="optimum (BFS)")
    if result.found_optimal_at:
        ax.axvline(result.found_optimal_at, ls=":", color="tab:red", label="optimum learned")
    ax.set_xscale("log")
    ax.set_xlabel("step")
    ax.set_ylabel("plan length")
    ax.set_title(
        f"Learning an optimal plan ({result.meta.get('source')}, {result.meta.get('world')})"
    )
    ax.legend()
    return _save(fig, out)


def plot_certificate(cert: Any, world: Any, out: str | Path) -> Path:
    """Hitting time of X_G from every start, as an image over a 2-D grid world."""
    image = np.full(world.free.shape, np.nan)
    cells = world.cells()
    hit = cert.hit.astype(float)
    hit[hit < 0] = np.nan
    image[cells[:, 1], cells[:, 0]] = hit
    fig, ax = plt.subplots(figsize=(6.0, 5.0))
    # blocked cells (and starts that never hit) in dark gray
    cmap = plt.get_cmap("viridis").with_extremes(bad="0.25")
    shown = ax.imshow(np.ma.masked_invalid(image), cmap=cmap, interpolation="nearest")
    fig.colorbar(shown, ax=ax, label="hitting time (steps)")
    ws = cert.to_json()["worst_start"]
    ax.plot(ws[0], ws[1], "rx", ms=10, label="worst start")
    data = cert.to_json()
    mean = "-" if data["mean_hit"] is None else f"{data['mean_hit']:.0f}"
    ax.set_title(
        f"hitting time of X_G from every start ({data['source']}, N = {cert.length:,})\n"
        f"universal: {cert.universal}, worst {data['worst_hit']}, mean {mean}",
        fontsize=9,
    )
    ax.legend(loc="lower right")
    return _save(fig, out)


def plot_sync(results: Sequence[Any], sizes: Sequence[np.ndarray], out: str | Path) -> Path:
    """|X . w_1..w_i| against i for synchronizing words (one curve per result)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for result, size in zip(results, sizes, strict=True):
        ax.semilogy(
            np.arange(size.size), size, label=f"{result.method.value} (|w| = {result.length})"
        )
    ax.set_xlabel("prefix length i")
    ax.set_ylabel("|X . w_1..w_i|")
    name = results[0].world_name if results else ""
    n = results[0].n_states if results else 0
    ax.set_title(f"Collapse of X under synchronizing words ({name}, |X| = {n})", fontsize=10)
    ax.legend()
    return _save(fig, out)


def plot_digit_stats(stats: Any, out: str | Path) -> Path:
    """One source: frequency deviations per k, p-values and run-length histogram."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    ks = [w.k for w in stats.words]
    axes[0].bar(ks, [w.max_rel_dev for w in stats.words], color="tab:blue")
    axes[0].set_xlabel("k")
    axes[0].set_ylabel("max |count/expected - 1|")
    axes[0].set_title("largest k-word frequency deviation")
    axes[1].bar(ks, [max(w.p_value, 1e-300) for w in stats.words], color="tab:orange")
    axes[1].set_yscale("log")
    axes[1].axhline(0.01, ls="--", color="gray")
    axes[1].set_xlabel("k")
    axes[1].set_title("chi-square p-value (disjoint k-blocks)")
    ell = np.arange(1, stats.runs.histogram.size + 1)
    axes[2].semilogy(ell, np.maximum(stats.runs.histogram, 0.5), "o-", label="observed")
    axes[2].semilogy(ell, stats.runs.expected_histogram, "--", label="i.i.d. uniform")
    axes[2].set_xlabel("run length")
    axes[2].set_title("runs of equal digits")
    axes[2].legend()
    fig.suptitle(f"{stats.source}, base {stats.base}, {stats.count:,} digits from {stats.offset}")
    return _save(fig, out)


def compare_digit_stats(all_stats: Sequence[Any], out: str | Path) -> Path:
    """Sources side by side: richness profile, frequency deviation and p-value per k."""
    fig, axes = plt.subplots(1, 4, figsize=(19, 4.6))
    for stats in all_stats:
        ks = [w.k for w in stats.words]
        rich = [np.nan if w.complete_at is None else w.complete_at for w in stats.words]
        axes[0].semilogy(ks, rich, "o-", label=stats.source)
        axes[1].semilogy(ks, [w.max_rel_dev for w in stats.words], "o-", label=stats.source)
        axes[2].semilogy(
            ks, [max(w.p_value, 1e-300) for w in stats.words], "o-", label=stats.source
        )
    base = all_stats[0].base if all_stats else 4
    ks = np.arange(1, 1 + max((len(s.words) for s in all_stats), default=1))
    axes[0].semilogy(
        ks, ks * base**ks * np.log(base) * 1.0, "k:", label="b^k ln b^k (coupon collector)"
    )
    axes[0].set_title("richness: digits until all b^k words seen", fontsize=10)
    axes[1].set_title("max relative k-word frequency deviation", fontsize=10)
    axes[2].set_title("chi-square p-value, disjoint k-blocks\n(floored at 1e-300)", fontsize=10)
    axes[2].axhline(0.01, ls="--", color="gray")
    for ax in axes[:3]:
        ax.set_xlabel("k")
    axes[0].legend(fontsize=8)
    drifts = [(s.source, s.drift.rms_ratio) for s in all_stats if s.drift is not None]
    if drifts:
        axes[3].bar([d[0] for d in drifts], [d[1] for d in drifts], color="tab:purple")
        axes[3].axhline(1.0, ls="--", color="gray")
        axes[3].set_title(
            f"walk drift: RMS displacement / sqrt(W), W = {all_stats[0].drift.window}"
        )
        axes[3].tick_params(axis="x", rotation=45)
    n = all_stats[0].count if all_stats else 0
    fig.suptitle(f"Digit statistics, base {base}, {n:,} digits per source")
    fig.tight_layout()
    return _save(fig, out)
