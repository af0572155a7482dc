"""Result of one d-dimensional run. Trials return :class:`uniplan.engine.TrialSet`."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from uniplan.planar.results import PlanarRunResult

__all__ = ["SpatialRunResult"]


@dataclass(frozen=True)
class SpatialRunResult(PlanarRunResult):
    """One execution of a plan in a d-dimensional world: a planar run's result in d
    coordinates, and d itself.

    ``steps`` counts applied actions (blocked ones included; convention 4), None when the
    goal was not reached. ``visited`` is the number of distinct positions occupied,
    start included (-1 when not counted). With ``record_trajectory``: ``positions``
    (steps + 1, d) floats, ``lattice`` (steps + 1, d) int64 lattice coordinates p of
    x_I + p * s0 * 2^-M, and ``step_sizes`` (steps,) the size of each action.
    """

    dimension: int = 2

    def to_json(self) -> dict:
        """The scalar fields as a JSON-ready dict (no arrays), with ``dimension``."""
        return {**super().to_json(), "dimension": self.dimension}

    @classmethod
    def from_planar(cls, result: PlanarRunResult) -> SpatialRunResult:
        """The same result from the planar engine (d = 2)."""
        fields = {f.name: getattr(result, f.name) for f in dataclasses.fields(result)}
        return cls(**fields, dimension=2)
