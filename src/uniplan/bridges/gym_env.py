"""uniplan's worlds as Gymnasium environments: ``uniplan/Grid-v0``, ``uniplan/Planar-v0``.

This module exists for Gymnasium, so it imports ``gymnasium`` at the top; nothing in the
core imports it. Importing it registers both ids (as ``gym.make("uniplan.bridges.gym_env:
uniplan/Grid-v0", world=...)`` expects), and :func:`register_envs` does so explicitly.

``uniplan/Grid-v0``: any discrete world (``GridWorld`` 2-D or n-D, ``Automaton``), given as
an object or a world spec/path (``world="maze:15x15:seed=3"``). Observation: the state
index, ``Discrete(|X|)``; actions ``Discrete(k)`` (k = 2n for an n-D grid, in the paper's
order v_l, v_r, v_u, v_d); f(x, u) = x + u if free, else x; the episode terminates in the
goal set with reward 1 (0 otherwise). ``info["cell"]`` is the cell ``(x, y)``.

``uniplan/Planar-v0`` and ``uniplan/Spatial-v0`` (one class, :class:`ContinuousEnv`): a
continuous world of any dimension d (object, file or spec such as ``discs:n=4:seed=1`` or
``balls:d=3:n=50:seed=1``). Observation: the position (Box of the world's bounds, y up).
Action ``a`` moves by ``s0 * 2^-m`` in direction ``c(a mod 2d)`` (convention 9),
``m = a // 2d`` for ``m < n_scales`` (``Discrete(2d * n_scales)``); positions stay on the
exact lattice ``x_I + Z^d * s0 * 2^-(n_scales-1)``; a move whose endpoint
(``collision="endpoint"``, the paper's model) or segment (``"segment"``) is not free
leaves the robot in place. Terminates in the open goal ball, reward 1. Rendering draws
the plane of ``render_axes`` through the robot.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from uniplan.bridges.gym_render import (
    FRAME_PIXELS,
    RENDER_MODES,
    HumanRendering,
    check_render_mode,
    mark_robot,
    upscale,
)
from uniplan.checks import check_int
from uniplan.errors import InputError

__all__ = ["GRID_ID", "PLANAR_ID", "SPATIAL_ID", "ContinuousEnv", "GridEnv", "register_envs"]

GRID_ID = "uniplan/Grid-v0"
PLANAR_ID = "uniplan/Planar-v0"
SPATIAL_ID = "uniplan/Spatial-v0"
_METADATA: dict[str, Any] = {"render_modes": list(RENDER_MODES), "render_fps": 8}


def register_envs() -> None:
    """Register ``uniplan/Grid-v0``, ``uniplan/Planar-v0`` and ``uniplan/Spatial-v0`` (the
    last two: :class:`ContinuousEnv`, any d; idempotent). ``import uniplan`` does this as
    soon as gymnasium is imported (:data:`uniplan.GYM_ENVS`)."""
    from uniplan import register_gym_envs

    register_gym_envs(gym)


def _load(world: Any) -> Any:
    if isinstance(world, str):
        from uniplan.loading import load_world

        return load_world(world)
    if hasattr(world, "__fspath__"):
        from uniplan.loading import load_world

        return load_world(str(world))
    return world


class GridEnv(HumanRendering, gym.Env):
    """A discrete world X, U, f with start x_I and goal set X_G as a Gymnasium env.

    Parameters
    ----------
    world : DiscreteWorld or str or path
        The world (or a spec/path for :func:`uniplan.loading.load_world`).
    start : cell or state, optional
        x_I; default the world's ``S`` mark, else a uniformly random non-goal state drawn
        from the environment's seeded ``np_random`` at each reset.
    goal : cell or iterable of cells
        X_G; default the world's ``G`` marks.
    render_mode : {"ansi", "rgb_array"}, optional
    """

    metadata: ClassVar[dict[str, Any]] = _METADATA

    def __init__(
        self, world: Any, start: Any = None, goal: Any = None, render_mode: str | None = None
    ) -> None:
        from uniplan.worlds.problem import Problem

        self.world = _load(world)
        if not hasattr(self.world, "table"):
            raise InputError(
                f"{GRID_ID}: expected a discrete world, got {type(self.world).__name__}"
            )
        goal = goal if goal is not None else getattr(self.world, "goal_cells", None)
        if goal is None:
            raise InputError(f"{GRID_ID}: no goal given and the world has no G mark")
        start = start if start is not None else getattr(self.world, "start_cell", None)
        # Problem validates the cells; with no start we take any state, then draw at reset.
        anchor = start if start is not None else self.world.cell_of(0)
        self.problem = Problem(self.world, anchor, goal)
        self._fixed_start = start is not None
        self._table = np.ascontiguousarray(self.world.table)
        self._candidates = np.flatnonzero(~self.problem.goal_mask)
        if not self._fixed_start and self._candidates.size == 0:
            raise InputError(f"{GRID_ID}: every state is a goal state; no start to draw")
        self.observation_space = spaces.Discrete(int(self.world.n_states))
        self.action_space = spaces.Discrete(int(self.world.n_actions))
        self.render_mode = check_render_mode(render_mode)
        self._window = None
        self.state = int(self.problem.start_state)

    def _info(self) -> dict[str, Any]:
        return {"cell": tuple(int(c) for c in self.world.cell_of(self.state))}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode at x_I and return its observation and info.

        x_I is ``options["start"]`` if given, else the fixed start, else a random non-goal state.

        Returns
        -------
        observation : int
            The start state's index.
        info : dict
            ``{"cell": (x, y)}``.
        """
        super().reset(seed=seed)
        if options and "start" in options:
            self.state = int(self.world.state_of(tuple(options["start"])))
        elif self._fixed_start:
            self.state = int(self.problem.start_state)
        else:
            self.state = int(self.np_random.choice(self._candidates))
        self._show()
        return self.state, self._info()

    def step(self, action: Any):
        """Apply action u: the state becomes f(x, u), or stays x if x + u is blocked.

        Returns
        -------
        observation : int
            The new state's index.
        reward : float
            1.0 if the new state is in X_G, else 0.0.
        terminated : bool
            Whether the new state is in X_G.
        truncated : bool
            Always False (time limits come from the registered ``max_episode_steps``).
        info : dict
            ``{"cell": (x, y)}``.
        """
        if not self.action_space.contains(action):
            raise InputError(
                f"action: expected an int in 0..{self.action_space.n - 1}, got {action!r}"
            )
        self.state = int(self._table[self.state, int(action)])
        terminated = bool(self.problem.goal_mask[self.state])
        self._show()
        return self.state, 1.0 if terminated else 0.0, terminated, False, self._info()

    def render(self):
        """Draw the world per ``render_mode``, or return None if it is None.

        A 2-D grid is drawn as a text map (``.`` free, ``@`` obstacle, ``G`` goal, ``R`` robot;
        ``"ansi"``) or as an RGB image of square cells at least 384 pixels wide with the robot
        as a red disc (``"rgb_array"``; ``"human"`` shows it in a window). Other worlds give
        ``"state i of n"`` or a blank image.
        """
        if self.render_mode is None:
            return None
        if self.render_mode == "human":
            self._show()
            return None
        return self._frame(self.render_mode)

    def _frame(self, mode: str):
        free = getattr(self.world, "free", None)
        if free is None or np.ndim(free) != 2:
            text = f"state {self.state} of {self.world.n_states}"
            return text if mode == "ansi" else np.zeros((64, 64, 3), np.uint8)
        marks = np.where(np.asarray(free, bool), ".", "@").astype("<U1")
        for state in np.flatnonzero(self.problem.goal_mask):
            x, y = self.world.cell_of(int(state))
            marks[y, x] = "G"
        x, y = self.world.cell_of(self.state)
        if mode == "ansi":
            marks[y, x] = "R"
            return "\n".join("".join(row) for row in marks) + "\n"
        colours = {".": (255, 255, 255), "@": (40, 40, 40), "G": (40, 170, 60)}
        image = np.zeros((*marks.shape, 3), dtype=np.uint8)
        for mark, rgb in colours.items():
            image[marks == mark] = rgb
        image, k = upscale(image)
        return mark_robot(image, (y + 0.5) * k - 0.5, (x + 0.5) * k - 0.5)


def _direction(digit: int, d: int) -> np.ndarray:
    """Unit lattice move of a digit (convention 9: 0 -> -x, 1 -> +x, 2k -> +e_k, 2k+1 -> -e_k)."""
    out = np.zeros(d, dtype=np.int64)
    out[digit // 2] = -1 if digit == 0 else (1 if digit == 1 or digit % 2 == 0 else -1)
    return out


class ContinuousEnv(HumanRendering, gym.Env):
    """A continuous world of any dimension d >= 2 with a multi-scale step action set.

    Parameters
    ----------
    world : ContinuousWorld or str or path
        E.g. ``"discs:n=4:seed=1"`` or ``"balls:d=3:n=50:seed=1"``.
    start, goal : d coordinates, optional
        Default the world's ``start``/``goal``; with no start, a uniformly random free
        point of the bounding box is drawn from ``np_random`` at each reset.
    goal_radius : float, optional
        r of the goal ball B_r(x_G); default the world's.
    n_scales : int
        Step sizes s0, s0/2, ..., s0 * 2^-(n_scales-1).
    s0 : float, optional
        Unit step; default half the x-extent of the world's box (convention 6).
    collision : {"endpoint", "segment"}
    render_mode : {"ansi", "rgb_array"}, optional
    render_axes : two distinct axes, optional
        The plane :meth:`render` draws through the robot (default x-y, axes 0 and 1).

    Attributes
    ----------
    problem : ContinuousProblem
        The episode's planning problem: its goal ball (``problem.in_goal``) and collision
        model are the engine's. Before the first reset of a random-start environment its
        start is the goal centre.
    """

    metadata: ClassVar[dict[str, Any]] = _METADATA

    def __init__(self, world: Any, start: Any = None, goal: Any = None,
                 goal_radius: float | None = None, n_scales: int = 6, s0: float | None = None,
                 collision: str = "endpoint", render_mode: str | None = None,
                 render_axes: Any = (0, 1)) -> None:  # fmt: skip
        from uniplan.continuous import ContinuousWorld

        self.world = _load(world)
        if not isinstance(self.world, ContinuousWorld):
            raise InputError(f"world: expected a continuous world, got {type(self.world).__name__}")
        start = start if start is not None else self.world.start
        goal = self.world.require_free(
            goal if goal is not None else self.world.default_goal(), "goal"
        )
        anchor = start if start is not None else goal  # a random start is drawn at reset
        self.problem = self.world.make_problem(
            anchor, goal, goal_radius=goal_radius, collision=collision
        )
        self._compiled = self.problem.compiled  # the world's kernel arrays, built once
        self._fixed_start = None if start is None else self.problem.start
        self.n_scales = check_int(n_scales, "n_scales", low=1, high=40)
        self.d = self.world.d
        self.s0 = float(s0) if s0 is not None else self.world.width / 2.0
        if not self.s0 > 0:
            raise InputError(f"s0: expected a positive step, got {s0}")
        self.h = self.s0 / 2.0 ** (self.n_scales - 1)  # lattice unit
        lo, hi = np.asarray(self.world.lo), np.asarray(self.world.hi)
        self.observation_space = spaces.Box(lo, hi, dtype=np.float64)
        self.action_space = spaces.Discrete(2 * self.d * self.n_scales)
        self.render_mode = check_render_mode(render_mode)
        self._window = None
        self.render_axes = _check_axes(render_axes, self.d)
        self.origin = np.zeros(self.d) if start is None else np.asarray(self._fixed_start, float)
        self.lattice = np.zeros(self.d, dtype=np.int64)

    @property
    def position(self) -> np.ndarray:
        """The robot's position ``origin + lattice * h`` (unclipped)."""
        return self.origin + self.lattice * self.h

    def _obs(self) -> np.ndarray:
        return np.clip(self.position, self.observation_space.low, self.observation_space.high)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode at x_I and return its observation and info.

        x_I is ``options["start"]`` if given, else the fixed start, else a random free point
        outside X_G. The step lattice is reset to x_I.

        Returns
        -------
        observation : numpy.ndarray
            The start position (d floats).
        info : dict
            ``{"position": (x_1, ..., x_d)}``.
        """
        super().reset(seed=seed)
        if options and "start" in options:
            start = tuple(options["start"])
        elif self._fixed_start is not None:
            start = self._fixed_start
        else:
            start = _sample_free(self.problem, self._compiled, self.np_random)
        self.problem = dataclasses.replace(self.problem, start=start)  # validates the start
        self.origin = np.asarray(self.problem.start, float)
        self.lattice = np.zeros(self.d, dtype=np.int64)
        self._show()
        return self._obs(), {"position": tuple(self.position.tolist())}

    def step(self, action: Any):
        """Move by ``s0 * 2^-(action // 2d)`` in direction ``c(action % 2d)``, if allowed.

        A move whose endpoint (or segment, per ``collision``) is not free leaves the robot in
        place.

        Returns
        -------
        observation : numpy.ndarray
            The new position, clipped to the bounding box.
        reward : float
            1.0 if the new position is in X_G, else 0.0.
        terminated : bool
            Whether the new position is in the open goal ball X_G.
        truncated : bool
            Always False (time limits come from the registered ``max_episode_steps``).
        info : dict
            ``{"position": (x_1, ..., x_d)}``, unclipped.
        """
        from uniplan.continuous.collision import move_allowed

        if not self.action_space.contains(action):
            raise InputError(
                f"action: expected an int in 0..{self.action_space.n - 1}, got {action!r}"
            )
        digit, scale = int(action) % (2 * self.d), int(action) // (2 * self.d)
        moved = self.lattice + _direction(digit, self.d) * (1 << (self.n_scales - 1 - scale))
        target = self.origin + moved * self.h
        if move_allowed(self._compiled, self.position, target, self.problem.collision):
            self.lattice = moved
        terminated = bool(self.problem.in_goal(tuple(self.position.tolist())))
        info = {"position": tuple(self.position.tolist())}
        self._show()
        return self._obs(), 1.0 if terminated else 0.0, terminated, False, info

    def render(self):
        """Draw the plane of :attr:`render_axes` through the robot, or None without a mode.

        ``"ansi"``: a 24 x 48 text raster (``@`` obstacle, ``.`` free, ``G`` goal, ``R``
        robot), first axis to the right, second upwards; ``"rgb_array"``: a 384 x 384 RGB
        image of the same classes with the robot as a red disc; ``"human"``: that image in
        a window.
        """
        if self.render_mode is None:
            return None
        if self.render_mode == "human":
            self._show()
            return None
        return self._frame(self.render_mode)

    def _frame(self, mode: str):
        if mode == "ansi":
            image = np.array(["@", ".", "G", "R"])[self._slice(24, 48)]
            return "\n".join("".join(row) for row in image) + "\n"
        palette = np.array([[40, 40, 40], [255, 255, 255], [40, 170, 60]], np.uint8)
        half = FRAME_PIXELS // 2  # sampled at half the resolution, shown at 2 x 2 pixels
        classes, (row, col) = self._slice(half, half, robot=False)
        image, k = upscale(palette[classes])
        return mark_robot(image, (row + 0.5) * k - 0.5, (col + 0.5) * k - 0.5)

    def _slice(self, rows: int, cols: int, robot: bool = True):
        """rows x cols classes (row 0 at the top): 0 obstacle, 1 free, 2 goal, 3 robot
        (``robot=False``: no robot class; returns the classes and the robot's (row, col))."""
        i, j = self.render_axes
        lo, hi, here = np.asarray(self.world.lo), np.asarray(self.world.hi), self.position
        us = lo[i] + (np.arange(cols) + 0.5) * (hi[i] - lo[i]) / cols
        vs = hi[j] - (np.arange(rows) + 0.5) * (hi[j] - lo[j]) / rows
        points = np.repeat(here[None, :], rows * cols, axis=0)
        points[:, i] = np.tile(us, rows)
        points[:, j] = np.repeat(vs, cols)
        free = self.world.points_free(points)
        goal = ((points - np.asarray(self.problem.goal)) ** 2).sum(axis=1) < (
            self.problem.goal_radius**2
        )
        image = np.where(free & goal, 2, free.astype(np.uint8)).astype(np.uint8)
        image = image.reshape(rows, cols)
        c = int((here[i] - lo[i]) / (hi[i] - lo[i]) * cols)
        r = int((hi[j] - here[j]) / (hi[j] - lo[j]) * rows)
        r, c = min(max(r, 0), rows - 1), min(max(c, 0), cols - 1)
        if not robot:
            return image, (r, c)
        image[r, c] = 3
        return image


def _check_axes(axes: Any, d: int) -> tuple[int, int]:
    """Two distinct axes in 0..d-1, or a one-line InputError."""
    try:
        first, second = axes
    except (TypeError, ValueError):
        raise InputError(f"render_axes: expected two axes, got {axes!r}") from None
    pair = tuple(check_int(a, "render_axes", low=0, high=d - 1) for a in (first, second))
    if pair[0] == pair[1]:
        raise InputError(f"render_axes: expected two distinct axes, got {axes!r}")
    return pair


def _sample_free(problem: Any, compiled: Any, rng: np.random.Generator, tries=100_000) -> tuple:
    """A uniformly random free point of the box (rejection sampling), not in X_G."""
    from uniplan.continuous.collision import point_free

    lo, hi = problem.world.lo, problem.world.hi
    for _ in range(tries):
        point = tuple(float(rng.uniform(a, b)) for a, b in zip(lo, hi, strict=True))
        if point_free(compiled, point) and not problem.in_goal(point):
            return point
    raise InputError(f"no free start point found in {tries} uniform samples")


register_envs()
