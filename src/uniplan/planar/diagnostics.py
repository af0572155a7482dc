"""Discretization diagnostics (paper Section 4.1).

X_grid(x_I, m) = int X ∩ (x_I + s0 * 2^-m (Z x Z)) is the lattice the robot explores
while it moves with steps s0 * 2^-m (the paper takes s0 = 1). The paper calls X_grid
connected when any two of its points are joined by unit lattice moves inside it
(Definition "Connected Grid"), and an environment admits a GCGR when X_grid(x_I, m) is
connected for all m >= eta(X) and all x_I. :func:`sufficient_depth` measures an empirical
sufficient scaling factor for given starts: the smallest m from which (up to a largest
m tested) every grid is connected and meets the goal ball.

Connectivity is the endpoint model's (lattice neighbours, no test of the segment in
between); with ``collision="segment"`` a wall thinner than the spacing can separate
neighbours that the grid counts as connected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uniplan.checks import check_int
from uniplan.errors import InputError
from uniplan.planar.geometry import compile_world
from uniplan.planar.world import PlanarWorld, Point

__all__ = [
    "GridDiscretization",
    "connectivity_report",
    "grid_connected",
    "sufficient_depth",
    "x_grid",
]

MAX_GRID_POINTS = 1 << 24


@dataclass(frozen=True)
class GridDiscretization:
    """X_grid(x_I, m): the free mask of the lattice x_I + spacing * (a, b) inside the box.

    ``free[b - b0, a - a0]`` tells whether x_I + spacing * (a, b) is in int X; the start
    is at index (row, col) = ``start_index``. ``labels`` numbers the 4-connected
    components (0 on blocked points).
    """

    origin: Point
    depth: int
    spacing: float
    a0: int
    b0: int
    free: np.ndarray
    labels: np.ndarray
    n_components: int
    start_index: tuple[int, int]

    def points(self) -> np.ndarray:
        """Coordinates (k, 2) of the free grid points."""
        rows, cols = np.nonzero(self.free)
        return np.column_stack(
            [
                self.origin[0] + (cols + self.a0) * self.spacing,
                self.origin[1] + (rows + self.b0) * self.spacing,
            ]
        )

    @property
    def connected(self) -> bool:
        """True if X_grid has exactly one 4-connected component."""
        return self.n_components == 1

    def goal_mask(self, goal: Point, radius: float) -> np.ndarray:
        """Grid points in the open ball B_r(x_G) (and free)."""
        rows, cols = np.indices(self.free.shape)
        xs = self.origin[0] + (cols + self.a0) * self.spacing
        ys = self.origin[1] + (rows + self.b0) * self.spacing
        return self.free & ((xs - goal[0]) ** 2 + (ys - goal[1]) ** 2 < radius * radius)

    def meets_goal(self, goal: Point, radius: float) -> bool:
        """True if X_grid ∩ B_r(x_G) is non-empty (the discretized goal set x_G(x_I, m))."""
        return bool(self.goal_mask(goal, radius).any())

    def start_reaches_goal(self, goal: Point, radius: float) -> bool:
        """True if the start's component contains a goal point."""
        label = self.labels[self.start_index]
        return bool(label and (self.labels[self.goal_mask(goal, radius)] == label).any())


def x_grid(world: PlanarWorld, start: Point, m: int, s0: float | None = None) -> GridDiscretization:
    """Build X_grid(x_I, m) with spacing s0 * 2^-m (s0 defaults to half the box width)."""
    from scipy import ndimage

    from uniplan.planar._kernels import free_points

    start = world.require_free(start, "start")
    m = check_int(m, "m", low=0)
    spacing = math.ldexp(world.width / 2 if s0 is None else float(s0), -m)
    xmin, ymin, xmax, ymax = world.bounds
    a0 = math.floor((xmin - start[0]) / spacing)
    a1 = math.ceil((xmax - start[0]) / spacing)
    b0 = math.floor((ymin - start[1]) / spacing)
    b1 = math.ceil((ymax - start[1]) / spacing)
    shape = (b1 - b0 + 1, a1 - a0 + 1)
    if shape[0] * shape[1] > MAX_GRID_POINTS:
        raise InputError(f"m = {m}: grid of {shape[0] * shape[1]:,} points exceeds 2^24")
    rows, cols = np.indices(shape)
    xs = (start[0] + (cols + a0) * spacing).ravel()
    ys = (start[1] + (rows + b0) * spacing).ravel()
    free = free_points(compile_world(world), xs, ys).reshape(shape).astype(bool)
    labels, count = ndimage.label(free)  # default structure: 4-connectivity
    return GridDiscretization(start, int(m), spacing, a0, b0, free, labels, int(count), (-b0, -a0))


def grid_connected(world: PlanarWorld, start: Point, m: int, s0: float | None = None) -> bool:
    """True if X_grid(x_I, m) is connected."""
    return x_grid(world, start, m, s0).connected


def sufficient_depth(
    world: PlanarWorld,
    starts: list[Point],
    goal: Point,
    radius: float,
    m_max: int = 9,
    s0: float | None = None,
) -> dict:
    """Smallest m such that for all m' in [m, m_max] and all starts, X_grid(x_I, m') is
    connected and meets B_r(x_G) (an empirical sufficient scaling factor, or None).

    Returns ``{"depth": m or None, "table": [{"m", "connected", "meets_goal",
    "reaches_goal", "components"} per m, for each start]}``.
    """
    return depth_table(lambda x_i, m: x_grid(world, x_i, m, s0), starts, goal, radius, m_max)


def depth_table(grid_of, starts, goal, radius: float, m_max: int) -> dict:
    """:func:`sufficient_depth` for any kind of X_grid: ``grid_of(x_I, m)`` builds one
    (with ``connected``, ``n_components``, ``meets_goal`` and ``start_reaches_goal``)."""
    table: list[dict] = []
    ok_from = None
    contiguous = True
    for m in range(m_max, -1, -1):
        rows = []
        for x_i in starts:
            g = grid_of(x_i, m)
            rows.append(
                {
                    "start": list(x_i),
                    "m": m,
                    "connected": g.connected,
                    "meets_goal": g.meets_goal(goal, radius),
                    "reaches_goal": g.start_reaches_goal(goal, radius),
                    "components": g.n_components,
                }
            )
        table = rows + table
        contiguous = contiguous and all(r["connected"] and r["meets_goal"] for r in rows)
        if contiguous:
            ok_from = m
    return {"depth": ok_from, "m_max": m_max, "table": table}


def reachability_checks(problem, plan, report: dict, grid_of) -> dict:
    """``{"connectivity": report, "warnings": [...]}`` of :meth:`PlanarProblem.diagnose`,
    for any kind of X_grid: ``report`` from a flood fill (:func:`connectivity_report`),
    ``grid_of(x_I, m, s0)`` builds X_grid for the fixed step plan's lattice check."""
    warnings = []
    if not report["reachable"]:
        warnings.append(
            "the goal ball looks unreachable from the start (flood fill of the grid with "
            f"spacing {report['spacing']:.3g}); the run may never end"
        )
    if getattr(plan, "kind", None) == "fixed":
        s = plan.unit_step(problem.world)
        try:
            grid = grid_of(problem.start, 0, s)
        except InputError:  # finer than the point limit: too fine to check cheaply
            grid = None
        if grid is not None and not grid.start_reaches_goal(problem.goal, problem.goal_radius):
            warnings.append(
                f"with the fixed step {s:.3g} the lattice through the start never meets "
                "the goal ball; the run cannot succeed"
            )
    return {"connectivity": report, "warnings": warnings}


def connectivity_report(problem, m: int | None = None) -> dict:
    """Flood fill of a fine X_grid(x_I, m): does the start's component meet the goal ball?

    ``m`` defaults to the depth whose spacing is about 1/1024 of the box's longer side
    (about 10^6 grid points). Returns ``{"m", "spacing", "reachable", "components"}``.
    """
    world = problem.world
    if m is None:
        side = max(world.width, world.height) / (world.width / 2)
        m = max(0, math.floor(math.log2(1024 / side)))
    g = x_grid(world, problem.start, m)
    return {
        "m": m,
        "spacing": g.spacing,
        "reachable": g.start_reaches_goal(problem.goal, problem.goal_radius),
        "components": g.n_components,
    }
