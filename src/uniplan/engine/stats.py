"""Summary statistics of a study: the numbers the paper reports, with uncertainty.

The paper reports mean, min and max of the steps over 1000 trials. We add the median,
quantiles and a percentile-bootstrap confidence interval of the mean (fixed seed, so
a summary is reproducible). Statistics are over the trials that reached the goal;
trials stopped by the budget are counted in ``n - n_reached`` and make the mean a
lower bound (``censored``).

Trials of one study are not independent: walks started at nearby offsets often come to
stand on the same state at the same digit position and are one walk from then on, so
they reach X_G at the same digit position ``offset + steps``. Given those hit positions
the interval is a *cluster* bootstrap (whole clusters of trials sharing a hit position
are resampled); with every cluster of size one it is the ordinary bootstrap.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "QUANTILES",
    "TrialSummary",
    "bootstrap_ci",
    "bootstrap_means",
    "percentile_interval",
    "summarize",
]

QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 20240601


@dataclass(frozen=True)
class TrialSummary:
    """Summary of trial step counts.

    Attributes
    ----------
    n, n_reached : int
        Number of trials, and of those that reached the goal within the budget.
    mean, median, min, max : float or int or None
        Over the reached trials (None when none reached).
    quantiles : dict
        ``{"q05": ..., "q25": ..., "q50": ..., "q75": ..., "q95": ...}`` (linear
        interpolation), over the reached trials.
    ci_low, ci_high : float or None
        Percentile bootstrap confidence interval of the mean at level ``ci_level``.
    ci_clusters : int or None
        Number of clusters resampled (distinct hit positions; None: ordinary bootstrap).
    censored : bool
        True when some trials did not reach the goal (the mean is then a lower bound).
    """

    n: int
    n_reached: int
    mean: float | None
    median: float | None
    min: int | None
    max: int | None
    quantiles: dict[str, float] = field(default_factory=dict)
    ci_low: float | None = None
    ci_high: float | None = None
    ci_level: float = 0.95
    bootstrap_resamples: int = BOOTSTRAP_RESAMPLES
    bootstrap_seed: int = BOOTSTRAP_SEED
    censored: bool = False
    ci_clusters: int | None = None

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict (``quantiles`` as a nested dict)."""
        return asdict(self)

    def __str__(self) -> str:
        if self.n_reached == 0:
            return f"0 of {self.n} trials reached the goal"
        over = "" if self.ci_clusters is None else f" over {self.ci_clusters:,} hit positions"
        text = (
            f"{self.n_reached} of {self.n} trials reached the goal; steps mean "
            f"{self.mean:,.1f} ({self.ci_level:.0%} CI {self.ci_low:,.1f}..{self.ci_high:,.1f}"
            f"{over}), median {self.median:,.1f}, min {self.min:,}, max {self.max:,}"
        )
        return text + (" (censored: mean is a lower bound)" if self.censored else "")


def bootstrap_means(
    values: np.ndarray,
    clusters: np.ndarray | None = None,
    n_boot: int = BOOTSTRAP_RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
) -> np.ndarray:
    """The ``n_boot`` (cluster) bootstrap resample means of ``values``, deterministic.

    Whole clusters are resampled (``clusters[i]`` labels the cluster of ``values[i]``;
    default: each value its own); a resample's mean is its sum over its count. Empty
    for no values; the mean repeated for a single cluster.
    """
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0:
        return np.empty(0)
    if clusters is None:
        clusters = np.arange(values.size)
    _, label = np.unique(np.asarray(clusters), return_inverse=True)
    sums = np.bincount(label, weights=values)
    counts = np.bincount(label).astype(np.float64)
    k = sums.size
    if k == 1:
        return np.full(n_boot, float(values.mean()))
    rng = np.random.default_rng(seed)
    means = np.empty(n_boot)
    block = max(1, 2_000_000 // k)  # resamples per chunk: memory stays small
    for lo in range(0, n_boot, block):
        hi = min(n_boot, lo + block)
        idx = rng.integers(0, k, size=(hi - lo, k))
        means[lo:hi] = sums[idx].sum(axis=1) / counts[idx].sum(axis=1)
    return means


def bootstrap_ci(
    values: np.ndarray,
    clusters: np.ndarray | None = None,
    level: float = 0.95,
    n_boot: int = BOOTSTRAP_RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
) -> tuple[float, float]:
    """Percentile (cluster) bootstrap interval of the mean, deterministic for a seed.

    Parameters
    ----------
    values : array of float
        The observations (e.g. steps of the reached trials).
    clusters : array, optional
        ``clusters[i]`` labels the cluster of ``values[i]`` (default: each value its own).
        Whole clusters are resampled (:func:`bootstrap_means`).
    level, n_boot, seed : float, int, int
        Confidence level, number of resamples and seed of the resampling.

    Returns
    -------
    (low, high) : tuple of float
        NaN for no values; the mean twice for a single cluster.
    """
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0:
        return float("nan"), float("nan")
    return percentile_interval(bootstrap_means(values, clusters, n_boot, seed), level)


def percentile_interval(means: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    """The central ``level`` percentile interval of bootstrap resample ``means``."""
    alpha = (1.0 - level) / 2.0
    low, high = np.quantile(means, [alpha, 1.0 - alpha])
    return float(low), float(high)


def summarize(
    steps: np.ndarray,
    reached: np.ndarray,
    level: float = 0.95,
    resamples: int = BOOTSTRAP_RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
    hits: np.ndarray | None = None,
) -> TrialSummary:
    """The :class:`TrialSummary` of per-trial ``steps`` (ignored where not ``reached``).

    ``hits`` (optional, per trial): the digit position ``offset + steps`` at which each
    trial reached X_G; trials sharing one are a cluster of the bootstrap (see above).
    """
    steps = np.asarray(steps, dtype=np.int64)
    reached = np.asarray(reached, dtype=bool)
    n = int(steps.size)
    done = steps[reached].astype(np.float64)
    k = int(done.size)
    if k == 0:
        return TrialSummary(
            n=n,
            n_reached=0,
            mean=None,
            median=None,
            min=None,
            max=None,
            censored=n > 0,
            ci_level=level,
            bootstrap_resamples=resamples,
            bootstrap_seed=seed,
        )
    qs = np.quantile(done, QUANTILES)
    quantiles = {f"q{round(q * 100):02d}": float(v) for q, v in zip(QUANTILES, qs, strict=True)}
    clusters = None if hits is None else np.asarray(hits, dtype=np.int64)[reached]
    low, high = bootstrap_ci(done, clusters, level, resamples, seed)
    return TrialSummary(
        n=n,
        n_reached=k,
        mean=float(done.mean()),
        median=float(np.median(done)),
        min=int(done.min()),
        max=int(done.max()),
        quantiles=quantiles,
        ci_low=low,
        ci_high=high,
        ci_level=level,
        bootstrap_resamples=resamples,
        bootstrap_seed=seed,
        censored=k < n,
        ci_clusters=None if clusters is None else int(np.unique(clusters).size),
    )
