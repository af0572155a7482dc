"""Schedules of the scale-free plan vs the paper's examples and brute-force definitions."""

from __future__ import annotations

import pytest

from naive_planar import naive_beta, naive_eta, naive_L, naive_phi
from uniplan.continuous import L_w, beta, eta_w, phi, segment_table
from uniplan.errors import InputError


def test_paper_examples():
    assert [beta(n) for n in range(1, 10)] == [1, 1, 2, 2, 2, 3, 3, 3, 3]
    assert [phi(n) for n in range(1, 10)] == [0, 1, 0, 1, 2, 0, 1, 2, 3]


def test_L_w_one_doubles():
    assert [L_w(n, 1.0) for n in range(1, 9)] == [1, 1, 2, 4, 8, 16, 32, 64]


@pytest.mark.parametrize("w", [0.1, 0.3, 0.5, 1.0, 1.5, 2.0, 3.7])
def test_schedules_match_brute_force(w):
    assert [L_w(n, w) for n in range(1, 25)] == [naive_L(n, w) for n in range(1, 25)]
    assert [eta_w(n, w) for n in range(1, 300)] == [naive_eta(n, w) for n in range(1, 300)]


def test_beta_phi_brute_force():
    for n in range(1, 2000):
        assert beta(n) == naive_beta(n)
        assert phi(n) == naive_phi(n)


def test_eta_w_one():
    # partial sums of L_1 are 1, 2, 4, 8, ...: stage n is in segment floor(log2 n) + 1
    assert [eta_w(n) for n in range(1, 17)] == [1, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5]


@pytest.mark.parametrize("w", [0.25, 1.0, 2.0])
def test_segment_table_agrees_with_eta(w):
    first, exps = segment_table(w, 500)
    for n in range(1, 501):
        k = int((first <= n).sum())  # number of segments started by stage n
        assert k == eta_w(n, w)
        assert exps[k - 1] == phi(eta_w(n, w))


def test_exact_ceil_w():
    # L_0.1(1..10) = 1 (sums 1..10); L_0.1(11) = ceil(0.1 * 10). In floats 0.1 * 10 == 1.0,
    # but the float 0.1 is 0.1000000000000000055..., so the exact ceiling is 2.
    assert [L_w(n, 0.1) for n in range(1, 11)] == [1] * 10
    assert L_w(11, 0.1) == 2


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), "x"])
def test_bad_w(bad):
    with pytest.raises(InputError, match="w"):
        L_w(3, bad)


@pytest.mark.parametrize("bad", [0, -3, 1.5, True])
def test_bad_stage(bad):
    with pytest.raises(InputError):
        beta(bad)
