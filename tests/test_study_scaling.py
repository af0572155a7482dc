"""Scaling study: power-law fits, exact series, CLI and bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from uniplan.analysis.hitting import hitting_times
from uniplan.cli.main import app
from uniplan.errors import InputError
from uniplan.loading import load_world
from uniplan.problem import Problem
from uniplan.study.scaling import fit_power_law, scaling_study


def test_fit_recovers_an_exact_power_law():
    sizes = np.array([10.0, 100.0, 1000.0, 10000.0])
    fit = fit_power_law(sizes, 3.0 * sizes**1.5)
    assert fit.exponent == pytest.approx(1.5) and fit.prefactor == pytest.approx(3.0)
    assert fit.low == pytest.approx(1.5) and fit.high == pytest.approx(1.5)
    noisy = fit_power_law(sizes, 3.0 * sizes**1.5 * np.array([1.1, 0.9, 1.05, 0.97]))
    assert noisy.low < 1.5 < noisy.high


def test_study_exact_series_matches_hitting_times():
    result = scaling_study("box2", [3, 4, 6], ["random"], n_trials=5, spacing=10**6)
    assert result.n_states == (9, 16, 36)
    want = hitting_times(Problem(load_world("grid:6x6"), (0, 0), (5, 5))).expected_steps
    assert result.exact[2] == pytest.approx(want)
    assert set(result.fits) == {"exact", "random"} and len(result.sampled["random"]) == 3
    assert 1.0 < result.fits["exact"].exponent < 2.0


def test_bad_family_and_sizes():
    with pytest.raises(InputError, match="family"):
        scaling_study("torus", [2, 3, 4])
    with pytest.raises(InputError, match="sizes"):
        scaling_study("box2", [2, 3])


def test_cli_json_and_figure(tmp_path):
    fig = tmp_path / "s.png"
    args = ["scaling", "--sizes", "3,4,5", "--sources", "none", "--figure", str(fig), "--json"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["n_states"] == [9, 16, 25] and "exact" in data["fits"]
    assert fig.read_bytes()[:4] == b"\x89PNG"


def test_cover_series_bounds_and_cli(tmp_path):
    result = scaling_study("box2", [3, 4, 5], ["pi"], n_trials=3, cover=True)
    assert len(result.cover["pi"]) == 3 and result.cover_fits["pi"] is not None
    for mean, b in zip(result.cover["pi"], result.bounds, strict=True):
        assert b.matthews_lower <= b.matthews_upper and mean > 0 and b.aleliunas > mean
    censored = scaling_study("box2", [3, 4, 5], ["pi"], n_trials=2, cover=True, cover_max_steps=5)
    assert np.isnan(censored.cover["pi"]).all() and censored.cover_fits["pi"] is None
    args = ["scaling", "--sizes", "3,4,5", "--sources", "e", "--trials", "2", "--cover", "--json"]
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert set(data["cover_mean"]) == {"e"} and len(data["cover_bounds"]) == 3
