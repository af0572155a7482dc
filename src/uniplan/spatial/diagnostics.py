"""Discretization diagnostics in d dimensions (paper Section 4.1, generalised).

X_grid(x_I, m) = int X ∩ (x_I + s0 * 2^-m Z^d) is the lattice the robot explores while
it moves with steps s0 * 2^-m. It is connected when any two of its points are joined by
unit lattice moves inside it (face neighbours: 2d of them). :func:`sufficient_depth`
finds the smallest m from which (up to m_max) every grid is connected and meets the goal
ball, as :func:`uniplan.planar.diagnostics.sufficient_depth` does in the plane. As there,
connectivity is the endpoint model's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uniplan.checks import check_int
from uniplan.errors import InputError
from uniplan.planar.diagnostics import depth_table, reachability_checks
from uniplan.spatial.geometry import compile_world, free_mask
from uniplan.spatial.world import SpatialWorld

__all__ = ["SpatialGrid", "connectivity_report", "diagnose", "sufficient_depth", "x_grid"]

MAX_GRID_POINTS = 1 << 24
_REPORT_POINTS = 1 << 21


@dataclass(frozen=True)
class SpatialGrid:
    """X_grid(x_I, m): ``free[c]`` for the lattice point x_I + spacing * (c + first)."""

    origin: tuple[float, ...]
    depth: int
    spacing: float
    first: tuple[int, ...]
    free: np.ndarray
    labels: np.ndarray
    n_components: int
    start_index: tuple[int, ...]

    def points(self) -> np.ndarray:
        """Coordinates (k, d) of the free grid points."""
        idx = np.argwhere(self.free)
        return np.asarray(self.origin) + (idx + np.asarray(self.first)) * self.spacing

    @property
    def connected(self) -> bool:
        """True if X_grid has exactly one connected component."""
        return self.n_components == 1

    def goal_mask(self, goal, radius: float) -> np.ndarray:
        """Free grid points in the open ball B_r(x_G)."""
        sq = np.zeros(self.free.shape)
        for k, n in enumerate(self.free.shape):
            shape = [1] * self.free.ndim
            shape[k] = n
            xs = self.origin[k] + (np.arange(n) + self.first[k]) * self.spacing
            sq = sq + ((xs - goal[k]) ** 2).reshape(shape)
        return self.free & (sq < radius * radius)

    def meets_goal(self, goal, radius: float) -> bool:
        """True if X_grid ∩ B_r(x_G) is non-empty."""
        return bool(self.goal_mask(goal, radius).any())

    def start_reaches_goal(self, goal, radius: float) -> bool:
        """True if the start's component contains a goal point."""
        label = self.labels[self.start_index]
        return bool(label and (self.labels[self.goal_mask(goal, radius)] == label).any())


def x_grid(world: SpatialWorld, start, m: int, s0: float | None = None) -> SpatialGrid:
    """Build X_grid(x_I, m) with spacing s0 * 2^-m (s0 defaults to half the x-extent)."""
    from scipy import ndimage

    start = world.require_free(start, "start")
    m = check_int(m, "m", low=0)
    spacing = math.ldexp(world.width / 2 if s0 is None else float(s0), -m)
    first = [math.floor((lo - x) / spacing) for lo, x in zip(world.lo, start, strict=True)]
    last = [math.ceil((hi - x) / spacing) for hi, x in zip(world.hi, start, strict=True)]
    shape = tuple(b - a + 1 for a, b in zip(first, last, strict=True))
    if math.prod(shape) > MAX_GRID_POINTS:
        raise InputError(f"m = {m}: grid of {math.prod(shape):,} points exceeds 2^24")
    axes = [x + (np.arange(n) + a) * spacing for x, n, a in zip(start, shape, first, strict=True)]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, world.d)
    free = free_mask(compile_world(world), pts).reshape(shape)
    structure = ndimage.generate_binary_structure(world.d, 1)  # face neighbours
    labels, count = ndimage.label(free, structure=structure)
    index = tuple(-a for a in first)
    return SpatialGrid(start, m, spacing, tuple(first), free, labels, int(count), index)


def sufficient_depth(world, starts, goal, radius, m_max: int = 6, s0=None) -> dict:
    """Smallest m such that for all m' in [m, m_max] and all starts X_grid(x_I, m') is
    connected and meets B_r(x_G) (an empirical sufficient scaling factor, or None).

    Returns ``{"depth": m or None, "m_max": m_max, "table": [...]}`` (one row per m and
    start: "m", "connected", "meets_goal", "reaches_goal", "components").
    """
    return depth_table(lambda x_i, m: x_grid(world, x_i, m, s0), starts, goal, radius, m_max)


def connectivity_report(problem, m: int | None = None) -> dict:
    """Flood fill of a fine X_grid(x_I, m): does the start's component meet the goal ball?

    ``m`` defaults to the finest depth whose grid has at most about 2^21 points.
    Returns ``{"m", "spacing", "reachable", "components"}``.
    """
    world = problem.world
    if m is None:
        per_axis = _REPORT_POINTS ** (1 / world.d)
        side = max(world.extents) / (world.width / 2)
        m = max(0, math.floor(math.log2(per_axis / side)))
    g = x_grid(world, problem.start, m)
    return {
        "m": m,
        "spacing": g.spacing,
        "reachable": g.start_reaches_goal(problem.goal, problem.goal_radius),
        "components": g.n_components,
    }


def diagnose(problem, plan=None) -> dict:
    """The planar checks in d dimensions: the reachability warning and the fixed lattice."""

    def grid_of(x_i, m, s0):
        return x_grid(problem.world, x_i, m, s0=s0)

    return reachability_checks(problem, plan, connectivity_report(problem), grid_of)
