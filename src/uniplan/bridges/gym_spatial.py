"""A d-dimensional continuous world as a Gymnasium environment: ``uniplan/Spatial-v0``.

Observation: the position (a ``Box`` of the world's bounds, d floats). Action
``a = 2d * scale + digit``: move by ``s0 * 2^-scale`` in the direction of ``digit``
(convention 9: 0 -> -x, 1 -> +x, 2k -> +e_k, 2k+1 -> -e_k). The move is the engine's
(endpoint or segment collision); reward 1 and termination in the goal ball X_G.
Rendering (``render_mode="ansi"`` or ``"rgb_array"``) draws the plane of two chosen axes
through the robot's position: the slice of the world a d-dimensional robot stands in.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from uniplan.errors import InputError

__all__ = ["SPATIAL_ID", "SpatialEnv", "register_spatial_env"]

SPATIAL_ID = "uniplan/Spatial-v0"


def register_spatial_env() -> None:
    """Register ``uniplan/Spatial-v0`` (idempotent)."""
    if SPATIAL_ID not in gym.registry:
        gym.register(
            id=SPATIAL_ID, entry_point="uniplan.bridges.gym_spatial:SpatialEnv",
            max_episode_steps=100_000,
        )  # fmt: skip


def _direction(digit: int, d: int) -> np.ndarray:
    out = np.zeros(d, dtype=np.int64)
    sign = -1 if digit == 0 else (1 if digit == 1 or digit % 2 == 0 else -1)
    out[digit // 2] = sign
    return out


class SpatialEnv(gym.Env):
    """A world of any dimension d >= 2 with a multi-scale step action set.

    Parameters
    ----------
    world : SpatialWorld or str or path
        E.g. ``"balls:d=3:n=50:seed=1"``.
    start, goal : d coordinates, optional
        Default the world's (its corner defaults).
    goal_radius : float, optional
    n_scales : int
        Step sizes s0, s0/2, ..., s0 * 2^-(n_scales-1).
    s0 : float, optional
        Unit step; default half the x-extent.
    collision : {"endpoint", "segment"}
    render_mode : {"ansi", "rgb_array"}, optional
    render_axes : two distinct axes, optional
        The plane :meth:`render` draws (default the x-y plane, axes 0 and 1).
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["ansi", "rgb_array"], "render_fps": 8}

    def __init__(self, world, start=None, goal=None, goal_radius=None, n_scales: int = 6,
                 s0=None, collision: str = "endpoint", render_mode: str | None = None,
                 render_axes=(0, 1)) -> None:  # fmt: skip
        from uniplan.loading import load_world

        self.world = load_world(str(world)) if isinstance(world, str) else world
        if not hasattr(self.world, "d"):
            raise InputError(
                f"world: expected a d-dimensional world, got {type(self.world).__name__}"
            )
        self.problem = self.world.make_problem(
            start, goal, goal_radius=goal_radius, collision=collision
        )
        self._geo = self.problem.compiled
        if not 1 <= int(n_scales) <= 40:
            raise InputError(f"n_scales: expected 1..40, got {n_scales}")
        self.n_scales = int(n_scales)
        self.s0 = float(s0) if s0 is not None else self.world.width / 2.0
        if not self.s0 > 0:
            raise InputError(f"s0: expected a positive step, got {s0}")
        self.d = self.world.d
        self.h = self.s0 / 2.0 ** (self.n_scales - 1)
        lo, hi = np.asarray(self.world.lo), np.asarray(self.world.hi)
        self.observation_space = spaces.Box(lo, hi, dtype=np.float64)
        self.action_space = spaces.Discrete(2 * self.d * self.n_scales)
        self.origin = np.asarray(self.problem.start, float)
        self.lattice = np.zeros(self.d, dtype=np.int64)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InputError(f"render_mode: expected 'ansi' or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.render_axes = _check_axes(render_axes, self.d)

    @property
    def position(self) -> np.ndarray:
        """The robot's position ``origin + lattice * h``."""
        return self.origin + self.lattice * self.h

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start at x_I (``options["start"]`` if given); returns (observation, info)."""
        super().reset(seed=seed)
        if options and "start" in options:
            self.problem = dataclasses.replace(self.problem, start=tuple(options["start"]))
        self.origin = np.asarray(self.problem.start, float)
        self.lattice = np.zeros(self.d, dtype=np.int64)
        return self.position.copy(), {"position": tuple(self.position.tolist())}

    def step(self, action: Any):
        """Move by ``s0 * 2^-(action // 2d)`` in direction ``action % 2d`` if allowed."""
        from uniplan.spatial.collision import move_allowed

        if not self.action_space.contains(action):
            raise InputError(
                f"action: expected an int in 0..{self.action_space.n - 1}, got {action!r}"
            )
        digit, scale = int(action) % (2 * self.d), int(action) // (2 * self.d)
        moved = self.lattice + _direction(digit, self.d) * (1 << (self.n_scales - 1 - scale))
        target = self.origin + moved * self.h
        if move_allowed(self._geo, self.position, target, self.problem.collision):
            self.lattice = moved
        terminated = bool(self.problem.in_goal(tuple(self.position.tolist())))
        info = {"position": tuple(self.position.tolist())}
        return self.position.copy(), 1.0 if terminated else 0.0, terminated, False, info

    def render(self):
        """Draw the plane of :attr:`render_axes` through the robot, or None without a mode.

        ``"ansi"``: a 24 x 48 text raster (``@`` obstacle, ``.`` free, ``G`` goal, ``R``
        robot), first axis to the right, second upwards; ``"rgb_array"``: a 96 x 96 RGB
        image of the same four classes.
        """
        if self.render_mode is None:
            return None
        if self.render_mode == "ansi":
            image = np.array(["@", ".", "G", "R"])[self._slice(24, 48)]
            return "\n".join("".join(row) for row in image) + "\n"
        palette = np.array([[40, 40, 40], [255, 255, 255], [40, 170, 60], [220, 40, 40]], np.uint8)
        return palette[self._slice(96, 96)]

    def _slice(self, rows: int, cols: int) -> np.ndarray:
        """rows x cols classes (row 0 at the top): 0 obstacle, 1 free, 2 goal, 3 robot."""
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
        image[min(max(r, 0), rows - 1), min(max(c, 0), cols - 1)] = 3
        return image


def _check_axes(axes: Any, d: int) -> tuple[int, int]:
    """Two distinct axes in 0..d-1, or a one-line InputError."""
    from uniplan.checks import check_int

    try:
        first, second = axes
    except (TypeError, ValueError):
        raise InputError(f"render_axes: expected two axes, got {axes!r}") from None
    pair = tuple(check_int(a, "render_axes", low=0, high=d - 1) for a in (first, second))
    if pair[0] == pair[1]:
        raise InputError(f"render_axes: expected two distinct axes, got {axes!r}")
    return pair


register_spatial_env()
