"""The result of one continuous run. Studies return :class:`uniplan.engine.TrialSet`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uniplan.engine.results import Outcome, RunCore

__all__ = ["ContinuousRunResult"]

#: The walk kernels' outcome codes (``DEPTH_LIMIT``: the plan asked for a step finer
#: than s0 * 2^-M).
_OUTCOME_CODES = {1: Outcome.REACHED, 2: Outcome.BUDGET_EXHAUSTED, 3: Outcome.DEPTH_LIMIT}


@dataclass(frozen=True)
class ContinuousRunResult(RunCore):
    """One execution of a continuous plan until the goal detector fired or the budget ran out.

    ``steps`` counts applied actions (blocked ones included; convention 4), None when
    the goal was not reached. ``visited`` is the number of distinct positions occupied,
    start included (-1 when not counted). With ``record_trajectory``: ``positions``
    (steps + 1, d) floats, ``lattice`` (steps + 1, d) int64 lattice coordinates p of
    x_I + p * s0 * 2^-M, and ``step_sizes`` (steps,) the size of each action.
    ``dimension`` is d.
    """

    plan: str
    steps_taken: int
    final_position: tuple[float, ...]
    depth: int
    unit: float
    positions: np.ndarray | None = field(default=None, repr=False, compare=False)
    lattice: np.ndarray | None = field(default=None, repr=False, compare=False)
    step_sizes: np.ndarray | None = field(default=None, repr=False, compare=False)
    dimension: int = 2
    problem: Any = field(default=None, repr=False, compare=False)
    """The problem that was run (its world draws the notebook picture), as for the
    discrete runners' results."""

    def summary(self) -> str:
        """One line: steps to X_G and positions visited, or steps taken and why the run stopped."""
        if self.reached:
            return (
                f"{self.plan}: reached the goal in {self.steps:,} steps ({self.visited:,} visited)"
            )
        return f"{self.plan}: not reached after {self.steps_taken:,} steps ({self.outcome.value})"

    @classmethod
    def from_state(cls, plan, state, pos, origin, h: float, s0: float, depth: int,
                   counted: bool, chunks, max_steps: int, record: bool):  # fmt: skip
        """The result of a continuous walk from its kernel state (any dimension d).

        ``state`` is the walks' int64 state (steps n at 2, outcome code at 5: 1 reached,
        2 budget, 3 depth limit; distinct positions at 6), ``pos`` the final lattice
        position p and ``origin`` x_I (d floats): points are x_I + p * h. ``chunks``: the
        recorded trajectory rows (p, step exponent) when ``record``.
        """
        outcome = _OUTCOME_CODES[int(state[5])]
        reached = outcome is Outcome.REACHED
        d = len(origin)
        final = tuple(float(origin[k] + pos[k] * h) for k in range(d))
        positions = lattice = sizes = None
        if record:
            body = np.concatenate(chunks) if chunks else np.empty((0, d + 1), dtype=np.int64)
            lattice = np.vstack([np.zeros((1, d), dtype=np.int64), body[:, :d]])
            positions = np.asarray(origin, dtype=np.float64) + lattice * h
            sizes = np.ldexp(s0, -body[:, d])
        return cls(
            steps=int(state[2]) if reached else None,
            reached=reached,
            visited=int(state[6]) if counted else -1,
            offset=plan.offset,
            max_steps=max_steps,
            outcome=outcome,
            plan=plan.kind,
            steps_taken=int(state[2]),
            final_position=final,
            depth=depth,
            unit=s0,
            positions=positions,
            lattice=lattice,
            step_sizes=sizes,
            dimension=d,
        )

    def to_json(self) -> dict:
        """The scalar fields as a JSON-ready dict (no arrays; depth and unit as ``lattice_*``)."""
        return {
            **self.core_json(),
            "plan": self.plan,
            "steps_taken": self.steps_taken,
            "final_position": list(self.final_position),
            "lattice_depth": self.depth,
            "lattice_unit": self.unit,
            "dimension": self.dimension,
        }
