"""Moving AI .scen parsing, the 4-connected reference, and the bench on tiny/real maps."""

from __future__ import annotations

from pathlib import Path

import pytest

from uniplan.bridges.movingai import read_scen, run_bench, select_scenarios
from uniplan.errors import InputError, MapFormatError

MAP = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n"
SCEN = (
    "version 1\n"
    "0\ttiny.map\t4\t3\t0\t0\t1\t0\t1\n"
    "1\ttiny.map\t4\t3\t0\t1\t3\t1\t4.82842712\n"
    "1\ttiny.map\t4\t3\t0\t0\t3\t2\t4.41421356\n"
)


def _folder(tmp_path: Path, scen: str = SCEN) -> Path:
    (tmp_path / "tiny.map").write_text(MAP)
    (tmp_path / "tiny-even-1.scen").write_text(scen)
    return tmp_path


def test_read_scen_and_select(tmp_path):
    rows = read_scen(_folder(tmp_path) / "tiny-even-1.scen")
    assert [r.bucket for r in rows] == [0, 1, 1]
    assert rows[1].start == (0, 1) and rows[1].goal == (3, 1) and rows[1].line == 3
    assert len(select_scenarios(rows, 1)) == 2
    assert len(select_scenarios(rows, None)) == 3


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("versio 2\n", "line 1: expected 'version 1'"),
        ("version 1\n0\ttiny.map\t4\t3\t0\t0\n", "line 2: expected 9 fields, got 6"),
        ("version 1\n0\ttiny.map\t4\t3\tx\t0\t1\t0\t1\n", "line 2: expected numbers"),
    ],
)
def test_read_scen_errors_name_file_and_line(tmp_path, text, match):
    path = tmp_path / "bad.scen"
    path.write_text(text)
    with pytest.raises(MapFormatError, match=match):
        read_scen(path)


def test_bench_on_tiny_map(tmp_path):
    bench = run_bench(_folder(tmp_path), n_offsets=2, spacing=1000, per_bucket=None)
    assert [r.optimal4 for r in bench.results] == [1, 5, 5]  # BFS, 4-connected
    for r in bench.results:
        assert len(r.steps) == 2 and all(s >= r.optimal4 for s in r.steps)
    buckets = bench.by_bucket()
    assert [(b.bucket, b.n_scenarios, b.n_runs) for b in buckets] == [(0, 1, 2), (1, 2, 4)]
    data = bench.to_json()
    assert data["scenarios"][0]["runs"][0]["offset"] == 0
    assert data["by_map"][0]["n_reached"] == 6


def test_unsolvable_scenario_is_not_run(tmp_path):
    (tmp_path / "split.map").write_text("type octile\nheight 1\nwidth 3\nmap\n.@.\n")
    (tmp_path / "split.scen").write_text("version 1\n0\tsplit.map\t3\t1\t0\t0\t2\t0\t2\n")
    bench = run_bench(tmp_path, n_offsets=2)
    assert bench.unsolvable == 1 and bench.results[0].steps == ()
    assert bench.to_json()["unsolvable_scenarios"] == 1


def test_bench_bad_input(tmp_path):
    with pytest.raises(InputError, match="expected a folder"):
        run_bench(tmp_path / "missing")
    with pytest.raises(InputError, match=r"no \.scen files"):
        run_bench(tmp_path)
    bad = SCEN.replace("0\t0\t1\t0\t1\n", "1\t1\t1\t0\t1\n", 1)  # start on a wall
    with pytest.raises(MapFormatError, match=r"line 2: start \(1, 1\) is not a passable"):
        run_bench(_folder(tmp_path, bad))


def test_real_empty_map_reference_is_manhattan(movingai_dir):
    bench = run_bench(movingai_dir, maps=["empty-8-8"], n_offsets=1, per_bucket=1)
    assert bench.results and bench.unsolvable == 0
    for r in bench.results:
        (sx, sy), (gx, gy) = r.scenario.start, r.scenario.goal
        assert r.optimal4 == abs(sx - gx) + abs(sy - gy)  # empty map: 4-conn = Manhattan
        assert r.optimal4 >= r.scenario.optimal8 - 1e-6
        assert r.steps[0] >= r.optimal4


def test_real_room_map_with_two_regions_reports_unsolvable(movingai_dir):
    bench = run_bench(movingai_dir, maps=["room-64-64-16"], n_offsets=0, per_bucket=None)
    assert len(bench.results) > 100
    assert all(r.steps == () for r in bench.results)
    assert all(r.optimal4 >= r.scenario.optimal8 - 1e-6 for r in bench.results if r.solvable)


def test_json_round_trip(tmp_path):
    from uniplan.bridges.movingai import MovingAIBench

    bench = run_bench(_folder(tmp_path), n_offsets=2, spacing=1000, per_bucket=None)
    again = MovingAIBench.from_json(bench.to_json())
    assert again.to_json()["by_map"] == bench.to_json()["by_map"]
    assert [b["buckets"] for b in bench.by_bucket_band()] == ["0-4"]
