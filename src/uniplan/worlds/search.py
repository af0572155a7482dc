"""Graph search over any discrete world's transition table (BFS).

The robot of the paper cannot search; the library can, to tell at once whether a
problem is solvable, how long the shortest plan is, and to give theory tools the
optimal action words they compare against. The numba kernels (``_kernels``) are
imported on first use, so loading a world stays light.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from uniplan.errors import InputError
from uniplan.worlds.base import DiscreteWorld

__all__ = [
    "apply_actions",
    "bfs_distances",
    "bfs_distances_to",
    "reachable_mask",
    "shortest_actions",
]


def _state_array(world: DiscreteWorld, states: int | Iterable[int], what: str) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(list(states) if not np.isscalar(states) else states))
    if arr.size == 0:
        raise InputError(f"{what}: expected at least one state")
    if arr.dtype.kind not in "iu":
        raise InputError(f"{what}: expected integer state indices, got dtype {arr.dtype}")
    bad = (arr < 0) | (arr >= world.n_states)
    if bad.any():
        raise InputError(f"{what}: state {int(arr[bad][0])} outside 0..{world.n_states - 1}")
    return arr.astype(np.int64)


def _mask(world: DiscreteWorld, goal_mask: np.ndarray) -> np.ndarray:
    mask = np.asarray(goal_mask)
    if mask.dtype != bool or mask.shape != (world.n_states,):
        raise InputError(
            f"goal mask: expected a bool array of shape ({world.n_states},), "
            f"got {mask.dtype} {mask.shape}"
        )
    return np.ascontiguousarray(mask)


def bfs_distances(world: DiscreteWorld, sources: int | Iterable[int]) -> np.ndarray:
    """Shortest number of actions from the nearest source to every state.

    Parameters
    ----------
    world : DiscreteWorld
    sources : int or iterable of int
        State indices (x_I, or a set of them).

    Returns
    -------
    numpy.ndarray
        int64 of length |X|; -1 where the state is not reachable from any source.
    """
    from uniplan.worlds import _kernels

    return _kernels.bfs_forward(world.table, _state_array(world, sources, "sources"))


def bfs_distances_to(world: DiscreteWorld, targets: int | Iterable[int] | np.ndarray) -> np.ndarray:
    """Shortest number of actions from every state into the target set (-1: never).

    ``targets`` is a set of state indices or a boolean mask of length |X| (X_G).
    """
    arr = np.asarray(targets) if not np.isscalar(targets) else targets
    if isinstance(arr, np.ndarray) and arr.dtype == bool:
        arr = np.flatnonzero(_mask(world, arr))
    from uniplan.worlds import _kernels

    return _kernels.bfs_backward(world.table, _state_array(world, arr, "targets"))


def reachable_mask(world: DiscreteWorld, sources: int | Iterable[int]) -> np.ndarray:
    """Boolean mask of the states reachable from the sources (sources included)."""
    return bfs_distances(world, sources) >= 0


def shortest_actions(
    world: DiscreteWorld, start_state: int, goal_mask: np.ndarray
) -> np.ndarray | None:
    """A shortest action word taking ``start_state`` into the goal set.

    Returns
    -------
    numpy.ndarray or None
        uint8 actions (empty when the start is a goal), or None when no goal state is
        reachable. Ties are broken by trying actions in increasing order.
    """
    start = int(_state_array(world, start_state, "start")[0])
    from uniplan.worlds import _kernels

    word, found = _kernels.bfs_path(world.table, start, _mask(world, goal_mask))
    return word if found else None


def apply_actions(world: DiscreteWorld, start_state: int, actions: Iterable[int]) -> np.ndarray:
    """States visited when applying ``actions`` from ``start_state`` (start included).

    A plain loop (for checking words, not for long runs: use the engine for those).
    """
    state = int(_state_array(world, start_state, "start")[0])
    word = np.asarray(list(actions), dtype=np.int64)
    if word.size and (word.min() < 0 or word.max() >= world.n_actions):
        raise InputError(f"actions: expected values in 0..{world.n_actions - 1}")
    out = np.empty(word.size + 1, dtype=np.int64)
    out[0] = state
    table = world.table
    for i, a in enumerate(word):
        state = int(table[state, a])
        out[i + 1] = state
    return out
