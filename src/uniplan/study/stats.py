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
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.engine.stats import bootstrap_ci
from uniplan.study.store import ResultStore

__all__ = ["Comparison", "ConditionStats", "bootstrap_ci", "compare", "condition_stats"]

STUDY_RESAMPLES, STUDY_SEED = 2000, 0
"""Resamples and seed of the reports' intervals (kept: stored reports stay reproducible)."""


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

    @property
    def censored(self) -> bool:
        """True when some trial hit the budget (mean/median/max are then lower bounds)."""
        return self.n_reached < self.n

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict, plus ``censored``."""
        return {**self.__dict__, "censored": self.censored}


@dataclass(frozen=True)
class Comparison:
    """Condition A against condition B: relative difference of means and CI overlap."""

    a: ConditionStats
    b: ConditionStats
    diff_percent: float
    median_ratio: float
    ci_overlap: bool

    def verdict(self, relation: str) -> str:
        """Judge a claim: 'comparable', 'worse' (A above B) or 'better' (A below B)."""
        if relation == "comparable":
            return "consistent (CIs overlap)" if self.ci_overlap else "not supported (CIs apart)"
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
        hits = np.array([r.offset + r.steps if r.reached else -r.trial for r in rows])
        lo, hi = bootstrap_ci(steps, hits, n_boot=STUDY_RESAMPLES, seed=STUDY_SEED)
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
            )
        )
    return out


def compare(a: ConditionStats, b: ConditionStats) -> Comparison:
    """A against B: (mean_A - mean_B) / mean_B in percent, median ratio, CI overlap."""
    overlap = not (a.ci_low > b.ci_high or b.ci_low > a.ci_high)
    return Comparison(
        a=a,
        b=b,
        diff_percent=100.0 * (a.mean - b.mean) / b.mean,
        median_ratio=a.median / b.median,
        ci_overlap=overlap,
    )
