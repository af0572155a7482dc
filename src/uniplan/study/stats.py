"""Per-condition statistics of a stored study and the comparison of two conditions.

Trials that did not reach the goal within the budget are *censored*: we count them at
the budget, so the mean and median are then lower bounds of the true values, and the
report says so.

Trials of one condition are not independent: in a grid world, walks started at nearby
offsets often end up on the same state at the same digit position, and from then on
they are the same walk (the engine's coalescing exploits exactly this). Such trials hit
the goal at the same digit position ``offset + steps``. The confidence interval of the
mean is therefore a *cluster* bootstrap: trials sharing a hit position form one cluster
and clusters are resampled (percentile interval, fixed seed, so reports are
deterministic). With all clusters of size one it is the ordinary bootstrap.

A verdict on a claim is only given when the two samples could have detected the
difference the claim is about (the *power rule*, :func:`detectable_ratio`; derived in
docs/reproduction.md): each condition's effective sample size is Kish's
``n_eff = n^2 / sum(c_j^2)`` over its clusters (hit positions) of sizes ``c_j``, the
standard error of its log mean is ``max(cv, 1) / sqrt(n_eff)`` (cv: the coefficient of
variation of the steps, floored at 1, the exponential tail of a hitting time), and the
smallest ratio of means that non-overlapping 95% intervals would reveal with 80%
power is ``exp(1.96 (s_A + s_B) + 0.84 sqrt(s_A^2 + s_B^2))``. When that ratio exceeds
the claim's tolerance the verdict is "inconclusive (too few independent trials)".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uniplan.engine.stats import bootstrap_ci, bootstrap_means, percentile_interval
from uniplan.study.paper import CLAIM_TOLERANCE
from uniplan.study.store import ResultStore

__all__ = [
    "CLAIM_TOLERANCE",
    "TOO_FEW",
    "Comparison",
    "ConditionStats",
    "bootstrap_ci",
    "compare",
    "condition_stats",
    "detectable_ratio",
    "effective_size",
]

STUDY_RESAMPLES, STUDY_SEED = 2000, 0
"""Resamples and seed of the reports' intervals (kept: stored reports stay reproducible)."""

Z_LEVEL, Z_POWER = 1.959964, 0.841621
"""Normal quantiles of the power rule: two-sided 95% intervals, 80% power."""

TOO_FEW = "inconclusive (too few independent trials)"

RATIO_SEED = 1
"""Seed of the shuffle pairing A's and B's resamples in :func:`compare`."""


@dataclass(frozen=True)
class ConditionStats:
    """Steps-to-goal statistics of one condition (world, source, plan) of a study."""

    study: str
    world: str
    source: str
    plan: str
    n: int
    n_reached: int
    max_steps: int
    mean: float
    ci_low: float
    ci_high: float
    median: float
    min: float
    max: float
    mean_visited: float
    n_clusters: int
    n_effective: float = math.nan
    cv: float = math.nan
    boot: np.ndarray | None = field(default=None, repr=False, compare=False)
    """The cluster-bootstrap resample means behind the CI (for ratio intervals)."""

    @property
    def censored(self) -> bool:
        """True when some trial hit the budget (mean/median/max are then lower bounds)."""
        return self.n_reached < self.n

    @property
    def log_se(self) -> float:
        """Standard error of the log mean by the power rule: ``max(cv, 1) / sqrt(n_eff)``.

        Infinite when fewer than two effective trials (or unknown statistics).
        """
        if not self.n_effective >= 2 or math.isnan(self.cv):
            return math.inf
        return max(self.cv, 1.0) / math.sqrt(self.n_effective)

    def to_json(self) -> dict[str, Any]:
        """Every field but the resamples as a JSON-ready dict, plus ``censored``."""
        out = {k: v for k, v in self.__dict__.items() if k != "boot"}
        return {**out, "censored": self.censored}


@dataclass(frozen=True)
class Comparison:
    """Condition A against condition B (a sampled condition or the exact law).

    ``ratio_low90``/``ratio_high90``: the 90% cluster-bootstrap interval of the ratio of
    means mean_A / mean_B, the interval of two one-sided 5% tests (TOST); NaN when the
    resamples are not known. ``b_se`` overrides B's log standard error (0 for an exact
    mean).
    """

    a: ConditionStats
    b: ConditionStats
    diff_percent: float
    median_ratio: float
    ci_overlap: bool
    ratio_low90: float = math.nan
    ratio_high90: float = math.nan
    b_se: float | None = None

    @property
    def detectable(self) -> float:
        """The smallest ratio of means these samples reveal (:func:`detectable_ratio`)."""
        sb = self.b.log_se if self.b_se is None else self.b_se
        return _detectable(self.a.log_se, sb)

    @property
    def smallest_margin(self) -> float:
        """The smallest factor t >= 1 with the 90% ratio interval inside [1/t, t] (TOST)."""
        if math.isnan(self.ratio_low90) or not self.ratio_low90 > 0:
            return math.inf
        return max(self.ratio_high90, 1.0 / self.ratio_low90, 1.0)

    def verdict(self, relation: str, tolerance: float = CLAIM_TOLERANCE) -> str:
        """Judge a claim: 'comparable', 'worse' (A above B) or 'better' (A below B).

        Parameters
        ----------
        relation : str
            The claim's kind.
        tolerance : float
            The ratio of means the claim is about (> 1); when the samples cannot reveal
            it (:attr:`detectable` above it) the verdict is :data:`TOO_FEW`.

        Returns
        -------
        str
            Comparable claims are an equivalence test (TOST on the ratio of means at the
            margin ``tolerance``): "supported (equivalent within x2)", "contradicted
            (ratio beyond x2)" when the 90% interval lies outside [1/t, t], else
            "inconclusive (not shown within x2)". Worse/better claims: "supported" /
            "contradicted" / "inconclusive" by the 95% CIs. Or :data:`TOO_FEW`.
        """
        if not self.detectable <= tolerance:
            return TOO_FEW
        if relation == "comparable":
            within = f"x{tolerance:g}"
            if self.smallest_margin <= tolerance:
                return f"supported (equivalent within {within})"
            if self.ratio_low90 > tolerance or self.ratio_high90 < 1.0 / tolerance:
                return f"contradicted (ratio beyond {within})"
            return f"inconclusive (not shown within {within})"
        a_above = self.a.ci_low > self.b.ci_high
        a_below = self.a.ci_high < self.b.ci_low
        if relation == "worse":
            return "supported" if a_above else ("contradicted" if a_below else "inconclusive")
        return "supported" if a_below else ("contradicted" if a_above else "inconclusive")


def condition_stats(store: ResultStore) -> list[ConditionStats]:
    """Statistics of every condition of the store's study that has stored trials."""
    spec = store.spec
    out = []
    for cond in spec.conditions:
        rows = store.rows(cond.index)
        if not rows:
            continue
        steps = np.array([r.steps if r.reached else spec.max_steps for r in rows], float)
        # a trial's cluster: its hit digit position (unreached trials: each its own)
        hits = np.array([r.hit_position if r.reached else -r.trial for r in rows])
        sd = float(steps.std(ddof=1)) if steps.size > 1 else math.nan
        boot = bootstrap_means(steps, hits, n_boot=STUDY_RESAMPLES, seed=STUDY_SEED)
        lo, hi = percentile_interval(boot)
        out.append(
            ConditionStats(
                study=spec.name,
                world=cond.world.name,
                source=cond.source,
                plan=cond.plan.label,
                n=len(rows),
                n_reached=sum(r.reached for r in rows),
                max_steps=spec.max_steps,
                mean=float(steps.mean()),
                ci_low=lo,
                ci_high=hi,
                median=float(np.median(steps)),
                min=float(steps.min()),
                max=float(steps.max()),
                mean_visited=float(np.mean([r.visited for r in rows])),
                n_clusters=int(np.unique(hits).size),
                n_effective=effective_size(hits),
                cv=sd / float(steps.mean()) if steps.mean() > 0 else math.nan,
                boot=boot,
            )
        )
    return out


def compare(a: ConditionStats, b: ConditionStats) -> Comparison:
    """A against B: (mean_A - mean_B) / mean_B in percent, median ratio, CI overlap and
    the 90% interval of mean_A / mean_B over independent cluster-bootstrap resamples (B
    exact, ``n_effective`` infinite: over A's resamples divided by B's mean)."""
    overlap = not (a.ci_low > b.ci_high or b.ci_low > a.ci_high)
    lo90 = hi90 = math.nan
    if a.boot is not None and math.isinf(b.n_effective):  # B is exact: no resampling error
        lo90, hi90 = percentile_interval(a.boot / b.mean, 0.90)
    elif a.boot is not None and b.boot is not None and a.boot.size == b.boot.size > 0:
        # both resample with the same seed: shuffle B's so the pairs are independent
        shuffled = b.boot[np.random.default_rng(RATIO_SEED).permutation(b.boot.size)]
        lo90, hi90 = percentile_interval(a.boot / shuffled, 0.90)
    return Comparison(
        a=a,
        b=b,
        diff_percent=100.0 * (a.mean - b.mean) / b.mean,
        median_ratio=a.median / b.median,
        ci_overlap=overlap,
        ratio_low90=lo90,
        ratio_high90=hi90,
    )


def effective_size(clusters: np.ndarray) -> float:
    """Kish's effective sample size ``n^2 / sum(c_j^2)`` of trials with cluster labels.

    Trials of one cluster (the same hit position) count as one observation repeated
    ``c_j`` times: the variance of the mean is then ``sigma^2 sum(c_j^2) / n^2``, that of
    ``n_eff`` independent trials. Equals n when every trial is its own cluster, the
    number of clusters when they have equal sizes, and less when a few are large.
    """
    _, counts = np.unique(np.asarray(clusters), return_counts=True)
    if counts.size == 0:
        return 0.0
    counts = counts.astype(np.float64)
    return float(counts.sum() ** 2 / (counts**2).sum())


def detectable_ratio(a: ConditionStats, b: ConditionStats) -> float:
    """The smallest ratio of means that A's and B's samples would reveal (power rule).

    Non-overlapping 95% intervals of the log means need ``|log(mean_A / mean_B)| >
    1.96 (s_A + s_B)``; with 80% power the true log ratio must exceed that by
    ``0.84 sqrt(s_A^2 + s_B^2)``. ``s`` is :attr:`ConditionStats.log_se`. Infinite when
    either side has fewer than two effective trials.
    """
    return _detectable(a.log_se, b.log_se)


def _detectable(sa: float, sb: float) -> float:
    if math.isinf(sa) or math.isinf(sb):
        return math.inf
    return math.exp(Z_LEVEL * (sa + sb) + Z_POWER * math.hypot(sa, sb))
