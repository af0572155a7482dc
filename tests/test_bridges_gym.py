"""uniplan/Grid-v0 and uniplan/Planar-v0: Gymnasium's checker, dynamics, seeding."""

from __future__ import annotations

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from uniplan.bridges import gym_env  # noqa: E402
from uniplan.bridges.policy import UniversalPlanPolicy, run_episode  # noqa: E402
from uniplan.errors import InputError  # noqa: E402
from uniplan.worlds import GridWorld  # noqa: E402

TEXT = "S..@\n.@..\n...G\n"


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("render_mode", ["ansi", "rgb_array"])
def test_grid_env_passes_check_env(render_mode):
    env = gym.make(gym_env.GRID_ID, world=GridWorld.from_text(TEXT), render_mode=render_mode)
    check_env(env.unwrapped)
    obs, info = env.reset(seed=0)
    assert obs == 0 and info["cell"] == (0, 0)
    assert env.action_space == gym.spaces.Discrete(4)


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_grid_env_from_spec_and_module_syntax():
    env = gym.make("uniplan.bridges.gym_env:uniplan/Grid-v0", world="maze:7x7:seed=3")
    check_env(env.unwrapped)  # raises on any API violation
    assert env.unwrapped.world.name == "maze:7x7:seed=3"
    gym_env.register_envs()  # idempotent
    assert gym.spec("uniplan/Grid-v0").entry_point == env.spec.entry_point


def test_grid_env_dynamics_match_the_world_table():
    world = GridWorld.from_text(TEXT)
    env = gym_env.GridEnv(world)
    env.reset(seed=0)
    # left from (0,0) is blocked by the border: f(x, u) = x
    _, reward, terminated, truncated, info = env.step(0)
    assert info["cell"] == (0, 0) and reward == 0.0 and not terminated
    path = [3, 3, 1, 1, 1]  # down, down, right x3 -> (3, 2) = G
    for action in path:
        _obs, reward, terminated, truncated, info = env.step(action)
    assert info["cell"] == (3, 2) and terminated and reward == 1.0 and not truncated


def test_policy_steps_equal_engine_steps():
    from uniplan.engine import run
    from uniplan.plans import RichPlan
    from uniplan.problem import Problem

    world = GridWorld.from_text(TEXT)
    env = gym_env.GridEnv(world)
    for offset in (0, 1000, 77_777):
        policy = UniversalPlanPolicy.for_env(env, "pi", offset=offset)
        episode = run_episode(env, policy, seed=0, max_steps=100_000)
        expected = run(Problem(world), RichPlan("pi", offset=offset), 100_000)
        assert episode.reached and episode.steps == expected.steps


def test_random_start_is_seeded():
    world = GridWorld(np.ones((6, 6), dtype=bool))
    env = gym_env.GridEnv(world, goal=(5, 5))
    starts = [env.reset(seed=s)[1]["cell"] for s in (1, 2, 1)]
    assert starts[0] == starts[2]
    assert all(c != (5, 5) for c in starts)
    assert env.reset(options={"start": (2, 3)})[1]["cell"] == (2, 3)


def test_grid_env_bad_input():
    with pytest.raises(InputError, match="no goal"):
        gym_env.GridEnv(GridWorld(np.ones((2, 2), dtype=bool)))
    with pytest.raises(InputError, match="render_mode: expected one of ansi, rgb_array, human"):
        gym_env.GridEnv(GridWorld.from_text(TEXT), render_mode="window")
    env = gym_env.GridEnv(GridWorld.from_text(TEXT))
    env.reset()
    with pytest.raises(InputError, match="action"):
        env.step(7)


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("collision", ["endpoint", "segment"])
def test_planar_env_passes_check_env(collision):
    env = gym.make(
        gym_env.PLANAR_ID, world="discs:n=4:seed=1", collision=collision, render_mode="ansi"
    )
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=0)
    assert env.action_space == gym.spaces.Discrete(24)
    assert np.allclose(obs, [0.05, 0.95])
    assert "R" in env.render()


def test_planar_env_lattice_and_blocking():
    from uniplan.continuous import ContinuousWorld

    world = ContinuousWorld(
        (0, 0, 1, 1),
        boxes=[(0.45, 0.0, 0.55, 0.8)],
        start=(0.25, 0.5),
        goal=(0.75, 0.5),
        goal_radius=0.1,
    )
    end = gym_env.ContinuousEnv(world, n_scales=3)  # s0 = 0.5, sizes 0.5, 0.25, 0.125
    seg = gym_env.ContinuousEnv(world, n_scales=3, collision="segment")
    for env in (end, seg):
        env.reset()
    # right by s0 = 0.5: the endpoint (0.75, 0.5) is free and in the goal ball, but the
    # segment crosses the wall: the endpoint model jumps, the segment model stays put
    _, r_end, t_end, _, i_end = end.step(1)
    _, _r_seg, t_seg, _, i_seg = seg.step(1)
    assert t_end and r_end == 1.0 and i_end["position"] == (0.75, 0.5)
    assert not t_seg and i_seg["position"] == (0.25, 0.5)
    # a small step up then: exact lattice position (0.25, 0.625)
    _, _, _, _, info = seg.step(2 + 4 * 2)
    assert info["position"] == (0.25, 0.625)


def test_segment_test_matches_shapely():
    shapely = pytest.importorskip("shapely")
    from shapely.geometry import LineString, Point, Polygon, box

    from uniplan.continuous import ContinuousWorld
    from uniplan.continuous.collision import segment_free
    from uniplan.continuous.geometry import compile_world

    world = ContinuousWorld(
        (0, 0, 1, 1),
        balls=[(0.3, 0.3, 0.1)],
        boxes=[(0.6, 0.1, 0.8, 0.3)],
        polygons=[[(0.2, 0.6), (0.5, 0.9), (0.4, 0.6)]],
        goal=(0.9, 0.9),
        goal_radius=0.05,
    )
    shapes = [
        Point(0.3, 0.3).buffer(0.1, 256),
        box(0.6, 0.1, 0.8, 0.3),
        Polygon([(0.2, 0.6), (0.5, 0.9), (0.4, 0.6)]),
    ]
    compiled = compile_world(world)
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(400):
        a = rng.uniform(0.01, 0.99, 2)
        if not world.is_free(tuple(a)):
            continue
        b = a.copy()
        b[rng.integers(2)] += rng.uniform(-0.4, 0.4)
        b = np.clip(b, 0.01, 0.99)
        line = LineString([a, b])
        near_disc = abs(line.distance(Point(0.3, 0.3)) - 0.1) < 1e-3  # polygonised disc
        if near_disc:
            continue
        expected = world.is_free(tuple(b)) and not any(line.intersects(s) for s in shapes)
        assert segment_free(compiled, a, b) == expected, (a, b)
        checked += 1
    assert checked > 200
    assert shapely is not None


def test_planar_env_bad_input():
    with pytest.raises(InputError, match="n_scales"):
        gym_env.ContinuousEnv("discs:n=4:seed=1", n_scales=0)
    with pytest.raises(InputError, match="collision"):
        gym_env.ContinuousEnv("discs:n=4:seed=1", collision="sweep")
    with pytest.raises(InputError, match="continuous world"):
        gym_env.ContinuousEnv(GridWorld.from_text(TEXT))


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_grid_env_n_dimensional_world():
    free = np.ones((3, 3, 3), dtype=bool)
    env = gym_env.GridEnv(GridWorld(free), start=(0, 0, 0), goal=(2, 2, 2), render_mode="ansi")
    check_env(env)
    assert env.action_space == gym.spaces.Discrete(6)
    policy = UniversalPlanPolicy.for_env(env, "e")
    assert run_episode(env, policy, max_steps=100_000).reached


def test_policy_solves_the_planar_env():
    env = gym_env.ContinuousEnv("discs:n=4:seed=1", n_scales=5)
    results = [
        run_episode(env, UniversalPlanPolicy.for_env(env, "pi", offset=o), max_steps=200_000)
        for o in (0, 100_000)
    ]
    assert all(r.reached and r.steps > 0 for r in results)


@pytest.mark.parametrize("collision", ["endpoint", "segment"])
def test_planar_env_matches_the_planar_engine(collision):
    """One scale of Planar-v0 driven by the policy = FixedStepPlan in uniplan.continuous."""
    from uniplan.continuous import (
        ContinuousProblem,
        FixedStepPlan,
        load_continuous_world,
        run_continuous,
    )

    world = load_continuous_world("discs:n=20:seed=1")
    env = gym_env.ContinuousEnv(world, n_scales=1, s0=1 / 32, collision=collision)
    for offset in (0, 777):
        expected = run_continuous(
            ContinuousProblem(world, collision=collision),
            FixedStepPlan("pi", offset=offset, s=1 / 32),
            200_000,
        )
        episode = run_episode(
            env, UniversalPlanPolicy.for_env(env, "pi", offset=offset), max_steps=200_000
        )
        assert expected.reached and episode.steps == expected.steps


MIXED = {
    "bounds": (0, 0, 1, 1),
    "balls": [(0.3, 0.3, 0.1), (0.7, 0.75, 0.08)],
    "boxes": [(0.6, 0.1, 0.8, 0.3), (0.45, 0.4, 0.5, 0.9)],
    "polygons": [[(0.2, 0.6), (0.35, 0.9), (0.4, 0.6)], [(0.05, 0.05), (0.2, 0.1), (0.1, 0.25)]],
    "start": (0.1, 0.5),
    "goal": (0.9, 0.9),
    "goal_radius": 0.05,
}


@pytest.mark.parametrize("collision", ["endpoint", "segment"])
def test_planar_env_matches_the_engine_with_rects_and_polygons(collision):
    """Every obstacle kind: Planar-v0 and run_continuous take the same moves to the goal."""
    from uniplan.continuous import ContinuousProblem, ContinuousWorld, FixedStepPlan, run_continuous

    world = ContinuousWorld(**MIXED)
    env = gym_env.ContinuousEnv(world, n_scales=1, s0=1 / 64, collision=collision)
    problem = ContinuousProblem(world, collision=collision)
    for offset in (0, 4242):
        expected = run_continuous(problem, FixedStepPlan("pi", offset=offset, s=1 / 64), 300_000)
        episode = run_episode(
            env, UniversalPlanPolicy.for_env(env, "pi", offset=offset), max_steps=300_000
        )
        assert expected.reached and episode.reached and episode.steps == expected.steps


def test_planar_env_problem_is_the_episode_problem():
    from uniplan.continuous import ContinuousProblem, ContinuousWorld

    world = ContinuousWorld(**{**MIXED, "start": None})
    env = gym_env.ContinuousEnv(world, n_scales=3, collision="segment")
    assert isinstance(env.problem, ContinuousProblem) and env.problem.collision == "segment"
    _, info = env.reset(seed=1)
    assert env.problem.start == info["position"] and not env.problem.in_goal(info["position"])
    env.reset(options={"start": (0.1, 0.5)})
    assert env.problem.start == (0.1, 0.5)
    with pytest.raises(InputError, match="start"):
        env.reset(options={"start": (0.3, 0.3)})  # inside a disc


def test_collision_tests_are_the_worlds():
    from uniplan.continuous import ContinuousProblem, ContinuousWorld
    from uniplan.continuous.collision import move_allowed, point_free, segment_free

    world = ContinuousWorld(**MIXED)
    problem = ContinuousProblem(world, collision="segment")
    rng = np.random.default_rng(0)
    for point in rng.uniform(-0.05, 1.05, size=(2000, 2)).tolist():
        assert point_free(problem, point) == world.is_free(tuple(point))
    a, b = (0.1, 0.5), (0.6, 0.5)  # crosses the rect (0.45..0.5) x (0.4..0.9)
    assert point_free(problem, b) and not segment_free(problem, a, b)
    assert move_allowed(problem, a, b) and not move_allowed(problem, a, b, "segment")
    with pytest.raises(InputError, match="axis-aligned"):
        segment_free(problem, a, (0.2, 0.6))
    with pytest.raises(InputError, match="collision"):
        move_allowed(problem, a, b, "sweep")
    with pytest.raises(InputError, match="ContinuousProblem"):
        point_free(world, a)
    with pytest.raises(InputError, match="point"):
        point_free(problem, (0.1,))
