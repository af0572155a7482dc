"""Study statistics: the cluster bootstrap and claim verdicts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uniplan.study.stats import (
    TOO_FEW,
    ConditionStats,
    bootstrap_ci,
    compare,
    detectable_ratio,
    effective_size,
)


def test_bootstrap_is_deterministic_and_brackets_the_mean():
    values = np.random.default_rng(5).exponential(1000.0, size=200)
    lo, hi = bootstrap_ci(values)
    assert (lo, hi) == bootstrap_ci(values)
    assert lo < values.mean() < hi


def test_cluster_bootstrap_widens_for_duplicated_trials():
    base = np.random.default_rng(1).exponential(1000.0, size=20)
    repeated = np.repeat(base, 10)  # ten coalesced copies of each walk
    naive = bootstrap_ci(repeated)
    clustered = bootstrap_ci(repeated, clusters=np.repeat(np.arange(20), 10))
    single = bootstrap_ci(base)
    assert clustered[1] - clustered[0] > 2 * (naive[1] - naive[0])
    # resampling clusters of equal size is resampling the 20 distinct walks
    assert abs((clustered[1] - clustered[0]) - (single[1] - single[0])) < 0.3 * (
        single[1] - single[0]
    )


def test_single_cluster_and_empty():
    assert bootstrap_ci(np.array([3.0, 5.0]), clusters=np.array([7, 7])) == (4.0, 4.0)
    lo, hi = bootstrap_ci(np.array([]))
    assert np.isnan(lo) and np.isnan(hi)


def _stats(mean, lo, hi, n_reached=10, n_eff=400.0, cv=1.0, log_sd=None):
    """Statistics; ``log_sd`` gives 2000 lognormal resample means around ``mean``."""
    boot = None
    if log_sd is not None:
        boot = mean * np.exp(np.random.default_rng(7).normal(0.0, log_sd, 2000))
    return ConditionStats("s", "w", "pi", "rich", 10, n_reached, 100, mean, lo, hi, mean,
                          1, 99, 5.0, 10, n_eff, cv, boot)  # fmt: skip


def test_effective_size_is_kish_over_clusters():
    assert effective_size(np.arange(10)) == 10.0  # all distinct: n
    assert effective_size(np.repeat(np.arange(5), 4)) == 5.0  # equal clusters: their count
    # one cluster of 16 and four singletons: 20^2 / (256 + 4) = 1.54, far below 5 clusters
    assert effective_size(np.array([0] * 16 + [1, 2, 3, 4])) == pytest.approx(400 / 260)
    assert effective_size(np.array([])) == 0.0


def test_detectable_ratio_formula_and_limits():
    a, b = _stats(50, 40, 60, n_eff=100.0, cv=1.0), _stats(50, 40, 60, n_eff=100.0, cv=0.5)
    # cv is floored at 1: s = 0.1 on both sides
    expected = math.exp(1.959964 * 0.2 + 0.841621 * math.hypot(0.1, 0.1))
    assert detectable_ratio(a, b) == pytest.approx(expected)
    # a larger cv widens it, more independent trials narrow it
    assert detectable_ratio(_stats(50, 40, 60, n_eff=100.0, cv=3.0), b) > expected
    assert detectable_ratio(_stats(50, 40, 60, n_eff=1e4), b) < expected
    assert detectable_ratio(_stats(50, 40, 60, n_eff=1.0), b) == math.inf
    assert detectable_ratio(_stats(50, 40, 60, n_eff=math.nan), b) == math.inf
    # a factor 2 needs about (5.11 / ln 2)^2 = 54 independent trials on each side at cv 1
    assert detectable_ratio(_stats(1, 1, 1, n_eff=55), _stats(1, 1, 1, n_eff=55)) < 2.0
    assert detectable_ratio(_stats(1, 1, 1, n_eff=53), _stats(1, 1, 1, n_eff=53)) > 2.0


def test_too_few_independent_trials_gives_no_verdict():
    """CIs apart on a dozen independent trials (the old quick run's "not supported")."""
    small_a, small_b = _stats(180, 135, 223, n_eff=20.0), _stats(574, 386, 764, n_eff=15.0)
    for relation in ("comparable", "worse", "better"):
        assert compare(small_a, small_b).verdict(relation) == TOO_FEW
    # the same intervals on enough independent trials give a verdict
    big_a, big_b = _stats(180, 135, 223, log_sd=0.1), _stats(574, 386, 764, log_sd=0.1)
    assert compare(big_a, big_b).verdict("comparable") == "contradicted (ratio beyond x2)"
    assert compare(big_a, big_b).verdict("better") == "supported"
    # a looser tolerance accepts the small samples
    assert compare(small_a, small_b).verdict("better", tolerance=10.0) == "supported"


def test_comparable_is_an_equivalence_test_on_the_ratio_of_means():
    a, b = _stats(50, 40, 60, log_sd=0.1), _stats(52, 45, 58, log_sd=0.1)
    c = compare(a, b)
    # the 90% interval of the ratio: about exp(+-1.645 * 0.1 * sqrt 2) around 50/52
    assert c.ratio_low90 == pytest.approx(50 / 52 * math.exp(-0.2326), rel=0.05)
    assert c.ratio_high90 == pytest.approx(50 / 52 * math.exp(0.2326), rel=0.05)
    assert c.smallest_margin == pytest.approx(max(c.ratio_high90, 1 / c.ratio_low90))
    assert c.verdict("comparable") == "supported (equivalent within x2)"
    assert c.verdict("comparable", tolerance=1.1) == TOO_FEW  # the power rule first
    many = compare(_stats(50, 40, 60, n_eff=1e4, log_sd=0.1), _stats(52, 45, 58, n_eff=1e4,
                                                                    log_sd=0.1))  # fmt: skip
    assert many.verdict("comparable", tolerance=1.1) == "inconclusive (not shown within x1.1)"
    # wide resamples: equivalence not shown, nor a difference
    wide = compare(_stats(50, 40, 60, log_sd=0.6), _stats(52, 45, 58, log_sd=0.6))
    assert wide.verdict("comparable") == "inconclusive (not shown within x2)"
    # unknown resamples: no ratio interval, never "supported"
    bare = compare(_stats(50, 40, 60), _stats(52, 45, 58))
    assert math.isnan(bare.ratio_low90) and bare.smallest_margin == math.inf
    assert bare.verdict("comparable") == "inconclusive (not shown within x2)"


def test_verdicts():
    a, b = _stats(50, 40, 60), _stats(52, 45, 58)
    far = _stats(90, 80, 99)
    assert compare(far, b).verdict("worse") == "supported"
    assert compare(far, b).verdict("better") == "contradicted"
    assert compare(a, b).verdict("worse") == "inconclusive"
    assert round(compare(far, a).diff_percent) == 80


def test_claim_rows_flag_censoring_on_either_side():
    import dataclasses

    from uniplan.study.report import StudyResult, claim_rows
    from uniplan.study.spec import StudySpec

    def study(name, source, n_reached):
        spec = StudySpec(name=name, worlds=(), sources=(source,), plans=())
        stats = dataclasses.replace(_stats(50, 40, 60, n_reached, log_sd=0.1), study=name,
                                    source=source)  # fmt: skip
        return StudyResult(spec, [stats], {"seconds": 0.0, "steps_executed": 0}, "db")

    def verdict(random_reached, pi_reached):
        studies = [study("grid-a-random", "random:seed=1", random_reached),
                   study("grid-a-pi", "pi", pi_reached)]  # fmt: skip
        (row,) = claim_rows(studies)
        assert row["claim"].startswith("pi vs pseudorandom")
        return row["verdict"]

    assert verdict(10, 10) == "supported (equivalent within x2)"
    assert verdict(9, 10).endswith("(A censored: its mean is a lower bound)")
    assert verdict(10, 9).endswith("(B censored: its mean is a lower bound)")
    assert verdict(9, 9).endswith("(A and B censored: their means are lower bounds)")
