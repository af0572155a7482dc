"""Preparing a discrete problem for the engine (``engine._compile.compile_problem``).

Prints the time and the peak of traced memory (``tracemalloc``) of compiling a large
grid world's transition table into the engine's packed row table, as multiples of
references measured in the same run: the time of one gather of the world's table in
the compiled order (``table[np.ix_(order, lut)]``, the unavoidable copy), and the size
of the compiled table itself.

Run:  python benchmarks/bench_compile.py [--world grid:2000x2000]
"""

from __future__ import annotations

import argparse
import os
import time
import tracemalloc

import numpy as np

from uniplan.engine._compile import compile_problem
from uniplan.loading import load_world
from uniplan.plans.action_map import ActionMap
from uniplan.problem import make_problem


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="grid:2000x2000")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    world = load_world(args.world)
    problem = make_problem(world, world.cell_of(0), world.cell_of(world.n_states - 1))
    amap = ActionMap.identity(world.n_actions)
    table = np.asarray(world.table)
    order = np.arange(world.n_states)
    gather, compile_s = [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        table[np.ix_(order, amap.lut)]
        gather.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        compiled = compile_problem(problem, amap)
        compile_s.append(time.perf_counter() - t0)
    tracemalloc.start()
    compile_problem(problem, amap)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    size = compiled.table.nbytes
    print(f"load average {os.getloadavg()[0]:.2f}; {args.world}: {world.n_states:,} states")
    print(f"compile  {min(compile_s):.3f} s = {min(compile_s) / min(gather):.1f}x one gather "
          f"of the table ({min(gather):.3f} s)")  # fmt: skip
    print(f"peak     {peak / 2**20:.0f} MiB = {peak / size:.1f}x the compiled table "
          f"({size / 2**20:.0f} MiB)")  # fmt: skip


if __name__ == "__main__":
    main()
