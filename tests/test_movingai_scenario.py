"""One Moving AI scenario by index: ``run/trials --world FILE.scen --scenario K`` and
``uniplan.bridges.scenario_problem`` (issue 22 item 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app
from uniplan.errors import InputError, UniplanError

MAP = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n"
#: two scenarios: (0,0) -> (3,2) and (0,1) -> (3,1)
SCEN = "version 1\n0\t{m}\t4\t3\t0\t0\t3\t2\t5\n1\t{m}\t4\t3\t0\t1\t3\t1\t5\n"


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _cli(*args: str):
    return CliRunner().invoke(app, list(args))


def _error_line(result) -> str:
    assert result.exit_code == 2, result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    return lines[0]


LAYOUTS = {
    "flat": ("tiny.map", "tiny.map.scen", "tiny.map"),
    "downloaded": ("maps/dao/tiny.map", "scen/tiny.map.scen", "maps/dao/tiny.map"),
    "beside the scen": ("bench/maps/dao/tiny.map", "bench/tiny.map.scen", "maps/dao/tiny.map"),
    "siblings": ("maps/tiny.map", "scen/tiny.map.scen", "tiny.map"),
    "mapf": ("mapf-map/tiny.map", "mapf-scen-even/scen-even/tiny.map.scen", "tiny.map"),
}


@pytest.mark.parametrize("layout", sorted(LAYOUTS))
def test_python_scenario_problem_in_every_layout(tmp_path, layout):
    from uniplan.bridges import scenario_problem
    from uniplan.engine import run

    map_at, scen_at, ref = LAYOUTS[layout]
    _write(tmp_path / map_at, MAP)
    scen = _write(tmp_path / scen_at, SCEN.format(m=ref))
    for k, (start, goal) in enumerate([((0, 0), (3, 2)), ((0, 1), (3, 1))]):
        problem = scenario_problem(scen, k)
        assert problem.start_cell == start and problem.to_json()["goal"] == [list(goal)]
        assert problem.distance == 5
        assert run(problem, "pi", max_steps=10**6).reached


def test_cli_run_and_trials_by_index(tmp_path):
    _write(tmp_path / "maps" / "dao" / "tiny.map", MAP)
    scen = _write(tmp_path / "scen" / "tiny.map.scen", SCEN.format(m="maps/dao/tiny.map"))
    for k, (start, goal) in enumerate([([0, 0], [3, 2]), ([0, 1], [3, 1])]):
        res = _cli("run", "--world", str(scen), "--scenario", str(k), "--json")
        assert res.exit_code == 0, res.output
        out = json.loads(res.stdout)
        assert out["start"] == start and out["goal"] == [goal] and out["scenario"] == k
        assert out["reached"] and out["map"].endswith("tiny.map") and out["distance"] == 5
    res = _cli("trials", "--world", str(scen), "--scenario", "1", "--n", "3", "--json")
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert out["start"] == [0, 1] and out["goal"] == [[3, 1]] and len(out["trials"]) == 3


def test_scen_without_scenario_names_the_option(tmp_path):
    from uniplan.loading import load_world

    _write(tmp_path / "tiny.map", MAP)
    scen = _write(tmp_path / "tiny.map.scen", SCEN.format(m="tiny.map"))
    for command in ("run", "trials"):
        assert "--scenario" in _error_line(_cli(command, "--world", str(scen)))
    with pytest.raises(UniplanError, match=r"--scenario K .*scenario_problem") as info:
        load_world(scen)
    assert "\n" not in str(info.value)
    assert "--scenario" in _error_line(_cli("world", "info", str(scen)))


def test_scenario_errors_are_one_line(tmp_path):
    _write(tmp_path / "tiny.map", MAP)
    scen = _write(tmp_path / "tiny.map.scen", SCEN.format(m="tiny.map"))
    line = _error_line(_cli("run", "--world", str(scen), "--scenario", "2"))
    assert "expected 0..1" in line and "2 scenarios" in line
    line = _error_line(_cli("run", "--world", str(scen), "--scenario", "0", "--start", "1,0"))
    assert "--start" in line
    line = _error_line(_cli("run", "--world", "grid:3x3", "--scenario", "0"))
    assert "--scenario" in line and ".scen" in line
    lost = _write(tmp_path / "x" / "lost.scen", SCEN.format(m="nowhere.map"))
    assert "not found" in _error_line(_cli("run", "--world", str(lost), "--scenario", "0"))
    wrong = _write(tmp_path / "w.scen", SCEN.format(m="tiny.map").replace("\t4\t3\t", "\t5\t3\t"))
    assert "expected a 4x3 map" in _error_line(
        _cli("run", "--world", str(wrong), "--scenario", "0")
    )


def test_maps_option_is_searched_first(tmp_path):
    _write(tmp_path / "elsewhere" / "a" / "b" / "tiny.map", MAP)  # too deep to be guessed
    scen = _write(tmp_path / "s" / "tiny.map.scen", SCEN.format(m="maps/dao/tiny.map"))
    args = ["run", "--world", str(scen), "--scenario", "0", "--json"]
    assert "--maps" in _error_line(_cli(*args))
    res = _cli(*args, "--maps", str(tmp_path / "elsewhere"))
    assert res.exit_code == 0, res.output


def test_missing_start_names_the_start_option(tmp_path):
    """A PNG can carry no S mark: the refusal names --start, not a mark alone."""
    from png_bytes import png

    path = tmp_path / "m.png"
    path.write_bytes(png(4, 4))
    line = _error_line(_cli("run", "--world", str(path)))
    assert "--start" in line and "no start" in line
    line = _error_line(_cli("run", "--world", str(path), "--start", "0,0"))
    assert "--goal" in line


def test_two_real_scenarios_by_index(movingai_dir):
    from uniplan.bridges import scenario_problem
    from uniplan.bridges.movingai_files import read_scen

    scen = movingai_dir / "maze-32-32-4-even-1.scen"
    rows = read_scen(scen)
    for k in (0, 3):
        res = _cli("run", "--world", str(scen), "--scenario", str(k), "--json")
        assert res.exit_code == 0, res.output
        out = json.loads(res.stdout)
        assert out["start"] == list(rows[k].start) and out["goal"] == [list(rows[k].goal)]
        assert scenario_problem(scen, k).start_cell == rows[k].start


def test_index_must_be_an_integer(tmp_path):
    from uniplan.bridges import scenario_problem

    _write(tmp_path / "tiny.map", MAP)
    scen = _write(tmp_path / "tiny.map.scen", SCEN.format(m="tiny.map"))
    with pytest.raises(InputError, match=r"expected 0\.\.1"):
        scenario_problem(scen, True)
