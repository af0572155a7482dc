"""Sampled steps against the exact i.i.d. hitting-time law: mean, fit and equivalence.

Given a condition's trials (steps and digit windows [offset, end)) and the exact law of
the uniform random walk (:class:`uniplan.analysis.hitting.HittingTimes`), everything is
computed over the trials whose digit windows do not overlap
(:func:`uniplan.engine.stats.disjoint_windows`): under i.i.d. digits they are exactly
i.i.d. draws of the law of tau (the start of each is a stopping time of the digits), so

* **mean**: is the exact E[tau] inside their log-scale t 95% interval?
* **goodness of fit**: a Kolmogorov-Smirnov test of those k trials (but a length-biased
  last one, :func:`_ks_sample`) against the exact CDF, with the p-value of i.i.d. draws
  (``scipy.stats.kstwo``; its size is measured in docs/baselines.md). All trials
  at once admit no such null: overlapping trials are dependent, and the old test that
  used all of them at Kish's n_eff never rejected at 5% in 300 null replicates.
* **equivalence**: two one-sided tests (TOST, level 2.5% each, as the claims'; see
  :data:`uniplan.study.stats.VERDICT_LEVEL`) on the ratio R = E_sampled / E[tau] with the
  95% log-scale t interval: equivalent within margin d when the interval
  lies in [1/(1+d), 1+d]; the smallest such d is the *smallest margin the data support*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.engine.stats import independent_sample, mean_interval, ratio_interval
from uniplan.errors import InputError

__all__ = ["ExactComparison", "compare_to_exact"]


@dataclass(frozen=True)
class ExactComparison:
    """One condition against the exact random walk (see the module docstring)."""

    exact_mean: float
    sample_mean: float
    independent_mean: float
    ci_low: float
    ci_high: float
    ks_statistic: float
    ks_pvalue: float
    n_trials: int
    n_clusters: int
    n_effective: int
    ratio: float
    ratio_low: float
    ratio_high: float

    @property
    def mean_in_ci(self) -> bool:
        """Whether E[tau] lies in the 95% interval of the independent trials' mean."""
        return self.ci_low <= self.exact_mean <= self.ci_high

    @property
    def smallest_margin(self) -> float:
        """Smallest d with the 95% ratio interval inside [1/(1+d), 1+d] (TOST, 2.5% a side)."""
        return max(self.ratio_high - 1.0, 1.0 / self.ratio_low - 1.0, 0.0)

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


def _ks_sample(sample, starts: np.ndarray) -> np.ndarray:
    """The kept trials the KS test uses: all but a last kept trial that is not the
    study's last trial. That one was kept last because its window reaches past the last
    offset, which favours a long trial (the inspection paradox); it is left out of the
    fit (a KS size of 8% instead of 5% at about 11 kept trials otherwise)."""
    values = sample.values
    if sample.n and starts[sample.indices[-1]] != starts.max():
        values = values[:-1]
    return values


def compare_to_exact(steps, starts, ends, exact, *, cdf=None) -> ExactComparison:
    """Compare sampled ``steps`` (all reached) with digit windows [starts, ends) with ``exact``.

    Parameters
    ----------
    steps : array of int
        Steps to the goal of each trial (every trial reached the goal).
    starts, ends : array of int
        Each trial's digit window (its offset, and the digit after its last one).
    exact : HittingTimes
        The exact law (``expected_steps`` and ``cdf``).
    cdf : callable, optional
        The CDF to test against instead of ``exact.cdf`` (e.g. a distribution computed
        with a looser tolerance); ``False``: no KS test (NaN), e.g. when the law was not
        resolved within its budget.
    """
    from scipy import stats

    steps = np.asarray(steps, dtype=np.float64)
    starts, ends = np.asarray(starts), np.asarray(ends)
    if steps.ndim != 1 or steps.size < 2 or starts.shape != steps.shape != ends.shape:
        raise InputError(f"steps: expected >= 2 trials with one window each, got {steps.size}")
    if (steps < 0).any():
        raise InputError("steps: expected reached trials only (censored trials have no steps)")
    sample = independent_sample(steps, starts, ends)
    lo, hi = mean_interval(sample, 0.95)
    lo_r, hi_r = ratio_interval(sample, float(exact.expected_steps), 0.95)
    tested = _ks_sample(sample, starts)
    if cdf is False or tested.size < 2:
        d, p = math.nan, math.nan
    else:
        d = _ks_discrete(tested, exact.cdf if cdf is None else cdf)
        p = float(stats.kstwo(tested.size).sf(d))
    return ExactComparison(
        exact_mean=float(exact.expected_steps),
        sample_mean=float(steps.mean()),
        independent_mean=sample.mean,
        ci_low=float(lo),
        ci_high=float(hi),
        ks_statistic=d,
        ks_pvalue=p,
        n_trials=int(steps.size),
        n_clusters=int(np.unique(ends).size),
        n_effective=sample.n,
        ratio=float(sample.mean / exact.expected_steps),
        ratio_low=float(lo_r),
        ratio_high=float(hi_r),
    )
