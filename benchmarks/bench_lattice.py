"""Lattice compilation and engine throughput, against the 2-D grid engine in the same run.

    python benchmarks/bench_lattice.py [--size 512] [--headings 16]
        [--max-steps 4000000] [--trials 4] [--quick]

On ``random:SxS:density=0.2:seed=1`` (largest free region kept) this prints

1. compile time and memory of the lattice (``LatticeWorld``) for unicycle sets with
   reverse and turning in place having 8 and 16 primitives per heading (straights of
   1..L lattice steps, two arcs, one reverse, two spot turns), each measured in a fresh
   child process: seconds, peak resident memory of the process (``VmHWM``) and its
   growth over the process before compiling (map loaded, modules imported);
2. engine throughput, steps/s of ``uniplan.engine.trials`` (independent walkers,
   ``coalesce="off"``, digits of pi in base k = n_actions) on the lattice and on the
   2-D grid of the same map (base 4), and their ratio. The goal is the far corner cell
   (one pose, heading 0, on the lattice) so that most trials run to the budget; the
   figure is end to end (digit reading and the per-study table preparation included).

The load average is printed at the start and the end (the machine is shared).
The acceptance target of issue 13 is <= 30 s and <= 1 GiB for the compile.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

SETS = {8: (1, 2, 3), 16: tuple(range(1, 12))}  # primitives per heading -> straight lengths


def _status_kib(key: str) -> int:
    with open("/proc/self/status", encoding="ascii") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return 0


def _child(size: int, headings: int, per_heading: int) -> None:
    from uniplan.loading import load_world
    from uniplan.worlds.lattice import LatticeWorld
    from uniplan.worlds.primitives import unicycle

    grid = load_world(f"random:{size}x{size}:density=0.2:seed=1")
    prims = unicycle(headings, lengths=SETS[per_heading])
    before = _status_kib("VmRSS")
    t0 = time.perf_counter()
    world = LatticeWorld(grid, prims)
    seconds = time.perf_counter() - t0
    peak = _status_kib("VmHWM")
    print(json.dumps({
        "per_heading": prims.n_actions, "n_states": world.n_states, "seconds": seconds,
        "peak_mib": peak / 1024, "growth_mib": (peak - before) / 1024,
        "table_mib": world.table.nbytes / 2**20,
    }))  # fmt: skip


def _compile_figures(size: int, headings: int) -> list[dict]:
    out = []
    for per_heading in SETS:
        cmd = [sys.executable, __file__, "--child", str(per_heading), "--size", str(size),
               "--headings", str(headings)]  # fmt: skip
        res = subprocess.run(cmd, capture_output=True, text=True, check=True)
        out.append(json.loads(res.stdout.strip().splitlines()[-1]))
    return out


def _throughput(problem, n_trials: int, max_steps: int) -> dict:
    """End-to-end steps/s of a study, and steps/s with the fixed per-study cost removed
    (a 1-step study's time: table preparation, goal detector, threads)."""
    from uniplan.engine import trials

    trials(problem, "pi", n=2, spacing=1000, max_steps=1000, coalesce="off")  # JIT warm-up
    t0 = time.perf_counter()
    trials(problem, "pi", n=n_trials, spacing=max_steps, max_steps=1, coalesce="off")
    fixed = time.perf_counter() - t0
    t0 = time.perf_counter()
    study = trials(problem, "pi", n=n_trials, spacing=max_steps, max_steps=max_steps,
                   coalesce="off")  # fmt: skip
    seconds = time.perf_counter() - t0
    steps = float(study.executed_steps)
    if seconds - fixed < 0.2 * seconds:  # the walk is lost in the noise of the fixed cost
        fixed = float("nan")
    return {"steps": steps, "seconds": seconds, "fixed": fixed,
            "rate": steps / seconds, "walk_rate": steps / max(seconds - fixed, 1e-9)}  # fmt: skip


def _engine_figures(size: int, headings: int, n_trials: int, max_steps: int) -> list[dict]:
    import numpy as np

    from uniplan.loading import load_world
    from uniplan.problem import Problem
    from uniplan.worlds.lattice import LatticeWorld
    from uniplan.worlds.primitives import unicycle

    grid = load_world(f"random:{size}x{size}:density=0.2:seed=1")
    cells = grid.cells()
    start = tuple(cells[0])
    goal = tuple(cells[np.argmax(cells[:, 0] + cells[:, 1])])
    ref = _throughput(Problem(grid, start, goal), n_trials, max_steps)
    rows = [{"world": "2-D grid (base 4)", **ref}]
    for per_heading in SETS:
        world = LatticeWorld(grid, unicycle(headings, lengths=SETS[per_heading]))
        got = _throughput(Problem(world, (*start, 0), (*goal, 0)), n_trials, max_steps)
        rows.append({"world": f"lattice, {per_heading} primitives/heading (base {per_heading})",
                     **got})  # fmt: skip
    for row in rows:
        row["ratio"], row["walk_ratio"] = (
            row["rate"] / ref["rate"],
            row["walk_rate"] / ref["walk_rate"],
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--headings", type=int, default=16)
    parser.add_argument("--trials", type=int, default=4)
    parser.add_argument("--max-steps", type=int, default=4_000_000)
    parser.add_argument("--quick", action="store_true", help="128x128, 32 x 500k steps")
    parser.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        _child(args.size, args.headings, args.child)
        return
    if args.quick:
        args.size, args.max_steps, args.trials = 128, 500_000, 32
    print(f"load average at start: {os.getloadavg()}")
    print(f"map random:{args.size}x{args.size}:density=0.2:seed=1, {args.headings} headings")
    for row in _compile_figures(args.size, args.headings):
        print(f"compile {row['per_heading']:>2} primitives/heading: {row['n_states']:,} states, "
              f"{row['seconds']:.2f} s, peak RSS {row['peak_mib']:.0f} MiB "
              f"(+{row['growth_mib']:.0f} MiB while compiling; "
              f"table {row['table_mib']:.0f} MiB)")  # fmt: skip
    for row in _engine_figures(args.size, args.headings, args.trials, args.max_steps):
        print(f"engine {row['world']}: {row['steps']:,.0f} steps in {row['seconds']:.2f} s = "
              f"{row['rate'] / 1e6:.1f} M steps/s end to end (x{row['ratio']:.2f} of the grid); "
              f"fixed per-study cost {row['fixed']:.2f} s, walk alone "
              f"{row['walk_rate'] / 1e6:.1f} M steps/s (x{row['walk_ratio']:.2f})")  # fmt: skip
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
