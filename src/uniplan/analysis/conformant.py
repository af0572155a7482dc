"""Conformant plans: solve an instance from every start with no sensing.

A synchronizing word w (:mod:`uniplan.analysis.sync`) brings every start to the same
state x . w; following it with a shortest path from there to X_G gives one finite plan
that reaches the goal from every start, which is checked by applying it to every state.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uniplan.analysis import _kernels
from uniplan.analysis._inputs import cell_of, table_of, word_text
from uniplan.analysis.sync import SyncResult, synchronizing_word
from uniplan.errors import UnreachableGoalError
from uniplan.worlds.problem import goal_mask_of
from uniplan.worlds.search import nearest_goal

__all__ = ["ConformantPlan", "conformant_plan"]


@dataclass(frozen=True)
class ConformantPlan:
    """A finite plan solving the instance from every start with no sensing.

    ``word`` = the synchronizing word w followed by a shortest path from the
    synchronized state to X_G; ``verified`` when every start ends in X_G.
    """

    word: np.ndarray = field(repr=False)
    sync_length: int
    path_length: int
    verified: bool
    final_cell: Any = None

    @property
    def length(self) -> int:
        """Total number of actions."""
        return int(self.word.size)

    def summary(self) -> str:
        """One human line."""
        return (
            f"conformant plan of {self.length} actions ({self.sync_length} to synchronize, "
            f"{self.path_length} to the goal); verified from every start: {self.verified}"
        )

    def to_json(self) -> dict[str, Any]:
        """JSON of the plan."""
        return {
            "word": word_text(self.word),
            "length": self.length,
            "sync_length": self.sync_length,
            "path_length": self.path_length,
            "final_state": self.final_cell,
            "verified": self.verified,
        }


def conformant_plan(world: Any, goal: Any, sync: SyncResult | None = None) -> ConformantPlan:
    """w followed by a shortest path from x . w to X_G, verified from every start.

    Raises
    ------
    UnreachableGoalError
        When X_G cannot be reached from the synchronized state.
    """
    table = table_of(world)
    mask = goal_mask_of(world, goal)
    sync = sync if sync is not None else synchronizing_word(world)
    nearest = nearest_goal(table, sync.state, mask)
    if nearest is None:
        raise UnreachableGoalError(f"goal is unreachable from the synchronized state {sync.cell}")
    path = nearest[1]
    word = np.concatenate([sync.word, path]).astype(np.uint8)
    finals = _kernels.apply_word(table, np.arange(table.shape[0], dtype=np.int64), word)
    final = int(finals[0])
    return ConformantPlan(
        word=word,
        sync_length=sync.length,
        path_length=int(path.size),
        verified=bool(mask[finals].all()),
        final_cell=cell_of(world, final),
    )
