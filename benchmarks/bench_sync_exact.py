"""Exact shortest synchronizing words (uniplan.analysis.sync_exact) against greedy and chase.

    PYTHONPATH=src python benchmarks/bench_sync_exact.py [--timeout 60] [--no-grids]
        [--old-src DIR] [--sizes 200,250,300] [--seeds 20] [--seed-start 0]
        [--old-sizes 200] [--old-seeds K]

Random binary automata (uniform random table ``np.random.default_rng(seed).integers(0,
n, (n, 2))``, seeds START .. START+SEEDS-1 at each size of ``--sizes``; without ``--seeds``, the
single automata of 100, 150 and 200 states with seed = n) and grid worlds with
obstacles (random:WxH, largest component kept) of 81 to 236 states and one maze: the
length of the exact word (verified on every state) and its wall time, each search in
its own process killed after ``--timeout`` seconds (printed as "> T s"); for the grids
also the greedy and chase words. Per size: mean and max time, mean length against the
estimate 2.5 sqrt(n - 5) of Kisielewicz, Kowalski and Szykula for random binary
automata. With ``--old-src DIR`` (the ``src`` of an older tree, e.g. extracted
by ``git archive 02f39d0 src``) the older exact search runs on the same inputs in the
same run, with the same timeout (``--old-seeds K``: on the first K seeds of each size
only). A search stopped by the set budget or its forecast prints its one-line error and
the wall time it took to give up. Print the load (``uptime``) beside the figures: the
machine is shared.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

AUTOMATA = (100, 150, 200)
GRIDS = (
    "random:10x10:density=0.2:seed=1",
    "random:12x12:density=0.2:seed=1",
    "random:14x14:density=0.2:seed=1",
    "random:16x16:density=0.2:seed=1",
    "grid:15x15",
    "random:15x15:density=0.05:seed=1",
    "random:15x15:density=0.1:seed=1",
    "random:15x15:density=0.1:seed=2",
    "random:15x15:density=0.15:seed=2",
    "random:16x16:density=0.1:seed=1",
    "maze:10x10:seed=1:braid=0.5",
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
    n, _, seed = arg.partition("/")
    n = int(n)
    table = np.random.default_rng(int(seed or n)).integers(0, n, size=(n, 2)).astype(np.uint32)
    word = shortest_sync_word(table)
    states = np.arange(n)
    for a in [] if word is None else word:
        states = np.unique(table[states, a])
    assert word is None or states.size == 1, "not synchronizing"
    length, states = (None if word is None else int(word.size)), n
else:
    result = synchronizing_word(load_world(arg), method)
    length, states = result.length, result.n_states
seconds, cpu = time.perf_counter() - began, time.process_time()
print(json.dumps({"length": length, "states": states, "seconds": seconds, "cpu": cpu}))
"""


def _call(kind: str, arg: str, method: str, timeout: float, src: str | None = None) -> dict:
    """The child's JSON, or {"error": text} ("> T s" on timeout)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = src
    try:
        out = subprocess.run(
            [sys.executable, "-c", _CHILD, kind, arg, method],
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
            env=env,
        )
    except subprocess.TimeoutExpired:
        return {"error": f"> {timeout:.0f} s"}
    if out.returncode:
        return {"error": "error: " + (out.stderr.strip().splitlines() or ["?"])[-1][:80]}
    return json.loads(out.stdout)


def _run(kind: str, arg: str, method: str, timeout: float, src: str | None = None) -> str:
    data = _call(kind, arg, method, timeout, src)
    if "error" in data:
        return data["error"]
    return (
        f"{data['length']} ({data['seconds']:.1f} s, cpu {data['cpu']:.1f} s, "
        f"{data['states']} states)"
    )


def _sample(n: int, seeds: range, timeout: float, src: str | None, name: str) -> None:
    """One size, the given seeds: a line per automaton, then the summary."""
    times, cpus, lengths, failed = [], [], [], 0
    for seed in seeds:
        began = time.perf_counter()
        data = _call("automaton", f"{n}/{seed}", "exact", timeout, src)
        load, spent = os.getloadavg()[0], time.perf_counter() - began
        if "error" in data:
            failed += 1
            print(
                f"{name} n = {n}, seed {seed}: {data['error']} (after {spent:.1f} s) "
                f"[load {load:.1f}]",
                flush=True,
            )
            continue
        times.append(data["seconds"])
        cpus.append(data["cpu"])
        lengths.append(data["length"])
        print(
            f"{name} n = {n}, seed {seed}: length {data['length']}, {data['seconds']:.1f} s "
            f"(cpu {data['cpu']:.1f} s) [load {load:.1f}]",
            flush=True,
        )
    if times:
        est = 2.5 * (n - 5) ** 0.5
        print(
            f"SUMMARY {name} n = {n}, seeds {seeds.start}-{seeds.stop - 1}: {len(times)}/"
            f"{len(seeds)} solved within {timeout:.0f} s "
            f"({sum(t <= 60 for t in times)} within 60 s); "
            f"time mean {sum(times) / len(times):.1f} s, max {max(times):.1f} s "
            f"(cpu mean {sum(cpus) / len(cpus):.1f} s, max {max(cpus):.1f} s); length "
            f"mean {sum(lengths) / len(lengths):.2f} (min {min(lengths)}, max "
            f"{max(lengths)}) against 2.5 sqrt(n - 5) = {est:.2f}",
            flush=True,
        )


def _print(name: str, cells: dict[str, str]) -> None:
    row = ", ".join(f"{m} {v}" for m, v in cells.items())
    print(f"{name}: {row} [load {os.getloadavg()[0]:.1f}]", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--no-grids", action="store_true")
    parser.add_argument("--old-src", default=None, help="src of an older tree to compare")
    parser.add_argument("--sizes", default="200,250,300", help="automaton sizes (--seeds)")
    parser.add_argument("--seeds", type=int, default=0, help="random automata per size")
    parser.add_argument("--old-sizes", default="200", help="sizes the old search also runs")
    parser.add_argument("--seed-start", type=int, default=0, help="first seed (--seeds)")
    parser.add_argument("--old-seeds", type=int, default=0, help="old search: first K seeds")
    args = parser.parse_args()
    print(f"load: {os.getloadavg()[0]:.1f} (1-min average, {os.cpu_count()} cores)")
    for src in [None] + ([args.old_src] if args.old_src else []):  # compile (numba cache)
        _run("automaton", "30", "exact", 300, src)
        _run("grid", "random:6x6:density=0.2:seed=1", "exact", 300, src)
    if args.seeds:
        olds = {int(x) for x in args.old_sizes.split(",") if x}
        for n in (int(x) for x in args.sizes.split(",")):
            seeds = range(args.seed_start, args.seed_start + args.seeds)
            _sample(n, seeds, args.timeout, None, "exact")
            if args.old_src and n in olds:
                few = seeds if not args.old_seeds else seeds[: args.old_seeds]
                _sample(n, few, args.timeout, args.old_src, "old exact")
    for n in [] if args.seeds else AUTOMATA:
        cells = {"exact": _run("automaton", str(n), "exact", args.timeout)}
        if args.old_src:
            cells["old exact"] = _run("automaton", str(n), "exact", args.timeout, args.old_src)
        _print(f"random binary automaton, n = {n}, seed {n}", cells)
    if args.no_grids:
        return
    for spec in GRIDS:
        cells = {m: _run("grid", spec, m, args.timeout) for m in ("exact", "greedy", "chase")}
        if args.old_src:
            cells["old exact"] = _run("grid", spec, "exact", args.timeout, args.old_src)
        _print(spec, cells)
    print(f"load at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
