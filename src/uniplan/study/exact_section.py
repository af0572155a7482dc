"""The exact random walk beside a report's studies (issue 12, deliver 2).

For every condition whose plan is a Markov chain under i.i.d. digits (a discrete world
read by the rich plan: :func:`uniplan.analysis.hitting.iid_law_probabilities`), the
exact law of i.i.d. uniform digits on the same problem (:mod:`uniplan.analysis.hitting`)
beside the sampled steps: exact E[tau], whether it lies in the 95% CI of the trials with
disjoint digit windows, a KS test of those (i.i.d. under the null) against the exact
CDF, and a TOST equivalence test on the ratio of means with the smallest margin the
data support (:mod:`uniplan.study.baseline`). The same law draws the exact curve of the
studies' ECDF figures (:func:`study_law`) and gives the claims table its rows "...
against the exact random walk" (:func:`exact_claims`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.limits import DEFAULT_MAX_STEPS

__all__ = ["EXACT_NOTE", "LAW_WORK", "ExactRecord", "exact_blocks", "exact_claims",
           "exact_records", "study_law"]  # fmt: skip

#: Work budget (state-steps) of the exact law per world: beyond it no KS test is given.
#: World (a) of Section 6 needs 9.2e9 (258,048 steps of 35,617 nonzeros).
LAW_WORK = 2 * 10**10
#: Margin of the TOST verdict column.
MARGIN = 0.10

EXACT_NOTE = (
    "Exact baseline: with i.i.d. uniform digits the robot is a Markov chain, so its "
    "hitting time has an exact law (sparse linear solves for the mean, the sub-stochastic "
    "matrix iterated for the distribution; docs/baselines.md). Every column is computed "
    "over the n_ind trials whose digit windows do not overlap: under i.i.d. digits they "
    "are exact i.i.d. draws of the hitting time (docs/reproduction.md). “in CI”: the exact "
    "mean lies in their 95% interval (log-scale t). KS: Kolmogorov-Smirnov of those trials "
    "against the exact CDF with the p-value of n_ind i.i.d. draws (rejection rate 3-7% at "
    "level 5% under the null, calibrated in docs/baselines.md). TOST: two one-sided "
    "tests (2.5% each) on the ratio of their mean to the exact mean (95% log-scale t "
    "interval); "
    "“smallest margin” is the smallest d with that interval inside [1/(1+d), 1+d], "
    f"and the verdict column applies d = {MARGIN:.0%}."
)


@dataclass(frozen=True)
class ExactRecord:
    """One condition beside the exact law; ``note`` says why a comparison is missing."""

    study: str
    world: str
    source: str
    stats: Any  # ConditionStats, or None when the condition has no stored trial
    law: tuple[Any, Any] | None  # (HittingTimes, HittingDistribution)
    comparison: Any = None  # ExactComparison
    note: str = ""


@functools.lru_cache(maxsize=8)
def _exact(problem, probs: tuple[float, ...]) -> tuple[Any, Any]:
    """The exact law of a problem, computed once per process (the studies of a report share
    their worlds: ``problem_for`` returns the same problem object for the same world)."""
    from uniplan.analysis.hitting import hitting_times

    ht = hitting_times(problem, probs=list(probs))
    nnz = int(ht._q.nnz) + ht.n_transient if ht._q is not None else 1
    dist = ht.compute_distribution(
        rtol=1e-3, max_steps=max(1, min(DEFAULT_MAX_STEPS, LAW_WORK // nnz))
    )
    return ht, dist


def _law(cond) -> tuple[Any, Any] | None:
    """The exact law of a study condition, or None when its plan is no i.i.d. chain."""
    from uniplan.analysis.hitting import iid_law_probabilities
    from uniplan.study.tasks import plan_for, problem_for

    problem = problem_for(cond.world)
    probs = iid_law_probabilities(problem, plan_for(cond.plan, "pi", 0))
    if probs is None:
        return None
    return _exact(problem, tuple(float(p) for p in probs))


def study_law(spec, conditions=None) -> tuple[Any, Any] | None:
    """The one exact law shared by every condition of a single-world study (or of the
    given ``conditions``, e.g. those of one world), else None."""
    from uniplan.errors import UniplanError

    conditions = spec.conditions if conditions is None else conditions
    if len({c.world.name for c in conditions}) != 1:
        return None
    try:
        laws = [_law(c) for c in conditions]
    except UniplanError:  # e.g. a trap: E[tau] is infinite
        return None
    first = laws[0]  # the laws are cached: one object per (problem, probabilities)
    return first if first is not None and all(law is first for law in laws) else None


def exact_records(studies: list) -> list[ExactRecord]:
    """An :class:`ExactRecord` per condition of ``studies`` that has an exact law."""
    from uniplan.errors import UniplanError
    from uniplan.study.store import ResultStore

    records = []
    for st in studies:
        stats = {(s.world, s.source, s.plan): s for s in st.stats}
        with ResultStore(st.db, st.spec) as store:
            for cond in st.spec.conditions:
                rows = store.rows(cond.index)
                base = (st.spec.name, cond.world.name, cond.source)
                try:
                    law = _law(cond) if rows else None
                except UniplanError as exc:
                    records.append(ExactRecord(*base, None, None, note=str(exc)))
                    continue
                if law is not None:
                    own = stats.get((cond.world.name, cond.source, cond.plan.label))
                    records.append(_record(base, own, rows, law))
    return records


def _record(base, stats, rows, law) -> ExactRecord:
    from uniplan.study.baseline import compare_to_exact

    ht, dist = law
    if not all(r.reached for r in rows) or len(rows) < 2:
        return ExactRecord(*base, stats, law, note="censored or too few: not tested")
    steps = np.array([r.steps for r in rows], dtype=np.float64)
    starts = np.array([r.offset for r in rows], dtype=np.int64)
    ends = np.array([r.hit_position for r in rows], dtype=np.int64)
    c = compare_to_exact(steps, starts, ends, ht, cdf=False if dist.exhausted else dist.cdf)
    return ExactRecord(*base, stats, law, comparison=c)


def _row(rec: ExactRecord) -> dict[str, str]:
    out = {"study": rec.study, "world": rec.world, "source": rec.source,
           "exact mean": f"{rec.law[0].expected_steps:,.0f}" if rec.law else rec.note}  # fmt: skip
    c = rec.comparison
    if rec.law is None:
        return out
    if c is None:
        return {**out, "mean (all trials)": rec.note}
    return {
        **out,
        "mean (all trials)": f"{c.sample_mean:,.0f}",
        "independent trials: mean [95% CI]": f"{c.independent_mean:,.0f} [{c.ci_low:,.0f}, "
        f"{c.ci_high:,.0f}]",
        "in CI": "yes" if c.mean_in_ci else "no",
        "KS D (p)": ks_text(c),
        "n_ind": f"{c.n_effective}",
        "ratio [95% CI]": f"{c.ratio:.3f} [{c.ratio_low:.3f}, {c.ratio_high:.3f}]",
        "smallest margin": f"{c.smallest_margin:.1%}",
        f"equivalent within {MARGIN:.0%}": "yes" if c.equivalent(MARGIN) else "no",
    }


def ks_text(c) -> str:
    """``"D (p 0.12)"`` of an :class:`ExactComparison`, or why there is no KS test."""
    if math.isnan(c.ks_pvalue):
        return "law not resolved"
    return f"{c.ks_statistic:.3f} (p {c.ks_pvalue:.2g})"


def exact_stats(rec: ExactRecord):
    """The exact law as a :class:`~uniplan.study.stats.ConditionStats` (no sampling error:
    the CI is the exact mean, infinitely many independent trials)."""
    import dataclasses

    ht, dist = rec.law
    mean = float(ht.expected_steps)
    median = math.nan if dist.exhausted else float(dist.quantiles([0.5])[0])
    return dataclasses.replace(
        rec.stats, source="exact i.i.d. law", n_reached=rec.stats.n, mean=mean, ci_low=mean,
        ci_high=mean, median=median, n_effective=math.inf,
        cv=float(ht.std_steps) / mean if mean > 0 else math.nan, sample=None,
    )  # fmt: skip


def exact_claims(records: list[ExactRecord], studies: tuple[str, ...]):
    """(claim text, A vs B, Comparison, relation, KS text) of every record of ``studies``
    with stored trials: the source against the exact random walk of its world."""
    from uniplan.study.paper import exact_relation
    from uniplan.study.stats import compare

    out = []
    for rec in records:
        if rec.study not in studies or rec.law is None or rec.stats is None:
            continue
        relation = exact_relation(rec.source)
        word = "much worse than" if relation == "worse" else "comparable to"
        text = f"{rec.source} {word} the exact random walk ({rec.world})"
        ab = f"{rec.source} ({rec.study}) vs exact E = {rec.law[0].expected_steps:,.0f}"
        ks = ks_text(rec.comparison) if rec.comparison is not None else rec.note
        out.append((text, ab, compare(rec.stats, exact_stats(rec)), relation, ks))
    return out


def exact_blocks(records: list[ExactRecord]) -> list[tuple[str, object]]:
    """The report blocks (heading, table, note); empty without exact records."""
    if not records:
        return []
    table = [_row(r) for r in records]
    return [("h2", "Against the exact random walk"), ("table", table), ("p", EXACT_NOTE)]
