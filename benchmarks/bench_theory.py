"""Theory tools: synchronizing words and universality certificates vs brute force.

Usage::

    python benchmarks/bench_theory.py [--quick]

Prints, for each case, our time, the reference's time measured in the same run and
the ratio. References (both exact, both in numba so the ratio measures the algorithm,
not Python):

* sync: Eppstein's greedy over the *full* pair graph (distance to the diagonal for all
  n(n-1)/2 pairs by fixpoint iteration, then repeatedly the globally closest pair of
  S). Its n^2 table limits it to small worlds; we run it on growing worlds and report
  our word lengths beside its.
* certify: every start simulated on its own (hitting and cover time each), on every
  STRIDE-th start of the 100x100 world, extrapolated linearly to all starts; the
  sampled starts' times are checked equal to ours.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from numba import njit

from uniplan.analysis import certify, synchronizing_word
from uniplan.loading import load_world
from uniplan.plans import RichPlan


@njit(cache=True)
def _pair_distances(table):
    n, k = table.shape
    inf = np.int32(2**30)
    dist = np.full((n, n), inf, dtype=np.int32)
    for p in range(n):
        dist[p, p] = 0
    changed = True
    while changed:
        changed = False
        for p in range(n):
            for q in range(p + 1, n):
                best = dist[p, q]
                for a in range(k):
                    d = dist[table[p, a], table[q, a]]
                    if d + 1 < best:
                        best = d + 1
                if best < dist[p, q]:
                    dist[p, q] = best
                    dist[q, p] = best
                    changed = True
    return dist


@njit(cache=True)
def _eppstein_full(table, dist):
    n, k = table.shape
    current = np.arange(n)
    length = 0
    while current.size > 1:
        bp, bq, bd = 0, 0, np.int32(2**30)
        for i in range(current.size):
            for j in range(i + 1, current.size):
                d = dist[current[i], current[j]]
                if d < bd:
                    bp, bq, bd = current[i], current[j], d
        word = np.empty(bd, dtype=np.int64)
        p, q = bp, bq
        for step in range(bd):
            for a in range(k):
                if dist[table[p, a], table[q, a]] == dist[p, q] - 1:
                    word[step] = a
                    p, q = table[p, a], table[q, a]
                    break
        length += bd
        seen = np.zeros(n, dtype=np.bool_)
        for i in range(current.size):
            s = current[i]
            for a in word:
                s = table[s, a]
            seen[s] = True
        current = np.flatnonzero(seen)
    return length


@njit(cache=True)
def _one_start(table, goal, actions, start):
    n = table.shape[0]
    seen = np.zeros(n, dtype=np.bool_)
    seen[start] = True
    n_seen, s = 1, start
    hit = 0 if goal[start] else -1
    cover = 0 if n == 1 else -1
    for t in range(actions.size):
        s = table[s, actions[t]]
        if not seen[s]:
            seen[s] = True
            n_seen += 1
            if n_seen == n:
                cover = t + 1
        if hit < 0 and goal[s]:
            hit = t + 1
        if hit >= 0 and cover >= 0:
            break
    return hit, cover


@njit(cache=True)
def _brute_certify(table, goal, actions, starts):
    hits = np.empty(starts.size, dtype=np.int64)
    covers = np.empty(starts.size, dtype=np.int64)
    for i in range(starts.size):
        hits[i], covers[i] = _one_start(table, goal, actions, starts[i])
    return hits, covers


def _reference_sync(table):
    return _eppstein_full(table, _pair_distances(table))


def _timed(fn, *args, **kw):
    t = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t


def bench_sync(sizes, big):
    print("sync: ours (chase, greedy) vs Eppstein greedy over the full pair graph")
    print(f"{'world':>38} {'|X|':>6} {'chase':>14} {'greedy':>14} {'full-pair ref':>16} ref/greedy")
    for spec in [f"random:{s}x{s}:density=0.29:seed=1" for s in sizes] + [big]:
        world = load_world(spec)
        chase, t_chase = _timed(synchronizing_word, world, "chase")
        greedy, t_greedy = _timed(synchronizing_word, world, "greedy")
        ref_text, ratio = "(n^2 table: skipped)", ""
        if world.n_states <= 1500:
            table = np.ascontiguousarray(world.table.astype(np.int64))
            ref_len, t_ref = _timed(_reference_sync, table)
            ref_text = f"{ref_len:>5} {t_ref:8.3f}s"
            ratio = f"{t_ref / max(t_greedy, 1e-9):6.1f}x"
        print(
            f"{spec:>38} {world.n_states:>6} {chase.length:>5} {t_chase:7.3f}s "
            f"{greedy.length:>5} {t_greedy:7.3f}s {ref_text:>16} {ratio}"
        )
        assert chase.verified and greedy.verified


def bench_certify(spec, length, stride, goal=None):
    world = load_world(spec)
    goal = goal or world.goal_cells[0]
    plan = RichPlan("pi", offset=0)
    actions = plan.actions(0, length, 4)  # read once so both sides time only simulation

    class _Cached:
        source, offset = plan.source, 0

        def actions(self, start, count, n_actions):
            return actions[start : start + count]

    cert, t_ours = _timed(certify, world, goal, _Cached(), length)
    mask = np.zeros(world.n_states, dtype=bool)
    mask[world.state_of(goal)] = True
    starts = np.arange(0, world.n_states, stride, dtype=np.int64)
    table = np.ascontiguousarray(world.table)
    _brute_certify(table, mask, actions[:10], starts[:2])  # compile
    (hits, covers), t_ref = _timed(_brute_certify, table, mask, actions, starts)
    assert np.array_equal(hits, cert.hit[starts]) and np.array_equal(covers, cert.cover[starts])
    t_full = t_ref * world.n_states / starts.size
    print(f"certify {spec}, N = {length:,}, goal {goal}:")
    print(f"  ours (all {world.n_states} starts, merging): {t_ours:.2f} s; {cert.summary()}")
    print(
        f"  brute force on {starts.size} starts: {t_ref:.2f} s -> all starts ~{t_full:.0f} s "
        f"(extrapolated); ratio ~{t_full / t_ours:.0f}x; sampled starts agree exactly"
    )
    print(
        f"  synchronized at step {cert.synchronized_at}, steps simulated {cert.steps_simulated:,}"
    )


def _warm_up() -> None:
    """Compile every kernel (ours and the references) before timing anything."""
    world = load_world("random:6x6:density=0.2:seed=1")
    for method in ("chase", "greedy"):
        synchronizing_word(world, method)
    _reference_sync(np.ascontiguousarray(world.table.astype(np.int64)))
    certify(world, world.cell_of(0), RichPlan("pi"), 10)
    mask = np.zeros(world.n_states, dtype=bool)
    _brute_certify(np.ascontiguousarray(world.table), mask, np.zeros(3, np.uint8), np.arange(2))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    args = parser.parse_args()
    _warm_up()
    big = "random:100x100:density=0.29:seed=1"
    if args.quick:
        bench_sync([20], "random:40x40:density=0.29:seed=1")
        bench_certify("random:40x40:density=0.29:seed=1", 10**6, 10)
        return
    bench_sync([20, 30, 40], big)
    bench_certify(big, 10**7, 20)
    maze = Path(__file__).resolve().parents[2] / "shared/data/maps/movingai/maze-128-128-10.map"
    if maze.exists():  # real Moving AI map, when the shared test data is beside the checkout
        bench_certify(str(maze), 10**7, 40, goal=(127, 127))


if __name__ == "__main__":
    main()
