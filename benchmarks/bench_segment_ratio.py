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

from bench_fold import CASES, budget_problem, pre_drawn  # the same worlds, digits, goals

from uniplan.continuous import DynamicStepPlan, load_continuous_world, run_continuous

#: The issue's endpoint rates of the dynamic plan on a quiet machine, by dimension.
QUIET_ENDPOINT = {2: 130.0, 3: 140.0}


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
    for spec, label in CASES:
        world = load_continuous_world(spec)
        plan = DynamicStepPlan(pre_drawn(world, args.steps))
        problems = [budget_problem(world, c) for c in ("endpoint", "segment")]
        for problem in problems:
            run_continuous(problem, plan, args.steps, count_visited=False)  # tables, compile
        ratios = []
        for _ in range(args.rounds):
            end, seg = (_rate(problem, plan, args.steps) for problem in problems)
            ratios.append(seg / end)
            print(f"{label:<18} {end:9.1f} {seg:9.1f} {seg / end:6.3f}")
        median, quiet = statistics.median(ratios), QUIET_ENDPOINT[world.d]
        print(f"{label:<18} median ratio {median:.3f}, at {quiet:.0f} M endpoint: "
              f"{median * quiet:.1f} M steps/s")  # fmt: skip
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
