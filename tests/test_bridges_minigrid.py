"""MiniGrid: native-action automaton vs the real env, skips, absolute-move conversion."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("gymnasium")
pytest.importorskip("minigrid")

from uniplan.bridges import minigrid as mg
from uniplan.bridges.minigrid_bench import bench_env, median_steps

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


def _automaton_steps(problem, actions):
    state, table = problem.start_state, problem.world.table
    for t, a in enumerate(actions, start=1):
        state = table[state, a]
        if problem.goal_mask[state]:
            return t
    return None


@pytest.mark.parametrize(
    ("env_id", "k"),
    [
        ("MiniGrid-FourRooms-v0", 3),
        ("MiniGrid-MultiRoom-N2-S4-v0", 4),
        ("MiniGrid-SimpleCrossingS9N1-v0", 3),
    ],
)
def test_automaton_reproduces_minigrid_step(env_id, k):
    env = mg.make_env(env_id, seed=1)
    layout = mg.read_layout(env, env_id)
    problem, native, _, _ = mg.native_automaton(layout)
    assert len(native) == k == layout.n_native_actions
    rng = np.random.default_rng(0)
    for _ in range(3):
        actions = rng.integers(0, k, 30_000)
        expected = _automaton_steps(problem, actions)
        assert expected is not None
        assert mg.run_native(env, actions, native, seed=1) == expected


def test_seven_action_automaton_reproduces_minigrid_random_agent():
    env = mg.make_env("MiniGrid-MultiRoom-N2-S4-v0", seed=2)
    problem, actions, _, _ = mg.native_automaton(mg.read_layout(env), full=True)
    assert actions == mg.ALL_ACTIONS
    rng = np.random.default_rng(1)
    for _ in range(3):
        word = rng.integers(0, 7, 30_000)
        assert mg.run_native(env, word, actions, seed=2) == _automaton_steps(problem, word)


def test_random_policy_in_the_real_env_is_seeded():
    env = mg.make_env("MiniGrid-Empty-5x5-v0", seed=0)
    a = mg.random_policy_steps(env, 0, 5000, action_seed=3)
    assert a is not None and a == mg.random_policy_steps(env, 0, 5000, action_seed=3)
    assert mg.random_policy_steps(env, 0, 5000, native=(0, 1, 2), action_seed=3) is not None


def test_absolute_conversion_keeps_the_layout():
    env = mg.make_env("MiniGrid-FourRooms-v0", seed=1)
    layout = mg.read_layout(env)
    problem = mg.absolute_gridworld(layout)
    base = env.unwrapped
    assert problem.world.free.shape == (base.height, base.width)
    assert problem.start_cell == tuple(int(v) for v in base.agent_pos)
    assert problem.distance is not None
    # turning costs steps: the native optimum is never shorter than the absolute one
    native = mg.native_automaton(layout).safe
    assert native.distance >= problem.distance


@pytest.mark.parametrize(
    ("env_id", "reason"),
    [
        ("MiniGrid-RedBlueDoors-6x6-v0", "no goal"),
        ("MiniGrid-DoorKey-5x5-v0", "key"),
        ("MiniGrid-WFC-MazeSimple-v0", "failed to build"),
        ("MiniGrid-Nope-v0", "not a registered"),
    ],
)
def test_unsupported_envs_are_skipped_with_reason(env_id, reason):
    report = bench_env(env_id, n_offsets=1, max_steps=1000)
    assert report.status == "skipped" and reason in report.reason and env_id in report.reason


def test_bench_env_small():
    report = bench_env("MiniGrid-Empty-5x5-v0", n_offsets=2, spacing=1000, max_steps=50_000)
    assert report.random_native and report.random_full
    assert report.status == "ok" and report.n_actions == 3
    assert report.agree  # gym-driven steps == compiled-automaton steps, per offset
    assert all(s is not None for s in report.plan_native + report.plan_absolute)
    assert all(s >= report.optimal_native for s in report.plan_native)
    data = report.to_json()
    assert data["agree"] is True and isinstance(data["plan_native"], list)
    assert median_steps([None, 1, 2]) == 2.0


def test_lava_is_terminal_and_deadly():
    env = mg.make_env("MiniGrid-LavaGapS5-v0", seed=0)
    auto = mg.native_automaton(mg.read_layout(env))
    assert auto.deadly.any() and auto.safe.distance is not None
    rng = np.random.default_rng(4)
    outcomes = set()
    for _ in range(20):
        word = rng.integers(0, 3, 2000)
        states = [auto.problem.start_state]
        for a in word:
            states.append(int(auto.problem.world.table[states[-1], a]))
            if auto.problem.goal_mask[states[-1]]:
                break
        reached = bool(auto.problem.goal_mask[states[-1]])
        expected = len(states) - 1 if reached and not auto.deadly[states[-1]] else None
        outcomes.add(expected is None)
        assert mg.run_native(env, word, auto.actions, seed=0) == expected
    assert outcomes == {True, False}  # some words die in the lava, some reach the goal
    report = bench_env("MiniGrid-LavaGapS5-v0", n_offsets=4, spacing=1000, max_steps=20_000)
    assert report.status == "ok" and report.agree and len(report.died) == 3


@pytest.mark.parametrize("env_id", ["MiniGrid-FourRooms-v0", "MiniGrid-MultiRoom-N2-S4-v0"])
def test_native_automaton_without_lava_is_strongly_connected(env_id):
    """Every native move can be undone, so the paper's argument applies (docs/bridges.md)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    auto = mg.native_automaton(mg.read_layout(mg.make_env(env_id, seed=0)))
    table = np.asarray(auto.problem.world.table, dtype=np.int64)
    rows = np.repeat(np.arange(table.shape[0]), table.shape[1])
    graph = coo_matrix((np.ones(rows.size), (rows, table.ravel())), shape=(len(table),) * 2)
    n_components, _ = connected_components(graph, directed=True, connection="strong")
    assert n_components == 1 and not auto.deadly.any()
