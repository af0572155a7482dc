"""Result objects of the discrete engine: one run, and a set of trials."""

from __future__ import annotations

import csv
import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from uniplan._repr import FigureRepr
from uniplan.checks import check_coalesced
from uniplan.engine.stats import (
    IndependentSample,
    TrialSummary,
    independent_sample,
    summarize,
)
from uniplan.errors import InputError

__all__ = ["Outcome", "RunCore", "RunResult", "TrialSet"]


class Outcome(enum.Enum):
    """How a run ended (the same for every kind of world)."""

    REACHED = "reached"
    BUDGET_EXHAUSTED = "budget_exhausted"
    DEPTH_LIMIT = "depth_limit"  # continuous: the plan asked for a step finer than the lattice


@dataclass(frozen=True, eq=False)
class RunCore(FigureRepr):
    """The core every run result shares, whatever the kind of world.

    Attributes
    ----------
    steps : int or None
        Actions applied until the robot first stood in X_G (convention 4 of
        docs/conventions.md); None when the goal was not reached.
    reached : bool
    visited : int
        Distinct states (positions) occupied, x_I included; -1 when not counted.
    offset : int
        Digit position of the plan's first digit.
    max_steps : int
    outcome : Outcome
    """

    steps: int | None
    reached: bool
    visited: int
    offset: int
    max_steps: int
    outcome: Outcome

    def core_json(self) -> dict[str, Any]:
        """The shared fields as a JSON-ready dict."""
        return {
            "steps": self.steps,
            "reached": self.reached,
            "visited": self.visited,
            "offset": self.offset,
            "max_steps": self.max_steps,
            "outcome": self.outcome.value,
        }


@dataclass(frozen=True, eq=False)
class RunResult(RunCore):
    """One execution of a plan on a discrete world (the :class:`RunCore` fields, then these).

    Attributes
    ----------
    trajectory : numpy.ndarray or None
        States x_0 = x_I, x_1, ..., x_steps (world state numbers), when recorded.
    visit_counts : numpy.ndarray or None
        ``visit_counts[x]`` = number of stages n with x_n = x (sums to steps + 1).
    visited_mask : numpy.ndarray or None
        Boolean mask of the visited states (always recorded by :func:`run`).
    problem : Problem or None
        The problem that was run (its world draws the notebook picture of the walk).
    """

    trajectory: np.ndarray | None = None
    visit_counts: np.ndarray | None = None
    visited_mask: np.ndarray | None = None
    world: str = ""
    source: str = ""
    n_states: int = 0
    applied: int = 0
    problem: Any = field(default=None, repr=False, compare=False)

    def summary(self) -> str:
        """One line: steps to X_G (or the budget) and how many of the |X| states were visited."""
        where = f"{self.visited} of {self.n_states} states visited"
        if self.reached:
            return f"reached the goal in {self.steps:,} steps; {where}"
        return f"goal not reached within {self.max_steps:,} steps; {where}"

    def to_json(self) -> dict[str, Any]:
        """The scalar fields as a JSON-ready dict (no trajectory, visit counts or mask)."""
        return {
            **self.core_json(),
            "world": self.world,
            "source": self.source,
            "n_states": self.n_states,
        }


@dataclass(frozen=True, eq=False)
class TrialSet(FigureRepr):
    """A study: trial i read the digits from ``offsets[i]`` (convention 5 of docs/conventions.md).

    Attributes
    ----------
    offsets, steps, reached, visited : numpy.ndarray
        Per trial; ``steps`` is ``int64`` with -1 where the goal was not reached.
    world, source : str
    spacing : int or None
        The offset spacing D (None when explicit offsets were given).
    max_steps : int
    complete : bool
        False when the study was interrupted: the arrays then hold only finished trials.
    executed_steps : int
        Steps the engine actually simulated (less than ``steps.sum()`` with coalescing).
    coalesced : str
        The engine that ran: ``"merge"`` (exact coalescing) or ``"off"``.
    digits_per_step : int
        Digits a plan reads per step (2 for the dynamic step plan, 1 otherwise): a trial's
        digit window is ``offset .. offset + digits_per_step * steps``.
    """

    offsets: np.ndarray
    steps: np.ndarray
    reached: np.ndarray
    visited: np.ndarray
    world: str = ""
    source: str = ""
    spacing: int | None = None
    max_steps: int = 0
    complete: bool = True
    executed_steps: int = 0
    coalesced: str = "off"
    extra: dict[str, Any] = field(default_factory=dict)
    digits_per_step: int = 1

    def __post_init__(self) -> None:
        check_coalesced(self.coalesced)  # a string everywhere: "merge" or "off", never a bool

    def __len__(self) -> int:
        return int(self.offsets.size)

    @property
    def total_steps(self) -> int:
        """Sum of the trials' step counts (budgets for those not reached)."""
        spent = np.where(self.reached, self.steps, self.max_steps)
        return int(spent.sum())

    @property
    def hit_positions(self) -> np.ndarray:
        """Per trial, the digit position at which it reached X_G: ``offset + steps`` for a
        blind plan reading one digit per step (``digits_per_step`` digits a step in
        general); trials sharing one have merged into one walk."""
        return self.offsets + self.digits_per_step * self.steps

    @property
    def window_ends(self) -> np.ndarray:
        """Per trial, the digit position just past the last digit it read: its digit window
        is ``[offset, window_end)`` (a trial stopped by the budget read the budget's)."""
        spent = np.where(self.reached, self.steps, self.max_steps).astype(np.int64)
        return self.offsets + self.digits_per_step * spent

    def independent_sample(self) -> IndependentSample:
        """The trials whose digit windows do not overlap (i.i.d. under i.i.d. digits), the
        budget standing for a censored one (:func:`uniplan.engine.stats.independent_sample`)."""
        values = np.where(self.reached, self.steps, self.max_steps)
        return independent_sample(values, self.offsets, self.window_ends)

    def summary(self, level: float = 0.95) -> TrialSummary:
        """Statistics of the steps over the trials that reached X_G (:func:`summarize`);
        the interval of E[tau] is taken over the trials whose digit windows
        (:attr:`window_ends`) do not overlap (docs/reproduction.md)."""
        return summarize(
            self.steps,
            self.reached,
            level,
            starts=self.offsets,
            ends=self.window_ends,
            max_steps=self.max_steps or None,
        )

    def records(self) -> list[dict[str, Any]]:
        """One dict per trial: offset, steps (None if not reached), reached, visited."""
        return [
            {
                "offset": int(o),
                "steps": int(s) if r else None,
                "reached": bool(r),
                "visited": int(v),
            }
            for o, s, r, v in zip(self.offsets, self.steps, self.reached, self.visited, strict=True)
        ]

    def to_json(self) -> dict[str, Any]:
        """The study as ``{"trials": records(), "summary": {...}, ...}``.

        Also holds the world, source, spacing, budget, ``n``, ``complete``, ``executed_steps``,
        ``coalesced`` and every key of ``extra``.
        """
        return {
            "trials": self.records(),
            "summary": self.summary().to_json(),
            "world": self.world,
            "source": self.source,
            "spacing": self.spacing,
            "max_steps": self.max_steps,
            "n": len(self),
            "complete": self.complete,
            "executed_steps": self.executed_steps,
            "coalesced": self.coalesced,
            **self.extra,
        }

    def to_csv(self, path: str | Path) -> Path:
        """Write ``offset,steps,reached,visited`` (steps empty where not reached)."""
        path = Path(path)
        with _open_for_write(path) as fh:
            writer = csv.writer(fh)
            writer.writerow(["offset", "steps", "reached", "visited"])
            for rec in self.records():
                steps = "" if rec["steps"] is None else rec["steps"]
                writer.writerow([rec["offset"], steps, int(rec["reached"]), rec["visited"]])
        return path

    def to_parquet(self, path: str | Path) -> Path:
        """Write the per-trial table as Parquet (needs pyarrow)."""
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise InputError("parquet output needs pyarrow: pip install uniplan[parquet]") from None
        path = Path(path)
        table = pa.table(
            {
                "offset": pa.array(self.offsets, pa.int64()),
                "steps": pa.array(self.steps, pa.int64(), mask=~self.reached),
                "reached": pa.array(self.reached, pa.bool_()),
                "visited": pa.array(self.visited, pa.int64()),
            },
            metadata={"world": self.world, "source": self.source},
        )
        pq.write_table(table, path)
        return path


def _open_for_write(path: Path):
    try:
        return path.open("w", newline="", encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot write ({exc.strerror})") from None
