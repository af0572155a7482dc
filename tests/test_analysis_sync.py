"""Synchronizing words: verified, exact against brute force, known facts, real maps."""

from __future__ import annotations

import numpy as np
import pytest

from naive_theory import (
    TableWorld,
    grid_world,
    is_synchronizing,
    random_grid,
    run,
    shortest_sync_length,
)
from uniplan.analysis import (
    NotSynchronizingError,
    apply_word,
    cerny_bound,
    conformant_plan,
    synchronizing_word,
    verify_synchronizing,
)
from uniplan.errors import InputError

METHODS = ("chase", "greedy", "exact")


def cerny_automaton(n: int) -> TableWorld:
    """C_n: a = cyclic shift, b = merge state n-1 into 0; shortest word (n-1)^2."""
    table = np.empty((n, 2), dtype=np.uint32)
    table[:, 0] = (np.arange(n) + 1) % n
    table[:, 1] = np.arange(n)
    table[n - 1, 1] = 0
    return TableWorld(table, name=f"cerny-{n}")


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6, 7])
def test_exact_on_cerny_automaton_reaches_the_bound(n):
    result = synchronizing_word(cerny_automaton(n), "exact")
    assert result.verified
    assert result.length == cerny_bound(n) == result.cerny_bound


@pytest.mark.parametrize("method", ["chase", "greedy"])
@pytest.mark.parametrize("n", [3, 6, 9])
def test_heuristics_on_cerny_automaton_are_verified(method, n):
    world = cerny_automaton(n)
    result = synchronizing_word(world, method)
    assert result.verified and is_synchronizing(world.table, result.word)
    assert result.length >= cerny_bound(n)


@pytest.mark.parametrize("seed", range(5))
def test_exact_matches_brute_force_on_small_grids(seed):
    world = random_grid(4, 3, 0.2, seed)
    result = synchronizing_word(world, "exact")
    assert result.verified
    assert result.length == shortest_sync_length(world.table, result.length)
    assert result.length == 0 or shortest_sync_length(world.table, result.length - 1) is None


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("seed", range(4))
def test_every_method_synchronizes_small_grids(method, seed):
    world = random_grid(5, 4, 0.25, seed)
    result = synchronizing_word(world, method)
    assert result.verified and is_synchronizing(world.table, result.word)
    final = {run(world.table, s, result.word) for s in range(world.n_states)}
    assert final == {result.state}
    assert result.cell == list(world.cell_of(result.state))


def test_exact_is_never_longer_than_heuristics():
    world = random_grid(5, 4, 0.2, 7)
    lengths = {m: synchronizing_word(world, m).length for m in METHODS}
    assert lengths["exact"] <= min(lengths["chase"], lengths["greedy"])


@pytest.mark.parametrize("method", ["chase", "greedy"])
def test_100x100_random_grid(method):
    world = random_grid(100, 100, 0.29, 1)
    result = synchronizing_word(world, method)
    assert result.verified and verify_synchronizing(world, result.word) == result.state
    assert apply_word(world, result.word).tolist() == [result.state]
    assert result.length < world.n_states  # far below the Cerny bound 4.9e7


def test_verify_rejects_a_non_synchronizing_word():
    world = grid_world("...\n...")
    assert verify_synchronizing(world, np.array([1], dtype=np.uint8)) is None
    assert verify_synchronizing(world, np.array([0, 0, 2], dtype=np.uint8)) is not None


def test_single_state_world_has_the_empty_word():
    for method in METHODS:
        result = synchronizing_word(grid_world("."), method)
        assert result.length == 0 and result.verified


@pytest.mark.parametrize("method", METHODS)
def test_not_synchronizing_is_reported(method):
    world = grid_world("..#..")  # two components
    with pytest.raises(NotSynchronizingError, match="not synchronizing"):
        synchronizing_word(world, method)


def test_permutation_automaton_is_not_synchronizing():
    table = np.array([[1, 0], [2, 2], [0, 1]], dtype=np.uint32)
    for method in METHODS:
        with pytest.raises(NotSynchronizingError):
            synchronizing_word(TableWorld(table), method)


def test_exact_beyond_the_kernel_limit_is_no_longer_than_heuristics():
    world = random_grid(6, 6, 0.1, 0)  # > MAX_EXACT_STATES: the bidirectional search
    assert world.n_states > 20
    exact = synchronizing_word(world, "exact")
    assert exact.verified
    assert exact.length <= synchronizing_word(world, "greedy").length


def test_exact_over_budget_suggests_greedy_and_the_budget_flag():
    with pytest.raises(InputError, match="greedy or chase, or raise --max-sets"):
        synchronizing_word(random_grid(8, 8, 0.1, 0), "exact", max_sets=30)
    assert synchronizing_word(random_grid(8, 8, 0.1, 0), "exact", max_sets=10**6).verified


def test_exact_budget_must_be_a_positive_integer():
    with pytest.raises(InputError, match="max_sets"):
        synchronizing_word(random_grid(8, 8, 0.1, 0), "exact", max_sets=0)


def test_unknown_method():
    with pytest.raises(InputError, match="chase, greedy, exact"):
        synchronizing_word(grid_world(".."), "magic")


@pytest.mark.parametrize("seed", range(3))
def test_conformant_plan_solves_every_start(seed):
    world = random_grid(8, 6, 0.25, seed)
    goal = world.cell_of(world.n_states // 2)
    plan = conformant_plan(world, goal)
    assert plan.verified
    goal_state = world.state_of(goal)
    assert all(run(world.table, s, plan.word) == goal_state for s in range(world.n_states))
    assert plan.length == plan.sync_length + plan.path_length


def test_real_grid_world_matches_naive_table():
    from uniplan.worlds import GridWorld

    text = "....#\n.#...\n...#.\n#...."
    real = GridWorld.from_text(text)
    naive = grid_world(text)
    assert np.array_equal(real.table, naive.table)
    assert (
        synchronizing_word(real, "chase").word.tolist()
        == synchronizing_word(naive, "chase").word.tolist()
    )


@pytest.mark.parametrize(
    "name", ["empty-8-8.map", "maze-32-32-2.map", "random-32-32-20.map", "room-32-32-4.map"]
)
def test_real_movingai_maps(movingai_dir, name):
    from uniplan.worlds import GridWorld

    world = GridWorld.from_movingai(movingai_dir / name)
    _labels, count = world.components()
    assert count == 1  # these maps are connected: a synchronizing word exists
    for method in ("chase", "greedy"):
        result = synchronizing_word(world, method)
        assert result.verified
        assert is_synchronizing(world.table, result.word)


def test_real_automaton_class():
    from uniplan.worlds import Automaton

    table = cerny_automaton(5).table
    world = Automaton(table, names=[f"q{i}" for i in range(5)])
    exact = synchronizing_word(world, "exact")
    assert exact.length == 16 and exact.cell == [exact.state]
    plan = conformant_plan(world, "q3", exact)
    assert plan.verified and plan.final_cell == [3]
    for method in ("chase", "greedy"):
        assert synchronizing_word(world, method).verified
