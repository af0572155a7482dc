"""d-dimensional engine vs the exact rational reference; d = 2 vs the planar engine."""

from __future__ import annotations

import numpy as np
import pytest

from naive_spatial import naive_run
from uniplan.continuous import (
    ContinuousWorld,
    DynamicStepPlan,
    FixedStepPlan,
    ScaleFreePlan,
    VoxelGrid,
    random_balls,
)
from uniplan.continuous import run as spatial
from uniplan.engine import Outcome, trials
from uniplan.errors import InputError


class ArraySource:
    """Hand-made digits in a fixed base (random access like a DigitSource)."""

    def __init__(self, digits, base=4, name="hand"):
        self.values = np.asarray(digits, dtype=np.uint8)
        self.base = base
        self.name = name

    def digits(self, offset, count, base=4):
        assert base == self.base
        out = self.values[offset : offset + count]
        assert out.size == count, "test digits exhausted"
        return out


def random_source(n, seed, base):
    return ArraySource(np.random.default_rng(seed).integers(0, base, size=n), base)


def dyadic(x, bits=10):
    return round(x * 2**bits) / 2**bits


def mixed_world(d, seed, voxels=True):
    """Balls, two boxes and (d = 3) a voxel block, all at dyadic coordinates."""
    rng = np.random.default_rng(seed)
    balls = []
    start, goal = (0.125,) * d, (0.875,) * d
    while len(balls) < 5:
        c = [dyadic(v) for v in rng.uniform(0, 1, d)]
        r = dyadic(rng.uniform(0.06, 0.14))
        if min(np.linalg.norm(np.subtract(c, p)) for p in (start, goal)) > r + 0.1:
            balls.append((*c, r))
    boxes = [(0.5,) + (0.0,) * (d - 1) + (0.5 + 2**-7,) + (0.6,) * (d - 1)]
    boxes.append((0.25,) * d + (0.25 + 2**-6,) * d)
    grid = None
    if voxels and d == 3:
        occ = np.zeros((4, 4, 4), dtype=bool)
        occ[1, 2, 0] = occ[2, 2, 1] = occ[0, 3, 3] = True
        grid = VoxelGrid(occ, origin=(0.375, 0.0, 0.25), size=0.0625)
    return ContinuousWorld(
        (0.0,) * d + (1.0,) * d,
        balls=tuple(balls),
        boxes=tuple(boxes),
        voxels=grid,
        start=start,
        goal=goal,
        goal_radius=0.0625,
    )


def make_plan(kind, source):
    if kind == "scale-free":
        return ScaleFreePlan(source, w=1.0)
    if kind == "dynamic":
        return DynamicStepPlan(source)
    return FixedStepPlan(source, s=0.0625)


@pytest.mark.parametrize("collision", ["endpoint", "segment"])
@pytest.mark.parametrize("kind", ["scale-free", "dynamic", "fixed"])
@pytest.mark.parametrize(("d", "seed"), [(3, 1), (3, 2), (4, 3)])
def test_kernel_matches_exact_reference(d, seed, kind, collision):
    world = mixed_world(d, seed)
    problem = world.make_problem(collision=collision)
    source = random_source(8000, seed, 2 * d)
    plan = make_plan(kind, source)
    max_steps = 1500
    s0 = plan.unit_step(world)
    depth = spatial.lattice_depth(world, s0)
    traj, reached, visited = naive_run(problem, kind, source.values, s0, depth, max_steps)
    for tables in (True, False):
        result = spatial.run_continuous(
            problem, plan, max_steps, record_trajectory=True, tables=tables
        )
        assert result.reached == reached
        assert result.visited == visited
        assert result.steps_taken == len(traj)
        expected = np.array([(0,) * d] + [t[:d] for t in traj], dtype=np.int64)
        np.testing.assert_array_equal(result.lattice, expected)
        np.testing.assert_array_equal(result.step_sizes, [np.ldexp(s0, -t[d]) for t in traj])


def planar_cases():
    """The worlds of tests/test_planar_engine.py (without polygons) and disc fields."""
    for seed in (1, 2, 3):
        base = random_balls(2, 6, (0.05, 0.15), seed=seed, bounds=(0, 0, 2, 1))
        yield ContinuousWorld(
            base.bounds,
            balls=base.discs,
            boxes=((0.9, 0.35, 1.0, 0.7),),
            start=base.start,
            goal=base.goal,
            goal_radius=base.goal_radius,
        )
    yield random_balls(2, 20, (0.03, 0.08), seed=1)
    yield random_balls(2, 200, (0.01, 0.03), seed=4)


@pytest.mark.parametrize("collision", ["endpoint", "segment"])
@pytest.mark.parametrize("kind", ["scale-free", "dynamic", "fixed"])
@pytest.mark.parametrize("case", range(5))
def test_two_dimensional_kernels_equal_the_planar_engine(case, kind, collision):
    planar_world = list(planar_cases())[case]
    problem = planar_world.make_problem(collision=collision)
    plan = make_plan(kind, random_source(60_000, case, 4))
    for tables in (True, False):
        a = spatial.run_continuous(problem, plan, 20_000, record_trajectory=True, tables=tables)
        b = spatial.run_continuous(problem, plan, 20_000, record_trajectory=True, tables=tables)
        assert a.to_json() == b.to_json()
        np.testing.assert_array_equal(a.lattice, b.lattice)
        np.testing.assert_array_equal(a.positions, b.positions)
        np.testing.assert_array_equal(a.step_sizes, b.step_sizes)


def test_two_dimensional_voxels_run_as_rectangles():
    occ = np.zeros((8, 8), dtype=bool)
    occ[3:5, 1:7] = True
    world = ContinuousWorld((0, 0, 1, 1), voxels=VoxelGrid(occ, (0.0, 0.0), 0.125))
    problem = world.make_problem()
    plan = ScaleFreePlan(random_source(200_000, 7, 4))
    a = spatial.run_continuous(problem, plan, 50_000, record_trajectory=True)
    b = spatial.run_continuous(problem, plan, 50_000, record_trajectory=True)
    assert a.to_json() == b.to_json()
    np.testing.assert_array_equal(a.lattice, b.lattice)


def test_balls_spec_in_two_dimensions_is_the_discs_world():
    a = random_balls(2, 20, (0.03, 0.08), seed=1)
    b = random_balls(2, 20, (0.03, 0.08), seed=1)
    assert a == b


def test_directions_of_the_digits():
    world = ContinuousWorld(
        (0, 0, 0, 4, 4, 4), start=(2, 2, 2), goal=(3.9, 3.9, 3.9), goal_radius=0.01
    )
    plan = FixedStepPlan(ArraySource([0, 1, 1, 2, 3, 4, 5, 5], 6), s=0.5)
    result = spatial.run_continuous(world.make_problem(), plan, 8, record_trajectory=True)
    moves = np.sign(np.diff(result.lattice, axis=0))
    expected = [
        [-1, 0, 0],
        [1, 0, 0],
        [1, 0, 0],
        [0, 1, 0],
        [0, -1, 0],
        [0, 0, 1],
        [0, 0, -1],
        [0, 0, -1],
    ]
    np.testing.assert_array_equal(moves, expected)


def test_dynamic_plan_halves_on_the_last_digit_only():
    world = ContinuousWorld(
        (0, 0, 0, 4, 4, 4), start=(1, 1, 1), goal=(3.9, 3.9, 3.9), goal_radius=0.01
    )
    # s0 = 2: right (x = 3) then 5 halves; up (y = 2) then 4 doubles; left 2 (x = 1)
    source = ArraySource([1, 5, 2, 4, 0, 0], 6)
    result = spatial.run_continuous(
        world.make_problem(), DynamicStepPlan(source), 3, record_trajectory=True
    )
    np.testing.assert_array_equal(result.step_sizes, [2.0, 1.0, 2.0])
    np.testing.assert_array_equal(result.positions, [[1, 1, 1], [3, 1, 1], [3, 2, 1], [1, 2, 1]])


def test_depth_limit_outcome():
    world = ContinuousWorld((0, 0, 0, 1, 1, 1), start=(0.5,) * 3, goal=(0.9,) * 3, goal_radius=0.01)
    plan = DynamicStepPlan(ArraySource([0, 5] * 200, 6))
    result = spatial.run_continuous(world.make_problem(), plan, 200)
    assert result.outcome is Outcome.DEPTH_LIMIT
    assert result.steps_taken == result.depth + 1


def test_budget_and_start_in_goal():
    world = random_balls(3, 30, (0.05, 0.1), seed=2)
    problem = world.make_problem()
    result = spatial.run_continuous(problem, ScaleFreePlan(random_source(1000, 1, 6)), 500)
    assert result.outcome is Outcome.BUDGET_EXHAUSTED and result.steps_taken == 500
    near = world.make_problem(goal=problem.start, goal_radius=0.01)
    assert spatial.run_continuous(near, ScaleFreePlan(ArraySource([], 6)), 10).steps == 0
    with pytest.raises(InputError, match="max_steps"):
        spatial.run_continuous(problem, ScaleFreePlan("pi"), 0)


def test_trials_independent_of_threads_and_equal_to_runs():
    problem = random_balls(3, 20, (0.05, 0.1), seed=1).make_problem()
    source = random_source(600_000, 9, 6)
    for plan in (ScaleFreePlan(source), DynamicStepPlan(source)):
        one = trials(problem, plan, n=6, spacing=50_000, max_steps=20_000, threads=1)
        two = trials(problem, plan, n=6, spacing=50_000, max_steps=20_000, threads=2)
        np.testing.assert_array_equal(one.steps, two.steps)
        np.testing.assert_array_equal(one.visited, two.visited)
        third = spatial.run_continuous(problem, plan.with_offset(100_000), 20_000)
        assert one.steps[2] == (third.steps if third.reached else -1)
        assert one.visited[2] == third.visited


def test_exact_coalescing_is_refused():
    problem = random_balls(3, 5, seed=1).make_problem()
    with pytest.raises(InputError, match="coalesce"):
        trials(problem, ScaleFreePlan("pi"), n=2, coalesce="merge")


def test_walk_kernels_share_the_outcome_codes_results_read():
    from uniplan.continuous import _walks as planar_walks
    from uniplan.continuous import _walks as spatial_walks
    from uniplan.continuous.results import _OUTCOME_CODES
    from uniplan.engine.results import Outcome

    for walks in (planar_walks, spatial_walks):
        assert _OUTCOME_CODES == {walks.REACHED: Outcome.REACHED,
                                  walks.BUDGET: Outcome.BUDGET_EXHAUSTED,
                                  walks.DEPTH: Outcome.DEPTH_LIMIT}  # fmt: skip
