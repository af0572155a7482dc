"""A study report with several worlds: a typical run and an ECDF per world, each caption
naming its world; no column that says nothing (issue 22 item 3)."""

from __future__ import annotations

import re

from typer.testing import CliRunner

from uniplan.cli.main import app

SPEC = """\
name = "two"
title = "Two worlds"
trials = 6
spacing = 1000
max_steps = 1000000
sources = ["pi", "e"]

[[worlds]]
name = "small-maze"
spec = "maze:4x4:seed=1"

[[worlds]]
name = "box"
spec = "grid:6x5"
start = [0, 0]
goal = [5, 4]

[[plans]]
kind = "rich"
"""


def _report(tmp_path, spec: str) -> str:
    path = tmp_path / "two.toml"
    path.write_text(spec)
    db = tmp_path / "two.sqlite"
    run = CliRunner().invoke(app, ["study", "run", str(path), "--db", str(db), "--no-progress"])
    assert run.exit_code == 0, run.output
    out = tmp_path / "report"
    rep = CliRunner().invoke(app, ["study", "report", str(db), "--out", str(out)])
    assert rep.exit_code == 0, rep.output
    return (out / "report.md").read_text(encoding="utf-8")


def test_two_worlds_get_two_captioned_figures_each(tmp_path):
    md = _report(tmp_path, SPEC)
    figures = re.findall(r"^!\[(.*?)\]\(figures/(.*?)\)", md, re.M)
    names = [f for _, f in figures]
    assert names == ["two-small-maze-typical.png", "two-small-maze-ecdf.png",
                     "two-box-typical.png", "two-box-ecdf.png"]  # fmt: skip
    for caption, name in figures:
        world = "small-maze (maze:4x4:seed=1)" if "small-maze" in name else "box (grid:6x5)"
        assert f"on world {world}" in caption, caption
        assert (tmp_path / "report" / "figures" / name).stat().st_size > 1000
    assert "median trial" in figures[2][0] and "empirical distribution" in figures[3][0]


def test_no_idle_columns(tmp_path):
    md = _report(tmp_path, SPEC)
    header = next(line for line in md.splitlines() if line.startswith("| world | source"))
    assert "paper" not in md.split("## Steps to the goal")[1].split("\n\n")[1]
    assert not header.startswith("| study") and "| study |" not in md
    assert header.startswith("| world | source | plan | n (reached) |")


def test_one_world_keeps_the_study_names(tmp_path):
    one = SPEC.split('[[worlds]]\nname = "box"')[0] + '[[plans]]\nkind = "rich"\n'
    md = _report(tmp_path, one)
    names = re.findall(r"^!\[.*?\]\(figures/(.*?)\)", md, re.M)
    assert names == ["two-typical.png", "two-ecdf.png"]
    assert "on world" not in md
