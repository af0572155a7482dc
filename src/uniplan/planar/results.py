"""Result objects of planar runs and trials (small frozen dataclasses)."""

from __future__ import annotations

import csv
import enum
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["PlanarOutcome", "PlanarRunResult", "PlanarTrialSet", "PlanarTrialSummary"]


class PlanarOutcome(enum.Enum):
    """How a planar run ended."""

    REACHED = "reached"
    BUDGET_EXHAUSTED = "budget_exhausted"
    DEPTH_LIMIT = "depth_limit"  # the plan asked for a step finer than s0 * 2^-M


@dataclass(frozen=True)
class PlanarRunResult:
    """One execution of a planar plan until the goal detector fired or the budget ran out.

    ``steps`` counts applied actions (blocked ones included; DESIGN conv. 4), None when
    the goal was not reached. ``visited`` is the number of distinct positions occupied,
    start included (-1 when not counted). With ``record_trajectory``: ``positions``
    (steps + 1, 2) floats, ``lattice`` (steps + 1, 2) int64 lattice coordinates (i, j) of
    x_I + (i, j) * s0 * 2^-M, and ``step_sizes`` (steps,) the size of each action.
    """

    steps: int | None
    reached: bool
    visited: int
    offset: int
    max_steps: int
    outcome: PlanarOutcome
    plan: str
    steps_taken: int
    final_position: tuple[float, float]
    depth: int
    unit: float
    positions: np.ndarray | None = field(default=None, repr=False, compare=False)
    lattice: np.ndarray | None = field(default=None, repr=False, compare=False)
    step_sizes: np.ndarray | None = field(default=None, repr=False, compare=False)

    def summary(self) -> str:
        if self.reached:
            return (
                f"{self.plan}: reached the goal in {self.steps:,} steps ({self.visited:,} visited)"
            )
        return f"{self.plan}: not reached after {self.steps_taken:,} steps ({self.outcome.value})"

    def to_json(self) -> dict:
        return {
            "steps": self.steps,
            "reached": self.reached,
            "visited": self.visited,
            "offset": self.offset,
            "max_steps": self.max_steps,
            "outcome": self.outcome.value,
            "plan": self.plan,
            "steps_taken": self.steps_taken,
            "final_position": list(self.final_position),
            "lattice_depth": self.depth,
            "lattice_unit": self.unit,
        }


@dataclass(frozen=True)
class PlanarTrialSummary:
    """Summary statistics of the reached trials (steps)."""

    n: int
    n_reached: int
    mean: float | None
    median: float | None
    min: int | None
    max: int | None
    quantiles: dict

    def to_json(self) -> dict:
        return {
            "n": self.n,
            "n_reached": self.n_reached,
            "mean": self.mean,
            "median": self.median,
            "min": self.min,
            "max": self.max,
            "quantiles": self.quantiles,
        }


@dataclass(frozen=True)
class PlanarTrialSet:
    """A planar study: trial i read its digits from ``offsets[i]`` (DESIGN conv. 5).

    ``steps`` is int64 with -1 where the goal was not reached within ``max_steps``.
    """

    offsets: np.ndarray
    steps: np.ndarray
    reached: np.ndarray
    visited: np.ndarray
    world: str
    source: str
    plan: dict
    spacing: int
    max_steps: int
    meta: dict = field(default_factory=dict)

    def summary(self) -> PlanarTrialSummary:
        hit = self.steps[self.reached]
        if hit.size == 0:
            return PlanarTrialSummary(len(self.steps), 0, None, None, None, None, {})
        qs = {str(q): float(np.quantile(hit, q)) for q in (0.1, 0.25, 0.5, 0.75, 0.9, 0.99)}
        return PlanarTrialSummary(
            n=len(self.steps),
            n_reached=int(hit.size),
            mean=float(hit.mean()),
            median=float(np.median(hit)),
            min=int(hit.min()),
            max=int(hit.max()),
            quantiles=qs,
        )

    def to_json(self) -> dict:
        trials = [
            {
                "offset": int(o),
                "steps": int(s) if r else None,
                "reached": bool(r),
                "visited": int(v),
            }
            for o, s, r, v in zip(self.offsets, self.steps, self.reached, self.visited, strict=True)
        ]
        summary = self.summary().to_json()
        summary.update(
            world=self.world, source=self.source, spacing=self.spacing, max_steps=self.max_steps
        )
        summary.update(self.plan)
        summary.update(self.meta)
        return {"trials": trials, "summary": summary}

    def to_csv(self, path) -> None:
        path = Path(path)
        with path.open("w", newline="", encoding="utf-8") as fh:
            writer = csv.writer(fh)
            writer.writerow(["offset", "steps", "reached", "visited"])
            for o, s, r, v in zip(
                self.offsets, self.steps, self.reached, self.visited, strict=True
            ):
                writer.writerow([int(o), int(s) if r else "", bool(r), int(v)])
