"""Sampled steps against the exact i.i.d. hitting-time law: mean, fit and equivalence.

Given a condition's trials (steps, and their hit positions ``offset + steps`` as
cluster labels, as in :mod:`uniplan.study.stats`) and the exact law of the uniform
random walk (:class:`uniplan.analysis.hitting.HittingTimes`):

* **mean**: is the exact E[tau] inside the cluster-bootstrap 95% interval of the
  sampled mean (clusters resampled, as for the reports' intervals)?
* **goodness of fit**: a Kolmogorov-Smirnov test of all trials against the exact CDF
  whose p-value uses Kish's effective sample size n_eff = n^2 / sum(c_j^2) over the
  clusters (hit positions) of sizes c_j instead of n. Trials that share a hit position
  have merged into one walk: when the members of a cluster were exact copies, the
  empirical CDF would be a cluster-weighted one with variance F(1 - F) / n_eff, so the
  Kolmogorov limit at n_eff is the right null; members whose steps differ (they started
  at different offsets) are less correlated than copies, which makes the test
  conservative. One trial per cluster is not an option: the earliest offset of a
  cluster has its largest steps (same hit position), a biased draw. The exact law is
  discrete, for which the KS p-value (``scipy.stats.kstwo``) is conservative too.
* **equivalence**: two one-sided tests (TOST, level 5% each) on the ratio
  R = sampled mean / E[tau], with the cluster bootstrap's 90% percentile interval:
  equivalent within margin d when the interval lies in [1/(1+d), 1+d]; the smallest
  such d is the *smallest margin the data support*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.engine.stats import bootstrap_means
from uniplan.errors import InputError
from uniplan.study.stats import effective_size

__all__ = ["ExactComparison", "compare_to_exact"]


@dataclass(frozen=True)
class ExactComparison:
    """One condition against the exact random walk (see the module docstring)."""

    exact_mean: float
    sample_mean: float
    ci_low: float
    ci_high: float
    ks_statistic: float
    ks_pvalue: float
    n_trials: int
    n_clusters: int
    n_effective: int
    ratio: float
    ratio_low90: float
    ratio_high90: float

    @property
    def mean_in_ci(self) -> bool:
        """Whether E[tau] lies in the sampled mean's 95% interval."""
        return self.ci_low <= self.exact_mean <= self.ci_high

    @property
    def smallest_margin(self) -> float:
        """Smallest d with the 90% ratio interval inside [1/(1+d), 1+d] (TOST at 5%)."""
        return max(self.ratio_high90 - 1.0, 1.0 / self.ratio_low90 - 1.0, 0.0)

    def equivalent(self, margin: float) -> bool:
        """TOST verdict at margin d: the ratio of means is within a factor 1+d."""
        return self.smallest_margin <= margin

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (properties included)."""
        out = dict(self.__dict__)
        out.update(mean_in_ci=self.mean_in_ci, smallest_margin=self.smallest_margin)
        return out


def _ks_discrete(sample: np.ndarray, cdf) -> float:
    """sup_t |F_n(t) - F(t)| for an integer-valued law, checked at t and t - 1."""
    values, counts = np.unique(sample, return_counts=True)
    emp = np.cumsum(counts) / sample.size
    emp_before = emp - counts / sample.size
    return float(max(np.abs(emp - cdf(values)).max(), np.abs(emp_before - cdf(values - 1)).max()))


def compare_to_exact(
    steps, hits, exact, *, cdf=None, n_boot: int = 2000, seed: int = 0
) -> ExactComparison:
    """Compare sampled ``steps`` (all reached) clustered by ``hits`` with ``exact``.

    Parameters
    ----------
    steps : array of int
        Steps to the goal of each trial (every trial reached the goal).
    hits : array
        Cluster label of each trial (its hit digit position ``offset + steps``).
    exact : HittingTimes
        The exact law (``expected_steps`` and ``cdf``).
    cdf : callable, optional
        The CDF to test against instead of ``exact.cdf`` (e.g. a distribution computed
        with a looser tolerance); ``False``: no KS test (NaN), e.g. when the law was not
        resolved within its budget.
    n_boot, seed : int
        Cluster-bootstrap resamples and seed (deterministic reports).
    """
    from scipy import stats

    steps = np.asarray(steps, dtype=np.float64)
    hits = np.asarray(hits)
    if steps.ndim != 1 or steps.size < 2 or hits.shape != steps.shape:
        raise InputError(f"steps: expected >= 2 trials with one hit label each, got {steps.size}")
    if (steps < 0).any():
        raise InputError("steps: expected reached trials only (censored trials have no steps)")
    means = bootstrap_means(steps, hits, n_boot, seed)
    lo, hi = np.percentile(means, [2.5, 97.5])
    lo90, hi90 = np.percentile(means, [5.0, 95.0]) / exact.expected_steps
    n_clusters = int(np.unique(hits).size)
    n_eff = max(1, round(effective_size(hits)))
    if cdf is False:
        d, p = math.nan, math.nan
    else:
        d = _ks_discrete(steps, exact.cdf if cdf is None else cdf)
        p = float(stats.kstwo(n_eff).sf(d))
    return ExactComparison(
        exact_mean=float(exact.expected_steps),
        sample_mean=float(steps.mean()),
        ci_low=float(lo),
        ci_high=float(hi),
        ks_statistic=d,
        ks_pvalue=p,
        n_trials=int(steps.size),
        n_clusters=n_clusters,
        n_effective=n_eff,
        ratio=float(steps.mean() / exact.expected_steps),
        ratio_low90=float(lo90),
        ratio_high90=float(hi90),
    )
