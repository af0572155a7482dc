"""Summary statistics of a study: the numbers the paper reports, with calibrated intervals.

The paper reports the mean, min and max of the steps over 1000 trials. We add the median,
quantiles and a confidence interval of the expected steps E[tau]. Trials stopped by the
budget are counted at the budget and make the mean a lower bound (``censored``).

Why the interval is not taken over all trials
---------------------------------------------
Trial i reads the digits alpha_(o_i), alpha_(o_i + 1), ... up to the digit at which it
reaches X_G, its *window* [o_i, e_i). Trials whose windows overlap are driven by the same
digits: walks from nearby offsets often come to stand on the same state at the same digit
and are one walk from then on, and even walks that never merge read the same digits.
Their steps are correlated, with a correlation that stays large over many trials when the
spacing is small against E[tau], and the distribution of the mean over all trials is
heavily skewed (one long walk carries every trial started inside its window). Intervals
built on all trials (a bootstrap clustered by hit position, batch means, a Newey-West
variance, with data-chosen block lengths) were measured to cover E[tau] in only 80-90%
of i.i.d. replicate studies at the paper's spacing (docs/baselines.md, "Calibration").

The disjoint-window interval
----------------------------
Walk the trials in offset order and keep a trial when its window starts at or after the
end of the last kept trial's window (:func:`disjoint_windows`). Whether trial j is kept
is decided by the digits before o_j (the kept trials before it ended there), so the start
of every kept trial is a stopping time of the digit sequence. With i.i.d. digits the
digits from a stopping time on are independent of those before it and have the same law
(the strong Markov property of an i.i.d. sequence), so the kept trials' steps are
*exactly* i.i.d. draws from the law of tau, whatever the spacing and whatever the world.
Their mean estimates E[tau] without dependence; the interval is a Student-t interval on
the log scale, ``m exp(se^2 / 2 +- t_(k-1) se)`` with se = s / (m sqrt k) over the k kept
trials (mean m, standard deviation s; the se^2 / 2 corrects the bias of log m): hitting
times are right-skewed with a coefficient of variation near 1, for which the log scale
is close to the exact chi-square interval of an exponential mean. Replicate studies with
i.i.d. digits (``benchmarks/bench_calibration.py``) measure its coverage at 0.93-0.97
from spacing 0.05 E to 5 E. The point estimate printed
as ``mean`` stays the mean over all trials (the paper's number); ``ci_mean`` is the mean
of the kept trials, at the centre of the interval on the log scale.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "CI_METHOD",
    "QUANTILES",
    "IndependentSample",
    "TrialSummary",
    "disjoint_windows",
    "independent_sample",
    "mean_interval",
    "ratio_interval",
    "summarize",
]

QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
CI_METHOD = "disjoint digit windows, log-scale t"


@dataclass(frozen=True)
class IndependentSample:
    """The trials with disjoint digit windows of a study: i.i.d. under i.i.d. digits.

    Attributes
    ----------
    values : numpy.ndarray
        Their steps (censored trials at the budget), in offset order.
    indices : numpy.ndarray
        Their positions in the study's trial arrays.
    """

    values: np.ndarray
    indices: np.ndarray

    @property
    def n(self) -> int:
        """k, the number of independent trials."""
        return int(self.values.size)

    @property
    def mean(self) -> float:
        """Their mean (NaN for none)."""
        return float(self.values.mean()) if self.n else math.nan

    @property
    def log_se(self) -> float:
        """Standard error of log(mean): ``s / (m sqrt k)``; infinite below two trials."""
        if self.n < 2 or not self.mean > 0:
            return math.inf if self.n < 2 else 0.0
        return float(self.values.std(ddof=1)) / (self.mean * math.sqrt(self.n))

    @property
    def df(self) -> int:
        """Degrees of freedom of the t quantile, k - 1."""
        return max(self.n - 1, 0)


def _t_quantile(q: float, df: float) -> float:
    from scipy import stats  # imported on first use: scipy.stats takes ~0.5 s to import

    return float(stats.t.ppf(q, df))


def disjoint_windows(starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Indices of the trials kept by the greedy disjoint-window rule, in start order.

    Parameters
    ----------
    starts, ends : array of int
        Trial i read the digits [starts[i], ends[i]).

    Returns
    -------
    numpy.ndarray of int
        Trial j is kept when ``starts[j]`` is at or after the end of the last kept window
        (ties in ``starts``: the earlier index first). The first trial is always kept.
    """
    starts = np.asarray(starts, dtype=np.int64)
    ends = np.asarray(ends, dtype=np.int64)
    order = np.argsort(starts, kind="stable")
    kept: list[int] = []
    end = None
    for i in order.tolist():
        if end is None or starts[i] >= end:
            kept.append(i)
            end = int(ends[i])
    return np.asarray(kept, dtype=np.int64)


def independent_sample(values: np.ndarray, starts: np.ndarray, ends: np.ndarray):
    """The :class:`IndependentSample` of per-trial ``values`` with windows [starts, ends)."""
    idx = disjoint_windows(starts, ends)
    return IndependentSample(np.asarray(values, dtype=np.float64)[idx], idx)


def mean_interval(sample: IndependentSample, level: float = 0.95) -> tuple[float, float]:
    """The log-scale t interval ``m exp(se^2 / 2 +- t se)``, se = s / (m sqrt k), of E[tau].

    The centre ``log m + se^2 / 2`` corrects the second-order bias of log m
    (E log m = log E - cv^2 / (2k) + ...). NaN for fewer than two trials; ``(0, 0)``
    when every value is 0.
    """
    se = sample.log_se
    if math.isinf(se):
        return math.nan, math.nan
    half = float(_t_quantile(0.5 + level / 2, sample.df)) * se
    centre = sample.mean * math.exp(se * se / 2)
    return centre * math.exp(-half), centre * math.exp(half)


def ratio_interval(
    a: IndependentSample, b: IndependentSample | float, level: float
) -> tuple[float, float]:
    """Interval of the ratio E_A / E_B of two independent conditions (or B exact).

    On the log scale ``log(m_A / m_B) + (se_A^2 - se_B^2) / 2 +- t_nu sqrt(se_A^2 +
    se_B^2)`` (the centre bias-corrected as in :func:`mean_interval`) with Welch-
    Satterthwaite degrees of freedom ``nu`` (B given as a float: its exact mean, se 0).
    NaN when a side has fewer than two trials.
    """
    exact = not isinstance(b, IndependentSample)
    sb, db = (0.0, math.inf) if exact else (b.log_se, b.df)
    mb = float(b) if exact else b.mean
    sa = a.log_se
    if math.isinf(sa) or math.isinf(sb) or not (a.mean > 0 and mb > 0):
        return math.nan, math.nan
    var = sa**2 + sb**2
    if var == 0:
        return a.mean / mb, a.mean / mb
    nu = var**2 / (sa**4 / a.df + (0.0 if exact else sb**4 / db))
    half = float(_t_quantile(0.5 + level / 2, nu)) * math.sqrt(var)
    centre = math.log(a.mean / mb) + (sa**2 - sb**2) / 2
    return math.exp(centre - half), math.exp(centre + half)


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
        Confidence interval of E[tau] at level ``ci_level`` from the trials with disjoint
        digit windows (module docstring); None below two such trials.
    ci_trials : int
        k, the number of those independent trials.
    ci_mean : float or None
        Their mean.
    ci_method : str
        :data:`CI_METHOD`.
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
    ci_trials: int = 0
    ci_mean: float | None = None
    ci_method: str = CI_METHOD
    censored: bool = False

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict (``quantiles`` as a nested dict)."""
        return asdict(self)

    def __str__(self) -> str:
        if self.n_reached == 0:
            return f"0 of {self.n} trials reached the goal"
        ci = (
            "CI needs two trials with disjoint digit windows"
            if self.ci_low is None
            else f"CI {self.ci_low:,.1f}..{self.ci_high:,.1f}"
        )
        text = (
            f"{self.n_reached} of {self.n} trials reached the goal; steps mean "
            f"{self.mean:,.1f} ({self.ci_level:.0%} {ci} from {self.ci_trials} trials with "
            f"disjoint digit windows), median {self.median:,.1f}, min {self.min:,}, "
            f"max {self.max:,}"
        )
        return text + (" (censored: mean is a lower bound)" if self.censored else "")


def summarize(
    steps: np.ndarray,
    reached: np.ndarray,
    level: float = 0.95,
    *,
    starts: np.ndarray | None = None,
    ends: np.ndarray | None = None,
    max_steps: int | None = None,
) -> TrialSummary:
    """The :class:`TrialSummary` of per-trial ``steps`` (ignored where not ``reached``).

    Parameters
    ----------
    steps, reached : array
        Per trial.
    level : float
        Confidence level of the interval of E[tau].
    starts, ends : array of int, optional
        Each trial's digit window [starts, ends) (default: every trial independent).
    max_steps : int, optional
        The budget, the value of a censored trial in the interval (default: such trials
        are left out of it).
    """
    steps = np.asarray(steps, dtype=np.int64)
    reached = np.asarray(reached, dtype=bool)
    n = int(steps.size)
    done = steps[reached].astype(np.float64)
    k = int(done.size)
    if k == 0:
        return TrialSummary(n, 0, None, None, None, None, censored=n > 0, ci_level=level)
    qs = np.quantile(done, QUANTILES)
    quantiles = {f"q{round(q * 100):02d}": float(v) for q, v in zip(QUANTILES, qs, strict=True)}
    sample = _interval_sample(steps, reached, starts, ends, max_steps)
    low, high = mean_interval(sample, level)
    ok = not math.isnan(low)
    return TrialSummary(
        n=n,
        n_reached=k,
        mean=float(done.mean()),
        median=float(np.median(done)),
        min=int(done.min()),
        max=int(done.max()),
        quantiles=quantiles,
        ci_low=low if ok else None,
        ci_high=high if ok else None,
        ci_level=level,
        ci_trials=sample.n,
        ci_mean=sample.mean if sample.n else None,
        censored=k < n,
    )


def _interval_sample(steps, reached, starts, ends, max_steps) -> IndependentSample:
    """The kept trials (all trials take part in the selection; a censored kept trial is
    counted at ``max_steps``, or left out when the budget is not known)."""
    idx = (
        np.arange(steps.size) if starts is None or ends is None else disjoint_windows(starts, ends)
    )
    if max_steps is None:
        idx = idx[reached[idx]]
    values = np.where(reached[idx], steps[idx], max_steps or 0).astype(np.float64)
    return IndependentSample(values, idx)
