"""The planar dynamic plan's block table (uniplan.continuous._blocks): sound classes, exact
bounds, and walks equal to the direct tests bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from uniplan.continuous import ContinuousWorld, DynamicStepPlan, _blocks, run_continuous
from uniplan.continuous import run as planar
from uniplan.continuous._kernels import free_points


class ArraySource:
    name = "array"

    def __init__(self, values):
        self.values = np.asarray(values, dtype=np.uint8)

    def digits(self, offset, count, base=4):
        assert base == 4
        return self.values[offset : offset + count]


def random_world(seed, n=15):
    """Random discs (one large: full cells), a rectangle flush with the box, a thin one,
    a triangle; start and goal kept free."""
    rng = np.random.default_rng(seed)
    start, goal = (0.05 + 0.01 * rng.random(), 0.93), (1.9, 0.06)
    discs = []
    while len(discs) < n:
        c = rng.uniform((0, 0), (2, 1))
        r = rng.uniform(0.02, 0.15) if discs else 0.3
        if min(np.hypot(*(c - np.asarray(p))) for p in (start, goal)) > r + 0.05:
            discs.append((*c, r))
    return ContinuousWorld(
        (0.0, 0.0, 2.0, 1.0),
        balls=tuple(discs),
        boxes=((0.9, 0.0, 1.0, 0.3), (0.4, 0.4, 0.4 + 1e-3, 0.6)),
        polygons=(((1.2, 0.7), (1.5, 0.75), (1.3, 0.95)),),
        start=start, goal=goal, goal_radius=0.04,
    )  # fmt: skip


def table_of(problem):
    setup = planar._Setup(problem, DynamicStepPlan(ArraySource([0])), 10**6, False, False, True)
    return setup, setup.blocks


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_free_and_blocked_classes_agree_with_the_point_test(seed):
    world = random_world(seed)
    setup, (tab, _tbl, lb, geom, _runs) = table_of(world.make_problem())
    assert tab.size > 0
    rng = np.random.default_rng(seed)
    pts = [rng.uniform((0, 0), (2, 1), (20000, 2))]
    for cx, cy, r in (*world.discs, (*world.goal, world.goal_radius)):
        t = rng.uniform(0, 2 * np.pi, 3000)
        scale = rng.choice([1e-3, 1e-9, 1e-12, 0.0], 3000) * rng.uniform(-1, 1, 3000)
        pts.append(np.c_[cx + r * (1 + scale) * np.cos(t), cy + r * (1 + scale) * np.sin(t)])
    for x0, y0, x1, y1 in world.rects:
        q = rng.uniform((x0, y0), (x1, y1), (3000, 2))
        q[:1500, 0] = rng.choice([x0, x1], 1500) + rng.normal(0, 1e-6, 1500)
        q[1500:, 1] = rng.choice([y0, y1], 1500) + rng.normal(0, 1e-6, 1500)
        pts.append(q)
    xs = np.concatenate(pts)
    h, x_i = setup.fs[0], setup.fp[0]
    p = np.round((xs - x_i) / h).astype(np.int64)
    x, y = x_i[0] + p[:, 0] * h, x_i[1] + p[:, 1] * h  # the kernels' own point of p
    inside = (p[:, 0] >= lb[0]) & (p[:, 0] <= lb[1]) & (p[:, 1] >= lb[2]) & (p[:, 1] <= lb[3])
    sh = geom[0, 0]
    block = ((p[inside] >> sh) - geom[1]) @ geom[2]
    cls = np.full(p.shape[0], -1)
    cls[inside] = (tab[block >> 5] >> ((block & 31) * 2).astype(np.uint64)) & np.uint64(3)
    free = free_points(setup.geo, np.c_[x, y]).astype(bool)
    goal = (x - setup.fp[1, 0]) ** 2 + (y - setup.fp[1, 1]) ** 2 < setup.fs[1]
    assert np.array_equal(inside, (x > 0) & (x < 2) & (y > 0) & (y < 1))
    for value in (_blocks.FREE, _blocks.BLOCKED, _blocks.MIXED):
        assert (cls == value).sum() > 100
    assert free[cls == _blocks.FREE].all() and not goal[cls == _blocks.FREE].any()
    assert not free[cls == _blocks.BLOCKED].any()


@pytest.mark.parametrize("seed", [4, 5, 6])
@pytest.mark.parametrize("budget", [40_000, 2_000_000])
@pytest.mark.parametrize("collision", ["endpoint", "segment"])
def test_walk_through_the_table_equals_the_direct_tests(seed, budget, collision):
    world = random_world(seed)
    goal = (world.goal[0] + 1e-7, world.goal[1])
    for problem in (
        world.make_problem(collision=collision),
        world.make_problem(goal=goal, goal_radius=1e-9, collision=collision),
    ):
        rng = np.random.default_rng(seed)
        digits = rng.integers(0, 4, 120_002, dtype=np.uint8)
        digits[1:81:2] = 3  # a run of halvings: steps finer than a block
        plan = DynamicStepPlan(ArraySource(digits))
        a, b = (
            run_continuous(problem, plan, min(budget, 60_000), record_trajectory=True, tables=t)
            for t in (True, False)
        )
        assert (a.outcome, a.steps, a.visited, a.final_position) == (
            b.outcome, b.steps, b.visited, b.final_position,
        )  # fmt: skip
        np.testing.assert_array_equal(a.lattice, b.lattice)
        np.testing.assert_array_equal(a.step_sizes, b.step_sizes)


@pytest.mark.parametrize("collision", ["endpoint", "segment"])
def test_trials_through_the_table_equal_the_direct_trials(collision):
    problem = random_world(7).make_problem(collision=collision)
    plan = DynamicStepPlan(ArraySource(np.random.default_rng(5).integers(0, 4, 300_000)))
    kw = dict(offsets=np.arange(0, 150_000, 3_000), spacing=None, max_steps=40_000, threads=2)
    fast = planar.trials_at(problem, plan, **kw)
    slow = planar.trials_at(problem, plan, tables=False, **kw)
    np.testing.assert_array_equal(fast.steps, slow.steps)
    np.testing.assert_array_equal(fast.visited, slow.visited)
    assert (fast.steps > 0).sum() > 5


def test_unrecorded_walk_and_depth_limit_equal_the_direct_tests():
    problem = random_world(8).make_problem()
    rng = np.random.default_rng(2)
    for digits in (rng.integers(0, 4, 200_002, dtype=np.uint8), np.tile([1, 3], 500)):
        plan = DynamicStepPlan(ArraySource(digits))
        a, b = (
            run_continuous(problem, plan, 100_000, count_visited=False, tables=t)
            for t in (True, False)
        )
        assert (a.outcome, a.steps_taken, a.final_position) == (
            b.outcome, b.steps_taken, b.final_position,
        )  # fmt: skip
    assert a.outcome.name == "DEPTH_LIMIT"
