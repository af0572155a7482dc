"""Calibration by replicate studies with i.i.d. digits (the CI-sized run of
benchmarks/bench_calibration.py, whose table is in docs/baselines.md).

The bounds are those of a calibrated method allowing for Monte Carlo error: with R
replicates the standard error of a coverage near 0.95 is sqrt(0.95 * 0.05 / R), 0.018 at
R = 150, so [0.90, 0.99] is about -2.8 / +2.2 standard errors. The former cluster
bootstrap covered 0.83-0.87 at this spacing and fails the lower bound.
"""

from __future__ import annotations

import pytest

from uniplan.errors import InputError
from uniplan.study.calibration import (
    CALIBRATION_WORLDS,
    coverage_cell,
    doubling_bias,
    tost_cell,
)


@pytest.mark.parametrize("kind", ["open grid", "maze", "lattice"])
def test_intervals_cover_the_exact_mean_at_the_papers_spacing(kind):
    cell = coverage_cell(CALIBRATION_WORLDS[kind], 0.28, n_trials=100, replicates=150)
    assert 0.90 <= cell.coverage <= 0.99, cell
    assert cell.above + cell.below + cell.coverage == pytest.approx(1.0)
    assert 20 <= cell.mean_independent <= 35  # about n * D / (E + D / 2)
    assert cell.ks_reject <= 0.12, cell  # the KS test's size at level 5%


def test_tost_rarely_calls_a_factor_two_comparable():
    cell = tost_cell(CALIBRATION_WORLDS["open grid"], 0.28, n_trials=100, replicates=100)
    assert abs(cell.true_ratio - 2.0) < 1e-6
    assert cell.false_vs_sampled <= 0.12 and cell.false_vs_exact <= 0.12, cell


def test_doubling_bias_doubles_the_exact_mean():
    from uniplan.analysis.hitting import hitting_times
    from uniplan.loading import load_world
    from uniplan.problem import make_problem

    problem = make_problem(load_world("grid:6x6"))
    p, ratio = doubling_bias(problem)
    assert 0.25 < p < 0.75 and p.denominator <= 2**32
    base = hitting_times(problem).expected_steps
    probs = [float(p)] + [(1 - float(p)) / 3] * 3
    assert hitting_times(problem, probs=probs).expected_steps / base == pytest.approx(ratio)
    assert ratio == pytest.approx(2.0, abs=1e-6)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_trials": 1}, "n_trials"),
        ({"replicates": 0}, "replicates"),
        ({"replicates": 10**9}, "replicates"),
        ({"spacing_ratio": 0.0}, "spacing_ratio"),
        ({"spacing_ratio": float("nan")}, "spacing_ratio"),
        ({"seed": -1}, "seed"),
    ],
)
def test_options_are_range_checked(kwargs, match):
    args = {"world": "grid:4x4", "spacing_ratio": 0.28, **kwargs}
    with pytest.raises(InputError, match=match):
        coverage_cell(**args)
