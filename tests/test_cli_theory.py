"""``uniplan sync``, ``certify``, ``learn`` and ``digits --stats``: JSON shapes and errors."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app

runner = CliRunner()
WORLD = "random:20x20:density=0.25:seed=1"


def _json(args):
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def _error(args, match):
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert match in result.stderr and "Traceback" not in result.output
    assert result.stderr.splitlines() == [result.stderr.strip()]  # one line, no blank


@pytest.mark.parametrize("method", ["chase", "greedy"])
def test_sync_json(method):
    data = _json(["sync", "--world", WORLD, "--method", method, "--goal", "0,0"])
    assert data["verified"] is True and data["method"] == method
    assert data["length"] == len(data["word"]) and set(data["word"]) <= set("0123")
    assert data["cerny_bound"] == (data["n_states"] - 1) ** 2
    assert len(data["state"]) == 2
    plan = data["conformant_plan"]
    assert plan["verified"] is True and plan["final_state"] == [0, 0]
    assert plan["word"].startswith(data["word"])


def test_sync_exact_on_a_tiny_world(tmp_path):
    path = tmp_path / "tiny.txt"
    path.write_text("...\n.#.\n")
    data = _json(["sync", "--world", str(path), "--method", "exact"])
    assert data["verified"] is True and data["n_states"] == 5


def test_sync_errors():
    big = "random:25x25:density=0.25:seed=1"  # 472 states: refused at once (> 320)
    _error(["sync", "--world", big, "--method", "exact"], "use --method greedy")
    _error(["sync", "--world", WORLD, "--goal", "1"], "--goal")
    small = "random:8x8:density=0.1:seed=0"  # over a budget of 30 sets: one line, exit 2
    _error(["sync", "--world", small, "--method", "exact", "--max-sets", "30"], "--max-sets")
    _error(["sync", "--world", small, "--method", "exact", "--max-sets", "0"], "max_sets")


def test_certify_json():
    data = _json(
        [
            "certify",
            "--world",
            WORLD,
            "--goal",
            "0,0",
            "--source",
            "pi",
            "--offset",
            "100",
            "--length",
            "200000",
        ]
    )
    for key in ("universal", "worst_start", "worst_hit", "mean_hit", "cover_worst"):
        assert key in data
    assert data["source"] == "pi" and data["offset"] == 100 and data["length"] == 200000
    if data["universal"]:
        assert data["worst_hit"] >= data["mean_hit"]


def test_certify_human_table():
    result = runner.invoke(app, ["certify", "--world", WORLD, "--goal", "0,0", "--length", "1000"])
    assert result.exit_code == 0 and "worst_start" in result.stdout


def test_certify_errors(tmp_path):
    args = ["certify", "--world", WORLD, "--goal", "0,0", "--length", "0"]
    _error(args, "length: expected an integer in 1..")
    two = tmp_path / "two.txt"
    two.write_text("..#..\n")
    _error(["certify", "--world", str(two), "--goal", "0,0", "--length", "10"], "unreachable")
    result = runner.invoke(
        app, ["certify", "--world", WORLD, "--goal", "0,0", "--length", "-1", "--json"]
    )
    assert result.exit_code == 2 and "error" in json.loads(result.stdout)


def test_learn_json_and_figure(tmp_path):
    fig = tmp_path / "learn.png"
    data = _json(
        [
            "learn",
            "--world",
            WORLD,
            "--start",
            "0,0",
            "--goal",
            "3,0",
            "--source",
            "pi",
            "--max-steps",
            "300000",
            "--figure",
            str(fig),
        ]
    )
    assert data["optimal_length"] >= 3
    assert all(len(h) == 2 for h in data["history"])
    if data["best_length"] is not None:
        assert data["best_length"] == len(data["best_plan"]) >= data["optimal_length"]
    assert fig.stat().st_size > 0


def test_learn_errors(tmp_path):
    _error(
        ["learn", "--world", WORLD, "--start", "0,0", "--goal", "3,0", "--max-steps", "0"],
        "max_steps: expected",
    )
    two = tmp_path / "two.txt"
    two.write_text("..#..\n")
    _error(["learn", "--world", str(two), "--start", "0,0", "--goal", "4,0"], "unreachable")


def test_digit_stats_json_and_figure(tmp_path):
    fig = tmp_path / "stats.png"
    data = _json(
        ["digits", "pi", "--stats", "--count", "20000", "--max-k", "3", "--figure", str(fig)]
    )
    assert data["source"] == "pi" and len(data["words"]) == 3
    assert {"chi2", "p_value", "complete_at", "max_rel_dev"} <= set(data["words"][0])
    assert len(data["richness_profile"]) == 3 and "runs" in data
    assert fig.stat().st_size > 0


def test_digit_stats_table_and_errors():
    result = runner.invoke(app, ["digits", "e", "--stats", "--count", "5000", "--max-k", "2"])
    assert result.exit_code == 0 and "p-value" in result.stdout
    _error(["digits", "pi", "--stats", "--max-k", "9"], "max_k: expected")
    _error(["digits", "pi", "--stats", "--max-k", "3", "--count", "2"], "count")


def test_certify_csv(tmp_path):
    path = tmp_path / "cert.csv"
    data = _json(
        ["certify", "--world", WORLD, "--goal", "0,0", "--length", "100000", "--csv", str(path)]
    )
    rows = path.read_text().splitlines()
    assert rows[0] == "start,hit,cover" and len(rows) == 1 + data["n_starts"]
    worst = '"{},{}"'.format(*data["worst_start"])
    if data["universal"]:
        assert f"{worst},{data['worst_hit']}," in path.read_text()


def test_sync_figure(tmp_path):
    fig = tmp_path / "sync.png"
    data = _json(["sync", "--world", WORLD, "--method", "chase", "--figure", str(fig)])
    assert data["figure"] == str(fig) and fig.stat().st_size > 1000


def test_compare_json_one_entry_per_source(tmp_path):
    fig = tmp_path / "compare.png"
    data = _json(
        [
            *("compare", "--sources", "pi,champernowne,random"),
            *("--count", "30000", "--max-k", "3", "--figure", str(fig)),
        ]
    )
    assert (data["base"], data["count"], data["max_k"], data["offset"]) == (4, 30000, 3, 0)
    names = [entry["source"] for entry in data["sources"]]
    assert names == ["pi", "champernowne", "random:seed=0"]
    for entry in data["sources"]:
        assert len(entry["p_values"]) == 3 and len(entry["richness_profile"]) == 3
        assert {"mean", "longest", "histogram"} <= set(entry["runs"])
        assert entry["drift"]["window"] == 1000 and entry["drift"]["n_windows"] == 30
    pi, champ = data["sources"][0], data["sources"][1]
    assert champ["p_values"][0] < 1e-10 < pi["p_values"][0]  # Champernowne fails at k=1
    assert champ["drift"]["rms_ratio"] > 2 * pi["drift"]["rms_ratio"]
    assert fig.stat().st_size > 1000 and data["figure"] == str(fig)


def test_compare_table_and_offset():
    result = runner.invoke(
        app, ["compare", "--sources", "e, sqrt2", "-n", "5000", "--offset", "7", "--max-k", "2"]
    )
    assert result.exit_code == 0, result.output
    assert "sqrt2" in result.stdout and "p k=2" in result.stdout
    assert "position 7" in " ".join(result.stdout.split())
    assert "warning" not in result.stderr


def test_compare_errors():
    _error(["compare", "--sources", "pi,tau"], "unknown digit source 'tau'")
    _error(["compare", "--sources", " , "], "--sources")
    _error(["compare", "--max-k", "9"], "max_k: expected")
    _error(["compare", "--sources", "pi", "--count", "2", "--max-k", "3"], "count")
    result = runner.invoke(app, ["compare", "--sources", "pi,tau", "--json"])
    assert result.exit_code == 2 and "tau" in json.loads(result.stdout)["error"]


def test_digit_stats_warns_when_the_count_is_too_small():
    result = runner.invoke(app, ["digits", "pi", "--stats", "--json"])  # default 100 digits
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["count"] == 100  # stdout stays one JSON object
    warning = result.stderr.strip()
    assert warning.startswith("warning: 100 digits") and "k = 2..6" in warning
    assert "--count 122880" in warning and "--max-k 1" in warning
    enough = runner.invoke(app, ["digits", "pi", "--stats", "-n", "2000", "--max-k", "2"])
    assert enough.exit_code == 0 and "warning" not in enough.stderr


def test_too_few_message_thresholds():
    from uniplan.cli._digit_stats import needed_count, too_few_message

    assert needed_count(4, 6) == 5 * 6 * 4**6
    assert too_few_message(needed_count(4, 6), 4, 6) is None
    assert "k = 6" in too_few_message(needed_count(4, 6) - 6, 4, 6)
    assert "k = 1..2" in too_few_message(9, 2, 2) and "--max-k 0" not in too_few_message(9, 2, 2)


def test_unwritable_outputs_are_one_line_errors(tmp_path):
    """A folder, an unknown figure format or an unusable place fails at once, naming it."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    _error(["sync", "--world", WORLD, "--figure", str(tmp_path / "w.txt")], "--figure")
    _error(["sync", "--world", WORLD, "--figure", str(blocker / "w.png")], "cannot write")
    args = ["certify", "--world", WORLD, "--goal", "0,0", "--length", "100"]
    _error([*args, "--csv", str(tmp_path)], "--csv")
    _error([*args, "--figure", str(blocker / "c.png")], "--figure")
    _error(["learn", "--world", WORLD, "--max-steps", "10", "--figure", "l.svgx"], "--figure")
    _error(["compare", "--sources", "pi", "-n", "100", "--figure", str(tmp_path)], "is a folder")
    nested = tmp_path / "new" / "sync.png"
    assert _json(["sync", "--world", WORLD, "--figure", str(nested)])["figure"] == str(nested)
    assert nested.stat().st_size > 0
