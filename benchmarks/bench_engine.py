"""Speed of the discrete engine, as ratios against references measured in the same run.

    python benchmarks/bench_engine.py [--world SPEC] [--n 1000] [--quick]

On the paper-size world (default ``random:100x100:density=0.28:seed=226``, 7,124 free
cells), with the digits of pi in base 4, this prints steps/s of

1. ``uniplan.engine.run`` (one walker) over the first trials' offsets;
2. ``uniplan.engine.trials``: the 1000-trial study at offsets 100000(i-1): its kernel
   alone on the preloaded digits (the C reference's work), ``trials`` with 1 and all
   threads on digits in memory, and end to end from the pi cache, and with exact
   coalescing (``coalesce='merge'`` on 1 and all threads), where
   the share of trial-steps actually executed is also printed; the same at spacing 1000;
3. a plain C loop compiled on the spot with ``gcc -O3`` (if gcc is present) on the same
   table and digits: one walker, and eight interleaved walkers;
4. a pure-Python loop; 5. MiniGrid ``env.step`` (if installed);
6. the JIT cache: first call in a fresh process with an empty numba cache vs a second
   fresh process reusing it;
7. digit preparation: digits/s of reading the study's digit window from the pi cache the
   way the engine does (packed bits unpacked into one buffer), next to the steps/s it
   feeds.

The load average (``os.getloadavg()``) is printed at the start and the end: the machine
is shared, so read the figures with it.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

C_SOURCE = r"""
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <time.h>
/* usage: ref TABLE GOAL DIGITS NTRIALS SPACING MAXSTEPS WALKERS
   TABLE: uint16 next[state*4+d]; GOAL: uint8 mask; DIGITS: uint8 base-4 digits */
static void *slurp(const char *p, long *n) {
  FILE *f = fopen(p, "rb"); fseek(f, 0, SEEK_END); *n = ftell(f); rewind(f);
  void *b = malloc(*n); if (fread(b, 1, *n, f) != (size_t)*n) exit(3); fclose(f); return b;
}
int main(int argc, char **argv) {
  long nt, ng, nd;
  const uint16_t *T = slurp(argv[1], &nt); const uint8_t *G = slurp(argv[2], &ng);
  const uint8_t *D = slurp(argv[3], &nd);
  long n = atol(argv[4]), spacing = atol(argv[5]), maxs = atol(argv[6]);
  int W = atoi(argv[7]); uint32_t start = (uint32_t)atol(argv[8]);
  long total = 0; struct timespec a, b; clock_gettime(CLOCK_MONOTONIC, &a);
  for (long i0 = 0; i0 < n; i0 += W) {
    uint32_t s[8]; long p[8], steps[8]; int live[8], m = (n - i0 < W) ? (int)(n - i0) : W;
    for (int k = 0; k < m; k++) {
      s[k] = start; p[k] = (i0 + k) * spacing; steps[k] = 0; live[k] = 1;
    }
    int alive = m;
    while (alive) {
      for (int k = 0; k < m; k++) {
        if (!live[k]) continue;
        s[k] = T[(s[k] << 2) | D[p[k] + steps[k]]]; steps[k]++;
        if (G[s[k]] || steps[k] == maxs) { live[k] = 0; alive--; total += steps[k]; }
      }
    }
  }
  clock_gettime(CLOCK_MONOTONIC, &b);
  printf("%ld %.9f\n", total, (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec));
  return 0;
}
"""


def _best(func, repeat):
    best, out = float("inf"), None
    for _ in range(repeat):
        began = time.perf_counter()
        out = func()
        best = min(best, time.perf_counter() - began)
    return best, out


def _row(label, steps, seconds, ref):
    rate = steps / seconds
    print(f"  {label:52s} {rate:10.3g} steps/s   x{rate / ref:8.3f}")
    return rate


class PreloadedSource:
    """The benchmark's digits held in memory (separates kernel time from digit reading)."""

    def __init__(self, digits, name):
        self._d, self.name = digits, name

    def digits(self, offset, count, base=4):
        return self._d[offset : offset + count]


def c_reference(table4, goal, digits, start, n, spacing, max_steps, walkers):
    gcc = shutil.which("gcc")
    if gcc is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "ref.c").write_text(C_SOURCE)
        exe = tmp / "ref"
        subprocess.run(
            [gcc, "-O3", "-march=native", "-o", str(exe), str(tmp / "ref.c")], check=True
        )
        table4.astype(np.uint16).tofile(tmp / "t.bin")
        goal.astype(np.uint8).tofile(tmp / "g.bin")
        digits.tofile(tmp / "d.bin")
        best = None
        for _ in range(3):
            out = subprocess.run(
                [
                    str(exe),
                    str(tmp / "t.bin"),
                    str(tmp / "g.bin"),
                    str(tmp / "d.bin"),
                    str(n),
                    str(spacing),
                    str(max_steps),
                    str(walkers),
                    str(start),
                ],
                check=True,
                capture_output=True,
                text=True,
            ).stdout.split()
            total, secs = int(out[0]), float(out[1])
            best = (total, secs) if best is None or secs < best[1] else best
        return best


def python_loop(table, goal, digits, start, count):
    x, tab, g = start, table.tolist(), goal.tolist()
    ds = digits[:count].tolist()
    began = time.perf_counter()
    for d in ds:
        x = tab[x][d]
        if g[x]:
            break
    return count, time.perf_counter() - began


def minigrid_rate(count=20_000):
    try:
        import gymnasium as gym
        import minigrid  # noqa: F401
    except ImportError:
        return None
    env = gym.make("MiniGrid-Empty-16x16-v0")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    acts = rng.integers(0, 3, count)
    began = time.perf_counter()
    for a in acts:
        _, _, term, trunc, _ = env.step(int(a))
        if term or trunc:
            env.reset()
    return count, time.perf_counter() - began


JIT_PROBE = (
    "import time; t=time.perf_counter();"
    "import numpy as np;"
    "from uniplan.loading import load_world; from uniplan.problem import Problem;"
    "from uniplan.engine import run, trials;"
    "from uniplan.plans import RichPlan;"
    "p=Problem(load_world('maze:5x5:seed=1'));"
    "run(p, RichPlan('random:seed=1'), 10**6); trials(p, 'random:seed=1', n=8, spacing=10);"
    "trials(p, 'random:seed=1', n=8, spacing=10, coalesce='merge');"
    "print(time.perf_counter()-t)"
)


def jit_cache_times():
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp)
        times = []
        for _ in range(2):
            out = subprocess.run(
                [sys.executable, "-c", JIT_PROBE],
                env=env,
                check=True,
                capture_output=True,
                text=True,
            )
            times.append(float(out.stdout.split()[-1]))
        return times


def _load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} / {five:.2f} / {fifteen:.2f} (1 / 5 / 15 min)"


def digit_prep(source, span, repeat):
    """Seconds to prepare digits [0, span) as the engine does (its SourceReader and
    DigitWindow: packed bits unpacked in parallel for the constants)."""
    from uniplan.engine._common import DigitWindow, SourceReader

    window = DigitWindow(SourceReader(source, 4))
    return _best(lambda: window(0, span), repeat)[0]


def kernel_alone(problem, digits, offsets, reference, ref, repeat):
    """The study kernel ``advance_trials`` on the preloaded window, 1 and all threads.

    The same work as the C reference (digits already in memory, no window to prepare);
    checked against ``reference``.
    """
    import numba

    from uniplan.engine import _kernels
    from uniplan.engine._common import deal_tasks
    from uniplan.engine._compile import compile_problem
    from uniplan.plans import ActionMap

    cp = compile_problem(problem, ActionMap.identity(problem.world.n_actions))
    table = _kernels.absorbing_table(cp.table, cp.goal_row, cp.sh)
    n = offsets.size
    counts = sorted({1, numba.config.NUMBA_NUM_THREADS})
    best = dict.fromkeys(counts, float("inf"))
    for _ in range(max(3, repeat)):
        for threads in counts:
            numba.set_num_threads(threads)
            rows = np.full(n, cp.start_row, np.int64)
            pos = offsets.astype(np.int64).copy()
            end, status = pos + reference.max_steps, np.zeros(n, np.int8)
            seen = np.zeros(n * cp.stride, np.uint8)
            seen[np.arange(n) * cp.stride + (cp.start_row >> cp.sh)] = 1
            tasks = deal_tasks(np.arange(n), threads)
            began = time.perf_counter()
            _kernels.advance_trials(table, cp.sh, cp.goal_row, digits, 0, rows, pos, end,
                                    status, seen, cp.stride, tasks)  # fmt: skip
            best[threads] = min(best[threads], time.perf_counter() - began)
            visited = seen.reshape(n, cp.stride)[:, 1:].sum(axis=1)
            assert np.array_equal(pos - offsets, reference.steps), "kernel disagrees"
            assert np.array_equal(visited, reference.visited), "kernel disagrees"
    numba.set_num_threads(counts[-1])
    for threads in counts:
        label = f"advance_trials kernel alone, {threads} thread(s)"
        _row(label, reference.total_steps, best[threads], ref)


def thread_scaling(problem, mem, args, ref, reference, repeat):
    """The independent study on 1 and on all threads, alternated so load drifts hit both."""
    import numba

    from uniplan.engine import trials

    counts = sorted({1, numba.config.NUMBA_NUM_THREADS})
    best = dict.fromkeys(counts, float("inf"))
    for _ in range(max(3, repeat)):
        for threads in counts:
            began = time.perf_counter()
            ts = trials(
                problem, mem, n=args.n, spacing=args.spacing, threads=threads, coalesce="off"
            )
            best[threads] = min(best[threads], time.perf_counter() - began)
            assert np.array_equal(ts.steps, reference.steps), "thread count changed results"
            assert np.array_equal(ts.visited, reference.visited), "thread count changed results"
    for threads in counts:
        label = f"trials, independent, {threads} thread(s), digits in memory"
        _row(label, reference.total_steps, best[threads], ref)
    if len(counts) == 2:
        print(f"    ({counts[1]} threads / 1 thread: x{best[1] / best[counts[1]]:.2f})")
    return best


def _coalesced_row(problem, source, n, spacing, mode, threads, reference, ref, repeat):
    """Time a coalesced study, check it against ``reference``, print its row."""
    from uniplan.engine import trials

    secs, ts = _best(
        lambda: trials(problem, source, n=n, spacing=spacing, coalesce=mode, threads=threads),
        repeat,
    )
    for field in ("steps", "visited"):
        assert np.array_equal(getattr(ts, field), getattr(reference, field)), mode
    label = f"trials, coalesce={mode!r}, {threads or 'all'} thread(s), spacing {spacing}"
    _row(label, reference.total_steps, secs, ref)
    share = 100 * ts.executed_steps / reference.total_steps
    print(f"    (executed {ts.executed_steps:,} of {reference.total_steps:,} steps: {share:.2f}%)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="random:100x100:density=0.28:seed=226")
    parser.add_argument("--n", type=int, default=1000)
    parser.add_argument("--spacing", type=int, default=100_000)
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()

    import numba

    from uniplan.digits import get_source
    from uniplan.engine import run, trials
    from uniplan.loading import load_world
    from uniplan.plans import RichPlan
    from uniplan.problem import Problem

    repeat = 1 if args.quick else 3
    world = load_world(args.world)
    problem = Problem(world)
    pi = get_source("pi")
    print(_load())
    print(
        f"world {world.name}: {world.n_states} free cells, start {problem.start_cell}, "
        f"goal {problem.goal_cells}; numba {numba.__version__}, "
        f"{numba.config.NUMBA_NUM_THREADS} threads, layer {numba.config.THREADING_LAYER}"
    )
    ref_study = trials(problem, pi, n=args.n, spacing=args.spacing, coalesce="off")
    span = int(ref_study.offsets.max() + ref_study.steps.max() + 1)
    digits = np.ascontiguousarray(pi.digits(0, span, 4))
    mem = PreloadedSource(digits, "pi")
    trial_steps = ref_study.total_steps
    print(f"study: {args.n} trials, {trial_steps:,} trial-steps; {ref_study.summary()}")

    table4 = world.table.astype(np.int64).ravel()
    c1 = c_reference(
        table4,
        problem.goal_mask,
        digits,
        problem.start_state,
        args.n,
        args.spacing,
        ref_study.max_steps,
        1,
    )
    ref = c1[0] / c1[1] if c1 else None
    if c1 and c1[0] != trial_steps:
        raise SystemExit(f"C reference disagrees: {c1[0]} vs {trial_steps} trial-steps")
    if ref is None:
        print("gcc not found: ratios are against the engine's single run")
    print(f"steps/s (ratio to {'C -O3, one walker' if ref else 'uniplan.engine.run'}):")
    if c1:
        _row("C gcc -O3, one walker (1000-trial study)", *c1, ref)
        c8 = c_reference(
            table4,
            problem.goal_mask,
            digits,
            problem.start_state,
            args.n,
            args.spacing,
            ref_study.max_steps,
            8,
        )
        _row("C gcc -O3, 8 interleaved walkers, 1 thread", *c8, ref)

    offsets = ref_study.offsets[:40]
    plans = [RichPlan(mem, int(o)) for o in offsets]
    secs, results = _best(lambda: [run(problem, pl, 10**7) for pl in plans], repeat)
    run_steps = sum(r.steps for r in results)
    ref = ref or run_steps / secs
    _row(f"uniplan.engine.run, one walker ({len(plans)} runs)", run_steps, secs, ref)

    kernel_alone(problem, digits, ref_study.offsets, ref_study, ref, repeat)
    best = thread_scaling(problem, mem, args, ref, ref_study, repeat)
    prep = digit_prep(pi, span, repeat)
    print(
        f"  digits prepared from the pi cache ({span:,}): {span / prep:10.3g} digits/s = "
        f"{prep:.3f} s, vs {min(best.values()):.3f} s simulating the study in memory"
    )
    secs, _ = _best(
        lambda: trials(problem, pi, n=args.n, spacing=args.spacing, coalesce="off"), repeat
    )
    _row("trials independent (coalesce='off'), pi cache, end to end", trial_steps, secs, ref)
    secs, auto = _best(lambda: trials(problem, pi, n=args.n, spacing=args.spacing), repeat)
    for field in ("steps", "visited"):
        assert np.array_equal(getattr(auto, field), getattr(ref_study, field)), "default"
    _row(f"trials default (coalesce={auto.coalesced!r}), pi cache, end to end", trial_steps, secs,
         ref)  # fmt: skip
    print(f"    (executed {auto.executed_steps / trial_steps:.2%} of the trial-steps)")
    for mode, threads in (("merge", 1), ("merge", None)):
        _coalesced_row(problem, mem, args.n, args.spacing, mode, threads, ref_study, ref, repeat)
    dense = max(1, args.spacing // 100)
    secs, plain = _best(
        lambda: trials(problem, mem, n=args.n, spacing=dense, coalesce="off"), repeat
    )
    print(f"  dense offsets (spacing {dense}): {plain.total_steps:,} trial-steps")
    _row(f"trials, spacing {dense}, independent, all threads", plain.total_steps, secs, ref)
    for mode in ("merge",):
        _coalesced_row(problem, mem, args.n, dense, mode, None, plain, ref, repeat)

    _row(
        "pure Python loop",
        *python_loop(world.table, problem.goal_mask, digits, problem.start_state, 300_000),
        ref,
    )
    mg = minigrid_rate()
    if mg:
        _row("MiniGrid env.step (Empty-16x16, random actions)", *mg, ref)
    else:
        print("  MiniGrid not installed")
    first, second = jit_cache_times()
    print(
        f"JIT cache: fresh process, empty numba cache {first:.2f} s; "
        f"second process, cache reused {second:.2f} s"
    )
    print(_load())


if __name__ == "__main__":
    main()
