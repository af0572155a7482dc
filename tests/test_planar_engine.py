"""Planar engine vs the pure-Python reference, collision models, outcomes, determinism."""

from __future__ import annotations

import numpy as np
import pytest

from naive_planar import naive_run
from uniplan.continuous import (
    ContinuousProblem,
    ContinuousWorld,
    DynamicStepPlan,
    FixedStepPlan,
    ScaleFreePlan,
    lattice_depth,
    random_balls,
    run_continuous,
)
from uniplan.engine import Outcome, trials
from uniplan.errors import InputError


class ArraySource:
    """Hand-made digits (random access like a DigitSource)."""

    def __init__(self, digits, name="hand"):
        self.values = np.asarray(digits, dtype=np.uint8)
        self.name = name

    def digits(self, offset, count, base=4):
        assert base == 4
        out = self.values[offset : offset + count]
        assert out.size == count, "test digits exhausted"
        return out


def random_source(n, seed):
    return ArraySource(np.random.default_rng(seed).integers(0, 4, size=n))


def mixed_world(seed):
    """Discs, a rectangle and a triangle in a 2 x 1 box (non-square on purpose)."""
    base = random_balls(2, 6, (0.05, 0.15), seed=seed, bounds=(0, 0, 2, 1))
    return ContinuousWorld(
        base.bounds,
        balls=base.discs,
        boxes=((0.9, 0.35, 1.0, 0.7),),
        polygons=(((1.3, 0.3), (1.6, 0.35), (1.45, 0.6)),),
        start=base.start,
        goal=base.goal,
        goal_radius=base.goal_radius,
    )


def make_plan(kind, source):
    if kind == "scale-free":
        return ScaleFreePlan(source, w=1.0)
    if kind == "dynamic":
        return DynamicStepPlan(source)
    return FixedStepPlan(source, s=0.125)


@pytest.mark.parametrize("collision", ["endpoint", "segment"])
@pytest.mark.parametrize("kind", ["scale-free", "dynamic", "fixed"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_kernel_matches_naive(kind, collision, seed):
    world = mixed_world(seed)
    problem = ContinuousProblem(world, collision=collision)
    source = random_source(6000, seed)
    plan = make_plan(kind, source)
    max_steps = 1500
    s0 = plan.unit_step(world)
    depth = lattice_depth(world, s0)
    traj, reached, visited = naive_run(problem, kind, source.values, s0, depth, max_steps)
    for tables in (True, False):
        result = run_continuous(problem, plan, max_steps, record_trajectory=True, tables=tables)
        assert result.reached == reached
        assert result.visited == visited
        assert result.steps_taken == len(traj)
        expected = np.array([(0, 0)] + [(i, j) for i, j, _ in traj], dtype=np.int64)
        np.testing.assert_array_equal(result.lattice, expected)
        sizes = np.array([np.ldexp(s0, -e) for _, _, e in traj])
        np.testing.assert_array_equal(result.step_sizes, sizes)


def test_positions_are_exact_lattice_points():
    world = random_balls(2, 20, (0.03, 0.08), seed=1)
    problem = ContinuousProblem(world)
    plan = ScaleFreePlan(random_source(20000, 5))
    result = run_continuous(problem, plan, 20000, record_trajectory=True)
    h = np.ldexp(plan.unit_step(world), -result.depth)
    expected = np.asarray(problem.start) + result.lattice * h
    np.testing.assert_array_equal(result.positions, expected)
    # every move is s0 * 2^-e along one axis, exactly, in lattice units
    moves = np.abs(np.diff(result.lattice, axis=0)).sum(axis=1)
    units = np.ldexp(1.0, result.depth) * result.step_sizes / plan.unit_step(world)
    assert np.all((moves == 0) | (moves == units))


def thin_wall_world():
    # a wall of width 0.01 at x = 0.5; the start 0.25 left of it, step 0.5 jumps it
    return ContinuousWorld(
        (0, 0, 1, 1),
        boxes=((0.495, 0.0, 0.505, 1.0),),
        start=(0.25, 0.5),
        goal=(0.75, 0.5),
        goal_radius=0.05,
    )


def test_endpoint_jumps_thin_wall_segment_does_not():
    world = thin_wall_world()
    source = ArraySource([1] * 50)  # always "right"
    plan = FixedStepPlan(source, s=0.5)
    jump = run_continuous(ContinuousProblem(world, collision="endpoint"), plan, 10)
    assert jump.reached and jump.steps == 1
    blocked = run_continuous(ContinuousProblem(world, collision="segment"), plan, 10)
    assert not blocked.reached
    assert blocked.outcome is Outcome.BUDGET_EXHAUSTED
    assert blocked.visited == 1 and blocked.final_position == (0.25, 0.5)


def test_blocked_moves_count_and_border_stays():
    world = ContinuousWorld((0, 0, 1, 1), start=(0.25, 0.25), goal=(0.75, 0.75), goal_radius=0.1)
    # left (blocked by the border), right, up: 3 steps, 3 positions
    plan = FixedStepPlan(ArraySource([0, 1, 2, 0, 0]), s=0.5)
    result = run_continuous(ContinuousProblem(world), plan, 5, record_trajectory=True)
    assert result.reached and result.steps == 3 and result.visited == 3
    np.testing.assert_array_equal(result.positions[-1], [0.75, 0.75])


def test_start_in_goal_is_zero_steps():
    world = ContinuousWorld((0, 0, 1, 1), start=(0.5, 0.5), goal=(0.52, 0.5), goal_radius=0.05)
    result = run_continuous(ContinuousProblem(world), ScaleFreePlan(ArraySource([])), 10)
    assert result.reached and result.steps == 0 and result.visited == 1


def test_dynamic_plan_reads_two_digits_per_step():
    world = ContinuousWorld((0, 0, 4, 4), start=(1, 1), goal=(3.9, 3.9), goal_radius=0.01)
    # s0 = 2: right (2 -> x=3), then halve (3); up 1 (y=2); digit 0 doubles back to 2
    source = ArraySource([1, 3, 2, 0, 0, 1, 0, 0])
    result = run_continuous(
        ContinuousProblem(world), DynamicStepPlan(source), 3, record_trajectory=True
    )
    np.testing.assert_array_equal(result.step_sizes, [2.0, 1.0, 2.0])
    np.testing.assert_array_equal(result.positions, [[1, 1], [3, 1], [3, 2], [1, 2]])


def test_depth_limit_outcome():
    world = ContinuousWorld((0, 0, 1, 1), start=(0.5, 0.5), goal=(0.9, 0.9), goal_radius=0.01)
    plan = DynamicStepPlan(ArraySource([0, 3] * 200))  # keeps halving the step
    result = run_continuous(ContinuousProblem(world), plan, 200)
    assert result.outcome is Outcome.DEPTH_LIMIT
    assert result.steps_taken == result.depth + 1


def test_trials_deterministic_and_offsets():
    world = random_balls(2, 20, (0.03, 0.08), seed=1)
    problem = ContinuousProblem(world)
    source = random_source(400_000, 9)
    for plan in (ScaleFreePlan(source), DynamicStepPlan(source)):
        one = trials(problem, plan, n=12, spacing=1000, max_steps=20000, threads=1)
        two = trials(problem, plan, n=12, spacing=1000, max_steps=20000, threads=2)
        np.testing.assert_array_equal(one.offsets, np.arange(12) * 1000)
        np.testing.assert_array_equal(one.steps, two.steps)
        np.testing.assert_array_equal(one.visited, two.visited)
        single = run_continuous(problem, plan.with_offset(3000), 20000)
        assert single.steps == (one.steps[3] if one.reached[3] else None)
        out = one.to_json()
        assert set(out["trials"][0]) == {"offset", "steps", "reached", "visited"}
        assert out["plan"] == plan.kind


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"start": (0.5, 1.5)}, "start"),
        ({"start": (1.0, 0.5)}, "start"),
        ({"goal_radius": -1}, "goal_radius"),
        ({"collision": "ray"}, "collision"),
    ],
)
def test_problem_errors(kwargs, match):
    world = ContinuousWorld((0, 0, 1, 1), balls=((0.5, 0.5, 0.1),))
    with pytest.raises(InputError, match=match):
        ContinuousProblem(world, **kwargs)


def test_start_inside_obstacle():
    world = ContinuousWorld((0, 0, 1, 1), balls=((0.5, 0.5, 0.1),))
    with pytest.raises(InputError, match=r"discs\[0\]"):
        ContinuousProblem(world, start=(0.5, 0.52))


@pytest.mark.parametrize("bad", [{"w": 0}, {"w": -2}, {"s0": 0}, {"s0": -1.0}, {"offset": -1}])
def test_plan_errors(bad):
    with pytest.raises(InputError):
        ScaleFreePlan(ArraySource([]), **bad)


def test_budget_error():
    world = ContinuousWorld((0, 0, 1, 1))
    with pytest.raises(InputError, match="max_steps"):
        run_continuous(ContinuousProblem(world), FixedStepPlan(ArraySource([])), 0)


def test_trials_interrupted_keeps_finished_prefix():
    from uniplan.engine import TrialsInterrupted

    world = random_balls(2, 20, (0.03, 0.08), seed=1)
    source = random_source(200_000, 3)
    calls = []

    def progress(done, total):
        calls.append(done)
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(TrialsInterrupted) as info:
        trials(
            ContinuousProblem(world),
            DynamicStepPlan(source),
            n=10,
            spacing=1000,
            max_steps=5000,
            threads=1,
            progress=progress,
        )
    partial = info.value.partial
    assert not partial.complete and len(partial) == 3
    np.testing.assert_array_equal(partial.offsets, [0, 1000, 2000])


def test_s0_too_small_for_lattice():
    world = ContinuousWorld((0, 0, 1, 1))
    with pytest.raises(InputError, match="s0"):
        run_continuous(ContinuousProblem(world), ScaleFreePlan(ArraySource([0] * 10), s0=1e-17), 5)


@pytest.mark.parametrize("scale", [1, 1 << 40], ids=["small", "needs-shift"])
def test_distinct_points_count_matches_a_set(scale, monkeypatch):
    from uniplan.continuous import distinct as _distinct

    monkeypatch.setattr(_distinct, "_MIN_BATCH", 64)  # many flushes
    rng = np.random.default_rng(3)
    acc = _distinct.DistinctPoints()
    expected = {(0, 0)}
    for _ in range(20):
        pts = rng.integers(-40, 40, size=(50, 2)) * scale
        acc.add(pts)
        expected.update(map(tuple, pts.tolist()))
    assert acc.count == len(expected)


def test_distinct_points_unpackable_coordinates_use_the_exact_fallback():
    from uniplan.continuous.distinct import DistinctPoints

    acc = DistinctPoints()
    big = 1 << 49
    pts = np.array([[1, 0], [big + 1, big + 3], [1, 0], [1 - big, 5 - big]], dtype=np.int64)
    acc.add(pts)  # 51 + 51 bits of range: no single int64 key
    assert acc.count == 4  # (0, 0) and three distinct points


@pytest.mark.parametrize("d", [3, 5])
def test_distinct_points_in_d_dimensions_match_a_set(d, monkeypatch):
    from uniplan.continuous import distinct

    monkeypatch.setattr(distinct, "_MIN_BATCH", 64)
    rng = np.random.default_rng(d)
    acc = distinct.DistinctPoints((0,) * d)
    expected = {(0,) * d}
    for scale in (1, 1 << 30, 1 << 45):  # packed, shifted, and past 63 bits in 5-D
        for _ in range(10):
            pts = rng.integers(-6, 6, size=(40, d)) * scale
            pts = np.repeat(pts, rng.integers(1, 3, 40), axis=0)  # blocked moves repeat
            acc.add(np.c_[pts, rng.integers(0, 9, pts.shape[0])])  # + a depth column
            expected.update(map(tuple, pts.tolist()))
        assert acc.count == len(expected)


def test_distinct_points_repack_when_the_bounds_and_the_power_of_two_change(monkeypatch):
    """Coarse points first, then finer ones further out: the keys are packed anew
    (smaller shift, lower lo, wider fields) and keep their order for the merge."""
    from uniplan.continuous import distinct

    monkeypatch.setattr(distinct, "_MIN_BATCH", 16)
    rng = np.random.default_rng(7)
    acc = distinct.DistinctPoints((0, 0, 0))
    expected = {(0, 0, 0)}
    for scale, reach in ((1 << 20, 4), (1 << 12, 40), (1 << 3, 900), (1, 5000)):
        for _ in range(6):
            pts = rng.integers(-reach, reach, size=(30, 3)) * scale
            acc.add(pts[:, [0, 1, 2, 0]][:, :3])  # a strided view, as the walks pass
            expected.update(map(tuple, pts.tolist()))
            assert acc.count == len(expected)


def test_distinct_kernels_match_plain_python():
    from uniplan.continuous import _distinct_kernels as k

    rng = np.random.default_rng(11)
    rows = np.repeat(rng.integers(-3, 3, size=(60, 3)), rng.integers(1, 4, 60), axis=0)
    wide = np.c_[rows, rng.integers(0, 9, rows.shape[0])]
    first, lo, hi = np.array([1, 0, -1]), np.zeros(3, np.int64), np.zeros(3, np.int64)
    out, bits = k.drop_repeats(wide, 3, first, lo, hi)
    kept = [r for t, r in enumerate(rows.tolist()) if t == 0 or r != rows[t - 1].tolist()]
    assert out.T.tolist() == kept
    np.testing.assert_array_equal(lo, np.minimum(rows.min(0), 0))
    np.testing.assert_array_equal(hi, np.maximum(rows.max(0), 0))
    assert int(bits) == int(np.bitwise_or.reduce((rows - first).ravel()))
    a = np.unique(rng.integers(0, 50, 30))
    b = np.sort(rng.integers(0, 50, 40))
    assert k.merge_distinct(a, b).tolist() == sorted(set(a.tolist()) | set(b.tolist()))
    assert k.merge_distinct(a[:0], b[:0]).tolist() == []


def test_visited_set_spreads_multiples_of_large_powers_of_two():
    """Coarse lattice points (multiples of 2^40) must not pile into a few slots."""
    from uniplan.continuous import _kernels

    keys, count = np.full((1024, 2), _kernels._EMPTY, dtype=np.int64), 0
    points = [(a << 40, b << 40) for a in range(-32, 32) for b in range(-32, 32)]
    for p in points:
        if 2 * (count + 1) > keys.shape[0]:
            keys = _kernels.grow(keys)
        count = _kernels._insert(keys, count, np.array(p, dtype=np.int64))
    assert count == len(points)
    mask = keys.shape[0] - 1
    empty = np.full_like(keys, _kernels._EMPTY)
    rows = [np.array(p, dtype=np.int64) for p in points]
    home = [_kernels._slot(empty, p) for p in rows]
    where = [_kernels._slot(keys, p) for p in rows]
    probes = [(w - h) & mask for w, h in zip(where, home, strict=True)]
    assert np.mean(probes) < 4
