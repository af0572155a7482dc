"""Figures of d-dimensional runs: 3-D view, projection, animated GIF, world show."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app
from uniplan.engine import run
from uniplan.errors import InputError
from uniplan.loading import load_world
from uniplan.plans import make_plan


@pytest.fixture(scope="module")
def runs():
    out = {}
    for d in (3, 4):
        problem = load_world(f"balls:d={d}:n=8:r=0.05..0.1:seed=1").make_problem()
        out[d] = problem, run(problem, make_plan("dynamic", "pi"), 3000, record_trajectory=True)
    return out


def test_three_d_figure_projection_and_gif(tmp_path, runs):
    from PIL import Image

    from uniplan.figures.spatial import animate_spatial_run, plot_spatial_run

    problem, result = runs[3]
    plot_spatial_run(problem, result, out=tmp_path / "a.png")
    plot_spatial_run(problem, result, out=tmp_path / "b.png", axes=(0, 2))
    problem4, result4 = runs[4]
    plot_spatial_run(problem4, result4, out=tmp_path / "c.png")  # d > 3: projection
    gif = animate_spatial_run(problem, result, tmp_path / "a.gif", frames=4)
    assert Image.open(gif).n_frames == 4
    for name in ("a.png", "b.png", "c.png"):
        assert Image.open(tmp_path / name).size[0] > 300
    with pytest.raises(InputError, match="axes"):
        plot_spatial_run(problem, result, axes=(0, 0))


def test_world_show_and_run_figure_on_the_command_line(tmp_path):
    runner = CliRunner()
    out = tmp_path / "w.png"
    res = runner.invoke(app, ["world", "show", "balls:d=3:n=5:seed=1", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert out.stat().st_size > 0
    fig = tmp_path / "run.png"
    args = ["run", "--world", "balls:d=3:n=5:seed=1", "--plan", "dynamic", "--figure", str(fig)]
    res = runner.invoke(app, [*args, "--max-steps", "3000"])
    assert res.exit_code == 0, res.output
    assert fig.stat().st_size > 0
    bad = runner.invoke(app, ["run", "--world", "balls:d=3:n=5:seed=1", "--start", "0.5,0.5"])
    assert bad.exit_code == 2 and "expected 3 coordinates" in bad.output


def test_ompl_side_by_side_in_three_dimensions():
    pytest.importorskip("ompl")
    from uniplan.bridges.ompl import compare, summarise, supports

    world = load_world("balls:d=3:n=20:r=0.05..0.1:seed=1")
    assert supports(world.make_problem())
    runs = compare(world, n=2, max_steps=200_000, time_limit=2.0, collisions=("endpoint",))
    rows = {r.method: r for r in summarise(runs)}
    assert set(rows) == {"RRT", "RRTConnect", "scale-free (endpoint)", "dynamic (endpoint)"}
    assert rows["RRTConnect"].success_rate == 1.0 and rows["RRTConnect"].median_checks > 0


def test_gymnasium_environment_in_three_dimensions():
    pytest.importorskip("gymnasium")
    import gymnasium as gym
    import numpy as np

    import uniplan.bridges.gym_env  # noqa: F401  (registers uniplan/Spatial-v0)
    from uniplan.continuous import ContinuousWorld

    world = ContinuousWorld((0, 0, 0, 4, 4, 4), boxes=((2.5, 0, 0, 3.5, 4, 4),), start=(1, 1, 1),
                         goal=(1, 1, 3), goal_radius=0.1)  # fmt: skip
    env = gym.make("uniplan/Spatial-v0", world=world, n_scales=2)
    obs, _ = env.reset()
    np.testing.assert_array_equal(obs, [1, 1, 1])
    obs, *_ = env.step(1)  # +x by s0 = 2: into the box, blocked
    np.testing.assert_array_equal(obs, [1, 1, 1])
    obs, reward, terminated, *_ = env.step(4)  # +z by 2: the goal
    assert terminated and reward == 1.0
    np.testing.assert_array_equal(obs, [1, 1, 3])
    assert env.action_space.n == 12


def test_spatial_env_renders_the_slice_through_the_robot():
    import gymnasium as gym
    import numpy as np
    import pytest

    import uniplan.bridges.gym_env  # registers uniplan/Spatial-v0
    from uniplan.continuous import ContinuousWorld
    from uniplan.errors import InputError

    # a slab x in [2.5, 3.5] and a ball around (1, 3, 1) of radius 0.5; goal at (1, 1, 3)
    world = ContinuousWorld((0, 0, 0, 4, 4, 4), boxes=((2.5, 0, 0, 3.5, 4, 4),),
                         balls=((1, 3, 1, 0.5),), start=(1, 1, 1), goal=(1, 1, 3),
                         goal_radius=0.5)  # fmt: skip
    env = gym.make("uniplan/Spatial-v0", world=world, n_scales=2, render_mode="ansi").unwrapped
    env.reset()
    rows = env.render().splitlines()
    assert len(rows) == 24 and {len(r) for r in rows} == {48}
    # x across, y up, through z = 1: the slab is the columns 30..41 (x in [2.5, 3.5])
    assert all(r[30:42] == "@" * 12 for r in rows) and "@" not in rows[20][:30]
    assert "@" in "".join(r[12] for r in rows[3:9])  # the ball at y = 3 (rows 3..8), x = 1
    assert "G" not in "".join(rows)  # the goal ball does not meet the plane z = 1
    assert rows[18][12] == "R"  # the robot at (1, 1)
    # the x-z plane through the robot (y = 1) shows the goal above it
    env = gym.make("uniplan/Spatial-v0", world=world, n_scales=2, render_mode="rgb_array",
                   render_axes=(0, 2)).unwrapped  # fmt: skip
    env.reset()
    image = env.render()
    assert image.shape == (384, 384, 3) and image.dtype == np.uint8
    assert (image[96, 96] == [40, 170, 60]).all()  # (x, z) = (1, 3): goal green
    assert (image[288, 96] == [220, 40, 40]).all()  # the robot at (1, 1): red
    assert (image[200, 288] == [40, 40, 40]).all()  # the slab: dark
    for bad in ((0, 0), (0, 3), (0,), "xy"):
        with pytest.raises(InputError, match="render_axes"):
            uniplan.bridges.gym_env.ContinuousEnv(world, render_axes=bad)
    with pytest.raises(InputError, match="render_mode"):
        uniplan.bridges.gym_env.ContinuousEnv(world, render_mode="window")
