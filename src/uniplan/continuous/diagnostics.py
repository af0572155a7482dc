"""Discretization diagnostics (paper Section 4.1, in d dimensions).

X_grid(x_I, m) = int X ∩ (x_I + s0 * 2^-m Z^d) is the lattice the robot explores while
it moves with steps s0 * 2^-m (the paper takes s0 = 1). The paper calls X_grid connected
when any two of its points are joined by unit lattice moves inside it (face neighbours:
2d of them; Definition "Connected Grid"), and an environment admits a GCGR when
X_grid(x_I, m) is connected for all m >= eta(X) and all x_I. :func:`sufficient_depth`
measures an empirical sufficient scaling factor for given starts: the smallest m from
which (up to a largest m tested) every grid is connected and meets the goal ball.

Connectivity is the endpoint model's (lattice neighbours, no test of the segment in
between); with ``collision="segment"`` a wall thinner than the spacing can separate
neighbours that the grid counts as connected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uniplan.checks import check_int
from uniplan.continuous.geometry import compile_world, free_mask
from uniplan.continuous.world import ContinuousWorld
from uniplan.errors import InputError

__all__ = [
    "GridDiscretization",
    "connectivity_report",
    "diagnose",
    "grid_connected",
    "sufficient_depth",
    "x_grid",
]

MAX_GRID_POINTS = 1 << 24
#: Most coordinates (points x d) of one grid: its points array stays below 256 MiB.
MAX_GRID_COORDINATES = 1 << 25
_REPORT_POINTS = {2: 1 << 20}  # about 1024 points per side in the plane
_REPORT_POINTS_ANY = 1 << 21


@dataclass(frozen=True)
class GridDiscretization:
    """X_grid(x_I, m): ``free[c]`` for the lattice point x_I + spacing * (c + first),
    c indexing axes 1..d in order (``labels`` numbers the face-connected components)."""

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


def x_grid(world: ContinuousWorld, start, m: int, s0: float | None = None) -> GridDiscretization:
    """Build X_grid(x_I, m) with spacing s0 * 2^-m (s0 defaults to half the x-extent)."""
    from scipy import ndimage

    start = world.require_free(start, "start")
    m = check_int(m, "m", low=0)
    spacing = math.ldexp(world.width / 2 if s0 is None else float(s0), -m)
    first = [math.floor((lo - x) / spacing) for lo, x in zip(world.lo, start, strict=True)]
    last = [math.ceil((hi - x) / spacing) for hi, x in zip(world.hi, start, strict=True)]
    shape = tuple(b - a + 1 for a, b in zip(first, last, strict=True))
    size = math.prod(shape)
    if size > MAX_GRID_POINTS or size * world.d > MAX_GRID_COORDINATES:
        raise InputError(
            f"m = {m}: a grid of {size:,} points in {world.d}-D is too large to build "
            "(at most 2^24 points and 2^25 coordinates)"
        )
    axes = [x + (np.arange(n) + a) * spacing for x, n, a in zip(start, shape, first, strict=True)]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, world.d)
    free = free_mask(compile_world(world), pts).reshape(shape)
    structure = ndimage.generate_binary_structure(world.d, 1)  # face neighbours
    labels, count = ndimage.label(free, structure=structure)
    index = tuple(-a for a in first)
    return GridDiscretization(start, m, spacing, tuple(first), free, labels, int(count), index)


def grid_connected(world: ContinuousWorld, start, m: int, s0: float | None = None) -> bool:
    """True if X_grid(x_I, m) is connected."""
    return x_grid(world, start, m, s0).connected


def sufficient_depth(world, starts, goal, radius, m_max: int | None = None, s0=None) -> dict:
    """Smallest m such that for all m' in [m, m_max] and all starts X_grid(x_I, m') is
    connected and meets B_r(x_G) (an empirical sufficient scaling factor, or None).

    Returns ``{"depth": m or None, "m_max": m_max, "table": [...]}`` (one row per m and
    start: "start", "m", "connected", "meets_goal", "reaches_goal", "components").
    ``m_max`` defaults to 9 in the plane and 6 in higher dimensions.
    """
    m_max = (9 if world.d == 2 else 6) if m_max is None else check_int(m_max, "m_max", low=0)
    table: list[dict] = []
    ok_from = None
    contiguous = True
    for m in range(m_max, -1, -1):
        rows = []
        for x_i in starts:
            g = x_grid(world, x_i, m, s0)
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


def connectivity_report(problem, m: int | None = None) -> dict:
    """Flood fill of a fine X_grid(x_I, m): does the start's component meet the goal ball?

    ``m`` defaults to the finest depth whose grid has at most about 2^21 points (2^20,
    about 1024 per side, in the plane). Returns ``{"m", "spacing", "reachable",
    "components"}`` (None where even the coarsest grid is too large to build).
    """
    world = problem.world
    if m is None:
        per_axis = _REPORT_POINTS.get(world.d, _REPORT_POINTS_ANY) ** (1 / world.d)
        side = max(world.extents) / (world.width / 2)
        m = max(0, math.floor(math.log2(per_axis / side)))
    try:
        g = x_grid(world, problem.start, m)
    except InputError:  # even the coarsest grid is too large (high d): not checked
        return {"m": m, "spacing": None, "reachable": None, "components": None}
    return {
        "m": m,
        "spacing": g.spacing,
        "reachable": g.start_reaches_goal(problem.goal, problem.goal_radius),
        "components": g.n_components,
    }


def diagnose(problem, plan=None) -> dict:
    """``{"connectivity": report, "warnings": [...]}`` of ``problem.diagnose``: the flood
    fill's reachability warning and, for the fixed step plan, its lattice's."""
    report = connectivity_report(problem)
    warnings = []
    if report["reachable"] is False:
        warnings.append(
            "the goal ball looks unreachable from the start (flood fill of the grid with "
            f"spacing {report['spacing']:.3g}); the run may never end"
        )
    if getattr(plan, "kind", None) == "fixed":
        s = plan.unit_step(problem.world)
        try:
            grid = x_grid(problem.world, problem.start, 0, s)
        except InputError:  # finer than the point limit: too fine to check cheaply
            grid = None
        if grid is not None and not grid.start_reaches_goal(problem.goal, problem.goal_radius):
            warnings.append(
                f"with the fixed step {s:.3g} the lattice through the start never meets "
                "the goal ball; the run cannot succeed"
            )
    return {"connectivity": report, "warnings": warnings}
