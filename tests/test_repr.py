"""Notebook display: worlds, problems, run results and trial sets draw themselves.

``_repr_png_`` (uniplan._repr.FigureRepr, drawn by the one figure router
uniplan.figures.dispatch) returns PNG bytes, or None for what cannot be drawn (IPython
then shows the text repr); importing uniplan's core does not import matplotlib, only
displaying an object does.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from uniplan.engine import run, trials
from uniplan.loading import load_world
from uniplan.plans import make_plan
from uniplan.problem import make_problem
from uniplan.worlds.automaton import Automaton
from uniplan.worlds.grid import GridWorld

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def maze_problem():
    return make_problem(load_world("maze:4x4:seed=2"))


def _is_png(data) -> bool:
    return isinstance(data, bytes) and data.startswith(PNG) and len(data) > 500


def test_worlds_and_problems_draw_themselves(maze_problem):
    discs = load_world("discs:n=4:seed=1")
    for obj in (maze_problem.world, maze_problem, discs, make_problem(discs)):
        assert _is_png(obj._repr_png_()), type(obj).__name__


@pytest.mark.parametrize(
    "spec",
    ["discs:n=4:seed=1", "balls:d=3:n=5:r=0.05..0.1:seed=1", "balls:d=4:n=3:r=0.05..0.1:seed=2"],
)
def test_continuous_worlds_problems_and_runs_of_any_dimension_draw_themselves(spec):
    world = load_world(spec)
    problem = make_problem(world)
    walk = run(problem, make_plan("dynamic", "pi"), max_steps=2_000, record_trajectory=True)
    for obj in (world, problem, walk, trials(problem, "pi", n=3, spacing=1000, max_steps=500)):
        assert _is_png(obj._repr_png_()), (spec, type(obj).__name__)
    assert run(problem, make_plan("dynamic", "pi"), max_steps=50)._repr_png_() is None  # no path


def test_one_router_draws_the_command_line_and_the_notebook(tmp_path):
    from uniplan.figures import dispatch

    lattice = load_world("lattice:map=grid:8x8:primitives=unicycle:start=1,1,0:goal=6,6")
    for world in (load_world("maze:4x4:seed=2"), load_world("discs:n=4:seed=1"), lattice):
        assert (
            type(world).__name__ in dispatch.WORLD_FIGURES or world.family in dispatch.WORLD_FIGURES
        )
        out = tmp_path / f"{type(world).__name__}.png"
        dispatch.plot_world_of(world, make_problem(world), out=out)
        assert out.read_bytes().startswith(PNG) and _is_png(world._repr_png_())


def test_runs_and_trial_sets_draw_themselves(maze_problem):
    result = run(maze_problem, make_plan("rich", "pi"), record_trajectory=True)
    assert _is_png(result._repr_png_())
    assert _is_png(trials(maze_problem, "pi", n=20, spacing=1000)._repr_png_())
    planar = make_problem(load_world("discs:n=4:seed=1"))
    walk = run(planar, make_plan("dynamic", "pi"), max_steps=10_000, record_trajectory=True)
    assert walk.reached and _is_png(walk._repr_png_())


def test_what_cannot_be_drawn_falls_back_to_text(maze_problem):
    assert run(maze_problem, make_plan("rich", "pi"))._repr_png_() is None  # no trajectory
    assert GridWorld([[[True, True], [True, False]]] * 2)._repr_png_() is None  # 3-D
    assert _is_png(Automaton([[1, 2], [2, 0], [0, 0]])._repr_png_())
    assert Automaton([[(i + 1) % 50] for i in range(50)])._repr_png_() is None  # too large


def test_drawing_leaves_no_open_figure(maze_problem):
    import matplotlib.pyplot as plt

    before = len(plt.get_fignums())
    maze_problem._repr_png_()
    assert len(plt.get_fignums()) == before


def test_matplotlib_is_imported_only_when_an_object_is_shown():
    code = (
        "import sys\n"
        "from uniplan.loading import load_world\n"
        "w = load_world('maze:3x3:seed=1')\n"
        "print('matplotlib' in sys.modules)\n"
        "w._repr_png_()\n"
        "print('matplotlib' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True"]
