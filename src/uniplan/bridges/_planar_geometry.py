"""The free set int X and the goal set of a planar world, as the bridges need them.

A thin layer over :class:`uniplan.planar.PlanarWorld`: point and move tests (the
endpoint model of the paper, or the whole segment), the goal ball
X_G = B_r(x_G) ∩ int X, uniform free samples and a small raster for rendering.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.errors import InputError

COLLISIONS = ("endpoint", "segment")


@dataclass(frozen=True)
class PlanarGeometry:
    """Free-set, move and goal tests of one planar problem."""

    world: Any
    goal: tuple[float, float]
    goal_radius: float
    collision: str

    @classmethod
    def of(cls, world: Any, goal: Any = None, goal_radius: Any = None, collision="endpoint"):
        """Resolve defaults from the world and validate (goal free, r > 0, collision)."""
        if not hasattr(world, "is_free") or not hasattr(world, "bounds"):
            raise InputError(f"expected a planar world, got {type(world).__name__}")
        if collision not in COLLISIONS:
            raise InputError(f"collision: expected 'endpoint' or 'segment', got {collision!r}")
        goal = world.require_free(goal if goal is not None else world.default_goal(), "goal")
        r = float(goal_radius if goal_radius is not None else world.default_goal_radius())
        if not (math.isfinite(r) and r > 0):
            raise InputError(f"goal_radius: expected a radius > 0, got {goal_radius}")
        return cls(world, (float(goal[0]), float(goal[1])), r, collision)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return tuple(float(b) for b in self.world.bounds)

    def check_start(self, start: Any) -> tuple[float, float]:
        point = self.world.require_free(start, "start")
        return float(point[0]), float(point[1])

    def is_free(self, point: Any) -> bool:
        return bool(self.world.is_free((float(point[0]), float(point[1]))))

    def move_allowed(self, source: Any, target: Any) -> bool:
        """f(x, u) = x + u is allowed: the endpoint (or the whole segment) is free."""
        if self.collision == "endpoint":
            return self.is_free(target)
        return self.segment_free(source, target)

    def segment_free(self, source: Any, target: Any) -> bool:
        from uniplan.planar import segment_is_free

        return bool(segment_is_free(self.world, tuple(source), tuple(target)))

    def in_goal(self, point: Any) -> bool:
        """x in X_G = B_r(x_G) ∩ int X (the open ball)."""
        dx, dy = float(point[0]) - self.goal[0], float(point[1]) - self.goal[1]
        return dx * dx + dy * dy < self.goal_radius**2 and self.is_free(point)

    def sample_free(self, rng: np.random.Generator, tries: int = 100_000) -> tuple[float, float]:
        """A uniformly random free point of the box (rejection sampling), not in X_G."""
        xmin, ymin, xmax, ymax = self.bounds
        for _ in range(tries):
            point = (float(rng.uniform(xmin, xmax)), float(rng.uniform(ymin, ymax)))
            if self.is_free(point) and not self.in_goal(point):
                return point
        raise InputError(f"no free start point found in {tries} uniform samples")

    def raster(self, n: int, robot: Any) -> np.ndarray:
        """An n x n image (row 0 at the top): 0 obstacle, 1 free, 2 goal, 3 robot."""
        xmin, ymin, xmax, ymax = self.bounds
        xs = xmin + (np.arange(n) + 0.5) * (xmax - xmin) / n
        ys = ymax - (np.arange(n) + 0.5) * (ymax - ymin) / n
        image = np.zeros((n, n), dtype=np.uint8)
        for i, y in enumerate(ys):
            for j, x in enumerate(xs):
                image[i, j] = 2 if self.in_goal((x, y)) else int(self.is_free((x, y)))
        j = int((float(robot[0]) - xmin) / (xmax - xmin) * n)
        i = int((ymax - float(robot[1])) / (ymax - ymin) * n)
        image[min(max(i, 0), n - 1), min(max(j, 0), n - 1)] = 3
        return image
