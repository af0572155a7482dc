"""GridWorld: transition table against a naive f(x, u), conventions, n-D grids."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis.extra.numpy import array_shapes, arrays

from naive_worlds import naive_components, naive_free_cells, naive_step, naive_step_nd
from uniplan.errors import InputError
from uniplan.worlds import DiscreteWorld, GridWorld, is_discrete_world


def _random_free(shape, density, seed):
    rng = np.random.default_rng(seed)
    free = rng.random(shape) >= density
    free.flat[0] = True
    return free


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("shape", [(1, 1), (1, 7), (5, 1), (4, 6), (9, 9)])
def test_table_matches_naive_step_2d(shape, seed):
    free = _random_free(shape, 0.35, seed)
    world = GridWorld(free)
    rows = free.tolist()
    cells = naive_free_cells(free)
    assert world.n_states == len(cells)
    assert world.n_actions == 4
    for state, cell in enumerate(cells):
        assert world.cell_of(state) == cell
        assert world.state_of(cell) == state
        for action in range(4):
            expected = naive_step(rows, cell, action)
            assert world.cell_of(int(world.table[state, action])) == expected


@pytest.mark.parametrize("shape", [(7,), (3, 4, 5), (2, 3, 2, 3)])
def test_table_matches_naive_step_nd(shape):
    free = _random_free(shape, 0.3, 1)
    world = GridWorld(free)
    assert world.n_actions == 2 * len(shape)
    for state, cell in enumerate(naive_free_cells(free)):
        assert world.cell_of(state) == cell
        for action in range(world.n_actions):
            expected = naive_step_nd(free, cell, action)
            assert world.cell_of(int(world.table[state, action])) == expected


def test_action_directions_follow_design_convention():
    world = GridWorld(np.ones((3, 3), dtype=bool))
    centre = world.state_of((1, 1))
    moved = [world.cell_of(int(world.table[centre, a])) for a in range(4)]
    assert moved == [(0, 1), (2, 1), (1, 0), (1, 2)]  # left, right, up (row-1), down
    assert world.action_names == ("left", "right", "up", "down")


def test_blocked_and_border_moves_stay():
    world = GridWorld.from_text(".#\n..\n")
    top_left = world.state_of((0, 0))
    assert list(world.table[top_left]) == [top_left, top_left, top_left, world.state_of((0, 1))]


def test_table_layout_and_cell_index():
    free = np.array([[True, False, True], [True, True, False]])
    world = GridWorld(free)
    assert world.table.dtype == np.uint32
    assert world.table.flags.c_contiguous
    assert world.table.shape == (4, 4)
    assert world.cell_index.tolist() == [[0, -1, 1], [2, 3, -1]]
    assert not world.table.flags.writeable
    assert isinstance(world, DiscreteWorld) and is_discrete_world(world)
    assert world.cells().tolist() == [[0, 0], [2, 0], [0, 1], [1, 1]]


def test_nd_coordinate_zero_is_last_axis():
    free = np.ones((2, 3, 4), dtype=bool)  # depth 2, height 3, width 4
    world = GridWorld(free)
    assert world.size == (4, 3, 2)
    s = world.state_of((0, 0, 0))
    assert world.cell_of(int(world.table[s, 1])) == (1, 0, 0)
    assert world.cell_of(int(world.table[s, 3])) == (0, 1, 0)
    assert world.cell_of(int(world.table[s, 5])) == (0, 0, 1)


@pytest.mark.parametrize(
    ("cell", "message"),
    [
        ((5, 0), r"cell \(5,0\) is outside the map of size 3x2"),
        ((-1, 0), "outside the map"),
        ((1, 0), r"cell \(1,0\) is blocked"),
        ((1,), "expected 2 integer coordinates"),
        (("a", 0), "expected 2 integer coordinates"),
        ((0.5, 0), "expected 2 integer coordinates"),
    ],
)
def test_state_of_rejects_bad_cells(cell, message):
    world = GridWorld(np.array([[True, False, True], [True, True, True]]))
    with pytest.raises(InputError, match=message):
        world.state_of(cell)


def test_bad_free_arrays():
    with pytest.raises(InputError, match="at least one free cell"):
        GridWorld(np.zeros((3, 3), dtype=bool))
    with pytest.raises(InputError, match="expected booleans"):
        GridWorld(np.full((2, 2), 0.5))
    with pytest.raises(InputError, match="only 0/1"):
        GridWorld(np.array([[0, 2]]))
    assert GridWorld(np.array([[0, 1]])).n_states == 1


@pytest.mark.parametrize("seed", range(4))
def test_components_match_flood_fill(seed):
    free = _random_free((12, 15), 0.45, seed)
    labels, count = GridWorld(free).components()
    assert count == naive_components(free.tolist())
    assert labels.min() == 0 and labels.max() == count - 1


def test_to_text_round_trip():
    text = "S..#\n.#..\n...G\n"
    world = GridWorld.from_text(text)
    assert world.to_text() == text
    assert GridWorld.from_text(world.to_text()) == world


def test_info_keys():
    info = GridWorld.from_text("S.#\n..G\n").info()
    assert info["width"] == 3 and info["height"] == 2
    assert info["free"] == info["n_states"] == 5
    assert info["start"] == [0, 0] and info["goal"] == [[2, 1]]
    assert info["components"] == 1 and info["n_actions"] == 4


@settings(max_examples=60, deadline=None)
@given(arrays(np.bool_, array_shapes(min_dims=1, max_dims=3, min_side=1, max_side=5)))
def test_table_matches_naive_step_any_shape(free):
    assume(free.any())
    world = GridWorld(free)
    cells = naive_free_cells(free)
    assert [world.cell_of(s) for s in range(world.n_states)] == cells
    for state, cell in enumerate(cells):
        for action in range(world.n_actions):
            assert world.cell_of(int(world.table[state, action])) == naive_step_nd(
                free, cell, action
            )
