"""Lazily filled lattice tables of the d-dimensional engine (uniplan.continuous._lazy).

The tables change only the speed: every run must equal the direct path (tables=False)
and, on small cases, the exact rational reference, in every step, position and count.
"""

from __future__ import annotations

import numpy as np
import pytest

from naive_spatial import naive_run
from test_spatial_engine import mixed_world, random_source
from uniplan.continuous import FixedStepPlan, ScaleFreePlan, _lazy, _walks
from uniplan.continuous import run as spatial
from uniplan.continuous.io import random_balls


def same_runs(problem, plan, max_steps):
    run = spatial.run_continuous
    a = run(problem, plan, max_steps, record_trajectory=True)
    b = run(problem, plan, max_steps, record_trajectory=True, tables=False)
    assert a.to_json() == b.to_json()
    np.testing.assert_array_equal(a.lattice, b.lattice)
    np.testing.assert_array_equal(a.step_sizes, b.step_sizes)
    c = run(problem, plan, max_steps)
    assert (c.visited, c.steps_taken, c.final_position) == (
        a.visited,
        a.steps_taken,
        a.final_position,
    )
    if problem.d == 2:
        assert run(problem, plan, max_steps).to_json() == a.to_json()
    return a


@pytest.mark.parametrize("kind", ["scale-free", "fixed"])
@pytest.mark.parametrize("d", [2, 3])
def test_long_runs_equal_the_direct_path(d, kind):
    """Many segments, digit chunks (4096, 8192, ...) and visited-set growths."""
    world = random_balls(d, 15, (0.05, 0.12), seed=d)
    problem = world.make_problem(goal=tuple(g + 1e-7 for g in world.goal), goal_radius=1e-9)
    source = random_source(300_000, d, 2 * d)
    plan = ScaleFreePlan(source) if kind == "scale-free" else FixedStepPlan(source)  # s0 / 32
    result = same_runs(problem, plan, 120_000)
    assert result.visited > 520  # the visited set (1024 slots at first) grew


@pytest.mark.parametrize("side", [8, 20])
@pytest.mark.parametrize(("d", "seed"), [(2, 5), (3, 1), (4, 3)])
def test_few_levels_tabulated_match_the_exact_reference(monkeypatch, d, seed, side):
    """With small tables only the coarse levels are tabulated, finer ones go direct."""
    monkeypatch.setattr(_walks, "TABLE_MAX_POINTS", side**d)  # 1 or 3 levels
    world = mixed_world(d, seed)
    problem = world.make_problem()
    source = random_source(8000, seed, 2 * d)
    plan = ScaleFreePlan(source, w=0.5)
    s0 = plan.unit_step(world)
    depth = spatial.lattice_depth(world, s0)
    levels = spatial._Setup(problem, plan, 10, False, True, True).levels
    assert levels.shape[0] == (1 if side == 8 else 3)
    traj, reached, visited = naive_run(problem, "scale-free", source.values, s0, depth, 2000, w=0.5)
    result = spatial.run_continuous(problem, plan, 2000, record_trajectory=True)
    assert (result.reached, result.visited, result.steps_taken) == (reached, visited, len(traj))
    expected = np.array([(0,) * d] + [t[:d] for t in traj], dtype=np.int64)
    np.testing.assert_array_equal(result.lattice, expected)


def test_a_level_keeps_its_table_until_its_coset_changes():
    world = random_balls(3, 10, (0.05, 0.1), seed=4)
    problem = world.make_problem()
    plan = FixedStepPlan(random_source(10, 1, 6), s=0.125)
    setup = spatial._Setup(problem, plan, 10, False, False, True)
    lt = _lazy.new_table(setup.levels)
    tab, _geom, lev = lt
    pos = np.zeros(3, dtype=np.int64)
    _lazy.attach(lt, pos, setup.depth, 0)
    tab[lev[0, 4]] = _lazy.KNOWN
    lev[0, 3] = 1  # level 0 holds a filled cell
    pos[0] = 1 << setup.depth  # a move of level 0: same coset
    _lazy.attach(lt, pos, setup.depth, 0)
    assert tab[lev[0, 4]] == _lazy.KNOWN
    pos[1] = 1 << (setup.depth - 1)  # a move of level 1: another coset of level 0
    _lazy.attach(lt, pos, setup.depth, 0)
    assert not tab.any() and lev[0, 3] == 0
    assert lev[0, 1] == 1 << (setup.depth - 1)


def test_a_run_goes_on_by_direct_tests_when_a_level_has_no_table(monkeypatch):
    """The endpoint walk takes each segment's path in turn: the first segment without a
    table goes by direct tests (``_direct_points``, compiled then), mid-chunk."""
    monkeypatch.setattr(_walks, "TABLE_MAX_POINTS", 8**3)  # level 0 only
    starts = []
    walk = _walks._direct_points
    monkeypatch.setattr(_walks, "_direct_points", lambda *a: starts.append(a[5]) or walk(*a))
    world = random_balls(3, 15, (0.05, 0.12), seed=3)
    problem = world.make_problem(goal=tuple(g + 1e-7 for g in world.goal), goal_radius=1e-9)
    plan = ScaleFreePlan(random_source(20_000, 3, 6))
    a = spatial.run_continuous(problem, plan, 5000, record_trajectory=True)
    assert starts and 0 < starts[0] < 4096  # entered after the first stages, in chunk 1
    b = spatial.run_continuous(problem, plan, 5000, record_trajectory=True, tables=False)
    assert a.to_json() == b.to_json()
    np.testing.assert_array_equal(a.lattice, b.lattice)
    np.testing.assert_array_equal(a.step_sizes, b.step_sizes)
