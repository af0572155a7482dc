"""The SQLite results store: atomic batches, refusing foreign specs, exports."""

from __future__ import annotations

import csv
import sqlite3

import pytest

from uniplan.study.spec import parse_spec
from uniplan.study.store import ResultStore, StoreMismatchError, TrialRow
from uniplan.study.tasks import make_tasks

SPEC = """\
name = "store-test"
trials = 5
spacing = 10
max_steps = 100
batch = 2
sources = ["pi"]
[[worlds]]
spec = "random:8x8:density=0.1:seed=1"
"""


def _rows(cond, trials, steps):
    return [
        TrialRow(cond, t, (t - 1) * 10, s, s is not None, 3)
        for t, s in zip(trials, steps, strict=True)
    ]


def test_rows_round_trip_and_wal(tmp_path):
    spec = parse_spec(SPEC)
    db = tmp_path / "r.sqlite"
    with ResultStore(db, spec) as store:
        store.add_batch(_rows(0, [1, 2], [7, None]), seconds=0.5)
        assert store.done_trials(0) == {1, 2}
        assert store.rows()[1].steps is None and not store.rows()[1].reached
        assert store.timing()["steps_executed"] == 7 + 100
    mode = sqlite3.connect(db).execute("PRAGMA journal_mode").fetchone()[0]
    assert mode == "wal"
    again = ResultStore.open_existing(db)
    assert again.spec.spec_hash == spec.spec_hash and again.count() == 2
    again.close()


def test_duplicate_trial_rolls_back_whole_batch(tmp_path):
    spec = parse_spec(SPEC)
    with ResultStore(tmp_path / "r.sqlite", spec) as store:
        store.add_batch(_rows(0, [1], [5]))
        with pytest.raises(StoreMismatchError):  # trial 1 again, with another result
            store.add_batch(_rows(0, [2, 1], [6, 4]))
        assert store.done_trials(0) == {1}  # trial 2 was not half-written
        assert store.add_batch(_rows(0, [2, 1], [6, 5])) == 1  # the same trial 1: shared


def test_make_tasks_skips_done_trials():
    spec = parse_spec(SPEC)
    tasks = make_tasks(spec, {0: {1, 2, 4}})
    assert [t.trials for t in tasks] == [(3, 5)]
    assert tasks[0].offsets == (20, 40)
    assert [t.trials for t in make_tasks(spec, {})] == [(1, 2), (3, 4), (5,)]


def test_other_spec_is_refused(tmp_path):
    db = tmp_path / "r.sqlite"
    ResultStore(db, parse_spec(SPEC)).close()
    other = parse_spec(SPEC.replace("spacing = 10", "spacing = 11"))
    with pytest.raises(StoreMismatchError, match="refusing to mix"):
        ResultStore(db, other)
    (tmp_path / "junk.sqlite").write_text("not a database at all" * 100)
    with pytest.raises(Exception, match="not a uniplan results database"):
        ResultStore(tmp_path / "junk.sqlite", other)


def test_csv_and_parquet_exports(tmp_path):
    spec = parse_spec(SPEC)
    with ResultStore(tmp_path / "r.sqlite", spec) as store:
        store.add_batch(_rows(0, [2, 1], [9, None]))
        rows = list(csv.DictReader(store.export_csv(tmp_path / "t.csv").open()))
        assert [r["trial"] for r in rows] == ["1", "2"] and rows[0]["steps"] == ""
        pq = pytest.importorskip("pyarrow.parquet")
        table = pq.read_table(store.export_parquet(tmp_path / "t.parquet"))
        assert table.column("steps").to_pylist() == [None, 9]
        assert b"uniplan_spec" in table.schema.metadata


def test_feedback_studies_keep_the_digit_position_where_trials_arrived(tmp_path):
    """A bump plan reads digits that are no steps: its clusters are its hit positions."""
    import numpy as np

    from uniplan import engine
    from uniplan.plans import make_plan
    from uniplan.study import parse_spec, run_study
    from uniplan.study.stats import condition_stats
    from uniplan.study.tasks import problem_for

    spec = parse_spec(
        'name = "fb"\ntrials = 60\nspacing = 7\nmax_steps = 100_000\nsources = ["pi"]\n'
        'plans = ["bump-skip"]\n[[worlds]]\nname = "maze"\nspec = "maze:4x4:seed=2"\n'
        'start = "top-left"\ngoal = "bottom-right"\n'
    )
    run_study(spec, tmp_path / "fb.sqlite", progress=False)
    cond = spec.conditions[0]
    offsets = [spec.offset_of(i) for i in range(1, spec.trials + 1)]
    direct = engine.trials(problem_for(cond.world), make_plan("bump-skip", "pi"), offsets=offsets)
    expected = np.asarray(direct.hit_positions)
    assert not np.array_equal(expected, direct.offsets + direct.steps)  # digits != steps
    with ResultStore(tmp_path / "fb.sqlite", spec) as store:
        rows = store.rows(cond.index)
        assert [r.hit_position for r in rows] == expected.tolist()
        (stats,) = condition_stats(store)
    assert stats.n_clusters == np.unique(expected).size < spec.trials  # merged walks
