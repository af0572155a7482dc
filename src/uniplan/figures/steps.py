"""Figures of the steps of studies: histogram, ECDF, several digit sources compared.

Re-exported by :mod:`uniplan.figures.grid`. Inputs are the engine's ``TrialSet``
(``steps`` with -1 where not reached, ``reached``, ``source``) or plain step arrays.
Every function returns the matplotlib ``Figure`` and saves it when ``out`` is given.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

from uniplan.errors import InputError

__all__ = ["compare_sources", "plot_steps_ecdf", "plot_steps_hist", "trials_figure"]

#: Colour of a single study (the path colour of :mod:`uniplan.figures.grid`).
PATH = "#1f4e9c"


def _save(fig, out: str | Path | None, dpi: int = 150):
    if out is not None:
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
    return fig


def _new_axes(ax):
    return (ax.figure, ax) if ax is not None else plt.subplots(figsize=(6.0, 4.0))


def _steps_array(trials: Any) -> np.ndarray:
    """int64 steps with -1 where not reached, from a TrialSet or an array."""
    steps = np.asarray(getattr(trials, "steps", trials), dtype=np.int64).ravel()
    reached = getattr(trials, "reached", None)
    if reached is not None:
        steps = np.where(np.asarray(reached, dtype=bool), steps, -1)
    return steps


def _label_of(trials: Any, default: str) -> str:
    return str(getattr(trials, "source", "") or default)


def _reached_steps(trials: Any) -> tuple[np.ndarray, int]:
    steps = _steps_array(trials)
    if steps.size == 0:
        raise InputError("trials: expected at least one trial")
    return steps[steps >= 0], int(np.count_nonzero(steps < 0))


def _log_bins(values: np.ndarray, bins: int) -> np.ndarray:
    lo = max(1.0, float(values.min()))
    hi = max(lo * 1.0001, float(values.max()) + 1.0)
    return np.geomspace(lo, hi, bins + 1)


def plot_steps_hist(
    trials: Any,
    *,
    bins: int = 40,
    log: bool = True,
    label: str | None = None,
    ax=None,
    title: str | None = None,
    out: str | Path | None = None,
):
    """Histogram of the steps to the goal of a study (log-spaced bins by default).

    Trials that did not reach the goal (steps -1) are not binned; their number is
    given in the legend. The mean of the reached trials is marked.
    """
    reached, missed = _reached_steps(trials)
    fig, ax = _new_axes(ax)
    name = label or _label_of(trials, "steps")
    if reached.size:
        edges = _log_bins(reached, bins) if log else bins
        ax.hist(reached, bins=edges, color=PATH, alpha=0.75, label=f"{name} (n={reached.size})")
        ax.axvline(
            reached.mean(), color="black", lw=1, ls="--", label=f"mean {reached.mean():,.0f}"
        )
    if missed:
        ax.plot([], [], " ", label=f"{missed} not reached")
    if log:
        ax.set_xscale("log")
    ax.set_xlabel("steps to the goal")
    ax.set_ylabel("trials")
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    return _save(fig, out)


def trials_figure(trials: Any, title: str | None = None, out: str | Path | None = None):
    """The router's picture of a study (:mod:`uniplan.figures.dispatch`), for every kind:
    :func:`plot_steps_hist`."""
    return plot_steps_hist(trials, title=title, out=out)


def _ecdf_line(ax, trials: Any, label: str, **style) -> None:
    steps = _steps_array(trials)
    reached = np.sort(steps[steps >= 0])
    n = steps.size
    if reached.size == 0:
        ax.plot([], [], label=f"{label}: none of {n} reached", **style)
        return
    y = np.arange(1, reached.size + 1) / n  # tops out below 1 when trials were missed
    mean = f"mean {reached.mean():,.0f}" + (
        "" if reached.size == n else f", {n - reached.size} missed"
    )
    ax.step(reached, y, where="post", label=f"{label} ({mean})", **style)


def plot_steps_ecdf(
    trials: Any,
    *,
    label: str | None = None,
    log: bool = True,
    ax=None,
    title: str | None = None,
    out: str | Path | None = None,
):
    """Empirical CDF of the steps to the goal (fraction of all trials reached by k steps)."""
    fig, ax = _new_axes(ax)
    _ecdf_line(ax, trials, label or _label_of(trials, "trials"), color=PATH)
    _style_ecdf(ax, log, title)
    return _save(fig, out)


def _style_ecdf(ax, log: bool, title: str | None) -> None:
    if log:
        ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("steps to the goal")
    ax.set_ylabel("fraction of trials reached")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    if title:
        ax.set_title(title, fontsize=9)


def compare_sources(
    studies: Mapping[str, Any] | Sequence[Any],
    *,
    log: bool = True,
    ax=None,
    title: str | None = None,
    out: str | Path | None = None,
):
    """Several digit sources on one plot: one ECDF of steps per source.

    ``studies`` maps a label (e.g. ``"pi"``, ``"champernowne"``) to a TrialSet or a
    steps array, or is a sequence of TrialSets labelled by their ``source``.
    """
    if isinstance(studies, Mapping):
        items = list(studies.items())
    else:
        items = [(_label_of(t, f"study {i + 1}"), t) for i, t in enumerate(studies)]
    if not items:
        raise InputError("compare_sources: expected at least one study")
    fig, ax = _new_axes(ax)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (label, trials) in enumerate(items):
        _ecdf_line(ax, trials, str(label), color=colours[i % len(colours)])
    _style_ecdf(ax, log, title)
    return _save(fig, out)
