"""When no universal plan exists: trap states of any discrete world.

A *trap* is a state reachable from the start x_I from which no goal state is
reachable. The paper's Section 3 argument (a rich sequence contains every finite word)
solves the problem from every state the robot can be in exactly when there is no trap:
with a trap t, no action sequence solves the problem from t, so no sequence is
universal over the states reachable from x_I, and a rich plan may itself drive the
robot into t (and then runs to its budget). Forward-only car lattices have traps
(dead ends); sets with reverse motions or turning in place on a connected map do not.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.errors import InputError
from uniplan.worlds.base import DiscreteWorld
from uniplan.worlds.search import bfs_distances, bfs_distances_to

__all__ = ["Universality", "trap_diagnosis", "trap_states", "universality"]


def _goal_mask(world: DiscreteWorld, goal_mask: Any) -> np.ndarray:
    mask = np.asarray(goal_mask)
    if mask.dtype != bool or mask.shape != (world.n_states,):
        raise InputError(
            f"goal mask: expected a bool array of shape ({world.n_states},), "
            f"got {mask.dtype} {mask.shape}"
        )
    if not mask.any():
        raise InputError("goal mask: expected at least one goal state")
    return mask


def trap_states(world: DiscreteWorld, start_state: int, goal_mask: Any) -> np.ndarray:
    """Mask of the traps: states reachable from ``start_state`` that cannot reach the goal.

    Parameters
    ----------
    world : DiscreteWorld
    start_state : int
        x_I.
    goal_mask : numpy.ndarray
        bool of length |X|, True on X_G.

    Returns
    -------
    numpy.ndarray
        bool of length |X|. When the goal is not reachable from x_I at all, every
        reachable state (x_I included) is a trap.
    """
    mask = _goal_mask(world, goal_mask)
    reach = bfs_distances(world, int(start_state)) >= 0
    to_goal = bfs_distances_to(world, mask) >= 0
    return reach & ~to_goal


@dataclass(frozen=True)
class Universality:
    """The universality diagnosis of a problem (JSON via :meth:`to_json`).

    Attributes
    ----------
    n_states, n_reachable : int
        |X| and the number of states reachable from x_I.
    traps : int
        Reachable states from which X_G is unreachable.
    example_trap : int or None
        The trap nearest to x_I (fewest actions; lowest index on ties).
    trap_distance : int or None
        Actions from x_I to that trap.
    goal_reachable : bool
    universal_possible : bool
        True iff the goal is reachable and ``traps == 0``.
    """

    n_states: int
    n_reachable: int
    traps: int
    example_trap: int | None
    trap_distance: int | None
    goal_reachable: bool
    universal_possible: bool

    def sentence(self, example: str | None = None) -> str:
        """One line for people (``example``: the trap written as a cell)."""
        if self.universal_possible:
            return (
                f"universal plan possible: the goal is reachable from all {self.n_reachable:,} "
                "states reachable from the start"
            )
        if not self.goal_reachable:
            return (
                "no universal plan exists for this problem: the goal is unreachable from the start"
            )
        plural = "s" if self.trap_distance != 1 else ""
        where = f" (e.g. {example}, {self.trap_distance} action{plural} from the start)"
        where = where if example else ""
        return (
            f"no universal plan exists for this problem: {self.traps:,} of the "
            f"{self.n_reachable:,} states reachable from the start cannot reach the goal{where}"
        )

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "n_states": self.n_states,
            "n_reachable": self.n_reachable,
            "traps": self.traps,
            "example_trap": self.example_trap,
            "trap_distance": self.trap_distance,
            "goal_reachable": self.goal_reachable,
            "universal_possible": self.universal_possible,
        }


def universality(world: DiscreteWorld, start_state: int, goal_mask: Any) -> Universality:
    """Diagnose whether a universal plan can exist for (world, x_I, X_G).

    See :func:`trap_states`; also finds the trap nearest to the start.
    """
    mask = _goal_mask(world, goal_mask)
    dist = bfs_distances(world, int(start_state))
    reach = dist >= 0
    traps = reach & ~(bfs_distances_to(world, mask) >= 0)
    n_traps = int(traps.sum())
    example = distance = None
    if n_traps:
        idx = np.flatnonzero(traps)
        best = idx[np.argmin(dist[idx])]
        example, distance = int(best), int(dist[best])
    goal_reachable = bool(reach[mask].any())
    return Universality(
        n_states=int(world.n_states),
        n_reachable=int(reach.sum()),
        traps=n_traps,
        example_trap=example,
        trap_distance=distance,
        goal_reachable=goal_reachable,
        universal_possible=goal_reachable and n_traps == 0,
    )


def trap_diagnosis(problem: Any) -> dict[str, Any]:
    """The JSON keys a discrete problem's ``diagnose`` reports: :class:`Universality`'s
    (``traps``, ``universal_possible``, ...) with ``example_trap`` as a cell, the
    ``universality`` sentence, and ``warnings`` (one sentence when traps > 0)."""
    world = problem.world
    diag = universality(world, problem.start_state, problem.goal_mask)
    trap = None if diag.example_trap is None else list(world.cell_of(diag.example_trap))
    shown = None if trap is None else "(" + ",".join(str(c) for c in trap) + ")"
    warnings = []
    if diag.goal_reachable and diag.traps:
        warnings.append(diag.sentence(shown) + "; a run may end in a trap and use its whole budget")
    return {
        **diag.to_json(),
        "example_trap": trap,
        "universality": diag.sentence(shown),
        "warnings": warnings,
    }
