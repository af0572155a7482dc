"""BFS kernels against pure-Python references; shortest action words."""

from __future__ import annotations

import numpy as np
import pytest

from naive_worlds import naive_bfs, naive_distance_to
from uniplan.errors import InputError
from uniplan.worlds import (
    Automaton,
    GridWorld,
    apply_actions,
    bfs_distances,
    bfs_distances_to,
    reachable_mask,
    shortest_actions,
)


def _random_grid(seed, shape=(7, 9), density=0.35):
    rng = np.random.default_rng(seed)
    free = rng.random(shape) >= density
    free.flat[0] = True
    return GridWorld(free)


def _random_automaton(seed, n=12, k=3):
    rng = np.random.default_rng(seed)
    return Automaton(rng.integers(0, n, size=(n, k)))


WORLDS = [_random_grid(s) for s in range(5)] + [_random_automaton(s) for s in range(5)]


@pytest.mark.parametrize("world", WORLDS, ids=lambda w: w.name)
def test_bfs_distances_match_naive(world):
    table = world.table.tolist()
    for sources in ([0], [0, world.n_states - 1], list(range(0, world.n_states, 3))):
        assert bfs_distances(world, sources).tolist() == naive_bfs(table, sources)
    assert reachable_mask(world, 0).tolist() == [d >= 0 for d in naive_bfs(table, [0])]


@pytest.mark.parametrize("world", WORLDS, ids=lambda w: w.name)
def test_bfs_distances_to_match_naive(world):
    table = world.table.tolist()
    targets = [world.n_states - 1, world.n_states // 2]
    assert bfs_distances_to(world, targets).tolist() == naive_distance_to(table, targets)
    mask = np.zeros(world.n_states, dtype=bool)
    mask[targets] = True
    assert bfs_distances_to(world, mask).tolist() == naive_distance_to(table, targets)


@pytest.mark.parametrize("world", WORLDS, ids=lambda w: w.name)
def test_shortest_actions_are_shortest_and_reach_the_goal(world):
    table = world.table.tolist()
    dist = naive_bfs(table, [0])
    for goal in range(world.n_states):
        mask = np.zeros(world.n_states, dtype=bool)
        mask[goal] = True
        word = shortest_actions(world, 0, mask)
        if dist[goal] < 0:
            assert word is None
            continue
        assert word.dtype == np.uint8 and len(word) == dist[goal]
        assert apply_actions(world, 0, word)[-1] == goal


def test_shortest_actions_start_in_goal_is_empty():
    world = _random_grid(0)
    mask = np.ones(world.n_states, dtype=bool)
    assert shortest_actions(world, 0, mask).size == 0


def test_search_validates_input():
    world = _random_grid(0)
    with pytest.raises(InputError, match="outside"):
        bfs_distances(world, [world.n_states])
    with pytest.raises(InputError, match="goal mask"):
        shortest_actions(world, 0, np.zeros(3, dtype=bool))
    with pytest.raises(InputError, match="actions"):
        apply_actions(world, 0, [4])
    with pytest.raises(InputError, match="at least one"):
        bfs_distances(world, [])
