"""Learning optimal plans (Section 5) against the naive robot and BFS."""

from __future__ import annotations

import numpy as np
import pytest

from naive_theory import ArrayPlan, bfs_distance, grid_world, learn, random_grid, run
from uniplan.analysis import LearnOutcome, learn_optimal_plan
from uniplan.errors import InputError, UnreachableGoalError


class _Problem:
    """x_I and X_G on a test world (the attributes of uniplan.problem.Problem used)."""

    def __init__(self, world, start_state, goal_states):
        self.world = world
        self.start_state = start_state
        self.goal_mask = np.zeros(world.n_states, dtype=bool)
        self.goal_mask[list(goal_states)] = True


@pytest.mark.parametrize("seed", range(8))
def test_matches_naive_robot(seed):
    world = random_grid(6, 5, 0.2, seed)
    problem = _Problem(world, 0, [world.n_states - 1])
    actions = np.random.default_rng(seed).integers(0, 4, 30_000).astype(np.uint8)
    result = learn_optimal_plan(problem, ArrayPlan(actions), 30_000)
    naive = learn(world.table, 0, problem.goal_mask, actions)
    optimal = bfs_distance(world.table, 0, problem.goal_mask)
    assert result.optimal_length == optimal
    # the library stops once optimal: its history is the naive one up to that point
    assert result.history == naive[: len(result.history)]
    if result.found_optimal_at is not None:
        assert result.best_length == optimal and result.outcome is LearnOutcome.OPTIMAL
        assert result.history[-1] == (result.found_optimal_at, optimal)
    else:
        assert result.history == naive
        assert all(length > optimal for _, length in naive)
    if result.best_plan is not None:
        assert problem.goal_mask[run(world.table, 0, result.best_plan)]


def test_learns_the_optimum_on_a_small_grid():
    world = grid_world("....\n.#..\n....")
    problem = _Problem(world, 0, [world.state_of((3, 2))])
    actions = np.random.default_rng(5).integers(0, 4, 50_000).astype(np.uint8)
    result = learn_optimal_plan(problem, ArrayPlan(actions), 50_000)
    assert result.found_optimal_at is not None
    assert result.best_length == result.optimal_length == 5
    assert problem.goal_mask[run(world.table, 0, result.best_plan)]
    lengths = [length for _, length in result.history]
    assert lengths == sorted(lengths, reverse=True) and len(set(lengths)) == len(lengths)


def test_json_keys():
    world = grid_world("...")
    problem = _Problem(world, 0, [2])
    result = learn_optimal_plan(problem, ArrayPlan([1, 0, 1, 1]), 4)
    data = result.to_json()
    assert data["best_length"] == 2 and data["optimal_length"] == 2
    assert data["found_optimal_at"] == 4 and data["history"] == [[4, 2]]
    assert data["best_plan"] == "11"


def test_nothing_recorded_within_budget():
    world = grid_world("...")
    result = learn_optimal_plan(_Problem(world, 0, [2]), ArrayPlan([0, 0, 0]), 3)
    assert result.best_plan is None and result.outcome is LearnOutcome.NONE
    assert result.to_json()["best_length"] is None


def test_start_in_goal():
    world = grid_world("..")
    result = learn_optimal_plan(_Problem(world, 0, [0]), ArrayPlan([1]), 1)
    assert result.best_length == 0 and result.found_optimal_at == 0


def test_unreachable_goal():
    world = grid_world(".#.")
    with pytest.raises(UnreachableGoalError, match="unreachable"):
        learn_optimal_plan(_Problem(world, 0, [1]), ArrayPlan([1]), 1)


@pytest.mark.parametrize("steps", [0, -1, 10**12])
def test_bad_budget(steps):
    world = grid_world("...")
    with pytest.raises(InputError, match=r"^max_steps: "):
        learn_optimal_plan(_Problem(world, 0, [2]), ArrayPlan([1]), steps)


def test_real_problem_and_pi(movingai_dir):
    from uniplan.plans import RichPlan
    from uniplan.problem import Problem
    from uniplan.worlds import GridWorld

    world = GridWorld.from_movingai(movingai_dir / "empty-8-8.map")
    problem = Problem(world, (0, 0), (3, 2))
    plan = RichPlan("pi", offset=0)
    result = learn_optimal_plan(problem, plan, 2_000_000)
    assert result.optimal_length == problem.distance == 5
    naive = learn(world.table, problem.start_state, problem.goal_mask, plan.actions(0, 200_000, 4))
    assert result.history[: len(naive)] == naive[: len(result.history)]
    assert result.found_optimal_at is not None and result.best_length == 5


def test_interrupt_keeps_the_history(monkeypatch):
    from uniplan.analysis import _inputs

    monkeypatch.setattr(_inputs.action_chunks, "__defaults__", (100,))
    world = random_grid(6, 5, 0.2, 1)
    problem = _Problem(world, 0, [world.n_states - 1])
    actions = np.random.default_rng(1).integers(0, 4, 30_000).astype(np.uint8)

    class Stopping(ArrayPlan):
        def actions(self, start, count, n_actions):
            if start >= 20_000:
                raise KeyboardInterrupt
            return super().actions(start, count, n_actions)

    result = learn_optimal_plan(problem, Stopping(actions), 30_000)
    naive = learn(world.table, 0, problem.goal_mask, actions[:20_000])
    assert result.found_optimal_at is None  # optimum 9, best within 20000 steps is 19
    assert result.interrupted and result.steps_done == 20_000
    assert result.history == naive and result.best_length == 19
