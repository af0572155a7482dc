"""The continuous narrow passage: steps to the goal against the passage width eps.

The world is the unit square with a vertical wall (x in [0.48, 0.52]) pierced by one
gap of width eps centred at y = GAP_Y ~ 0.5414 (off the lattices of the plans); start
(0.1, 0.5), goal ball of radius 0.05 around (0.9, 0.5); moves must be collision-free
along their whole segment
(``collision="segment"``: with the paper's endpoint test a step longer than the wall's
thickness jumps over it and the passage would not matter). For each plan description
(``scale-free:w=1``, ``dynamic``, ``fixed:s=0.01``, ...), digit source and width:
``n_trials`` trials, unreached trials counted at the budget (so the mean is a lower
bound there). Once every trial of a plan and source hits the budget at some width, the
narrower widths are not run for it ("skipped": a narrower gap is not easier).

Fits: least squares of log mean on log(1/eps), mean ~ eps^-a, the plan's empirical
time complexity as the passage narrows (95% CI of a as in
:func:`uniplan.study.scaling.fit_power_law`), per source and pooled over the sources
(the mean of all their trials). Censoring is counted honestly: a plan with a single
unreached or skipped trial at any width gets no fit (``None``), not an exponent.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.errors import InputError
from uniplan.study.scaling import Fit, fit_power_law

__all__ = [
    "DEFAULT_PLANS",
    "PassageCell",
    "PassageResult",
    "first_fine_stage",
    "passage_problem",
    "passage_study",
    "passage_verdict",
]

WALL = (0.48, 0.52)
#: Centre of the gap: off every dyadic and decimal lattice through the start's y = 0.5
#: (a gap centred on y = 0.5 is crossed exactly by any plan whose positions stay on
#: such a lattice, whatever eps: measured, the scale-free plan's steps did not grow).
GAP_Y = 0.5 + (2**0.5 - 1) / 10
DEFAULT_PLANS = ("scale-free:w=1", "scale-free:w=0.5", "dynamic", "fixed:s=0.01", "fixed:s=0.002")
#: The unit step s0 of the passage world (half the width of the unit square).
S0 = 0.5
#: Narrowest gap: float64 coordinates near GAP_Y are ~1.1e-16 apart, so a gap below
#: ~1e-15 closes or rounds to a different width; 1e-12 keeps the width exact to ~1e-4.
MIN_EPS = 1e-12


def passage_problem(eps: float):
    """The narrow-passage problem of gap width ``eps`` (0 < eps < 1)."""
    from uniplan.continuous import ContinuousWorld
    from uniplan.problem import make_problem

    if not MIN_EPS <= float(eps) < 1:
        raise InputError(
            f"eps: expected widths in [{MIN_EPS:g}, 1), got {eps!r} (a narrower gap is not "
            "resolved by float64 coordinates near y = 0.54)"
        )
    lo, hi = GAP_Y - eps / 2, GAP_Y + eps / 2
    world = ContinuousWorld(
        bounds=(0.0, 0.0, 1.0, 1.0),
        boxes=((WALL[0], 0.0, WALL[1], lo), (WALL[0], hi, WALL[1], 1.0)),
        start=(0.1, 0.5), goal=(0.9, 0.5), goal_radius=0.05, name=f"passage:eps={eps:g}",
    )  # fmt: skip
    return make_problem(world, collision="segment")


def first_fine_stage(description: str, eps: float) -> int | None:
    """First stage n whose step is <= eps, for a scale-free plan (s0 = 0.5); else None.

    A schedule fact, not a measurement: the stages before it move by more than eps. For
    w = 1 the segments double, so the stage with step s0 2^-k first comes after about
    2^(k(k+3)/2) stages (phi first reaches k at segment k(k+3)/2): quasi-polynomial in
    1/eps, not a power law.
    """
    from uniplan.continuous.schedules import segment_table
    from uniplan.plans import parse_plan

    kind, params = parse_plan(description)
    if kind != "scale-free":
        return None
    k = math.ceil(math.log2(S0) - math.log2(float(eps)) - 1e-12)  # no overflow at tiny eps
    starts, exps = segment_table(float(params.get("w", 1)), 10**18)
    hits = np.flatnonzero(exps >= k)
    return int(starts[hits[0]]) if hits.size else None


@dataclass(frozen=True)
class PassageCell:
    """One plan x source x width: trials run, reached, mean (budget-counted), median, and
    ``n_walks``: distinct digit positions at which the reached trials hit the goal.
    Trials that meet on one point at one digit position continue as one walk
    (coalescing), so ``n_walks`` bounds the number of independent reached trials."""

    n_run: int
    n_reached: int
    mean: float
    median: float
    n_walks: int | None = None

    @property
    def complete(self) -> bool:
        """Whether trials ran and every one reached the goal."""
        return self.n_run > 0 and self.n_reached == self.n_run

    def to_json(self) -> dict[str, Any]:
        """``{"run", "reached", "mean", "mean_at_least", "median", "walks"}``.

        ``mean`` is the mean steps when every trial reached the goal, else None;
        ``mean_at_least`` counts unreached trials at the budget (a lower bound, equal to
        ``mean`` when nothing is censored). A skipped cell (``run`` 0) has ``reached``,
        ``mean``, ``mean_at_least``, ``median`` and ``walks`` None.
        """
        if not self.n_run:
            return {"run": 0, "reached": None, "mean": None, "mean_at_least": None,
                    "median": None, "walks": None}  # fmt: skip
        return {"run": self.n_run, "reached": self.n_reached,
                "mean": self.mean if self.complete else None, "mean_at_least": self.mean,
                "median": self.median, "walks": self.n_walks}  # fmt: skip


@dataclass(frozen=True)
class PassageResult:
    """Cells per plan and source; the fitted exponents; the dynamic vs scale-free verdict."""

    eps: tuple[float, ...]
    plans: tuple[str, ...]
    sources: tuple[str, ...]
    cells: dict[str, dict[str, tuple[PassageCell, ...]]]
    fits: dict[str, dict[str, Fit | None]]
    n_trials: int
    max_steps: int

    def pooled(self, plan: str) -> tuple[float, ...]:
        """Mean over every source's trials per width (budget-counted; NaN if any skipped)."""
        out = []
        for j in range(len(self.eps)):
            cs = [self.cells[plan][s][j] for s in self.sources]
            ok = all(c.n_run for c in cs)
            out.append(
                sum(c.mean * c.n_run for c in cs) / sum(c.n_run for c in cs) if ok else np.nan
            )
        return tuple(out)

    def complete(self, plan: str) -> bool:
        """Whether every trial of the plan, at every width and source, reached the goal."""
        return all(c.complete for s in self.sources for c in self.cells[plan][s])

    def to_json(self) -> dict[str, Any]:
        """JSON of ``uniplan passage``: pooled means and counts per width, ``by_source``, fits.

        Per plan and width (pooled over the sources): ``run`` trials, ``reached`` (None
        when not run), ``mean_steps`` (the mean, only when every trial run reached the
        goal, else None) and ``mean_steps_at_least`` (unreached trials counted at the
        budget: a lower bound; None when a source was not run at that width).
        """
        w = range(len(self.eps))
        cols = {p: [[self.cells[p][s][j] for s in self.sources] for j in w] for p in self.plans}
        run = {p: [sum(c.n_run for c in cs) for cs in cols[p]] for p in self.plans}
        reached = {p: [sum(c.n_reached for c in cs) if all(c.n_run for c in cs) else None
                       for cs in cols[p]] for p in self.plans}  # fmt: skip
        at_least = {p: [_num(m) for m in self.pooled(p)] for p in self.plans}
        mean = {
            p: [m if all(c.complete for c in cs) else None
                for m, cs in zip(at_least[p], cols[p], strict=True)]
            for p in self.plans
        }  # fmt: skip
        return {
            "eps": list(self.eps), "plans": list(self.plans), "sources": list(self.sources),
            "n_trials": self.n_trials, "max_steps": self.max_steps,
            "mean_steps": mean, "mean_steps_at_least": at_least, "run": run,
            "reached": reached,
            "by_source": {p: {s: [c.to_json() for c in self.cells[p][s]] for s in self.sources}
                          for p in self.plans},
            "fits": {p: {k: (None if f is None else f.to_json()) for k, f in fs.items()}
                     for p, fs in self.fits.items()},
            "first_fine_stage": {p: [first_fine_stage(p, e) for e in self.eps] for p in self.plans},
            "verdict": passage_verdict(self),
        }  # fmt: skip


def _num(x: float) -> float | None:
    return None if not np.isfinite(x) else float(x)


def _cell(problem, plan, n_trials, spacing, max_steps, threads) -> PassageCell:
    from uniplan.engine import trials

    ts = trials(problem, plan, n=n_trials, spacing=spacing, max_steps=max_steps, threads=threads)
    steps = np.where(ts.reached, ts.steps, max_steps).astype(float)
    per_step = int(getattr(plan, "digits_per_step", 1))
    hits = np.asarray(ts.offsets)[ts.reached] + per_step * np.asarray(ts.steps)[ts.reached]
    return PassageCell(
        n_trials, int(ts.reached.sum()), float(steps.mean()), float(np.median(steps)),
        int(np.unique(hits).size),
    )  # fmt: skip


def passage_study(
    eps: Sequence[float],
    plans: Sequence[str] = DEFAULT_PLANS,
    sources: Sequence[str] | str = ("pi",),
    n_trials: int = 20,
    max_steps: int = 2_000_000,
    spacing: int = 100_000,
    *,
    threads: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> PassageResult:
    """Trials of each plan and source on passages of each width; exponent of mean vs 1/eps.

    Parameters
    ----------
    eps : sequence of float
        Gap widths in (0, 1), at least 3 distinct (run from the widest).
    plans : sequence of str
        Plan descriptions (``make_plan``), e.g. ``"scale-free:w=1"``, ``"dynamic"``.
    sources : sequence of str
        Digit sources alpha (a single name is accepted).
    n_trials, max_steps, spacing : int
        Trials per cell, budget per trial, digit-offset spacing of the trials.
    threads : int, optional
        Engine threads (results do not depend on it).
    progress : callable, optional
        ``progress(done, total)`` over the plan x source x width cells.
    """
    from uniplan.checks import check_int
    from uniplan.plans import make_plan

    sources = (sources,) if isinstance(sources, str) else tuple(sources)
    widths = sorted({float(e) for e in eps}, reverse=True)
    if len(widths) < 3:
        raise InputError(f"eps: expected at least 3 distinct widths, got {list(eps)}")
    if not plans or not sources:
        raise InputError("plans/sources: expected at least one of each")
    n_trials = check_int(n_trials, "trials", low=1)
    max_steps = check_int(max_steps, "max_steps", low=1)
    problems = [passage_problem(e) for e in widths]
    templates = {(p, s): make_plan(p, s) for p in plans for s in sources}  # bad names fail now
    cells: dict[str, dict[str, list[PassageCell]]] = {p: {s: [] for s in sources} for p in plans}
    done, total = 0, len(templates) * len(widths)
    for (p, s), plan in templates.items():
        for problem in problems:
            row = cells[p][s]
            if row and row[-1].n_run and row[-1].n_reached == 0:
                row.append(PassageCell(0, 0, float("nan"), float("nan")))  # skipped
            elif row and not row[-1].n_run:
                row.append(row[-1])
            else:
                row.append(_cell(problem, plan, n_trials, spacing, max_steps, threads))
            done += 1
            if progress is not None:
                progress(done, total)
    frozen = {p: {s: tuple(v) for s, v in d.items()} for p, d in cells.items()}
    return _with_fits(widths, tuple(plans), sources, frozen, n_trials, max_steps)


def _with_fits(widths, plans, sources, cells, n_trials, max_steps) -> PassageResult:
    inv = [1.0 / e for e in widths]
    res = PassageResult(tuple(widths), plans, sources, cells, {}, n_trials, max_steps)
    fits: dict[str, dict[str, Fit | None]] = {}
    for p in plans:
        fits[p] = {}
        for s in sources:
            row = cells[p][s]
            ok = all(c.complete for c in row)
            fits[p][s] = fit_power_law(inv, [c.mean for c in row]) if ok else None
        fits[p]["pooled"] = fit_power_law(inv, res.pooled(p)) if res.complete(p) else None
    return PassageResult(tuple(widths), plans, sources, cells, fits, n_trials, max_steps)


def passage_verdict(
    result: PassageResult, dynamic: str = "dynamic", proven: str = "scale-free:w=1"
) -> dict[str, Any]:
    """Does the unproven dynamic plan degrade faster than the proven scale-free plan?

    Pooled means only. Both fitted: "yes"/"no" when the exponents' 95% CIs are disjoint,
    else "inconclusive". Only the dynamic plan fitted (the scale-free plan censored):
    the scale-free plan's log-log slope from the widest width to the first width where
    it is censored is at least log(mean_cens / mean_0) / log(eps_0 / eps_cens) (its
    censored mean is a lower bound); "no" when that lower slope exceeds the dynamic
    plan's upper CI. Only the scale-free plan fitted: the mirror rule gives "yes".
    Anything else is "inconclusive".
    """
    if dynamic not in result.plans or proven not in result.plans:
        return {"answer": "not asked", "reason": f"needs the plans {dynamic!r} and {proven!r}"}
    fd, fp = result.fits[dynamic]["pooled"], result.fits[proven]["pooled"]
    if fd is not None and fp is not None:
        if fd.low > fp.high:
            return {"answer": "yes", "reason": "dynamic exponent CI above the scale-free one"}
        if fd.high < fp.low:
            return {"answer": "no", "reason": "dynamic exponent CI below the scale-free one"}
        return {"answer": "inconclusive", "reason": "the exponents' 95% CIs overlap"}
    for censored, other, answer in ((proven, dynamic, "no"), (dynamic, proven, "yes")):
        found = _censored_slope(result, censored)
        if found is None or not result.complete(other):
            continue
        j, slope = found
        inv = [1.0 / e for e in result.eps[: j + 1]]
        fit = fit_power_law(inv, result.pooled(other)[: j + 1])
        if slope > fit.high:
            why = (f"{censored} is censored from eps = {result.eps[j]:g}; its log-log slope up "
                   f"to there is at least {slope:.2f}, above {other}'s 95% CI "
                   f"[{fit.low:.2f}, {fit.high:.2f}] over the same widths")  # fmt: skip
            return {"answer": answer, "reason": why, "slope_lower_bound": slope}
    return {"answer": "inconclusive", "reason": "censoring or overlapping CIs leave it open"}


def _censored_slope(result: PassageResult, plan: str) -> tuple[int, float] | None:
    """(j, lower bound of the log-log slope from eps_0 to eps_j), j the first censored
    width (at least the third, so that the other plan's fit has 3 points); None if the
    widest width is itself censored, skipped cells come first, or nothing is censored."""
    means = result.pooled(plan)
    if not all(result.cells[plan][s][0].complete for s in result.sources):
        return None
    for j in range(1, len(result.eps)):
        cs = [result.cells[plan][s][j] for s in result.sources]
        if not all(c.n_run for c in cs):
            return None
        if not all(c.complete for c in cs):
            if j < 2:
                return None
            return j, float(np.log(means[j] / means[0]) / np.log(result.eps[0] / result.eps[j]))
    return None
