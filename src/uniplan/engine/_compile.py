"""Compile a Problem and an action map into the flat row table the kernels walk.

See :mod:`uniplan.engine._kernels` for the layout: state 0 parks, the non-goal states
follow, the goal states come last, and ``table[row + digit]`` is the next row.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.errors import InputError
from uniplan.plans.action_map import ActionMap

__all__ = ["CompiledProblem", "compile_problem"]


@dataclass(frozen=True)
class CompiledProblem:
    """The kernel view of P = (X, U, f, x_I, X_G) with the map c folded into f.

    Attributes
    ----------
    table : flat ``uint16``/``uint32`` array of rows, length ``(n_states + 1) << sh``.
    sh : int, ``2**sh >= base`` columns per row.
    goal_row : int, rows ``>= goal_row`` are goal states.
    start_row : int, the row of x_I.
    old_of_new : ``int64`` array, original state of each compiled state (-1 for parking).
    base : int, the digit base b the plan reads.
    n_states : int, |X|.
    """

    table: np.ndarray
    sh: int
    goal_row: int
    start_row: int
    old_of_new: np.ndarray
    base: int
    n_states: int

    @property
    def start_in_goal(self) -> bool:
        return self.start_row >= self.goal_row

    @property
    def stride(self) -> int:
        """Length of one ``seen`` byte map (compiled states, parking included)."""
        return self.n_states + 1

    def original_states(self, compiled: np.ndarray) -> np.ndarray:
        """Map compiled state numbers back to the world's state numbers."""
        return self.old_of_new[np.asarray(compiled, dtype=np.int64)]

    def seen_to_original(self, seen: np.ndarray) -> np.ndarray:
        """A compiled byte map -> boolean mask over the world's states."""
        mask = np.zeros(self.n_states, dtype=bool)
        mask[self.old_of_new[1:]] = seen[1:].astype(bool)
        return mask


def compile_problem(problem: Any, action_map: ActionMap) -> CompiledProblem:
    """Build the :class:`CompiledProblem` of ``problem`` read through ``action_map``."""
    world = problem.world
    table = np.asarray(world.table)
    n_states, n_actions = table.shape
    action_map.check_world(n_actions)
    goal = np.asarray(problem.goal_mask, dtype=bool)
    if goal.shape != (n_states,):
        raise InputError(f"goal mask: expected shape ({n_states},), got {goal.shape}")
    # compiled numbering: 0 parking, 1..n non-goal then goal (stable order inside each)
    old_of_new = np.concatenate(([-1], np.flatnonzero(~goal), np.flatnonzero(goal)))
    base = action_map.base
    sh = max(1, int(base - 1).bit_length())
    n_rows = n_states + 1
    dtype = np.uint16 if (n_rows << sh) <= 0xFFFF else np.uint32
    if (n_rows << sh) > 0xFFFFFFFF:
        raise InputError(f"world: too many states for the engine ({n_states})")
    # every array in the table's own dtype (no int64 copies: a 3.3-million-state
    # lattice used to peak at ~1 GiB here); (n_rows - 1) << sh fits it, checked above
    new_of_old = np.empty(n_states, dtype=dtype)
    new_of_old[old_of_new[1:]] = np.arange(1, n_rows, dtype=dtype)
    grid = np.empty((n_rows, 1 << sh), dtype=dtype)
    # f(x, c(d)) for every digit d, rows in compiled order
    grid[1:, :base] = new_of_old[table[np.ix_(old_of_new[1:], action_map.lut)]]
    # unused columns (never read: digits < base) stay on the state itself
    grid[:, base:] = np.arange(n_rows, dtype=dtype)[:, None]
    grid[0, :] = 0
    grid <<= dtype(sh)
    flat = grid.ravel()
    flat.setflags(write=False)
    n_goal = int(goal.sum())
    return CompiledProblem(
        table=flat,
        sh=sh,
        goal_row=(n_rows - n_goal) << sh,
        start_row=int(new_of_old[problem.start_state]) << sh,
        old_of_new=old_of_new,
        base=base,
        n_states=n_states,
    )
