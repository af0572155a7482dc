"""`uniplan run` / `uniplan trials` on planar worlds (delegated to uniplan.cli._planar)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app

runner = CliRunner()
WORLD = "discs:n=20:r=0.03..0.08:seed=1"


def invoke_json(*args):
    result = runner.invoke(app, [*args, "--json"])
    lines = [line for line in result.stdout.splitlines() if line.strip()]
    return result, json.loads(lines[-1]) if lines else None


@pytest.mark.parametrize("plan", ["scale-free", "dynamic", "fixed"])
def test_run_json(plan):
    result, out = invoke_json(
        "run",
        "--world",
        WORLD,
        "--plan",
        plan,
        "--source",
        "random",
        "--seed",
        "1",
        "--offset",
        "0",
        "--max-steps",
        "200000",
    )
    assert result.exit_code == 0, result.output
    assert {"steps", "reached", "visited", "offset", "plan"} <= set(out)
    assert out["plan"] == plan
    assert out["reached"] is (out["steps"] is not None)
    assert out["visited"] >= 1


def test_run_matches_library():
    from uniplan.continuous import (
        ContinuousProblem,
        ScaleFreePlan,
        load_continuous_world,
        run_continuous,
    )
    from uniplan.digits import get_source

    _, out = invoke_json(
        "run",
        "--world",
        WORLD,
        "--plan",
        "scale-free",
        "--source",
        "pi",
        "--offset",
        "1000",
        "--start",
        "0.1,0.9",
        "--goal-radius",
        "0.08",
    )
    problem = ContinuousProblem(load_continuous_world(WORLD), start=(0.1, 0.9), goal_radius=0.08)
    lib = run_continuous(problem, ScaleFreePlan(get_source("pi"), offset=1000))
    assert out["steps"] == lib.steps and out["visited"] == lib.visited


def test_trials_json_csv_figure(tmp_path):
    csv, fig = tmp_path / "t.csv", tmp_path / "h.png"
    result, out = invoke_json(
        "trials",
        "--world",
        WORLD,
        "--plan",
        "dynamic",
        "--source",
        "pi",
        "--n",
        "5",
        "--spacing",
        "1000",
        "--csv",
        str(csv),
        "--figure",
        str(fig),
    )
    assert result.exit_code == 0, result.output
    assert [t["offset"] for t in out["trials"]] == [0, 1000, 2000, 3000, 4000]
    assert set(out["trials"][0]) == {"offset", "steps", "reached", "visited"}
    assert out["summary"]["n"] == 5
    assert csv.read_text().startswith("offset,steps,reached,visited")
    assert fig.stat().st_size > 0


def test_trials_writes_every_requested_file(tmp_path):
    """--out-json and --parquet work on planar worlds as on grids (nothing ignored)."""
    pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    js, pa = tmp_path / "t.json", tmp_path / "t.parquet"
    result, out = invoke_json(
        "trials", "--world", WORLD, "--plan", "dynamic", "--n", "4", "--spacing", "10",
        "--out-json", str(js), "--parquet", str(pa),
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert (out["out_json"], out["parquet"]) == (str(js), str(pa))
    written = json.loads(js.read_text())
    assert written["trials"] == out["trials"]
    table = pq.read_table(pa).to_pydict()
    assert table["steps"] == [t["steps"] for t in out["trials"]]


def test_trials_refuses_coalescing_on_a_planar_world():
    result = runner.invoke(app, ["trials", "--world", WORLD, "--n", "2", "--coalesce", "merge"])
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        f"error: coalesce 'merge': applies to discrete worlds only ({WORLD} is continuous)"
    ]


def test_run_figure(tmp_path):
    fig = tmp_path / "run.png"
    result = runner.invoke(
        app, ["run", "--world", WORLD, "--plan", "dynamic", "--figure", str(fig)]
    )
    assert result.exit_code == 0, result.output
    assert fig.stat().st_size > 0


def test_world_file(tmp_path):
    path = tmp_path / "w.toml"
    path.write_text(
        "bounds = [0, 0, 1, 1]\nrects = [[0.45, 0.0, 0.55, 0.8]]\n"
        "start = [0.2, 0.5]\ngoal = [0.8, 0.5]\ngoal_radius = 0.05\n"
    )
    result, out = invoke_json(
        "run", "--world", str(path), "--plan", "scale-free", "--collision", "segment"
    )
    assert result.exit_code == 0, result.output
    assert out["reached"] and out["collision"] == "segment"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--start", "0.5,0.5", "--world", "discs:n=0"], None),
        (["--start", "2,2"], "start"),
        (["--w", "0"], "w"),
        (["--w", "-1"], "w"),
        (["--s0", "-0.5"], "s0"),
        (["--goal-radius", "-1"], "goal_radius"),
        (["--world", "discs:n=3:colour=red"], "colour"),
    ],
)
def test_bad_input_one_line(args, message):
    base = ["run", "--world", WORLD, "--plan", "scale-free", "--max-steps", "1000"]
    result = runner.invoke(app, [*base, *args])
    if message is None:
        assert result.exit_code == 0, result.output
        return
    assert result.exit_code == 2
    err = result.stderr.splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and message in err[0]
    assert "Traceback" not in result.output


def test_malformed_file(tmp_path):
    path = tmp_path / "w.json"
    path.write_text('{"bounds": [0, 0, 1], "discs": []}')
    result = runner.invoke(app, ["run", "--world", str(path), "--plan", "dynamic", "--json"])
    assert result.exit_code == 2
    assert "bounds" in json.loads(result.stdout.strip().splitlines()[-1])["error"]


def test_unreachable_goal_warns(tmp_path):
    path = tmp_path / "w.json"
    path.write_text(
        json.dumps(
            {
                "bounds": [0, 0, 1, 1],
                "rects": [[0.4, 0, 0.6, 1]],
                "start": [0.2, 0.5],
                "goal": [0.8, 0.5],
                "goal_radius": 0.05,
            }
        )
    )
    result = runner.invoke(
        app,
        [
            "run",
            "--world",
            str(path),
            "--plan",
            "scale-free",
            "--collision",
            "segment",
            "--max-steps",
            "5000",
            "--json",
        ],
    )
    assert result.exit_code == 0
    assert "unreachable" in result.stderr
    assert json.loads(result.stdout.strip().splitlines()[-1])["reached"] is False


def test_fixed_step_lattice_missing_goal_warns():
    result = runner.invoke(
        app, ["run", "--world", WORLD, "--plan", "fixed:s=0.3", "--max-steps", "500"]
    )
    assert result.exit_code == 0
    assert "fixed step" in result.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--plan", "dynamic", "--w", "2"], "w: does not apply to a dynamic plan"),
        (["--plan", "fixed", "--w", "0.5"], "w: does not apply to a fixed plan"),
        (["--plan", "rich"], "plan 'rich': needs a discrete world"),
        (["--plan", "scale-free:w=2", "--w", "3"], "w: given twice"),
        (["--max-steps", str(10**20)], "2^63"),
    ],
)
def test_options_that_would_be_ignored_or_overflow(args, message):
    for command in (["run"], ["trials", "--n", "2", "--spacing", "0"]):
        result = runner.invoke(app, [*command, "--world", WORLD, "--max-steps", "100", *args])
        assert result.exit_code == 2, result.output
        err = result.stderr.splitlines()
        assert len(err) == 1 and message in err[0] and "Traceback" not in result.output
