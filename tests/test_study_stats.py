"""Study statistics: the disjoint-window estimator, ratio intervals and claim verdicts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats as sps

from uniplan.engine.stats import (
    IndependentSample,
    disjoint_windows,
    independent_sample,
    mean_interval,
    ratio_interval,
    summarize,
)
from uniplan.study.stats import VERDICT_LEVEL, ConditionStats, compare, detectable_ratio


def _naive_disjoint(starts, ends):
    """Obviously correct reference: sort by (start, index), keep a trial when it starts at
    or after the end of every trial kept so far."""
    kept = []
    for i in sorted(range(len(starts)), key=lambda i: (starts[i], i)):
        if all(starts[i] >= ends[j] for j in kept):
            kept.append(i)
    return kept


def test_disjoint_windows_matches_the_naive_rule():
    rng = np.random.default_rng(3)
    for _ in range(300):
        n = int(rng.integers(1, 40))
        starts = rng.integers(0, 200, n)
        ends = starts + rng.integers(0, 60, n)
        assert disjoint_windows(starts, ends).tolist() == _naive_disjoint(starts, ends)


def test_disjoint_windows_cases():
    # spaced trials shorter than the spacing: all kept; longer: every other one
    assert disjoint_windows([0, 10, 20, 30], [5, 15, 25, 35]).tolist() == [0, 1, 2, 3]
    assert disjoint_windows([0, 10, 20, 30], [15, 25, 35, 45]).tolist() == [0, 2]
    # a window ending exactly where the next starts does not overlap it (half-open)
    assert disjoint_windows([0, 10], [10, 20]).tolist() == [0, 1]
    # back-to-back trials are all kept; offsets need not be sorted
    assert disjoint_windows([30, 0, 10], [40, 10, 30]).tolist() == [1, 2, 0]


def test_mean_interval_is_the_log_scale_t_interval():
    x = np.array([120.0, 40.0, 300.0, 80.0, 55.0, 210.0])
    lo, hi = mean_interval(IndependentSample(x, np.arange(x.size)), 0.95)
    m, s, k = x.mean(), x.std(ddof=1), x.size
    se = s / (m * math.sqrt(k))
    half = sps.t.ppf(0.975, k - 1) * se
    centre = m * math.exp(se * se / 2)  # log m is biased low by se^2 / 2
    assert (lo, hi) == pytest.approx((centre * math.exp(-half), centre * math.exp(half)))
    assert lo * hi == pytest.approx(centre * centre)  # symmetric on the log scale
    one = IndependentSample(np.array([5.0]), np.array([0]))
    assert all(math.isnan(v) for v in mean_interval(one))
    zeros = IndependentSample(np.zeros(3), np.arange(3))
    assert mean_interval(zeros) == (0.0, 0.0)


def test_ratio_interval_welch_and_exact():
    a = IndependentSample(np.array([10.0, 30.0, 20.0, 40.0]), np.arange(4))
    b = IndependentSample(np.array([15.0, 25.0, 35.0]), np.arange(3))
    sa, sb = a.log_se, b.log_se
    nu = (sa**2 + sb**2) ** 2 / (sa**4 / 3 + sb**4 / 2)
    half = sps.t.ppf(0.95, nu) * math.hypot(sa, sb)
    centre = (25 / 25) * math.exp((sa**2 - sb**2) / 2)
    lo, hi = ratio_interval(a, b, 0.90)
    assert (lo, hi) == pytest.approx((centre * math.exp(-half), centre * math.exp(half)))
    # B exact: only A's error, with A's k - 1 degrees of freedom
    lo, hi = ratio_interval(a, 50.0, 0.90)
    half = sps.t.ppf(0.95, 3) * sa
    centre = 0.5 * math.exp(sa**2 / 2)
    assert (lo, hi) == pytest.approx((centre * math.exp(-half), centre * math.exp(half)))
    short = IndependentSample(np.array([3.0]), np.array([0]))
    assert all(math.isnan(v) for v in ratio_interval(short, b, 0.9))


def test_summarize_takes_the_interval_over_disjoint_windows():
    steps = np.array([50, 40, 30, 20, 15, 100])
    offsets = np.array([0, 10, 20, 30, 40, 60])
    ends = offsets + steps
    s = summarize(steps, np.ones(6, bool), starts=offsets, ends=ends)
    kept = _naive_disjoint(offsets, ends)  # trial 0 (to 50), then trial 5 (from 60)
    assert kept == [0, 5] and s.ci_trials == 2 and s.ci_mean == 75.0
    assert s.mean == pytest.approx(steps.mean())  # the mean stays over all trials
    ref = mean_interval(independent_sample(steps, offsets, ends))
    assert (s.ci_low, s.ci_high) == pytest.approx(ref)
    # a censored kept trial counts at the budget; without it the interval needs 2 trials
    reached = np.array([True, True, True, True, True, False])
    censored = summarize(steps, reached, starts=offsets, ends=ends, max_steps=100)
    assert censored.censored and censored.ci_trials == 2
    lone = summarize(steps[:1], reached[:1], starts=offsets[:1], ends=ends[:1])
    assert lone.ci_low is None and "disjoint digit windows" in str(lone)


def _stats(values, mean=None, n_reached=None, cv=1.0):
    """ConditionStats of independent trials ``values``."""
    x = np.asarray(values, dtype=float)
    sample = IndependentSample(x, np.arange(x.size))
    lo, hi = mean_interval(sample)
    n = x.size
    m = float(x.mean()) if mean is None else mean
    return ConditionStats("s", "w", "pi", "rich", n, n if n_reached is None else n_reached,
                          10**6, m, lo, hi, float(np.median(x)), float(x.min()), float(x.max()),
                          5.0, n, float(n), cv, sample)  # fmt: skip


def _around(mean, log_sd, n, seed):
    return mean * np.exp(np.random.default_rng(seed).normal(0.0, log_sd, n))


def test_comparable_is_an_equivalence_test_on_the_ratio_of_means():
    a, b = _stats(_around(50, 0.5, 200, 1)), _stats(_around(52, 0.5, 200, 2))
    c = compare(a, b)
    ref = ratio_interval(a.sample, b.sample, VERDICT_LEVEL)
    assert VERDICT_LEVEL == 0.95 and (c.ratio_low, c.ratio_high) == pytest.approx(ref)
    assert c.smallest_margin == pytest.approx(max(c.ratio_high, 1 / c.ratio_low))
    assert c.verdict("comparable") == "supported (equivalent within x2)"
    tight = c.verdict("comparable", tolerance=1.01)
    assert tight.startswith("inconclusive (not shown within x1.01; these samples reveal x")
    far = compare(_stats(_around(200, 0.5, 200, 3)), b)
    assert far.verdict("comparable") == "contradicted (ratio beyond x2)"
    few = compare(_stats(_around(50, 1.0, 3, 4)), _stats(_around(52, 1.0, 3, 5)))
    assert few.verdict("comparable").startswith("inconclusive (not shown within x2")
    lone = compare(_stats([50.0]), b)
    assert lone.verdict("comparable") == "inconclusive (fewer than two independent trials)"


def test_worse_and_better_test_the_ratio_against_the_claims_factor():
    b = _stats(_around(50, 0.5, 100, 6))
    far = _stats(_around(150, 0.5, 100, 7))  # x3: beyond the factor 2
    assert compare(far, b).verdict("worse") == "supported (worse by more than x2)"
    assert compare(far, b).verdict("better") == "contradicted (not x2 better)"
    assert compare(b, far).verdict("better") == "supported (better by more than x2)"
    same = compare(_stats(_around(52, 0.5, 100, 8)), b)
    assert same.verdict("worse") == "contradicted (not x2 worse)"
    edge = compare(_stats(_around(100, 0.5, 100, 9)), b).verdict("worse")  # x2: undecided
    assert edge.startswith("inconclusive (these samples reveal x")


def test_detectable_ratio_formula_and_limits():
    a, b = _stats(_around(50, 1.0, 100, 9)), _stats(_around(50, 1.0, 100, 10))
    sa, sb = a.log_se, b.log_se
    expected = math.exp(1.959964 * (sa + sb) + 0.841621 * math.hypot(sa, sb))
    assert detectable_ratio(a, b) == pytest.approx(expected)
    more = _stats(_around(50, 1.0, 10_000, 11))
    assert detectable_ratio(more, b) < expected
    assert detectable_ratio(_stats([50.0]), b) == math.inf


def test_claim_rows_flag_censoring_on_either_side():
    import dataclasses

    from uniplan.study.claims import claim_rows
    from uniplan.study.report import StudyResult
    from uniplan.study.spec import StudySpec

    def study(name, source, n_reached):
        spec = StudySpec(name=name, worlds=(), sources=(source,), plans=())
        stats = dataclasses.replace(_stats(_around(50, 0.3, 100, 12), n_reached=n_reached),
                                    study=name, source=source)  # fmt: skip
        return StudyResult(spec, [stats], {"seconds": 0.0, "steps_executed": 0}, "db")

    def verdict(random_reached, pi_reached):
        studies = [study("grid-a-random", "random:seed=1", random_reached),
                   study("grid-a-pi", "pi", pi_reached)]  # fmt: skip
        (row,) = claim_rows(studies)
        assert row["claim"].startswith("pi vs pseudorandom")
        assert row["design"] == "paper protocol"
        return row["verdict"]

    assert verdict(100, 100) == "supported (equivalent within x2)"
    assert verdict(99, 100).endswith("(A censored: its mean is a lower bound)")
    assert verdict(100, 99).endswith("(B censored: its mean is a lower bound)")
    assert verdict(99, 99).endswith("(A and B censored: their means are lower bounds)")


def test_claims_rest_on_back_to_back_companions_when_present():
    import dataclasses

    from uniplan.study.claims import judged_claims
    from uniplan.study.report import StudyResult
    from uniplan.study.spec import StudySpec

    def study(name, source, values):
        spec = StudySpec(name=name, worlds=(), sources=(source,), plans=())
        stats = dataclasses.replace(_stats(values), study=name, source=source)
        return StudyResult(spec, [stats], {"seconds": 0.0, "steps_executed": 0}, "db")

    wide = [10.0, 400.0, 20.0]  # the paper protocol alone cannot decide
    studies = [
        study("grid-a-random", "random:seed=1", wide),
        study("grid-a-pi", "pi", wide[::-1]),
        study("grid-a-random-independent", "random:seed=1", _around(50, 0.5, 300, 13)),
        study("grid-a-pi-independent", "pi", _around(52, 0.5, 300, 14)),
    ]
    (claim,) = judged_claims(studies)
    assert claim.design == "back-to-back"
    assert claim.verdict == "supported (equivalent within x2)"
    assert claim.paper_verdict.startswith("inconclusive")
