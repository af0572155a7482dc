"""The study CLI: run, validate, report, export, reproduce (exit codes and messages)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from uniplan.bridges.ompl import ompl_available
from uniplan.cli.main import app
from uniplan.study.paper import CLAIMS, COMPANIONS, PAPER
from uniplan.study.reproduce import BUILTIN_ORDER, builtin_specs

runner = CliRunner()

SPEC = """\
name = "cli-tiny"
trials = 4
spacing = 10_000
max_steps = 200_000
batch = 2
sources = ["pi"]

[[worlds]]
spec = "random:10x10:density=0.2:seed=1"
"""


@pytest.fixture
def spec_file(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(SPEC)
    return path


def test_validate_bad_key_exit_2_with_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SPEC.replace("batch = 2", "batch = 2\nthreads = 4"))
    result = runner.invoke(app, ["study", "validate", str(bad)])
    assert result.exit_code == 2
    assert "line 6" in result.stderr and "'threads'" in result.stderr
    assert "Traceback" not in result.output
    result = runner.invoke(app, ["study", "run", str(bad), "--json"])
    assert result.exit_code == 2 and "error" in json.loads(result.stdout)


def test_run_report_export(tmp_path, spec_file):
    db = tmp_path / "r.sqlite"
    result = runner.invoke(app, ["study", "run", str(spec_file), "--db", str(db), "--json"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert payload["outcome"] == "complete" and payload["n_done"] == 4
    status = runner.invoke(app, ["study", "status", str(db), "--json"])
    assert status.exit_code == 0 and json.loads(status.stdout)["n_done"] == 4
    assert "4 of 4" in runner.invoke(app, ["study", "status", str(db)]).stdout
    out = tmp_path / "rep"
    result = runner.invoke(app, ["study", "report", str(db), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    assert (out / "report.html").exists() and json.loads(result.stdout)["stats"][0]["n"] == 4
    result = runner.invoke(app, ["study", "export", str(db), "--out", str(tmp_path / "t.csv")])
    assert result.exit_code == 0
    assert len(list(csv.DictReader((tmp_path / "t.csv").open()))) == 4
    result = runner.invoke(app, ["study", "export", str(db), "--out", str(tmp_path / "t.xls")])
    assert result.exit_code == 2 and ".parquet" in result.stderr


def test_other_spec_refused_on_same_db(tmp_path, spec_file):
    db = tmp_path / "r.sqlite"
    assert runner.invoke(app, ["study", "run", str(spec_file), "--db", str(db)]).exit_code == 0
    spec_file.write_text(SPEC.replace("seed=1", "seed=2"))
    result = runner.invoke(app, ["study", "run", str(spec_file), "--db", str(db)])
    assert result.exit_code == 2 and "refusing to mix" in result.stderr


def test_missing_db_is_a_clean_error(tmp_path):
    result = runner.invoke(app, ["study", "report", str(tmp_path / "none.sqlite")])
    assert result.exit_code == 2 and "not found" in result.stderr


def test_builtin_specs_cover_section_6():
    specs = builtin_specs()
    assert [s.name for s in specs] == list(BUILTIN_ORDER)
    assert {s.paper for s in specs if s.paper} == set(PAPER)  # "": beyond the paper
    sources = {(s.name, src) for s in specs for src in s.sources}
    for claim in CLAIMS:
        assert claim.a in sources and claim.b in sources
    for spec in specs:
        quick = spec.quick()
        assert quick.trials <= spec.trials and quick.max_steps <= spec.max_steps
        if spec.design == "spaced":
            assert spec.trials == 1000 and spec.spacing == 100_000  # the paper's protocol
    # every paper study of a discrete world with a companion: same world and sources
    by_name = {s.name: s for s in specs}
    for paper_study, companion in COMPANIONS.items():
        a, b = by_name[paper_study], by_name[companion]
        assert b.design == "back-to-back" and (a.worlds, a.sources) == (b.worlds, b.sources)


def test_quick_studies_are_the_first_trials_of_the_full_protocol():
    """The demo's studies (all but Champernowne's) keep the full spacing and budget: their
    trials are the first trials of the full run, none of which reaches its budget."""
    for spec in builtin_specs():
        quick = spec.quick()
        if spec.name.startswith("grid-a-champernowne"):
            continue  # spread over the paper's whole offset range, or capped when back to back
        assert (quick.spacing, quick.max_steps) == (spec.spacing, spec.max_steps), spec.name


@pytest.mark.slow
def test_demo_concludes_on_the_claims_it_must_decide(tmp_path):
    """`uniplan demo` (every paper study, quick): no trial of world (a) reaches its budget,
    the report opens with a summary before its first table, and pi against the exact
    random walk on world (a) and on the maze, and pi against pseudorandom digits on world
    (a), get verdicts (supported or contradicted), resting on back-to-back trials."""
    from uniplan.study.reproduce import paper_studies, reproduce

    rep = reproduce(tmp_path / "demo", quick=True, only=paper_studies(), progress=False)
    rows = {(r["study"], r["source"]): r for r in csv.DictReader(rep.report.summary_csv.open())}
    for key in (("grid-a-pi", "pi"), ("grid-a-random", "random:seed=1")):
        assert (rows[key]["censored"], rows[key]["n_reached"]) == ("False", "100")
    text = rep.report.markdown.read_text()
    lines = text.splitlines()
    first_table = next(i for i, ln in enumerate(lines) if ln.startswith("|"))
    assert "## Summary" in lines[:first_table]
    for claim in ("| pi vs pseudorandom", "| pi comparable to the exact random walk (grid-a)",
                  "| pi comparable to the exact random walk (maze)"):  # fmt: skip
        (line,) = [ln for ln in lines if ln.startswith(claim)]
        cells = [c.strip() for c in line.split("|")]
        assert cells[2] == "back-to-back", line
        verdict = cells[-3]
        assert verdict.startswith(("supported", "contradicted")), line


def test_reproduce_only_one_quick_study(tmp_path):
    out = tmp_path / "rep"
    result = runner.invoke(
        app, ["reproduce", "--quick", "--only", "discs-dynamic", "--out", str(out), "--json"]
    )
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert payload["complete"] and payload["quick"]
    page = (out / "report.html").read_text()
    assert "741.7" in page and "not published" in page
    assert "Blind plans vs OMPL (RRT, RRTConnect)" in page  # the section, or its note
    if ompl_available():
        assert json.loads(Path(payload["ompl_json"]).read_text())["n"] == 20
        assert "RRTConnect</td>" in page
    else:
        assert payload["ompl_json"] is None and "OMPL is not installed" in page
    rows = list(csv.DictReader((out / "summary.csv").open()))
    assert rows[0]["study"] == "discs-dynamic" and rows[0]["paper_mean"] == "741.7"
    result = runner.invoke(app, ["reproduce", "--only", "nope", "--out", str(out)])
    assert result.exit_code == 2 and "unknown study" in result.stderr
    fresh = tmp_path / "never-made"
    result = runner.invoke(app, ["reproduce", "--quick", "--only", "nope", "--out", str(fresh)])
    assert result.exit_code == 2 and not fresh.exists()  # bad input leaves no folder behind


def test_run_with_scheduler_address(tmp_path, spec_file):
    distributed = pytest.importorskip("distributed")
    db_local, db_dask = tmp_path / "l.sqlite", tmp_path / "d.sqlite"
    assert (
        runner.invoke(app, ["study", "run", str(spec_file), "--db", str(db_local)]).exit_code == 0
    )
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        args = ["study", "run", str(spec_file), "--db", str(db_dask), "--json",
                "--scheduler", cluster.scheduler_address]  # fmt: skip
        result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["executor"] == "dask"
    out = [tmp_path / "l.csv", tmp_path / "d.csv"]
    for db, path in zip((db_local, db_dask), out, strict=True):
        runner.invoke(app, ["study", "export", str(db), "--out", str(path)])
    assert out[0].read_text() == out[1].read_text()


def test_unreachable_scheduler_is_a_clean_error(spec_file, tmp_path):
    pytest.importorskip("distributed")
    args = ["study", "run", str(spec_file), "--db", str(tmp_path / "x.sqlite"),
            "--scheduler", "tcp://127.0.0.1:9"]  # fmt: skip
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and "cannot reach the Dask scheduler" in result.stderr
    assert result.stderr.splitlines() == [result.stderr.strip()]  # no progress line before it


def test_progress_off_a_terminal_is_one_line_per_study(tmp_path, spec_file):
    args = ["study", "run", str(spec_file), "--db", str(tmp_path / "x.sqlite")]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    lines = [line for line in result.stderr.splitlines() if line.startswith("cli-tiny:")]
    assert len(lines) == 1 and "4/4 trials" in lines[0], result.stderr
    assert "━" not in result.stderr  # no bar drawn into a log


def test_output_paths_and_option_conflicts_are_one_line(tmp_path, spec_file):
    db = tmp_path / "r.sqlite"
    assert runner.invoke(app, ["study", "run", str(spec_file), "--db", str(db)]).exit_code == 0
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for args, message in [
        (["study", "export", str(db), "--out", str(blocker / "t.csv")], "--out"),
        (["study", "export", str(db), "--out", str(blocker / "t.parquet")], "--out"),
        (["study", "report", str(db), "--out", str(blocker)], "is a file, expected a folder"),
        (["demo", "--out", str(blocker)], "is a file, expected a folder"),
        (["study", "run", str(spec_file), "--scheduler", "tcp://h:1", "--workers", "2"], "--w"),
    ]:
        result = runner.invoke(app, [*args, "--json"])
        assert result.exit_code == 2, result.output
        assert message in json.loads(result.stdout)["error"]
        assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.output


def test_report_help_documents_no_figures():
    result = runner.invoke(app, ["study", "report", "--help"], env={"COLUMNS": "200"})
    assert "--no-figures" in result.stdout and "--no-no-figures" not in result.stdout
    assert "Leave the figures out" in result.stdout
