"""Calibration of the reports' intervals and tests by replicate studies with i.i.d. digits.

With i.i.d. digits the truth is exact (:func:`uniplan.analysis.hitting.hitting_times`), so
an interval or a test is trusted only after replicate studies measured it: R studies of
n trials each, trial i at offset (i - 1) D, each reading its own seeded pseudorandom
stream ``random:seed=K``, on a world whose exact E[tau] and law are known.

* :func:`coverage_cell`: how often the 95% interval of :meth:`TrialSet.summary` holds
  the exact E, and how often the KS test of the independent trials rejects the exact law
  at 5% (the null is true, so that is its size);
* :func:`tost_cell`: how often the TOST calls "comparable" (within x2) a condition whose
  exact E is twice the other's: i.i.d. digits with P(0) = p raised until the exact E
  doubles (:func:`doubling_bias`), against uniform digits and against the exact law.

``benchmarks/bench_calibration.py`` runs the grid of cells of docs/baselines.md;
``tests/test_calibration.py`` runs a small one in CI.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from uniplan.checks import check_int, check_real
from uniplan.errors import InputError

__all__ = [
    "CALIBRATION_WORLDS",
    "CoverageCell",
    "TostCell",
    "coverage_cell",
    "coverage_table",
    "doubling_bias",
    "replicate_study",
    "tost_cell",
]

CALIBRATION_WORLDS: dict[str, str] = {
    "open grid": "grid:10x10",
    "obstacle grid": "random:14x14:density=0.2:seed=2",
    "maze": "maze:4x4:seed=1",
    "lattice": "lattice:map=grid:6x6:primitives=unicycle-reverse:headings=8:start=0,0,0:goal=5,5",
}
"""Small worlds of four kinds (E[tau] from 221 to 2,567 steps), so that replicates are cheap."""

BUDGET = 10**9
MAX_REPLICATES = 100_000


@dataclass(frozen=True)
class CoverageCell:
    """Coverage of the 95% interval and size of the KS test in one cell."""

    world: str
    spacing_ratio: float
    n_trials: int
    replicates: int
    coverage: float
    above: float
    below: float
    ks_reject: float
    mean_independent: float

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict of the fields."""
        return dict(self.__dict__)


@dataclass(frozen=True)
class TostCell:
    """False "comparable" rates at a true ratio of 2 in one cell."""

    world: str
    spacing_ratio: float
    n_trials: int
    replicates: int
    p_zero: str
    true_ratio: float
    false_vs_sampled: float
    false_vs_exact: float

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict of the fields."""
        return dict(self.__dict__)


def _check(n_trials: int, replicates: int, spacing_ratio: float, seed: int) -> None:
    check_int(seed, "seed", low=0, high=1 << 62)
    check_int(n_trials, "n_trials", low=2, high=10**6)
    check_int(replicates, "replicates", low=1, high=MAX_REPLICATES)
    check_real(spacing_ratio, "spacing_ratio", low=0.0, high=1e6, low_open=True)


def _problem(world: str):
    from uniplan.loading import load_world
    from uniplan.problem import make_problem

    return make_problem(load_world(world))


def replicate_study(problem, source: str, n: int, spacing: int):
    """One replicate: ``n`` rich-plan trials of ``source`` at ``spacing``, none censored."""
    from uniplan.engine import trials
    from uniplan.plans import make_plan

    result = trials(problem, make_plan("rich", source), n=n, spacing=spacing, max_steps=BUDGET)
    if not result.reached.all():
        raise RuntimeError(f"{source}: a calibration trial hit the budget {BUDGET:,}")
    return result


def coverage_cell(
    world: str,
    spacing_ratio: float,
    n_trials: int = 200,
    replicates: int = 200,
    seed: int = 1000,
    progress: Callable[[int, int], None] | None = None,
) -> CoverageCell:
    """Replicate studies of ``n_trials`` trials at spacing ``spacing_ratio`` E on ``world``.

    Replicate k reads ``random:seed=(seed + k)``; returns the share of replicates whose
    95% interval holds the exact E (and the shares above and below it), and the share
    whose KS test of the independent trials rejects the exact law at 5%.
    """
    from uniplan.analysis.hitting import hitting_times
    from uniplan.study.baseline import compare_to_exact

    _check(n_trials, replicates, spacing_ratio, seed)
    problem = _problem(world)
    ht = hitting_times(problem)
    dist = ht.compute_distribution(rtol=1e-6)
    exact = ht.expected_steps
    spacing = max(1, round(spacing_ratio * exact))
    inside = above = below = rejects = kept = 0
    for k in range(replicates):
        ts = replicate_study(problem, f"random:seed={seed + k}", n_trials, spacing)
        s = ts.summary()
        if s.ci_low is None or s.ci_low > exact:
            below += s.ci_low is not None
        elif s.ci_high < exact:
            above += 1
        else:
            inside += 1
        c = compare_to_exact(ts.steps, ts.offsets, ts.window_ends, ht, cdf=dist.cdf)
        rejects += c.ks_pvalue < 0.05
        kept += s.ci_trials
        if progress is not None:
            progress(k + 1, replicates)
    r = float(replicates)
    return CoverageCell(world, spacing_ratio, n_trials, replicates, inside / r, above / r,
                        below / r, rejects / r, kept / r)  # fmt: skip


def doubling_bias(problem, ratio: float = 2.0) -> tuple[Fraction, float]:
    """P(digit 0) = p of i.i.d. digits (the others equally likely) whose exact E[tau] on
    ``problem`` is ``ratio`` times that of uniform digits, at the biased source's
    resolution 2^-32; returns ``(p, achieved ratio)``."""
    from uniplan.analysis.hitting import hitting_times

    k = int(problem.world.n_actions)
    if k != 4:
        raise InputError(f"doubling_bias: needs a 4-action world, {problem.world.name} has {k}")
    base = hitting_times(problem).expected_steps

    def ratio_at(p: float) -> float:
        probs = [p] + [(1.0 - p) / (k - 1)] * (k - 1)
        return hitting_times(problem, probs=probs).expected_steps / base

    lo, hi = 1.0 / k, 1.0 / k
    while True:  # widen in small steps: a strong drift makes E[tau] astronomically large
        hi += 0.02
        if hi > 0.9:
            raise InputError(f"doubling_bias: no p below 0.9 multiplies E by {ratio}")
        if ratio_at(hi) > ratio:
            break
        lo = hi
    for _ in range(50):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ratio_at(mid) < ratio else (lo, mid)
    p = Fraction(math.floor(hi * 2**32), 2**32)
    return p, ratio_at(float(p))


def tost_cell(
    world: str,
    spacing_ratio: float,
    n_trials: int = 200,
    replicates: int = 200,
    seed: int = 5000,
    progress: Callable[[int, int], None] | None = None,
) -> TostCell:
    """False "comparable" rates of the TOST at a true ratio of expected steps of 2.

    A: ``biased:p=P:seed=K`` (exact E twice the uniform one, :func:`doubling_bias`); B:
    ``random:seed=K'`` with the same protocol, or the exact uniform E. "Comparable" is
    the report's verdict: the ratio interval at ``VERDICT_LEVEL`` (95%) inside [1/2, 2].
    """
    from uniplan.analysis.hitting import hitting_times
    from uniplan.engine.stats import ratio_interval
    from uniplan.study.stats import VERDICT_LEVEL

    _check(n_trials, replicates, spacing_ratio, seed)
    problem = _problem(world)
    p, true_ratio = doubling_bias(problem)
    exact = hitting_times(problem).expected_steps
    spacing = max(1, round(spacing_ratio * exact))
    vs_sampled = vs_exact = 0
    for k in range(replicates):
        a = replicate_study(problem, f"biased:p={p}:seed={seed + k}", n_trials, spacing)
        b = replicate_study(problem, f"random:seed={seed + replicates + k}", n_trials, spacing)
        sa, sb = a.independent_sample(), b.independent_sample()
        vs_sampled += _comparable(ratio_interval(sa, sb, VERDICT_LEVEL))
        vs_exact += _comparable(ratio_interval(sa, float(exact), VERDICT_LEVEL))
        if progress is not None:
            progress(k + 1, replicates)
    r = float(replicates)
    return TostCell(world, spacing_ratio, n_trials, replicates, str(p), true_ratio,
                    vs_sampled / r, vs_exact / r)  # fmt: skip


def _comparable(interval: tuple[float, float]) -> bool:
    lo, hi = interval
    return bool(lo >= 0.5 and hi <= 2.0)


def coverage_table(cells: list[CoverageCell]) -> list[dict[str, str]]:
    """Rows for docs/baselines.md."""
    return [
        {
            "world": c.world,
            "spacing / E": f"{c.spacing_ratio:g}",
            "n": str(c.n_trials),
            "replicates": str(c.replicates),
            "independent trials (mean)": f"{c.mean_independent:.1f}",
            "coverage of 95% CI": f"{c.coverage:.3f}",
            "E above / below CI": f"{c.above:.3f} / {c.below:.3f}",
            "KS rejects at 5%": f"{c.ks_reject:.3f}",
        }
        for c in cells
    ]
