"""Study statistics: the cluster bootstrap and claim verdicts."""

from __future__ import annotations

import numpy as np

from uniplan.study.stats import ConditionStats, bootstrap_ci, compare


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


def _stats(mean, lo, hi, n_reached=10):
    return ConditionStats("s", "w", "pi", "rich", 10, n_reached, 100, mean, lo, hi, mean,
                          1, 99, 5.0, 10)  # fmt: skip


def test_verdicts():
    a, b = _stats(50, 40, 60), _stats(52, 45, 58)
    assert compare(a, b).verdict("comparable").startswith("consistent")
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
        stats = dataclasses.replace(_stats(50, 40, 60, n_reached), study=name, source=source)
        return StudyResult(spec, [stats], {"seconds": 0.0, "steps_executed": 0}, "db")

    def verdict(random_reached, pi_reached):
        studies = [study("grid-a-random", "random:seed=1", random_reached),
                   study("grid-a-pi", "pi", pi_reached)]  # fmt: skip
        (row,) = claim_rows(studies)
        assert row["claim"].startswith("pi vs pseudorandom")
        return row["verdict"]

    assert verdict(10, 10) == "consistent (CIs overlap)"
    assert verdict(9, 10).endswith("(A censored: its mean is a lower bound)")
    assert verdict(10, 9).endswith("(B censored: its mean is a lower bound)")
    assert verdict(9, 9).endswith("(A and B censored: their means are lower bounds)")
