"""The planning problem P = (X, U, f, x_I, X_G) of the paper: one entry for every world.

:func:`make_problem` asks the world for its problem (``world.make_problem``), so a
discrete world gives a :class:`~uniplan.worlds.problem.Problem` and a continuous world
its own problem class, and consumers never test the kind themselves. The discrete
problem lives beside the discrete worlds (:mod:`uniplan.worlds.problem`); its names are
re-exported here, so ``from uniplan.problem import Problem`` keeps working.
"""

from __future__ import annotations

from typing import Any

from uniplan.errors import InputError
from uniplan.worlds.base import DiscreteWorld
from uniplan.worlds.problem import (
    Problem,
    discrete_problem,
    goal_mask_of,
    is_single_cell,
    shortest_path,
)

__all__ = [
    "Problem",
    "discrete_problem",
    "goal_mask_of",
    "is_single_cell",
    "make_problem",
    "shortest_path",
]


def make_problem(
    world: Any,
    start: Any = None,
    goal: Any = None,
    *,
    goal_radius: float | None = None,
    collision: str | None = None,
):
    """The planning problem P = (X, U, f, x_I, X_G) of any world.

    Parameters
    ----------
    world : world
        Any uniplan world (:func:`uniplan.loading.load_world`), or any object that
        implements the :class:`~uniplan.worlds.DiscreteWorld` protocol.
    start, goal : optional
        x_I and x_G (cells of a discrete world, points of a continuous one); default
        the world's own marks (a text map's S/G, a world file's ``start``/``goal``).
    goal_radius : float, optional
        r of the goal ball X_G = B_r(x_G) (continuous worlds only).
    collision : {"endpoint", "segment"}, optional
        The collision model (continuous worlds only; default ``"endpoint"``).

    Returns
    -------
    Problem or a continuous problem
        Every problem has ``family`` and ``runner``; :func:`uniplan.engine.run` and
        :func:`uniplan.engine.trials` accept each of them.
    """
    build = getattr(world, "make_problem", None)
    if build is not None:
        return build(start, goal, goal_radius=goal_radius, collision=collision)
    if isinstance(world, DiscreteWorld):
        return discrete_problem(world, start, goal, goal_radius=goal_radius, collision=collision)
    raise InputError(f"world: expected a uniplan world, got {type(world).__name__}")
