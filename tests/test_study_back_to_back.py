"""The back-to-back study design: each trial starts where the previous one stopped."""

from __future__ import annotations

import itertools
import sqlite3

import pytest

from uniplan.engine import run
from uniplan.errors import SpecError
from uniplan.loading import load_world
from uniplan.plans import make_plan
from uniplan.problem import make_problem
from uniplan.study import ResultStore, parse_spec, run_study

SPEC = """\
name = "b2b"
design = "back-to-back"
trials = 20
max_steps = 1_000_000
sources = ["pi"]

[[worlds]]
name = "box"
spec = "grid:6x6"
"""


def _rows(db, spec):
    with ResultStore(db, spec) as store:
        return store.rows()


def test_each_trial_starts_at_the_digit_after_its_predecessor(tmp_path):
    spec = parse_spec(SPEC)
    assert spec.design == "back-to-back" and "design" in spec.identity()
    run_study(spec, tmp_path / "a.sqlite", progress=False)
    rows = _rows(tmp_path / "a.sqlite", spec)
    assert [r.trial for r in rows] == list(range(1, 21)) and rows[0].offset == 0
    problem = make_problem(load_world("grid:6x6"))
    for prev, row in itertools.pairwise(rows):
        assert row.offset == prev.offset + prev.steps
    for row in rows:  # each trial is the plain run from its offset
        assert run(problem, make_plan("rich", "pi", row.offset), 1_000_000).steps == row.steps


def test_a_resumed_back_to_back_study_continues_where_it_stopped(tmp_path):
    spec = parse_spec(SPEC)
    run_study(spec, tmp_path / "full.sqlite", progress=False)
    run_study(spec, tmp_path / "cut.sqlite", progress=False)
    with sqlite3.connect(tmp_path / "cut.sqlite") as db:  # as if stopped after trial 12
        db.execute("DELETE FROM trials WHERE trial > 12")
    assert len(_rows(tmp_path / "cut.sqlite", spec)) == 12
    run_study(spec, tmp_path / "cut.sqlite", progress=False)
    assert _rows(tmp_path / "cut.sqlite", spec) == _rows(tmp_path / "full.sqlite", spec)


def test_spaced_specs_keep_their_hash():
    spaced = parse_spec(SPEC.replace('design = "back-to-back"\n', ""))
    assert spaced.design == "spaced" and "design" not in spaced.identity()


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (('design = "back-to-back"', 'design = "sideways"'), r"line 2.*design.*expected one of"),
        (('design = "back-to-back"', "design = 3"), r"design"),
        (("trials = 20", "trials = 20\nspacing = 1000"), r"spacing.*back-to-back design has no"),
        (("max_steps = 1_000_000", "max_steps = 4_000_000_000_000_000_000"), "2\\^63"),
    ],
)
def test_bad_designs_are_one_line_errors(edit, match):
    with pytest.raises(SpecError, match=match) as info:
        parse_spec(SPEC.replace(*edit))
    assert "\n" not in str(info.value)
