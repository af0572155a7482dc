"""``uniplan run`` and ``uniplan trials``: JSON shapes, tables, files, error exits."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app
from uniplan.engine import run, trials
from uniplan.loading import load_world
from uniplan.plans import RichPlan
from uniplan.problem import Problem

runner = CliRunner()
WORLD = "maze:5x5:seed=1"


def _json(args):
    result = runner.invoke(app, [*args, "--json"])
    return result, json.loads(result.stdout)


def test_run_json_matches_the_library():
    result, data = _json(["run", "--world", WORLD, "--source", "pi", "--offset", "7"])
    assert result.exit_code == 0, result.output
    expected = run(Problem(load_world(WORLD)), RichPlan("pi", 7), 10_000_000)
    assert data["steps"] == expected.steps and data["visited"] == expected.visited
    assert data["reached"] is True and data["offset"] == 7
    assert data["world"] == WORLD and data["source"] == "pi"
    assert data["start"] == [1, 1] and data["goal"] == [[9, 9]]


def test_run_not_reached_gives_null_steps():
    result, data = _json(["run", "--world", WORLD, "--max-steps", "3"])
    assert result.exit_code == 0
    assert data["steps"] is None and data["reached"] is False


def test_run_start_goal_and_radius():
    result, data = _json(["run", "--world", WORLD, "--start", "9,9", "--goal", "1,1"])
    assert result.exit_code == 0 and data["start"] == [9, 9] and data["goal"] == [[1, 1]]
    result = runner.invoke(app, ["run", "--world", WORLD, "--goal", "9,9", "--goal-radius", "2"])
    assert result.exit_code == 2  # a goal ball is a continuous world's; grids take goal cells
    assert "goal_radius: applies to continuous worlds only" in result.stderr


def test_run_human_output_and_figure(tmp_path):
    fig = tmp_path / "run.png"
    result = runner.invoke(app, ["run", "--world", WORLD, "--figure", str(fig)])
    assert result.exit_code == 0, result.output
    assert "states visited" in result.stdout
    assert fig.stat().st_size > 0


def test_trials_json_shape_and_files(tmp_path):
    csv_path, out_path = tmp_path / "t.csv", tmp_path / "t.json"
    result, data = _json(
        [
            "trials",
            "--world",
            WORLD,
            "--n",
            "4",
            "--spacing",
            "50",
            "--csv",
            str(csv_path),
            "--out-json",
            str(out_path),
        ]
    )
    assert result.exit_code == 0, result.output
    assert [t["offset"] for t in data["trials"]] == [0, 50, 100, 150]
    assert set(data["trials"][0]) == {"offset", "steps", "reached", "visited"}
    assert data["summary"]["n"] == 4
    expected = trials(Problem(load_world(WORLD)), "pi", n=4, spacing=50)
    assert [t["steps"] for t in data["trials"]] == expected.steps.tolist()
    assert csv_path.read_text().startswith("offset,steps,reached,visited")
    assert json.loads(out_path.read_text())["trials"] == data["trials"]


@pytest.mark.parametrize("mode", ["merge", "auto"])
def test_trials_coalesced_same_answer(mode):
    args = ["trials", "--world", WORLD, "--n", "20", "--spacing", "30"]
    _, plain = _json([*args, "--coalesce", "off"])
    _, merged = _json([*args, "--coalesce", mode, "--threads", "1"])
    assert plain["trials"] == merged["trials"]
    assert plain["coalesced"] == "off" and merged["coalesced"] == "merge"


def test_trials_table_and_figure(tmp_path):
    fig = tmp_path / "hist.png"
    result = runner.invoke(
        app, ["trials", "--world", WORLD, "--n", "3", "--spacing", "10", "--figure", str(fig)]
    )
    assert result.exit_code == 0, result.output
    assert "summary" in result.stdout and "median" in result.stdout
    assert fig.stat().st_size > 0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["run", "--world", WORLD, "--max-steps", "0"], "max_steps"),
        (["run", "--world", WORLD, "--plan", "dynamic"], "needs a continuous world; "),
        (["run", "--world", WORLD, "--plan", "nosuch"], "plan: expected one of rich"),
        (["trials", "--world", WORLD, "--coalesce", "sweep"], "--coalesce"),
        (["trials", "--world", WORLD, "--coalesce", "none"], "--coalesce"),
        (["run", "--world", WORLD, "--goal", "0,0"], "blocked"),
        (["run", "--world", WORLD, "--start", "99,1"], "outside"),
        (["run", "--world", WORLD, "--start", "a,b"], "expected integers"),
        (["run", "--world", "nosuch.map"], "nosuch.map"),
        (["run", "--world", WORLD, "--source", "nosuch"], "nosuch"),
        (["trials", "--world", WORLD, "--max-steps", "-1"], "max_steps"),
        (["run", "--world", WORLD, "--w", "2"], "w: does not apply to a rich plan"),
        (["trials", "--world", WORLD, "--s0", "0.1"], "s0: does not apply to a rich plan"),
        (["run", "--world", WORLD, "--collision", "segment"], "collision: applies to continuous"),
        (["run", "--world", WORLD, "--plan", "rich:w=2"], "w: does not apply to a rich plan"),
    ],
)
def test_errors_exit_2_with_one_line(args, message):
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert "Traceback" not in result.output
    assert len(result.stderr.splitlines()) == 1
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 2
    assert "error" in json.loads(result.stdout.splitlines()[0])


def test_cells_have_as_many_coordinates_as_the_world_has_axes():
    _, one_d = _json(["run", "--world", "grid:10", "--start", "0", "--goal", "5"])
    assert one_d["reached"] and one_d["goal"] == [[5]]
    _, three_d = _json(["run", "--world", "grid:4x4x4", "--goal", "3,3,3"])
    assert three_d["reached"] and three_d["goal"] == [[3, 3, 3]]
    for world, goal, message in (
        ("grid:10", "5,1", "--goal '5,1': expected 1 coordinate 'x' (1-D world), got 2"),
        ("grid:4x4x4", "3,3", "--goal '3,3': expected 3 coordinates 'x,y,z' (3-D world), got 2"),
        (WORLD, "1", "--goal '1': expected 2 coordinates 'x,y' (2-D world), got 1"),
    ):
        result = runner.invoke(app, ["run", "--world", world, "--goal", goal])
        assert result.exit_code == 2 and result.stderr.splitlines() == [f"error: {message}"]


def test_unreachable_goal_exit_2(tmp_path):
    path = tmp_path / "walled.txt"
    path.write_text("S.#.\n..#G\n")
    result = runner.invoke(app, ["trials", "--world", str(path), "--n", "2"])
    assert result.exit_code == 2 and "reach" in result.output


def test_planar_worlds_are_delegated_with_scale_free_default():
    result, data = _json(["run", "--world", "discs:n=5:seed=1", "--max-steps", "100000"])
    assert result.exit_code == 0, result.output
    assert data["plan"] == "scale-free" and isinstance(data["reached"], bool)
    result, data = _json(
        ["trials", "--world", "discs:n=5:seed=1", "--n", "2", "--spacing", "100", "--max-steps",
         "100000"]
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert [t["offset"] for t in data["trials"]] == [0, 100]


def test_trials_interrupted_writes_what_finished(tmp_path, monkeypatch):
    import uniplan.engine as engine

    real = engine.trials

    def interrupted(*args, **kwargs):
        done = real(*args, **{**kwargs, "n": 2})
        partial = engine.TrialSet(
            offsets=done.offsets, steps=done.steps, reached=done.reached,
            visited=done.visited, complete=False,
        )  # fmt: skip
        raise engine.TrialsInterrupted(partial)

    monkeypatch.setattr(engine, "trials", interrupted)
    csv_path = tmp_path / "part.csv"
    result = runner.invoke(
        app, ["trials", "--world", WORLD, "--n", "50", "--csv", str(csv_path), "--json"]
    )
    assert result.exit_code == 130
    data = json.loads(result.stdout)
    assert data["complete"] is False and len(data["trials"]) == 2
    assert len(csv_path.read_text().splitlines()) == 3
    assert "interrupted: 2 of 50 trials" in result.output


def test_unwritable_outputs_fail_before_the_run(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    base = ["trials", "--world", WORLD, "--n", "2"]
    for args, message in [
        ([*base, "--parquet", str(tmp_path)], "--parquet"),
        ([*base, "--csv", str(blocker / "t.csv")], "--csv"),
        ([*base, "--figure", str(tmp_path / "h.txt")], "--figure"),
        (["run", "--world", WORLD, "--figure", str(blocker / "r.png")], "--figure"),
    ]:
        result = runner.invoke(app, [*args, "--json"])
        assert result.exit_code == 2, result.output
        assert message in json.loads(result.stdout)["error"]
        assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.output


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--spacing", str(10**19)], "beyond 2^63 - 1"),
        (["--max-steps", str(10**19)], "beyond 2^63 - 1"),
        (["--n", str(10**14)], "'--n'"),
    ],
)
def test_trials_beyond_64_bit_positions_or_memory(args, message):
    for world in (WORLD, "discs:n=3:seed=1"):
        result = runner.invoke(app, ["trials", "--world", world, "--n", "3", *args, "--json"])
        assert result.exit_code == 2, result.output
        assert message in json.loads(result.stdout)["error"]
        assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.output
