"""Continuous worlds of any dimension d >= 2: a box minus balls, boxes, voxels (polygons in 2-D).

The state space X of the paper (Section 4, "any finite dimensional state space" in its
conclusion) is the bounding box minus the closed obstacles; the robot's free set is
int X: a point is free when it lies strictly inside the box and outside every closed
obstacle (convention 9 of docs/conventions.md). The plane is the case d = 2: its discs,
rectangles and polygons are 2-D balls, boxes and polygons (``discs`` and ``rects`` are
the 2-D names). Overlapping or degenerate (zero-radius, zero-width) shapes are accepted.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from uniplan._repr import FigureRepr
from uniplan.continuous.numbers import check_coordinate, check_length, check_radius, check_vector
from uniplan.continuous.voxels import VoxelGrid
from uniplan.errors import InputError

__all__ = ["ContinuousWorld", "VoxelGrid"]

MAX_DIMENSION = 32


def _rows(items, width: int, what: str) -> tuple[tuple[float, ...], ...]:
    try:
        items = tuple(items)
    except TypeError:
        raise InputError(f"{what}: expected a list of obstacles, got {items!r}") from None
    return tuple(check_vector(item, width, f"{what}[{k}]") for k, item in enumerate(items))


def _check_bounds(bounds) -> tuple[int, tuple[float, ...]]:
    try:
        values = tuple(bounds)
    except TypeError:
        raise InputError(f"bounds: expected [lo_1..lo_d, hi_1..hi_d], got {bounds!r}") from None
    if len(values) < 4 or len(values) % 2:
        raise InputError(
            f"bounds: expected 2d numbers [lo_1..lo_d, hi_1..hi_d] with d >= 2, got {len(values)}"
        )
    d = len(values) // 2
    if d > MAX_DIMENSION:
        raise InputError(f"bounds: dimension {d} exceeds the limit {MAX_DIMENSION}")
    values = check_vector(values, 2 * d, "bounds")
    for k in range(d):
        lo, hi = values[k], values[d + k]
        if not lo < hi:
            raise InputError(f"bounds: expected lo < hi on axis {k}, got {lo} >= {hi}")
        check_length(hi - lo, f"bounds (extent on axis {k})")
    return d, values


def squared_distance(point, centre) -> float:
    """sum_k (x_k - c_k)^2 added left to right, as the kernels add it (not ``sum``, which
    compensates its rounding from Python 3.12 on), so both agree on every boundary."""
    s = 0.0
    for x, c in zip(point, centre, strict=True):
        s += (x - c) * (x - c)
    return s


def _point_in_polygon(x: float, y: float, poly) -> bool:
    """Closed point-in-polygon test (even-odd rule; boundary points count as inside)."""
    inside = False
    n = len(poly)
    for k in range(n):
        x0, y0 = poly[k]
        x1, y1 = poly[(k + 1) % n]
        cross = (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)
        if cross == 0 and min(x0, x1) <= x <= max(x0, x1) and min(y0, y1) <= y <= max(y0, y1):
            return True
        if (y0 > y) != (y1 > y):
            x_cross = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if x < x_cross:
                inside = not inside
    return inside


@dataclass(frozen=True)
class ContinuousWorld(FigureRepr):
    """A compact environment X in R^d: a box minus closed obstacles.

    Parameters
    ----------
    bounds : sequence of 2d floats
        ``[lo_1, ..., lo_d, hi_1, ..., hi_d]``; d = len(bounds) / 2 >= 2.
    balls : sequence of (c_1, ..., c_d, r)
        Closed balls, r >= 0 (the discs of a 2-D world).
    boxes : sequence of (lo_1, ..., lo_d, hi_1, ..., hi_d)
        Closed axis-aligned boxes, lo_k <= hi_k (the rectangles of a 2-D world).
    polygons : sequence of sequences of (x, y)
        Closed simple polygons (d = 2 only).
    voxels : VoxelGrid, optional
        Closed blocked voxels of an occupancy array.
    start, goal : d coordinates, optional
        Default x_I and goal centre x_G.
    goal_radius : float, optional
        Default radius r of the open goal ball B_r(x_G).
    name : str
        A label (the spec or the file the world came from).
    """

    bounds: tuple[float, ...]
    balls: tuple[tuple[float, ...], ...] = ()
    boxes: tuple[tuple[float, ...], ...] = ()
    polygons: tuple = ()
    voxels: VoxelGrid | None = None
    start: tuple[float, ...] | None = None
    goal: tuple[float, ...] | None = None
    goal_radius: float | None = None
    name: str = field(default="continuous", compare=False)

    family = "continuous"

    def __post_init__(self) -> None:
        d, bounds = _check_bounds(self.bounds)
        object.__setattr__(self, "bounds", bounds)
        balls = _rows(self.balls, d + 1, "balls")
        for k, ball in enumerate(balls):
            check_length(ball[-1], f"balls[{k}] (radius)", zero=True)
        boxes = _rows(self.boxes, 2 * d, "boxes")
        for k, box in enumerate(boxes):
            for a in range(d):
                if not box[a] <= box[d + a]:
                    raise InputError(f"boxes[{k}]: expected lo <= hi on axis {a}, got {box}")
        object.__setattr__(self, "balls", balls)
        object.__setattr__(self, "boxes", boxes)
        self._set_polygons(d)
        if self.voxels is not None and not isinstance(self.voxels, VoxelGrid):
            raise InputError(f"voxels: expected a VoxelGrid, got {type(self.voxels).__name__}")
        if self.voxels is not None and self.voxels.d != d:
            raise InputError(f"voxels: expected a {d}-dimensional grid, got {self.voxels.d}")
        for key in ("start", "goal"):
            value = getattr(self, key)
            if value is not None:
                object.__setattr__(self, key, self.require_free(value, key))
        if self.goal_radius is not None:
            object.__setattr__(self, "goal_radius", check_radius(self.goal_radius))

    def _set_polygons(self, d: int) -> None:
        if not self.polygons:
            object.__setattr__(self, "polygons", ())
            return
        if d != 2:
            raise InputError(f"polygons: a polygon needs a 2-D world, this world has d = {d}")
        polys = []
        for k, poly in enumerate(self.polygons):
            verts = _rows(poly, 2, f"polygons[{k}]")
            if len(verts) < 3:
                raise InputError(f"polygons[{k}]: expected at least 3 vertices, got {len(verts)}")
            polys.append(verts)
        object.__setattr__(self, "polygons", tuple(polys))

    def parse_place(self, text: str, what: str = "point") -> tuple[float, ...]:
        """A point from text ``"x1,x2,...,xd"`` (d finite reals)."""
        parts = str(text).split(",")
        if len(parts) != self.d:
            raise InputError(f"{what} {text!r}: expected {self.d} coordinates, got {len(parts)}")
        try:
            values = [float(p) for p in parts]
        except ValueError:
            raise InputError(
                f"{what} {text!r}: expected {self.d} reals 'x1,...,x{self.d}'"
            ) from None
        return tuple(check_coordinate(v, what) for v in values)

    def info(self) -> dict:
        """A JSON-ready description: name, kind, dimension, the file keys, obstacle counts."""
        out = {"name": self.name, "kind": "continuous", "dimension": self.d, **self.to_dict()}
        if self.voxels is not None:
            out["voxels"] = {k: v for k, v in out["voxels"].items() if k != "blocked"}
            out["voxels"]["n_blocked"] = self.voxels.n_blocked
        ext = list(self.extents)
        return {
            **out,
            "extents": ext,
            "width": ext[0],
            "height": ext[1],
            "n_obstacles": self.n_obstacles,
        }

    # -- geometry --------------------------------------------------------------------
    @property
    def d(self) -> int:
        """The dimension d of the world."""
        return len(self.bounds) // 2

    @property
    def lo(self) -> tuple[float, ...]:
        """Lower corner of the bounding box."""
        return self.bounds[: self.d]

    @property
    def hi(self) -> tuple[float, ...]:
        """Upper corner of the bounding box."""
        return self.bounds[self.d :]

    @property
    def extents(self) -> tuple[float, ...]:
        """Side lengths hi_k - lo_k of the bounding box."""
        return tuple(h - lo for lo, h in zip(self.lo, self.hi, strict=True))

    @property
    def width(self) -> float:
        """Extent along x (the default unit step s0 is half of it)."""
        return self.extents[0]

    @property
    def height(self) -> float:
        """Extent along y."""
        return self.extents[1]

    @property
    def discs(self) -> tuple[tuple[float, ...], ...]:
        """The balls (a 2-D world's discs (cx, cy, r))."""
        return self.balls

    @property
    def rects(self) -> tuple[tuple[float, ...], ...]:
        """The boxes (a 2-D world's rectangles (x0, y0, x1, y1))."""
        return self.boxes

    @property
    def n_obstacles(self) -> int:
        """Number of balls, boxes, polygons and blocked voxels."""
        nv = 0 if self.voxels is None else self.voxels.n_blocked
        return len(self.balls) + len(self.boxes) + len(self.polygons) + nv

    def inside_box(self, point) -> bool:
        """True if the point lies strictly inside the bounding box."""
        return all(lo < x < h for lo, x, h in zip(self.lo, point, self.hi, strict=True))

    def obstacle_at(self, point) -> str | None:
        """Name of the first closed obstacle containing the point ("balls[3]"; in 2-D
        "discs[3]", "rects[0]"), else None."""
        d = self.d
        names = ("discs", "rects") if d == 2 else ("balls", "boxes")
        for k, ball in enumerate(self.balls):
            if squared_distance(point, ball[:d]) <= ball[d] * ball[d]:
                return f"{names[0]}[{k}]"
        for k, box in enumerate(self.boxes):
            if all(box[a] <= point[a] <= box[d + a] for a in range(d)):
                return f"{names[1]}[{k}]"
        for k, poly in enumerate(self.polygons):
            if _point_in_polygon(point[0], point[1], poly):
                return f"polygons[{k}]"
        if self.voxels is not None:
            hit = self.voxels.voxel_at(point)
            if hit is not None:
                return f"voxels{list(hit)}"
        return None

    def is_free(self, point) -> bool:
        """True if the point is in int X (inside the box and outside every obstacle)."""
        return self.inside_box(point) and self.obstacle_at(point) is None

    def require_free(self, point, what: str) -> tuple[float, ...]:
        """Return the point as a tuple if free, else raise InputError naming why."""
        point = check_vector(point, self.d, what)
        if not self.inside_box(point):
            raise InputError(
                f"{self.name}: {what} {list(point)}: expected a point strictly inside the box "
                f"{list(self.bounds)}"
            )
        hit = self.obstacle_at(point)
        if hit is not None:
            raise InputError(f"{self.name}: {what} {list(point)}: lies inside obstacle {hit}")
        return point

    def default_start(self) -> tuple[float, ...]:
        """The file's start, else lo + extent/20 on every axis but y (hi - extent/20)."""
        if self.start is not None:
            return self.start
        ext = self.extents
        out = [lo + e / 20 for lo, e in zip(self.lo, ext, strict=True)]
        out[1] = self.hi[1] - ext[1] / 20
        return tuple(out)

    def default_goal(self) -> tuple[float, ...]:
        """The file's goal, else hi - extent/10 on every axis but y (lo + extent/10)."""
        if self.goal is not None:
            return self.goal
        ext = self.extents
        out = [h - e / 10 for h, e in zip(self.hi, ext, strict=True)]
        out[1] = self.lo[1] + ext[1] / 10
        return tuple(out)

    def default_goal_radius(self) -> float:
        """The file's goal radius, else the smallest extent / 20."""
        return self.goal_radius if self.goal_radius is not None else min(self.extents) / 20

    # -- files -----------------------------------------------------------------------
    @classmethod
    def from_file(cls, path) -> ContinuousWorld:
        """Load a world from a .json or .toml file (see :mod:`uniplan.continuous.io`)."""
        from uniplan.continuous.io import read_world_file

        return read_world_file(path)

    def to_file(self, path) -> None:
        """Save the world as .json or .toml (by the file's suffix)."""
        from uniplan.continuous.io import write_world_file

        write_world_file(self, path)

    def to_dict(self) -> dict:
        """The world in the file schema of docs/conventions.md (interfaces; a 2-D world
        with the planar names ``discs``, ``rects``, ``polygons``)."""
        names = ("discs", "rects") if self.d == 2 else ("balls", "boxes")
        out: dict = {
            "bounds": list(self.bounds),
            names[0]: [list(b) for b in self.balls],
            names[1]: [list(b) for b in self.boxes],
        }
        if self.d == 2:
            out["polygons"] = [[list(v) for v in p] for p in self.polygons]
        if self.voxels is not None:
            out["voxels"] = self.voxels.to_dict()
        for key in ("start", "goal"):
            if getattr(self, key) is not None:
                out[key] = list(getattr(self, key))
        if self.goal_radius is not None:
            out["goal_radius"] = self.goal_radius
        return out

    def make_problem(self, start=None, goal=None, *, goal_radius=None, collision=None):
        """The planning problem P = (X, U, f, x_I, X_G) on this world."""
        from uniplan.continuous.problem import ContinuousProblem

        return ContinuousProblem(
            self, start, goal, goal_radius=goal_radius, collision=collision or "endpoint"
        )

    def points_free(self, points: np.ndarray) -> np.ndarray:
        """Vectorised :meth:`is_free` over (n, d) points, by the engine's kernels (bool)."""
        from uniplan.continuous.geometry import compile_world, free_mask

        return free_mask(compile_world(self), np.asarray(points, dtype=np.float64))
