"""Digit statistics against naive counting, and known properties of the sources."""

from __future__ import annotations

import numpy as np
import pytest

from naive_theory import complete_at, run_lengths, word_counts
from uniplan.analysis import digit_stats, source_stats
from uniplan.errors import InputError


def test_counts_richness_and_runs_match_naive():
    digits = np.random.default_rng(0).integers(0, 4, 5000).astype(np.uint8)
    stats = digit_stats(digits, 4, 4)
    for w in stats.words:
        naive = word_counts(digits.tolist(), 4, w.k)
        assert int(w.counts.sum()) == sum(naive.values()) == digits.size - w.k + 1
        assert sorted(w.counts[w.counts > 0].tolist()) == sorted(naive.values())
        assert w.complete_at == complete_at(digits.tolist(), 4, w.k)
    runs = run_lengths(digits.tolist())
    assert stats.runs.n_runs == len(runs) and stats.runs.longest == max(runs)
    assert stats.runs.mean == pytest.approx(np.mean(runs))
    assert stats.runs.histogram.sum() == len(runs)
    assert stats.runs.expected_histogram.sum() == pytest.approx(len(runs))
    start = stats.runs.longest_at
    assert len(set(digits[start : start + stats.runs.longest].tolist())) == 1


def test_chi_square_on_blocks():
    from scipy import stats as sps

    digits = np.random.default_rng(1).integers(0, 2, 4000).astype(np.uint8)
    w = digit_stats(digits, 2, 2).words[1]
    blocks = digits.reshape(-1, 2)
    observed = np.bincount(blocks[:, 0] * 2 + blocks[:, 1], minlength=4)
    expected = sps.chisquare(observed)
    assert w.chi2 == pytest.approx(expected.statistic) and w.p_value == pytest.approx(
        expected.pvalue
    )
    assert w.dof == 3 and w.n_blocks == 2000


def test_uniform_random_passes_and_biased_fails():
    good = np.random.default_rng(2).integers(0, 4, 200_000).astype(np.uint8)
    assert min(w.p_value for w in digit_stats(good, 4, 3).words) > 1e-4
    bad = good.copy()
    bad[::50] = 0
    assert digit_stats(bad, 4, 1).words[0].p_value < 1e-10


def test_pi_and_champernowne_prefixes():
    pi = source_stats("pi", 4, 0, 100_000, 3)
    champ = source_stats("champernowne", 4, 0, 100_000, 3)
    assert pi.source == "pi" and all(w.p_value > 1e-4 for w in pi.words)
    assert all(w.p_value < 1e-10 for w in champ.words)
    assert pi.to_json()["richness_profile"] == pi.richness_profile
    assert pi.words[0].complete_at == 4  # 3 0 2 1 ...


@pytest.mark.parametrize(
    ("base", "max_k", "count", "match"),
    [
        (4, 0, 100, "max_k"),
        (4, 9, 100, "max_k"),
        (10, 8, 100, "allows k up to 7"),
        (4, 3, 2, "count"),
        (1, 1, 10, "base"),
    ],
)
def test_bad_input(base, max_k, count, match):
    with pytest.raises(InputError, match=match):
        source_stats("pi", base, 0, count, max_k)


def test_digits_out_of_base():
    with pytest.raises(InputError, match="below base"):
        digit_stats(np.array([0, 5], dtype=np.uint8), 4, 1)


def test_drift_of_a_straight_walk_and_of_random_digits():
    straight = np.ones(4000, dtype=np.uint8)  # always "right": displacement W per window
    drift = digit_stats(straight, 4, 1).drift
    assert drift.n_windows == 4 and drift.rms_ratio == pytest.approx(np.sqrt(1000))
    assert drift.max_displacement == 1000
    noise = np.random.default_rng(3).integers(0, 4, 400_000).astype(np.uint8)
    assert 0.85 < digit_stats(noise, 4, 1).drift.rms_ratio < 1.15
    assert digit_stats(noise % 3, 3, 1).drift is None  # odd base: no lattice walk
