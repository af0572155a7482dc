"""The dynamic plan under segment collision against the same plan under endpoint collision,
measured alternately in one process (issue 21, item 3).

This machine's absolute rates drift by up to 2x within minutes (a shared host), so the
segment model's rate is read against the endpoint model's, measured on the same world in
the same round: per round, the best of 3 CPU times of each (digits pre-drawn, visits not
counted, the goal off the lattice so every run spends its budget). The last column
scales the median ratio by the issue's endpoint rates on a quiet machine (130 M steps/s
in 2-D, 140 M in 3-D, ``bench_planar.py`` and ``bench_spatial.py``), the item's target
being 50.

Run:  python benchmarks/bench_segment_ratio.py [--steps 2000000] [--rounds 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from uniplan.continuous import DynamicStepPlan, load_continuous_world, run_continuous

CASES = (
    ("balls:d=2:n=20:r=0.03..0.08:seed=1", "2-D, 20 discs", 130.0),
    ("balls:d=2:n=1000:r=0.005..0.012:seed=1", "2-D, 1000 discs", 130.0),
    ("balls:d=3:n=100:r=0.03..0.06:seed=1", "3-D, 100 balls", 140.0),
)


class Memory:
    """Pre-drawn digits, so that digit generation is not timed."""

    name = "memory"

    def __init__(self, values) -> None:
        self.values = values

    def digits(self, offset: int, count: int, base: int = 4):
        return self.values[offset : offset + count]


def _rate(problem, plan, steps: int) -> float:
    best = float("inf")
    for _ in range(3):
        t = time.process_time()
        run_continuous(problem, plan, steps, count_visited=False)
        best = min(best, time.process_time() - t)
    return steps / best / 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2_000_000)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()}")
    print(f"{'case':<18} {'endpoint':>9} {'segment':>9} {'ratio':>6}  (M steps per CPU second)")
    for spec, label, quiet in CASES:
        world = load_continuous_world(spec)
        rng = np.random.default_rng(1)
        plan = DynamicStepPlan(Memory(rng.integers(0, 2 * world.d, 2 * args.steps + 16, np.uint8)))
        goal = tuple(g + 1e-7 * (k + 1) for k, g in enumerate(world.goal))
        problems = [world.make_problem(goal=goal, goal_radius=1e-12, collision=c)
                    for c in ("endpoint", "segment")]  # fmt: skip
        for problem in problems:
            run_continuous(problem, plan, args.steps, count_visited=False)  # tables, compile
        ratios = []
        for _ in range(args.rounds):
            end, seg = (_rate(problem, plan, args.steps) for problem in problems)
            ratios.append(seg / end)
            print(f"{label:<18} {end:9.1f} {seg:9.1f} {seg / end:6.3f}")
        median = statistics.median(ratios)
        print(f"{label:<18} median ratio {median:.3f}, at {quiet:.0f} M endpoint: "
              f"{median * quiet:.1f} M steps/s")  # fmt: skip
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
