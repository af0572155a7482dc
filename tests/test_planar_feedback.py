"""bump-halve against the stage-by-stage reference; trials are thread-independent."""

from __future__ import annotations

import numpy as np
import pytest

from naive_feedback import naive_bump_halve
from uniplan.continuous import (
    ContinuousProblem,
    ContinuousWorld,
    lattice_depth,
    random_balls,
    run_continuous,
)
from uniplan.continuous.plans import BumpHalvePlan
from uniplan.errors import InputError


class ArraySource:
    def __init__(self, digits, name="hand"):
        self.values = np.asarray(digits, dtype=np.uint8)
        self.name = name

    def digits(self, offset, count, base=4):
        assert base == 4
        return self.values[offset : offset + count]


def _world(seed):
    base = random_balls(2, 6, (0.05, 0.15), seed=seed, bounds=(0, 0, 2, 1))
    return ContinuousWorld(
        base.bounds, balls=base.discs, boxes=((0.9, 0.35, 1.0, 0.7),),
        start=base.start, goal=base.goal, goal_radius=base.goal_radius,
    )  # fmt: skip


@pytest.mark.parametrize("collision", ["endpoint", "segment"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_bump_halve_matches_naive(collision, seed):
    problem = ContinuousProblem(_world(seed), collision=collision)
    source = ArraySource(np.random.default_rng(seed).integers(0, 4, 8000))
    plan = BumpHalvePlan(source)
    s0 = plan.unit_step(problem.world)
    depth = lattice_depth(problem.world, s0)
    traj, reached, visited, _ = naive_bump_halve(problem, source.values, s0, depth, 3000)
    result = run_continuous(problem, plan, 3000, record_trajectory=True)
    assert result.reached == reached
    assert result.visited == visited
    assert result.steps_taken == len(traj)
    expected = np.array([(0, 0)] + [(i, j) for i, j, _ in traj], dtype=np.int64)
    np.testing.assert_array_equal(result.lattice, expected)
    np.testing.assert_array_equal(result.step_sizes, [np.ldexp(s0, -d) for *_, d in traj])


def test_depth_limit_against_a_wall():
    """Always left: the robot closes in on the box's left side with ever finer steps
    (each bump halves the step) until d passes the lattice depth M."""
    problem = ContinuousProblem(random_balls(2, 20, (0.03, 0.08), seed=1))
    source = ArraySource(np.zeros(5000, np.uint8))
    plan = BumpHalvePlan(source)
    s0 = plan.unit_step(problem.world)
    depth = lattice_depth(problem.world, s0)
    traj, _, _, outcome = naive_bump_halve(problem, source.values, s0, depth, 5000)
    result = run_continuous(problem, plan, 5000)
    assert outcome == "depth" and result.outcome.value == "depth_limit"
    assert result.steps_taken == len(traj)


def test_trials_do_not_depend_on_threads():
    from uniplan.engine import trials

    problem = ContinuousProblem(random_balls(2, 20, (0.03, 0.08), seed=1))
    source = ArraySource(np.random.default_rng(4).integers(0, 4, 400_000))
    plan = BumpHalvePlan(source)
    one = trials(problem, plan, n=6, spacing=50_000, max_steps=40_000, threads=1)
    two = trials(problem, plan, n=6, spacing=50_000, max_steps=40_000, threads=2)
    assert one.steps.tolist() == two.steps.tolist()
    assert one.visited.tolist() == two.visited.tolist()
    for k in range(6):
        single = run_continuous(problem, plan.with_offset(50_000 * k), 40_000)
        assert one.steps[k] == (single.steps if single.reached else -1)
    with pytest.raises(InputError, match="merge"):
        trials(problem, plan, n=2, coalesce="merge")


def test_bump_halve_through_the_one_interface():
    from uniplan.engine import run, trials
    from uniplan.plans import make_plan

    problem = ContinuousProblem(random_balls(2, 20, (0.03, 0.08), seed=1))
    source = ArraySource(np.random.default_rng(4).integers(0, 4, 100_000))
    plan = make_plan("bump-halve:s0=0.5", source)
    assert plan.family == "continuous" and plan.description == "bump-halve:s0=0.5"
    one = run(problem, plan, 20_000)
    assert one.steps == run_continuous(problem, BumpHalvePlan(source, s0=0.5), 20_000).steps
    study = trials(problem, plan, n=2, spacing=40_000, max_steps=20_000)
    assert study.spacing == 40_000 and study.extra["plan"] == "bump-halve"
    with pytest.raises(InputError, match="continuous"):
        run(problem, make_plan("bump-skip", source), 10)
