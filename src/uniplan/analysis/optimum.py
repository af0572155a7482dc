"""The true shortest path length from x_I to X_G in a 2-D world (the observer's optimum).

Among closed polygonal obstacles (rectangles, polygons) the shortest path is found on the
visibility graph: its nodes are x_I and the obstacle vertices (convex ones, inside the
closed box, not inside another obstacle), its edges the segments that enter no
obstacle's interior (:mod:`uniplan.analysis._visibility`), and the last edge goes from a
node straight toward x_G, ending on the goal sphere (length |v - x_G| - r). The length is
an infimum: free paths come arbitrarily close to it (they graze the obstacles), none
attains it. Only edges tangent to the obstacles at their vertices are tested (a shortest
path bends only there), which changes no length.

Discs have curved boundaries: each is replaced by a regular m-gon inscribed in it (the
obstacles shrink, so the length is a lower bound) and by one circumscribed about it
(they grow: an upper bound); ``lower`` and ``length`` bracket the optimum, and the gap
falls like 1/m^2.

``exact`` is False when an obstacle meets the closed goal ball: the path may then end on
an obstacle's boundary inside the ball, which the graph does not model. Worlds in d > 2
and voxel worlds have no visibility graph here: :func:`shortest_length` refuses them, and
:func:`reference_length` gives a fine reference instead: the shortest path of the graph
learned from a regular grid of points (about ``points`` of them) in place of the visited
ones (the same shortcuts, goal edges and string pulling as
:func:`uniplan.analysis.learn_continuous.learn_path`). It is a real free path, so an upper bound
on the optimum, not the optimum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from uniplan.continuous.problem import ContinuousProblem
from uniplan.errors import InputError

__all__ = ["DISC_SIDES", "REFERENCE_POINTS", "Optimum", "reference_length", "shortest_length"]

DISC_SIDES = 128
REFERENCE_POINTS = 100_000
_BLOCK = 512  # vertices per block of the tangency test (memory ~ block x n)


@dataclass(frozen=True)
class Optimum:
    """The optimum's bracket: ``lower`` <= true optimum <= ``length`` (equal without discs).

    ``length``/``lower`` are None when no path exists in that graph; ``method`` names how it
    was computed, ``exact`` says whether the goal ball is clear of obstacles.
    """

    length: float | None
    lower: float | None
    method: str
    exact: bool
    nodes: int

    def to_json(self) -> dict[str, Any]:
        """Every field as a JSON-ready dict."""
        return dict(self.__dict__)


def _regular(cx: float, cy: float, radius: float, m: int) -> np.ndarray:
    ang = 2 * math.pi * np.arange(m) / m
    return np.stack([cx + radius * np.cos(ang), cy + radius * np.sin(ang)], axis=1)


def _polygons(world, disc_scale: float, m: int) -> list[np.ndarray]:
    polys = [np.asarray(p, dtype=np.float64) for p in world.polygons]
    polys += [np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]) for x0, y0, x1, y1 in world.rects]
    polys += [_regular(cx, cy, r * disc_scale, m) for cx, cy, r in world.discs if r > 0]
    return polys


def _pack(polys: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    ends = np.cumsum([0] + [len(p) for p in polys])
    table = np.stack([ends[:-1], ends[1:]], axis=1).astype(np.int64).reshape(-1, 2)
    verts = np.concatenate(polys) if polys else np.zeros((0, 2))
    return table, np.ascontiguousarray(verts, dtype=np.float64)


def _vertices(world, polys, table, verts, eps):
    """Usable vertices: (points, previous, next) of the convex vertices in the closed box
    that no obstacle's interior contains."""
    from uniplan.analysis._visibility import _strictly_inside

    pts, prev, nxt = [], [], []
    lo, hi = np.asarray(world.lo), np.asarray(world.hi)
    for q, poly in enumerate(polys):
        nxt_v = np.roll(poly, -1, axis=0)
        area = 0.5 * np.sum(poly[:, 0] * nxt_v[:, 1] - nxt_v[:, 0] * poly[:, 1])
        for k in range(len(poly)):
            u, v, w = poly[k - 1], poly[k], poly[(k + 1) % len(poly)]
            turn = (v[0] - u[0]) * (w[1] - v[1]) - (v[1] - u[1]) * (w[0] - v[0])
            if turn * area <= 0 or (v < lo).any() or (v > hi).any():
                continue  # reflex (or flat) vertex, or outside the box
            if any(
                _strictly_inside(verts, table[o, 0], table[o, 1], v[0], v[1], eps)
                for o in range(len(polys))
                if o != q
            ):
                continue
            pts.append(v)
            prev.append(u)
            nxt.append(w)
    shape = (len(pts), 2)
    return (np.asarray(a, dtype=np.float64).reshape(shape) for a in (pts, prev, nxt))


def _tangent(v, prev, nxt, other, eps):
    """bool[n, k]: the line from v[i] to other[j] supports v[i]'s polygon locally."""
    t = other[None, :, :] - v[:, None, :]
    c1 = t[..., 0] * (prev - v)[:, None, 1] - t[..., 1] * (prev - v)[:, None, 0]
    c2 = t[..., 0] * (nxt - v)[:, None, 1] - t[..., 1] * (nxt - v)[:, None, 0]
    tol = eps * np.abs(t).sum(axis=-1)
    return ~(((c1 > tol) & (c2 < -tol)) | ((c1 < -tol) & (c2 > tol)))


def _tangent_pairs(v, prev, nxt, eps) -> tuple[np.ndarray, np.ndarray]:
    """Vertex pairs i < j whose segment is tangent at both ends (in blocks of rows)."""
    out_i, out_j = [], []
    for s in range(0, len(v), _BLOCK):
        rows = slice(s, s + _BLOCK)
        ahead = _tangent(v[rows], prev[rows], nxt[rows], v, eps)  # at the row's vertex
        i, j = np.nonzero(ahead)
        i = i + s
        keep = j > i
        i, j = i[keep], j[keep]
        ok = _tangent_one(v[j], prev[j], nxt[j], v[i], eps)
        out_i.append(i[ok])
        out_j.append(j[ok])
    cat = np.concatenate
    return (cat(out_i), cat(out_j)) if out_i else (np.zeros(0, np.int64), np.zeros(0, np.int64))


def _tangent_one(v, prev, nxt, other, eps) -> np.ndarray:
    """bool[n]: the line from v[i] to other[i] supports v[i]'s polygon locally."""
    t = other - v
    c1 = t[:, 0] * (prev - v)[:, 1] - t[:, 1] * (prev - v)[:, 0]
    c2 = t[:, 0] * (nxt - v)[:, 1] - t[:, 1] * (nxt - v)[:, 0]
    tol = eps * np.abs(t).sum(axis=1)
    return ~(((c1 > tol) & (c2 < -tol)) | ((c1 < -tol) & (c2 > tol)))


def _graph_length(problem, polys, eps) -> tuple[float | None, int]:
    """Dijkstra on the visibility graph among ``polys``; (length, nodes)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    from uniplan.analysis._visibility import visible_pairs

    table, verts = _pack(polys)
    v, prev, nxt = _vertices(problem.world, polys, table, verts, eps)
    start, goal, r = np.asarray(problem.start), np.asarray(problem.goal), problem.goal_radius
    nodes = np.vstack([start[None, :], v])
    n = len(nodes)
    # candidate edges: start -> vertex (tangent at the vertex), vertex -> vertex (both ends)
    i, j = _tangent_pairs(v, prev, nxt, eps)
    a = np.concatenate([np.zeros(len(v), np.int64), i + 1])
    b = np.concatenate([np.arange(1, n), j + 1])
    keep = visible_pairs(nodes[a], nodes[b], table, verts, eps).astype(bool)
    a, b = a[keep], b[keep]
    w = np.linalg.norm(nodes[a] - nodes[b], axis=1)
    # goal edges: node -> the point of the goal sphere toward it
    gap = np.linalg.norm(nodes - goal, axis=1)
    ends = goal + (nodes - goal) * (r / np.maximum(gap, 1e-300))[:, None]
    inside = gap <= r
    seen = inside | visible_pairs(nodes, ends, table, verts, eps).astype(bool)
    g = np.flatnonzero(seen)
    gw = np.maximum(gap[g] - r, 1e-300)  # csgraph reads a zero weight as no edge
    rows = np.concatenate([a, b, g])
    cols = np.concatenate([b, a, np.full(g.size, n)])
    graph = coo_matrix((np.concatenate([w, w, gw]), (rows, cols)), shape=(n + 1, n + 1))
    dist = dijkstra(graph.tocsr(), directed=True, indices=0)
    best = float(dist[n])
    if inside[0]:
        best = 0.0
    return (best if math.isfinite(best) else None), n


def _ball_clear(world, goal, r) -> bool:
    """True if no obstacle meets the closed goal ball."""
    gx, gy = goal
    for cx, cy, rd in world.discs:
        if math.hypot(cx - gx, cy - gy) <= r + rd:
            return False
    for x0, y0, x1, y1 in world.rects:
        if math.hypot(gx - min(max(gx, x0), x1), gy - min(max(gy, y0), y1)) <= r:
            return False
    for poly in world.polygons:
        pts = np.asarray(poly, dtype=np.float64)
        q = np.roll(pts, -1, axis=0)
        u = q - pts
        t = np.clip(((goal - pts) * u).sum(axis=1) / np.maximum((u * u).sum(axis=1), 1e-300), 0, 1)
        if (np.linalg.norm(pts + t[:, None] * u - goal, axis=1) <= r).any():
            return False
    return True  # x_G is free, so a ball meeting no boundary meets no obstacle


def shortest_length(problem: ContinuousProblem, disc_sides: int = DISC_SIDES) -> Optimum:
    """The length of the shortest path from x_I into X_G (an infimum), by visibility graph.

    Parameters
    ----------
    problem : ContinuousProblem
        A 2-D problem without voxels (rectangles, polygons, discs).
    disc_sides : int
        m, the sides of the polygons that bracket each disc.

    Raises
    ------
    InputError
        For d > 2 or a voxel world (no visibility graph here).
    """
    if not isinstance(problem, ContinuousProblem):
        raise InputError(f"problem: expected a ContinuousProblem, got {type(problem).__name__}")
    world = problem.world
    if world.d != 2 or world.voxels is not None:
        raise InputError(
            f"{world.name}: the exact optimum needs a 2-D world of discs, rectangles and "
            f"polygons (this one has d = {world.d}{', voxels' if world.voxels else ''})"
        )
    m = int(disc_sides)
    if m < 8:
        raise InputError(f"disc_sides: expected at least 8, got {disc_sides}")
    eps = 1e-9 * max(world.extents)
    exact = _ball_clear(world, np.asarray(problem.goal), problem.goal_radius)
    upper, n = _graph_length(problem, _polygons(world, 1.0 / math.cos(math.pi / m), m), eps)
    if not world.discs:
        return Optimum(upper, upper, "visibility graph", exact, n)
    lower, _ = _graph_length(problem, _polygons(world, 1.0, m), eps)
    return Optimum(upper, lower, f"visibility graph, discs as {m}-gons (bracket)", exact, n)


def reference_length(problem: ContinuousProblem, points: int = REFERENCE_POINTS) -> Optimum:
    """A fine reference (an upper bound) in any dimension: the learned graph's shortest
    path over a regular grid of about ``points`` free points, 3^d - 1 + d neighbours each.
    """
    from uniplan.analysis.learn_continuous import _Graph, _search
    from uniplan.checks import check_int

    if not isinstance(problem, ContinuousProblem):
        raise InputError(f"problem: expected a ContinuousProblem, got {type(problem).__name__}")
    points = check_int(points, "points", low=16, high=10_000_000)
    world = problem.world
    ext = np.asarray(world.extents)
    side = (np.prod(ext) / points) ** (1.0 / world.d)
    axes = [
        lo + side * (np.arange(max(2, round(e / side))) + 0.5)
        for lo, e in zip(world.lo, ext, strict=True)
    ]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, world.d)
    grid = grid[world.points_free(grid)]
    graph = _Graph(problem, 1.0, 3**world.d - 1 + world.d)
    graph.points.append(grid)
    graph.n_points += len(grid)
    best, _ = _search(graph)
    label = f"fine reference: grid of {len(grid):,} points at spacing {side:.3g}"
    return Optimum(best, None, label, False, graph.n_points)
