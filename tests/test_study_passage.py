"""Narrow passage study: the world, the fits and bad input."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app
from uniplan.errors import InputError
from uniplan.study.passage import GAP_Y, passage_problem, passage_study


def test_world_has_one_gap_of_width_eps():
    world = passage_problem(0.1).world
    assert world.is_free((0.5, GAP_Y)) and world.is_free((0.5, GAP_Y + 0.049))
    assert not world.is_free((0.5, GAP_Y + 0.051)) and not world.is_free((0.5, GAP_Y - 0.051))
    assert world.is_free((0.3, 0.9))


def test_study_fits_and_json():
    result = passage_study([0.2, 0.1, 0.05], ["dynamic"], n_trials=4, max_steps=500_000)
    assert result.eps == (0.2, 0.1, 0.05) and len(result.pooled("dynamic")) == 3
    data = result.to_json()
    assert set(data["fits"]) == {"dynamic"} and set(data["fits"]["dynamic"]) == {"pi", "pooled"}
    if result.complete("dynamic"):
        fit = data["fits"]["dynamic"]["pooled"]
        assert fit["ci"][0] <= fit["exponent"] <= fit["ci"][1]
    else:
        assert data["fits"]["dynamic"]["pooled"] is None


def test_bad_widths():
    with pytest.raises(InputError, match="eps"):
        passage_study([0.1, 0.05])
    with pytest.raises(InputError, match="eps"):
        passage_problem(1.5)


def test_cli_json():
    args = ["passage", "--eps", "0.2,0.1,0.05", "--plans", "dynamic", "--trials", "3", "--json"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["eps"] == [0.2, 0.1, 0.05]


def test_several_sources_pooled_and_censoring_gives_no_fit():
    result = passage_study([0.2, 0.1, 0.05], ["dynamic", "fixed:s=0.3"], ["pi", "e"],
                           n_trials=3, max_steps=20_000)  # fmt: skip
    assert result.sources == ("pi", "e")
    pi, e = result.cells["dynamic"]["pi"][0], result.cells["dynamic"]["e"][0]
    assert result.pooled("dynamic")[0] == pytest.approx((pi.mean + e.mean) / 2)
    assert 1 <= pi.n_walks <= pi.n_reached == 3
    # a step of 0.3 cannot enter a gap of width <= 0.2 at y ~ 0.54 from y = 0.5
    cells = result.cells["fixed:s=0.3"]["pi"]
    assert cells[0].n_run == 3 and cells[0].n_reached == 0
    assert cells[1].n_run == 0 and cells[2].n_run == 0  # skipped after a fully censored width
    assert result.fits["fixed:s=0.3"]["pooled"] is None and result.fits["fixed:s=0.3"]["pi"] is None
    data = result.to_json()
    skipped = {"run": 0, "reached": None, "mean": None, "mean_at_least": None, "median": None,
               "walks": None}  # fmt: skip
    assert data["by_source"]["fixed:s=0.3"]["pi"][1] == skipped
    assert data["by_source"]["fixed:s=0.3"]["pi"][0]["walks"] == 0
    assert data["verdict"]["answer"] == "not asked"


def _synthetic(means: dict[str, list[float]], reached: dict[str, list[int]], n=10, budget=1e6):
    from uniplan.study.passage import PassageCell, _with_fits

    eps = (0.2, 0.1, 0.05, 0.02)
    cells = {p: {"pi": tuple(PassageCell(n, r, m, m) for m, r in zip(ms, reached[p], strict=True))}
             for p, ms in means.items()}  # fmt: skip
    return _with_fits(eps, tuple(means), ("pi",), cells, n, int(budget))


def test_verdict_rules():
    from uniplan.study.passage import passage_verdict

    full = [10, 10, 10, 10]
    steep = _synthetic(
        {"dynamic": [100, 400, 1600, 10_000], "scale-free:w=1": [100, 140, 200, 310]},
        {"dynamic": full, "scale-free:w=1": full},
    )
    assert passage_verdict(steep)["answer"] == "yes"
    same = _synthetic({"dynamic": [100, 210, 380, 1100], "scale-free:w=1": [100, 190, 420, 900]},
                      {"dynamic": full, "scale-free:w=1": full})  # fmt: skip
    assert passage_verdict(same)["answer"] == "inconclusive"
    cens = _synthetic({"dynamic": [100, 150, 220, 400], "scale-free:w=1": [100, 150, 1e6, 1e6]},
                      {"dynamic": full, "scale-free:w=1": [10, 10, 0, 0]})  # fmt: skip
    v = passage_verdict(cens)
    assert v["answer"] == "no" and v["slope_lower_bound"] > 5
    early = _synthetic({"dynamic": [100, 150, 220, 400], "scale-free:w=1": [100, 1e6, 1e6, 1e6]},
                       {"dynamic": full, "scale-free:w=1": [10, 0, 0, 0]})  # fmt: skip
    assert passage_verdict(early)["answer"] == "inconclusive"  # censored before a 3-point fit


def test_first_fine_stage_follows_the_schedule():
    from uniplan.study.passage import first_fine_stage

    # w = 1: segments double; phi first reaches 5 (step 0.5/32 <= 0.02) at segment 20
    assert first_fine_stage("scale-free:w=1", 0.02) == 2**19
    assert first_fine_stage("dynamic", 0.02) is None
    assert first_fine_stage("scale-free:w=0.5", 0.002) < first_fine_stage("scale-free:w=1", 0.002)


def test_cli_bad_eps_and_figure(tmp_path):
    res = CliRunner().invoke(app, ["passage", "--eps", "0.2,x", "--json"])
    assert res.exit_code == 2 and "--eps" in res.stdout and "Traceback" not in res.output
    fig = tmp_path / "p.png"
    args = ["passage", "--eps", "0.2,0.1,0.05", "--plans", "dynamic", "--sources", "pi,e",
            "--trials", "2", "--figure", str(fig), "--json"]  # fmt: skip
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["sources"] == ["pi", "e"] and fig.read_bytes()[:4] == b"\x89PNG"
