"""Universal plans on motion-primitive lattices over Moving AI maps (docs/lattice.md).

    python examples/lattice_study.py --maps DIR \
        [--trials 100] [--max-steps 1000000] [--headings 16]

For each map and primitive set: the start is the free cell nearest the top-left corner
whose 5x5 (else 3x3) neighbourhood is free, at heading 0; the goal the same near the
bottom-right corner, at any heading.
Prints one markdown row per (map, set): lattice states, traps (states reachable from
the start that cannot reach the goal), whether a universal plan can exist, the optimal
path (fewest primitives by BFS; cheapest cost by Dijkstra), and the rich plan of the
digits of pi (trial i reads from offset 100000 (i-1)): trials that reached the goal
within the budget, median and mean steps, and median steps / fewest primitives.
The maps are read from DIR (a folder of Moving AI .map files, e.g. the "random" and
"maze" sets from https://movingai.com/benchmarks/grids.html), never copied.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from uniplan.engine import trials
from uniplan.loading import load_world
from uniplan.problem import Problem
from uniplan.worlds.lattice import LatticeWorld
from uniplan.worlds.lattice_optimal import optimal_path
from uniplan.worlds.primitives import builtin_set
from uniplan.worlds.traps import universality

MAPS = (
    "room-32-32-4.map",
    "random-32-32-10.map",
    "maze-32-32-4.map",
    "room-64-64-8.map",
    "maze-128-128-10.map",
)
SETS = ("unicycle-reverse", "ackermann", "unicycle-noturn", "ackermann-forward")


def _corner(grid, cx: int, cy: int) -> tuple[int, int]:
    """The free cell nearest (Manhattan) to a corner with every cell within 2 (else 1,
    else 0; Chebyshev) free too, so that a car can turn there; ties: lowest state."""
    from scipy import ndimage

    cells = grid.cells()
    for room in (2, 1):
        open_ = ndimage.binary_erosion(grid.free, np.ones((2 * room + 1,) * 2, bool))
        ok = open_[cells[:, 1], cells[:, 0]]
        if ok.any():
            cells = cells[ok]
            break
    best = np.argmin(np.abs(cells[:, 0] - cx) + np.abs(cells[:, 1] - cy))
    return int(cells[best, 0]), int(cells[best, 1])


def row(path: Path, set_name: str, args) -> str:
    """One markdown row: the lattice of ``path`` with the set ``set_name``."""
    grid = load_world(path)
    start = (*_corner(grid, 0, 0), 0)
    goal = _corner(grid, grid.width - 1, grid.height - 1)
    world = LatticeWorld(grid, builtin_set(set_name, args.headings), start=start, goal=goal)
    problem = Problem(world)
    diag = universality(world, problem.start_state, problem.goal_mask)
    opt = optimal_path(world, problem.start_state, problem.goal_mask)
    cells = f"{path.stem} | {set_name} | {world.n_states:,} | {diag.traps:,} | "
    cells += "yes" if diag.universal_possible else "**no**"
    if not diag.goal_reachable:
        return f"| {cells} | unreachable | - | - | - | - | - |"
    t0 = time.perf_counter()
    study = trials(problem, "pi", n=args.trials, max_steps=args.max_steps)
    seconds = time.perf_counter() - t0
    hit = study.steps[study.reached]
    med = float(np.median(hit)) if hit.size else float("nan")
    mean = float(hit.mean()) if hit.size else float("nan")
    ratio = med / opt.fewest_primitives if hit.size and opt.fewest_primitives else float("nan")
    return (
        f"| {cells} | {opt.fewest_primitives} / {opt.cost:.1f} | "
        f"{int(study.reached.sum())}/{args.trials} | {med:,.0f} | {mean:,.0f} | {ratio:,.0f} | "
        f"{seconds:.1f} s |"
    )


def main() -> None:
    """Print the study table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--maps", type=Path, required=True, help="folder of Moving AI .map files")
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--max-steps", type=int, default=1_000_000)
    parser.add_argument("--headings", type=int, default=16)
    parser.add_argument("--map", action="append", help="map file names (default: four maps)")
    parser.add_argument("--set", action="append", help="primitive sets (default: four)")
    args = parser.parse_args()
    print(
        "| map | primitives | states | traps | universal possible | optimal: fewest "
        "primitives / cost | reached | median steps | mean steps | median / fewest | time |"
    )
    print("|" + "---|" * 11)
    for name in args.map or MAPS:
        for set_name in args.set or SETS:
            print(row(args.maps / name, set_name, args), flush=True)


if __name__ == "__main__":
    main()
