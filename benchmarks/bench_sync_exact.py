"""Exact shortest synchronizing words (uniplan.analysis.sync_exact) against greedy and chase.

    /work/venv/bin/python benchmarks/bench_sync_exact.py [--timeout 60] [--no-grids]

Random binary automata of 100, 150 and 200 states (uniform random table, seed = n) and
grid worlds with obstacles (density 0.2, seed 1) of 81 to 202 states: the length of the
exact word and its wall time, each search in its own process killed after ``--timeout``
seconds (printed as "> T s"); for the grids also the greedy and chase words. Run it with
another tree's ``PYTHONPATH`` to time an older search on the same inputs. Print the
load (``uptime``) beside the figures: the machine is shared.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

AUTOMATA = (100, 150, 200)
GRIDS = (
    "random:10x10:density=0.2:seed=1",
    "random:12x12:density=0.2:seed=1",
    "random:14x14:density=0.2:seed=1",
    "random:16x16:density=0.2:seed=1",
)

_CHILD = """
import json, sys, time
import numpy as np
from uniplan.analysis.sync_exact import shortest_sync_word
from uniplan.analysis.sync import synchronizing_word
from uniplan.loading import load_world
kind, arg, method = sys.argv[1:4]
began = time.perf_counter()
if kind == "automaton":
    n = int(arg)
    table = np.random.default_rng(n).integers(0, n, size=(n, 2)).astype(np.uint32)
    word = shortest_sync_word(table)
    length, states = (None if word is None else int(word.size)), n
else:
    result = synchronizing_word(load_world(arg), method)
    length, states = result.length, result.n_states
print(json.dumps({"length": length, "states": states, "seconds": time.perf_counter() - began}))
"""


def _run(kind: str, arg: str, method: str, timeout: float) -> str:
    try:
        out = subprocess.run(
            [sys.executable, "-c", _CHILD, kind, arg, method],
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return f"> {timeout:.0f} s"
    if out.returncode:
        return "error: " + (out.stderr.strip().splitlines() or ["?"])[-1][:80]
    data = json.loads(out.stdout)
    return f"{data['length']} ({data['seconds']:.1f} s, {data['states']} states)"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--no-grids", action="store_true")
    args = parser.parse_args()
    print(f"load: {os.getloadavg()[0]:.1f} (1-min average, {os.cpu_count()} cores)")
    _run("automaton", "12", "exact", 300)  # compile the kernels once (numba cache)
    for n in AUTOMATA:
        cell = _run("automaton", str(n), "exact", args.timeout)
        print(f"random binary automaton, n = {n}, seed {n}: exact {cell}", flush=True)
    if args.no_grids:
        return
    for spec in GRIDS:
        cells = {m: _run("grid", spec, m, args.timeout) for m in ("exact", "greedy", "chase")}
        print(f"{spec}: " + ", ".join(f"{m} {v}" for m, v in cells.items()), flush=True)
    print(f"load at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
