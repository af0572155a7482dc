"""Gymnasium rendering (readable frames, the human window) and registration on import."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from uniplan.bridges import gym_env  # noqa: E402
from uniplan.bridges.gym_render import FRAME_PIXELS, ROBOT_RGB  # noqa: E402

GOAL_RGB = np.array([40, 170, 60], np.uint8)


def _count(frame, rgb):
    return int((frame == rgb).all(axis=-1).sum())


def test_grid_frame_is_readable_with_a_visible_robot_and_goal():
    env = gym_env.GridEnv("maze:5x5:seed=1", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and min(frame.shape[:2]) >= FRAME_PIXELS
    assert _count(frame, ROBOT_RGB) >= 25 and _count(frame, GOAL_RGB) >= 25
    row, col = np.argwhere((frame == ROBOT_RGB).all(axis=-1)).mean(axis=0)
    k = frame.shape[0] // env.world.free.shape[0]  # pixels per cell
    x, y = env.world.cell_of(env.state)
    assert abs(row - (y + 0.5) * k) < k and abs(col - (x + 0.5) * k) < k


@pytest.mark.parametrize("world", ["discs:n=20:seed=1", "balls:d=3:n=5:seed=1"])
def test_continuous_frame_is_readable(world):
    env = gym_env.ContinuousEnv(world, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (FRAME_PIXELS, FRAME_PIXELS, 3)
    assert _count(frame, ROBOT_RGB) >= 25  # a disc, not one pixel
    assert _count(frame, np.array([40, 40, 40], np.uint8)) > 0 or "balls" in world


def test_human_mode_draws_every_step_in_a_window(monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    env = gym_env.GridEnv("grid:5x5", render_mode="human")
    env.reset(seed=0)
    assert env.render() is None  # human mode draws, returns nothing
    for action in (1, 1, 3):
        env.step(action)
        shown = np.asarray(env._window.image.get_array())
        assert np.array_equal(shown, env._frame("rgb_array"))
    env.close()
    assert env._window is None
    cont = gym_env.ContinuousEnv("discs:n=4:seed=1", render_mode="human")
    cont.reset(seed=0)
    cont.step(3)
    assert np.array_equal(np.asarray(cont._window.image.get_array()), cont._frame("rgb_array"))
    cont.close()


@pytest.mark.parametrize("order", ["import uniplan, gymnasium", "import gymnasium, uniplan"])
def test_import_uniplan_registers_the_ids(order):
    """No import of uniplan.bridges: the ids exist as soon as both packages are imported."""
    code = (
        f"{order}\nimport sys\nassert 'uniplan.bridges.gym_env' not in sys.modules\n"
        "ids = sorted(i for i in gymnasium.registry if i.startswith('uniplan/'))\n"
        "assert ids == ['uniplan/Grid-v0', 'uniplan/Planar-v0', 'uniplan/Spatial-v0'], ids\n"
        "env = gymnasium.make('uniplan/Grid-v0', world='grid:4x4')\n"
        "assert env.reset(seed=0)[0] is not None\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
