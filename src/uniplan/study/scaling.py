"""Scaling laws: hitting times against world size |X|, exact and sampled, with fits.

A *family* maps a size parameter n to a world spec: ``box2`` (n x n open box),
``box3`` (n x n x n), ``random`` (n x n at density 0.2, seed 1) and ``maze`` (n x n
rooms, perfect maze). The problem goes from the first free state to the last (corner
to corner in a box). For each size: the exact E[tau] of uniform i.i.d. digits
(:func:`uniplan.analysis.hitting.hitting_times`) and the mean steps of ``n_trials``
trials of each digit source (:func:`uniplan.engine.trials`). Each series is fitted as
log T = c + a log |X| by least squares; the exponent a gets a 95% confidence interval
from the t distribution of the slope (n_sizes - 2 degrees of freedom). The fit treats
the sampled means as exact, so their CIs understate the sampling error of small
trial counts: honest for the exact series, indicative for the sampled ones.

Cover times (``cover=True``): per size and source, the mean cover time of ``n_trials``
trials (:func:`uniplan.analysis.cover.cover_times`: steps until every state reachable
from x_I is visited), and the bounds of :func:`uniplan.analysis.cover.cover_bounds` on
the i.i.d. walk's expected cover time (Matthews' from the exact pairwise hitting times
up to ``matthews_max_states`` states, Aleliunas et al.'s d N (N - 1) at every size).
A source with a trial that does not cover within ``cover_max_steps`` has no mean at
that size and no cover fit (censored, not extrapolated).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uniplan.errors import InputError
from uniplan.limits import DEFAULT_COVER_MAX_STEPS

__all__ = ["FAMILIES", "Fit", "ScalingResult", "fit_power_law", "fit_series", "scaling_study"]

FAMILIES: dict[str, Callable[[int], str]] = {
    "box2": lambda n: f"grid:{n}x{n}",
    "box3": lambda n: f"grid:{n}x{n}x{n}",
    "random": lambda n: f"random:{n}x{n}:density=0.2:seed=1",
    "maze": lambda n: f"maze:{n}x{n}:seed=1",
}


@dataclass(frozen=True)
class Fit:
    """T ~ C |X|^a on log-log axes: exponent a with its 95% CI."""

    exponent: float
    low: float
    high: float
    prefactor: float

    def to_json(self) -> dict[str, float]:
        """JSON keys: exponent, ci (two floats), prefactor."""
        return {"exponent": self.exponent, "ci": [self.low, self.high], "prefactor": self.prefactor}


def fit_power_law(sizes: Sequence[float], values: Sequence[float]) -> Fit:
    """Least-squares fit of log values on log sizes (at least 3 points)."""
    from scipy import stats

    x, y = np.log(np.asarray(sizes, float)), np.log(np.asarray(values, float))
    if x.size < 3:
        raise InputError(f"sizes: expected at least 3 sizes to fit an exponent, got {x.size}")
    if np.unique(x).size < 2:
        raise InputError("sizes: every world has the same number of states; no exponent to fit")
    res = stats.linregress(x, y)
    half = stats.t.ppf(0.975, x.size - 2) * res.stderr
    return Fit(
        float(res.slope),
        float(res.slope - half),
        float(res.slope + half),
        float(np.exp(res.intercept)),
    )


def fit_series(sizes: Sequence[float], values: Sequence[float | None]) -> Fit | None:
    """:func:`fit_power_law` of a series with every value present and positive, else None."""
    vals = np.asarray([np.nan if v is None else v for v in values], float)
    if vals.size < 3 or not (np.isfinite(vals).all() and (vals > 0).all()):
        return None
    return fit_power_law(sizes, vals)


@dataclass(frozen=True)
class ScalingResult:
    """Per size: |X|, the exact mean, and each source's sampled mean; fits per series."""

    family: str
    sizes: tuple[int, ...]
    n_states: tuple[int, ...]
    exact: tuple[float, ...]
    sampled: dict[str, tuple[float, ...]] = field(default_factory=dict)
    fits: dict[str, Fit] = field(default_factory=dict)
    n_trials: int = 0
    cover: dict[str, tuple[float, ...]] = field(default_factory=dict)
    bounds: tuple[Any, ...] = ()
    cover_fits: dict[str, Fit | None] = field(default_factory=dict)
    cover_max_steps: int = 0

    def bound_series(self, name: str) -> tuple[float | None, ...]:
        """One field of the cover bounds per size (``matthews_upper``, ``aleliunas``, ...)."""
        return tuple(getattr(b, name) for b in self.bounds)

    def to_json(self) -> dict[str, Any]:
        """JSON of ``uniplan scaling``."""
        return {
            "family": self.family,
            "sizes": list(self.sizes),
            "n_states": list(self.n_states),
            "exact_mean": list(self.exact),
            "sampled_mean": {k: list(v) for k, v in self.sampled.items()},
            "n_trials": self.n_trials,
            "fits": {k: f.to_json() for k, f in self.fits.items()},
            "cover_mean": {k: list(v) for k, v in self.cover.items()},
            "cover_bounds": [b.to_json() for b in self.bounds],
            "cover_fits": {
                k: None if f is None else f.to_json() for k, f in self.cover_fits.items()
            },
            "cover_max_steps": self.cover_max_steps,
        }


def _problem(family: str, n: int):
    from uniplan.loading import load_world
    from uniplan.worlds.problem import Problem

    world = load_world(FAMILIES[family](n))
    return Problem(world, world.cell_of(0), world.cell_of(world.n_states - 1))


def scaling_study(
    family: str,
    sizes: Sequence[int],
    sources: Sequence[str] = ("pi",),
    n_trials: int = 20,
    *,
    spacing: int = 100_000,
    cover: bool = False,
    cover_max_steps: int = DEFAULT_COVER_MAX_STEPS,
    matthews_max_states: int = 4096,
    progress: Callable[[int, int], None] | None = None,
) -> ScalingResult:
    """Exact and sampled mean hitting (and cover) times over a family of worlds, with fits.

    Parameters
    ----------
    family : {"box2", "box3", "random", "maze"}
    sizes : sequence of int
        Size parameters n (at least 3, increasing).
    sources : sequence of str
        Digit sources sampled with ``n_trials`` trials each (empty: exact only).
    n_trials, spacing : int
        Trials per source and size, and their digit-offset spacing.
    cover : bool
        Also measure cover times and compute the cover-time bounds.
    cover_max_steps, matthews_max_states : int
        Budget per cover trial; largest |X| for the Matthews bounds.
    progress : callable, optional
        ``progress(done, len(sizes))``.
    """
    from uniplan.checks import check_int

    if family not in FAMILIES:
        raise InputError(f"family: expected one of {', '.join(FAMILIES)}, got {family!r}")
    sizes = [check_int(s, "sizes") for s in sizes]
    if len(set(sizes)) < 3 or min(sizes) < 2 or max(sizes) > 4096:
        raise InputError(f"sizes: expected at least 3 distinct sizes in [2, 4096], got {sizes}")
    n_trials = check_int(n_trials, "trials", low=1)
    cover_max_steps = check_int(cover_max_steps, "cover_max_steps", low=1)
    rows = []
    for i, n in enumerate(sizes):
        rows.append(_size_row(_problem(family, n), sources, n_trials, spacing, cover,
                              cover_max_steps, matthews_max_states))  # fmt: skip
        if progress is not None:
            progress(i + 1, len(sizes))
    return _result(family, sizes, sources, n_trials, rows, cover, cover_max_steps)


def _size_row(problem, sources, n_trials, spacing, cover, cover_max_steps, max_states) -> dict:
    """Exact mean, per-source means (hitting, cover) and cover bounds of one world."""
    from uniplan.analysis.cover import cover_bounds, cover_times
    from uniplan.analysis.hitting import hitting_times
    from uniplan.engine import trials

    row: dict[str, Any] = {"n": problem.n_reachable, "exact": hitting_times(problem).expected_steps}
    row["hit"], row["cover"] = {}, {}
    for src in sources:
        ts = trials(problem, src, n=n_trials, spacing=spacing)
        row["hit"][src] = float(ts.steps[ts.reached].mean()) if ts.reached.all() else np.nan
        if cover:
            row["cover"][src] = cover_times(problem, src, n_trials, spacing, cover_max_steps).mean
    row["bounds"] = cover_bounds(problem, max_states) if cover else None
    return row


def _result(family, sizes, sources, n_trials, rows, cover, cover_max_steps) -> ScalingResult:
    states = [r["n"] for r in rows]
    exact = [r["exact"] for r in rows]
    sampled = {s: tuple(r["hit"][s] for r in rows) for s in sources}
    fits = {"exact": fit_power_law(states, exact)}
    fits.update({s: f for s, m in sampled.items() if (f := fit_series(states, m)) is not None})
    covers = {s: tuple(r["cover"][s] for r in rows) for s in sources} if cover else {}
    bounds = tuple(r["bounds"] for r in rows) if cover else ()
    cover_fits = {s: fit_series(states, m) for s, m in covers.items()}
    if cover:
        for name in ("matthews_lower", "matthews_upper"):
            ok = [(n, getattr(b, name)) for n, b in zip(states, bounds, strict=True)
                  if getattr(b, name) is not None]  # fmt: skip
            cover_fits[name] = fit_series(*zip(*ok, strict=True)) if len(ok) >= 3 else None
    return ScalingResult(
        family, tuple(sizes), tuple(states), tuple(exact), sampled, fits, n_trials,
        covers, bounds, cover_fits, cover_max_steps if cover else 0,
    )  # fmt: skip
