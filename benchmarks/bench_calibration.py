"""Calibration of the reports' intervals and tests by replicate studies with i.i.d. digits.

For each world of ``uniplan.study.calibration.CALIBRATION_WORLDS`` and each spacing D / E
in {0.05, 0.28, 1, 5}: R replicate studies of n trials (trial i at offset (i - 1) D, the
digits of ``random:seed=K``), against the exact E[tau] of ``hitting_times``. Prints, per
cell, the coverage of the nominal 95% interval of ``TrialSet.summary()`` (disjoint digit
windows, log-scale t), the KS test's rejection rate at 5% (the null is true), and for
comparison the coverage of three intervals over *all* trials that were tried first and
rejected: the former cluster bootstrap by hit position, batch means (log-scale t, batches
spanning 3 mean trial lengths) and a Newey-West variance (Bartlett kernel, bandwidth 3
mean trial lengths, Kiefer-Vogelsang fixed-b critical value). Then the TOST's false
"comparable" rate at a true ratio of 2 (``tost_cell``).

    python benchmarks/bench_calibration.py --replicates 400 --trials 200

Goals (issue 20): coverage in [0.93, 0.97] in every cell, KS rejection in [0.03, 0.07],
false "comparable" at most 5%. With R replicates the Monte Carlo standard error of a
coverage near 0.95 is sqrt(0.95 * 0.05 / R) (0.011 at R = 400).
"""

from __future__ import annotations

import argparse
import itertools
import math
import time

import numpy as np
from scipy import stats

from uniplan.analysis.hitting import hitting_times
from uniplan.loading import load_world
from uniplan.problem import make_problem
from uniplan.study.baseline import compare_to_exact
from uniplan.study.calibration import CALIBRATION_WORLDS, replicate_study, tost_cell

RATIOS = (0.05, 0.28, 1.0, 5.0)


def cluster_bootstrap(x, hits, rng, n_boot=1000):
    """The former interval: percentile bootstrap resampling hit-position clusters."""
    _, label = np.unique(hits, return_inverse=True)
    sums, counts = np.bincount(label, weights=x), np.bincount(label).astype(float)
    if sums.size < 2:
        return -math.inf, math.inf
    idx = rng.integers(0, sums.size, size=(n_boot, sums.size))
    means = sums[idx].sum(1) / counts[idx].sum(1)
    return tuple(np.quantile(means, [0.025, 0.975]))


def batch_means(x, spacing, k=3.0):
    m = x.mean()
    length = max(1, math.ceil(k * m / spacing))
    q = x.size // length
    if q < 2:
        return -math.inf, math.inf
    edges = np.linspace(0, x.size, q + 1).round().astype(int)
    bm = np.array([x[a:b].mean() for a, b in itertools.pairwise(edges)])
    half = stats.t.ppf(0.975, q - 1) * bm.std(ddof=1) / (math.sqrt(q) * m)
    return m * math.exp(-half), m * math.exp(half)


def newey_west(x, spacing, k=3.0):
    n, m = x.size, x.mean()
    lags = min(n - 1, max(1, math.ceil(k * m / spacing)))
    e = x - m
    lrv = e @ e / n + sum(
        2 * (1 - j / (lags + 1)) * (e[j:] @ e[:-j]) / n for j in range(1, lags + 1)
    )
    b = (lags + 1) / n
    crit = 1.96 + 2.9694 * b + 0.4160 * b**2 - 0.5324 * b**3
    half = crit * math.sqrt(max(lrv, 0.0) / n) / m
    return m * math.exp(-half), m * math.exp(half)


def cell(world, ratio, n, replicates, seed):
    problem = make_problem(load_world(world))
    ht = hitting_times(problem)
    dist = ht.compute_distribution(rtol=1e-6)
    exact = ht.expected_steps
    spacing = max(1, round(ratio * exact))
    rng = np.random.default_rng(0)
    hits = {"disjoint windows (ours)": 0, "cluster bootstrap": 0, "batch means": 0, "Newey-West": 0}
    ks = kept = 0
    for k in range(replicates):
        ts = replicate_study(problem, f"random:seed={seed + k}", n, spacing)
        s = ts.summary()
        x = ts.steps.astype(float)
        intervals = {
            "disjoint windows (ours)": (s.ci_low or 0.0, s.ci_high or math.inf),
            "cluster bootstrap": cluster_bootstrap(x, ts.hit_positions, rng),
            "batch means": batch_means(x, spacing),
            "Newey-West": newey_west(x, spacing),
        }
        for name, (lo, hi) in intervals.items():
            hits[name] += lo <= exact <= hi
        ks += (
            compare_to_exact(ts.steps, ts.offsets, ts.window_ends, ht, cdf=dist.cdf).ks_pvalue
            < 0.05
        )
        kept += s.ci_trials
    r = float(replicates)
    return exact, {k: v / r for k, v in hits.items()}, ks / r, kept / r


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--replicates", type=int, default=400)
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--tost-replicates", type=int, default=400)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--part", choices=("all", "coverage", "tost"), default="all")
    args = ap.parse_args()
    t0 = time.perf_counter()
    if args.part in ("all", "coverage"):
        coverage_table(args)
    if args.part in ("all", "tost"):
        tost_table(args)
    print(f"\ntotal: {time.perf_counter() - t0:.0f} s")


def coverage_table(args) -> None:
    names = ("disjoint windows (ours)", "cluster bootstrap", "batch means", "Newey-West")
    print(f"R = {args.replicates} replicates of n = {args.trials} trials per cell\n")
    print("| world | E | spacing / E | independent trials | " + " | ".join(names)
          + " | KS rejects at 5% |")  # fmt: skip
    print("|---" * (5 + len(names)) + "|")
    t0 = time.perf_counter()
    for label, world in CALIBRATION_WORLDS.items():
        for ratio in RATIOS:
            exact, cov, ks, kept = cell(world, ratio, args.trials, args.replicates, args.seed)
            cells = " | ".join(f"{cov[n]:.3f}" for n in names)
            row = f"| {label} | {exact:,.0f} | {ratio:g} | {kept:.1f} | {cells} | {ks:.3f} |"
            print(row, flush=True)
    print(f"\ncoverage cells: {time.perf_counter() - t0:.0f} s\n")


def tost_table(args) -> None:
    print(
        "| world | spacing / E | P(digit 0) | true ratio | false comparable vs sampled | vs exact |"
    )
    print("|---|---|---|---|---|---|")
    for label in ("open grid", "obstacle grid"):
        for ratio in (0.28, 1.0):
            c = tost_cell(CALIBRATION_WORLDS[label], ratio, args.trials, args.tost_replicates)
            print(
                f"| {label} | {ratio:g} | {c.p_zero} | {c.true_ratio:.6f} | "
                f"{c.false_vs_sampled:.3f} | {c.false_vs_exact:.3f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
