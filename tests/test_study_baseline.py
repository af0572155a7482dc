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


def _apart(steps):
    """Windows of independent draws laid back to back."""
    steps = np.asarray(steps, dtype=np.float64)
    starts = np.concatenate([[0], np.cumsum(steps)[:-1]]).astype(np.int64)
    return steps, starts, starts + steps.astype(np.int64)


def test_exact_draws_pass(exact):
    c = compare_to_exact(*_apart(_draws(exact, 600, 1)), exact)
    assert c.mean_in_ci and c.ks_pvalue > 0.01 and c.n_effective == 600
    assert c.smallest_margin < 0.15 and c.equivalent(0.15) and not c.equivalent(0.0)


def test_scaled_draws_fail(exact):
    c = compare_to_exact(*_apart(1.5 * _draws(exact, 600, 2)), exact)
    assert not c.mean_in_ci and c.ks_pvalue < 1e-6 and c.smallest_margin > 0.3


def test_overlapping_windows_count_once(exact):
    """Ten trials inside each window (merged walks): only the first of each is kept."""
    draws = _draws(exact, 50, 3)
    steps, starts, ends = _apart(draws)
    many = np.repeat(steps, 10)
    many_starts = np.repeat(starts, 10) + np.tile(np.arange(10), 50) * 0
    c = compare_to_exact(many, many_starts, np.repeat(ends, 10), exact)
    one_each = compare_to_exact(steps, starts, ends, exact)
    assert c.n_effective == 50 and c.n_trials == 500
    assert c.ks_statistic == pytest.approx(one_each.ks_statistic)
    assert (c.ci_low, c.ci_high) == pytest.approx((one_each.ci_low, one_each.ci_high))


def test_bad_input(exact):
    with pytest.raises(InputError, match="steps"):
        compare_to_exact([1.0], [0], [1], exact)
    with pytest.raises(InputError, match="censored"):
        compare_to_exact([1.0, -1.0], [0, 1], [1, 2], exact)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_merged_walks_of_iid_digits_pass_on_their_disjoint_trials(exact, seed):
    """Trials 5 digits apart merge into few walks; the i.i.d. law must still pass."""
    from uniplan import engine
    from uniplan.digits import get_source
    from uniplan.plans import make_plan

    problem = Problem(load_world("grid:6x6"), (0, 0), (5, 5))
    ts = engine.trials(problem, make_plan("rich", get_source(f"random:seed={seed}")),
                       n=2000, spacing=5)  # fmt: skip
    c = compare_to_exact(ts.steps, ts.offsets, ts.window_ends, exact)
    assert c.n_clusters < 200 and c.n_effective < 100  # about 10,000 digits / E = 170
    assert c.ks_pvalue > 0.01
