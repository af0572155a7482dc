"""Regression tests of issue 14's defect classes (D2, D3, D5, D8-D14): each failed before."""

from __future__ import annotations

import pytest

from uniplan.errors import MapFormatError, UniplanError


def _one_line(exc: BaseException) -> str:
    text = str(exc)
    assert "\n" not in text and text
    return text


# --- D5: non-UTF-8 bytes in .scen, planar .json and .toml files


@pytest.mark.parametrize("suffix", [".json", ".toml"])
def test_d5_planar_file_with_non_utf8_bytes(tmp_path, suffix):
    from uniplan.continuous import load_continuous_world

    path = tmp_path / f"w{suffix}"
    body = b'{"bounds": [0, 0, 1, 1], "x": "\xff"}' if suffix == ".json" else b"#\xff\n"
    path.write_bytes(body)
    with pytest.raises(MapFormatError, match=r"w\.(json|toml): not UTF-8 text") as info:
        load_continuous_world(str(path))
    _one_line(info.value)


def test_d5_planar_json_with_a_5000_digit_integer(tmp_path):
    from uniplan.continuous import load_continuous_world

    path = tmp_path / "w.json"
    path.write_text('{"bounds": [0, 0, 1, ' + "9" * 5000 + "]}")
    with pytest.raises(UniplanError, match=r"w\.json: malformed json") as info:
        load_continuous_world(str(path))
    _one_line(info.value)


def test_d5_scen_with_non_utf8_bytes(tmp_path):
    from uniplan.bridges.movingai import read_scen

    path = tmp_path / "a.scen"
    path.write_bytes(b"version 1\n0\t\xff\xfe.map\t1\t1\t0\t0\t0\t0\t0\n")
    with pytest.raises(MapFormatError, match=r"a\.scen: not a UTF-8 scenario file") as info:
        read_scen(path)
    _one_line(info.value)


# --- D9: negative generator seeds


def _cli(*args: str):
    from typer.testing import CliRunner

    from uniplan.cli.main import app

    return CliRunner().invoke(app, list(args))


def _assert_cli_error(result, match: str) -> None:
    import re

    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert re.search(match, lines[0]), lines[0]


@pytest.mark.parametrize("spec", ["random:20x20:seed=-1", "maze:5x5:seed=-3", "discs:n=3:seed=-1"])
def test_d9_negative_seed(spec):
    from uniplan.loading import load_world

    with pytest.raises(UniplanError, match=r"seed.*expected an integer >= 0, got -\d") as info:
        load_world(spec)
    _one_line(info.value)
    _assert_cli_error(_cli("world", "info", spec), r"seed.*>= 0")


def test_d9_generators_refuse_negative_seeds_directly():
    from uniplan.worlds.generators import maze, random_world

    with pytest.raises(UniplanError, match="seed"):
        random_world(10, 10, 0.2, seed=-1)
    with pytest.raises(UniplanError, match="seed"):
        maze(3, 3, seed=-1)


# --- D10: world specs and output paths longer than 255 characters

LONG = "a" * 300


@pytest.mark.parametrize(
    "spec", [LONG, LONG + ".map", LONG + ".png", LONG + ".json", f"random:20x20:{LONG}=1"]
)
def test_d10_long_world_spec(spec):
    from uniplan.loading import load_world

    with pytest.raises(UniplanError) as info:
        load_world(spec)
    _one_line(info.value)
    _assert_cli_error(_cli("world", "info", spec), "a{20}")


def test_d10_long_output_paths(tmp_path):
    long_out = str(tmp_path / (LONG + ".png"))
    _assert_cli_error(_cli("world", "show", "grid:3x3", "--out", long_out), "File name too long")
    _assert_cli_error(
        _cli("run", "--world", "grid:3x3", "--figure", long_out), "File name too long"
    )
    spec = tmp_path / "s.toml"
    spec.write_text('name = "s"\ntrials = 2\nsources = ["pi"]\n[[worlds]]\nspec = "grid:3x3"\n')
    db = str(tmp_path / (LONG + ".sqlite"))
    _assert_cli_error(_cli("study", "run", str(spec), "--db", db), "File name too long")
    _assert_cli_error(_cli("study", "report", db), "a{20}")


def test_d10_long_world_file_in_a_study_spec(tmp_path):
    from uniplan.errors import SpecError
    from uniplan.study import parse_spec

    text = f'name = "s"\nsources = ["pi"]\n[[worlds]]\nspec = "{LONG}.map"\n'
    with pytest.raises(SpecError, match=r"world file not found.*File name too long") as info:
        parse_spec(text, base_dir=tmp_path)
    _one_line(info.value)


# --- D12: huge counts and dimensions


@pytest.mark.parametrize(
    "args",
    [
        ["digits", "pi", "--count", "9223372036854775808"],
        ["digits", "pi", "--count", "10", "--offset", "9223372036854775808"],
        ["digits", "pi", "--count", "100", "--offset", str(2**63 - 50)],
        ["digits", "pi", "--count", str(10**30)],
    ],
)
def test_d12_huge_digit_counts_and_offsets(args):
    _assert_cli_error(_cli(*args), r"2\^63 - 1")


def test_d12_digit_source_refuses_positions_beyond_int64():
    from uniplan.digits import get_source
    from uniplan.errors import DigitSourceError

    src = get_source("random:seed=1")
    with pytest.raises(DigitSourceError, match="count: expected at most"):
        src.digits(0, 2**63)
    with pytest.raises(DigitSourceError, match="offset \\+ count"):
        src.digits(2**63 - 2, 5)


@pytest.mark.parametrize("n_axes", [19, 65])
def test_d12_grid_with_too_many_axes(n_axes):
    from uniplan.loading import load_world

    spec = "grid:" + "x".join(["1"] * n_axes)
    with pytest.raises(UniplanError, match=f"at most 18 axes .*got {n_axes}") as info:
        load_world(spec)
    _one_line(info.value)
    _assert_cli_error(_cli("world", "info", spec), "at most 18 axes")


def test_d12_dimension_cap_matches_the_largest_digit_base():
    from uniplan.digits.sources import MAX_BASE
    from uniplan.worlds.generators import MAX_DIMENSIONS, empty_grid

    assert 2 * MAX_DIMENSIONS == MAX_BASE
    assert empty_grid(*([1] * MAX_DIMENSIONS)).n_actions == MAX_BASE


# --- D2 and D8: study specs are range-checked with the CLI's limits

_SPEC = 'name = "s"\nsources = ["pi"]\n{top}\n[[worlds]]\nspec = "{world}"\n{world_keys}\n'


def _spec(top: str = "", world: str = "grid:5x5", world_keys: str = "") -> str:
    return _SPEC.format(top=top, world=world, world_keys=world_keys)


def _refused(text: str, match: str) -> None:
    from uniplan.errors import SpecError
    from uniplan.study import parse_spec

    with pytest.raises(SpecError, match=match) as info:
        parse_spec(text, origin="s.toml")
    _one_line(info.value)


@pytest.mark.parametrize("key", ["start", "goal"])
def test_d2_fractional_cell_in_a_grid_world_is_refused(key):
    _refused(_spec(world_keys=f"{key} = [1.5, 2]"), rf"key 'worlds\[0\].{key}': .*integers")
    _refused(
        _spec(world="maze:3x3", world_keys=f"{key} = [1, 0.25]"),
        rf"worlds\[0\].{key}': {key} '1,0.25': expected integers 'x,y'",
    )


def test_the_spec_checker_asks_the_world_for_its_places():
    """Coordinates are the world's to read (its parse_place), not guessed from the spec."""
    from uniplan.study import parse_spec

    _refused(
        _spec(world="balls:d=3:n=2:seed=1", world_keys="start = [0.1, 0.2]"),
        r"worlds\[0\].start': start '0.1,0.2': expected 3 coordinates",
    )
    three = _spec(world="balls:d=3:n=2:seed=1", world_keys="start = [0.1, 0.2, 0.3]")
    assert parse_spec(three).worlds[0].start == (0.1, 0.2, 0.3)
    lattice = "lattice:map=grid:8x8:primitives=unicycle"
    pose = parse_spec(_spec(world=lattice, world_keys="start = [1, 1, 0]\ngoal = [6, 6]"))
    assert pose.worlds[0].start == (1, 1, 0) and pose.worlds[0].goal == (6, 6)
    _refused(_spec(world=lattice, world_keys="start = [1, 1]"), r"expected 'x,y,heading'")


def test_d2_integral_and_planar_places_are_still_accepted():
    from uniplan.study import parse_spec

    assert parse_spec(_spec(world_keys="start = [1.0, 2]")).worlds[0].start == (1.0, 2)
    planar = parse_spec(_spec(world="discs:n=3:seed=1", world_keys="start = [0.05, 0.5]"))
    assert planar.worlds[0].start == (0.05, 0.5)


@pytest.mark.parametrize(
    ("top", "match"),
    [
        ("spacing = 9223372036854775808", r"key 'spacing': expected at most"),
        ("first_offset = 9223372036854775808", r"key 'first_offset': expected at most"),
        ("max_steps = 9223372036854775808", r"key 'max_steps': expected at most"),
        ("batch = 9223372036854775808", r"key 'batch': expected at most"),
        ("trials = 1_000_000_000_000", r"key 'trials': expected at most 10,000,000"),
        ("trials = 2000\nspacing = 9223372036854775", r"the last trial would read digit"),
        ("first_offset = 9223372036854775000", r"beyond 2\^63 - 1"),
        ("[quick]\ntrials = 100000000", r"key 'quick.trials': expected at most"),
        ("[quick]\nspacing = 9223372036854775807", r"the last trial would read"),
    ],
)
def test_d8_protocol_ranges(top, match):
    if top.startswith("[quick]"):  # a table must come after the top-level keys
        text = 'name = "s"\nsources = ["pi"]\n[[worlds]]\nspec = "grid:5x5"\n' + top + "\n"
    else:
        text = _spec(top=top)
    _refused(text, match)


@pytest.mark.parametrize(
    ("world_keys", "match"),
    [
        ("start = [inf, 0]", r"worlds\[0\].start': expected finite coordinates"),
        ("start = [nan, 0]", r"worlds\[0\].start': expected finite coordinates"),
        ("goal = [0, -inf]", r"worlds\[0\].goal': expected finite"),
        ("start = [0, 99999999999999999999]", r"expected 64-bit cell coordinates"),
    ],
)
def test_d8_non_finite_places(world_keys, match):
    _refused(_spec(world_keys=world_keys), match)


@pytest.mark.parametrize(
    ("plan", "match"),
    [
        ('kind = "scale-free"\nw = inf', r"plans\[0\].w': (w: )?expected a finite"),
        ('kind = "scale-free"\ns0 = nan', r"plans\[0\].s0': (s0: )?expected a finite"),
        ('kind = "fixed"\ns = inf', r"plans\[0\].s': (s: )?expected a finite"),
        ("action_map = [0, 1, 2, 9223372036854775808]", r"plans\[0\].* action map"),
    ],
)
def test_d8_non_finite_plan_parameters(plan, match):
    world = "discs:n=3:seed=1" if "kind" in plan else "grid:5x5"
    _refused(_spec(world=world) + f"[[plans]]\n{plan}\n", match)


def test_d8_non_finite_goal_radius():
    _refused(
        _spec(world="discs:n=3:seed=1", world_keys="goal_radius = inf"),
        r"goal_radius': expected a finite number",
    )


def test_d8_limits_are_the_clis():
    from uniplan import limits
    from uniplan.digits.sources import MAX_POSITION
    from uniplan.study import _spec_check

    assert _spec_check.MAX_TRIALS == limits.MAX_TRIALS and _spec_check.MAX_POSITION == MAX_POSITION
    assert MAX_POSITION == limits.MAX_POSITION


def test_d8_study_validate_cli_refuses_with_exit_2(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(_spec(top="trials = 1_000_000_000_000"))
    _assert_cli_error(_cli("study", "validate", str(path)), r"trials.*at most 10,000,000")


# --- D3: study report on a world file that changed after the trials were stored


def test_d3_report_refuses_a_changed_world_file(tmp_path):
    world = tmp_path / "room.txt"
    world.write_text("S...\n.##.\n...G\n")
    spec = tmp_path / "s.toml"
    spec.write_text(
        'name = "s"\ntrials = 3\nmax_steps = 100000\nsources = ["pi"]\n'
        '[[worlds]]\nname = "room"\nspec = "room.txt"\n'
    )
    db = tmp_path / "s.sqlite"
    result = _cli("study", "run", str(spec), "--db", str(db), "--no-progress")
    assert result.exit_code == 0, result.output
    ok = _cli("study", "report", str(db), "--out", str(tmp_path / "r1"), "--no-figures")
    assert ok.exit_code == 0, ok.output
    world.write_text("S.......\n.######.\n.......G\n")  # more states than before
    _assert_cli_error(
        _cli("study", "report", str(db), "--out", str(tmp_path / "r2"), "--no-figures"),
        r"world 'room' file .*room\.txt changed since its trials were stored",
    )
    world.unlink()
    _assert_cli_error(
        _cli("study", "report", str(db), "--out", str(tmp_path / "r3")), r"cannot be read"
    )


# --- D11: two `study run` processes on one database


@pytest.mark.slow
def test_d11_two_processes_share_one_store(tmp_path):
    import json
    import os
    import subprocess
    import sys

    spec = tmp_path / "s.toml"
    spec.write_text(
        'name = "s"\ntrials = 60\nbatch = 1\nspacing = 1000\nmax_steps = 20000\n'
        'sources = ["pi", "e"]\n[[worlds]]\nspec = "random:12x12:density=0.2:seed=3"\n'
    )
    db = tmp_path / "s.sqlite"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    cmd = [sys.executable, "-m", "uniplan", "study", "run", str(spec), "--db", str(db)]
    procs = [
        subprocess.Popen(
            [*cmd, "--json", "--no-progress"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            env=env,
            text=True,
        )
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (out, err) in zip(procs, outs, strict=True):
        assert p.returncode == 0, err
        assert "Traceback" not in err, err
        assert json.loads(out)["n_done"] == 120
    # every trial was added to the store once, whoever computed it
    assert sum(json.loads(out)["n_added"] for out, _ in outs) == 120
    from uniplan.study.store import ResultStore

    with ResultStore.open_existing(db) as store:
        shared = store.table()
    assert len(shared) == 120
    alone = tmp_path / "alone.sqlite"
    subprocess.run([*cmd[:-1], str(alone), "--no-progress"], check=True, env=env, timeout=600)
    with ResultStore.open_existing(alone) as store:
        assert store.table() == shared


def test_d11_a_differing_stored_trial_is_refused(tmp_path):
    from uniplan.study import parse_spec
    from uniplan.study.store import ResultStore, StoreMismatchError, TrialRow

    spec = parse_spec('name = "s"\nsources = ["pi"]\n[[worlds]]\nspec = "grid:3x3"\n')
    with ResultStore(tmp_path / "s.sqlite", spec) as store:
        assert store.add_batch([TrialRow(0, 1, 0, 5, True, 4)]) == 1
        assert store.add_batch([TrialRow(0, 1, 0, 5, True, 4)]) == 0  # shared: kept once
        with pytest.raises(StoreMismatchError, match="trial 1 is stored as"):
            store.add_batch([TrialRow(0, 1, 0, 6, True, 4), TrialRow(0, 2, 1, 3, True, 3)])
        assert store.count() == 1  # the refused batch left nothing behind


# --- D13: --json output is written all or nothing


def test_d13_ctrl_c_during_a_large_json_write_leaves_a_whole_object(tmp_path):
    import json
    import os
    import signal
    import subprocess
    import sys
    import time

    script = (
        "from uniplan.cli._common import print_json\n"
        "import sys\n"
        "print('ready', file=sys.stderr, flush=True)\n"
        "print_json({'runs': [{'offset': i, 'steps': i * 7} for i in range(400_000)]})\n"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env
    )
    assert proc.stderr.readline().strip() == b"ready"
    first = proc.stdout.read(4096)  # the child is now blocked on a full pipe, mid-write
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.2)
    rest = proc.stdout.read()
    proc.wait(timeout=60)
    out = (first + rest).decode()
    data = json.loads(out)
    assert len(data["runs"]) == 400_000 and out.endswith("}\n")


# --- D14: small front-end defects


def _run_cli(args: list[str], env_extra: dict[str, str]):
    import os
    import subprocess
    import sys

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path), **env_extra}
    return subprocess.run(
        [sys.executable, "-m", "uniplan", *args], capture_output=True, text=True, env=env,
        timeout=300,
    )  # fmt: skip


def test_d14_a_cache_damage_warning_is_printed_once_on_one_line(tmp_path):
    cache = {"UNIPLAN_CACHE_DIR": str(tmp_path / "cache")}
    first = _run_cli(["digits", "pi", "--count", "10"], cache)
    assert first.returncode == 0, first.stderr
    (path,) = (tmp_path / "cache").glob("pi-*.udc")
    with path.open("r+b") as fh:
        fh.seek(100)
        fh.write(b"garbage")
    again = _run_cli(["digits", "pi", "--count", "10"], cache)
    assert again.returncode == 0, again.stderr
    assert again.stdout.strip() == first.stdout.strip()
    damaged = [line for line in again.stderr.splitlines() if "damaged" in line]
    assert len(damaged) == 1, again.stderr
    assert damaged[0].startswith("warning: ") and damaged[0].endswith("rebuilding")


def test_d14_world_show_creates_the_out_folder(tmp_path):
    out = tmp_path / "sub" / "deeper" / "x.png"
    result = _cli("world", "show", "grid:4x3", "--out", str(out))
    assert result.exit_code == 0, result.output
    assert out.is_file() and out.stat().st_size > 0


def test_d14_trials_parquet_refuses_another_suffix(tmp_path):
    precious = tmp_path / "notes.txt"
    precious.write_text("keep me")
    result = _cli("trials", "--world", "grid:3x3", "--n", "2", "--parquet", str(precious))
    _assert_cli_error(result, r"--parquet .*notes\.txt: expected a file name ending in \.parquet")
    assert precious.read_text() == "keep me"


def test_d14_run_world_followed_by_an_option():
    result = _cli("run", "--world", "--json")
    _assert_cli_error(result, r"world '--json': looks like a command-line option")


@pytest.mark.parametrize(
    ("body", "what"),
    [
        ('{"bounds": [0, 0, 1, 1], "discs": [[0.05, 0.95, 0.04]]}', "start"),
        ('{"bounds": [0, 0, 1, 1], "discs": [[0.9, 0.1, 0.04]]}', "goal"),
    ],
)
def test_d14_planar_default_start_goal_errors_name_the_file(tmp_path, body, what):
    path = tmp_path / "room.json"
    path.write_text(body)
    for args in (["run", "--world", str(path)], ["trials", "--world", str(path), "--n", "2"]):
        _assert_cli_error(_cli(*args), rf"room\.json: {what} .*lies inside obstacle discs\[0\]")


def test_d14_planar_file_start_error_names_the_file_once(tmp_path):
    path = tmp_path / "room.json"
    path.write_text('{"bounds": [0, 0, 1, 1], "start": [0.9, 0.1], "discs": [[0.9, 0.1, 0.04]]}')
    result = _cli("world", "info", str(path))
    _assert_cli_error(result, r"room\.json: start")
    assert result.stderr.count("room.json") == 1


# --- found by the fuzzer (tests/test_fuzz_parsers.py)


def test_fuzz_found_study_spec_with_non_utf8_bytes(tmp_path):
    from uniplan.errors import SpecError
    from uniplan.study import load_spec

    path = tmp_path / "s.toml"
    path.write_bytes(b'name = "s"\nsources = ["pi"]\n[[worlds]]\nspec = "g\xc3(rid:5x5"\n')
    with pytest.raises(
        SpecError, match=r"s\.toml: not a UTF-8 study spec \(byte 48: invalid"
    ) as info:
        load_spec(path)
    _one_line(info.value)


def test_fuzz_found_study_spec_nested_too_deeply():
    from uniplan.errors import SpecError
    from uniplan.study import parse_spec

    with pytest.raises(SpecError, match="arrays nested too deeply") as info:
        parse_spec('name = "s"\nsources = ' + "[" * 5000 + "\n", origin="s.toml")
    _one_line(info.value)


def test_d12_huge_disc_count_is_refused_not_drawn_forever():
    from uniplan.loading import load_world

    with pytest.raises(UniplanError, match=r"n: expected an integer in 0..100,000") as info:
        load_world("discs:n=9223372036854775808")
    _one_line(info.value)


def test_fuzz_found_documents_with_a_5000_digit_integer(tmp_path):
    from uniplan.errors import SpecError
    from uniplan.loading import load_world
    from uniplan.study import parse_spec

    path = tmp_path / "w.json"
    path.write_text('{"bounds": [0, 0, 1, ' + "9" * 5000 + "]}")
    with pytest.raises(MapFormatError, match=r"w\.json: malformed json") as info:
        load_world(str(path))
    _one_line(info.value)
    with pytest.raises(SpecError, match=r"s\.toml: invalid TOML") as info:
        parse_spec('name = "s"\nbatch = ' + "9" * 5000 + "\n", origin="s.toml")
    _one_line(info.value)
