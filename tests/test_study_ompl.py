"""The reproduction report's optional OMPL side-by-side section."""

from __future__ import annotations

import base64
import io
import re

import pytest

from uniplan.study import ResultStore, parse_spec, run_study
from uniplan.study.ompl_section import OMPL_RUNS, TITLE, ompl_section, planar_worlds
from uniplan.study.report import write_report
from uniplan.study.reproduce import study_result

PLANAR = """\
name = "tiny-planar"
trials = 20
spacing = 100_000
max_steps = 1_000_000
batch = 20
sources = ["pi"]

[[worlds]]
name = "discs"
spec = "discs:n=5:r=0.05..0.1:seed=2"

[[plans]]
kind = "scale-free"
w = 1.0

[[plans]]
kind = "dynamic"
"""

GRID = """\
name = "tiny-grid"
trials = 2
sources = ["pi"]
[[worlds]]
spec = "random:8x8:density=0.1:seed=1"
"""


def _kinds(blocks):
    return [kind for kind, _ in blocks]


def test_no_planar_world_no_section():
    assert ompl_section([parse_spec(GRID)], quick=True).blocks == []


def test_without_ompl_a_one_line_note(monkeypatch):
    import uniplan.bridges.ompl as bridge

    monkeypatch.setattr(bridge, "ompl_available", lambda: False)
    section = ompl_section([parse_spec(PLANAR)], quick=True)
    assert not section.ran and _kinds(section.blocks) == ["h2", "p"]
    assert section.blocks[0][1] == TITLE and "OMPL is not installed" in section.blocks[1][1]


def test_a_failing_ompl_is_a_note_not_a_lost_report(monkeypatch):
    import uniplan.bridges.ompl as bridge

    def broken(*args, **kwargs):
        raise RuntimeError("planner exploded")

    monkeypatch.setattr(bridge, "ompl_available", lambda: True)
    monkeypatch.setattr(bridge, "compare_worlds", broken)
    section = ompl_section([parse_spec(PLANAR)], quick=True)
    assert not section.ran and _kinds(section.blocks) == ["h2", "p"]
    assert "failed (RuntimeError: planner exploded)" in section.blocks[1][1]


def test_planar_worlds_are_distinct_and_keep_overrides():
    spec = parse_spec(PLANAR)
    other = parse_spec(PLANAR.replace('name = "discs"', 'name = "d"\ngoal_radius = 0.08'))
    worlds = planar_worlds([spec, spec, other, parse_spec(GRID)])
    assert [w.default_goal_radius() for w in worlds] == [pytest.approx(0.05), 0.08]


def test_section_matches_the_study_and_is_deterministic(tmp_path):
    pytest.importorskip("ompl.geometric")
    from PIL import Image

    spec = parse_spec(PLANAR)
    run_study(spec, tmp_path / "p.sqlite", progress=False)
    first = ompl_section([spec], quick=True)
    again = ompl_section([spec], quick=True)
    assert first.ran and _kinds(first.blocks) == ["h2", "p", "p", "table", "figure"]
    methods = [row["method"] for row in first.blocks[3][1]]
    assert methods[:2] == ["RRT", "RRTConnect"] and len(methods) == 6
    runs = first.table["worlds"][0]["runs"]
    assert len(runs) == 6 * OMPL_RUNS[True]

    def checks(table):
        return [(r["method"], r["checks"]) for r in table["worlds"][0]["runs"]]

    assert checks(first.table) == checks(again.table)  # seeded OMPL, fixed digit offsets
    with ResultStore(tmp_path / "p.sqlite", spec) as store:
        for cond, method in zip(spec.conditions, ("scale-free", "dynamic"), strict=True):
            stored = [r.steps for r in store.rows(cond.index)]
            assert stored == [c for m, c in checks(first.table) if m == f"{method} (endpoint)"]
        result = study_result(store)
    paths = write_report(tmp_path / "rep", [result], extra_blocks=first.blocks)
    page = paths.html.read_text()
    assert f"<h2>{TITLE}</h2>" in page and "RRTConnect" in page
    assert page.index(TITLE) < page.index("<h2>Compute time</h2>")
    pngs = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    assert len(pngs) == len(result.figures) + 1
    with Image.open(io.BytesIO(base64.b64decode(pngs[-1]))) as im:
        im.verify()
    md = paths.markdown.read_text()
    assert f"## {TITLE}" in md and "(figures/ompl-side-by-side.png)" in md
    assert (tmp_path / "rep/figures/ompl-side-by-side.png").exists()
