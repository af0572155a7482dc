"""Reports put the exact random walk beside sampled discrete conditions."""

from __future__ import annotations

from uniplan.analysis.hitting import hitting_times
from uniplan.study import ResultStore, parse_spec, run_study
from uniplan.study.exact_section import exact_blocks, exact_records
from uniplan.study.report import write_report
from uniplan.study.reproduce import study_result
from uniplan.study.tasks import problem_for

ONE = """\
name = "one"
trials = 40
spacing = 10_000
max_steps = 1_000_000
sources = ["pi", "random:seed=3"]

[[worlds]]
name = "box"
spec = "grid:6x6"
start = "top-left"
goal = "bottom-right"
"""


def test_exact_section_rows_and_figure(tmp_path):
    spec = parse_spec(ONE)
    run_study(spec, tmp_path / "t.sqlite", progress=False)
    with ResultStore(tmp_path / "t.sqlite", spec) as store:
        result = study_result(store)
        blocks = exact_blocks(exact_records([result]))
        paths = write_report(tmp_path / "rep", [result], title="one")
    kinds = [k for k, _ in blocks]
    assert kinds == ["h2", "table", "p"]
    rows = blocks[1][1]
    exact = hitting_times(problem_for(spec.conditions[0].world)).expected_steps
    assert [r["source"] for r in rows] == ["pi", "random:seed=3"]
    assert all(r["exact mean"] == f"{exact:,.0f}" for r in rows)
    assert all(r["in CI"] in ("yes", "no") and r["smallest margin"].endswith("%") for r in rows)
    md = paths.markdown.read_text()
    assert "Against the exact random walk" in md
    # the study's ECDF figure draws the exact law
    (ecdf,) = [f for f in result.figures if f.stem == "one-ecdf"]
    assert "exact law of uniform i.i.d. digits" in ecdf.caption
    assert "(figures/one-ecdf.png)" in md


def test_claims_table_judges_paper_studies_against_the_exact_walk(tmp_path):
    from uniplan.study.claims import claim_rows

    spec = parse_spec(ONE.replace('name = "one"', 'name = "one"\npaper = "grid-b-pi"'))
    run_study(spec, tmp_path / "t.sqlite", progress=False)
    with ResultStore(tmp_path / "t.sqlite", spec) as store:
        result = study_result(store, figures=False)
    rows = claim_rows([result], exact_records([result]))
    assert [r["claim"] for r in rows] == [
        "pi comparable to the exact random walk (box)",
        "random:seed=3 comparable to the exact random walk (box)",
    ]
    exact = hitting_times(problem_for(spec.conditions[0].world)).expected_steps
    for row in rows:
        assert row["A vs B"].endswith(f"vs exact E = {exact:,.0f}")
        assert row["independent trials (A, B)"].endswith(", exact")
        assert row["KS p"][0].isdigit() and row["TOST margin"].startswith("x")
        assert row["verdict"] == "supported (equivalent within x2)" or row["verdict"].startswith(
            "inconclusive (not shown within x2"
        )
    assert claim_rows([result], []) == []  # the rows come from the exact records


def test_the_law_follows_the_action_map_and_only_chains_get_one():
    import numpy as np

    from uniplan.analysis.hitting import iid_law_probabilities
    from uniplan.loading import load_world
    from uniplan.plans import make_plan
    from uniplan.problem import make_problem

    grid = make_problem(load_world("grid:6x6"), (0, 0), (5, 5))
    rich = make_plan("rich", "pi", 0, action_map="012301")
    assert np.allclose(iid_law_probabilities(grid, rich), [2 / 6, 2 / 6, 1 / 6, 1 / 6])
    assert np.allclose(iid_law_probabilities(grid, make_plan("rich", "pi", 0)), 0.25)
    assert iid_law_probabilities(grid, make_plan("bump-skip", "pi", 0)) is None
    plane = load_world("discs:n=3:seed=1")
    planar = make_problem(plane, plane.start, plane.goal)
    assert iid_law_probabilities(planar, make_plan("scale-free", "pi", 0)) is None


def test_reproduction_puts_studies_without_paper_under_beyond_the_paper(tmp_path):
    results = []
    for name, paper in (("mine", ""), ("theirs", 'paper = "grid-b-pi"')):
        spec = parse_spec(ONE.replace('name = "one"', f'name = "{name}"\n{paper}'))
        run_study(spec, tmp_path / f"{name}.sqlite", progress=False)
        with ResultStore(tmp_path / f"{name}.sqlite", spec) as store:
            results.append(study_result(store, figures=False))
    md = write_report(tmp_path / "rep", results).markdown.read_text()
    heads = [line for line in md.splitlines() if line.startswith("#")]
    beyond = heads.index("## Beyond the paper")
    assert heads.index("## theirs") < beyond < heads.index("### mine")
    assert "NOT IN THE PAPER" in md
    # a plain study report keeps every study at one level
    plain = write_report(tmp_path / "plain", results, title="two").markdown.read_text()
    assert "## mine" in plain and "Beyond the paper" not in plain
