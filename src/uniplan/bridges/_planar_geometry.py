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
        """The closed segment source -> target misses every closed obstacle (exact).

        ``source`` is the robot's (free) position, so a segment meets a rectangle or a
        polygon exactly when it meets its boundary (or ends inside: ``target`` not free).
        """
        if not self.is_free(target):
            return False
        a = (float(source[0]), float(source[1]))
        b = (float(target[0]), float(target[1]))
        return (
            not any(_disc_meets(d, a, b) for d in self.world.discs)
            and not any(_rect_meets(r, a, b) for r in self.world.rects)
            and not any(_polygon_meets(p, a, b) for p in self.world.polygons)
        )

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

    def raster(self, rows: int, cols: int, robot: Any) -> np.ndarray:
        """A rows x cols image (row 0 at the top): 0 obstacle, 1 free, 2 goal, 3 robot."""
        xmin, ymin, xmax, ymax = self.bounds
        xs = xmin + (np.arange(cols) + 0.5) * (xmax - xmin) / cols
        ys = ymax - (np.arange(rows) + 0.5) * (ymax - ymin) / rows
        image = np.zeros((rows, cols), dtype=np.uint8)
        for i, y in enumerate(ys):
            for j, x in enumerate(xs):
                image[i, j] = 2 if self.in_goal((x, y)) else int(self.is_free((x, y)))
        j = int((float(robot[0]) - xmin) / (xmax - xmin) * cols)
        i = int((ymax - float(robot[1])) / (ymax - ymin) * rows)
        image[min(max(i, 0), rows - 1), min(max(j, 0), cols - 1)] = 3
        return image


def _disc_meets(disc: Any, a: tuple, b: tuple) -> bool:
    cx, cy, r = disc
    dx, dy = b[0] - a[0], b[1] - a[1]
    norm = dx * dx + dy * dy
    t = 0.0 if norm == 0 else min(1.0, max(0.0, ((cx - a[0]) * dx + (cy - a[1]) * dy) / norm))
    qx, qy = a[0] + t * dx - cx, a[1] + t * dy - cy
    return qx * qx + qy * qy <= r * r


def _rect_meets(rect: Any, a: tuple, b: tuple) -> bool:
    x0, y0, x1, y1 = rect
    corners = ((x0, y0), (x1, y0), (x1, y1), (x0, y1))
    return any(_segments_meet(a, b, corners[k], corners[(k + 1) % 4]) for k in range(4))


def _polygon_meets(poly: Any, a: tuple, b: tuple) -> bool:
    n = len(poly)
    return any(_segments_meet(a, b, poly[k], poly[(k + 1) % n]) for k in range(n))


def _orient(p: tuple, q: tuple, r: tuple) -> int:
    v = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    return (v > 0) - (v < 0)


def _between(p: tuple, q: tuple, r: tuple) -> bool:
    return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])


def _segments_meet(a: tuple, b: tuple, c: tuple, d: tuple) -> bool:
    """The closed segments ab and cd share a point."""
    o1, o2, o3, o4 = _orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)
    if o1 != o2 and o3 != o4:
        return True
    return (
        (o1 == 0 and _between(a, b, c))
        or (o2 == 0 and _between(a, b, d))
        or (o3 == 0 and _between(c, d, a))
        or (o4 == 0 and _between(c, d, b))
    )
