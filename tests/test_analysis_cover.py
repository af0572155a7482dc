"""Cover times: the numba kernel against the pure-Python reference, and the bounds."""

from __future__ import annotations

import numpy as np
import pytest

from naive_cover import cover_time, exact_cover_time, pairwise_hitting
from naive_theory import grid_world
from uniplan.analysis import _cover_kernels as kern
from uniplan.analysis.cover import _pairwise_hitting, _walk_matrix, cover_bounds, cover_times
from uniplan.errors import InputError
from uniplan.loading import load_world
from uniplan.plans import make_plan
from uniplan.problem import Problem


def _problem(spec: str) -> Problem:
    world = load_world(spec)
    return Problem(world, world.cell_of(0), world.cell_of(world.n_states - 1))


@pytest.mark.parametrize("spec", ["grid:3x3", "grid:5x4", "maze:3x3:seed=2", "grid:3x3x2"])
def test_kernel_matches_reference_across_chunks(spec):
    problem = _problem(spec)
    table = problem.world.table
    rng = np.random.default_rng(7)
    for _ in range(5):
        actions = rng.integers(0, table.shape[1], 3000).astype(np.uint8)
        want = cover_time(table, problem.start_state, actions)
        seen = np.zeros(table.shape[0], np.uint8)
        seen[problem.start_state] = 1
        cur = np.array([problem.start_state], np.int64)
        left = np.array([table.shape[0] - 1], np.int64)
        got, t0 = -1, 0
        for chunk in np.array_split(actions, 7):  # state carried across chunks
            hit = kern.cover_chunk(table, chunk, cur, seen, left)
            if hit > 0:
                got = t0 + hit
                break
            t0 += chunk.size
        assert got == want


def test_cover_times_of_a_plan_match_the_reference():
    problem = _problem("grid:4x4")
    ct = cover_times(problem, "pi", n=4, spacing=1000, max_steps=100_000)
    plan = make_plan("rich", "pi")
    for off, steps in zip(ct.offsets, ct.steps, strict=True):
        actions = plan.with_offset(int(off)).actions(0, 100_000, 4)
        assert steps == cover_time(problem.world.table, problem.start_state, actions)
    assert ct.covered.all() and ct.mean == pytest.approx(ct.steps.mean())
    short = cover_times(problem, "pi", n=2, max_steps=3)
    assert not short.covered.any() and np.isnan(short.mean)


def test_unreachable_states_are_not_required():
    world = grid_world("...#..\n.#.#..\n...#..")  # the right part is never reachable
    problem = Problem(world, (0, 0), (2, 2))
    assert problem.n_reachable == 8 < world.n_states
    ct = cover_times(problem, "e", n=3, spacing=777, max_steps=50_000)
    assert ct.covered.all() and ct.n_states == 8
    for off, steps in zip(ct.offsets, ct.steps, strict=True):
        actions = make_plan("rich", "e").with_offset(int(off)).actions(0, 50_000, 4)
        assert steps == cover_time(world.table, problem.start_state, actions)
    b = cover_bounds(problem)
    assert b.n_states == 8 and b.aleliunas == 4 * 8 * 7
    assert b.matthews_lower <= exact_cover_time_of(world.table, problem) <= b.matthews_upper


def exact_cover_time_of(table, problem):
    """The exact expected cover time on the reachable part (re-indexed for the reference)."""
    states = np.flatnonzero(problem.reachable_mask)
    index = {int(s): i for i, s in enumerate(states)}
    sub = np.array([[index[int(y)] for y in table[s]] for s in states])
    return exact_cover_time(sub, index[problem.start_state])


def test_pairwise_hitting_from_fundamental_matrix_matches_solves():
    problem = _problem("maze:2x3:seed=1")
    p, _, _ = _walk_matrix(problem.world.table, problem.reachable_mask)
    assert np.allclose(_pairwise_hitting(p.toarray()), pairwise_hitting(problem.world.table))


@pytest.mark.parametrize("spec", ["grid:3x3", "grid:4x2", "maze:2x2:seed=3"])
def test_bounds_bracket_the_exact_expected_cover_time(spec):
    problem = _problem(spec)
    exact = exact_cover_time(problem.world.table, problem.start_state)
    b = cover_bounds(problem)
    assert b.matthews_lower <= exact <= min(b.matthews_upper, b.aleliunas)
    assert b.matthews_lower > 0.3 * exact  # the greedy set makes the bound useful


def test_bounds_limits_and_bad_input():
    b = cover_bounds(_problem("grid:6x6"), max_states=10)
    assert b.matthews_upper is None and b.aleliunas == 4 * 36 * 35 and "10 states" in b.note
    with pytest.raises(InputError, match="n"):
        cover_times(_problem("grid:3x3"), "pi", n=0)
    with pytest.raises(InputError, match="plan"):
        cover_times(_problem("grid:3x3"), 3.5)
