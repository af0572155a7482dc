"""``uniplan digits`` and ``uniplan cache``: output formats, errors, delegation."""

from __future__ import annotations

import importlib.util
import json
import sys
import types

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app

runner = CliRunner()


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_prints_digits():
    result = run("digits", "pi", "--count", 17)
    assert result.exit_code == 0
    assert result.stdout == "30210033312222020\n"
    assert run("digits", "pi", "-b", 16, "--offset", 10**6, "-n", 14).stdout.strip() == (
        "26C65E52CB4593"
    )
    assert run("digits", "champernowne", "-n", 14).stdout.strip() == "01231011121320"


def test_json_output():
    result = run("digits", "random", "--seed", 7, "--base", 10, "--offset", 5, "-n", 12, "--json")
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert data["source"] == "random:seed=7" and data["base"] == 10 and data["offset"] == 5
    assert len(data["digits"]) == 12 and data["digits"].isdigit()


@pytest.mark.parametrize(
    "args, message",
    [
        (("digits", "tau"), "unknown digit source 'tau'"),
        (("digits", "pi", "--base", 37), "base: expected an integer in 2..36, got 37"),
        (("digits", "pi", "--base", 1), "got 1"),
        (("digits", "pi", "--offset", -1), "offset: expected a non-negative integer"),
        (("digits", "pi", "--count", -2), "count: expected a non-negative integer"),
        (("digits", "e", "--seed", 3), "--seed applies to the random source only"),
        (("digits", "pi", "--figure", "f.png"), "--figure: applies with --stats only"),
        (("digits", "pi", "--max-k", 3), "--max-k: applies with --stats only"),
        (("digits", "pi", "--precompute", 10, "--offset", 5), "drop --offset"),
        (("digits", "pi", "--precompute", 10, "-n", 5), "drop --count"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, message):
    result = run(*args)
    assert result.exit_code == 2
    assert message in result.stderr
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    as_json = run(*args, "--json")
    assert as_json.exit_code == 2 and message in json.loads(as_json.stdout)["error"]


def test_bad_digit_file_names_line_and_column(tmp_path):
    path = tmp_path / "digits.txt"
    path.write_text("0123\n0193\n")
    result = run("digits", f"file:{path}", "--base", 4, "-n", 4)
    assert result.exit_code == 2
    assert "line 2, column 3: digit 9 is not a base-4 digit" in result.stderr
    good = run("digits", f"file:{path}", "--base", 10, "--offset", 4, "-n", 4)
    assert good.exit_code == 0 and good.stdout.strip() == "0193"


def test_precompute_then_cache_info_and_clear(tmp_path):
    result = run(
        "digits", "e", "--precompute", 50_000, "--base", 10, "--cache-dir", tmp_path, "--json"
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["cached"] and data["digits"] == 50_000 and data["bytes"] > 50_000
    assert data["seconds"] >= 0 and len(data["files"]) == 2
    info = json.loads(run("cache", "info", "--cache-dir", tmp_path, "--json").stdout)
    assert info["path"] == str(tmp_path)
    by_file = {f["file"]: f for f in info["files"]}
    assert by_file["e-base10.udc"]["fraction_digits"] >= 49_999
    assert by_file["e-bits.udc"]["source"] == "e" and by_file["e-bits.udc"]["status"] == "ok"
    assert info["total_bytes"] == sum(f["bytes"] for f in info["files"])
    human = run("cache", "info", "--cache-dir", tmp_path)
    assert human.exit_code == 0 and "e-base10.udc" in human.stdout
    cleared = json.loads(run("cache", "clear", "--cache-dir", tmp_path, "--json").stdout)
    assert cleared["removed"] >= 2
    assert json.loads(run("cache", "info", "--cache-dir", tmp_path, "--json").stdout)["files"] == []


def test_precompute_of_a_computed_source_says_so():
    result = run("digits", "champernowne", "--precompute", 1000)
    assert result.exit_code == 0 and "nothing to cache" in result.stdout


def test_cache_dir_option_leaves_environment_alone(tmp_path, monkeypatch):
    monkeypatch.setenv("UNIPLAN_CACHE_DIR", str(tmp_path / "env"))
    result = run("digits", "sqrt2", "-n", 5, "--cache-dir", tmp_path / "opt")
    assert result.exit_code == 0 and result.stdout.strip() == "11222"
    assert (tmp_path / "opt" / "sqrt2-bits.udc").exists()
    assert not (tmp_path / "env").exists()


def test_progress_goes_to_stderr(tmp_path, monkeypatch):
    monkeypatch.setenv("UNIPLAN_ANNOUNCE", "1")  # the suite silences it (conftest)
    args = ("digits", "ln2", "--offset", 2_000_000, "-n", 5, "--cache-dir", tmp_path, "--json")
    result = run(*args)  # 4 * 10^6 bits: large enough to be announced
    assert result.exit_code == 0
    assert len(json.loads(result.stdout)["digits"]) == 5
    assert "computing ln2" in result.stderr


def test_stats_delegates_with_the_documented_arguments(monkeypatch, tmp_path):
    calls = []
    fake = types.ModuleType("uniplan.cli._digit_stats")
    fake.stats_command = lambda **kw: calls.append(kw)
    monkeypatch.setitem(sys.modules, "uniplan.cli._digit_stats", fake)
    figure = tmp_path / "f.png"
    result = run(
        "digits", "random", "--stats", "--seed", 3, "-b", 2, "--offset", 9, "-n", 50,
        "--max-k", 4, "--figure", figure, "--json",
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert calls == [
        dict(source="random", base=2, offset=9, count=50, max_k=4, seed=3, as_json=True,
             figure=figure)
    ]  # fmt: skip


@pytest.mark.skipif(
    importlib.util.find_spec("uniplan.cli._digit_stats") is None,
    reason="uniplan.cli._digit_stats (theory area) not present",
)
def test_stats_runs_for_real():
    result = run("digits", "pi", "--stats", "-n", 20_000, "--max-k", 2, "--json")
    assert result.exit_code == 0, result.output
    json.loads(result.stdout)


def test_unusable_cache_folder_exits_2(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = run("digits", "e", "--cache-dir", blocker)
    assert result.exit_code == 2 and "Not a directory" in result.stderr
    assert result.stderr.count("\n") == 1


@pytest.mark.parametrize("command", ["info", "clear"])
def test_cache_folder_that_is_a_file_is_refused(tmp_path, command):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = run("cache", command, "--cache-dir", blocker, "--json")
    assert result.exit_code == 2 and "not a folder" in json.loads(result.stdout)["error"]
    assert result.stderr.count("\n") == 1 and blocker.read_text() == "x"


def test_stats_figure_with_unknown_format_fails_first(tmp_path):
    result = run("digits", "pi", "--stats", "-n", 100, "--figure", tmp_path / "f.docx")
    assert result.exit_code == 2 and "--figure" in result.stderr
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr


def test_out_of_memory_is_one_line(monkeypatch):
    from uniplan.digits.sources import DigitSource

    def too_big(self, offset, count, base=4):
        raise MemoryError("Unable to allocate 909. TiB")

    monkeypatch.setattr(DigitSource, "digits", too_big)
    result = run("digits", "champernowne", "--count", 10**15, "--json")
    assert result.exit_code == 2 and "out of memory" in json.loads(result.stdout)["error"]
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
