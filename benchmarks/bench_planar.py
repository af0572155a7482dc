"""Continuous engine throughput (steps/s) in the plane, with 20 and 1000 disc obstacles.

References measured in the same run: a pure-Python loop (exact lattice, point test by
``ContinuousWorld.is_free``) and a shapely-based loop (the same walk, collision by
``shapely.contains_xy`` on the prepared union of the obstacles). The goal ball is put
off the lattice with a tiny radius, so every run spends its whole budget.

Run:  python benchmarks/bench_planar.py [--steps 20000000]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from uniplan.continuous import (
    ContinuousProblem,
    DynamicStepPlan,
    FixedStepPlan,
    ScaleFreePlan,
    lattice_depth,
    load_continuous_world,
    run_continuous,
)

WORLDS = {
    "20 discs": "discs:n=20:r=0.03..0.08:seed=1",
    "1000 discs": "discs:n=1000:r=0.005..0.012:seed=1",
}
DIRS = ((-1, 0), (1, 0), (0, 1), (0, -1))


class MemorySource:
    """Pre-drawn digits, so that digit generation is not part of the engine's time."""

    name = "memory"

    def __init__(self, n: int, seed: int = 1) -> None:
        self.values = np.random.default_rng(seed).integers(0, 4, size=n, dtype=np.uint8)

    def digits(self, offset: int, count: int, base: int = 4) -> np.ndarray:
        return self.values[offset : offset + count]


def python_walk(problem, digits, s, free) -> int:
    """A fixed-step walk in pure Python on the exact lattice; returns final i + j."""
    (x_i, y_i) = problem.start
    i = j = 0
    for a in digits.tolist():
        ni, nj = i + DIRS[a][0], j + DIRS[a][1]
        if free(x_i + ni * s, y_i + nj * s):
            i, j = ni, nj
    return i + j


def rate(fn, steps: int, repeat: int = 3) -> float:
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return steps / best


def references(problem, steps: int) -> dict:
    import shapely
    from shapely.geometry import Point, box
    from shapely.ops import unary_union

    world = problem.world
    digits = np.random.default_rng(2).integers(0, 4, size=steps, dtype=np.uint8)
    s = world.width / 64
    out = {
        "python": rate(
            lambda: python_walk(problem, digits, s, lambda x, y: world.is_free((x, y))), steps, 1
        )
    }
    blocked = unary_union([Point(cx, cy).buffer(r, 64) for cx, cy, r in world.discs])
    inner = box(*world.bounds)
    shapely.prepare(blocked)
    shapely.prepare(inner)

    def shapely_free(x, y):
        return shapely.contains_xy(inner, x, y) and not shapely.intersects_xy(blocked, x, y)

    out["shapely"] = rate(lambda: python_walk(problem, digits, s, shapely_free), steps, 1)
    return out


def engine_rates(problem, steps: int, source) -> dict:
    plans = {
        "fixed": FixedStepPlan(source),
        "scale-free": ScaleFreePlan(source),
        "dynamic": DynamicStepPlan(source),
    }
    out = {}
    for name, plan in plans.items():
        n = steps if name != "dynamic" else steps // 10
        run_continuous(problem, plan, 1000)  # compile / warm the cache
        for visited in (False, True):
            key = f"{name}{' +visited' if visited else ''}"
            out[key] = rate(
                lambda p=plan, n=n, v=visited: run_continuous(problem, p, n, count_visited=v), n
            )
        out[f"{name} no tables"] = rate(
            lambda p=plan: run_continuous(
                problem, p, steps // 10, count_visited=False, tables=False
            ),
            steps // 10,
        )
    seg = ContinuousProblem(
        problem.world, problem.start, problem.goal, problem.goal_radius, collision="segment"
    )
    run_continuous(seg, plans["scale-free"], 1000)
    out["scale-free segment"] = rate(
        lambda: run_continuous(seg, plans["scale-free"], steps, count_visited=False), steps
    )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000_000)
    parser.add_argument("--ref-steps", type=int, default=200_000)
    args = parser.parse_args()
    source = MemorySource(2 * args.steps + 16)
    for label, spec in WORLDS.items():
        world = load_continuous_world(spec)
        problem = ContinuousProblem(world, goal=(0.9 + 1e-7, 0.1 + 3e-7), goal_radius=1e-12)
        depth = lattice_depth(world, world.width / 2)
        refs = references(problem, args.ref_steps)
        eng = engine_rates(problem, args.steps, source)
        print(f"\n{label} ({spec}), lattice depth M = {depth}")
        for key, value in refs.items():
            print(f"  reference {key:<22} {value / 1e6:9.3f} M steps/s")
        for key, value in eng.items():
            print(
                f"  engine {key:<25} {value / 1e6:9.1f} M steps/s   "
                f"x{value / refs['python']:,.0f} python, x{value / refs['shapely']:,.0f} shapely"
            )


if __name__ == "__main__":
    main()
