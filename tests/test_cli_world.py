"""`uniplan world info|show`: JSON keys, PNG output, one-line errors with exit code 2."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app

runner = CliRunner()


def _json(result):
    assert result.stdout.count("\n") == 1, result.stdout
    return json.loads(result.stdout)


def test_info_json_keys_and_values():
    result = runner.invoke(app, ["world", "info", "maze:5x5:seed=1", "--json"])
    assert result.exit_code == 0, result.output
    info = _json(result)
    for key in ("width", "height", "free", "n_states", "n_actions", "components", "start", "goal"):
        assert key in info
    assert (info["width"], info["height"], info["n_actions"]) == (11, 11, 4)
    assert info["free"] == info["n_states"] == 5 * 5 + 24
    assert info["components"] == 1
    assert info["start"] == [1, 1] and info["goal"] == [[9, 9]]
    assert info["reachable"] is True and info["distance"] >= 16


def test_info_human_table(tmp_path):
    path = tmp_path / "m.txt"
    path.write_text("S.#\n..G\n")
    result = runner.invoke(app, ["world", "info", str(path)])
    assert result.exit_code == 0
    assert "components" in result.stdout and "m.txt" in result.stdout


def test_info_reports_unreachable_goal(movingai_dir):
    room = str(movingai_dir / "room-64-64-16.map")
    result = runner.invoke(
        app, ["world", "info", room, "--start", "1,0", "--goal", "63,63", "--json"]
    )
    info = _json(result)
    assert info["components"] == 2 and info["reachable"] is False and info["distance"] is None
    assert info["start"] == [1, 0] and info["goal"] == [[63, 63]]


def test_show_writes_png(tmp_path):
    from PIL import Image

    out = tmp_path / "maze.png"
    result = runner.invoke(app, ["world", "show", "maze:6x4:seed=2", "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    info = _json(result)
    assert info["path"] == str(out) and info["width"] == 13 and info["height"] == 9
    with Image.open(out) as img:
        assert img.size[0] > 50


def test_show_default_name_and_human_output(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["world", "show", "random:20x10:density=0.2:seed=1"])
    assert result.exit_code == 0, result.output
    expected = tmp_path / "random_20x10_density_0.2_seed_1.png"
    assert expected.is_file()
    assert f"wrote {expected.name}" in result.stdout and "20x10" in result.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["world", "info", "random:10x10:dens=3"], "unknown key 'dens'"),
        (["world", "info", "random:10x10", "--start", "99,0"], r"start (99,0) is outside"),
        (["world", "info", "maze:3x3", "--goal", "0,0"], "goal (0,0) is blocked"),
        (["world", "info", "maze:3x3", "--goal", "a,b"], "expected integers"),
        (["world", "info", "nowhere.map"], "nowhere.map: no such file"),
        (["world", "show", "grid:2x2x2"], "only 2-D grid worlds"),
        (["world", "show", "grid:2x2", "--out", "x.jpg"], "expected a .png"),
        (["world", "info", "grid:100000x100000"], "too many cells"),
        (["world", "info", "random:30000x30000:seed=1"], "too many cells"),
        (["world", "info", "grid:1000x1000x1000"], "too many cells"),
        (["world", "info", "."], "world '.': is a folder"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, message):
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert message in result.stderr
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("error: ")
    assert "Traceback" not in result.output


def test_bad_text_map_names_file_and_line(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("...\n.x.\n")
    result = runner.invoke(app, ["world", "info", str(path), "--json"])
    assert result.exit_code == 2
    assert "bad.txt, line 2, column 2: unknown character 'x'" in _json(result)["error"]


def test_info_of_a_planar_world():
    info = _json(runner.invoke(app, ["world", "info", "discs:n=3:seed=1", "--json"]))
    assert info["kind"] == "continuous" and len(info["discs"]) == 3 and info["n_obstacles"] == 3
    assert (info["start"], info["goal"], info["goal_radius"]) == ([0.05, 0.95], [0.9, 0.1], 0.05)
    moved = ["world", "info", "discs:n=3:seed=1", "--start", "0.2,0.3", "--goal", "0.6,0.4"]
    info = _json(runner.invoke(app, [*moved, "--json"]))
    assert (info["start"], info["goal"]) == ([0.2, 0.3], [0.6, 0.4])


def test_show_a_planar_world(tmp_path):
    out = tmp_path / "discs.png"
    args = ["world", "show", "discs:n=5:seed=1", "--start", "0.1,0.1", "--out", str(out)]
    info = _json(runner.invoke(app, [*args, "--json"]))
    assert info["path"] == str(out) and info["start"] == [0.1, 0.1]
    from PIL import Image

    with Image.open(out) as image:
        assert image.size[0] > 300 and image.size[1] > 300
        pixels = np.asarray(image.convert("RGB"))
    assert (np.abs(pixels.astype(int) - [214, 39, 40]).sum(axis=2) < 60).any()  # start: red
    bad = runner.invoke(app, ["world", "show", "discs:n=5:seed=1", "--start", "5,5"])
    assert bad.exit_code == 2  # the error names the world (issue 14 D14), then the start
    assert bad.stderr.startswith("error: discs:n=5:seed=1: start [5.0, 5.0]")
