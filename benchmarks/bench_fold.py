"""Old against new in one run: CPU-time rates of the continuous engine before and after a change.

Each side runs in its own process (``PYTHONPATH=<tree>/src``), the two alternating
``--rounds`` times, and the best CPU time per case is kept (on a shared machine the CPU
time is the steadier figure). Cases: the worlds of ``bench_planar.py`` and
``bench_spatial.py`` (2-D 20 and 1000 discs, 3-D 100 balls), plans fixed (s0/32),
scale-free (w = 1) and dynamic, both collision models, the goal put off the lattice with
a tiny radius so every run spends its whole budget, pre-drawn digits. A tree whose
package is ``uniplan.planar``/``uniplan.spatial`` (before the fold) is run through those
modules, one with ``uniplan.continuous`` through it.

With ``--visits`` the runs count distinct visited points, as ``uniplan run`` does by
default (the dynamic plan then records its positions and sorts them).

Run:  python benchmarks/bench_fold.py OLD_TREE NEW_TREE [--steps 5000000] [--rounds 2]
      [--plan dynamic] [--visits]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

CASES = (
    ("discs:n=20:r=0.03..0.08:seed=1", "2-D, 20 discs"),
    ("discs:n=1000:r=0.005..0.012:seed=1", "2-D, 1000 discs"),
    ("balls:d=3:n=100:r=0.03..0.06:seed=1", "3-D, 100 balls"),
)


def _engine():
    try:
        from uniplan.continuous import DynamicStepPlan, FixedStepPlan, ScaleFreePlan
        from uniplan.continuous import load_continuous_world as load
        from uniplan.continuous import run_continuous as run
    except ImportError:  # a tree from before the fold
        from uniplan.planar import DynamicStepPlan, FixedStepPlan, ScaleFreePlan
        from uniplan.spatial.io import load_spatial_world as load
        from uniplan.spatial.run import run_spatial as run
    return load, run, {"fixed": FixedStepPlan, "scale-free": ScaleFreePlan,
                       "dynamic": DynamicStepPlan}  # fmt: skip


class Memory:
    """Pre-drawn digits, so that digit generation is not timed."""

    name = "memory"

    def __init__(self, values) -> None:
        self.values = values

    def digits(self, offset: int, count: int, base: int = 4):
        return self.values[offset : offset + count]


def pre_drawn(world, steps: int) -> Memory:
    """Digits of base 2d (seed 1) for ``steps`` steps of any plan (two digits a step)."""
    import numpy as np

    return Memory(np.random.default_rng(1).integers(0, 2 * world.d, 2 * steps + 16, np.uint8))


def budget_problem(world, collision: str):
    """The world's problem with its goal put off the lattice (radius 1e-12), so that every
    run spends its whole budget."""
    goal = tuple(g + 1e-7 * (k + 1) for k, g in enumerate(world.goal))
    return world.make_problem(goal=goal, goal_radius=1e-12, collision=collision)


def measure(steps: int, only: str | None = None, visits: bool = False) -> dict:
    """Rates (M steps per CPU second) of every case (of plan ``only``), in this tree."""
    load, run, plans = _engine()
    out = {}
    for spec, label in CASES:
        world = load(spec.replace("discs:", "balls:d=2:"))
        source = pre_drawn(world, steps)
        for collision in ("endpoint", "segment"):
            problem = budget_problem(world, collision)
            for name, cls in plans.items():
                if only is not None and name != only:
                    continue
                plan = cls(source)
                n = steps // (4 if name == "dynamic" else 1) // (8 if collision == "segment" else 1)
                run(problem, plan, 1000)  # compile / warm
                best = float("inf")
                for _ in range(3):
                    t = time.process_time()
                    run(problem, plan, n, count_visited=visits)
                    best = min(best, time.process_time() - t)
                out[f"{label} | {collision} | {name}"] = n / best / 1e6
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--steps", type=int, default=5_000_000)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--plan", choices=("fixed", "scale-free", "dynamic"), help="one plan only")
    parser.add_argument("--visits", action="store_true", help="count distinct visited points")
    parser.add_argument("--measure", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.measure:
        print(json.dumps(measure(args.steps, args.plan, args.visits)))
        return
    best: dict = {"old": {}, "new": {}}
    print(f"load average at start: {os.getloadavg()}")
    for _ in range(args.rounds):
        for side in ("old", "new"):
            env = {**os.environ, "PYTHONPATH": os.path.join(getattr(args, side), "src")}
            cmd = [sys.executable, __file__, args.old, args.new, "--measure"]
            cmd += ["--steps", str(args.steps)] + (["--plan", args.plan] if args.plan else [])
            cmd += ["--visits"] if args.visits else []
            text = subprocess.run(cmd, env=env, check=True, capture_output=True,
                                  text=True).stdout  # fmt: skip
            for key, rate in json.loads(text.splitlines()[-1]).items():
                best[side][key] = max(rate, best[side].get(key, 0.0))
    print(f"{'case':<42} {'old':>8} {'new':>8}  new/old   (M steps per CPU second)")
    for key, old in best["old"].items():
        new = best["new"][key]
        print(f"{key:<42} {old:8.1f} {new:8.1f}  {new / old:6.2f}")
    print(f"load average at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
