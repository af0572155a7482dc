"""The discrete planning instance P = (X, U, f, x_I, X_G) of the paper, beside its worlds.

``Problem(world, start, goal)`` validates x_I and X_G against the world and answers,
before anything runs, whether X_G is reachable from x_I at all (the robot cannot know;
the library can, and says so instead of looping forever). A discrete world builds it in
``world.make_problem`` (:class:`~uniplan.worlds.base.DiscreteWorldBase`);
:func:`uniplan.problem.make_problem` is the one entry for every kind of world, and
:mod:`uniplan.problem` re-exports the names of this module.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from uniplan._repr import FigureRepr
from uniplan.checks import is_int
from uniplan.errors import InputError, MissingPlaceError, UnreachableGoalError
from uniplan.worlds.automaton import Automaton
from uniplan.worlds.base import DiscreteWorld
from uniplan.worlds.grid import GridWorld
from uniplan.worlds.search import bfs_distances, shortest_actions

__all__ = ["Problem", "discrete_problem", "goal_mask_of", "is_single_cell", "shortest_path"]


def _fmt_cell(cell: Any) -> str:
    if isinstance(cell, tuple) and len(cell) == 1:
        cell = cell[0]
    if isinstance(cell, tuple):
        return "(" + ",".join(str(c) for c in cell) + ")"
    return str(cell)


def is_single_cell(goal: Any, cell_dims: int | None) -> bool:
    """Tell one cell from a set of cells (the one rule for every goal argument).

    In a grid (``cell_dims`` = n) a cell is a flat sequence of n integers; in an
    automaton (``cell_dims`` None) a cell is an index, a name or a 1-tuple, so a list of
    integers is a set of states.
    """
    if isinstance(goal, str) or is_int(goal):
        return True
    if cell_dims is None:
        return isinstance(goal, tuple) and len(goal) == 1
    if isinstance(goal, np.ndarray):
        return goal.ndim <= 1
    if isinstance(goal, tuple | list):
        return len(goal) > 0 and all(is_int(c) for c in goal)
    return False


def _cell_dims(world: DiscreteWorld) -> int | None:
    """n for a world whose cells are n-tuples (n >= 2), None for index-like cells.

    A grid says so by its ``ndim``; any other world by the shape of ``cell_of(0)``.
    """
    ndim = getattr(world, "ndim", None)
    if ndim is not None:
        return int(ndim)
    cell = world.cell_of(0)
    return len(cell) if isinstance(cell, tuple | list) and len(cell) > 1 else None


def _state(world: DiscreteWorld, cell: Any, what: str) -> int:
    """``world.state_of(cell)``; uniplan's worlds also name the role in their errors."""
    if isinstance(world, GridWorld | Automaton):
        return int(world.state_of(cell, what))
    return int(world.state_of(cell))


def _missing(world: Any, what: str, mark: str) -> str:
    """One line for a problem without a start (goal): where one can be given."""
    return (
        f"{world.name}: no {what} given: pass --{what} X,Y ({what}= in Python); the world "
        f"has none of its own (a text map marks one with {mark}, a world file with "
        f"its '{what}' key; a .map or image file has no marks)"
    )


class Problem(FigureRepr):
    """A discrete planning problem: a world, an initial state x_I and a goal set X_G.

    Parameters
    ----------
    world : DiscreteWorld
        A :class:`~uniplan.worlds.GridWorld` or :class:`~uniplan.worlds.Automaton`.
    start : cell, optional
        x_I as a cell ``(x, y)`` (a state index or name for an automaton). Defaults to
        the world's ``start_cell`` (a text map's ``S``).
    goal : cell, iterable of cells or bool mask, optional
        X_G (read by :func:`goal_mask_of`); defaults to the world's ``goal_cells`` (a
        text map's ``G`` marks).

    Attributes
    ----------
    start_state : int
    goal_states : numpy.ndarray
        Sorted distinct goal state indices (int64).
    goal_mask : numpy.ndarray
        bool, length |X|, True on X_G.
    reachable : bool
        Whether some goal state can be reached from x_I by some action word.
    distance : int or None
        Length of a shortest such word (BFS), None when unreachable.
    """

    family = "discrete"
    runner = "uniplan.engine.discrete"
    """The module that runs plans on this problem (see :func:`uniplan.engine.run`)."""

    def __init__(self, world: DiscreteWorld, start: Any = None, goal: Any = None) -> None:
        self.world = world
        if start is None:
            start = getattr(world, "start_cell", None)
            if start is None:
                raise MissingPlaceError(_missing(world, "start", "S"))
        if goal is None:
            goal = getattr(world, "goal_cells", None)
            if goal is None:
                raise MissingPlaceError(_missing(world, "goal", "G"))
        self.start_state = _state(world, start, "start")
        mask = goal_mask_of(world, goal)
        self.goal_states = np.flatnonzero(mask).astype(np.int64)
        mask.setflags(write=False)
        self.goal_mask = mask
        self._distances: np.ndarray | None = None

    # -- cells ------------------------------------------------------------------
    @property
    def start_cell(self) -> tuple:
        """x_I as a cell."""
        return self.world.cell_of(self.start_state)

    @property
    def goal_cells(self) -> tuple[tuple, ...]:
        """X_G as cells, in state order."""
        return tuple(self.world.cell_of(s) for s in self.goal_states)

    # -- reachability -----------------------------------------------------------
    @property
    def distances(self) -> np.ndarray:
        """BFS distance from x_I to every state (int64, -1 where unreachable)."""
        if self._distances is None:
            dist = bfs_distances(self.world, self.start_state)
            dist.setflags(write=False)
            self._distances = dist
        return self._distances

    @property
    def reachable_mask(self) -> np.ndarray:
        """States reachable from x_I (the part of X the robot can ever visit)."""
        return self.distances >= 0

    @property
    def n_reachable(self) -> int:
        """Number of states reachable from x_I (x_I included)."""
        return int(np.count_nonzero(self.distances >= 0))

    @property
    def reachable(self) -> bool:
        """True when X_G can be reached from x_I."""
        return bool((self.distances[self.goal_states] >= 0).any())

    @property
    def distance(self) -> int | None:
        """Length of a shortest action word from x_I into X_G, None when unreachable."""
        d = self.distances[self.goal_states]
        d = d[d >= 0]
        return int(d.min()) if d.size else None

    def require_reachable(self) -> Problem:
        """Raise UnreachableGoalError (naming start and goal) unless X_G is reachable."""
        if not self.reachable:
            raise UnreachableGoalError(
                f"{self.world.name}: goal {self._goal_text()} is not reachable from start "
                f"{_fmt_cell(self.start_cell)} (only {self.n_reachable} of "
                f"{self.world.n_states} states are reachable from the start)"
            )
        return self

    def _goal_text(self) -> str:
        cells = self.goal_cells
        shown = ", ".join(_fmt_cell(c) for c in cells[:3])
        if len(cells) == 1:
            return shown
        more = f", ... ({len(cells)} cells)" if len(cells) > 3 else ""
        return "{" + shown + more + "}"

    def diagnose(self, plan: Any = None) -> dict[str, Any]:
        """Checks before a run, ``{"warnings": [...], "traps", "universal_possible", ...}``:
        a warning when states reachable from x_I cannot reach X_G (issue 13 hook: see
        :func:`uniplan.worlds.traps.trap_diagnosis`). An unreachable goal raises instead."""
        from uniplan.worlds.traps import trap_diagnosis

        return trap_diagnosis(self)

    # -- output -----------------------------------------------------------------
    def summary(self) -> str:
        """One line: world, start, goal, reachability and shortest distance."""
        state = f"shortest path {self.distance}" if self.reachable else "goal UNREACHABLE"
        return (
            f"{self.world.name}: start {_fmt_cell(self.start_cell)} -> goal "
            f"{self._goal_text()}, {state}"
        )

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (``start``, ``goal`` as lists of coordinates)."""
        return {
            "world": self.world.name,
            "start": list(self.start_cell),
            "goal": [list(c) for c in self.goal_cells],
            "n_states": self.world.n_states,
            "reachable": self.reachable,
            "distance": self.distance,
            "n_reachable": self.n_reachable,
        }

    def __repr__(self) -> str:
        return f"Problem({self.summary()})"


def shortest_path(problem: Problem) -> np.ndarray | None:
    """A shortest action word (uint8 actions) solving ``problem``, None if unreachable."""
    return shortest_actions(problem.world, problem.start_state, problem.goal_mask)


def goal_mask_of(world: DiscreteWorld, goal: Any) -> np.ndarray:
    """X_G as a new boolean mask of length |X|, validated against the world.

    Parameters
    ----------
    world : DiscreteWorld
    goal : cell, iterable of cells, or numpy.ndarray of bool
        One cell or a set of cells, told apart by :func:`is_single_cell`, or a mask.

    Raises
    ------
    InputError
        A cell outside the world, a mask of the wrong shape, or an empty goal set.
    """
    n = int(world.n_states)
    if isinstance(goal, np.ndarray) and goal.dtype == bool:
        if goal.shape != (n,):
            raise InputError(f"goal mask: expected shape ({n},), got {goal.shape}")
        mask = goal.copy()
    else:
        cells = [goal] if is_single_cell(goal, _cell_dims(world)) else list(goal)
        mask = np.zeros(n, dtype=bool)
        for c in cells:
            mask[_state(world, c, "goal")] = True
    if not mask.any():
        raise InputError("goal: expected at least one goal cell, got an empty set")
    return mask


def discrete_problem(
    world: DiscreteWorld,
    start: Any = None,
    goal: Any = None,
    *,
    goal_radius: Any = None,
    collision: Any = None,
) -> Problem:
    """The :class:`Problem` of a discrete world; continuous-only options are refused."""
    for option, value in (("goal_radius", goal_radius), ("collision", collision)):
        if value is not None:
            raise InputError(
                f"{option}: applies to continuous worlds only ({world.name} is discrete)"
            )
    return Problem(world, start, goal)
