"""``uniplan expect``: JSON shape, agreement with the library, one-line errors."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.analysis.hitting import hitting_times
from uniplan.cli.main import app
from uniplan.loading import load_world
from uniplan.problem import Problem

runner = CliRunner()
WORLD = "random:20x20:density=0.25:seed=1"


def _json(args):
    result = runner.invoke(app, ["expect", *args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def _error(args, match):
    result = runner.invoke(app, ["expect", *args])
    assert result.exit_code == 2, result.output
    assert match in result.stderr and "Traceback" not in result.output
    assert result.stderr.splitlines() == [result.stderr.strip()]


def test_expect_json_matches_library():
    data = _json(["--world", "grid:8x8", "--start", "0,0", "--goal", "7,7", "--quantiles", "0.5"])
    for key in ("expected_steps", "std_steps", "quantiles", "method", "residual"):
        assert key in data
    ht = hitting_times(Problem(load_world("grid:8x8"), (0, 0), (7, 7)))
    assert data["expected_steps"] == pytest.approx(ht.expected_steps, rel=1e-12)
    assert data["quantiles"] == {"0.5": int(ht.quantiles([0.5])[0])}
    assert data["method"] == "direct" and data["residual"] < 1e-9


def test_expect_probs_and_human_output():
    data = _json(
        ["--world", WORLD, "--start", "0,0", "--goal", "19,19", "--probs", "0.2,0.3,0.2,0.3"]
    )
    assert data["probs"] == [0.2, 0.3, 0.2, 0.3] and data["symmetric"] is False
    result = runner.invoke(
        app, ["expect", "--world", "grid:5x5", "--start", "0,0", "--goal", "4,4"]
    )
    assert result.exit_code == 0 and "E[tau] = " in result.stdout


@pytest.mark.parametrize(
    ("extra", "match"),
    [
        (["--probs", "0.5,0.5"], "--probs: expected 4 probabilities"),
        (["--probs", "0.5,0.5,0.5,-0.5"], "--probs[3]: expected a real number >= 0"),
        (["--probs", "0.3,0.3,0.3,0.3"], "--probs: expected probabilities summing to 1"),
        (["--probs", "a,b"], "--probs"),
        (["--quantiles", "0,0.5"], "--quantiles: expected levels in (0, 1)"),
        (["--quantiles", "0.5,1"], "--quantiles: expected levels in (0, 1)"),
        (["--probs", "0.5,0.5,0,0"], "infinite: state (0,0)"),
    ],
)
def test_expect_bad_input(extra, match):
    _error(["--world", "grid:4x4", "--start", "0,0", "--goal", "3,3", *extra], match)


def test_expect_refuses_a_system_float64_cannot_solve():
    args = ["expect", "--world", "random:60x60:density=0.25:seed=2",
            "--probs", "0.4,0.1,0.1,0.4", "--json"]  # fmt: skip
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    out = json.loads(result.stdout)
    assert set(out) == {"error"} and "too ill-conditioned for float64" in out["error"]
