"""Start-up time of ``uniplan --help``, against ``python -c pass`` measured in the same run.

Each command is run ``--repeat`` times, interleaved (so load drifts hit both alike);
the median wall time of each and their difference (the CLI's own cost) are printed.
The goal of docs/architecture.md is ``uniplan --help`` under 0.3 s on this machine.

``--compare SRC`` adds ``uniplan --help`` run from another source tree (e.g. a worktree
of an older commit: ``git worktree add ../old HEAD~1``, then ``--compare ../old/src``).

Run:  python benchmarks/bench_cli_start.py [--repeat 15] [--compare SRC]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time


def wall(cmd: list[str], env: dict | None = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=env)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--compare", help="another source tree to time `uniplan --help` from")
    args = parser.parse_args()
    commands = {
        "python -c pass": [sys.executable, "-c", "pass"],
        "python -c 'import typer'": [sys.executable, "-c", "import typer"],
        "uniplan --help": [sys.executable, "-m", "uniplan", "--help"],
        "uniplan run --help": [sys.executable, "-m", "uniplan", "run", "--help"],
    }
    envs = dict.fromkeys(commands)
    if args.compare:
        name = f"uniplan --help ({args.compare})"
        commands[name] = commands["uniplan --help"]
        envs[name] = {**os.environ, "PYTHONPATH": args.compare}
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(args.repeat):
        for name, cmd in commands.items():
            times[name].append(wall(cmd, envs[name]))
    base = statistics.median(times["python -c pass"])
    print(f"load average {os.getloadavg()[0]:.2f}; median of {args.repeat} runs")
    for name, ts in times.items():
        med = statistics.median(ts)
        print(f"{name:28s} {med:6.3f} s   {med / base:5.2f}x python   +{med - base:6.3f} s")


if __name__ == "__main__":
    main()
