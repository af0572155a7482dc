"""Pictures a new user meets (issue 22 item 5): a grid run's notebook picture is the walk
on the map, start/goal marks scale with the figure, report ECDF axes span the data, and
``world show`` of a d-D box prints every extent."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from typer.testing import CliRunner

from uniplan.cli.main import app


def _grid_run(spec: str, start=None, goal=None, max_steps=10**6):
    from uniplan.engine import run
    from uniplan.loading import load_world
    from uniplan.problem import make_problem

    problem = make_problem(load_world(spec), start=start, goal=goal)
    return problem, run(problem, "pi", max_steps=max_steps, record_trajectory=True)


def test_notebook_picture_of_a_grid_run_is_the_walk_on_the_map():
    from uniplan.figures.dispatch import figure_of

    problem, result = _grid_run("maze:6x6:seed=1")
    assert result.problem is problem
    fig = figure_of(result)
    try:
        ax = fig.axes[0]
        images = ax.get_images()
        assert len(images) == 1 and images[0].get_array().shape[:2] == problem.world.free.shape
        assert ax.collections  # the path
        assert ax.get_ylabel() != "distinct states visited"
    finally:
        plt.close(fig)
    assert result._repr_png_().startswith(b"\x89PNG")


def test_marks_are_scaled_to_the_figure_on_a_large_grid():
    from uniplan.figures.grid import MARK_FRACTION, plot_run

    problem, result = _grid_run("grid:100x100", start=(0, 0), goal=(99, 99), max_steps=10**7)
    fig = plot_run(problem, result, path=False)
    try:
        side = min(fig.get_size_inches()) * 72
        marks = [line for line in fig.axes[0].lines if line.get_marker() in ("o", "s")]
        assert len(marks) == 2  # start and goal
        assert all(m.get_markersize() >= MARK_FRACTION * side * 0.99 for m in marks)
    finally:
        plt.close(fig)


def test_small_grids_keep_cell_sized_marks():
    from uniplan.figures.grid import plot_run

    problem, result = _grid_run("maze:3x3:seed=1")
    fig = plot_run(problem, result)
    try:
        assert not [line for line in fig.axes[0].lines if line.get_marker() in ("o", "s")]
    finally:
        plt.close(fig)


def test_report_ecdf_axis_starts_from_the_data(monkeypatch):
    import uniplan.figures.study as study_figures

    captured = {}

    def keep(fig, dpi=110):
        captured["xlim"] = fig.axes[0].get_xlim()
        plt.close(fig)
        return b""

    monkeypatch.setattr(study_figures, "png_bytes", keep)
    steps = np.array([12_000, 30_000, 55_000, 90_000])
    ts = np.geomspace(1, 1e5, 50)  # an exact law tabulated from t = 1, as reports did
    exact = (ts, 1 - np.exp(-ts / 40_000))
    study_figures.steps_ecdf_png([("pi", steps, 5)], exact=exact, exact_mean=40_000.0)
    low, high = captured["xlim"]
    assert 5_000 < low < 12_000 and high >= 90_000


def test_world_show_prints_every_extent(tmp_path):
    path = tmp_path / "box3.json"
    path.write_text(
        '{"bounds": [0, 0, 0, 1, 1, 2], "balls": [[0.5, 0.5, 0.5, 0.1]], "start": [0.1, 0.1, '
        '0.1], "goal": [0.9, 0.9, 1.9], "goal_radius": 0.05}'
    )
    res = CliRunner().invoke(app, ["world", "show", str(path), "--out", str(tmp_path / "b.png")])
    assert res.exit_code == 0, res.output
    assert "1.0x1.0x2.0" in res.stdout
    res = CliRunner().invoke(app, ["world", "show", "maze:4x4:seed=1", "--out",
                                   str(tmp_path / "m.png")])  # fmt: skip
    assert res.exit_code == 0 and "9x9, 31 free cells" in res.stdout


def test_continuous_run_picture_draws_the_world_and_the_walk():
    """Issue 22 item 5: a continuous run's notebook picture shows its obstacles and goal,
    not the path alone (d = 2 and d = 3)."""
    from uniplan.engine import run
    from uniplan.figures.dispatch import figure_of
    from uniplan.loading import load_world
    from uniplan.plans import make_plan
    from uniplan.problem import make_problem

    problem = make_problem(load_world("discs:n=20:r=0.03..0.08:seed=1"))
    result = run(problem, make_plan("scale-free", "pi"), 10**5, record_trajectory=True)
    assert result.problem is problem
    fig = figure_of(result)
    assert len(fig.axes[0].patches) >= 21  # 20 discs and the goal disc
    spatial = make_problem(load_world("balls:d=3:n=5:seed=1"))
    assert figure_of(run(spatial, make_plan("scale-free", "pi"), 10**5, record_trajectory=True))
