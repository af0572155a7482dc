"""Continuous engine throughput in d dimensions (steps/s), beside a pure-Python loop.

Worlds: 3-D ball fields of 100 and 1000 balls (``balls:d=3:...``) and the 2-D 20-disc
world of ``bench_planar.py``. Plans: scale-free (w = 1), dynamic, fixed (s0/32); the goal
ball is put off the lattice with a tiny radius so every run spends its whole budget;
pre-drawn digits, so digit generation is not timed; best of 3; one thread. The reference
is a fixed-step walk in pure Python on the exact lattice testing ``ContinuousWorld.is_free``.
Every rate is printed twice: by the wall clock and by this process's CPU time (on a
shared machine the CPU time is the steadier figure; both drift with load). The last
lines give dynamic / scale-free in each world (the issue's goal: >= 0.5). The dynamic
plan's block table is classified on the warm-up run and reused by the timed runs (as
trials and studies reuse it); its classification time is printed apart.

Run:  python benchmarks/bench_spatial.py [--steps 20000000]
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from uniplan.continuous import DynamicStepPlan, FixedStepPlan, ScaleFreePlan
from uniplan.continuous import run as engine
from uniplan.continuous.io import load_continuous_world

WORLDS = {
    "3-D, 100 balls": "balls:d=3:n=100:r=0.03..0.06:seed=1",
    "3-D, 1000 balls": "balls:d=3:n=1000:r=0.01..0.03:seed=1",
    "2-D, 20 discs": "balls:d=2:n=20:r=0.03..0.08:seed=1",
}


class MemorySource:
    """Pre-drawn digits in base 2d."""

    name = "memory"

    def __init__(self, n: int, base: int, seed: int = 1) -> None:
        self.values = np.random.default_rng(seed).integers(0, base, size=n, dtype=np.uint8)
        self.base = base

    def digits(self, offset: int, count: int, base: int = 4) -> np.ndarray:
        assert base == self.base
        return self.values[offset : offset + count]


def python_walk(world, start, digits, s) -> int:
    """A fixed-step walk in pure Python on the exact lattice; returns the final sum of p."""
    d = world.d
    p = [0] * d
    for a in digits.tolist():
        axis = a // 2
        sign = -1 if a == 0 else (1 if a == 1 or a % 2 == 0 else -1)
        q = list(p)
        q[axis] += sign
        if world.is_free(tuple(x + v * s for x, v in zip(start, q, strict=True))):
            p = q
    return sum(p)


def rate(fn, steps: int, repeat: int = 3) -> tuple[float, float]:
    """(steps per wall second, steps per CPU second), best of ``repeat``."""
    wall = cpu = math.inf
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        wall = min(wall, time.perf_counter() - t)
        cpu = min(cpu, time.process_time() - c)
    return steps / wall, steps / cpu


def table_time(problem, plan, steps: int) -> tuple[float, float]:
    """Seconds to classify the dynamic plan's block table afresh (paid once per problem
    and step size, then shared by its runs and trials), and its blocks: the setup of a
    run on a fresh copy of the problem, whose geometry is compiled beforehand."""
    fresh = problem.world.make_problem(problem.start, problem.goal, goal_radius=problem.goal_radius)
    fresh.compiled  # noqa: B018 (compile the world outside the timing)
    t = time.perf_counter()
    setup = engine._Setup(fresh, plan, steps, False, False, True)
    return time.perf_counter() - t, float(np.prod(setup.blocks[3][3]))


def rates(problem, steps: int, source) -> dict:
    plans = {
        "fixed": FixedStepPlan(source),
        "scale-free": ScaleFreePlan(source),
        "dynamic": DynamicStepPlan(source),
    }
    out = {}
    for name, plan in plans.items():
        n = steps if name != "dynamic" else steps // 4
        engine.run_continuous(problem, plan, 1000)  # compile / warm
        out[name] = rate(
            lambda p=plan, n=n: engine.run_continuous(problem, p, n, count_visited=False), n
        )
    out["dynamic: block table"] = table_time(problem, plans["dynamic"], steps // 4)
    seg = problem.world.make_problem(
        problem.start, problem.goal, goal_radius=problem.goal_radius, collision="segment"
    )
    for name in ("scale-free", "dynamic"):
        n = steps if name != "dynamic" else steps // 4
        engine.run_continuous(seg, plans[name], 1000)
        out[f"{name} segment"] = rate(
            lambda p=plans[name], n=n: engine.run_continuous(seg, p, n, count_visited=False), n
        )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000_000)
    parser.add_argument("--ref-steps", type=int, default=100_000)
    args = parser.parse_args()
    ratios = {}
    print(f"load average at start: {os.getloadavg()}")
    for label, spec in WORLDS.items():
        world = load_continuous_world(spec)
        d = world.d
        goal = tuple(g + 1e-7 * (k + 1) for k, g in enumerate(world.goal))
        problem = world.make_problem(goal=goal, goal_radius=1e-12)
        source = MemorySource(2 * args.steps + 16, 2 * d)
        digits = np.random.default_rng(2).integers(0, 2 * d, size=args.ref_steps, dtype=np.uint8)

        def ref_walk(world=world, start=problem.start, digits=digits):
            return python_walk(world, start, digits, world.width / 64)

        ref = rate(ref_walk, args.ref_steps, 1)
        eng = rates(problem, args.steps, source)
        print(f"\n{label} ({spec}), M steps/s: wall clock | CPU time")
        print(f"  reference pure Python          {ref[0] / 1e6:9.4f} | {ref[1] / 1e6:9.4f}")
        seconds, blocks = eng.pop("dynamic: block table")
        for key, (wall, cpu) in eng.items():
            print(
                f"  engine {key:<22} {wall / 1e6:9.1f} | {cpu / 1e6:9.1f}"
                f"   x{wall / ref[0]:,.0f} | x{cpu / ref[1]:,.0f} python"
            )
        print(f"  dynamic plan's block table: {blocks:,.0f} blocks in {seconds * 1e3:.1f} ms "
              "(once per problem and step size; not in the rates above)")  # fmt: skip
        ratios[label] = [eng["dynamic"][k] / eng["scale-free"][k] for k in (0, 1)]
    print("\ndynamic / scale-free (goal >= 0.5): wall | CPU")
    for label, (wall, cpu) in ratios.items():
        print(f"  {label:<20} {wall:.2f} | {cpu:.2f}")
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
