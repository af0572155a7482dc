"""uniplan bench movingai / minigrid / ompl: JSON on stdout, errors exit 2."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app

runner = CliRunner()

MAP = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n"
SCEN = "version 1\n0\ttiny.map\t4\t3\t0\t0\t3\t2\t4.41421356\n"


def _json(result) -> dict:
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_bench_movingai_json_and_figure(tmp_path):
    (tmp_path / "tiny.map").write_text(MAP)
    (tmp_path / "tiny.scen").write_text(SCEN)
    figure = tmp_path / "movingai.png"
    result = runner.invoke(
        app,
        [
            "bench",
            "movingai",
            str(tmp_path),
            "--offsets",
            "2",
            "--spacing",
            "10",
            "--figure",
            str(figure),
            "--json",
        ],
    )
    data = _json(result)
    assert data["by_map"][0]["n_runs"] == 2 and data["scenarios"][0]["optimal4"] == 5
    assert figure.stat().st_size > 0


def test_bench_movingai_table(tmp_path):
    (tmp_path / "tiny.map").write_text(MAP)
    (tmp_path / "tiny.scen").write_text(SCEN)
    result = runner.invoke(app, ["bench", "movingai", str(tmp_path), "--offsets", "1"])
    assert result.exit_code == 0 and "tiny.map" in result.stdout


def test_bench_movingai_bad_folder(tmp_path):
    result = runner.invoke(app, ["bench", "movingai", str(tmp_path / "nope"), "--json"])
    assert result.exit_code == 2
    assert "expected a folder" in json.loads(result.stdout)["error"]
    assert "Traceback" not in result.output


def test_bench_minigrid_skips_and_runs():
    pytest.importorskip("minigrid")
    result = runner.invoke(
        app,
        [
            "bench",
            "minigrid",
            "--env",
            "MiniGrid-Empty-5x5-v0",
            "--env",
            "MiniGrid-WFC-MazeSimple-v0",
            "--offsets",
            "1",
            "--max-steps",
            "20000",
            "--json",
        ],
    )
    data = _json(result)
    ok, skipped = data["envs"]
    assert ok["status"] == "ok" and ok["agree"] is True
    assert skipped["status"] == "skipped" and "failed to build" in skipped["reason"]


def test_bench_ompl_json():
    pytest.importorskip("ompl")
    result = runner.invoke(
        app,
        [
            "bench",
            "ompl",
            "--world",
            "discs:n=4:seed=1",
            "--n",
            "1",
            "--max-steps",
            "20000",
            "--json",
        ],
    )
    data = _json(result)
    methods = [row["method"] for row in data["worlds"][0]["rows"]]
    assert methods[:2] == ["RRT", "RRTConnect"] and len(methods) == 6


def test_bench_ompl_bad_world():
    pytest.importorskip("ompl")
    result = runner.invoke(app, ["bench", "ompl", "--world", "discs:n=x", "--json"])
    assert result.exit_code == 2 and "error" in json.loads(result.stdout)


def test_bench_minigrid_figure(tmp_path):
    pytest.importorskip("minigrid")
    figure = tmp_path / "minigrid.png"
    result = runner.invoke(
        app,
        [
            *("bench", "minigrid", "--env", "MiniGrid-Empty-5x5-v0", "--offsets", "2"),
            *("--max-steps", "20000", "--figure", str(figure), "--json"),
        ],
    )
    data = _json(result)
    assert data["figure"] == str(figure) and figure.stat().st_size > 1000
    assert data["envs"][0]["status"] == "ok"


def test_bench_conflicting_or_unwritable_options(tmp_path):
    (tmp_path / "tiny.map").write_text(MAP)
    (tmp_path / "tiny.scen").write_text(SCEN)
    for args, message in [
        (["minigrid", "--env", "MiniGrid-Empty-5x5-v0", "--all"], "--all"),
        (["movingai", str(tmp_path), "--figure", str(tmp_path / "m.csv")], "--figure"),
        (["ompl", "--figure", str(tmp_path)], "--figure"),
    ]:
        result = runner.invoke(app, ["bench", *args, "--json"])
        assert result.exit_code == 2, result.output
        assert message in json.loads(result.stdout)["error"]
        assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.output
