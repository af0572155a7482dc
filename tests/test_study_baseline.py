"""Sampled steps against the exact law: true samples pass, distorted samples fail."""

from __future__ import annotations

import numpy as np
import pytest

from uniplan.analysis.hitting import hitting_times
from uniplan.errors import InputError
from uniplan.loading import load_world
from uniplan.problem import Problem
from uniplan.study.baseline import compare_to_exact


@pytest.fixture(scope="module")
def exact():
    return hitting_times(Problem(load_world("grid:6x6"), (0, 0), (5, 5)))


def _draws(exact, n, seed):
    """Exact draws of tau by inverting the exact CDF."""
    levels = np.random.default_rng(seed).uniform(1e-9, 1 - 1e-9, n)
    return exact.quantiles(levels)


def test_exact_draws_pass(exact):
    steps = _draws(exact, 600, 1)
    c = compare_to_exact(steps, np.arange(steps.size), exact)
    assert c.mean_in_ci and c.ks_pvalue > 0.01 and c.n_clusters == 600
    assert c.smallest_margin < 0.15 and c.equivalent(0.15) and not c.equivalent(0.0)


def test_scaled_draws_fail(exact):
    steps = 1.5 * _draws(exact, 600, 2)
    c = compare_to_exact(steps, np.arange(steps.size), exact)
    assert not c.mean_in_ci and c.ks_pvalue < 1e-6 and c.smallest_margin > 0.3


def test_clusters_count_once_in_the_fit(exact):
    steps = np.repeat(_draws(exact, 50, 3), 10)  # 50 walks, each shared by 10 trials
    hits = np.repeat(np.arange(50), 10)
    c = compare_to_exact(steps, hits, exact)
    assert c.n_clusters == 50 and c.n_trials == 500
    naive = compare_to_exact(steps, np.arange(500), exact)
    assert (c.ci_high - c.ci_low) > 2 * (naive.ci_high - naive.ci_low)


def test_bad_input(exact):
    with pytest.raises(InputError, match="steps"):
        compare_to_exact([1.0], [0], exact)
    with pytest.raises(InputError, match="censored"):
        compare_to_exact([1.0, -1.0], [0, 1], exact)


def test_copies_in_a_cluster_weigh_as_one_draw_in_the_ks_test(exact):
    distinct = _draws(exact, 50, 3)
    steps, hits = np.repeat(distinct, 10), np.repeat(np.arange(50), 10)
    c = compare_to_exact(steps, hits, exact)
    one_each = compare_to_exact(distinct, np.arange(50), exact)
    assert c.n_effective == 50 and c.ks_statistic == pytest.approx(one_each.ks_statistic)
    assert c.ks_pvalue == pytest.approx(one_each.ks_pvalue)
    # counted as 500 independent trials the same statistic would look far less likely
    naive = compare_to_exact(steps, np.arange(500), exact)
    assert naive.ks_pvalue < c.ks_pvalue


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_merged_walks_of_iid_digits_pass_the_clustered_tests(exact, seed):
    """Trials 5 digits apart merge into few walks; the i.i.d. law must still pass."""
    from uniplan import engine
    from uniplan.digits import get_source
    from uniplan.plans import make_plan

    problem = Problem(load_world("grid:6x6"), (0, 0), (5, 5))
    ts = engine.trials(problem, make_plan("rich", get_source(f"random:seed={seed}")),
                       n=2000, spacing=5)  # fmt: skip
    steps, offsets = np.asarray(ts.steps), np.asarray(ts.offsets)
    c = compare_to_exact(steps, offsets + steps, exact)
    assert c.n_clusters < 200 and c.n_effective < 60  # heavily clustered
    assert c.ks_pvalue > 0.01
