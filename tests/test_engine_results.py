"""Result objects, statistics, output files, validation and interruption."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from naive_engine import ArraySource
from uniplan.engine import (
    Outcome,
    TrialSet,
    TrialsInterrupted,
    _independent,
    _merging,
    run,
    summarize,
    trials,
)
from uniplan.errors import InputError, UnreachableGoalError
from uniplan.plans import RichPlan
from uniplan.problem import Problem
from uniplan.worlds import GridWorld

TEXT = "S..#\n.#..\n...G\n"
WALLED = "S.#.\n..#G\n"


@pytest.fixture
def problem():
    return Problem(GridWorld.from_text(TEXT))


@pytest.fixture
def source():
    return ArraySource(np.random.default_rng(0).integers(0, 4, 50_000).astype(np.uint8), 4)


def test_run_result_json_and_summary(problem, source):
    res = run(problem, RichPlan(source, 3), 10_000)
    data = res.to_json()
    assert {"steps", "reached", "visited", "offset", "max_steps", "outcome"} <= set(data)
    assert data["offset"] == 3 and data["outcome"] == "reached"
    assert res.outcome is Outcome.REACHED
    assert f"{res.steps:,} steps" in res.summary()
    json.dumps(data)


def test_summary_statistics():
    steps = np.array([10, 20, 30, 40, -1])
    reached = steps >= 0
    s = summarize(steps, reached)
    assert (s.n, s.n_reached, s.mean, s.median, s.min, s.max) == (5, 4, 25.0, 25.0, 10, 40)
    assert s.censored and s.quantiles["q50"] == 25.0
    assert s.ci_low <= s.mean <= s.ci_high
    assert summarize(steps, reached) == s  # deterministic
    none = summarize(np.array([-1]), np.array([False]))
    assert none.n_reached == 0 and none.mean is None and "0 of 1" in str(none)


def test_summary_interval_is_over_trials_with_disjoint_digit_windows():
    """Merged or overlapping trials are left out of the interval, not of the mean."""
    rng = np.random.default_rng(3)
    steps = rng.integers(100, 3_000, 40)
    offsets = np.arange(40) * 500
    steps[:10] = 9_000 - offsets[:10]  # ten trials merged into one walk, hit at digit 9,000
    reached = np.ones(40, bool)
    plain = summarize(steps, reached)
    windows = summarize(steps, reached, starts=offsets, ends=offsets + steps)
    assert (plain.ci_trials, plain.mean) == (40, windows.mean)
    kept = [0]
    for i in range(1, 40):  # the reference rule, written out
        if offsets[i] >= offsets[kept[-1]] + steps[kept[-1]]:
            kept.append(i)
    assert windows.ci_trials == len(kept) and windows.ci_mean == steps[kept].mean()
    assert windows.ci_high - windows.ci_low > plain.ci_high - plain.ci_low
    assert "disjoint digit windows" in str(windows) and "95% CI" in str(windows)


def test_trial_set_summary_uses_digit_windows(problem, source):
    ts = trials(problem, source, n=30, spacing=1, max_steps=10_000)
    summary = ts.summary()
    assert np.array_equal(ts.window_ends, ts.offsets + ts.steps)
    assert summary.ci_trials == ts.independent_sample().n < ts.reached.sum()
    assert summary.ci_method == "disjoint digit windows, log-scale t"


def test_trial_set_outputs(problem, source, tmp_path):
    ts = trials(problem, source, n=6, spacing=100, max_steps=3)
    data = ts.to_json()
    assert set(data["trials"][0]) == {"offset", "steps", "reached", "visited"}
    assert data["summary"]["n"] == 6 and data["spacing"] == 100
    json.dumps(data)
    rows = list(csv.DictReader(ts.to_csv(tmp_path / "t.csv").open()))
    assert [int(r["offset"]) for r in rows] == [0, 100, 200, 300, 400, 500]
    for rec, row in zip(ts.records(), rows, strict=True):
        assert row["steps"] == ("" if rec["steps"] is None else str(rec["steps"]))
    pq = pytest.importorskip("pyarrow.parquet")
    table = pq.read_table(ts.to_parquet(tmp_path / "t.parquet"))
    assert table.column("offset").to_pylist() == ts.offsets.tolist()
    assert table.column("steps").to_pylist() == [r["steps"] for r in ts.records()]


def test_unreachable_goal_fails_at_once(source):
    problem = Problem(GridWorld.from_text(WALLED))
    with pytest.raises(UnreachableGoalError):
        run(problem, RichPlan(source), 10**12)
    with pytest.raises(UnreachableGoalError):
        trials(problem, source, n=10, max_steps=10**12)


@pytest.mark.parametrize("budget", [0, -5, 2.5, True])
def test_bad_budgets(problem, source, budget):
    with pytest.raises(InputError, match="max_steps"):
        run(problem, RichPlan(source), budget)
    with pytest.raises(InputError, match="max_steps"):
        trials(problem, source, n=2, max_steps=budget)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"n": 0},
        {"spacing": -1},
        {"offsets": []},
        {"offsets": [-3]},
        {"offsets": [0.5]},
        {"threads": 0},
        {"threads": 10**6},
    ],
)
def test_bad_trial_arguments(problem, source, kwargs):
    with pytest.raises(InputError):
        trials(problem, source, max_steps=10, **{"n": 3, "spacing": 1, **kwargs})


@pytest.mark.parametrize("coalesce", ["off", "merge"])
def test_interrupt_keeps_finished_trials(problem, coalesce, monkeypatch):
    for mod in (_independent, _merging):
        monkeypatch.setattr(mod, "CHUNK", 50_000)  # many windows, many progress calls
    monkeypatch.setattr(_independent, "MAX_WINDOW", 100_000)
    monkeypatch.setattr(_merging, "MAX_WINDOW", 100_000)
    monkeypatch.setattr(_merging, "CHECK_EVERY", 64)
    digits = np.random.default_rng(1).integers(0, 4, 3_000_000).astype(np.uint8)
    calls = []

    def progress(finished, total):
        calls.append(finished)
        if len(calls) == 2:
            raise KeyboardInterrupt

    with pytest.raises(TrialsInterrupted) as info:
        trials(
            ArraySourceProblem.problem,
            ArraySource(digits, 4),
            n=40,
            spacing=70_000,
            max_steps=10**6,
            progress=progress,
            coalesce=coalesce,
        )
    part = info.value.partial
    assert not part.complete and 0 < len(part) < 40
    full = trials(
        ArraySourceProblem.problem, ArraySource(digits, 4), n=40, spacing=70_000, max_steps=10**6
    )
    index = {int(o): i for i, o in enumerate(full.offsets)}
    for o, s, v in zip(part.offsets, part.steps, part.visited, strict=True):
        assert (s, v) == (full.steps[index[int(o)]], full.visited[index[int(o)]])


class ArraySourceProblem:
    """A larger world so a study spans several digit windows."""

    problem = Problem(
        GridWorld.from_text("S" + "." * 59 + "\n" + ("." * 60 + "\n") * 58 + "." * 59 + "G\n")
    )


@pytest.mark.parametrize("bad", [False, True, "auto", "sweep", None])
def test_coalesced_is_the_engine_that_ran_as_a_string(bad):
    arrays = (np.zeros(1, np.int64), np.zeros(1, np.int64), np.ones(1, bool), np.ones(1, np.int64))
    for mode in ("merge", "off"):
        assert TrialSet(*arrays, coalesced=mode).to_json()["coalesced"] == mode
    with pytest.raises(InputError, match="coalesced: expected one of 'merge', 'off'"):
        TrialSet(*arrays, coalesced=bad)
