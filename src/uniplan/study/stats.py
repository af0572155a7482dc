"""Per-condition statistics of a stored study and the comparison of two conditions.

Trials that did not reach the goal within the budget are *censored*: we count them at
the budget, so the mean and median are then lower bounds of the true values, and the
report says so.

Trials of one condition are not independent: trials whose digit windows overlap are
driven by the same digits (and in grids often merge into one walk). Every interval of a
report is therefore taken over the trials whose digit windows do not overlap, which are
exactly i.i.d. under i.i.d. digits (:mod:`uniplan.engine.stats`; derived in
docs/reproduction.md, calibrated in docs/baselines.md): the interval of a condition's
expected steps is a log-scale t interval over those k trials, and the interval of a
ratio of two conditions' expected steps is the log-scale Welch interval
``log(m_A / m_B) +- t_nu sqrt(se_A^2 + se_B^2)`` (B exact: se_B = 0).

Verdicts (:meth:`Comparison.verdict`): the claims' relations split the ratio of expected
steps at the claim's factor t = 2 (comparable within it, worse or better beyond it), and
each verdict is a pair of one-sided 2.5% tests at those boundaries (for "comparable" the
TOST on the 95% interval). No separate power rule is needed: their error rates are those
of the intervals, which the calibration measures (a false "comparable" at a true ratio of
2 in at most 5% of replicate studies). The
``detectable`` ratio (the smallest ratio of means these samples would reveal with 80%
power, ``exp(1.96 (s_A + s_B) + 0.84 sqrt(s_A^2 + s_B^2))``) is reported beside an
inconclusive verdict to say how far the data are from deciding it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uniplan.engine.stats import (
    IndependentSample,
    independent_sample,
    mean_interval,
    ratio_interval,
)
from uniplan.study.paper import CLAIM_TOLERANCE
from uniplan.study.store import ResultStore

__all__ = [
    "CLAIM_TOLERANCE",
    "VERDICT_LEVEL",
    "Comparison",
    "ConditionStats",
    "compare",
    "condition_stats",
    "detectable_ratio",
]

VERDICT_LEVEL = 0.95
"""Level of the ratio intervals behind every verdict (one-sided 2.5% tests at each
boundary; chosen by the calibration of docs/baselines.md, see :meth:`Comparison.verdict`)."""

Z_LEVEL, Z_POWER = 1.959964, 0.841621
"""Normal quantiles of the detectable ratio: two-sided 95% intervals, 80% power."""


@dataclass(frozen=True)
class ConditionStats:
    """Steps-to-goal statistics of one condition (world, source, plan) of a study.

    ``mean``, ``median``, ``min``, ``max`` are over all trials (the paper's numbers);
    ``ci_low``/``ci_high`` the 95% interval of E[tau] over the ``n_effective`` trials with
    disjoint digit windows (``sample``).
    """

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
    sample: IndependentSample | None = field(default=None, repr=False, compare=False)
    """The independent trials behind the interval (None for an exact law)."""

    @property
    def censored(self) -> bool:
        """True when some trial hit the budget (mean/median/max are then lower bounds)."""
        return self.n_reached < self.n

    @property
    def log_se(self) -> float:
        """Standard error of the log of the independent trials' mean (0 for an exact law;
        infinite below two independent trials)."""
        if self.sample is None:
            return 0.0 if math.isinf(self.n_effective) else math.inf
        return self.sample.log_se

    def to_json(self) -> dict[str, Any]:
        """Every field but the sample as a JSON-ready dict, plus ``censored``."""
        out = {k: v for k, v in self.__dict__.items() if k != "sample"}
        return {**out, "censored": self.censored}


@dataclass(frozen=True)
class Comparison:
    """Condition A against condition B (a sampled condition or the exact law).

    ``ratio_low``/``ratio_high``: the interval of E_A / E_B at :data:`VERDICT_LEVEL`
    (95%: every verdict is a pair of one-sided 2.5% tests, see :meth:`verdict`). NaN when
    a side has fewer than two independent trials.
    """

    a: ConditionStats
    b: ConditionStats
    diff_percent: float
    median_ratio: float
    ci_overlap: bool
    ratio_low: float = math.nan
    ratio_high: float = math.nan

    @property
    def detectable(self) -> float:
        """The smallest ratio of means these samples reveal (:func:`detectable_ratio`)."""
        return _detectable(self.a.log_se, self.b.log_se)

    @property
    def smallest_margin(self) -> float:
        """The smallest factor t >= 1 with the ratio interval inside [1/t, t] (TOST)."""
        if math.isnan(self.ratio_low) or not self.ratio_low > 0:
            return math.inf
        return max(self.ratio_high, 1.0 / self.ratio_low, 1.0)

    def verdict(self, relation: str, tolerance: float = CLAIM_TOLERANCE) -> str:
        """Judge a claim: 'comparable', 'worse' (A above B) or 'better' (A below B).

        The three relations split the ratio R = E_A / E_B at the claim's factor t:
        comparable is 1/t <= R <= t, worse is R > t, better is R < 1/t (the paper calls
        a difference what is at least a factor 2 apart). Every verdict uses the 95% ratio
        interval, i.e. one-sided 2.5% tests at the boundaries: the log-scale t interval's
        upper side errs more often than nominal for right-skewed hitting times (5.7-9% at
        a nominal 5%, docs/baselines.md), and at 2.5% a false "supported" at a true ratio
        on the boundary stays below 5% (calibrated there).

        Parameters
        ----------
        relation : str
            The claim's kind.
        tolerance : float
            The factor t > 1.

        Returns
        -------
        str
            Comparable: "supported (equivalent within x2)" when the interval lies inside
            [1/t, t] (TOST), "contradicted (ratio beyond x2)" when it lies outside, else
            "inconclusive (...)". Worse: "supported (worse by more than x2)" when the
            interval lies above t, "contradicted (not x2 worse)" when it lies below t;
            better likewise below and above 1/t. An inconclusive verdict names the ratio
            these samples could reveal, or that a side has fewer than two independent
            trials.
        """
        lo, hi = self.ratio_low, self.ratio_high
        if math.isnan(lo):
            return "inconclusive (fewer than two independent trials)"
        within = f"x{tolerance:g}"
        if relation == "comparable":
            if self.smallest_margin <= tolerance:
                return f"supported (equivalent within {within})"
            if lo > tolerance or hi < 1.0 / tolerance:
                return f"contradicted (ratio beyond {within})"
            return f"inconclusive (not shown within {within}; {self._reach()})"
        if relation == "worse":
            if lo > tolerance:
                return f"supported (worse by more than {within})"
            return f"contradicted (not {within} worse)" if hi < tolerance else self._open()
        if hi < 1.0 / tolerance:
            return f"supported (better by more than {within})"
        return f"contradicted (not {within} better)" if lo > 1.0 / tolerance else self._open()

    def _reach(self) -> str:
        return f"these samples reveal x{self.detectable:.2g}"

    def _open(self) -> str:
        return f"inconclusive ({self._reach()})"


def condition_stats(store: ResultStore) -> list[ConditionStats]:
    """Statistics of every condition of the store's study that has stored trials."""
    from uniplan.plans import plan_class

    spec = store.spec
    out = []
    for cond in spec.conditions:
        rows = store.rows(cond.index)
        if not rows:
            continue
        per_step = getattr(plan_class(cond.plan.kind), "digits_per_step", None) or 1
        steps = np.array([r.steps if r.reached else spec.max_steps for r in rows], float)
        starts = np.array([r.offset for r in rows], dtype=np.int64)
        ends = np.array([r.window_end(spec.max_steps, per_step) for r in rows], dtype=np.int64)
        sample = independent_sample(steps, starts, ends)
        lo, hi = mean_interval(sample)
        sd = float(steps.std(ddof=1)) if steps.size > 1 else math.nan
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
                n_clusters=int(np.unique(ends[[r.reached for r in rows]]).size),
                n_effective=float(sample.n),
                cv=sd / float(steps.mean()) if steps.mean() > 0 else math.nan,
                sample=sample,
            )
        )
    return out


def compare(a: ConditionStats, b: ConditionStats) -> Comparison:
    """A against B: (mean_A - mean_B) / mean_B in percent, median ratio, CI overlap and
    the interval of E_A / E_B at :data:`VERDICT_LEVEL` (:func:`uniplan.engine.stats.ratio_interval`
    over the independent trials of both; B exact when it has no sample)."""
    overlap = not (a.ci_low > b.ci_high or b.ci_low > a.ci_high)
    lo = hi = math.nan
    if a.sample is not None:
        other = b.mean if b.sample is None else b.sample
        lo, hi = ratio_interval(a.sample, other, VERDICT_LEVEL)
    return Comparison(
        a=a,
        b=b,
        diff_percent=100.0 * (a.mean - b.mean) / b.mean,
        median_ratio=a.median / b.median,
        ci_overlap=overlap,
        ratio_low=lo,
        ratio_high=hi,
    )


def detectable_ratio(a: ConditionStats, b: ConditionStats) -> float:
    """The smallest ratio of means that A's and B's samples would reveal with 80% power.

    Two-sided 95% intervals of the log means need ``|log(mean_A / mean_B)| >
    1.96 (s_A + s_B)`` to be apart; with 80% power the true log ratio must exceed that by
    ``0.84 sqrt(s_A^2 + s_B^2)``. ``s`` is :attr:`ConditionStats.log_se` (over the
    independent trials). Infinite when either side has fewer than two of them.
    """
    return _detectable(a.log_se, b.log_se)


def _detectable(sa: float, sb: float) -> float:
    if math.isinf(sa) or math.isinf(sb):
        return math.inf
    return math.exp(Z_LEVEL * (sa + sb) + Z_POWER * math.hypot(sa, sb))
