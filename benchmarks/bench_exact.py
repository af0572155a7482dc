"""Speed of the exact hitting-time solvers (uniplan.analysis.hitting), ratios in one run.

    python benchmarks/bench_exact.py [--side 1000] [--no-direct]

For the open n x n box (n = ``--side``, n^2 states; start (0,0), goal (n-1,n-1)) and
uniform digits: wall time of ``hitting_times`` (E and std, two solves) with the AMG
solver (pyamg smoothed aggregation + CG) and with scipy's SuperLU (``direct``), the
relative difference of the expectations and each method's residual. Then the same on
world (a) of the issue (``random:100x100:density=0.28:seed=226``), whose E is 361,680.
Print the load (``uptime``) beside the figures: the machine is shared.
"""

from __future__ import annotations

import argparse
import os
import time

from uniplan.analysis.hitting import hitting_times
from uniplan.loading import load_world
from uniplan.problem import Problem


def _timed(problem, method):
    began = time.perf_counter()
    ht = hitting_times(problem, method=method)
    return time.perf_counter() - began, ht


def bench(spec: str, start, goal, methods) -> None:
    began = time.perf_counter()
    problem = Problem(load_world(spec), start, goal)
    print(
        f"{spec}: {problem.world.n_states:,} states (world built in "
        f"{time.perf_counter() - began:.1f} s)"
    )
    results = {}
    for method in methods:
        seconds, ht = _timed(problem, method)
        results[method] = (seconds, ht)
        print(
            f"  {method:>9}: {seconds:7.2f} s  E = {ht.expected_steps:,.3f}  std = "
            f"{ht.std_steps:,.1f}  residual {ht.residual:.1e}"
        )
    if "direct" in results and len(results) > 1:
        t_d, d = results["direct"]
        for method, (seconds, ht) in results.items():
            if method != "direct":
                rel = abs(ht.expected_steps - d.expected_steps) / d.expected_steps
                print(
                    f"  {method} / direct: time ratio {seconds / t_d:.2f}, relative "
                    f"difference of E {rel:.1e}"
                )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--side", type=int, default=1000)
    parser.add_argument("--no-direct", action="store_true", help="Skip SuperLU on the box.")
    args = parser.parse_args()
    print(f"load: {os.getloadavg()[0]:.1f} (1-min average, {os.cpu_count()} cores)")
    n = args.side
    methods = ["amg"] if args.no_direct else ["amg", "direct"]
    bench(f"grid:{n}x{n}", (0, 0), (n - 1, n - 1), methods)
    bench("random:100x100:density=0.28:seed=226", (0, 0), (99, 99), ["direct", "amg"])


if __name__ == "__main__":
    main()
